//! What the game generator does with a small request: per family, the draws
//! whose scene supported no task, the expert attempts, the rejected ones (by
//! reason) and the games made, for train, valid_seen and valid_unseen.
//!
//! Run with `cargo run --release -p hearth-env --example generate_stats -- [train]
//! [valid_seen] [valid_unseen] [seed]` (default 24 12 12 0; the sizes of `hearth
//! generate --size train=24 --size valid_seen=12 --size valid_unseen=12`).

use hearth_env::benchmark::generate::{generate_slots, Rejection, Split, SplitConfig};
use std::collections::BTreeMap;
use std::time::Instant;

#[derive(Default)]
struct Row {
    infeasible: usize,
    tried: usize,
    rejected: BTreeMap<&'static str, usize>,
    games: usize,
}

fn reason(r: &Rejection) -> &'static str {
    match r {
        Rejection::Scene(_) => "scene",
        Rejection::Infeasible => "infeasible",
        Rejection::Unsolvable => "unsolvable",
        Rejection::ExpertFailed { .. } => "expert",
        Rejection::Cut(_) => "cut",
    }
}

fn main() {
    let args: Vec<u64> = std::env::args()
        .skip(1)
        .map(|a| a.parse().expect("sizes and seed are whole numbers"))
        .collect();
    let arg = |i: usize, d: u64| args.get(i).copied().unwrap_or(d);
    let sizes = [
        (Split::Train, arg(0, 24) as usize),
        (Split::ValidSeen, arg(1, 12) as usize),
        (Split::ValidUnseen, arg(2, 12) as usize),
    ];
    let seed = arg(3, 0);
    let config = SplitConfig::default();
    let mut rows: BTreeMap<String, Row> = BTreeMap::new();
    let t0 = Instant::now();
    for (split, n) in sizes {
        // The same slots `generate_split_with` walks: in order until n games.
        let (mut games, mut start) = (0, 0);
        while games < n && start < 4 * n {
            let count = 32.min(4 * n - start);
            for slot in generate_slots(split, seed, start, count, &config) {
                if games >= n {
                    break;
                }
                let row = rows.entry(slot.family.clone()).or_default();
                for a in &slot.attempts {
                    match &a.outcome {
                        Ok(()) => row.tried += 1,
                        Err(Rejection::Infeasible) => row.infeasible += 1,
                        Err(r) => {
                            row.tried += a.tried() as usize;
                            *row.rejected.entry(reason(r)).or_default() += 1;
                        }
                    }
                }
                if slot.game.is_some() {
                    row.games += 1;
                    games += 1;
                }
            }
            start += count;
        }
    }
    println!(
        "{:<26} {:>10} {:>6} {:>9} {:>6}  rejections by reason",
        "family", "infeasible", "tried", "rejected", "games"
    );
    let mut tot = Row::default();
    for (f, r) in &rows {
        let rej: usize = r.rejected.values().sum();
        println!(
            "{f:<26} {:>10} {:>6} {:>8.0}% {:>6}  {:?}",
            r.infeasible,
            r.tried,
            100.0 * rej as f64 / r.tried.max(1) as f64,
            r.games,
            r.rejected
        );
        tot.infeasible += r.infeasible;
        tot.tried += r.tried;
        tot.games += r.games;
        for (k, v) in &r.rejected {
            *tot.rejected.entry(k).or_default() += v;
        }
    }
    let rej: usize = tot.rejected.values().sum();
    println!(
        "{:<26} {:>10} {:>6} {:>8.0}% {:>6}  {:?}",
        "all",
        tot.infeasible,
        tot.tried,
        100.0 * rej as f64 / tot.tried.max(1) as f64,
        tot.games,
        tot.rejected
    );
    println!("{:.1} s", t0.elapsed().as_secs_f64());
}
