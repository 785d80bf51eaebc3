//! The 12 TEACh task families (TEACH_FACTS section 4) written in the task
//! language, as constructors taking TEACh's parameter strings in TEACh's order.
//!
//! Every constructor checks its parameter count and values first and returns
//! a [`TaskError`] naming the family, the parameter and what was expected.
//! "Clean" is required of a receptacle only when its class has a dirtyable type
//! (a clean counter top is no condition at all). "Put All X On Y" and "Put All
//! X In One Y" both have an `x` component (`Count::All`, class only) and a `y`
//! component (`Count::A`, class only, one condition once any Y exists); the
//! first places every X on any Y ([`Target::Any`]), the second on the one
//! chosen Y ([`Target::Instance`]). Slices are components of the slice type
//! (TomatoSliced), so slicing the source already satisfies their class
//! conditions.

use super::params::{param_names, P};
use super::{Class, Component, Count, Prep, Prop, Relation, SubTask, Target, TaskDef, TaskError};
use crate::catalog::{Affordances, ObjectType};
use crate::world::Liquid;

/// The family names, in TEACH_FACTS order.
pub const FAMILIES: [&str; 12] = [
    "Water Plant",
    "Coffee",
    "Clean All X",
    "Put All X On Y",
    "Put All X In One Y",
    "Boil X",
    "Plate Of Toast",
    "N Slices Of X In Y",
    "N Cooked Slices Of X In Y",
    "Sandwich",
    "Salad",
    "Breakfast",
];

fn comp(name: &str, class: Class, props: Vec<Prop>, count: Count) -> Component {
    Component {
        name: name.to_string(),
        class,
        props,
        count,
    }
}

fn on(x: &str, prep: Prep, y: &str) -> Relation {
    Relation {
        x: x.to_string(),
        prep,
        y: Target::Instance(y.to_string()),
    }
}

fn clean_if(c: &Class) -> Vec<Prop> {
    if c.types().iter().any(|t| t.has(Affordances::DIRTYABLE)) {
        vec![Prop::Clean]
    } else {
        vec![]
    }
}

fn def(
    name: &str,
    components: Vec<Component>,
    relations: Vec<Relation>,
    root: Option<&str>,
) -> TaskDef {
    TaskDef {
        name: name.to_string(),
        components,
        relations,
        subtasks: vec![],
        root: root.map(str::to_string),
    }
}

fn plural(c: &Class) -> String {
    match c {
        Class::Set(n, _) => n.to_string(),
        Class::Type(t) if t.name().ends_with('x') || t.name().ends_with('s') => {
            format!("{}es", t.name())
        }
        Class::Type(t) => format!("{}s", t.name()),
    }
}

fn slice_name(p: ObjectType) -> &'static str {
    p.name().strip_suffix("Sliced").unwrap_or(p.name())
}

/// Builds family `family` from `params`: its canonical name, definition and description.
pub fn build(
    family: &str,
    params: &[String],
) -> Result<(&'static str, TaskDef, String), TaskError> {
    let Some(fam) = FAMILIES.iter().copied().find(|f| *f == family) else {
        let list = FAMILIES.map(|f| format!("{f:?}")).join(", ");
        return Err(TaskError::UnknownFamily(family.to_string(), list));
    };
    let names = param_names(fam).unwrap_or(&[]);
    if params.len() != names.len() {
        return Err(TaskError::ParamCount {
            family: fam.to_string(),
            n: names.len(),
            expected: names.join(", "),
            got: params.len(),
        });
    }
    let p = P {
        family: fam,
        params,
    };
    let one = |n: &str, c: ObjectType, props: Vec<Prop>| comp(n, Class::Type(c), props, Count::A);
    use ObjectType as T;
    let (d, text) = match fam {
        "Water Plant" => (
            def(
                fam,
                vec![one("plant", T::HousePlant, vec![Prop::Watered])],
                vec![],
                Some("plant"),
            ),
            "Water the plant.".to_string(),
        ),
        "Coffee" => (
            def(
                fam,
                vec![one(
                    "mug",
                    T::Mug,
                    vec![Prop::Clean, Prop::FilledWith(Liquid::Coffee)],
                )],
                vec![],
                Some("mug"),
            ),
            "Make a mug of coffee in a clean mug.".to_string(),
        ),
        "Clean All X" => {
            let x = p.class_with(
                0,
                Affordances::DIRTYABLE,
                "a type that can be dirty (e.g. Mug, Plate, Pan)",
            )?;
            let text = format!("Clean all the {}.", plural(&x));
            (
                def(
                    fam,
                    vec![comp("x", x, vec![Prop::Clean], Count::All)],
                    vec![],
                    None,
                ),
                text,
            )
        }
        "Put All X On Y" | "Put All X In One Y" => {
            let x = p.class_with(0, Affordances::PICKUPABLE, "a type that can be picked up")?;
            let prep = p.prep(1)?;
            let y = p.class_with(2, Affordances::RECEPTACLE, "a receptacle type or class")?;
            let one_y = fam == "Put All X In One Y";
            let target = if one_y {
                Target::Instance("y".into())
            } else {
                Target::Any("y".into())
            };
            let text = format!(
                "Put all the {} {} {} {}.",
                plural(&x),
                prep.word(),
                if one_y { "one" } else { "any" },
                y.name()
            );
            let rel = Relation {
                x: "x".into(),
                prep,
                y: target,
            };
            (
                def(
                    fam,
                    vec![
                        comp("x", x, vec![], Count::All),
                        comp("y", y, vec![], Count::A),
                    ],
                    vec![rel],
                    None,
                ),
                text,
            )
        }
        "Boil X" => {
            let x = p.class_with(0, Affordances::COOKABLE, "a cookable type (e.g. Potato)")?;
            let text = format!("Boil a {}.", x.name());
            (
                def(
                    fam,
                    vec![comp("x", x, vec![Prop::Boiled], Count::A)],
                    vec![],
                    Some("x"),
                ),
                text,
            )
        }
        "Plate Of Toast" => (
            def(
                fam,
                vec![
                    one("toast", T::BreadSliced, vec![Prop::Cooked]),
                    one("plate", T::Plate, vec![Prop::Clean]),
                ],
                vec![on("toast", Prep::On, "plate")],
                Some("plate"),
            ),
            "Make a slice of toast and serve it on a clean plate.".to_string(),
        ),
        "N Slices Of X In Y" | "N Cooked Slices Of X In Y" => {
            let cooked = fam == "N Cooked Slices Of X In Y";
            let n = p.count(0, 1)?;
            let product = p.sliceable(1, cooked)?;
            let prep = p.prep(2)?;
            let y = p.class_with(3, Affordances::RECEPTACLE, "a receptacle type or class")?;
            let props = if cooked { vec![Prop::Cooked] } else { vec![] };
            let text = format!(
                "Serve {n} {}slice{} of {} {} a clean {}.",
                if cooked { "cooked " } else { "" },
                if n == 1 { "" } else { "s" },
                slice_name(product),
                prep.word(),
                y.name()
            );
            let comps = vec![
                comp("slices", Class::Type(product), props, Count::N(n)),
                comp("container", y.clone(), clean_if(&y), Count::A),
            ];
            (
                def(
                    fam,
                    comps,
                    vec![on("slices", prep, "container")],
                    Some("container"),
                ),
                text,
            )
        }
        "Sandwich" | "Salad" => {
            let salad = fam == "Salad";
            let (l, t) = (p.count(0, 0)?, p.count(1, 0)?);
            let potato = if salad { p.count(2, 0)? } else { 0 };
            if salad && l + t + potato == 0 {
                return Err(p.err(
                    0,
                    "leaves an empty salad: at least one slice count must be positive",
                ));
            }
            let mut comps = vec![];
            if !salad {
                comps.push(comp(
                    "bread",
                    Class::Type(T::BreadSliced),
                    vec![Prop::Cooked],
                    Count::N(2),
                ));
            }
            for (name, ty, n, props) in [
                ("lettuce", T::LettuceSliced, l, vec![]),
                ("tomato", T::TomatoSliced, t, vec![]),
                ("potato", T::PotatoSliced, potato, vec![Prop::Cooked]),
            ] {
                if n > 0 {
                    comps.push(comp(name, Class::Type(ty), props, Count::N(n)));
                }
            }
            let rels = comps
                .iter()
                .map(|c| on(&c.name, Prep::On, "plate"))
                .collect();
            comps.push(one("plate", T::Plate, vec![Prop::Clean]));
            let text = if salad {
                format!("Make a salad: {l} lettuce, {t} tomato and {potato} cooked potato slices on a clean plate.")
            } else {
                format!("Make a sandwich: 2 slices of toast with {l} lettuce and {t} tomato slices on a clean plate.")
            };
            (def(fam, comps, rels, Some("plate")), text)
        }
        _ => return breakfast(&p),
    };
    Ok((fam, d, text))
}

fn sub(family: &str, params: &[&str], copies: u32, serve: &Class) -> Result<SubTask, TaskError> {
    let params: Vec<String> = params.iter().map(|s| s.to_string()).collect();
    let (_, def, _) = build(family, &params)?;
    Ok(SubTask {
        family: family.to_string(),
        params,
        copies,
        serve: Some((Prep::On, serve.clone())),
        def,
    })
}

fn breakfast(p: &P) -> Result<(&'static str, TaskDef, String), TaskError> {
    let s = |i: usize| p.params[i].as_str();
    let serve = p.class_with(13, Affordances::RECEPTACLE, "a receptacle type or class")?;
    let mut subs = vec![];
    let mut parts = vec![];
    let coffees = p.count(0, 0)?;
    let toasts = p.count(1, 0)?;
    let potatoes = p.count(2, 0)?;
    let apples = p.count(4, 0)?;
    let sandwiches = p.count(6, 0)?;
    let salads = p.count(9, 0)?;
    let mut add = |n: u32, what: &str, fam: &str, params: &[&str]| -> Result<(), TaskError> {
        if n > 0 {
            subs.push(sub(fam, params, n, &serve)?);
            parts.push(format!("{n} {what}"));
        }
        Ok(())
    };
    add(coffees, "coffee", "Coffee", &[])?;
    add(toasts, "plate of toast", "Plate Of Toast", &[])?;
    if potatoes > 0 {
        p.class_with(3, Affordances::RECEPTACLE, "a receptacle type")?;
    }
    add(
        potatoes,
        "potato dish",
        "N Cooked Slices Of X In Y",
        &["2", "Potato", "on", s(3)],
    )?;
    if apples > 0 {
        p.class_with(5, Affordances::RECEPTACLE, "a receptacle type")?;
    }
    add(
        apples,
        "apple dish",
        "N Slices Of X In Y",
        &["1", "Apple", "on", s(5)],
    )?;
    if sandwiches > 0 {
        p.count(7, 0)?;
        p.count(8, 0)?;
    }
    add(sandwiches, "sandwich", "Sandwich", &[s(7), s(8)])?;
    if salads > 0 {
        for i in 10..13 {
            p.count(i, 0)?;
        }
    }
    add(salads, "salad", "Salad", &[s(10), s(11), s(12)])?;
    if subs.is_empty() {
        return Err(p.err(
            0,
            "and every other item count are 0: a breakfast needs at least one item",
        ));
    }
    let text = format!(
        "Prepare breakfast: {}, all on the {}.",
        parts.join(", "),
        serve.name()
    );
    let mut d = def("Breakfast", vec![], vec![], None);
    d.subtasks = subs;
    Ok(("Breakfast", d, text))
}
