//! Shared helpers of the integration tests: a seeded random-action policy.

use hearth_env::{Action, ActionKind};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Random actions: every follower action except Stop, uniform points, and (one time in
/// four) an interaction aimed at the centre region where objects usually are.
pub struct RandomActions(ChaCha8Rng);

impl RandomActions {
    pub fn new(seed: u64) -> Self {
        RandomActions(ChaCha8Rng::seed_from_u64(seed))
    }

    pub fn next(&mut self) -> Action {
        let id = self.0.random_range(1..17u8);
        let kind = ActionKind::from_id(id).expect("1..17 are valid ids");
        let (x, y) = if self.0.random_bool(0.25) {
            (
                self.0.random_range(0.35..0.65),
                self.0.random_range(0.45..0.85),
            )
        } else {
            (self.0.random_range(0.0..1.0), self.0.random_range(0.0..1.0))
        };
        Action::at(kind, x, y)
    }
}
