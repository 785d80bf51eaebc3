//! The expert: a planner with full state access that executes symbolic steps
//! ([`Step`]) with the follower's real actions and real image points, through
//! [`Sim::step`] only (it never edits the world).
//!
//! Each step navigates (breadth-first search over grid cell and heading, see
//! [`nav`]) to the nearest pose, counted in actions including the Look Up / Look
//! Down needed, from which the target shows usable pixels (on it and within
//! reach, see [`view`]), then clicks the usable pixel nearest their centroid
//! and checks `success && target == Some(id)`. For a Pickup, poses from which
//! lifting the object would collide are skipped. Moves that fail are forbidden
//! and the path is replanned; interactions that fail for geometric reasons are
//! retried at other pixels or other poses a bounded number of times.
//! [`nearest_view`] exposes the pose choice (what a commander's SelectOid needs).
//!
//! [`Mode::HumanLike`] adds seeded detours, pauses and harmless failed actions
//! (module `human`) so trajectories are as long as people's (about 2.4 times
//! the shortest on the test sets); [`Mode::Shortest`] adds nothing. Invariant: the same world, steps and mode give the same actions.
//!
//! [`plan`] turns symbolic goals (pick and place, slice, clean, cook, ...) into
//! steps using the full state.

mod goto;
pub use goto::{nearest_view, Choice};
mod human;
pub mod nav;
pub mod plan;
#[cfg(test)]
mod reach_tests;
#[cfg(test)]
mod tests;
pub mod view;

pub use plan::{
    plan_boil_microwave, plan_boil_stove, plan_clean, plan_clean_cleared, plan_clean_in,
    plan_coffee, plan_cook, plan_cook_stove, plan_fill, plan_hold, plan_pick_and_place,
    plan_repack, plan_slice, plan_toast, plan_water,
};

use crate::action::{Action, ActionKind, Failure};
use crate::geom::Pose;
use crate::sim::{Sim, StepResult};
use crate::world::ObjectId;
use nav::grid_pose;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use std::collections::BTreeSet;

/// One symbolic step of a plan.
#[derive(
    Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, serde::Serialize, serde::Deserialize,
)]
pub enum Step {
    /// Go to a pose from which the object is in view and in reach (a hidden
    /// object: its outermost closed container).
    Goto(ObjectId),
    /// Pick the object up.
    Pickup(ObjectId),
    /// Place the held object on or in this receptacle.
    Place(ObjectId),
    /// Put the held object down on this surface (a counter, a table), or, when
    /// it is full, on the nearest other surface of its kind that takes it.
    PutDown(ObjectId),
    /// Open it.
    Open(ObjectId),
    /// Close it.
    Close(ObjectId),
    /// Switch it on.
    ToggleOn(ObjectId),
    /// Switch it off.
    ToggleOff(ObjectId),
    /// Slice it (a knife must be held).
    Slice(ObjectId),
    /// Pour the held liquid into it.
    Pour(ObjectId),
}

impl Step {
    /// The object the step is about.
    pub fn target(self) -> ObjectId {
        match self {
            Step::Goto(t)
            | Step::Pickup(t)
            | Step::Place(t)
            | Step::PutDown(t)
            | Step::Open(t)
            | Step::Close(t)
            | Step::ToggleOn(t)
            | Step::ToggleOff(t)
            | Step::Slice(t)
            | Step::Pour(t) => t,
        }
    }
    /// The interaction the step ends with (None for Goto).
    pub fn action(self) -> Option<ActionKind> {
        match self {
            Step::Goto(_) => None,
            Step::Pickup(_) => Some(ActionKind::Pickup),
            Step::Place(_) | Step::PutDown(_) => Some(ActionKind::Place),
            Step::Open(_) => Some(ActionKind::Open),
            Step::Close(_) => Some(ActionKind::Close),
            Step::ToggleOn(_) => Some(ActionKind::ToggleOn),
            Step::ToggleOff(_) => Some(ActionKind::ToggleOff),
            Step::Slice(_) => Some(ActionKind::Slice),
            Step::Pour(_) => Some(ActionKind::Pour),
        }
    }
}

/// How the expert moves.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Mode {
    /// Shortest paths and no wasted actions.
    Shortest,
    /// Shortest paths plus seeded detours, pauses and occasional failed actions.
    HumanLike {
        /// Seed of the perturbations.
        seed: u64,
    },
}

/// Why a step could not be done.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum Reason {
    /// The object no longer exists (sliced, or an id out of range).
    #[error("the object does not exist (sliced or never created)")]
    Gone,
    /// The object is inside a closed container; the plan must open it first.
    #[error("the object is hidden inside the closed container {0:?}; open it first")]
    Hidden(ObjectId),
    /// The object lacks the affordance in its current state (e.g. Open of an open fridge).
    #[error("the object does not afford {0:?} in its current state")]
    NotAfforded(ActionKind),
    /// No reachable pose shows the object within reach.
    #[error("no reachable pose shows the object within reach")]
    Unreachable,
    /// The simulator refused the action for a reason retrying cannot fix.
    #[error("the action failed: {0:?}")]
    Failed(Failure),
    /// Retries at other pixels and poses all failed; the last failure.
    #[error("gave up after retries; last failure {0:?}")]
    GaveUp(Option<Failure>),
    /// The action succeeded on another object than the target.
    #[error("the action acted on {0:?} instead of the target")]
    WrongTarget(Option<ObjectId>),
    /// The episode ended (step or failure limit).
    #[error("the episode is over")]
    EpisodeOver,
}

/// A step that failed: which one, why, and every action taken up to the failure.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("step {index} ({step:?}) failed: {reason}")]
pub struct ExpertError {
    /// Index of the failed step in the plan.
    pub index: usize,
    /// The failed step.
    pub step: Step,
    /// Why it failed.
    pub reason: Reason,
    /// Every action taken (including those of earlier steps).
    pub results: Vec<StepResult>,
}

/// The expert executor.
#[derive(Clone, Debug)]
pub struct Expert {
    mode: Mode,
    rng: ChaCha8Rng,
}

/// Interaction attempts (each at a fresh pose) before giving up.
const ATTEMPTS: usize = 4;
/// Pixels tried per pose.
const PIXELS_PER_POSE: usize = 3;

impl Expert {
    /// An expert in `mode`.
    pub fn new(mode: Mode) -> Expert {
        let seed = match mode {
            Mode::Shortest => 0,
            Mode::HumanLike { seed } => seed,
        };
        Expert {
            mode,
            rng: ChaCha8Rng::seed_from_u64(seed),
        }
    }
    /// Its mode.
    pub fn mode(&self) -> Mode {
        self.mode
    }
    fn human(&self) -> bool {
        matches!(self.mode, Mode::HumanLike { .. })
    }

    /// Executes `steps` in order; returns every action's result.
    pub fn run(&mut self, sim: &mut Sim, steps: &[Step]) -> Result<Vec<StepResult>, ExpertError> {
        let mut log = Vec::new();
        for (index, step) in steps.iter().enumerate() {
            if let Err(reason) = self.exec(sim, *step, &mut log) {
                return Err(ExpertError {
                    index,
                    step: *step,
                    reason,
                    results: log,
                });
            }
        }
        Ok(log)
    }

    /// Executes one step.
    fn exec(&mut self, sim: &mut Sim, step: Step, log: &mut Vec<StepResult>) -> Result<(), Reason> {
        let t = step.target();
        if sim.world().objects.get(t.index()).is_none_or(|o| !o.alive) {
            return Err(Reason::Gone);
        }
        match step.action() {
            None => {
                let goal = outermost_closed(sim, t).unwrap_or(t);
                self.goto(sim, goal, false, &mut BTreeSet::new(), log)
                    .map(|_| ())
            }
            Some(_) if matches!(step, Step::PutDown(_)) => self.put_down(sim, t, log),
            Some(kind) => self.interact(sim, kind, t, log),
        }
    }

    /// Puts the held object down on surface `t`, or, when `t` is full, on the
    /// nearest of (at most three) other surfaces of its kind that takes it.
    fn put_down(
        &mut self,
        sim: &mut Sim,
        t: ObjectId,
        log: &mut Vec<StepResult>,
    ) -> Result<(), Reason> {
        let full = Reason::Failed(Failure::ReceptacleFull);
        match self.interact(sim, ActionKind::Place, t, log) {
            Err(e) if e == full => {}
            r => return r,
        }
        let (kind, here) = (sim.world().obj(t).kind, sim.world().agent.position());
        let mut others: Vec<(f32, ObjectId)> = sim
            .world()
            .live()
            .filter(|o| o.kind == kind && o.id != t)
            .map(|o| (o.center().distance_xz(here), o.id))
            .collect();
        others.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        let mut last = full;
        for (_, o) in others.into_iter().take(3) {
            match self.interact(sim, ActionKind::Place, o, log) {
                Err(Reason::EpisodeOver) => return Err(Reason::EpisodeOver),
                Err(e) => last = e,
                ok => return ok,
            }
        }
        Err(last)
    }

    /// Navigates to `t` and applies interaction `kind` to it.
    fn interact(
        &mut self,
        sim: &mut Sim,
        kind: ActionKind,
        t: ObjectId,
        log: &mut Vec<StepResult>,
    ) -> Result<(), Reason> {
        if let Some(c) = outermost_closed(sim, t) {
            return Err(Reason::Hidden(c));
        }
        if !sim.affords(kind, t) {
            return Err(Reason::NotAfforded(kind));
        }
        let mut bad: BTreeSet<(Pose, i16)> = BTreeSet::new();
        let mut last = None;
        for _ in 0..ATTEMPTS {
            let lift = kind == ActionKind::Pickup;
            let pixels = self.goto(sim, t, lift, &mut bad, log)?;
            let a = sim.world().agent;
            if self.human() {
                human::wrong_click(self, sim, kind, &pixels, log)?;
            }
            let order = view::click_order(
                sim.world(),
                t,
                kind == ActionKind::Place,
                &pixels,
                PIXELS_PER_POSE,
            );
            for p in order {
                let [x, y] = p.point();
                let r = step(sim, Action::at(kind, x, y), log)?;
                if r.success {
                    return if r.target == Some(t) {
                        Ok(())
                    } else {
                        Err(Reason::WrongTarget(r.target))
                    };
                }
                last = r.failure;
                match r.failure {
                    // Another pixel may resolve differently or hit nearer.
                    Some(Failure::TooFar | Failure::NoTarget | Failure::InvalidPlacePosition) => {}
                    // Depends on the pose, not the pixel.
                    Some(Failure::PickupCollision) => break,
                    Some(f) => return Err(Reason::Failed(f)),
                    None => return Err(Reason::GaveUp(None)),
                }
            }
            bad.insert((grid_pose(&a), a.pitch));
        }
        Err(Reason::GaveUp(last))
    }
}

/// Takes one action, logs it, and stops the plan when the episode is over.
fn step(sim: &mut Sim, action: Action, log: &mut Vec<StepResult>) -> Result<StepResult, Reason> {
    if sim.done() {
        return Err(Reason::EpisodeOver);
    }
    let r = sim.step(action);
    log.push(r.clone());
    if r.done && !r.success {
        return Err(Reason::EpisodeOver);
    }
    Ok(r)
}

/// The outermost closed container hiding `t`, if it is hidden.
fn outermost_closed(sim: &Sim, t: ObjectId) -> Option<ObjectId> {
    let w = sim.world();
    if !w.is_hidden(t) {
        return None;
    }
    let mut found = None;
    let mut cur = w.obj(t).parent;
    let mut guard = 0;
    while let Some(p) = cur {
        let o = w.obj(p);
        if o.kind.has(crate::catalog::Affordances::OPENABLE)
            && o.kind.info().surface == crate::catalog::Surface::Inside
            && !o.state.open
        {
            found = Some(p);
        }
        cur = o.parent;
        guard += 1;
        if guard > w.objects.len() {
            break;
        }
    }
    found
}
