//! `World::check_invariants` holds after every step of 1,000,000 random actions
//! spread over all 120 floorplans, with no panic. A failed action must leave the
//! world unchanged.

mod common;

use common::RandomActions;
use hearth_env::scene::floorplan_ids;
use hearth_env::world::Liquid;
use hearth_env::{ObjectType, Sim};

/// Puts the first object of `kind` (if the home has one) into the agent's hand.
fn hand(sim: &mut Sim, kind: ObjectType, liquid: Option<Liquid>) {
    sim.edit(|w| {
        let Some(id) = w.find(kind) else { return };
        let carry = w.agent.carry_point();
        w.translate(id, carry - w.obj(id).pos);
        let o = w.obj_mut(id);
        o.parent = None;
        if liquid.is_some() {
            o.state.liquid = liquid;
        }
        w.agent.held = Some(id);
    });
}

const TOTAL_STEPS: usize = 1_000_000;

#[test]
fn invariants_hold_under_a_million_random_actions() {
    let ids = floorplan_ids();
    let per_plan = TOTAL_STEPS / ids.len() + 1;
    let mut steps = 0usize;
    let mut successes = 0usize;
    let mut interactions_ok = 0usize;
    let mut per_kind = [0usize; 18];
    for (k, &fp) in ids.iter().enumerate() {
        let mut episode = 0u64;
        let mut sim = Sim::new(fp, episode).unwrap();
        let mut policy = RandomActions::new(k as u64 * 7919);
        for i in 0..per_plan {
            if sim.done() || i % 500 == 499 {
                episode += 1;
                sim = Sim::new(fp, episode).unwrap();
                // Some episodes start with a knife or a filled mug in hand, so that
                // Slice and Pour are exercised by random play too.
                match episode % 3 {
                    1 => hand(&mut sim, ObjectType::Knife, None),
                    2 => hand(&mut sim, ObjectType::Mug, Some(Liquid::Water)),
                    _ => {}
                }
            }
            let before = if i % 64 == 0 {
                Some(sim.world().to_bytes())
            } else {
                None
            };
            let a = policy.next_aimed(&sim, 4);
            let r = sim.step(a);
            steps += 1;
            if r.success {
                successes += 1;
                per_kind[a.kind.id() as usize] += 1;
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
    for k in 9..=16 {
        assert!(
            per_kind[k] >= 5,
            "interaction {k} succeeded only {} times: {per_kind:?}",
            per_kind[k]
        );
    }
    eprintln!("successes per action id: {per_kind:?}");
    eprintln!("{steps} steps, {successes} succeeded, {interactions_ok} successful interactions");
    assert!(steps >= TOTAL_STEPS);
    // The random policy must actually exercise the world, not just bump into walls.
    assert!(
        successes > steps / 4,
        "only {successes} of {steps} actions succeeded"
    );
    assert!(
        interactions_ok > 10_000,
        "only {interactions_ok} interactions succeeded"
    );
}
