//! Per-family success rates of [`solve`] over generated scenes, and action
//! counts of the shortest and human-like experts.

use super::*;
use crate::scene::floorplan_ids;
use crate::task::families::FAMILIES;
use crate::task::sample_task_staged;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// Families that need a kitchen.
fn kitchen_only(f: &str) -> bool {
    !matches!(
        f,
        "Put All X On Y" | "Put All X In One Y" | "Clean All X" | "Water Plant"
    )
}

/// A sampled task in a fresh scene (the same for the same arguments).
fn setup(family: &str, fp: u32, seed: u64) -> Option<(Sim, Task)> {
    let mut sim = Sim::new(fp, seed).ok()?;
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ u64::from(fp) << 8);
    let mut task = None;
    sim.edit(|w| task = sample_task_staged(w, family, &mut rng));
    Some((sim, task?))
}

/// Census of one family: (sampled, solved, mean Shortest actions, mean HumanLike actions).
fn census(family: &str, scenes: &[(u32, u64)], human: bool) -> (usize, usize, f64, f64) {
    let (mut n, mut ok, mut ls, mut lh, mut nh) = (0, 0, 0usize, 0usize, 0usize);
    for &(fp, seed) in scenes {
        let Some((mut sim, task)) = setup(family, fp, seed) else {
            continue;
        };
        n += 1;
        let r = solve(&task, &mut sim, &mut Expert::new(Mode::Shortest));
        match r {
            Ok(log) => {
                assert!(task.is_satisfied(sim.world()));
                ok += 1;
                ls += log.len();
                if human {
                    let (mut sim, task) = setup(family, fp, seed).unwrap();
                    let mut e = Expert::new(Mode::HumanLike { seed });
                    if let Ok(log) = solve(&task, &mut sim, &mut e) {
                        assert!(task.is_satisfied(sim.world()));
                        lh += log.len();
                        nh += 1;
                    }
                }
            }
            Err(e) => eprintln!("{family} fp {fp} seed {seed} {:?}: {e}", task.params()),
        }
    }
    let mean = |s: usize, k: usize| if k == 0 { 0.0 } else { s as f64 / k as f64 };
    (n, ok, mean(ls, ok), mean(lh, nh))
}

fn scenes(family: &str, per: usize, seeds: u64) -> Vec<(u32, u64)> {
    let fps: Vec<u32> = if kitchen_only(family) {
        (1..=30).collect()
    } else {
        floorplan_ids()
    };
    let step = (fps.len() / per).max(1);
    fps.iter()
        .step_by(step)
        .take(per)
        .flat_map(|&fp| (0..seeds).map(move |s| (fp, s)))
        .collect()
}

#[test]
fn coffee_is_solved_in_a_kitchen() {
    let (mut sim, task) = setup("Coffee", 1, 0).unwrap();
    let log = solve(&task, &mut sim, &mut Expert::new(Mode::Shortest)).unwrap();
    assert!(task.is_satisfied(sim.world()));
    assert!(!log.is_empty());
}

#[test]
fn an_edh_segment_gets_the_changes_its_task_does_not_need() {
    // The reference cleaned a plate on the way to the coffee; the task alone
    // leaves every plate dirty, the EDH solver cleans one.
    let (mut sim, task) = setup("Coffee", 1, 0).unwrap();
    sim.edit(|w| {
        for o in w.objects.iter_mut() {
            if o.kind == ObjectType::Plate {
                o.state.dirty = true;
            }
        }
    });
    assert!(sim.world().live().any(|o| o.kind == ObjectType::Plate));
    let expected = [
        Expectation {
            object_type: ObjectType::Plate,
            change: Change::Dirty(false),
            count: 1,
        },
        Expectation {
            object_type: ObjectType::Mug,
            change: Change::FilledWithCoffee(true),
            count: 1,
        },
    ];
    let mut plain = sim.clone();
    solve(&task, &mut plain, &mut Expert::new(Mode::Shortest)).unwrap();
    assert!(!edh::judge(plain.world(), &expected));
    let log = solve_edh(&task, &expected, &mut sim, &mut Expert::new(Mode::Shortest)).unwrap();
    assert!(edh::judge(sim.world(), &expected));
    assert!(!log.is_empty());
    // Deterministic: the same state gives the same actions.
    let (mut again, _) = setup("Coffee", 1, 0).unwrap();
    again.edit(|w| {
        for o in w.objects.iter_mut() {
            if o.kind == ObjectType::Plate {
                o.state.dirty = true;
            }
        }
    });
    let log2 = solve_edh(
        &task,
        &expected,
        &mut again,
        &mut Expert::new(Mode::Shortest),
    )
    .unwrap();
    let acts = |l: &[StepResult]| l.iter().map(|r| r.action).collect::<Vec<_>>();
    assert_eq!(acts(&log), acts(&log2));
}

#[test]
fn plan_task_replays_to_the_same_end() {
    let (sim, task) = setup("Plate Of Toast", 2, 0).unwrap();
    let steps = plan_task(&task, sim.world()).expect("plate of toast plans");
    let mut sim2 = Sim::from_world(sim.world().clone());
    Expert::new(Mode::Shortest).run(&mut sim2, &steps).unwrap();
    assert!(task.is_satisfied(sim2.world()));
}

/// A few scenes per family: success rates and lengths above a floor.
#[test]
fn families_are_mostly_solved() {
    for f in FAMILIES {
        let per = if kitchen_only(f) { 15 } else { 40 };
        let (n, ok, ls, lh) = census(f, &scenes(f, per, 1), true);
        eprintln!("{f}: {ok}/{n} solved, mean actions shortest {ls:.1} human {lh:.1}");
        assert!(n > 0, "{f}: no task sampled");
        // Floors a little under the measured rates (see the module report): 70 %
        // where the census measures 85 % or more, else 60 % (15 kitchens swing
        // by 10 points either way).
        let floor = match f {
            "Clean All X" | "N Cooked Slices Of X In Y" | "Sandwich" | "Salad" | "Breakfast" => 6,
            _ => 7,
        };
        assert!(ok * 10 >= n * floor, "{f}: only {ok} of {n} solved");
    }
}

/// The full census (every scene, two seeds, both expert modes).
#[test]
#[ignore]
fn census_all_families() {
    for f in FAMILIES {
        let (n, ok, ls, lh) = census(f, &scenes(f, 200, 2), true);
        eprintln!(
            "{f}: {ok}/{n} = {:.0}% solved, mean actions shortest {ls:.1} human {lh:.1}",
            100.0 * ok as f64 / n.max(1) as f64
        );
    }
}
