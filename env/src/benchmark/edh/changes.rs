//! The changes of a reference segment and which of them contribute to the task.

use super::expect::{Change, Expectation, FLAGS};
use crate::catalog::ObjectType;
use crate::task::check;
use crate::task::Class;
use crate::task::{Cond, Definition, Part, PartKind};
use crate::world::{Object, ObjectId, World};
use std::collections::BTreeMap;

/// A (type, property, value) the task's definition checks.
enum Fact {
    /// Objects of the class meet the condition.
    Has(Class, bool, Cond),
    /// A slice of this type exists.
    Cut(ObjectType),
    /// Objects of the head class rest on objects of the tail class.
    Placed((Class, bool), (Class, bool)),
}

/// Whether objects of type `t` are in `class` (by type, or by class membership,
/// where a slice belongs to the classes of what it was cut from).
fn type_in(class: &Class, by_type: bool, t: ObjectType) -> bool {
    if by_type {
        matches!(class, Class::Type(c) if c.task_class() == t.task_class())
    } else {
        class.matches(t.slice_source().unwrap_or(t))
    }
}

fn part_class(p: &Part) -> Option<(Class, bool)> {
    match &p.kind {
        PartKind::Objects(o) => Some((o.class.clone(), o.by_type)),
        PartKind::Task(d) => d.anchor_objects().map(|o| (o.class.clone(), o.by_type)),
    }
}

fn facts(def: &Definition, out: &mut Vec<Fact>) {
    for p in &def.parts {
        match &p.kind {
            PartKind::Objects(o) if !o.shareable => {
                if let Class::Type(t) = o.class {
                    if o.by_type && t.slice_source().is_some() {
                        out.push(Fact::Cut(t));
                    }
                }
                out.extend(
                    o.conds
                        .iter()
                        .map(|c| Fact::Has(o.class.clone(), o.by_type, *c)),
                );
            }
            PartKind::Objects(_) => {}
            PartKind::Task(d) => facts(d, out),
        }
    }
    for pl in &def.placements {
        let Some(tail) = def.part(&pl.tail).and_then(part_class) else {
            continue;
        };
        for (h, _) in &pl.heads {
            if let Some(head) = def.part(h).and_then(part_class) {
                out.push(Fact::Placed(head, tail.clone()));
            }
        }
    }
}

/// Whether a change of an object of type `t` contributes to the task of `def`:
/// the task checks that property with that value on objects of that type (a
/// slice it asks for was cut; an object it places went onto the kind of
/// receptacle it asks for).
pub fn contributes(def: &Definition, t: ObjectType, change: Change) -> bool {
    let mut fs = Vec::new();
    facts(def, &mut fs);
    fs.iter().any(|f| match (f, change) {
        (Fact::Cut(p), Change::Cut) => *p == t,
        (Fact::Placed((hc, hb), (tc, tb)), Change::LastPlacedOn(Some(r))) => {
            type_in(hc, *hb, t) && type_in(tc, *tb, r)
        }
        (Fact::Has(c, b, cond), ch) => ch.cond() == Some(*cond) && type_in(c, *b, t),
        _ => false,
    })
}

/// TEACh's "last parent receptacle" of an object, by id (see [`check::last_placed_on`]).
fn placed_on(w: &World, o: &Object) -> Option<Option<ObjectId>> {
    check::last_placed_on(w, o)
}

/// Every change of a live object between world `a` (the segment's start) and
/// world `b` (its end), as (object type, change), objects in id order. A slice
/// cut during the segment is compared with what it was cut from. A property
/// that TEACh derives from another is recorded once: a boiling as boiled (not
/// also cooked), coffee as coffee (not also as a liquid).
pub fn changes(a: &World, b: &World) -> Vec<(ObjectType, Change)> {
    let mut out = Vec::new();
    for o in b.live() {
        let alive_in_a = |id: ObjectId| a.objects.get(id.index()).filter(|x| x.alive);
        let (base, cut) = match alive_in_a(o.id) {
            Some(x) => (x, false),
            None => match o.source.and_then(alive_in_a) {
                Some(x) => (x, true),
                None => continue,
            },
        };
        let mut ch = Vec::new();
        if cut {
            ch.push(Change::Cut);
        }
        for f in FLAGS {
            let v = check::flag(b, o, f);
            if check::flag(a, base, f) != v {
                ch.push(Change::of_flag(f, v));
            }
        }
        if ch.iter().any(|c| matches!(c, Change::Boiled(_))) {
            ch.retain(|c| !matches!(c, Change::Cooked(_)));
        }
        if ch.iter().any(|c| matches!(c, Change::FilledWithCoffee(_))) {
            ch.retain(|c| !matches!(c, Change::FilledWithLiquid(_)));
        }
        let now = placed_on(b, o);
        if now != placed_on(a, base) {
            if let Some(p) = now {
                ch.push(Change::LastPlacedOn(p.map(|p| b.obj(p).kind.task_class())));
            }
        }
        out.extend(ch.into_iter().map(|c| (o.kind, c)));
    }
    out
}

/// The expectations of a reference segment from world `a` to world `b`: its
/// changes that contribute to the task of `def`, counted per (type, change).
pub fn expectations(a: &World, b: &World, def: &Definition) -> Vec<Expectation> {
    let mut counts: BTreeMap<(ObjectType, Change), u32> = BTreeMap::new();
    for (t, c) in changes(a, b) {
        if contributes(def, t, c) {
            *counts.entry((t, c)).or_default() += 1;
        }
    }
    counts
        .into_iter()
        .map(|((object_type, change), count)| Expectation {
            object_type,
            change,
            count,
        })
        .collect()
}
