//! The determinism contract: same floorplan, seed and actions give the same world
//! bytes and the same frames, across runs and across a snapshot/restore.

mod common;

use common::RandomActions;
use hearth_env::scene::floorplan_ids;
use hearth_env::Sim;

fn run(floorplan: u32, seed: u64, steps: usize) -> (Vec<u8>, Vec<u8>, Vec<String>) {
    let mut sim = Sim::new(floorplan, seed).expect("valid floorplan");
    let mut policy = RandomActions::new(seed ^ 0xA5A5);
    let mut log = Vec::new();
    for _ in 0..steps {
        let r = sim.step(policy.next_action());
        log.push(format!("{:?}", (r.success, r.failure, r.target, &r.events)));
        if r.done {
            break;
        }
    }
    let f = sim.render(96, 96).expect("valid resolution");
    let mut frame = f.rgb.clone();
    frame.extend(f.depth.iter().flat_map(|d| d.to_le_bytes()));
    frame.extend(f.instance.iter().flat_map(|i| i.to_le_bytes()));
    (sim.world().to_bytes(), frame, log)
}

#[test]
fn same_inputs_same_bytes_and_frames() {
    for fp in [1, 17, 205, 312, 428] {
        let a = run(fp, 7, 400);
        let b = run(fp, 7, 400);
        assert_eq!(a.2, b.2, "step outcomes differ on floorplan {fp}");
        assert!(a.0 == b.0, "world bytes differ on floorplan {fp}");
        assert!(a.1 == b.1, "frames differ on floorplan {fp}");
    }
}

#[test]
fn different_seeds_give_different_episodes() {
    let a = Sim::new(3, 1).unwrap().world().to_bytes();
    let b = Sim::new(3, 2).unwrap().world().to_bytes();
    assert_ne!(a, b);
}

#[test]
fn snapshot_restore_continues_identically() {
    for fp in floorplan_ids().into_iter().step_by(13) {
        let mut sim = Sim::new(fp, 11).unwrap();
        let mut policy = RandomActions::new(99);
        for _ in 0..150 {
            sim.step(policy.next_action());
        }
        let snap = sim.snapshot();
        let tail: Vec<_> = (0..150).map(|_| policy.next_action()).collect();
        let first: Vec<_> = tail.iter().map(|a| format!("{:?}", sim.step(*a))).collect();
        let end_a = sim.world().to_bytes();
        let frame_a = sim.render(64, 64).unwrap();
        sim.restore(&snap);
        let second: Vec<_> = tail.iter().map(|a| format!("{:?}", sim.step(*a))).collect();
        assert_eq!(first, second, "floorplan {fp}");
        assert!(end_a == sim.world().to_bytes(), "floorplan {fp}");
        assert!(frame_a == sim.render(64, 64).unwrap(), "floorplan {fp}");
        // A restore into a fresh Sim of the same home works too.
        let mut other = Sim::new(fp, 12345).unwrap();
        other.restore(&snap);
        let third: Vec<_> = tail
            .iter()
            .map(|a| format!("{:?}", other.step(*a)))
            .collect();
        assert_eq!(first, third, "floorplan {fp} (fresh sim)");
    }
}
