//! Goal-condition counting for a [`TaskDef`] on a [`World`]: the rule in the
//! [module docs](super), implemented as a deterministic greedy assignment, and
//! the assignment itself per slot ([`slots`]: chosen object, unmet conditions).
//!
//! Invariants: satisfied <= total; the result depends only on the world's
//! objects (ids, types, states, parents), never on iteration order of a hash
//! map; each object fills at most one counted slot (objects of a
//! `Count::All` component are counted even if another slot took them, since
//! "all" means every one of them).

use super::{Class, Component, Count, Prep, Prop, Relation, Target, TaskDef, TaskError};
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
    let s = eval_def(def, world, &mut used, None, &mut None);
    (s.sat.min(s.total), s.total)
}

/// One slot of a component as the evaluator filled it: the chosen object (or
/// none when no candidate was left) and which of its conditions are unmet.
#[derive(Clone, Debug, PartialEq)]
pub struct Slot {
    /// Sub-task path from the top task down: (index in `subtasks`, copy index)
    /// per level; empty for the task's own components.
    pub path: Vec<(usize, u32)>,
    /// The component's name.
    pub component: String,
    /// The component's class.
    pub class: Class,
    /// The chosen object, if any candidate was left.
    pub object: Option<ObjectId>,
    /// The component's required properties, each with whether the object has it
    /// (false for every one when `object` is `None`).
    pub props: Vec<(Prop, bool)>,
    /// The component's relations (a sub-task's serving relation included), each
    /// with whether the object satisfies it.
    pub relations: Vec<(Relation, bool)>,
}

/// The slots of `def` in `world`, in evaluation order, chosen by exactly the
/// assignment [`goal_conditions`] counts (a `Count::N(n)` component always has
/// `n` slots, a `Count::All` component one per live object of its class).
pub fn slots(def: &TaskDef, world: &World) -> Vec<Slot> {
    let mut used = vec![false; world.objects.len()];
    let mut rec = Some(Recorder {
        path: Vec::new(),
        out: Vec::new(),
    });
    eval_def(def, world, &mut used, None, &mut rec);
    rec.map(|r| r.out).unwrap_or_default()
}

/// Collects [`Slot`]s while evaluating.
struct Recorder {
    path: Vec<(usize, u32)>,
    out: Vec<Slot>,
}

impl Recorder {
    /// Records the slots of `c`: `ids` then empty slots up to `n`.
    #[allow(clippy::too_many_arguments)]
    fn record(
        &mut self,
        c: &Component,
        n: usize,
        ids: &[ObjectId],
        rels: &[Relation],
        def: &TaskDef,
        world: &World,
        anchor: Option<(&str, ObjectId)>,
    ) {
        let own = relations_of(rels, &c.name);
        for k in 0..n.max(ids.len()) {
            let o = ids.get(k).map(|id| world.obj(*id));
            self.out.push(Slot {
                path: self.path.clone(),
                component: c.name.clone(),
                class: c.class.clone(),
                object: o.map(|o| o.id),
                props: c
                    .props
                    .iter()
                    .map(|p| (*p, o.is_some_and(|o| p.holds(o))))
                    .collect(),
                relations: own
                    .iter()
                    .map(|r| {
                        let met = o.is_some_and(|o| rel_holds(o, r, def, world, anchor));
                        ((*r).clone(), met)
                    })
                    .collect(),
            });
        }
    }
}

fn slot_count(c: &Component, picked: usize) -> usize {
    match c.count {
        Count::A => 1,
        Count::N(n) => n as usize,
        Count::All => picked,
    }
}

fn eval_def(
    def: &TaskDef,
    world: &World,
    used: &mut [bool],
    serve: Option<&Class>,
    rec: &mut Option<Recorder>,
) -> Score {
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
            score.add(eval_anchor(def, c, &rels, world, used, rec));
        } else {
            let (s, picked) = fill(c, &rels, def, world, used, None);
            if let Some(r) = rec.as_mut() {
                r.record(
                    c,
                    slot_count(c, picked.len()),
                    &picked,
                    &rels,
                    def,
                    world,
                    None,
                );
            }
            mark(used, &picked);
            score.add(s);
        }
    }
    for (i, sub) in def.subtasks.iter().enumerate() {
        for copy in 0..sub.copies {
            if let Some(r) = rec.as_mut() {
                r.path.push((i, copy));
            }
            score.add(eval_def(
                &sub.def,
                world,
                used,
                sub.serve.as_ref().map(|(_, c)| c),
                rec,
            ));
            if let Some(r) = rec.as_mut() {
                r.path.pop();
            }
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
    rec: &mut Option<Recorder>,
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
    // (score, anchor, objects picked, tail picks) of the best candidate so far.
    type Best = (Score, Option<ObjectId>, Vec<ObjectId>, Vec<Vec<ObjectId>>);
    let mut best: Option<Best> = None;
    let mut try_anchor = |h: Option<&Object>, used: &[bool]| {
        let mut tmp = used.to_vec();
        let mut s = Score { sat: 0, total: k };
        let mut picked = Vec::new();
        let mut groups = Vec::new();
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
            picked.extend(tp.iter().copied());
            groups.push(tp);
            s.add(ts);
        }
        if best.as_ref().is_none_or(|b| s.sat > b.0.sat) {
            best = Some((s, h.map(|h| h.id), picked, groups));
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
        Some((s, h, picked, groups)) => {
            if let Some(r) = rec.as_mut() {
                let hid: Vec<ObjectId> = h.into_iter().collect();
                r.record(c, 1, &hid, rels, def, world, None);
                let anchor = h.map(|h| (c.name.as_str(), h));
                for (t, g) in tails.iter().zip(&groups) {
                    r.record(t, slot_count(t, g.len()), g, rels, def, world, anchor);
                }
            }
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
        .filter(|r| rel_holds(o, r, def, world, anchor))
        .count() as u32;
    1 + props + on
}

/// Whether `o` rests directly on or in the target of `r`.
fn rel_holds(
    o: &Object,
    r: &Relation,
    def: &TaskDef,
    world: &World,
    anchor: Option<(&str, ObjectId)>,
) -> bool {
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
}
