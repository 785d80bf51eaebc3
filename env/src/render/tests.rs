//! Renderer tests on hand-built worlds.

use super::*;
use crate::catalog::ObjectType as T;
use crate::geom::Aabb;
use crate::world::RoomType;
use crate::world::{Liquid, ObjectId};

fn empty() -> World {
    let mut w = World::empty(RoomType::Kitchen, 4.0, 4.0);
    w.agent.gx = 8;
    w.agent.gz = 4;
    w.agent.pitch = 0;
    w
}

fn v(x: f32, y: f32, z: f32) -> Vec3 {
    Vec3::new(x, y, z)
}

/// A floor and four walls.
fn walled() -> World {
    let mut w = empty();
    w.add(T::Floor, v(2.0, -0.01, 2.0), 0, v(4.0, 0.01, 4.0), None);
    w.add(T::Wall, v(2.0, 0.0, -0.05), 0, v(4.0, 2.6, 0.1), None);
    w.add(T::Wall, v(2.0, 0.0, 4.05), 2, v(4.0, 2.6, 0.1), None);
    w.add(T::Wall, v(-0.05, 0.0, 2.0), 3, v(0.1, 2.6, 4.0), None);
    w.add(T::Wall, v(4.05, 0.0, 2.0), 1, v(0.1, 2.6, 4.0), None);
    w
}

/// A furnished kitchen corner used by several tests and the sample image.
pub(super) fn sample_room() -> World {
    let mut w = walled();
    let counter = w.add(T::CounterTop, v(2.0, 0.0, 3.7), 0, v(2.4, 0.9, 0.6), None);
    w.add(
        T::Apple,
        v(1.5, 0.9, 3.6),
        0,
        v(0.08, 0.08, 0.08),
        Some(counter),
    );
    let mug = w.add(
        T::Mug,
        v(1.8, 0.9, 3.6),
        0,
        v(0.09, 0.1, 0.09),
        Some(counter),
    );
    w.obj_mut(mug).state.liquid = Some(Liquid::Coffee);
    w.add(
        T::Bread,
        v(2.3, 0.9, 3.65),
        0,
        v(0.12, 0.12, 0.28),
        Some(counter),
    );
    w.add(
        T::Pot,
        v(2.7, 0.9, 3.65),
        0,
        v(0.24, 0.16, 0.24),
        Some(counter),
    );
    let fridge = w.add(T::Fridge, v(3.55, 0.0, 3.0), 1, v(0.75, 1.8, 0.8), None);
    w.obj_mut(fridge).state.open = true;
    w.add(
        T::Lettuce,
        v(3.55, 0.6, 3.0),
        0,
        v(0.16, 0.15, 0.16),
        Some(fridge),
    );
    let table = w.add(T::DiningTable, v(1.2, 0.0, 2.2), 0, v(1.4, 0.76, 0.9), None);
    let plate = w.add(
        T::Plate,
        v(1.0, 0.76, 2.2),
        0,
        v(0.25, 0.02, 0.25),
        Some(table),
    );
    w.obj_mut(plate).state.dirty = true;
    w.add(
        T::Tomato,
        v(1.5, 0.76, 2.1),
        0,
        v(0.08, 0.07, 0.08),
        Some(table),
    );
    w.add(T::Chair, v(1.2, 0.0, 1.5), 0, v(0.45, 0.9, 0.45), None);
    let cab = w.add(T::Cabinet, v(0.6, 1.5, 3.72), 0, v(0.5, 0.7, 0.55), None);
    let _ = cab;
    let drawer = w.add(T::Drawer, v(1.2, 0.6, 3.65), 0, v(0.5, 0.18, 0.5), None);
    w.obj_mut(drawer).state.open = true;
    w.add(T::GarbageCan, v(0.3, 0.0, 0.5), 0, v(0.35, 0.5, 0.35), None);
    w.add(T::Window, v(2.0, 1.2, 3.98), 0, v(1.0, 1.0, 0.04), None);
    let b = w.add(
        T::StoveBurner,
        v(2.9, 0.9, 3.5),
        0,
        v(0.22, 0.02, 0.22),
        Some(counter),
    );
    w.obj_mut(b).state.on = true;
    w.agent = Agent {
        gx: 8,
        gz: 4,
        heading: 0,
        pitch: 30,
        held: None,
    };
    w
}

fn cam(eye: Vec3, yaw: f32, pitch: f32, w: usize, h: usize) -> Camera {
    Camera {
        eye,
        yaw_deg: yaw,
        pitch_deg: pitch,
        fov_deg: FOV_DEG,
        width: w,
        height: h,
    }
}

fn at(f: &Frame, x: usize, y: usize) -> (u32, f32) {
    (f.instance[y * f.width + x], f.depth[y * f.width + x])
}

#[test]
fn basis_is_right_handed_for_images_and_up_is_up() {
    let c = cam(v(0.0, 1.5, 0.0), 0.0, 0.0, 10, 10);
    let (f, r, u) = c.basis();
    assert!((f.z - 1.0).abs() < 1e-6 && (r.x - 1.0).abs() < 1e-6 && (u.y - 1.0).abs() < 1e-6);
    let c = cam(v(0.0, 1.5, 0.0), 90.0, 30.0, 10, 10);
    let (f, _, u) = c.basis();
    assert!(
        f.x > 0.8 && f.y < -0.4 && u.y > 0.8 && u.x > 0.4,
        "{f:?} {u:?}"
    );
}

#[test]
fn centre_depth_is_the_analytic_distance_to_a_wall() {
    let w = walled();
    let eye = v(2.0, 1.5, 1.0);
    // Facing +z: the far wall's inner face is at z = 4.0.
    let f = render(&w, &cam(eye, 0.0, 0.0, 301, 301));
    let (inst, d) = at(&f, 150, 150);
    assert_eq!(inst, ObjectId(2).instance());
    assert!((d - 3.0).abs() < 1e-3, "{d}");
    // Planar depth is the same across a fronto-parallel wall.
    let (_, d2) = at(&f, 90, 120);
    assert!((d2 - 3.0).abs() < 1e-3, "{d2}");
    // Facing +x: wall at x = 4.0.
    let f = render(&w, &cam(eye, 90.0, 0.0, 301, 301));
    let (inst, d) = at(&f, 150, 150);
    assert_eq!(inst, ObjectId(4).instance());
    assert!((d - 2.0).abs() < 1e-3, "{d}");
    // Looking 30 degrees down at the floor: 1.5 / sin(30) along the axis.
    let f = render(&w, &cam(eye, 0.0, 30.0, 301, 301));
    let (inst, d) = at(&f, 150, 150);
    assert_eq!(inst, ObjectId(0).instance());
    assert!((d - 3.0).abs() < 1e-3, "{d}");
}

#[test]
fn a_box_in_front_of_the_camera_has_its_analytic_depth() {
    let mut w = empty();
    let b = w.add(T::Dresser, v(2.0, 1.0, 2.5), 0, v(1.0, 1.0, 0.5), None);
    let f = render(&w, &cam(v(2.0, 1.5, 1.0), 0.0, 0.0, 128, 128));
    let (inst, d) = at(&f, 64, 64);
    assert_eq!(inst, b.instance());
    assert!((d - 1.25).abs() < 1e-3, "{d}");
    // Beside the box at the horizon there is nothing: infinite depth, id 0.
    assert_eq!(at(&f, 2, 64), (0, f32::INFINITY));
    assert_eq!(&f.rgb[(64 * 128 + 2) * 3..][..3], &VOID);
    assert_ne!(&f.rgb[(64 * 128 + 64) * 3..][..3], &VOID);
    // Above it, the ceiling at 2.6 m: id 0 but a finite depth.
    let (inst, d) = at(&f, 64, 2);
    assert_eq!(inst, 0);
    assert!(d.is_finite() && d > 1.0, "{d}");
}

#[test]
fn the_nearer_box_wins_the_centre_pixel() {
    let mut w = empty();
    let far = w.add(T::Dresser, v(2.0, 0.5, 3.5), 0, v(8.0, 2.0, 0.3), None);
    let near = w.add(T::Ottoman, v(2.0, 1.3, 2.0), 0, v(0.3, 0.4, 0.3), None);
    let f = render(&w, &cam(v(2.0, 1.5, 0.5), 0.0, 0.0, 100, 100));
    let (inst, d) = at(&f, 50, 50);
    assert_eq!(inst, near.instance());
    assert!((d - 1.35).abs() < 1e-3, "{d}");
    assert_eq!(at(&f, 5, 50).0, far.instance());
    // Drawing order does not matter.
    let mut w2 = empty();
    let near2 = w2.add(T::Ottoman, v(2.0, 1.3, 2.0), 0, v(0.3, 0.4, 0.3), None);
    w2.add(T::Dresser, v(2.0, 0.5, 3.5), 0, v(8.0, 2.0, 0.3), None);
    let f2 = render(&w2, &cam(v(2.0, 1.5, 0.5), 0.0, 0.0, 100, 100));
    assert_eq!(at(&f2, 50, 50).0, near2.instance());
}

#[test]
fn image_rows_start_at_the_top_and_columns_at_the_left() {
    let mut w = empty();
    let high = w.add(T::Ottoman, v(2.0, 2.2, 3.0), 0, v(0.4, 0.3, 0.3), None);
    let right = w.add(T::Ottoman, v(3.0, 1.35, 3.0), 0, v(0.4, 0.3, 0.3), None);
    let f = render(&w, &cam(v(2.0, 1.5, 1.0), 0.0, 0.0, 100, 100));
    let rows: Vec<usize> = (0..100)
        .filter(|&y| at(&f, 50, y).0 == high.instance())
        .collect();
    assert!(!rows.is_empty() && rows.iter().all(|&y| y < 50), "{rows:?}");
    let cols: Vec<usize> = (0..100)
        .filter(|&x| at(&f, x, 50).0 == right.instance())
        .collect();
    assert!(!cols.is_empty() && cols.iter().all(|&x| x > 50), "{cols:?}");
}

fn fridge_world(open: bool) -> (World, ObjectId, ObjectId) {
    let mut w = walled();
    let fridge = w.add(T::Fridge, v(2.0, 0.0, 3.6), 0, v(0.8, 1.8, 0.75), None);
    w.obj_mut(fridge).state.open = open;
    let sb: Aabb = w.obj(fridge).support_box();
    let apple = w.add(
        T::Apple,
        v(2.0, sb.min.y + 0.8, 3.6),
        0,
        v(0.08, 0.08, 0.08),
        Some(fridge),
    );
    (w, fridge, apple)
}

#[test]
fn a_closed_fridge_hides_its_apple_and_an_open_one_shows_it() {
    let c = cam(v(2.0, 1.2, 2.0), 0.0, 0.0, 300, 300);
    let (w, fridge, apple) = fridge_world(false);
    let f = render(&w, &c);
    assert!(!f.instance.contains(&apple.instance()));
    assert_eq!(at(&f, 150, 150).0, fridge.instance());
    let (w, fridge, apple) = fridge_world(true);
    let f = render(&w, &c);
    let n = f
        .instance
        .iter()
        .filter(|&&i| i == apple.instance())
        .count();
    assert!(n > 20, "{n} apple pixels");
    assert!(f.instance.contains(&fridge.instance()));
    // Even drawn, a closed fridge's box would occlude it: hide it and compare.
    let (mut w2, _, apple2) = fridge_world(false);
    w2.obj_mut(apple2).parent = None;
    let f2 = render(&w2, &c);
    assert!(!f2.instance.contains(&apple2.instance()));
}

#[test]
fn an_open_drawer_slides_out_of_its_front() {
    let mut w = walled();
    let d = w.add(T::Drawer, v(2.0, 0.5, 3.75), 2, v(0.5, 0.2, 0.5), None);
    // Yaw 2 faces +z; look at it from the -z side... its back. Use yaw 0 instead.
    w.obj_mut(d).yaw = 0;
    let c = cam(v(2.0, 1.5, 2.0), 0.0, 45.0, 200, 200);
    let closed = render(&w, &c);
    w.obj_mut(d).state.open = true;
    let open = render(&w, &c);
    let count = |f: &Frame| f.instance.iter().filter(|&&i| i == d.instance()).count();
    assert!(
        count(&open) > count(&closed),
        "{} {}",
        count(&open),
        count(&closed)
    );
    // The tray's near edge is 0.4 m closer: the drawer's nearest pixel depth drops.
    let near = |f: &Frame| {
        f.instance
            .iter()
            .zip(&f.depth)
            .filter(|(i, _)| **i == d.instance())
            .map(|(_, d)| *d)
            .fold(f32::INFINITY, f32::min)
    };
    assert!(near(&open) < near(&closed) - 0.2);
}

/// Camera poses (eye, yaw, pitch) over `sample_room` for the region tests.
fn region_views() -> [(Vec3, f32, f32); 4] {
    [
        (v(2.0, 1.5, 1.0), 0.0, 30.0),
        (v(2.0, 1.5, 1.0), 90.0, 0.0),
        (v(1.0, 1.5, 1.75), 0.0, 60.0),
        (v(3.0, 1.5, 2.0), 270.0, -30.0),
    ]
}

#[test]
fn regions_equal_the_same_rectangle_of_the_full_frame() {
    let w = sample_room();
    for (eye, yaw, pitch) in region_views() {
        let c = cam(eye, yaw, pitch, 300, 300);
        let full = render(&w, &c);
        for (x0, y0, x1, y1) in [
            (0, 0, 7, 7),
            (147, 147, 154, 154),
            (293, 293, 300, 300),
            (10, 200, 60, 260),
            (0, 0, 300, 300),
            (120, 40, 127, 47),
        ] {
            let r = render_region(&w, &c, x0, y0, x1, y1);
            assert_eq!((r.width, r.height), (x1 - x0, y1 - y0));
            for y in y0..y1 {
                for x in x0..x1 {
                    let (fi, fd) = at(&full, x, y);
                    let (ri, rd) = at(&r, x - x0, y - y0);
                    assert_eq!(fi, ri, "instance at {x},{y}");
                    assert_eq!(fd.to_bits(), rd.to_bits(), "depth at {x},{y}");
                }
            }
        }
    }
}

#[test]
fn a_region_within_a_depth_equals_the_full_frame_up_to_that_depth() {
    let w = sample_room();
    let mut cut_any = false;
    for (eye, yaw, pitch) in region_views() {
        let c = cam(eye, yaw, pitch, 120, 120);
        let full = render(&w, &c);
        for depth in [0.3f32, 0.8, 1.5, 2.5, 6.0] {
            for rect in [(0, 0, 120, 120), (30, 50, 90, 110)] {
                let r = render_region_within(&w, &c, rect, depth);
                let kept = with_region_within(&w, &c, rect, depth, |f| f.clone());
                assert_eq!(kept, r, "the kept buffer renders the same frame");
                let (x0, y0, x1, y1) = rect;
                for y in y0..y1 {
                    for x in x0..x1 {
                        let (fi, fd) = at(&full, x, y);
                        let (ri, rd) = at(&r, x - x0, y - y0);
                        if fd <= depth {
                            assert_eq!(fi, ri, "instance at {x},{y} within {depth}");
                            assert_eq!(fd.to_bits(), rd.to_bits(), "depth at {x},{y}");
                        } else {
                            // Beyond the cut a pixel shows what the full frame shows
                            // there or something farther, never something nearer.
                            assert!(rd >= fd, "{x},{y}: {rd} nearer than {fd}");
                            cut_any |= ri != fi;
                        }
                    }
                }
            }
        }
    }
    // The objects wholly beyond the cut were left out somewhere.
    assert!(cut_any);
}

#[test]
fn rendering_is_deterministic() {
    let w = sample_room();
    let c = Camera::egocentric(&w.agent, 300, 300);
    let (a, b) = (render(&w, &c), render(&w, &c));
    assert_eq!(a.rgb, b.rgb);
    assert_eq!(a.instance, b.instance);
    let bits = |f: &Frame| f.depth.iter().map(|d| d.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&a), bits(&b));
}

#[test]
fn any_resolution_works() {
    let w = sample_room();
    for (cw, ch) in [(1, 1), (128, 128), (300, 200), (7, 300)] {
        let f = render(&w, &Camera::egocentric(&w.agent, cw, ch));
        assert_eq!((f.width, f.height), (cw, ch));
        assert_eq!(f.rgb.len(), cw * ch * 3);
        assert_eq!(f.depth.len(), cw * ch);
        assert!(
            f.depth.iter().all(|d| *d > 0.0 && d.is_finite()),
            "closed room"
        );
    }
}

#[test]
fn state_tints_change_colour_not_ids() {
    let mut w = empty();
    let p = w.add(T::Plate, v(2.0, 1.0, 2.0), 0, v(0.5, 0.02, 0.5), None);
    let c = cam(v(2.0, 1.5, 1.6), 0.0, 50.0, 64, 64);
    let clean = render(&w, &c);
    w.obj_mut(p).state.dirty = true;
    let dirty = render(&w, &c);
    assert_eq!(clean.instance, dirty.instance);
    assert_ne!(clean.rgb, dirty.rgb);
    let k = (32 * 64 + 32) * 3;
    assert_eq!(at(&clean, 32, 32).0, p.instance());
    assert!(dirty.rgb[k] < clean.rgb[k], "dirt darkens");
}

#[test]
fn hidden_and_dead_objects_are_not_drawn() {
    let (mut w, _, apple) = fridge_world(true);
    let c = cam(v(2.0, 1.2, 2.0), 0.0, 0.0, 100, 100);
    assert!(render(&w, &c).instance.contains(&apple.instance()));
    w.obj_mut(apple).alive = false;
    assert!(!render(&w, &c).instance.contains(&apple.instance()));
}

#[test]
fn top_down_map_png_and_side_by_side() {
    let w = sample_room();
    let (tw, th, px) = top_down(&w, 50.0);
    assert_eq!((tw, th, px.len()), (200, 200, 200 * 200 * 3));
    // The agent (x = 2, z = 1) is red, with its apex towards +z (up).
    let red = |x: usize, y: usize| px[(y * tw + x) * 3..(y * tw + x) * 3 + 3] == [220, 30, 30];
    assert!(red(100, 150));
    assert!(red(100, 143) && !red(100, 158));
    let (sw, sh, s) = side_by_side((tw, th, &px), (2, 1, &[1, 2, 3, 4, 5, 6]));
    assert_eq!((sw, sh, s.len()), (206, 200, 206 * 200 * 3));
    assert_eq!(&s[204 * 3..206 * 3], &[1, 2, 3, 4, 5, 6]);
    assert_eq!(&s[(sw + 204) * 3..(sw + 204) * 3 + 3], &[24, 24, 28]);
    let path = std::env::temp_dir().join("hearth_render_test_map.png");
    write_png(&path, tw, th, &px).expect("write png");
    let dec = ::png::Decoder::new(std::fs::File::open(&path).expect("open"));
    let mut r = dec.read_info().expect("png header");
    let mut buf = vec![0; r.output_buffer_size()];
    let info = r.next_frame(&mut buf).expect("png frame");
    assert_eq!((info.width, info.height), (200, 200));
    assert_eq!(&buf[..info.buffer_size()], &px[..]);
    assert!(write_png(&path, 3, 3, &[0; 5]).is_err());
}

#[test]
#[ignore = "writes /tmp/render_sample.png for people to look at"]
fn write_sample_image() {
    let w = sample_room();
    let f = render(&w, &Camera::egocentric(&w.agent, 300, 300));
    let g = render(&w, &cam(v(2.25, 1.5, 2.75), 90.0, 30.0, 300, 300));
    let back = render(&w, &cam(v(2.0, 1.5, 3.0), 200.0, 20.0, 300, 300));
    write_png(
        std::path::Path::new("/tmp/render_sample_back.png"),
        300,
        300,
        &back.rgb,
    )
    .expect("write");
    let (tw, th, map) = top_down(&w, 75.0);
    let (aw, ah, a) = side_by_side((300, 300, &f.rgb), (300, 300, &g.rgb));
    let (sw, sh, s) = side_by_side((aw, ah, &a), (tw, th, &map));
    write_png(std::path::Path::new("/tmp/render_sample.png"), sw, sh, &s).expect("write");
}

#[test]
fn open_doors_and_trays_swing_out_of_the_front_of_every_yaw() {
    for yaw in 0..4u8 {
        let (fx, fz) = front(yaw);
        for kind in [T::Cabinet, T::Drawer] {
            let mut w = empty();
            let id = w.add(kind, v(2.0, 0.5, 2.0), yaw, v(0.5, 0.4, 0.5), None);
            w.obj_mut(id).state.open = true;
            let (o, b) = (w.obj(id), w.obj(id).aabb());
            let g = mesh::bounds(o);
            let grown = |lo: f32, hi: f32, glo: f32, ghi: f32, dir: f32| {
                if dir < 0.0 {
                    glo < lo - 0.3 && ghi < hi + 0.05
                } else if dir > 0.0 {
                    ghi > hi + 0.3 && glo > lo - 0.05
                } else {
                    glo > lo - 0.05 && ghi < hi + 0.05
                }
            };
            assert!(
                grown(b.min.x, b.max.x, g.min.x, g.max.x, fx),
                "{kind:?} yaw {yaw} x"
            );
            assert!(
                grown(b.min.z, b.max.z, g.min.z, g.max.z, fz),
                "{kind:?} yaw {yaw} z"
            );
        }
    }
    assert_eq!(front(1), (-1.0, 0.0));
    assert_eq!(front(3), (1.0, 0.0));
}

#[test]
fn a_cabinet_front_faces_its_yaw_direction() {
    // A closed cabinet shows its handle (the dark handle colour) only from the front.
    for yaw in 0..4u8 {
        let (fx, fz) = front(yaw);
        let mut w = empty();
        w.add(T::Cabinet, v(2.0, 1.0, 2.0), yaw, v(0.5, 0.7, 0.5), None);
        let seen_from = |sign: f32| {
            let eye = v(2.0 + sign * fx * 1.2, 1.35, 2.0 + sign * fz * 1.2);
            let heading = (-sign * fx).atan2(-sign * fz).to_degrees();
            let f = render(&w, &cam(eye, heading, 0.0, 96, 96));
            let grey = |p: &[u8]| p[0] < 90 && (p[0] as i32 - p[2] as i32).abs() < 12;
            f.rgb
                .chunks_exact(3)
                .zip(&f.instance)
                .filter(|(p, i)| **i != 0 && grey(p))
                .count()
        };
        assert!(seen_from(1.0) > 0, "yaw {yaw}: no handle from the front");
        assert_eq!(seen_from(-1.0), 0, "yaw {yaw}: handle seen from behind");
    }
}

#[test]
fn regions_are_clipped_to_the_image() {
    let w = sample_room();
    let c = Camera::egocentric(&w.agent, 50, 40);
    let full = render(&w, &c);
    let r = render_region(&w, &c, 45, 35, 60, 60);
    assert_eq!((r.width, r.height), (5, 5));
    assert_eq!(r.instance[0], full.instance[35 * 50 + 45]);
    let e = render_region(&w, &c, 60, 0, 70, 10);
    assert_eq!((e.width, e.height, e.instance.len()), (0, 10, 0));
}

#[test]
fn object_rects_hold_every_pixel_of_their_object_even_when_it_reaches_behind_the_eye() {
    // Cameras inside the room and right against the counter, so that many boxes
    // cross the near plane: every pixel of every object lies in its rectangle,
    // which is then clipped to the part in front rather than the whole image.
    let w = sample_room();
    let (mut crossing, mut smaller) = (0, 0);
    for eye in [
        v(2.0, 1.5, 1.0),
        v(2.0, 1.2, 3.3),
        v(1.0, 0.95, 3.5),
        v(3.2, 1.0, 3.0),
    ] {
        for yaw in [0.0, 45.0, 90.0, 200.0, 270.0] {
            for pitch in [-30.0, 0.0, 30.0, 60.0] {
                let c = cam(eye, yaw, pitch, 150, 150);
                let full = render(&w, &c);
                let view = View::new(&c);
                for o in w.live() {
                    let b = mesh::bounds(o);
                    let behind = (0..8).any(|k| view.cam_of(b.corner(k))[2] < raster::NEAR);
                    let (x0, y0, x1, y1) = object_rect(&w, &c, o.id);
                    let mut any = false;
                    for (i, id) in full.instance.iter().enumerate() {
                        if *id == o.id.instance() {
                            let (x, y) = (i % 150, i / 150);
                            assert!(
                                (x0..x1).contains(&x) && (y0..y1).contains(&y),
                                "{:?} pixel {x},{y} outside {:?} ({eye:?} {yaw} {pitch})",
                                o.kind,
                                (x0, y0, x1, y1)
                            );
                            any = true;
                        }
                    }
                    if behind && any {
                        crossing += 1;
                        smaller += usize::from((x1 - x0) * (y1 - y0) < 150 * 150);
                    }
                }
            }
        }
    }
    assert!(
        crossing > 20 && smaller > 10,
        "{crossing} crossing, {smaller} clipped"
    );
}
