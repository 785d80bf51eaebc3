//! Tests of the rapier mirror on hand-built worlds.

use super::*;
use crate::world::RoomType;
use crate::ObjectType;

fn empty_world() -> World {
    let mut w = World::empty(RoomType::Kitchen, 4.0, 4.0);
    w.agent.gx = 4;
    w.agent.gz = 4;
    w.agent.pitch = 30;
    w
}

/// A counter with aabb x [1.5, 2.5], y [0, 0.9], z [2.7, 3.3], plus a thick floor.
fn kitchen() -> (World, ObjectId, ObjectId) {
    let mut w = empty_world();
    let floor = w.add(
        ObjectType::Floor,
        Vec3::new(2.0, -0.01, 2.0),
        0,
        Vec3::new(4.0, 0.1, 4.0),
        None,
    );
    let counter = w.add(
        ObjectType::CounterTop,
        Vec3::new(2.0, 0.0, 3.0),
        0,
        Vec3::new(1.0, 0.9, 0.6),
        None,
    );
    (w, floor, counter)
}

fn close(a: f32, b: f32) -> bool {
    (a - b).abs() < 1e-4
}

#[test]
fn ray_distance_to_a_box_is_exact() {
    let (w, floor, counter) = kitchen();
    let p = Physics::new(&w);
    assert_eq!(p.collider_count(), 2);
    let h = p
        .cast_ray(Vec3::new(2.0, 0.5, 0.5), Vec3::new(0.0, 0.0, 1.0), 10.0)
        .unwrap();
    assert_eq!(h.object, counter);
    assert!(close(h.distance, 2.2), "{h:?}");
    assert!(close(h.point.z, 2.7) && close(h.point.x, 2.0) && close(h.point.y, 0.5));
    // Non-unit direction: distance is along the normalised ray.
    let h = p
        .cast_ray(Vec3::new(2.0, 2.0, 3.0), Vec3::new(0.0, -5.0, 0.0), 10.0)
        .unwrap();
    assert_eq!(h.object, counter);
    assert!(close(h.distance, 1.1), "{h:?}");
    // Too short, or missing everything but the floor.
    assert_eq!(
        p.cast_ray(Vec3::new(2.0, 0.5, 0.5), Vec3::new(0.0, 0.0, 1.0), 2.1),
        None
    );
    let h = p
        .cast_ray(Vec3::new(0.5, 1.0, 0.5), Vec3::new(0.0, -1.0, 0.0), 5.0)
        .unwrap();
    assert_eq!(h.object, floor);
    assert!(close(h.distance, 1.0 - 0.09), "{h:?}");
    assert_eq!(
        p.cast_ray(Vec3::new(0.5, 1.0, 0.5), Vec3::new(0.0, 1.0, 0.0), 5.0),
        None
    );
    assert_eq!(p.cast_ray(Vec3::new(0.5, 1.0, 0.5), Vec3::ZERO, 5.0), None);
}

#[test]
fn ray_ties_go_to_the_lowest_id_whatever_the_history() {
    let mut w = empty_world();
    // Two boxes side by side sharing the face x = 2; their fronts are at z = 2.
    let a = w.add(
        ObjectType::CounterTop,
        Vec3::new(1.5, 0.0, 2.5),
        0,
        Vec3::new(1.0, 0.9, 1.0),
        None,
    );
    let b = w.add(
        ObjectType::CounterTop,
        Vec3::new(2.5, 0.0, 2.5),
        0,
        Vec3::new(1.0, 0.9, 1.0),
        None,
    );
    let ray = |p: &Physics| {
        p.cast_ray(Vec3::new(2.0, 0.5, 0.5), Vec3::new(0.0, 0.0, 1.0), 5.0)
            .unwrap()
    };
    let fresh = Physics::new(&w);
    assert_eq!(ray(&fresh).object, a);
    assert!(close(ray(&fresh).distance, 1.5));
    // Built in another order: b first, then a appears.
    let mut w2 = w.clone();
    w2.obj_mut(a).alive = false;
    let mut p = Physics::new(&w2);
    assert_eq!(ray(&p).object, b);
    p.sync(&w);
    assert_eq!(ray(&p).object, a);
}

#[test]
fn agent_fits_in_the_open_but_not_next_to_the_counter() {
    let (mut w, _, _) = kitchen();
    let p = Physics::new(&w);
    assert!(p.agent_fits(&w, 1.0, 1.0));
    assert!(p.agent_fits(&w, 2.0, 2.45)); // 0.25 from the counter front
    assert!(!p.agent_fits(&w, 2.0, 2.6)); // 0.1 from it
    assert!(!p.agent_fits(&w, 2.0, 3.0)); // inside it
    assert!(p.agent_fits(&w, 2.0, 3.5)); // exactly 0.2 behind it: touching is fine
    assert!(!p.agent_fits(&w, 2.0, 3.49));
    // The capsule is round: diagonal to the counter corner (1.5, 2.7) at 0.226 m.
    assert!(p.agent_fits(&w, 1.5 - 0.16, 2.7 - 0.16));
    assert!(!p.agent_fits(&w, 1.5 - 0.1, 2.7 - 0.1));
    // Room rectangle.
    assert!(!p.agent_fits(&w, 0.1, 1.0));
    assert!(!p.agent_fits(&w, 1.0, 3.85));
    assert!(p.agent_fits(&w, 0.25, 0.25));
    // Small objects do not block; a fixed lamp does.
    w.add(
        ObjectType::Apple,
        Vec3::new(1.0, 0.0, 1.0),
        0,
        Vec3::new(0.1, 0.1, 0.1),
        None,
    );
    let lamp = w.add(
        ObjectType::FloorLamp,
        Vec3::new(3.0, 0.0, 1.0),
        0,
        Vec3::new(0.35, 1.6, 0.35),
        None,
    );
    let p = Physics::new(&w);
    assert!(p.agent_fits(&w, 1.0, 1.0));
    assert!(!p.agent_fits(&w, 3.0, 1.0));
    assert!(!p.agent_fits(&w, 3.0, 1.3));
    assert!(p.agent_fits(&w, 3.0, 1.4));
    // A lamp hanging above 1.8 m does not block.
    w.obj_mut(lamp).pos.y = 1.81;
    let p = Physics::new(&w);
    assert!(p.agent_fits(&w, 3.0, 1.0));
}

#[test]
fn nav_grid_counts_free_cells() {
    let w = empty_world();
    let p = Physics::new(&w);
    assert_eq!(p.collider_count(), 0);
    assert_eq!(
        p.cast_ray(Vec3::new(1.0, 1.0, 1.0), Vec3::new(0.0, -1.0, 0.0), 9.0),
        None
    );
    let b = Aabb::from_center(Vec3::new(1.0, 1.0, 1.0), Vec3::new(0.1, 0.1, 0.1));
    assert!(!p.box_collides(&w, &b, &[]));
    assert!(p.line_of_sight(&w, Vec3::new(1.0, 1.0, 1.0), Vec3::new(3.0, 0.5, 3.0), &[]));
    let g = p.nav_grid(&w);
    assert_eq!((g.nx, g.nz), (17, 17));
    assert_eq!(g.count(), 15 * 15);
    assert!(!g.is_free(0, 5) && g.is_free(1, 5) && !g.is_free(16, 5) && !g.is_free(-1, 5));
    let (w, _, _) = kitchen();
    let g = Physics::new(&w).nav_grid(&w);
    // x cells 1.5 ..= 2.5 are blocked (1.25 and 2.75 are 0.25 away); z cells 2.75,
    // 3.0 and 3.25 are inside, 2.5 and 3.5 exactly touch (allowed).
    for gz in 11..=13 {
        for gx in 6..=10 {
            assert!(!g.is_free(gx, gz), "({gx}, {gz})");
        }
        assert!(g.is_free(5, gz) && g.is_free(11, gz));
    }
    assert!(g.is_free(8, 10) && g.is_free(8, 14));
    assert_eq!(g.count(), 15 * 15 - 15);
}

#[test]
fn box_collides_honours_ignore_lists_and_touching_faces() {
    let (mut w, floor, counter) = kitchen();
    let apple = w.add(
        ObjectType::Apple,
        Vec3::new(2.0, 0.9, 3.0),
        0,
        Vec3::new(0.1, 0.1, 0.1),
        Some(counter),
    );
    let p = Physics::new(&w);
    let bx = |min: [f32; 3], max: [f32; 3]| Aabb {
        min: Vec3::new(min[0], min[1], min[2]),
        max: Vec3::new(max[0], max[1], max[2]),
    };
    // Into the counter's side.
    let b = bx([1.0, 0.2, 2.9], [1.6, 0.4, 3.1]);
    assert!(p.box_collides(&w, &b, &[]));
    assert!(!p.box_collides(&w, &b, &[counter]));
    // Resting on the counter top: touching faces.
    let b = bx([1.6, 0.9, 2.8], [1.8, 1.1, 2.9]);
    assert!(!p.box_collides(&w, &b, &[]));
    // Sunk 0.5 mm: still touching; 5 mm: colliding.
    let b = bx([1.6, 0.8995, 2.8], [1.8, 1.1, 2.9]);
    assert!(!p.box_collides(&w, &b, &[]));
    let b = bx([1.6, 0.895, 2.8], [1.8, 1.1, 2.9]);
    assert!(p.box_collides(&w, &b, &[]));
    // Against the apple: ignoring the counter ignores what rests on it.
    let b = bx([1.98, 0.95, 2.98], [2.2, 1.2, 3.2]);
    assert!(p.box_collides(&w, &b, &[]));
    assert!(p.box_collides(&w, &b, &[floor]));
    assert!(!p.box_collides(&w, &b, &[apple]));
    assert!(!p.box_collides(&w, &b, &[counter]));
    // The floor never collides.
    let b = bx([0.5, 0.0, 0.5], [0.7, 0.2, 0.7]);
    assert!(!p.box_collides(&w, &b, &[]));
    // Leaving the room rectangle or sinking into the floor collides; touching does not.
    assert!(p.box_collides(&w, &bx([-0.05, 1.0, 1.0], [0.1, 1.2, 1.2]), &[]));
    assert!(p.box_collides(&w, &bx([3.9, 1.0, 1.0], [4.1, 1.2, 1.2]), &[]));
    assert!(p.box_collides(&w, &bx([1.0, 1.0, 3.9], [1.2, 1.2, 4.01]), &[]));
    assert!(p.box_collides(&w, &bx([1.0, -0.1, 1.0], [1.2, 0.1, 1.2]), &[]));
    assert!(!p.box_collides(&w, &bx([0.0, 0.0, 0.0], [0.2, 1.2, 4.0]), &[]));
    let mut out = Vec::new();
    p.overlapping(&w, &bx([1.9, 0.5, 2.9], [2.1, 1.0, 3.1]), &[], &mut out);
    assert_eq!(out, vec![counter, apple]);
    p.overlapping(
        &w,
        &bx([1.9, 0.5, 2.9], [2.1, 1.0, 3.1]),
        &[apple],
        &mut out,
    );
    assert_eq!(out, vec![counter]);
}

#[test]
fn free_spot_avoids_items_and_reports_full_receptacles() {
    let (mut w, _, counter) = kitchen();
    let apple = w.add(
        ObjectType::Apple,
        Vec3::new(1.0, 1.0, 1.0),
        0,
        Vec3::new(0.1, 0.1, 0.1),
        None,
    );
    w.agent.held = Some(apple);
    let p = Physics::new(&w);
    let sb = w.obj(counter).support_box();
    let near = Vec3::new(2.0, 0.9, 3.0);
    let s = p.free_spot(&w, counter, apple, near).unwrap();
    assert!(
        close(s.x, 2.0) && close(s.y, 0.9) && close(s.z, 3.0),
        "{s:?}"
    );
    // Near a corner outside the box: clamped inside.
    let s = p
        .free_spot(&w, counter, apple, Vec3::new(0.0, 0.9, 0.0))
        .unwrap();
    assert!(close(s.x, 1.55) && close(s.z, 2.75), "{s:?}");
    // Occupy the nearest spot with a mug.
    let mug = w.add(
        ObjectType::Mug,
        Vec3::new(2.0, 0.9, 3.0),
        0,
        Vec3::new(0.09, 0.10, 0.09),
        Some(counter),
    );
    let mut p = Physics::new(&w);
    let s = p.free_spot(&w, counter, apple, near).unwrap();
    let placed = Aabb {
        min: Vec3::new(s.x - 0.05, s.y, s.z - 0.05),
        max: Vec3::new(s.x + 0.05, s.y + 0.1, s.z + 0.05),
    };
    assert!(
        !placed.overlaps(&w.obj(mug).aabb(), TOUCH_TOLERANCE),
        "{s:?}"
    );
    assert!(placed.min.x >= sb.min.x - 1e-5 && placed.max.x <= sb.max.x + 1e-5);
    assert!(placed.min.z >= sb.min.z - 1e-5 && placed.max.z <= sb.max.z + 1e-5);
    let d = s.distance_xz(near);
    assert!(d > 0.094 && d < 0.095 + PLACE_STEP + 1e-3, "{d}");
    assert!(!p.box_collides(&w, &placed, &[apple]));
    // Deterministic.
    assert_eq!(p.free_spot(&w, counter, apple, near), Some(s));
    // Too tall for the 0.6 m slab above the top.
    w.obj_mut(apple).size.y = 0.7;
    p.sync(&w);
    assert_eq!(p.free_spot(&w, counter, apple, near), None);
    w.obj_mut(apple).size.y = 0.1;
    // A plate filled by a pot has no room for the apple.
    let plate = w.add(
        ObjectType::Plate,
        Vec3::new(1.7, 0.9, 2.9),
        0,
        Vec3::new(0.25, 0.02, 0.25),
        Some(counter),
    );
    p.sync(&w);
    let s = p
        .free_spot(&w, plate, apple, Vec3::new(1.7, 0.92, 2.9))
        .unwrap();
    assert!(
        close(s.x, 1.7) && close(s.y, 0.92) && close(s.z, 2.9),
        "{s:?}"
    );
    w.add(
        ObjectType::Pot,
        Vec3::new(1.7, 0.92, 2.9),
        0,
        Vec3::new(0.24, 0.16, 0.24),
        Some(plate),
    );
    p.sync(&w);
    assert_eq!(
        p.free_spot(&w, plate, apple, Vec3::new(1.7, 0.92, 2.9)),
        None
    );
    // Too wide for the plate at all.
    w.obj_mut(apple).size.x = 0.3;
    assert_eq!(
        p.free_spot(&w, plate, apple, Vec3::new(1.7, 0.92, 2.9)),
        None
    );
}

#[test]
fn free_spot_inside_a_cabinet_ignores_its_solid_box() {
    let mut w = empty_world();
    let cab = w.add(
        ObjectType::Cabinet,
        Vec3::new(1.0, 0.0, 3.5),
        0,
        Vec3::new(0.5, 0.7, 0.55),
        None,
    );
    // A drawer embedded in the cabinet's box (its own solid box encloses the drawer).
    let drawer = w.add(
        ObjectType::Drawer,
        Vec3::new(1.0, 0.4, 3.5),
        0,
        Vec3::new(0.4, 0.18, 0.4),
        None,
    );
    let cup = w.add(
        ObjectType::Cup,
        Vec3::new(1.0, 1.0, 1.0),
        0,
        Vec3::new(0.08, 0.1, 0.08),
        None,
    );
    w.agent.held = Some(cup);
    let p = Physics::new(&w);
    let sb = w.obj(cab).support_box();
    let s = p.free_spot(&w, cab, cup, Vec3::new(1.0, 0.0, 3.3)).unwrap();
    assert!(close(s.y, sb.min.y), "{s:?}");
    assert!(s.z - 0.04 >= sb.min.z - 1e-5 && close(s.z, 3.3) && close(s.x, 1.0));
    let s = p
        .free_spot(&w, drawer, cup, Vec3::new(1.0, 0.0, 3.5))
        .unwrap();
    assert!(close(s.y, w.obj(drawer).support_box().min.y), "{s:?}");
}

#[test]
fn sync_after_a_move_updates_queries_incrementally() {
    let (mut w, _, counter) = kitchen();
    let apple = w.add(
        ObjectType::Apple,
        Vec3::new(2.0, 0.9, 3.0),
        0,
        Vec3::new(0.1, 0.1, 0.1),
        Some(counter),
    );
    let mut p = Physics::new(&w);
    let front = |p: &Physics| {
        p.cast_ray(Vec3::new(2.0, 0.5, 0.5), Vec3::new(0.0, 0.0, 1.0), 10.0)
            .map(|h| (h.object, h.distance))
    };
    let down = |p: &Physics| {
        p.cast_ray(Vec3::new(2.0, 2.0, 3.4), Vec3::new(0.0, -1.0, 0.0), 10.0)
            .map(|h| h.object)
    };
    assert_eq!(front(&p).map(|h| h.0), Some(counter));
    assert_eq!(down(&p), Some(ObjectId(0)));
    let count = p.collider_count();
    p.sync(&w);
    assert_eq!(p.collider_count(), count);
    w.translate(counter, Vec3::new(0.0, 0.0, 0.5));
    // Not yet synced: the mirror is stale.
    assert!(close(front(&p).unwrap().1, 2.2));
    p.sync(&w);
    let (o, d) = front(&p).unwrap();
    assert_eq!(o, counter);
    assert!(close(d, 2.7), "{d}");
    assert_eq!(down(&p), Some(counter));
    assert_eq!(p.mirrored_box(apple), Some(w.obj(apple).aabb()));
    // Same answers as a fresh mirror.
    let fresh = Physics::new(&w);
    assert_eq!(front(&fresh), front(&p));
    // Many moves keep one tree leaf per collider and do not grow the tree.
    let mem = p.bvh.heap_memory_size();
    for i in 0..1000 {
        let dz = if i % 2 == 0 { 0.1 } else { -0.1 };
        w.translate(counter, Vec3::new(0.0, 0.0, dz));
        p.sync(&w);
    }
    assert_eq!(p.bvh.leaf_count() as usize, p.collider_count());
    assert_eq!(p.bvh.heap_memory_size(), mem);
    assert!(close(front(&p).unwrap().1, 2.7));
    // A dead object disappears.
    w.obj_mut(counter).alive = false;
    p.sync(&w);
    assert!(!p.is_mirrored(counter));
    assert_eq!(front(&p), None);
    assert_eq!(p.collider_count(), count - 1);
}

#[test]
fn held_objects_and_their_contents_are_not_mirrored() {
    let (mut w, _, counter) = kitchen();
    let pot = w.add(
        ObjectType::Pot,
        Vec3::new(2.0, 0.9, 3.0),
        0,
        Vec3::new(0.24, 0.16, 0.24),
        Some(counter),
    );
    let potato = w.add(
        ObjectType::Potato,
        Vec3::new(2.0, 0.92, 3.0),
        0,
        Vec3::new(0.09, 0.07, 0.12),
        Some(pot),
    );
    let mut p = Physics::new(&w);
    let down = |p: &Physics| {
        p.cast_ray(Vec3::new(2.0, 2.0, 3.0), Vec3::new(0.0, -1.0, 0.0), 10.0)
            .map(|h| h.object)
    };
    assert_eq!(down(&p), Some(pot));
    assert_eq!(p.collider_count(), 4);
    // Pick up the pot (with the potato in it) and carry it to the agent.
    w.obj_mut(pot).parent = None;
    w.agent.held = Some(pot);
    w.translate(pot, Vec3::new(-1.0, 0.25, -1.5));
    p.sync(&w);
    assert_eq!(p.collider_count(), 2);
    assert!(!p.is_mirrored(pot) && !p.is_mirrored(potato));
    assert_eq!(down(&p), Some(counter));
    let held_box = w.obj(pot).aabb();
    assert!(!p.box_collides(&w, &held_box, &[]));
    assert_eq!(
        p.cast_ray(Vec3::new(1.0, 1.2, 0.5), Vec3::new(0.0, 0.0, 1.0), 3.0),
        None
    );
    assert_eq!(Physics::new(&w).collider_count(), 2);
    // Put it back down: mirrored again.
    w.agent.held = None;
    w.obj_mut(pot).parent = Some(counter);
    w.translate(pot, Vec3::new(1.0, -0.25, 1.5));
    p.sync(&w);
    assert_eq!(p.collider_count(), 4);
    assert_eq!(down(&p), Some(pot));
}

#[test]
fn line_of_sight_sees_through_the_target_and_its_receptacle() {
    let (mut w, _, counter) = kitchen();
    let apple = w.add(
        ObjectType::Apple,
        Vec3::new(2.0, 0.9, 2.8),
        0,
        Vec3::new(0.1, 0.1, 0.1),
        Some(counter),
    );
    let eye = Vec3::new(2.0, 1.5, 1.0);
    let target = w.obj(apple).center();
    let p = Physics::new(&w);
    assert!(p.line_of_sight(&w, eye, target, &[apple]));
    assert!(!p.line_of_sight(&w, eye, target, &[]));
    // Behind the counter, seen through it only if the counter is ignored.
    let behind = Vec3::new(2.0, 0.5, 3.6);
    assert!(!p.line_of_sight(&w, eye, behind, &[]));
    assert!(p.line_of_sight(&w, eye, behind, &[counter]));
    // A wall in between blocks.
    w.add(
        ObjectType::Wall,
        Vec3::new(2.0, 0.0, 2.0),
        0,
        Vec3::new(1.0, 2.6, 0.1),
        None,
    );
    let p = Physics::new(&w);
    assert!(!p.line_of_sight(&w, eye, target, &[apple]));
    let h = p
        .cast_ray_ignoring(&w, eye, target - eye, 5.0, &[], false)
        .unwrap();
    assert_eq!(w.obj(h.object).kind, ObjectType::Wall);
}

/// Rough timings for ~200 objects (run with `--ignored --nocapture`, release mode).
#[test]
#[ignore]
fn timing_with_200_objects() {
    use std::time::Instant;
    let (mut w, _, counter) = kitchen();
    let mut k = 0u32;
    while w.objects.len() < 200 {
        let (x, z) = (
            (k % 14) as f32 * 0.25 + 0.3,
            (k / 14 % 14) as f32 * 0.25 + 0.3,
        );
        w.add(
            ObjectType::Apple,
            Vec3::new(x, 0.0, z),
            0,
            Vec3::new(0.1, 0.1, 0.1),
            Some(counter),
        );
        k += 1;
    }
    let mut p = Physics::new(&w);
    let n = 100_000;
    let t = Instant::now();
    let mut c = 0;
    for i in 0..n {
        c += p.agent_fits(&w, 0.25 + (i % 15) as f32 * 0.25, 2.0) as usize;
    }
    println!("agent_fits {:?}/call ({c})", t.elapsed() / n);
    let t = Instant::now();
    for i in 0..n {
        let x = 0.3 + (i % 40) as f32 * 0.08;
        let b = Aabb {
            min: Vec3::new(x, 0.05, 1.0),
            max: Vec3::new(x + 0.1, 0.15, 1.1),
        };
        c += p.box_collides(&w, &b, &[]) as usize;
    }
    println!("box_collides {:?}/call ({c})", t.elapsed() / n);
    let t = Instant::now();
    for i in 0..n {
        let d = Vec3::new((i % 7) as f32 * 0.1 - 0.3, -0.5, 1.0);
        c += p.cast_ray(Vec3::new(2.0, 1.5, 0.3), d, 5.0).is_some() as usize;
    }
    println!("cast_ray {:?}/call ({c})", t.elapsed() / n);
    let t = Instant::now();
    for _ in 0..n {
        p.sync(&w);
    }
    println!("sync (no change) {:?}/call", t.elapsed() / n);
    let t = Instant::now();
    for i in 0..n {
        let dz = if i % 2 == 0 { 0.01 } else { -0.01 };
        w.obj_mut(ObjectId(100)).pos.z += dz;
        p.sync(&w);
    }
    println!("sync (one moved) {:?}/call", t.elapsed() / n);
}

#[test]
fn sync_onto_a_different_world_matches_a_fresh_mirror() {
    let (mut w, _, counter) = kitchen();
    w.add(
        ObjectType::Apple,
        Vec3::new(2.0, 0.9, 3.0),
        0,
        Vec3::new(0.1, 0.1, 0.1),
        Some(counter),
    );
    let mut p = Physics::new(&w);
    assert_eq!(p.collider_count(), 3);
    let empty = empty_world();
    p.sync(&empty);
    assert_eq!(p.collider_count(), 0);
    assert!(!p.is_mirrored(counter));
    let (k, _, _) = kitchen();
    p.sync(&k);
    assert_eq!(p.collider_count(), 2);
    let ray = |p: &Physics| p.cast_ray(Vec3::new(2.0, 2.0, 3.0), Vec3::new(0.0, -1.0, 0.0), 5.0);
    assert_eq!(ray(&p), ray(&Physics::new(&k)));
    assert_eq!(ray(&p).map(|h| h.object), Some(counter));
}
