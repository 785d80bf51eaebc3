//! `cargo bench -p hearth-env`: simulator speed on one core.
//!
//! Prints the median of 5 runs of: random-action steps per second without
//! rendering (interactions included, so every interaction resolves its image
//! point through the hotspot window), and rendered frames per second (RGB +
//! depth + instance ids) at 300 x 300 and 128 x 128. One line of JSON at the end.

use hearth_env::{Action, ActionKind, Sim};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::time::Instant;

const FLOORPLANS: [u32; 8] = [1, 12, 203, 219, 305, 327, 402, 420];

fn random_action(rng: &mut ChaCha8Rng) -> Action {
    let kind = ActionKind::from_id(rng.random_range(1..17u8)).unwrap_or(ActionKind::Forward);
    Action::at(kind, rng.random_range(0.0..1.0), rng.random_range(0.0..1.0))
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(|a, b| a.total_cmp(b));
    v[v.len() / 2]
}

fn steps_per_second(steps: usize, seed: u64) -> (f64, f64) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut sims: Vec<Sim> = FLOORPLANS
        .iter()
        .map(|f| Sim::new(*f, seed).expect("valid floorplan"))
        .collect();
    let (mut interactions, mut done) = (0usize, 0usize);
    let t = Instant::now();
    for i in 0..steps {
        let s = &mut sims[i % FLOORPLANS.len()];
        let a = random_action(&mut rng);
        interactions += a.kind.is_interaction() as usize;
        if s.step(a).done {
            *s = Sim::new(FLOORPLANS[i % FLOORPLANS.len()], (i + done) as u64)
                .expect("valid floorplan");
            done += 1;
        }
    }
    (
        steps as f64 / t.elapsed().as_secs_f64(),
        interactions as f64 / steps as f64,
    )
}

fn frames_per_second(frames: usize, res: usize) -> f64 {
    let mut sims: Vec<Sim> = FLOORPLANS
        .iter()
        .map(|f| Sim::new(*f, 3).expect("valid floorplan"))
        .collect();
    let t = Instant::now();
    let mut checksum = 0u64;
    for i in 0..frames {
        let s = &mut sims[i % FLOORPLANS.len()];
        s.step(Action::motion(if i % 5 == 4 {
            ActionKind::Forward
        } else {
            ActionKind::TurnRight
        }));
        let f = s.render(res, res).expect("valid resolution");
        checksum = checksum.wrapping_add(f.instance[f.instance.len() / 2] as u64);
    }
    std::hint::black_box(checksum);
    frames as f64 / t.elapsed().as_secs_f64()
}

fn main() {
    let quick = std::env::args().any(|a| a == "--quick");
    let n = if quick { 20_000 } else { 200_000 };
    let mut frac = 0.0;
    let steps = median(
        (0..5)
            .map(|k| {
                let (sps, f) = steps_per_second(n, k);
                frac = f;
                sps
            })
            .collect(),
    );
    let f300 = median(
        (0..5)
            .map(|_| frames_per_second(if quick { 200 } else { 2000 }, 300))
            .collect(),
    );
    let f128 = median(
        (0..5)
            .map(|_| frames_per_second(if quick { 500 } else { 5000 }, 128))
            .collect(),
    );
    println!("hearth-env, one core, median of 5 runs");
    println!(
        "  steps/s, no render (random actions, {:.0}% interactions): {:>10.0}",
        frac * 100.0,
        steps
    );
    println!(
        "  rendered frames/s at 300 x 300 (rgb+depth+instance):    {:>10.0}",
        f300
    );
    println!(
        "  rendered frames/s at 128 x 128 (rgb+depth+instance):    {:>10.0}",
        f128
    );
    println!(
        "{{\"steps_per_s\": {:.0}, \"interaction_share\": {:.3}, \"frames_per_s_300\": {:.0}, \"frames_per_s_128\": {:.0}}}",
        steps, frac, f300, f128
    );
}
