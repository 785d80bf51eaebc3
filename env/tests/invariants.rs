//! `World::check_invariants` holds after every step of 1,000,000 random actions
//! spread over all 120 floorplans, with no panic. A failed action must leave the
//! world unchanged.

mod common;

use common::RandomActions;
use hearth_env::scene::floorplan_ids;
use hearth_env::Sim;

const TOTAL_STEPS: usize = 1_000_000;

#[test]
fn invariants_hold_under_a_million_random_actions() {
    let ids = floorplan_ids();
    let per_plan = TOTAL_STEPS / ids.len() + 1;
    let mut steps = 0usize;
    let mut successes = 0usize;
    let mut interactions_ok = 0usize;
    for (k, &fp) in ids.iter().enumerate() {
        let mut episode = 0u64;
        let mut sim = Sim::new(fp, episode).unwrap();
        let mut policy = RandomActions::new(k as u64 * 7919);
        for i in 0..per_plan {
            if sim.done() || i % 500 == 499 {
                episode += 1;
                sim = Sim::new(fp, episode).unwrap();
            }
            let before = if i % 64 == 0 {
                Some(sim.world().to_bytes())
            } else {
                None
            };
            let a = policy.next();
            let r = sim.step(a);
            steps += 1;
            if r.success {
                successes += 1;
                if a.kind.is_interaction() {
                    interactions_ok += 1;
                }
            } else if let Some(b) = before {
                assert!(
                    b == sim.world().to_bytes(),
                    "failed {:?} changed the world (floorplan {fp})",
                    r
                );
            }
            if let Err(e) = sim.world().check_invariants() {
                panic!("floorplan {fp}, episode {episode}, step {i}, action {a:?} -> {r:?}: {e}");
            }
        }
    }
    assert!(steps >= TOTAL_STEPS);
    // The random policy must actually exercise the world, not just bump into walls.
    assert!(
        successes > steps / 4,
        "only {successes} of {steps} actions succeeded"
    );
    assert!(
        interactions_ok > 1000,
        "only {interactions_ok} interactions succeeded"
    );
}
