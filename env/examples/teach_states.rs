//! Writes states of expert games (and of random play branching off them) as
//! JSON Lines in TEACh's object-metadata form, each with Hearth's verdict, so
//! that another checker (TEACh's own) can be run on exactly the same states.
//!
//! `cargo run --release -p hearth-env --example teach_states -- OUT.jsonl [GAMES] [SEED]`
//!
//! Each line: `{"kind": "task"|"edh", "family", "params", "objects", "state_changes"
//! (edh), "hearth": [success, satisfied, total]}`.

use hearth_env::benchmark::edh;
use hearth_env::benchmark::edh::teach_state_changes;
use hearth_env::benchmark::generate::play_task;
use hearth_env::expert::Mode;
use hearth_env::task::families::FAMILIES;
use hearth_env::task::sample_task;
use hearth_env::task::teach_objects;
use hearth_env::{Sim, World};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde_json::json;
use std::io::Write;

fn line(out: &mut impl Write, v: serde_json::Value) {
    writeln!(out, "{v}").expect("write");
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let path = args
        .get(1)
        .expect("usage: teach_states OUT.jsonl [GAMES] [SEED]");
    let games: usize = args.get(2).map_or(120, |s| s.parse().expect("GAMES"));
    let seed: u64 = args.get(3).map_or(0, |s| s.parse().expect("SEED"));
    let mut out = std::io::BufWriter::new(std::fs::File::create(path).expect("create"));
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let floorplans: Vec<u32> = (1..=30)
        .chain(201..=230)
        .chain(301..=330)
        .chain(401..=430)
        .collect();
    let (mut played, mut states) = (0, 0);
    let mut attempt = 0u64;
    while played < games && attempt < games as u64 * 20 {
        attempt += 1;
        let fam = FAMILIES[played % FAMILIES.len()];
        let fp = floorplans[rng.random_range(0..floorplans.len())];
        let s = seed * 100_000 + attempt;
        let Ok(sim) = Sim::new(fp, s) else { continue };
        let Some(task) = sample_task(sim.world(), fam, &mut rng) else {
            continue;
        };
        let Ok(g) = play_task("x", fp, s, task.clone(), Mode::Shortest) else {
            continue;
        };
        played += 1;
        // Every world along the game, plus random walks branching off some of them.
        let mut sim = Sim::new(fp, s).expect("same home");
        let mut worlds: Vec<World> = vec![sim.world().clone()];
        for a in &g.game.actions {
            sim.step(Sim::decode_action(a.action as i64, a.x, a.y).expect("recorded"));
            worlds.push(sim.world().clone());
        }
        let n = worlds.len();
        let mut picks: Vec<World> = (0..n)
            .step_by((n / 8).max(1))
            .map(|i| worlds[i].clone())
            .collect();
        picks.push(worlds[n - 1].clone());
        for _ in 0..4 {
            let mut b = Sim::new(fp, s).expect("same home");
            let k = rng.random_range(0..n);
            for a in &g.game.actions[..k.min(g.game.actions.len())] {
                b.step(Sim::decode_action(a.action as i64, a.x, a.y).expect("recorded"));
            }
            for _ in 0..rng.random_range(5..60) {
                let id = rng.random_range(1..17);
                let (x, y) = (rng.random_range(0.1..0.9), rng.random_range(0.3..0.95));
                b.step(Sim::decode_action(id, x, y).expect("valid"));
                if b.done() {
                    break;
                }
            }
            picks.push(b.world().clone());
        }
        for w in &picks {
            let r = task.check(w);
            line(
                &mut out,
                json!({"kind": "task", "family": task.family(), "params": task.params(),
                       "objects": teach_objects(w), "hearth": [r.success, r.satisfied, r.total]}),
            );
            states += 1;
            for e in &g.edh {
                if rng.random_bool(0.3) {
                    let r = edh::report(w, &e.expected);
                    line(
                        &mut out,
                        json!({"kind": "edh", "family": task.family(), "params": task.params(),
                               "state_changes": teach_state_changes(&e.expected),
                               "objects": teach_objects(w), "hearth": [r.success, r.satisfied, r.total]}),
                    );
                    states += 1;
                }
            }
        }
    }
    eprintln!("{played} games, {states} states -> {path}");
}
