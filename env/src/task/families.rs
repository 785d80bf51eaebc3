//! The 12 TEACh task families as [`Definition`]s, built from TEACh's parameter
//! strings in TEACh's order, nesting the same small tasks TEACh nests.
//!
//! The small tasks: Toast (a cooked bread slice), Coffee (a clean mug of
//! coffee), Clean X (a clean X, plus a sink in the scene), Sliced X (a slice of
//! X, plus a knife in the scene) and Cooked Slice Of X (a cooked slice of X,
//! plus a knife). The families compose them: Plate Of Toast = Toast on the one
//! plate of a Clean X; N (Cooked) Slices Of X In Y = N Sliced X (Cooked Slice
//! Of X) on the one Y of a Clean X; Sandwich and Salad put their slices on one
//! clean plate; Breakfast places each of its dishes on a serving receptacle.
//! "Put All X On Y" places every X on any Y, "Put All X In One Y" all on one Y.
//!
//! Every constructor checks its parameter count and values first and returns
//! a [`TaskError`] naming the family, the parameter and what was expected.
//! Parts asked for 0 times are left out (TEACh skips them).

use super::definition::{
    Cond, Definition, Determiner, Flag, ObjectsPart, Part, PartKind, Placement, Tail,
};
use super::params::{param_names, P};
use super::{Class, Prep, TaskError};
use crate::catalog::{Affordances, ObjectType};

/// The family names, in TEACh's order of the benchmark's tables.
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

use ObjectType as T;

/// An objects part of one type with conditions, each described in reports.
fn objects(class: Class, by_type: bool, conds: Vec<Cond>) -> ObjectsPart {
    ObjectsPart {
        class,
        by_type,
        conds,
        shareable: false,
        describe_primary: false,
        describe_conds: true,
    }
}

/// A part one object in the scene satisfies for every copy (a sink, a knife,
/// a serving spot); nothing about it is reported.
fn shared(class: Class, by_type: bool, conds: Vec<Cond>) -> ObjectsPart {
    ObjectsPart {
        class,
        by_type,
        conds,
        shareable: true,
        describe_primary: false,
        describe_conds: false,
    }
}

fn part(name: &str, det: Determiner, o: ObjectsPart) -> Part {
    Part {
        name: name.to_string(),
        det,
        kind: PartKind::Objects(o),
    }
}

fn task_part(name: &str, det: Determiner, d: Definition) -> Part {
    Part {
        name: name.to_string(),
        det,
        kind: PartKind::Task(Box::new(d)),
    }
}

fn det(n: u32) -> Determiner {
    if n == 1 {
        Determiner::A
    } else {
        Determiner::N(n)
    }
}

fn definition(name: &str, params: &[&str], anchor: Option<&str>, parts: Vec<Part>) -> Definition {
    Definition {
        name: name.to_string(),
        params: params.iter().map(|s| s.to_string()).collect(),
        anchor: anchor.map(str::to_string),
        parts,
        placements: vec![],
    }
}

fn clean() -> Cond {
    Cond::Is(Flag::Dirty, false)
}

fn receptacle() -> Cond {
    Cond::Is(Flag::Receptacle, true)
}

/// Toast: a cooked bread slice.
fn toast() -> Definition {
    let mut o = objects(
        Class::Type(T::BreadSliced),
        true,
        vec![Cond::Is(Flag::Cooked, true)],
    );
    o.describe_primary = true;
    definition(
        "Toast",
        &[],
        Some("toast"),
        vec![part("toast", Determiner::A, o)],
    )
}

/// Coffee: a clean mug filled with coffee.
fn coffee() -> Definition {
    let o = objects(
        Class::Type(T::Mug),
        true,
        vec![clean(), Cond::Is(Flag::FilledWithCoffee, true)],
    );
    definition(
        "Coffee",
        &[],
        Some("mug"),
        vec![part("mug", Determiner::A, o)],
    )
}

/// Clean X: an object of class X that is not dirty; a sink must exist.
fn clean_x(x: &Class) -> Definition {
    let o = objects(x.clone(), false, vec![clean()]);
    let sink = shared(Class::Type(T::Sink), true, vec![receptacle()]);
    definition(
        "Clean X",
        &[x.name()],
        Some("object"),
        vec![
            part("object", Determiner::A, o),
            part("sink", Determiner::A, sink),
        ],
    )
}

/// Sliced X / Cooked Slice Of X: a slice of `source` (cooked if asked); a
/// knife must exist.
fn slice_of(source: ObjectType, product: ObjectType, cooked: bool) -> Definition {
    let conds = if cooked {
        vec![Cond::Is(Flag::Cooked, true)]
    } else {
        vec![]
    };
    let mut o = objects(Class::Type(product), true, conds);
    o.describe_primary = true;
    let knife = shared(Class::Type(T::Knife), true, vec![]);
    definition(
        if cooked {
            "Cooked Slice Of X"
        } else {
            "Sliced X"
        },
        &[source.name()],
        Some("slice"),
        vec![
            part("slice", Determiner::A, o),
            part("knife", Determiner::A, knife),
        ],
    )
}

fn placement(heads: &[(&str, Determiner)], tail: &str, mode: Tail, prep: Prep) -> Placement {
    Placement {
        heads: heads.iter().map(|(h, d)| (h.to_string(), *d)).collect(),
        tail: tail.to_string(),
        mode,
        prep,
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

/// Builds family `family` from `params`: its canonical name, definition and description.
pub fn build(
    family: &str,
    params: &[String],
) -> Result<(&'static str, Definition, String), TaskError> {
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
    let ps: Vec<&str> = params.iter().map(String::as_str).collect();
    let (mut d, text) = match fam {
        "Water Plant" => {
            let o = objects(
                Class::Type(T::HousePlant),
                true,
                vec![Cond::Is(Flag::FilledWithLiquid, true)],
            );
            (
                definition(fam, &ps, None, vec![part("plant", Determiner::A, o)]),
                "Water the plant.".to_string(),
            )
        }
        "Coffee" => (coffee(), "Make a mug of coffee in a clean mug.".to_string()),
        "Clean All X" => {
            let x = p.class_with(
                0,
                Affordances::DIRTYABLE,
                "a type that can be dirty (e.g. Mug, Plate, Pan)",
            )?;
            let text = format!("Clean all the {}.", plural(&x));
            let all = objects(x, false, vec![clean()]);
            let sink = shared(Class::Type(T::Sink), true, vec![receptacle()]);
            (
                definition(
                    fam,
                    &ps,
                    Some("x"),
                    vec![
                        part("x", Determiner::All, all),
                        part("sink", Determiner::A, sink),
                    ],
                ),
                text,
            )
        }
        "Put All X On Y" | "Put All X In One Y" => {
            let x = p.class_with(0, Affordances::PICKUPABLE, "a type that can be picked up")?;
            let prep = p.prep(1)?;
            let y = p.class_with(2, Affordances::RECEPTACLE, "a receptacle type or class")?;
            let one = fam == "Put All X In One Y";
            let text = format!(
                "Put all the {} {} {} {}.",
                plural(&x),
                prep.word(),
                if one { "one" } else { "any" },
                y.name()
            );
            let mut xs = objects(x, false, vec![]);
            xs.describe_conds = false;
            let ys = shared(y, false, vec![receptacle()]);
            let mut d = definition(
                fam,
                &ps,
                None,
                vec![part("x", Determiner::All, xs), part("y", Determiner::A, ys)],
            );
            let mode = if one { Tail::One } else { Tail::Any };
            d.placements = vec![placement(&[("x", Determiner::All)], "y", mode, prep)];
            (d, text)
        }
        "Boil X" => {
            let x = p.class_with(0, Affordances::COOKABLE, "a cookable type (e.g. Potato)")?;
            let text = format!("Boil a {}.", x.name());
            if matches!(x, Class::Set(..)) {
                return Err(p.err(0, "must be an object type (e.g. Potato), not a class"));
            }
            let o = objects(x, true, vec![Cond::Is(Flag::Boiled, true)]);
            (
                definition(fam, &ps, Some("x"), vec![part("x", Determiner::A, o)]),
                text,
            )
        }
        "Plate Of Toast" => (
            plate_of_toast(),
            "Make a slice of toast and serve it on a clean plate.".to_string(),
        ),
        "N Slices Of X In Y" | "N Cooked Slices Of X In Y" => {
            let cooked = fam == "N Cooked Slices Of X In Y";
            let n = p.count(0, 1)?;
            let (source, product) = p.sliceable(1, cooked)?;
            let prep = p.prep(2)?;
            let y = p.class_with(3, Affordances::RECEPTACLE, "a receptacle type or class")?;
            let text = format!(
                "Serve {n} {}slice{} of {} {} a clean {}.",
                if cooked { "cooked " } else { "" },
                if n == 1 { "" } else { "s" },
                source.name(),
                prep.word(),
                y.name()
            );
            (
                slices_in(fam, &ps, n, source, product, cooked, prep, &y),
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
            let text = if salad {
                format!("Make a salad: {l} lettuce, {t} tomato and {potato} cooked potato slices on a clean plate.")
            } else {
                format!("Make a sandwich: 2 slices of toast with {l} lettuce and {t} tomato slices on a clean plate.")
            };
            (plated(fam, &ps, salad, l, t, potato), text)
        }
        _ => breakfast(&p)?,
    };
    d.params = params.to_vec();
    d.validate()
        .map_err(|m| TaskError::Invalid(fam.to_string(), m))?;
    Ok((fam, d, text))
}

fn plate_of_toast() -> Definition {
    let mut d = definition(
        "Plate Of Toast",
        &[],
        Some("plate"),
        vec![
            task_part("toast", Determiner::A, toast()),
            task_part("plate", Determiner::A, clean_x(&Class::Type(T::Plate))),
        ],
    );
    d.placements = vec![placement(
        &[("toast", Determiner::A)],
        "plate",
        Tail::One,
        Prep::On,
    )];
    d
}

#[allow(clippy::too_many_arguments)]
fn slices_in(
    fam: &str,
    ps: &[&str],
    n: u32,
    source: ObjectType,
    product: ObjectType,
    cooked: bool,
    prep: Prep,
    y: &Class,
) -> Definition {
    let mut d = definition(
        fam,
        ps,
        Some("container"),
        vec![
            task_part("slices", det(n), slice_of(source, product, cooked)),
            task_part("container", Determiner::A, clean_x(y)),
        ],
    );
    d.placements = vec![placement(
        &[("slices", det(n))],
        "container",
        Tail::One,
        prep,
    )];
    d
}

/// Sandwich (two toasts, lettuce and tomato slices) or Salad (lettuce, tomato
/// and cooked potato slices), all on one clean plate.
fn plated(fam: &str, ps: &[&str], salad: bool, l: u32, t: u32, potato: u32) -> Definition {
    let mut parts = vec![];
    let mut heads = vec![];
    if !salad {
        parts.push(task_part("bread", Determiner::N(2), toast()));
        heads.push(("bread", Determiner::N(2)));
    }
    for (name, source, product, n, cooked) in [
        ("lettuce", T::Lettuce, T::LettuceSliced, l, false),
        ("tomato", T::Tomato, T::TomatoSliced, t, false),
        ("potato", T::Potato, T::PotatoSliced, potato, true),
    ] {
        if n > 0 {
            parts.push(task_part(name, det(n), slice_of(source, product, cooked)));
            heads.push((name, det(n)));
        }
    }
    parts.push(task_part(
        "plate",
        Determiner::A,
        clean_x(&Class::Type(T::Plate)),
    ));
    let mut d = definition(fam, ps, Some("plate"), parts);
    d.placements = vec![placement(&heads, "plate", Tail::One, Prep::On)];
    d
}

fn breakfast(p: &P) -> Result<(Definition, String), TaskError> {
    let s = |i: usize| p.params[i].as_str();
    let serve = p.class_with(13, Affordances::RECEPTACLE, "a receptacle type")?;
    let Class::Type(serve_type) = serve else {
        return Err(p.err(
            13,
            "must be an object type (e.g. CounterTop, DiningTable), not a class",
        ));
    };
    let mut parts = vec![];
    let mut heads: Vec<(&str, Determiner)> = vec![];
    let mut said = vec![];
    let mut add = |name: &'static str, n: u32, what: &str, d: Definition| {
        if n > 0 {
            parts.push(task_part(name, det(n), d));
            heads.push((name, det(n)));
            said.push(format!("{n} {what}"));
        }
    };
    add("coffee", p.count(0, 0)?, "coffee", coffee());
    add("toast", p.count(1, 0)?, "plate of toast", plate_of_toast());
    let potatoes = p.count(2, 0)?;
    if potatoes > 0 {
        let y = p.class_with(3, Affordances::RECEPTACLE, "a receptacle type")?;
        let ps = ["2", "Potato", "on", s(3)];
        let d = slices_in(
            "N Cooked Slices Of X In Y",
            &ps,
            2,
            T::Potato,
            T::PotatoSliced,
            true,
            Prep::On,
            &y,
        );
        add("potatoes", potatoes, "potato dish", d);
    }
    let apples = p.count(4, 0)?;
    if apples > 0 {
        let y = p.class_with(5, Affordances::RECEPTACLE, "a receptacle type")?;
        let ps = ["1", "Apple", "on", s(5)];
        let d = slices_in(
            "N Slices Of X In Y",
            &ps,
            1,
            T::Apple,
            T::AppleSliced,
            false,
            Prep::On,
            &y,
        );
        add("apple", apples, "apple dish", d);
    }
    let sandwiches = p.count(6, 0)?;
    if sandwiches > 0 {
        let (l, t) = (p.count(7, 0)?, p.count(8, 0)?);
        add(
            "sandwich",
            sandwiches,
            "sandwich",
            plated("Sandwich", &[s(7), s(8)], false, l, t, 0),
        );
    }
    let salads = p.count(9, 0)?;
    if salads > 0 {
        let (l, t, k) = (p.count(10, 0)?, p.count(11, 0)?, p.count(12, 0)?);
        if l + t + k == 0 {
            return Err(p.err(
                10,
                "leaves an empty salad: at least one slice count must be positive",
            ));
        }
        add(
            "salad",
            salads,
            "salad",
            plated("Salad", &[s(10), s(11), s(12)], true, l, t, k),
        );
    }
    if parts.is_empty() {
        return Err(p.err(
            0,
            "and every other item count are 0: a breakfast needs at least one item",
        ));
    }
    let text = format!(
        "Prepare breakfast: {}, all on the {}.",
        said.join(", "),
        serve_type.name()
    );
    parts.push(part(
        "serving_spot",
        Determiner::A,
        shared(Class::Type(serve_type), true, vec![receptacle()]),
    ));
    let mut d = definition("Breakfast", &[], None, parts);
    d.placements = vec![placement(&heads, "serving_spot", Tail::Any, Prep::On)];
    Ok((d, text))
}
