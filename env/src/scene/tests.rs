//! Scene generation contracts over all 120 floorplans.

use super::layout::{access_distance, connected, free_cells, needs_access};
use super::*;
use crate::catalog::{Affordances, ObjectType as T};
use crate::physics::Physics;
use crate::world::ObjectId;

const SEEDS: [u64; 3] = [0, 7, 123_456_789];

#[test]
fn unknown_ids_are_rejected() {
    for id in [0, 31, 200, 231, 300, 431, 999] {
        assert_eq!(generate(id, 0), Err(SceneError::UnknownFloorplan(id)));
        assert_eq!(floorplan(id), Err(SceneError::UnknownFloorplan(id)));
    }
    assert_eq!(floorplan_ids().len(), 120);
}

#[test]
fn every_episode_keeps_the_world_invariants() {
    for id in floorplan_ids() {
        for seed in SEEDS {
            let w = generate(id, seed).expect("valid id");
            if let Err(e) = w.check_invariants() {
                panic!("floorplan {id} seed {seed}: {e}");
            }
            assert_eq!((w.floorplan, w.seed), (id, seed));
            assert_eq!(w.agent.pitch, 30);
            assert_eq!(w.agent.held, None);
        }
        floorplan(id)
            .expect("valid id")
            .check_invariants()
            .expect("furniture-only world");
    }
}

#[test]
fn generation_is_deterministic() {
    for id in [1, 17, 205, 330, 401, 430] {
        let a = generate(id, 42).expect("valid").to_bytes();
        let b = generate(id, 42).expect("valid").to_bytes();
        assert_eq!(a, b, "floorplan {id}");
        let c = generate(id, 43).expect("valid").to_bytes();
        assert_ne!(a, c, "floorplan {id}: seeds must matter");
        // a fresh build of the plan (not the cached one) is identical
        let fresh = build_plan(id);
        assert_eq!(
            fresh.world.to_bytes(),
            floorplan(id).expect("valid").to_bytes()
        );
    }
}

#[test]
fn floorplans_use_their_room_type_and_size() {
    let mut sizes = Vec::new();
    for id in floorplan_ids() {
        let w = floorplan(id).expect("valid");
        assert_eq!(Some(w.room.kind), room_type_of(id));
        assert!(
            (3.0..=8.0).contains(&w.room.width),
            "{id}: {}",
            w.room.width
        );
        assert!(
            (3.0..=8.0).contains(&w.room.depth),
            "{id}: {}",
            w.room.depth
        );
        assert!(w.live().all(|o| o.is_fixed()));
        assert_eq!(w.live().filter(|o| o.kind == T::Wall).count(), 4);
        assert_eq!(w.live().filter(|o| o.kind == T::Floor).count(), 1);
        assert!(
            layout_attempts(id).expect("valid").is_some(),
            "{id} fell back to the bare room"
        );
        sizes.push((w.room.width * 100.0) as i32 * 1000 + (w.room.depth * 100.0) as i32);
    }
    sizes.sort();
    sizes.dedup();
    assert!(
        sizes.len() > 100,
        "floorplans should differ: {} distinct sizes",
        sizes.len()
    );
}

fn count(w: &crate::world::World, k: T) -> usize {
    w.live().filter(|o| o.kind == k).count()
}

#[test]
fn rooms_have_their_furniture() {
    for id in floorplan_ids() {
        let w = floorplan(id).expect("valid");
        let need: &[T] = match w.room.kind {
            RoomType::Kitchen => &[
                T::CounterTop,
                T::Sink,
                T::SinkBasin,
                T::Faucet,
                T::Fridge,
                T::Microwave,
                T::Toaster,
                T::CoffeeMachine,
                T::Cabinet,
                T::Drawer,
                T::GarbageCan,
                T::LightSwitch,
            ],
            RoomType::LivingRoom => &[
                T::Sofa,
                T::CoffeeTable,
                T::TVStand,
                T::Television,
                T::SideTable,
                T::ArmChair,
                T::GarbageCan,
                T::LightSwitch,
            ],
            RoomType::Bedroom => &[T::Bed, T::Drawer, T::GarbageCan, T::LightSwitch],
            RoomType::Bathroom => &[
                T::Toilet,
                T::Sink,
                T::SinkBasin,
                T::Bathtub,
                T::BathtubBasin,
                T::ShowerHead,
                T::TowelHolder,
                T::HandTowelHolder,
                T::ToiletPaperHanger,
                T::GarbageCan,
                T::LightSwitch,
            ],
        };
        for k in need {
            assert!(count(&w, *k) >= 1, "floorplan {id} lacks a {}", k.name());
        }
        if w.room.kind == RoomType::Kitchen {
            assert_eq!(count(&w, T::StoveBurner), 4, "{id}");
            assert_eq!(count(&w, T::StoveKnob), 4, "{id}");
        }
    }
}

#[test]
fn links_join_faucets_to_basins_and_knobs_to_burners() {
    for id in floorplan_ids() {
        let w = floorplan(id).expect("valid");
        let mut burners: Vec<ObjectId> = Vec::new();
        for o in w.live() {
            match o.kind {
                T::Faucet => {
                    let l = o.link.expect("faucet link");
                    assert!(w.obj(l).kind.is_basin(), "{id}");
                }
                T::StoveKnob => burners.push(o.link.expect("knob link")),
                _ => assert_eq!(o.link, None),
            }
        }
        assert!(burners.iter().all(|b| w.obj(*b).kind == T::StoveBurner));
        let n = burners.len();
        burners.sort();
        burners.dedup();
        assert_eq!(burners.len(), n, "{id}: two knobs on one burner");
        let basins = w.live().filter(|o| o.kind.is_basin()).count();
        assert_eq!(count(&w, T::Faucet), basins, "{id}: one faucet per basin");
    }
}

#[test]
fn furniture_does_not_overlap_except_nesting() {
    for id in floorplan_ids() {
        let p = plan(id).expect("valid");
        let w = &p.world;
        let solid: Vec<_> = w
            .live()
            .filter(|o| !matches!(o.kind, T::Floor | T::Wall))
            .collect();
        for (i, a) in solid.iter().enumerate() {
            for b in &solid[i + 1..] {
                if a.aabb().overlaps(&b.aabb(), 0.003) {
                    let nested =
                        p.hosts[a.id.index()] == Some(b.id) || p.hosts[b.id.index()] == Some(a.id);
                    assert!(
                        nested,
                        "floorplan {id}: {} {:?} overlaps {} {:?}",
                        a.kind.name(),
                        a.id,
                        b.kind.name(),
                        b.id
                    );
                }
            }
        }
    }
}

#[test]
fn navigable_floor_is_connected_and_reaches_every_fixture() {
    let mut range = (usize::MAX, 0);
    for id in floorplan_ids() {
        let w = floorplan(id).expect("valid");
        let grid = Physics::new(&w).nav_grid(&w);
        assert!(connected(&grid), "floorplan {id}");
        let cells = free_cells(&grid);
        assert!(cells.len() * 4 >= (grid.nx * grid.nz) as usize, "{id}");
        range = (range.0.min(cells.len()), range.1.max(cells.len()));
        assert!(
            grid.is_free(w.agent.gx, w.agent.gz),
            "{id}: agent on a blocked cell"
        );
        for o in w.live() {
            let must = matches!(
                o.kind,
                T::Fridge
                    | T::Cabinet
                    | T::Drawer
                    | T::Microwave
                    | T::Toaster
                    | T::CoffeeMachine
                    | T::SinkBasin
                    | T::StoveBurner
                    | T::StoveKnob
                    | T::Faucet
                    | T::Toilet
                    | T::Bathtub
            ) || needs_access(o.kind);
            if must {
                let d = access_distance(o, &cells);
                assert!(
                    d <= 1.0,
                    "floorplan {id}: {} {:?} is {d:.2} m from the floor",
                    o.kind.name(),
                    o.id
                );
            }
        }
    }
    assert!(range.0 >= 20, "{range:?}");
}

#[test]
fn agent_starts_on_a_free_cell() {
    for id in floorplan_ids() {
        let plan = plan(id).expect("valid");
        for seed in SEEDS {
            let w = generate(id, seed).expect("valid");
            assert!(plan.free.contains(&(w.agent.gx, w.agent.gz)), "{id}/{seed}");
            assert_eq!(w.agent.heading % 90, 0);
        }
    }
}

#[test]
fn kitchens_have_the_staples() {
    for id in 1..=30 {
        for seed in SEEDS {
            let w = generate(id, seed).expect("valid");
            for k in [
                T::Mug,
                T::Plate,
                T::Bread,
                T::Knife,
                T::Tomato,
                T::Lettuce,
                T::Potato,
                T::Apple,
                T::Bowl,
                T::Cup,
            ] {
                assert!(
                    count(&w, k) >= 1,
                    "kitchen {id} seed {seed} lacks a {}",
                    k.name()
                );
            }
            assert!(count(&w, T::Pan) + count(&w, T::Pot) >= 1, "{id}/{seed}");
        }
    }
}

#[test]
fn small_objects_rest_in_their_receptacles_without_overlap() {
    for id in floorplan_ids() {
        let n_fixed = floorplan(id).expect("valid").objects.len();
        let w = generate(id, 5).expect("valid");
        let small: Vec<_> = w.objects[n_fixed..].iter().collect();
        let (lo, hi) = if w.room.kind == RoomType::Kitchen {
            (25, 45)
        } else {
            (8, 25)
        };
        assert!(
            (lo..=hi).contains(&small.len()),
            "floorplan {id}: {} small objects",
            small.len()
        );
        for (i, o) in small.iter().enumerate() {
            assert!(!o.is_fixed());
            assert!(
                o.kind.info().rooms.0 & w.room.kind.rooms_bit() != 0,
                "{id}: {}",
                o.kind.name()
            );
            let p = w.obj(o.parent.expect("has a parent"));
            let sb = p.support_box();
            let b = o.aabb();
            assert!(
                (b.min.y - sb.min.y).abs() < 1e-5,
                "{id}: {} not on its support",
                o.kind.name()
            );
            if p.kind != T::StoveBurner {
                assert!(
                    b.min.x >= sb.min.x - 1e-4
                        && b.max.x <= sb.max.x + 1e-4
                        && b.min.z >= sb.min.z - 1e-4
                        && b.max.z <= sb.max.z + 1e-4,
                    "{id}: {} sticks out of its {}",
                    o.kind.name(),
                    p.kind.name()
                );
            }
            for q in small[i + 1..]
                .iter()
                .filter(|q| !w.is_inside(q.id, o.id) && !w.is_inside(o.id, q.id))
            {
                assert!(
                    !b.overlaps(&q.aabb(), 0.0),
                    "{id}: {} overlaps {}",
                    o.kind.name(),
                    q.kind.name()
                );
            }
            assert!(!o.state.cooked && !o.state.open && !o.state.on && !o.state.broken);
        }
    }
}

#[test]
fn seeds_vary_states_and_hide_some_objects() {
    let (mut hidden, mut dirty, mut water, mut in_basin, mut total) = (0, 0, 0, 0, 0);
    for id in (1..=30).chain(301..=310) {
        for seed in 0..4 {
            let w = generate(id, seed).expect("valid");
            for o in w.live().filter(|o| !o.is_fixed()) {
                total += 1;
                hidden += w.is_hidden(o.id) as usize;
                dirty += o.state.dirty as usize;
                water += (o.state.liquid == Some(crate::world::Liquid::Water)) as usize;
                in_basin += o.parent.is_some_and(|p| w.obj(p).kind == T::SinkBasin) as usize;
            }
            assert!(w.live().all(|o| !o.state.open), "openables start closed");
            assert!(w
                .live()
                .filter(|o| matches!(
                    o.kind,
                    T::Faucet
                        | T::StoveBurner
                        | T::StoveKnob
                        | T::Microwave
                        | T::Toaster
                        | T::CoffeeMachine
                        | T::Television
                ))
                .all(|o| !o.state.on));
        }
    }
    assert!(hidden * 10 > total, "{hidden} of {total} hidden");
    assert!(
        dirty > 20 && water > 3 && in_basin > 3,
        "dirty {dirty} water {water} basin {in_basin}"
    );
    assert!(T::Mug.has(Affordances::DIRTYABLE));
}

#[test]
#[ignore = "prints statistics; run with --ignored --nocapture"]
fn print_statistics() {
    for room in RoomType::ALL {
        let (mut furn, mut small, mut free, mut att) =
            (Vec::new(), Vec::new(), Vec::new(), Vec::new());
        for i in 1..=FLOORPLANS_PER_ROOM {
            let id = room.base_id() + i;
            let p = plan(id).expect("valid");
            furn.push(p.world.objects.len() - 5);
            free.push(p.free.len());
            att.push(p.attempts.unwrap_or(0));
            for seed in 0..5 {
                let w = generate(id, seed).expect("valid");
                small.push(w.objects.len() - p.world.objects.len());
            }
        }
        let mm = |v: &Vec<usize>| {
            (
                v.iter().min().copied(),
                v.iter().max().copied(),
                v.iter().sum::<usize>() / v.len(),
            )
        };
        println!(
            "{}: furniture {:?} small {:?} free cells {:?} attempts max {:?}",
            room.name(),
            mm(&furn),
            mm(&small),
            mm(&free),
            att.iter().max()
        );
    }
}

#[test]
#[ignore = "prints one episode; FP=<id> ... --ignored --nocapture"]
fn dump_episode() {
    let id: u32 = std::env::var("FP")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(1);
    let w = generate(id, 3).expect("valid");
    let grid = Physics::new(&w).nav_grid(&w);
    println!("room {} x {}", w.room.width, w.room.depth);
    for gz in (0..grid.nz).rev() {
        let row: String = (0..grid.nx)
            .map(|gx| {
                if (gx, gz) == (w.agent.gx, w.agent.gz) {
                    'A'
                } else if grid.is_free(gx, gz) {
                    '.'
                } else {
                    '#'
                }
            })
            .collect();
        println!("{row}");
    }
    for o in w.live() {
        let b = o.aabb();
        let par = o
            .parent
            .map(|p| format!("{} {}", w.obj(p).kind.name(), p.0))
            .unwrap_or_default();
        println!(
            "{:3} {:16} yaw {} [{:.2} {:.2} {:.2}]-[{:.2} {:.2} {:.2}] {par} {:?}",
            o.id.0,
            o.kind.name(),
            o.yaw,
            b.min.x,
            b.min.y,
            b.min.z,
            b.max.x,
            b.max.y,
            b.max.z,
            o.link
        );
    }
}

#[test]
#[ignore = "timing; run in release with --ignored --nocapture"]
fn time_generation() {
    for id in floorplan_ids() {
        let _ = generate(id, 0);
    }
    let t = std::time::Instant::now();
    let mut n = 0;
    for seed in 0..20 {
        for id in floorplan_ids() {
            std::hint::black_box(generate(id, seed).expect("valid"));
            n += 1;
        }
    }
    println!(
        "{:.3} ms per episode",
        t.elapsed().as_secs_f64() * 1e3 / n as f64
    );
}

#[test]
fn some_objects_rest_in_dishes() {
    let mut nested = 0;
    for id in 1..=30 {
        for seed in 0..4 {
            let w = generate(id, seed).expect("valid");
            nested += w
                .live()
                .filter(|o| o.parent.is_some_and(|p| !w.obj(p).is_fixed()))
                .count();
        }
    }
    assert!(nested >= 10, "{nested} objects on plates, in bowls or pots");
}

#[test]
fn usual_furniture_is_what_half_the_floorplans_have() {
    for room in RoomType::ALL {
        let mut counts: std::collections::BTreeMap<T, u32> = Default::default();
        for i in 1..=FLOORPLANS_PER_ROOM {
            let w = floorplan(room.base_id() + i).expect("valid");
            let mut kinds: Vec<T> = w
                .live()
                .filter(|o| o.kind.has(Affordances::RECEPTACLE))
                .map(|o| o.kind)
                .collect();
            kinds.sort();
            kinds.dedup();
            for k in kinds {
                *counts.entry(k).or_default() += 1;
            }
        }
        let usual: Vec<T> = counts
            .iter()
            .filter(|(_, n)| **n * 2 >= FLOORPLANS_PER_ROOM)
            .map(|(k, _)| *k)
            .collect();
        let mut listed = usual_furniture(room).to_vec();
        listed.sort();
        assert_eq!(listed, usual, "{room:?}: counts {counts:?}");
    }
}

#[test]
fn every_placed_type_has_somewhere_to_go_in_each_of_its_rooms() {
    for t in T::ALL.iter().filter(|t| !t.info().fixed) {
        let places: Vec<T> = receptacles_of(*t).collect();
        if t.info().rooms == crate::catalog::Rooms::NONE {
            assert!(places.is_empty(), "{} is never placed", t.name());
            continue;
        }
        for p in &places {
            assert!(p.has(Affordances::RECEPTACLE), "{}: {}", t.name(), p.name());
            assert_ne!(p, t, "{} inside itself", t.name());
        }
        for room in RoomType::ALL {
            if t.info().rooms.0 & room.rooms_bit() == 0 {
                continue;
            }
            assert!(
                places.iter().any(|p| usual_furniture(room).contains(p)
                    || p.info().rooms.0 & room.rooms_bit() != 0),
                "{} has no place in a {}",
                t.name(),
                room.name()
            );
        }
    }
}

/// For every staple of every room type, the receptacle types it started on
/// over the room type's floorplans (seeds 0-2).
fn starting_places() -> Vec<(RoomType, T, std::collections::BTreeMap<T, usize>)> {
    let mut out = vec![];
    for room in RoomType::ALL {
        let mut by: std::collections::BTreeMap<T, std::collections::BTreeMap<T, usize>> =
            Default::default();
        for i in 1..=FLOORPLANS_PER_ROOM {
            for seed in 0..3 {
                let w = generate(room.base_id() + i, seed).expect("valid");
                for o in w.live().filter(|o| !o.is_fixed()) {
                    let p = w.obj(o.parent.expect("placed")).kind;
                    *by.entry(o.kind).or_default().entry(p).or_default() += 1;
                }
            }
        }
        for t in staple_objects(room) {
            out.push((room, t, by.remove(&t).unwrap_or_default()));
        }
    }
    out
}

#[test]
fn staples_start_in_several_places() {
    for (room, t, places) in starting_places() {
        let n: usize = places.values().sum();
        assert!(n >= 30, "{room:?}: {} placed {n} times", t.name());
        // Towels hang on their holders (a spare hand towel lies in a cabinet).
        if matches!(t, T::Towel | T::HandTowel) {
            continue;
        }
        assert!(
            places.len() >= 2,
            "{room:?}: {} always starts on {places:?}",
            t.name()
        );
        // No type lives in one place almost always (a pillow on the bed).
        let top = places.values().max().copied().unwrap_or(0);
        assert!(
            top * 100 <= n * 95,
            "{room:?}: {} starts on {places:?}",
            t.name()
        );
    }
}

#[test]
fn pillows_start_off_the_bed_and_off_the_sofa() {
    let places = starting_places();
    let of = |room: RoomType| {
        places
            .iter()
            .find(|(r, t, _)| *r == room && *t == T::Pillow)
            .map(|(_, _, p)| p.clone())
            .expect("a staple")
    };
    let bedroom = of(RoomType::Bedroom);
    let living = of(RoomType::LivingRoom);
    for k in [T::Bed, T::Dresser] {
        assert!(bedroom.get(&k).copied().unwrap_or(0) >= 5, "{bedroom:?}");
    }
    for k in [T::Sofa, T::ArmChair] {
        assert!(living.get(&k).copied().unwrap_or(0) >= 5, "{living:?}");
    }
}

#[test]
fn objects_start_where_a_standing_agent_can_get_at_them() {
    let mut in_low_cabinets = 0;
    for id in floorplan_ids() {
        for seed in SEEDS {
            let w = generate(id, seed).expect("valid");
            for o in w.live().filter(|o| !o.is_fixed()) {
                let p = w.obj(o.parent.expect("placed"));
                // Behind a shower curtain or glass, out of sight.
                assert_ne!(p.kind, T::BathtubBasin, "{id}/{seed}: {}", o.kind.name());
                let sb = p.support_box();
                if p.kind != T::Cabinet || sb.min.y >= 0.5 {
                    continue;
                }
                // Under a counter, only the front of a cabinet is in view.
                let b = o.aabb();
                let gap = match p.yaw % 4 {
                    0 => b.min.z - sb.min.z,
                    1 => b.min.x - sb.min.x,
                    2 => sb.max.z - b.max.z,
                    _ => sb.max.x - b.max.x,
                };
                assert!(
                    gap <= super::placement::LOW_CABINET_DEPTH + 1e-4,
                    "{id}/{seed}: {} {gap:.2} m deep in a cabinet",
                    o.kind.name()
                );
                in_low_cabinets += 1;
            }
        }
    }
    assert!(in_low_cabinets > 200, "{in_low_cabinets}");
}
