//! The goal-condition checker: TEACh's progress check of a [`Definition`] on a
//! [`World`], rule for rule (docs/teach-rules.md states the rules in full).
//!
//! - Each part is checked on its own against every live object (in id order):
//!   one object may satisfy several parts.
//! - A part with determiner N (times the copies its parent asks for; a
//!   shareable part always 1) is satisfied when N objects meet all of its
//!   conditions. It has `k * N` goal conditions (`k` = 1 primary + its other
//!   conditions); the satisfied ones are `k` per satisfied object (at most N)
//!   plus the met conditions of the best unsatisfied candidates that fill the
//!   missing places. Candidates are objects that meet the primary condition
//!   (or are the whole object a missing slice would be cut from), ranked by
//!   met conditions, ties in id order. While a whole object whose other
//!   conditions hold could still be sliced, only one missing place is filled.
//! - A part "all" counts every object that meets its primary condition; it is
//!   left out of the task (no conditions, no verdict) when it is met and has
//!   nothing to report.
//! - A nested task with determiner N is checked with N copies asked of each of
//!   its parts; only the objects that satisfy its anchor completely take part in
//!   its parent's placements.
//! - A placement's objects are the satisfied objects and candidates of its
//!   parts (a nested task: its anchor's satisfied objects only). An object
//!   rests on a tail object when that object is anywhere in its chain of parent
//!   receptacles. With [`Tail::Any`] each placed head object counts one
//!   condition (no cap); with [`Tail::One`] the tail objects are tried in order
//!   and the first ones on which every head is complete win, else the best
//!   partial ones.
//! - A task succeeds when every reported subgoal succeeds. `satisfied` may
//!   exceed `total` (uncapped placements): metrics cap it, as TEACh's do.
//!
//! Invariants: the report depends only on the world (objects in id order); the
//! checker never mutates anything.

use super::definition::{
    Cond, Definition, Determiner, Flag, ObjectsPart, PartKind, Placement, Tail,
};
use super::{Class, Prep};
use crate::catalog::{Affordances, ObjectType};
use crate::world::{Liquid, Object, ObjectId, World};
use std::collections::BTreeMap;

/// The check of a whole definition.
#[derive(Clone, Debug, PartialEq)]
pub struct Report {
    /// Every reported subgoal succeeds.
    pub success: bool,
    /// Satisfied goal conditions (may exceed `total`).
    pub satisfied: u32,
    /// Goal conditions.
    pub total: u32,
    /// The subgoals in order: parts, then placements.
    pub subgoals: Vec<Subgoal>,
    /// The anchor part's satisfied objects (`None` without an anchor).
    pub anchor_satisfied: Option<Vec<ObjectId>>,
}

/// One part or placement of a checked definition.
#[derive(Clone, Debug, PartialEq)]
pub struct Subgoal {
    /// The part's name (a placement: its tail's name).
    pub part: String,
    /// What it is.
    pub kind: SubgoalKind,
    /// Whether it is met.
    pub success: bool,
    /// Satisfied goal conditions.
    pub satisfied: u32,
    /// Goal conditions.
    pub total: u32,
    /// What is done and what is still to do, on which objects.
    pub steps: Vec<Step>,
}

/// The kind of a subgoal.
#[derive(Clone, Debug, PartialEq)]
pub enum SubgoalKind {
    /// Objects with conditions.
    Objects(Class),
    /// A nested task (its name and parameters).
    Task(String, Vec<String>),
    /// A placement onto objects of this class.
    Placement(Prep, Class),
}

/// One step of a subgoal on one object.
#[derive(Clone, Debug, PartialEq)]
pub struct Step {
    /// Whether it is done.
    pub done: bool,
    /// The object it is about (for a slice still to cut: the whole object).
    pub object: ObjectId,
    /// The condition.
    pub need: Need,
    /// A placement's receptacle: the one the step counts towards (the tail
    /// with most heads already on it); `None` for other steps.
    pub into: Option<ObjectId>,
}

/// The condition a step is about.
#[derive(Clone, Debug, PartialEq)]
pub enum Need {
    /// The primary condition: an object of this class exists (a slice of this
    /// type is cut).
    Exists(Class),
    /// Another condition.
    Cond(Cond),
    /// The object rests on or in an object of this class.
    Placed(Prep, Class),
}

/// Whether object `o` (live, in `world`) meets `cond`.
pub fn cond_holds(world: &World, o: &Object, cond: Cond) -> bool {
    match cond {
        Cond::Is(f, v) => flag(world, o, f) == v,
        Cond::LastPlacedOn(want) => match (last_placed_on(world, o), want) {
            (Some(None), None) => true,
            (Some(Some(p)), Some(t)) => {
                let p = world.obj(p);
                Class::Type(t).matches(p.kind) || Class::Type(t).matches(class_kind(p))
            }
            _ => false,
        },
    }
}

/// The value of a boolean attribute of `o`.
pub fn flag(world: &World, o: &Object, f: Flag) -> bool {
    let s = &o.state;
    match f {
        Flag::Receptacle => o.kind.has(Affordances::RECEPTACLE),
        Flag::Dirty => s.dirty,
        Flag::Cooked => s.cooked,
        Flag::Boiled => s.boiled,
        Flag::FilledWithLiquid => s.liquid.is_some(),
        Flag::FilledWithCoffee => s.liquid == Some(Liquid::Coffee),
        Flag::Toggled => s.on,
        Flag::Open => s.open,
        Flag::PickedUp => world.agent.held == Some(o.id),
        Flag::Broken => s.broken,
        Flag::UsedUp => s.used_up,
    }
}

/// TEACh's "last parent receptacle": `None` when the agent never moved the
/// object; `Some(None)` while it is held; `Some(Some(r))` when the agent last
/// placed it (or what it was cut from) on or in `r`.
pub fn last_placed_on(world: &World, o: &Object) -> Option<Option<ObjectId>> {
    if world.agent.held == Some(o.id) {
        Some(None)
    } else if o.state.placed {
        o.parent.map(Some)
    } else {
        None
    }
}

/// The type whose classes an object has: a slice keeps those of what it was
/// cut from.
fn class_kind(o: &Object) -> ObjectType {
    o.kind.slice_source().unwrap_or(o.kind)
}

/// The primary condition of `part` on `o`.
fn primary(part: &ObjectsPart, o: &Object) -> bool {
    if part.by_type {
        matches!(part.class, Class::Type(t) if t.task_class() == o.kind.task_class())
    } else {
        part.class.matches(class_kind(o))
    }
}

/// `o` is the whole object that the part's missing slices would be cut from.
fn uncut_source(part: &ObjectsPart, o: &Object) -> bool {
    part.by_type && matches!(part.class, Class::Type(t) if t.slice_source() == Some(o.kind))
}

/// The part's slices are cut from something ("Sliced" products; cracked eggs
/// are not counted here).
fn is_sliced_product(part: &ObjectsPart) -> bool {
    matches!(part.class, Class::Type(t) if t.name().ends_with("Sliced"))
}

/// Met conditions of `o` in `part` as a bit set: bit 0 the primary condition,
/// bit `i + 1` condition `conds[i]`.
type Met = u32;

fn met(world: &World, part: &ObjectsPart, o: &Object, primary_met: bool) -> Met {
    let mut m = Met::from(primary_met);
    for (i, c) in part.conds.iter().enumerate() {
        if cond_holds(world, o, *c) {
            m |= 1 << (i + 1);
        }
    }
    m
}

/// Every condition of `part` met.
fn all(part: &ObjectsPart, m: Met) -> bool {
    m == (1 << (part.conds.len() + 1)) - 1
}

/// Every condition of `part` but the primary one met.
fn all_but_primary(part: &ObjectsPart, m: Met) -> bool {
    m | 1 == (1 << (part.conds.len() + 1)) - 1
}

/// What one objects part yields.
struct PartOut {
    sub: Subgoal,
    satisfied: Vec<ObjectId>,
    candidates: Vec<ObjectId>,
}

/// Steps of an objects part: for every described condition, a step per
/// candidate that misses it, else one done step on the first satisfied object
/// (or the first candidate).
fn part_steps(
    part: &ObjectsPart,
    problems: &[(ObjectId, Met)],
    representative: Option<ObjectId>,
) -> Vec<Step> {
    let mut keys: Vec<(usize, Need)> = Vec::new();
    if part.describe_primary {
        keys.push((0, Need::Exists(part.class.clone())));
    }
    if part.describe_conds {
        keys.extend(
            part.conds
                .iter()
                .enumerate()
                .map(|(i, c)| (i + 1, Need::Cond(*c))),
        );
    }
    let mut steps = Vec::new();
    for (i, need) in keys {
        let missing: Vec<ObjectId> = problems
            .iter()
            .filter(|(_, m)| m & (1 << i) == 0)
            .map(|(id, _)| *id)
            .collect();
        if missing.is_empty() {
            if let Some(r) = representative {
                steps.push(Step {
                    into: None,
                    done: true,
                    object: r,
                    need,
                });
            }
        } else {
            steps.extend(missing.into_iter().map(|object| Step {
                into: None,
                done: false,
                object,
                need: need.clone(),
            }));
        }
    }
    steps
}

/// A part asking for `n` objects.
fn check_n(world: &World, name: &str, part: &ObjectsPart, n: u32) -> PartOut {
    let n = if part.shareable { 1 } else { n };
    let mut satisfied: Vec<ObjectId> = Vec::new();
    // (id, met conditions), best first; equal scores keep id order.
    let mut cands: Vec<(ObjectId, Met)> = Vec::new();
    let mut done = false;
    let mut places = n;
    for o in world.live() {
        let p = primary(part, o);
        // Only objects that meet the primary condition, or whole objects a
        // missing slice could come from, are satisfied objects or candidates.
        if !p && (done || !uncut_source(part, o)) {
            continue;
        }
        let m = met(world, part, o, p);
        if all(part, m) {
            satisfied.push(o.id);
            done |= satisfied.len() as u32 >= n;
            continue;
        }
        if done {
            continue;
        }
        if all_but_primary(part, m) && is_sliced_product(part) {
            // One whole object still yields many slices.
            places = 1;
        }
        let score = m.count_ones();
        let at = cands
            .iter()
            .position(|(_, c)| score > c.count_ones())
            .unwrap_or(cands.len());
        cands.insert(at, (o.id, m));
    }
    let k = 1 + part.conds.len() as u32;
    let missing = (places as usize).saturating_sub(satisfied.len());
    let problems = &cands[..missing.min(cands.len())];
    let sat = k * n.min(satisfied.len() as u32)
        + problems.iter().map(|(_, m)| m.count_ones()).sum::<u32>();
    let representative = satisfied.first().or(cands.first().map(|c| &c.0)).copied();
    let sub = Subgoal {
        part: name.to_string(),
        kind: SubgoalKind::Objects(part.class.clone()),
        success: done,
        satisfied: sat,
        total: k * n,
        steps: part_steps(part, problems, representative),
    };
    PartOut {
        sub,
        satisfied,
        candidates: cands.into_iter().map(|c| c.0).collect(),
    }
}

/// A part asking for every object of its class.
fn check_all(world: &World, name: &str, part: &ObjectsPart) -> PartOut {
    let mut satisfied = Vec::new();
    let mut problems: Vec<(ObjectId, Met)> = Vec::new();
    for o in world.live() {
        if !primary(part, o) {
            continue;
        }
        let m = met(world, part, o, true);
        if all(part, m) {
            satisfied.push(o.id);
        } else {
            problems.push((o.id, m));
        }
    }
    let k = 1 + part.conds.len() as u32;
    let sat =
        k * satisfied.len() as u32 + problems.iter().map(|(_, m)| m.count_ones()).sum::<u32>();
    let sub = Subgoal {
        part: name.to_string(),
        kind: SubgoalKind::Objects(part.class.clone()),
        success: problems.is_empty(),
        satisfied: sat,
        total: k * (satisfied.len() + problems.len()) as u32,
        steps: part_steps(part, &problems, satisfied.first().copied()),
    };
    PartOut {
        sub,
        satisfied,
        candidates: problems.into_iter().map(|p| p.0).collect(),
    }
}

fn times(det: Determiner, n: u32) -> u32 {
    match det {
        Determiner::A | Determiner::All => n,
        Determiner::N(k) => n * k,
    }
}

/// Whether every shared part of `def` (a sink, a knife, a serving spot, the Y
/// of a "Put All"), nested ones included, has an object in `world` meeting all
/// of its conditions: no agent can make one, so a task lacking one can never
/// succeed.
pub fn shared_parts_available(def: &Definition, world: &World) -> bool {
    def.parts.iter().all(|p| match &p.kind {
        PartKind::Objects(o) if o.shareable => world.live().any(|x| {
            let pm = primary(o, x);
            pm && all(o, met(world, o, x, pm))
        }),
        PartKind::Objects(_) => true,
        PartKind::Task(d) => shared_parts_available(d, world),
    })
}

/// Checks `def` with `n` copies asked of each part.
pub fn check(def: &Definition, world: &World, n: u32) -> Report {
    check_until(def, world, n, false)
}

/// Whether `def` (`n` copies of each part) is met: [`check`]'s `success`,
/// stopping at the first unmet subgoal.
pub fn is_met(def: &Definition, world: &World, n: u32) -> bool {
    check_until(def, world, n, true).success
}

/// [`check`]; with `first_unmet`, it returns at the first unmet subgoal (a
/// report whose only meaningful field is `success`, then false).
fn check_until(def: &Definition, world: &World, n: u32, first_unmet: bool) -> Report {
    let unmet = || Report {
        success: false,
        satisfied: 0,
        total: 0,
        subgoals: Vec::new(),
        anchor_satisfied: None,
    };
    let mut subgoals = Vec::new();
    // Objects of each part that placements use: satisfied, then candidates.
    let mut objects: BTreeMap<&str, Vec<ObjectId>> = BTreeMap::new();
    let mut anchor_satisfied = None;
    for p in &def.parts {
        let is_anchor = def.anchor.as_deref() == Some(p.name.as_str());
        match (&p.kind, p.det) {
            (PartKind::Objects(o), Determiner::All) => {
                let out = check_all(world, &p.name, o);
                if first_unmet && !out.sub.success {
                    return unmet();
                }
                if !out.sub.success || !out.sub.steps.is_empty() {
                    subgoals.push(out.sub);
                }
                if is_anchor {
                    anchor_satisfied = Some(out.satisfied.clone());
                }
                objects.insert(&p.name, [out.satisfied, out.candidates].concat());
            }
            (PartKind::Objects(o), det) => {
                let out = check_n(world, &p.name, o, times(det, n));
                if first_unmet && !out.sub.success {
                    return unmet();
                }
                subgoals.push(out.sub);
                if is_anchor {
                    anchor_satisfied = Some(out.satisfied.clone());
                }
                objects.insert(&p.name, [out.satisfied, out.candidates].concat());
            }
            (PartKind::Task(d), det) => {
                let r = check_until(d, world, times(det, n), first_unmet);
                if first_unmet && !r.success {
                    return unmet();
                }
                let steps = r
                    .subgoals
                    .iter()
                    .flat_map(|s| s.steps.iter().filter(|st| !st.done).cloned())
                    .collect();
                subgoals.push(Subgoal {
                    part: p.name.clone(),
                    kind: SubgoalKind::Task(d.name.clone(), d.params.clone()),
                    success: r.success,
                    satisfied: r.satisfied,
                    total: r.total,
                    steps,
                });
                let sat = r.anchor_satisfied.unwrap_or_default();
                if is_anchor {
                    anchor_satisfied = Some(sat.clone());
                }
                objects.insert(&p.name, sat);
            }
        }
    }
    for pl in &def.placements {
        let sub = check_placement(def, pl, &objects, world, n);
        if first_unmet && !sub.success {
            return unmet();
        }
        subgoals.push(sub);
    }
    Report {
        success: subgoals.iter().all(|s| s.success),
        satisfied: subgoals.iter().map(|s| s.satisfied).sum(),
        total: subgoals.iter().map(|s| s.total).sum(),
        subgoals,
        anchor_satisfied,
    }
}

/// Whether `o` rests (anywhere up its chain of parents) on `tail`.
fn rests_on(world: &World, o: ObjectId, tail: ObjectId) -> bool {
    world.ancestors(o).any(|a| a == tail)
}

/// The class a placement's tail stands for (for reports).
fn tail_class(def: &Definition, tail: &str) -> Class {
    match def.part(tail).map(|p| &p.kind) {
        Some(PartKind::Objects(o)) => o.class.clone(),
        Some(PartKind::Task(d)) => d
            .anchor_objects()
            .map_or(Class::Type(ObjectType::CounterTop), |o| o.class.clone()),
        None => Class::Type(ObjectType::CounterTop),
    }
}

/// Status of the heads of a placement against one tail object.
struct HeadStatus {
    placed: Vec<ObjectId>,
    unplaced: Vec<ObjectId>,
    needed: u32,
}

fn check_placement(
    def: &Definition,
    pl: &Placement,
    objects: &BTreeMap<&str, Vec<ObjectId>>,
    world: &World,
    n: u32,
) -> Subgoal {
    let heads: Vec<(&[ObjectId], Determiner)> = pl
        .heads
        .iter()
        .map(|(h, d)| (objects.get(h.as_str()).map_or(&[][..], |v| v), *d))
        .collect();
    let total: u32 = heads
        .iter()
        .map(|(objs, d)| match d {
            Determiner::All => n * objs.len() as u32,
            d => times(*d, n),
        })
        .sum();
    let tails: &[ObjectId] = objects.get(pl.tail.as_str()).map_or(&[], |v| v);
    let class = tail_class(def, &pl.tail);
    let need = Need::Placed(pl.prep, class.clone());
    let mut sub = Subgoal {
        part: pl.tail.clone(),
        kind: SubgoalKind::Placement(pl.prep, class),
        success: false,
        satisfied: 0,
        total,
        steps: Vec::new(),
    };
    if tails.is_empty() {
        return sub;
    }
    let todo = |objs: &[ObjectId], into: ObjectId| -> Vec<Step> {
        objs.iter()
            .map(|&object| Step {
                done: false,
                object,
                need: need.clone(),
                into: Some(into),
            })
            .collect()
    };
    match pl.mode {
        Tail::Any => {
            // The tail with most heads on it already (the first on a tie).
            let on = |t: ObjectId| {
                heads
                    .iter()
                    .flat_map(|(objs, _)| objs.iter())
                    .filter(|&&o| rests_on(world, o, t))
                    .count()
            };
            let best = tails
                .iter()
                .copied()
                .fold(None::<(usize, ObjectId)>, |b, t| match b {
                    Some((k, _)) if k >= on(t) => b,
                    _ => Some((on(t), t)),
                })
                .map_or(tails[0], |(_, t)| t);
            let mut success = true;
            let mut all_placed = Vec::new();
            for (objs, det) in &heads {
                let (placed, unplaced): (Vec<ObjectId>, Vec<ObjectId>) = objs
                    .iter()
                    .partition(|&&o| tails.iter().any(|&t| rests_on(world, o, t)));
                sub.satisfied += placed.len() as u32;
                if *det == Determiner::All {
                    if !unplaced.is_empty() {
                        success = false;
                        sub.steps.extend(todo(&unplaced, best));
                    } else if let Some(&r) = placed.first() {
                        sub.steps.push(Step {
                            done: true,
                            object: r,
                            need: need.clone(),
                            into: None,
                        });
                    }
                } else {
                    let needed = times(*det, n) as usize;
                    if placed.len() < needed {
                        success = false;
                        let k = (needed - placed.len()).min(unplaced.len());
                        sub.steps.extend(todo(&unplaced[..k], best));
                    }
                }
                all_placed.extend(placed);
            }
            sub.success = success;
            if success && sub.steps.is_empty() {
                if let Some(&r) = all_placed.first() {
                    sub.steps.push(Step {
                        done: true,
                        object: r,
                        need,
                        into: None,
                    });
                }
            }
        }
        Tail::One => {
            let mut complete: Vec<Vec<HeadStatus>> = Vec::new();
            // (heads complete, places filled, statuses, tail), best first.
            let mut partial: Vec<(u32, u32, Vec<HeadStatus>, ObjectId)> = Vec::new();
            for &t in tails {
                let status: Vec<HeadStatus> = heads
                    .iter()
                    .map(|(objs, det)| {
                        let (placed, unplaced) = objs.iter().partition(|&&o| rests_on(world, o, t));
                        let needed = match det {
                            Determiner::All => objs.len() as u32,
                            Determiner::A => 1,
                            Determiner::N(k) => *k,
                        };
                        HeadStatus {
                            placed,
                            unplaced,
                            needed,
                        }
                    })
                    .collect();
                if status.iter().all(|h| h.placed.len() as u32 >= h.needed) {
                    complete.push(status);
                    if complete.len() as u32 >= n {
                        break;
                    }
                    continue;
                }
                let heads_done = status
                    .iter()
                    .filter(|h| h.placed.len() as u32 >= h.needed)
                    .count() as u32;
                let filled: u32 = status
                    .iter()
                    .map(|h| h.needed.min(h.placed.len() as u32))
                    .sum();
                let at = partial
                    .iter()
                    .position(|(hd, f, _, _)| heads_done > *hd || filled > *f)
                    .unwrap_or(partial.len());
                partial.insert(at, (heads_done, filled, status, t));
                partial.truncate((n as usize).saturating_sub(complete.len()));
            }
            let filled = |s: &[HeadStatus]| -> u32 {
                s.iter().map(|h| h.needed.min(h.placed.len() as u32)).sum()
            };
            sub.success = complete.len() as u32 >= n;
            sub.satisfied = complete.iter().map(|s| filled(s)).sum();
            let missing = (n as usize).saturating_sub(complete.len());
            for (_, _, s, t) in partial.iter().take(missing) {
                sub.satisfied += filled(s);
                for h in s {
                    let k = (h.needed as usize)
                        .saturating_sub(h.placed.len())
                        .min(h.unplaced.len());
                    sub.steps.extend(todo(&h.unplaced[..k], *t));
                }
            }
            if sub.success && sub.steps.is_empty() {
                if let Some(&r) = complete.iter().flatten().flat_map(|h| &h.placed).next() {
                    sub.steps.push(Step {
                        done: true,
                        object: r,
                        need,
                        into: None,
                    });
                }
            }
        }
    }
    sub
}
