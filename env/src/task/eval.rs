//! Goal-condition counting for a [`TaskDef`] on a [`World`]: the rule in the
//! [module docs](super), implemented as a deterministic greedy assignment.
//!
//! Invariants: satisfied <= total; the result depends only on the world's
//! objects (ids, types, states, parents), never on iteration order of a hash
//! map; each object fills at most one counted slot (objects of a
//! `Count::All` component are counted even if another slot took them, since
//! "all" means every one of them).

use super::{Class, Component, Count, Prep, Relation, Target, TaskDef, TaskError};
use crate::world::{Object, ObjectId, World};

/// A (satisfied, total) pair.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
struct Score {
    sat: u32,
    total: u32,
}

impl Score {
    fn add(&mut self, o: Score) {
        self.sat += o.sat;
        self.total += o.total;
    }
}

/// Checks the rules of the language: relations name existing components, an
/// `Instance` target has `Count::A` and is not itself placed on an instance,
/// a component is placed on at most one instance, the root exists, and
/// sub-tasks are valid.
pub fn validate(def: &TaskDef) -> Result<(), TaskError> {
    let bad = |m: String| Err(TaskError::Invalid(def.name.clone(), m));
    let comp = |n: &str| def.components.iter().find(|c| c.name == n);
    for r in &def.relations {
        if comp(&r.x).is_none() {
            return bad(format!("relation names no component {:?}", r.x));
        }
        match &r.y {
            Target::Instance(y) => match comp(y) {
                None => return bad(format!("relation names no component {y:?}")),
                Some(c) if c.count != Count::A => {
                    return bad(format!("instance target {y:?} must have count A"))
                }
                _ => {}
            },
            Target::Any(y) if comp(y).is_none() => {
                return bad(format!("relation names no component {y:?}"))
            }
            _ => {}
        }
    }
    for c in &def.components {
        let on_instances = def
            .relations
            .iter()
            .filter(|r| r.x == c.name && matches!(r.y, Target::Instance(_)))
            .count();
        if on_instances > 1 {
            return bad(format!("{:?} is placed on two instances", c.name));
        }
        if on_instances == 1 && is_anchor(def, &c.name) {
            return bad(format!("{:?} is both placed on and a target", c.name));
        }
    }
    if let Some(r) = &def.root {
        if comp(r).is_none() {
            return bad(format!("root names no component {r:?}"));
        }
    }
    def.subtasks.iter().try_for_each(|s| validate(&s.def))
}

fn is_anchor(def: &TaskDef, name: &str) -> bool {
    def.relations
        .iter()
        .any(|r| matches!(&r.y, Target::Instance(y) if y == name))
}

/// (satisfied, total) goal conditions of `def` in `world`.
pub fn goal_conditions(def: &TaskDef, world: &World) -> (u32, u32) {
    let mut used = vec![false; world.objects.len()];
    let s = eval_def(def, world, &mut used, None);
    (s.sat.min(s.total), s.total)
}

fn eval_def(def: &TaskDef, world: &World, used: &mut [bool], serve: Option<&Class>) -> Score {
    let mut rels: Vec<Relation> = def.relations.clone();
    if let (Some(root), Some(class)) = (&def.root, serve) {
        rels.push(Relation {
            x: root.clone(),
            prep: Prep::On,
            y: Target::Class(class.clone()),
        });
    }
    let mut score = Score::default();
    for c in &def.components {
        let placed_on_instance = rels
            .iter()
            .any(|r| r.x == c.name && matches!(r.y, Target::Instance(_)));
        if placed_on_instance {
            continue; // filled together with its instance
        }
        if is_anchor(def, &c.name) {
            score.add(eval_anchor(def, c, &rels, world, used));
        } else {
            let (s, picked) = fill(c, &rels, def, world, used, None);
            mark(used, &picked);
            score.add(s);
        }
    }
    for sub in &def.subtasks {
        for _ in 0..sub.copies {
            score.add(eval_def(
                &sub.def,
                world,
                used,
                sub.serve.as_ref().map(|(_, c)| c),
            ));
        }
    }
    score
}

fn mark(used: &mut [bool], ids: &[ObjectId]) {
    for id in ids {
        used[id.index()] = true;
    }
}

/// The anchor `c` (a `Count::A` instance target) and every component placed on it.
fn eval_anchor(
    def: &TaskDef,
    c: &Component,
    rels: &[Relation],
    world: &World,
    used: &mut [bool],
) -> Score {
    let tails: Vec<&Component> = def
        .components
        .iter()
        .filter(|t| {
            rels.iter()
                .any(|r| r.x == t.name && matches!(&r.y, Target::Instance(y) if *y == c.name))
        })
        .collect();
    let own_rels = relations_of(rels, &c.name);
    let k = 1 + c.props.len() as u32 + own_rels.len() as u32;
    // (score, anchor, objects picked) of the best candidate so far.
    let mut best: Option<(Score, Option<ObjectId>, Vec<ObjectId>)> = None;
    let mut try_anchor = |h: Option<&Object>, used: &[bool]| {
        let mut tmp = used.to_vec();
        let mut s = Score { sat: 0, total: k };
        let mut picked = Vec::new();
        if let Some(h) = h {
            s.sat = obj_score(h, c, &own_rels, def, world, None);
            tmp[h.id.index()] = true;
            picked.push(h.id);
        }
        for t in &tails {
            let (ts, tp) = fill(
                t,
                rels,
                def,
                world,
                &tmp,
                h.map(|h| (c.name.as_str(), h.id)),
            );
            mark(&mut tmp, &tp);
            picked.extend(tp);
            s.add(ts);
        }
        if best.as_ref().is_none_or(|b| s.sat > b.0.sat) {
            best = Some((s, h.map(|h| h.id), picked));
        }
    };
    let cands: Vec<&Object> = candidates(c, world, used).collect();
    if cands.is_empty() {
        try_anchor(None, used);
    }
    for h in cands {
        try_anchor(Some(h), used);
    }
    match best {
        Some((s, _, picked)) => {
            mark(used, &picked);
            s
        }
        None => Score::default(),
    }
}

fn relations_of<'a>(rels: &'a [Relation], name: &str) -> Vec<&'a Relation> {
    rels.iter().filter(|r| r.x == name).collect()
}

/// Live objects of the component's class, in id order (not yet used, unless "all").
fn candidates<'a>(
    c: &'a Component,
    world: &'a World,
    used: &'a [bool],
) -> impl Iterator<Item = &'a Object> + 'a {
    world
        .live()
        .filter(move |o| c.class.matches(o.kind) && (c.count == Count::All || !used[o.id.index()]))
}

/// Fills the slots of component `c`: the best `n` candidates (or all of the class).
fn fill(
    c: &Component,
    rels: &[Relation],
    def: &TaskDef,
    world: &World,
    used: &[bool],
    anchor: Option<(&str, ObjectId)>,
) -> (Score, Vec<ObjectId>) {
    let own = relations_of(rels, &c.name);
    let k = 1 + c.props.len() as u32 + own.len() as u32;
    let mut scored: Vec<(u32, ObjectId)> = candidates(c, world, used)
        .map(|o| (obj_score(o, c, &own, def, world, anchor), o.id))
        .collect();
    let n = match c.count {
        Count::A => 1,
        Count::N(n) => n as usize,
        Count::All => scored.len(),
    };
    // Best first; ties to the lower id (ids are unique, so the order is total).
    scored.sort_by(|a, b| b.0.cmp(&a.0).then(a.1.cmp(&b.1)));
    scored.truncate(n);
    let s = Score {
        sat: scored.iter().map(|x| x.0).sum(),
        total: k * n as u32,
    };
    (s, scored.into_iter().map(|x| x.1).collect())
}

/// Satisfied conditions of `o` in a slot of `c`: its class (1), its properties,
/// and the relations it carries.
fn obj_score(
    o: &Object,
    c: &Component,
    rels: &[&Relation],
    def: &TaskDef,
    world: &World,
    anchor: Option<(&str, ObjectId)>,
) -> u32 {
    let props = c.props.iter().filter(|p| p.holds(o)).count() as u32;
    let on = rels
        .iter()
        .filter(|r| {
            let Some(p) = o.parent.map(|p| world.obj(p)).filter(|p| p.alive) else {
                return false;
            };
            match &r.y {
                Target::Instance(y) => anchor.is_some_and(|(n, h)| n == y && h == p.id),
                Target::Class(cl) => cl.matches(p.kind),
                Target::Any(y) => def
                    .components
                    .iter()
                    .find(|t| t.name == *y)
                    .is_some_and(|t| t.class.matches(p.kind) && t.props.iter().all(|q| q.holds(p))),
            }
        })
        .count() as u32;
    1 + props + on
}
