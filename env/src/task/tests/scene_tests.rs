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
            // families_for samples with seed 0; any seed finds a task when one exists
            // except for Breakfast's random draw.
            if *f != "Breakfast" {
                assert_eq!(t.is_some(), fams.contains(f), "{id} {f}");
            }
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
