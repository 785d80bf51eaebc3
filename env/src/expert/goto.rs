//! Going to a target: choose the cheapest pose and pitch (motions + looks) from
//! which the target shows usable pixels, walk there with real motions, replanning
//! with the failed transition forbidden when a move fails, then pitch the camera.
//!
//! The choice scans reachable poses in breadth-first order; a pose is checked only
//! when it passes the geometric prefilter (box within reach, in front), and the
//! scan stops once no farther pose can be cheaper than the best found. Renders are
//! capped at [`MAX_RENDERS`] per choice (after a pose has been found).

use super::nav::{grid_pose, Search};
use super::view::{prefilter, shows_usable_at, usable_pixels, Pixel, PITCHES};
use super::{human, step, Expert, Reason};
use crate::action::{Action, ActionKind};
use crate::geom::Pose;
use crate::sim::Sim;
use crate::world::ObjectId;
use std::collections::BTreeSet;

/// Renders per pose choice after which the best pose so far is taken.
const MAX_RENDERS: usize = 300;
/// Renders after which the search gives up when nothing was found.
const GIVE_UP_RENDERS: usize = 3000;
/// Replans per goto (each after a failed move or a pose that turned out blind).
const REPLANS: usize = 24;
/// Detours per goto at most (human-like mode).
const MAX_DETOURS: usize = 2;
/// Fewest usable pixels a chosen pose must show.
pub const MIN_PIXELS: usize = 3;

/// A chosen destination: the motions to it, the pose and the pitch.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Choice {
    /// The motions from the agent's pose to `pose` (turns, moves and strafes).
    pub path: Vec<ActionKind>,
    /// The destination pose.
    pub pose: Pose,
    /// The camera pitch to take there (reached with Look Up / Look Down).
    pub pitch: i16,
}

/// The nearest view of `target` (counted in actions, looks included) from the
/// agent's current pose: where the target shows usable pixels within reach, and,
/// with `lift`, from where it can be picked up without collision. `None` if no
/// reachable pose shows it. This is the pose a commander's SelectOid points at.
pub fn nearest_view(sim: &Sim, target: ObjectId, lift: bool) -> Option<Choice> {
    choose(sim, target, lift, &BTreeSet::new(), &BTreeSet::new())
}

/// Whether picking `target` up from `pose` would collide: its box lifted to the
/// carry point hits something other than itself and its containers (the test
/// `interact::pickup` makes).
fn lift_collides(sim: &Sim, pose: Pose, target: ObjectId) -> bool {
    let w = sim.world();
    let c = w.agent.moved_to(pose).carry_point();
    let s = w.obj(target).size;
    let b = crate::geom::Aabb {
        min: crate::geom::Vec3::new(c.x - s.x * 0.5, c.y, c.z - s.z * 0.5),
        max: crate::geom::Vec3::new(c.x + s.x * 0.5, c.y + s.y, c.z + s.z * 0.5),
    };
    let mut ignore = vec![target];
    let mut up = w.obj(target).parent;
    while let Some(p) = up {
        if ignore.len() > w.objects.len() {
            break;
        }
        ignore.push(p);
        up = w.obj(p).parent;
    }
    sim.physics().box_collides(w, &b, &ignore)
}

/// The cheapest pose and pitch showing `target`, avoiding `forbidden` motions and
/// `bad` views (and, for a Pickup, poses from which lifting it would collide).
fn choose(
    sim: &Sim,
    target: ObjectId,
    lift: bool,
    forbidden: &BTreeSet<(Pose, ActionKind)>,
    bad: &BTreeSet<(Pose, i16)>,
) -> Option<Choice> {
    let mut s = Search::start(sim);
    let world = sim.world();
    let cur = world.agent.pitch;
    let c = world.obj(target).center();
    let mut best: Option<(u32, Pose, i16)> = None;
    let mut renders = 0;
    while let Some(pose) = s.next(sim, forbidden) {
        let p = &pose;
        let d = s.dist(*p);
        if best.is_some_and(|(b, _, _)| d >= b) {
            break;
        }
        if renders >= MAX_RENDERS && best.is_some() || renders >= GIVE_UP_RENDERS {
            break;
        }
        if !prefilter(world, *p, target) || lift && lift_collides(sim, *p, target) {
            continue;
        }
        // The pitch that centres the target breaks ties between equally cheap pitches.
        let horiz =
            ((c.x - p.gx as f32 * 0.25).powi(2) + (c.z - p.gz as f32 * 0.25).powi(2)).sqrt();
        let ideal = (crate::world::CAMERA_HEIGHT - c.y)
            .atan2(horiz)
            .to_degrees();
        let mut pitches = PITCHES;
        pitches.sort_by(|a, b| {
            let ca = (a - cur).abs();
            let cb = (b - cur).abs();
            ca.cmp(&cb).then(
                (*a as f32 - ideal)
                    .abs()
                    .total_cmp(&(*b as f32 - ideal).abs()),
            )
        });
        for pitch in pitches {
            let cost = d + (pitch - cur).unsigned_abs() as u32 / 30;
            if best.is_some_and(|(b, _, _)| cost >= b) || bad.contains(&(*p, pitch)) {
                continue;
            }
            renders += 1;
            if shows_usable_at(sim, *p, pitch, target, MIN_PIXELS) {
                best = Some((cost, *p, pitch));
                break;
            }
        }
    }
    best.map(|(_, pose, pitch)| Choice {
        path: s.path(pose),
        pose,
        pitch,
    })
}

impl Expert {
    /// Goes to a pose that shows `target` within reach (and, with `lift`, from
    /// which it can be picked up); returns its usable pixels there.
    pub(super) fn goto(
        &mut self,
        sim: &mut Sim,
        target: ObjectId,
        lift: bool,
        bad: &mut BTreeSet<(Pose, i16)>,
        log: &mut Vec<crate::sim::StepResult>,
    ) -> Result<Vec<Pixel>, Reason> {
        let mut forbidden: BTreeSet<(Pose, ActionKind)> = BTreeSet::new();
        if self.human() {
            human::wander(self, sim, log)?;
        }
        // Detours (human-like mode) replan too, but do not count as failed plans.
        let (mut replans, mut detours) = (0, 0);
        while replans < REPLANS {
            replans += 1;
            let choice = choose(sim, target, lift, &forbidden, bad).ok_or(Reason::Unreachable)?;
            let mut ok = true;
            for m in &choice.path {
                let may_detour = detours < MAX_DETOURS;
                if self.human() && human::fidget(self, sim, *m, may_detour, log)? {
                    (ok, detours, replans) = (false, detours + 1, replans - 1);
                    break;
                }
                let from = grid_pose(&sim.world().agent);
                let r = step(sim, Action::motion(*m), log)?;
                if !r.success {
                    forbidden.insert((from, *m));
                    ok = false;
                    break;
                }
            }
            if !ok {
                continue;
            }
            debug_assert_eq!(grid_pose(&sim.world().agent), choice.pose);
            while sim.world().agent.pitch != choice.pitch {
                let down = sim.world().agent.pitch < choice.pitch;
                let kind = if down {
                    ActionKind::LookDown
                } else {
                    ActionKind::LookUp
                };
                if !step(sim, Action::motion(kind), log)?.success {
                    break;
                }
            }
            if self.human() {
                human::pause(self, sim, log)?;
            }
            let a = sim.world().agent;
            let px = usable_pixels(sim.world(), &a, target);
            if !px.is_empty() {
                return Ok(px);
            }
            bad.insert((grid_pose(&a), a.pitch));
        }
        Err(Reason::Unreachable)
    }
}
