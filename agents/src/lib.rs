//! # hearth-agents: symbolic agents for Hearth
//!
//! Agents see what a TEACh follower sees (egocentric frames, the dialog, their own
//! past actions) and answer with an [`Action`]. [`Policy`] is the role every agent
//! plays. The crate ships the seeded [`RandomPolicy`] (the "random" sanity baseline)
//! and JARVIS ([`jarvis::Jarvis`]), built from one module per part so that every
//! ablation is a switch:
//!
//! ```text
//! dialog -> planner -> commonsense (task level) -> subgoals
//! frame -> perception -> semantic_map -> fmm / explore -> executor (action level) -> action
//! ```
//!
//! `eval` is the benchmark evaluator (any [`eval::EvalAgent`] on EDH, TfD and TATC
//! instances; the environment side: it renders frames and judges, the agent never
//! reads the world), with the expert/random baselines, the ideal executor of the
//! ablations, planner-quality metrics and the hand-written human-style dialogs;
//! `eval::jarvis_run` is JARVIS's own diagnostic runner. `commander` is the TATC
//! commander.
#![warn(missing_docs)]

pub mod commander;
pub mod commonsense;
pub mod eval;
pub mod executor;
pub mod explore;
pub mod fmm;
pub mod jarvis;
pub mod listen;
pub mod onnx;
pub mod perception;
pub mod planner;
pub mod semantic_map;
pub mod success;

use hearth_env::{Action, ActionKind};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// What an agent observes at one step (what a TEACh follower sees). Every image is
/// row-major, `width * height` pixels (RGB: 3 bytes each); empty slices mean "not
/// provided" (an RGB-only agent gets empty `depth` / `semantic` / `instance`).
#[derive(Clone, Copy, Debug)]
pub struct Observation<'a> {
    /// Egocentric RGB, 3 bytes per pixel.
    pub rgb: &'a [u8],
    /// Planar depth in metres (`f32::INFINITY` where nothing), or empty.
    pub depth: &'a [f32],
    /// Ground-truth semantic image: `ObjectType::id() + 1` per pixel, 0 where
    /// nothing, or empty (the environment's segmentation oracle).
    pub semantic: &'a [u16],
    /// Ground-truth instance image (an opaque id per object, 0 where nothing), or empty.
    pub instance: &'a [u32],
    /// Image width.
    pub width: usize,
    /// Image height.
    pub height: usize,
    /// Whether the previous action succeeded, when the environment tells (TEACh's
    /// inference loop does not; JARVIS uses it only in the "sim flag" ablation).
    pub last_success: Option<bool>,
}

impl Observation<'_> {
    /// An observation with only an RGB image.
    pub fn rgb_only(rgb: &[u8], width: usize, height: usize) -> Observation<'_> {
        Observation {
            rgb,
            depth: &[],
            semantic: &[],
            instance: &[],
            width,
            height,
            last_success: None,
        }
    }
}

/// An agent: observation in, action out.
pub trait Policy {
    /// Chooses the next action.
    fn act(&mut self, obs: &Observation<'_>) -> Action;
    /// Forgets everything between episodes.
    fn reset(&mut self);
}

/// Uniformly random follower actions (never Stop, so episodes run to a limit) with
/// uniformly random image points. Seeded: same seed, same actions.
#[derive(Clone, Debug)]
pub struct RandomPolicy {
    seed: u64,
    rng: ChaCha8Rng,
}

impl RandomPolicy {
    /// A random policy with its own seed.
    pub fn new(seed: u64) -> Self {
        RandomPolicy {
            seed,
            rng: ChaCha8Rng::seed_from_u64(seed),
        }
    }
}

impl Policy for RandomPolicy {
    fn act(&mut self, _obs: &Observation<'_>) -> Action {
        let kind =
            ActionKind::from_id(self.rng.random_range(1..17u8)).unwrap_or(ActionKind::Forward);
        Action::at(
            kind,
            self.rng.random_range(0.0..1.0),
            self.rng.random_range(0.0..1.0),
        )
    }
    fn reset(&mut self) {
        self.rng = ChaCha8Rng::seed_from_u64(self.seed);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn random_policy_is_seeded_and_never_stops() {
        let obs = Observation::rgb_only(&[], 0, 0);
        let mut a = RandomPolicy::new(3);
        let first: Vec<Action> = (0..200).map(|_| a.act(&obs)).collect();
        assert!(first
            .iter()
            .all(|x| x.kind != ActionKind::Stop && x.kind != ActionKind::Text));
        assert!(first
            .iter()
            .all(|x| (0.0..1.0).contains(&x.point[0]) && (0.0..1.0).contains(&x.point[1])));
        a.reset();
        let again: Vec<Action> = (0..200).map(|_| a.act(&obs)).collect();
        assert_eq!(first, again);
        let kinds: std::collections::BTreeSet<u8> = first.iter().map(|x| x.kind.id()).collect();
        assert_eq!(kinds.len(), 16, "every non-Stop action appears");
    }
}
