//! # hearth-agents: symbolic agents for Hearth
//!
//! Agents see what a TEACh follower sees (egocentric frames, the dialog, their own
//! past actions) and answer with an [`Action`]. [`Policy`] is the role every agent
//! plays; JARVIS (language planner, semantic map, Fast Marching navigation and the
//! commonsense rules of the paper) will implement it. For now the crate ships the
//! seeded [`RandomPolicy`], the "random" sanity baseline of every results table.
#![warn(missing_docs)]

pub mod commander;
pub mod eval;

use hearth_env::{Action, ActionKind};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// What an agent observes at one step (the parts every agent may use).
#[derive(Clone, Copy, Debug)]
pub struct Observation<'a> {
    /// Egocentric RGB, row-major, 3 bytes per pixel.
    pub rgb: &'a [u8],
    /// Image width.
    pub width: usize,
    /// Image height.
    pub height: usize,
    /// Whether the previous action succeeded (TEACh reports it to the follower).
    pub last_success: bool,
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
        let obs = Observation {
            rgb: &[],
            width: 0,
            height: 0,
            last_success: true,
        };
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
