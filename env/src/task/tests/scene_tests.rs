//! Sampling over the 120 generated floorplans.

use crate::scene::{self, room_type_of, RoomType};
use crate::task::families::FAMILIES;
use crate::task::{families_for, sample_task, sample_task_staged};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

#[test]
fn feasible_families_per_room_type() {
    // counts[room][family] = floorplans (seed 7) where the family is feasible.
    let mut counts = [[0u32; 12]; 4];
    // staged[room][family]: the same with `sample_task_staged`.
    let mut staged = [[0u32; 12]; 4];
    for id in scene::floorplan_ids() {
        let w = scene::generate(id, 7).expect("scene");
        let room = room_type_of(id).expect("room") as usize;
        let fams = families_for(&w);
        for (i, f) in FAMILIES.iter().enumerate() {
            let mut rng = ChaCha8Rng::seed_from_u64(id as u64);
            let t = sample_task(&w, f, &mut rng);
            // Any seed finds a task when one exists: the draw is the only randomness.
            assert_eq!(t.is_some(), fams.contains(f), "{id} {f}");
            let mut ws = w.clone();
            let mut rng2 = ChaCha8Rng::seed_from_u64(id as u64);
            if let Some(t) = sample_task_staged(&mut ws, f, &mut rng2) {
                staged[room][i] += 1;
                assert!(!t.is_satisfied(&ws), "{id}: staged {f} satisfied at start");
            }
            if let Some(t) = t {
                counts[room][i] += 1;
                assert!(
                    !t.is_satisfied(&w),
                    "{id}: {f} {:?} satisfied at start",
                    t.params()
                );
                assert_eq!(t.family(), *f);
                let (s, tot) = t.goal_conditions(&w);
                assert!(s < tot, "{id}: {f} {s}/{tot}");
            }
        }
    }
    println!("feasible floorplans (plain / staged), seed 7");
    let head = ["family", "kitchen", "living", "bedroom", "bathroom"];
    println!(
        "{:<26} {:>9} {:>9} {:>9} {:>9}",
        head[0], head[1], head[2], head[3], head[4]
    );
    for (i, f) in FAMILIES.iter().enumerate() {
        let c: Vec<String> = (0..4)
            .map(|r| format!("{}/{}", counts[r][i], staged[r][i]))
            .collect();
        println!("{:<26} {:>9} {:>9} {:>9} {:>9}", f, c[0], c[1], c[2], c[3]);
    }
    let k = RoomType::Kitchen as usize;
    // Kitchens support nearly everything; "Water Plant" needs a plant.
    for (i, f) in FAMILIES.iter().enumerate() {
        if *f != "Water Plant" {
            assert!(counts[k][i] >= 27, "kitchens: {f} only {}", counts[k][i]);
        }
    }
    for r in [RoomType::LivingRoom, RoomType::Bedroom] {
        let c = &counts[r as usize];
        assert!(c[3] >= 25 && c[4] >= 25, "{r:?}: put-all {c:?}");
        for i in [1, 5, 6, 7, 8, 9, 10, 11] {
            assert_eq!(c[i], 0, "{r:?}: {} needs a kitchen", FAMILIES[i]);
        }
    }
    // Bathrooms: cloths are generated clean, so "Clean All X" needs staging.
    let b = &staged[RoomType::Bathroom as usize];
    assert!(b[2] >= 20, "bathrooms: clean all {b:?}");
    assert_eq!(b[0], 0, "bathrooms have no plants");
    for r in 0..4 {
        for i in 0..12 {
            assert!(staged[r][i] >= counts[r][i], "staging never loses a task");
        }
    }
}

#[test]
fn sampling_is_deterministic() {
    let w = scene::generate(3, 11).expect("scene");
    for f in FAMILIES {
        let a = sample_task(&w, f, &mut ChaCha8Rng::seed_from_u64(5));
        let b = sample_task(&w, f, &mut ChaCha8Rng::seed_from_u64(5));
        assert_eq!(a, b, "{f}");
    }
    assert!(sample_task(&w, "Cofee", &mut ChaCha8Rng::seed_from_u64(5)).is_none());
}

#[test]
fn sampled_examples_per_room() {
    for id in [1, 2, 201, 301, 401] {
        let w = scene::generate(id, 7).expect("scene");
        for f in families_for(&w) {
            let t = sample_task(&w, f, &mut ChaCha8Rng::seed_from_u64(1)).expect("feasible");
            let (s, tot) = t.goal_conditions(&w);
            println!(
                "{id:>3} {f:<26} {:?} {s}/{tot}: {}",
                t.params(),
                t.description()
            );
            assert!(!t.description().is_empty() && s < tot);
        }
    }
}

#[test]
fn plate_of_toast_solved_by_edits_in_every_kitchen() {
    use crate::catalog::ObjectType as T;
    use crate::rules::{self, slice};
    let t = crate::task::Task::new("Plate Of Toast", &[]).expect("task");
    for id in 1..=30 {
        let mut w = scene::generate(id, 7).expect("scene");
        let find = |w: &crate::World, k: T| w.find(k).expect("in every kitchen");
        let (bread, plate, toaster) =
            (find(&w, T::Bread), find(&w, T::Plate), find(&w, T::Toaster));
        let knife = w.live().find(|o| o.kind.is_knife()).expect("knife").id;
        let mut last = t.goal_conditions(&w);
        let mut step = |w: &mut crate::World, f: &dyn Fn(&mut crate::World)| {
            f(w);
            let now = t.goal_conditions(w);
            assert!(
                now.0 >= last.0 && now.1 == last.1,
                "{id}: {last:?} -> {now:?}"
            );
            last = now;
        };
        step(&mut w, &|w| {
            w.obj_mut(knife).parent = None;
            w.agent.held = Some(knife);
            slice::slice(w, bread, &mut Vec::new()).expect("slice");
        });
        let toast = w
            .live()
            .find(|o| o.kind == T::BreadSliced)
            .expect("slice")
            .id;
        step(&mut w, &|w| {
            w.obj_mut(toast).parent = Some(toaster);
            w.obj_mut(toaster).state.on = true;
            rules::run(w, &mut Vec::new());
        });
        step(&mut w, &|w| w.obj_mut(plate).state.dirty = false);
        step(&mut w, &|w| w.obj_mut(toast).parent = Some(plate));
        assert_eq!(last, (7, 7), "{id}");
        assert!(t.is_satisfied(&w));
    }
}
