//! The planning view of a task: what objects must end in which state and
//! where, as the expert's solver and the dialog generator read it, derived
//! from the task's [`Definition`].
//!
//! Derivation: an objects part becomes a [`Component`] with its conditions as
//! [`Prop`]s; a nested task without placements (Toast, Coffee, Clean X, Sliced
//! X, Cooked Slice Of X) becomes the component of its anchor, asked for as
//! many times as the part's determiner says; a nested task placed on a
//! shareable serving part becomes a [`SubTask`] served there (Breakfast).
//! Placements onto one object of a part become `Target::Instance` relations,
//! onto any object `Target::Any`. Shareable tool parts (the sink, the knife,
//! the serving spot) are not components: they are only required to exist.

use super::definition::{Cond, Definition, Determiner, Flag, ObjectsPart, PartKind, Tail};
use super::{Class, Component, Count, Prop, Relation, SubTask, Target, TaskDef};
use crate::catalog::{Affordances, ObjectType};
use crate::world::Liquid;

fn count(d: Determiner) -> Count {
    match d {
        Determiner::A => Count::A,
        Determiner::N(n) => Count::N(n),
        Determiner::All => Count::All,
    }
}

fn times(d: Determiner, k: Count) -> Count {
    match (d, k) {
        (Determiner::All, _) | (_, Count::All) => Count::All,
        (Determiner::A, k) => k,
        (Determiner::N(n), Count::A) => Count::N(n),
        (Determiner::N(n), Count::N(m)) => Count::N(n * m),
    }
}

/// The planning properties of an objects part (the receptacle condition and a
/// cleanliness no object of the class can lack are no work to plan).
fn props(o: &ObjectsPart) -> Vec<Prop> {
    let dirtyable = o
        .class
        .types()
        .iter()
        .any(|t| t.has(Affordances::DIRTYABLE));
    o.conds
        .iter()
        .filter_map(|c| match *c {
            Cond::Is(Flag::Dirty, false) if dirtyable => Some(Prop::Clean),
            Cond::Is(Flag::FilledWithCoffee, true) => Some(Prop::FilledWith(Liquid::Coffee)),
            Cond::Is(Flag::FilledWithLiquid, true)
                if o.class == Class::Type(ObjectType::HousePlant) =>
            {
                Some(Prop::Watered)
            }
            Cond::Is(Flag::FilledWithLiquid, true) => Some(Prop::FilledWithLiquid),
            Cond::Is(Flag::Cooked, true) => Some(Prop::Cooked),
            Cond::Is(Flag::Boiled, true) => Some(Prop::Boiled),
            Cond::Is(Flag::Toggled, true) => Some(Prop::ToggledOn),
            Cond::Is(Flag::Open, true) => Some(Prop::Open),
            _ => None,
        })
        .collect()
}

/// A part that placements put nested tasks on: a serving spot (Breakfast's),
/// not a target the task chooses among its own objects.
fn serving(def: &Definition, name: &str) -> bool {
    def.placements.iter().any(|pl| {
        pl.tail == name
            && pl
                .heads
                .iter()
                .all(|(h, _)| matches!(def.part(h).map(|p| &p.kind), Some(PartKind::Task(_))))
    })
}

/// Derives the planning view of `def`.
pub fn plan_of(def: &Definition) -> TaskDef {
    let mut out = TaskDef {
        name: def.name.clone(),
        components: vec![],
        relations: vec![],
        subtasks: vec![],
        root: None,
    };
    let is_tail = |n: &str| def.placements.iter().any(|pl| pl.tail == n);
    let serve_of = |head: &str| {
        def.placements.iter().find_map(|pl| {
            let tail = def.part(&pl.tail)?;
            match &tail.kind {
                PartKind::Objects(o)
                    if serving(def, &pl.tail) && pl.heads.iter().any(|(h, _)| h == head) =>
                {
                    Some((pl.prep, o.class.clone()))
                }
                _ => None,
            }
        })
    };
    for p in &def.parts {
        match &p.kind {
            PartKind::Objects(o) if o.shareable => {
                if is_tail(&p.name) && !serving(def, &p.name) {
                    out.components.push(Component {
                        name: p.name.clone(),
                        class: o.class.clone(),
                        props: vec![],
                        count: Count::A,
                    });
                }
            }
            PartKind::Objects(o) => out.components.push(Component {
                name: p.name.clone(),
                class: o.class.clone(),
                props: props(o),
                count: count(p.det),
            }),
            PartKind::Task(d) => {
                let serve = serve_of(&p.name);
                let anchor = d.anchor.as_deref().and_then(|a| d.part(a));
                match (anchor.map(|a| (&a.kind, a.det)), serve) {
                    (Some((PartKind::Objects(o), k)), None) if d.placements.is_empty() => {
                        out.components.push(Component {
                            name: p.name.clone(),
                            class: o.class.clone(),
                            props: props(o),
                            count: times(p.det, count(k)),
                        })
                    }
                    (_, serve) => out.subtasks.push(SubTask {
                        family: d.name.clone(),
                        params: d.params.clone(),
                        copies: match p.det {
                            Determiner::N(n) => n,
                            _ => 1,
                        },
                        serve,
                        def: plan_of(d),
                    }),
                }
            }
        }
    }
    let component = |n: &str| out.components.iter().any(|c| c.name == n);
    let mut relations = vec![];
    for pl in &def.placements {
        if !component(&pl.tail) {
            continue;
        }
        for (h, _) in &pl.heads {
            if component(h) {
                relations.push(Relation {
                    x: h.clone(),
                    prep: pl.prep,
                    y: match pl.mode {
                        Tail::One => Target::Instance(pl.tail.clone()),
                        Tail::Any => Target::Any(pl.tail.clone()),
                    },
                });
            }
        }
    }
    out.relations = relations;
    out.root = def.anchor.clone().filter(|a| component(a));
    out
}
