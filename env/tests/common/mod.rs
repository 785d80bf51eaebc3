//! Shared helpers of the integration tests: a seeded random-action policy.
#![allow(dead_code)] // each test binary uses a different subset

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

    pub fn next_action(&mut self) -> Action {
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

impl RandomActions {
    /// Like `next`, but one time in `aim_every` an interaction is aimed at a random
    /// pixel of a random visible object within reach (not floor or walls), with an
    /// interaction that object affords in its current state when there is one, so
    /// that interactions succeed often enough to exercise every rule.
    pub fn next_aimed(&mut self, sim: &hearth_env::Sim, aim_every: u32) -> Action {
        use hearth_env::{ObjectId, ObjectType};
        let a = self.next_action();
        if !a.kind.is_interaction() || self.0.random_range(0..aim_every) != 0 {
            return a;
        }
        let res = 64;
        let Ok(f) = sim.render(res, res) else {
            return a;
        };
        let pixels: Vec<usize> = (0..f.instance.len())
            .filter(|i| {
                f.depth[*i] < 1.3
                    && ObjectId::from_instance(f.instance[*i]).is_some_and(|id| {
                        !matches!(
                            sim.world().obj(id).kind,
                            ObjectType::Floor | ObjectType::Wall
                        )
                    })
            })
            .collect();
        if pixels.is_empty() {
            return a;
        }
        let p = pixels[self.0.random_range(0..pixels.len())];
        let id = ObjectId::from_instance(f.instance[p]).expect("filtered above");
        let afforded: Vec<ActionKind> = (9..=16)
            .filter_map(ActionKind::from_id)
            .filter(|k| sim.affords(*k, id))
            .collect();
        let holds_knife = sim
            .world()
            .agent
            .held
            .is_some_and(|h| sim.world().obj(h).kind.is_knife());
        let kind =
            if holds_knife && afforded.contains(&ActionKind::Slice) && self.0.random_bool(0.5) {
                ActionKind::Slice
            } else if afforded.is_empty() {
                a.kind
            } else {
                afforded[self.0.random_range(0..afforded.len())]
            };
        let (x, y) = ((p % res) as f32 + 0.5, (p / res) as f32 + 0.5);
        Action::at(kind, x / res as f32, y / res as f32)
    }
}
