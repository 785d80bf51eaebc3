//! The task census: every (family, parameters) combination the task sampler can
//! draw in some generated home is drawable in at least [`MIN_FLOORPLANS`]
//! distinct floorplans, so no task of the vocabulary hangs on one or two rooms.
//!
//! "Drawable" is exactly what `sample_task` picks from: `drawable_tasks` (the
//! task builds, what it needs exists, it is not satisfied at the start). The
//! census walks all 120 floorplans with [`SEEDS`] each; a floorplan counts for a
//! combination when any of its seeds can draw it.
//!
//! It plays no episodes: it builds 1,920 worlds and checks every candidate of
//! every family in each, 2-8 s on two cores with the test profile's
//! optimisation. `cargo test -p hearth-env --test census -- --nocapture`
//! prints the table (combination -> floorplans); a failure prints it too.

use hearth_env::benchmark::generate::par_map;
use hearth_env::scene::{floorplan_ids, generate};
use hearth_env::task::drawable_tasks;
use hearth_env::task::families::FAMILIES;
use hearth_env::task::sample_task;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use std::collections::{BTreeMap, BTreeSet};
use std::fmt::Write;

/// Scene seeds per floorplan.
const SEEDS: [u64; 16] = [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15];
/// Distinct floorplans every drawable combination needs.
const MIN_FLOORPLANS: usize = 10;

type Combo = (usize, Vec<String>);

/// Per combination: the floorplans where any of the seeds can draw it.
fn census() -> BTreeMap<Combo, BTreeSet<u32>> {
    let ids = floorplan_ids();
    let per_id = par_map(ids.len(), 0, |k| {
        let id = ids[k];
        let mut found: BTreeSet<Combo> = BTreeSet::new();
        for seed in SEEDS {
            let w = generate(id, seed).expect("valid floorplan");
            for (f, family) in FAMILIES.iter().enumerate() {
                let tasks = drawable_tasks(&w, family);
                let mut rng = ChaCha8Rng::seed_from_u64(seed ^ id as u64);
                let drawn = sample_task(&w, family, &mut rng);
                assert_eq!(
                    drawn.is_some(),
                    !tasks.is_empty(),
                    "{id}/{seed} {family}: the sampler and the list disagree"
                );
                if let Some(t) = drawn {
                    assert!(tasks.contains(&t), "{id}/{seed}: drew {t:?} off the list");
                }
                found.extend(tasks.iter().map(|t| (f, t.params().to_vec())));
            }
        }
        (id, found)
    });
    let mut out: BTreeMap<Combo, BTreeSet<u32>> = BTreeMap::new();
    for (id, found) in per_id {
        for c in found {
            out.entry(c).or_default().insert(id);
        }
    }
    out
}

fn name(c: &Combo) -> String {
    format!("{} {:?}", FAMILIES[c.0], c.1)
}

#[test]
fn every_drawable_combination_is_drawable_in_ten_floorplans() {
    let t0 = std::time::Instant::now();
    let census = census();
    let mut table = String::new();
    let mut short = vec![];
    for (c, ids) in &census {
        let _ = writeln!(table, "{:>3}  {}  {:?}", ids.len(), name(c), ids);
        if ids.len() < MIN_FLOORPLANS {
            short.push(format!("{} ({} floorplans)", name(c), ids.len()));
        }
    }
    println!("combination -> floorplans drawable (seeds {SEEDS:?})\n{table}");
    println!("per family: combinations, fewest floorplans, below {MIN_FLOORPLANS}");
    for (f, family) in FAMILIES.iter().enumerate() {
        let counts: Vec<usize> = census
            .iter()
            .filter(|(c, _)| c.0 == f)
            .map(|(_, ids)| ids.len())
            .collect();
        println!(
            "{family:<26} {:>5} {:>4} {:>4}",
            counts.len(),
            counts.iter().min().unwrap_or(&0),
            counts.iter().filter(|n| **n < MIN_FLOORPLANS).count()
        );
    }
    println!(
        "{} combinations, {} below {MIN_FLOORPLANS} floorplans, {:.1} s",
        census.len(),
        short.len(),
        t0.elapsed().as_secs_f64()
    );
    assert!(
        short.is_empty(),
        "{} of {} drawable combinations are drawable in fewer than {MIN_FLOORPLANS} \
         floorplans (the table above has them all):\n{}",
        short.len(),
        census.len(),
        short.join("\n")
    );
    // Every family is drawable somewhere, and the tidy-up of pillows onto a bed
    // (pillows start on sofas, arm chairs and dressers too) is among the tasks.
    for (f, family) in FAMILIES.iter().enumerate() {
        assert!(
            census.keys().any(|c| c.0 == f),
            "{family} is never drawable"
        );
    }
    let put = FAMILIES.iter().position(|f| *f == "Put All X On Y");
    let pillows = (
        put.unwrap_or(0),
        ["Pillow", "on", "Bed"].map(String::from).to_vec(),
    );
    assert!(
        census.contains_key(&pillows),
        "Put All Pillow On Bed is never drawable"
    );
}
