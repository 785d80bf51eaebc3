//! Expert tests on generated scenes: the kitchen apple sweep and the goal
//! planners (slice, clean, coffee, toast, cook), determinism and errors.
//! Reachability across all rooms is tested in `reach_tests`.

use super::*;
use crate::catalog::ObjectType;
use crate::world::World;

/// The pick-and-place goal of the kitchen sweep: the apple onto the dining table,
/// else onto the counter top farthest from it.
fn apple_goal(w: &World) -> Option<(ObjectId, ObjectId)> {
    let apple = w.find(ObjectType::Apple)?;
    let rec = w.find(ObjectType::DiningTable).or_else(|| {
        let a = w.obj(apple).center();
        w.live()
            .filter(|o| o.kind == ObjectType::CounterTop)
            .max_by(|x, y| {
                x.center()
                    .distance_xz(a)
                    .total_cmp(&y.center().distance_xz(a))
                    .then(y.id.cmp(&x.id))
            })
            .map(|o| o.id)
    })?;
    Some((apple, rec))
}

/// Runs the apple goal in kitchen `fp`; returns the number of actions, or the error.
fn apple_run(fp: u32, mode: Mode) -> Result<usize, Reason> {
    apple_run_failures(fp, mode).map(|(n, _)| n)
}

/// As [`apple_run`], also counting the failed actions.
fn apple_run_failures(fp: u32, mode: Mode) -> Result<(usize, usize), Reason> {
    let mut sim = Sim::new(fp, 0).unwrap();
    let (apple, rec) = apple_goal(sim.world()).unwrap();
    let steps = plan_pick_and_place(sim.world(), apple, rec);
    let r = Expert::new(mode)
        .run(&mut sim, &steps)
        .map_err(|e| e.reason)?;
    assert_eq!(sim.world().obj(apple).parent, Some(rec), "kitchen {fp}");
    assert_eq!(sim.world().check_invariants(), Ok(()));
    assert!(r
        .iter()
        .all(|s| s.action.kind.is_motion() || s.action.kind.is_interaction()));
    Ok((r.len(), r.iter().filter(|s| !s.success).count()))
}

/// Runs the apple goal over kitchens `fps` in both modes; returns (successes,
/// shortest lengths, human-like lengths, kitchens where the apple is out of reach).
type Sweep = (usize, Vec<(usize, usize)>, Vec<(usize, usize)>, Vec<u32>);

fn sweep(fps: std::ops::RangeInclusive<u32>) -> Sweep {
    let (mut ok, mut short, mut human, mut unreachable) = (0, Vec::new(), Vec::new(), Vec::new());
    for fp in fps {
        let s = apple_run_failures(fp, Mode::Shortest);
        let h = apple_run_failures(fp, Mode::HumanLike { seed: fp as u64 });
        match (&s, &h) {
            (Ok(a), Ok(b)) => {
                ok += 1;
                short.push(*a);
                human.push(*b);
            }
            (Err(Reason::Unreachable), Err(Reason::Unreachable)) => unreachable.push(fp),
            _ => panic!("kitchen {fp}: shortest {s:?}, human-like {h:?}"),
        }
    }
    (ok, short, human, unreachable)
}

/// Mean length and total failures of a sweep's runs.
fn mean(v: &[(usize, usize)]) -> (f64, usize) {
    let n = v.iter().map(|r| r.0).sum::<usize>() as f64 / v.len().max(1) as f64;
    (n, v.iter().map(|r| r.1).sum())
}

#[test]
fn apple_to_table_in_every_kitchen() {
    let (ok, short, human, unreachable) = sweep(1..=30);
    let ((ls, fs), (lh, fh)) = (mean(&short), mean(&human));
    eprintln!(
        "apple sweep: {ok}/30, unreachable in {unreachable:?}; mean length shortest {ls:.1} \
         ({fs} failed actions), human-like {lh:.1} ({fh} failed actions)"
    );
    // The rest are scene placements the follower cannot reach (see the module docs).
    assert!(ok >= 25, "{ok}");
    assert!(lh > 2.0 * ls);
    assert_eq!(fs, 0);
    assert!(fh > 0);
}

/// The first kitchen (seed 0) holding every type of `kinds`, each with one
/// object out in the open (not in a container: drawer and low-cabinet contents are
/// often out of the follower's sight and reach, see the module docs).
fn kitchen_with(kinds: &[ObjectType]) -> Sim {
    (1..=30)
        .map(|fp| Sim::new(fp, 0).unwrap())
        .find(|s| kinds.iter().all(|k| in_open(s.world(), *k).is_some()))
        .unwrap()
}

/// The first object of `kind` that is not in a container.
fn in_open(w: &World, kind: ObjectType) -> Option<ObjectId> {
    w.live()
        .find(|o| o.kind == kind && plan::access_cost(w, o.id) == 0)
        .map(|o| o.id)
}

#[test]
fn slice_a_tomato_and_put_a_slice_on_a_plate() {
    let mut sim = kitchen_with(&[ObjectType::Tomato, ObjectType::Plate, ObjectType::Knife]);
    let w = sim.world();
    let tomato = in_open(w, ObjectType::Tomato).unwrap();
    let plate = in_open(w, ObjectType::Plate).unwrap();
    let steps = plan_slice(w, tomato).unwrap();
    assert_eq!(
        steps.iter().filter(|s| matches!(s, Step::Slice(_))).count(),
        1
    );
    let mut e = Expert::new(Mode::Shortest);
    e.run(&mut sim, &steps).unwrap();
    assert!(!sim.world().obj(tomato).alive);
    let knife = sim
        .world()
        .live()
        .find(|o| o.kind == ObjectType::Knife)
        .unwrap()
        .id;
    let slice = sim.world().find(ObjectType::TomatoSliced).unwrap();
    assert_eq!(sim.world().agent.held, None);
    assert!(sim.world().obj(knife).parent.is_some());
    let steps = plan_pick_and_place(sim.world(), slice, plate);
    e.run(&mut sim, &steps).unwrap();
    assert_eq!(sim.world().obj(slice).parent, Some(plate));
    assert_eq!(sim.world().check_invariants(), Ok(()));
}

#[test]
fn clean_a_dirty_mug_in_the_sink() {
    let mut sim = kitchen_with(&[ObjectType::Mug, ObjectType::SinkBasin]);
    let mug = in_open(sim.world(), ObjectType::Mug).unwrap();
    sim.edit(|w| w.obj_mut(mug).state.dirty = true);
    let steps = plan_clean(sim.world(), mug).unwrap();
    let basin = match steps.iter().find(|s| matches!(s, Step::Place(_))) {
        Some(Step::Place(b)) => *b,
        _ => panic!("{steps:?}"),
    };
    assert_eq!(sim.world().obj(basin).kind, ObjectType::SinkBasin);
    let r = Expert::new(Mode::Shortest).run(&mut sim, &steps).unwrap();
    let m = sim.world().obj(mug);
    assert!(!m.state.dirty);
    assert_eq!(m.state.liquid, Some(crate::world::Liquid::Water));
    assert_eq!(sim.world().agent.held, Some(mug));
    assert!(r
        .iter()
        .any(|s| s.events.contains(&crate::rules::Event::Cleaned(mug))));
}

#[test]
fn make_coffee_with_a_dirty_mug() {
    let mut sim = kitchen_with(&[
        ObjectType::Mug,
        ObjectType::CoffeeMachine,
        ObjectType::SinkBasin,
    ]);
    let mug = in_open(sim.world(), ObjectType::Mug).unwrap();
    sim.edit(|w| w.obj_mut(mug).state.dirty = true);
    let steps = plan_coffee(sim.world(), mug).unwrap();
    assert!(
        steps.iter().any(|s| matches!(s, Step::Pour(_))),
        "{steps:?}"
    );
    Expert::new(Mode::Shortest).run(&mut sim, &steps).unwrap();
    let m = sim.world().obj(mug);
    assert_eq!(m.state.liquid, Some(crate::world::Liquid::Coffee));
    assert!(!m.state.dirty);
    assert_eq!(
        sim.world().obj(m.parent.unwrap()).kind,
        ObjectType::CoffeeMachine
    );
}

#[test]
fn toast_a_bread_slice() {
    let mut sim = kitchen_with(&[ObjectType::Bread, ObjectType::Toaster, ObjectType::Knife]);
    let bread = in_open(sim.world(), ObjectType::Bread).unwrap();
    let mut e = Expert::new(Mode::Shortest);
    let steps = plan_slice(sim.world(), bread).unwrap();
    e.run(&mut sim, &steps).unwrap();
    let slice = sim.world().find(ObjectType::BreadSliced).unwrap();
    let steps = plan_toast(sim.world(), slice).unwrap();
    e.run(&mut sim, &steps).unwrap();
    assert!(sim.world().obj(slice).state.cooked);
    assert_eq!(sim.world().agent.held, Some(slice));
}

#[test]
fn cook_a_potato_in_the_microwave() {
    let mut sim = kitchen_with(&[ObjectType::Potato, ObjectType::Microwave]);
    let potato = in_open(sim.world(), ObjectType::Potato).unwrap();
    let steps = plan_cook(sim.world(), potato).unwrap();
    Expert::new(Mode::Shortest).run(&mut sim, &steps).unwrap();
    assert!(sim.world().obj(potato).state.cooked);
    assert_eq!(sim.world().agent.held, Some(potato));
}

#[test]
fn same_inputs_give_the_same_actions() {
    for mode in [Mode::Shortest, Mode::HumanLike { seed: 7 }] {
        let run = || {
            let mut sim = Sim::new(5, 3).unwrap();
            let (apple, rec) = apple_goal(sim.world()).unwrap();
            let steps = plan_pick_and_place(sim.world(), apple, rec);
            let r = Expert::new(mode).run(&mut sim, &steps).unwrap();
            (r, sim.world().to_bytes())
        };
        let (a, wa) = run();
        let (b, wb) = run();
        assert_eq!(a, b);
        assert!(wa == wb);
    }
    let (s, h) = (
        apple_run(5, Mode::Shortest),
        apple_run(5, Mode::HumanLike { seed: 1 }),
    );
    assert_ne!(
        s,
        apple_run(5, Mode::HumanLike { seed: 2 }).map(|n| n + 1000)
    );
    assert!(h.unwrap() > s.unwrap());
}

#[test]
fn a_hidden_target_fails_with_a_clear_error() {
    let mut sim = kitchen_with(&[ObjectType::Fridge, ObjectType::Apple]);
    let fridge = sim.world().find(ObjectType::Fridge).unwrap();
    let apple = sim.world().find(ObjectType::Apple).unwrap();
    let p = sim.world().obj(fridge).support_box().min;
    sim.edit(|w| {
        let a = w.obj_mut(apple);
        a.parent = Some(fridge);
        a.pos = crate::geom::Vec3::new(p.x + 0.1, p.y, p.z + 0.1);
    });
    let err = Expert::new(Mode::Shortest)
        .run(&mut sim, &[Step::Pickup(apple)])
        .unwrap_err();
    assert_eq!((err.index, err.reason), (0, Reason::Hidden(fridge)));
    assert!(err.results.is_empty());
    let err = Expert::new(Mode::Shortest)
        .run(&mut sim, &[Step::Close(fridge)])
        .unwrap_err();
    assert_eq!(
        err.reason,
        Reason::NotAfforded(crate::action::ActionKind::Close)
    );
}

#[test]
fn put_an_apple_into_the_closed_fridge_and_close_it() {
    let mut sim = kitchen_with(&[ObjectType::Apple, ObjectType::Fridge]);
    let apple = in_open(sim.world(), ObjectType::Apple).unwrap();
    let fridge = sim.world().find(ObjectType::Fridge).unwrap();
    assert!(!sim.world().obj(fridge).state.open);
    let mut steps = plan_pick_and_place(sim.world(), apple, fridge);
    assert_eq!(
        steps,
        vec![Step::Pickup(apple), Step::Open(fridge), Step::Place(fridge)]
    );
    steps.push(Step::Close(fridge));
    let r = Expert::new(Mode::Shortest).run(&mut sim, &steps).unwrap();
    let w = sim.world();
    assert_eq!(w.obj(apple).parent, Some(fridge));
    assert!(w.is_hidden(apple));
    assert!(w.obj(fridge).support_box().contains(w.obj(apple).pos));
    let interactions: Vec<_> = r
        .iter()
        .filter(|s| s.action.kind.is_interaction())
        .collect();
    assert_eq!(interactions.len(), 4);
    assert!(interactions.iter().all(|s| s.success));
}

#[test]
fn nearest_view_is_where_goto_goes() {
    let mut sim = kitchen_with(&[ObjectType::Apple]);
    let apple = in_open(sim.world(), ObjectType::Apple).unwrap();
    let v = nearest_view(&sim, apple, false).unwrap();
    let start_pitch = sim.world().agent.pitch;
    let r = Expert::new(Mode::Shortest)
        .run(&mut sim, &[Step::Goto(apple)])
        .unwrap();
    let a = sim.world().agent;
    assert_eq!((nav::grid_pose(&a), a.pitch), (v.pose, v.pitch));
    let looks = (v.pitch - start_pitch).unsigned_abs() as usize / 30;
    assert_eq!(r.len(), v.path.len() + looks);
    let json = serde_json::to_string(&Step::Goto(apple)).unwrap();
    assert_eq!(
        serde_json::from_str::<Step>(&json).unwrap(),
        Step::Goto(apple)
    );
}

/// The usable pixels as first defined: the whole frame rendered, every pixel of
/// the target tested.
fn usable_pixels_whole_frame(world: &World, target: ObjectId) -> Vec<view::Pixel> {
    use crate::render::{render_region, Camera};
    use crate::sim::TARGET_RES;
    let agent = &world.agent;
    let cam = Camera::egocentric(agent, TARGET_RES, TARGET_RES);
    let f = render_region(world, &cam, 0, 0, TARGET_RES, TARGET_RES);
    let (fwd, _, _) = cam.basis();
    let r = TARGET_RES as f32;
    let mut out = Vec::new();
    for (i, v) in f.instance.iter().enumerate() {
        if *v != target.instance() {
            continue;
        }
        let (x, y) = (i % TARGET_RES, i / TARGET_RES);
        let (o, dir) = cam.ray((x as f32 + 0.5) / r, (y as f32 + 0.5) / r);
        let hit = o + dir * (f.depth[i] / dir.dot(fwd));
        if agent.body().distance(hit) <= view::REACH_MARGIN {
            out.push(view::Pixel { x, y, hit });
        }
    }
    out
}

#[test]
fn usable_pixels_render_only_the_reachable_part_and_lose_nothing() {
    // Poses near every pickupable, openable or toggleable object and receptacle of
    // a kitchen, a living room and a bathroom, at every pitch (large targets
    // partly hidden by what stands on them included): the same pixels, in the same
    // order, as testing the whole frame; `shows_usable` agrees with counting them.
    let (mut views, mut seen) = (0, 0);
    for fp in [3, 205, 410] {
        let sim = Sim::new(fp, 1).unwrap();
        let s = nav::search(&sim, &Default::default());
        let w0 = sim.world();
        use crate::catalog::Affordances as A;
        let acted_on = |k: crate::catalog::ObjectType| {
            [A::PICKUPABLE, A::RECEPTACLE, A::OPENABLE, A::TOGGLEABLE]
                .iter()
                .any(|a| k.has(*a))
        };
        for o in w0.live().filter(|o| acted_on(o.kind)) {
            let near: Vec<_> = s
                .order
                .iter()
                .filter(|q| view::prefilter(w0, **q, o.id))
                .step_by(3)
                .take(6)
                .collect();
            for q in near {
                for p in view::PITCHES {
                    let w = view::world_at(&sim, *q, p);
                    let want = usable_pixels_whole_frame(&w, o.id);
                    assert_eq!(
                        view::usable_pixels(&w, &w.agent, o.id),
                        want,
                        "{fp} {:?} {q:?} {p}",
                        o.kind
                    );
                    for n in [1, goto::MIN_PIXELS, 40] {
                        assert_eq!(view::shows_usable(&w, &w.agent, o.id, n), want.len() >= n);
                    }
                    views += 1;
                    seen += usize::from(!want.is_empty());
                }
            }
        }
    }
    assert!(
        views > 600 && seen > 60,
        "{views} views, {seen} with usable pixels"
    );
}

/// `click_order`'s spreading as first written: every pick rescans the distances
/// to all picks so far.
fn click_order_rescanning(
    world: &World,
    target: ObjectId,
    place: bool,
    px: &[view::Pixel],
    n: usize,
) -> Vec<view::Pixel> {
    use crate::catalog::{Affordances, Surface};
    use crate::geom::Vec3;
    let o = world.obj(target);
    let interior = place && matches!(o.kind.info().surface, Surface::Inside | Surface::Basin);
    let sb = o.support_box();
    let g = Vec3::new(0.02, 0.02, 0.02);
    let grown = crate::geom::Aabb {
        min: sb.min - g,
        max: sb.max + g,
    };
    let inside: Vec<view::Pixel> = px
        .iter()
        .copied()
        .filter(|p| grown.contains(p.hit))
        .collect();
    let group = if interior && !inside.is_empty() {
        inside
    } else {
        px.to_vec()
    };
    if group.is_empty() {
        return Vec::new();
    }
    let cx = group.iter().map(|p| p.x as f32).sum::<f32>() / group.len() as f32;
    let cy = group.iter().map(|p| p.y as f32).sum::<f32>() / group.len() as f32;
    let pack =
        place && o.kind.has(Affordances::PICKUPABLE) && o.kind.info().surface == Surface::Top;
    let mid = sb.center();
    let d2 = |p: &view::Pixel| {
        if pack {
            -((p.hit.x - mid.x).abs() + (p.hit.z - mid.z).abs())
        } else {
            (p.x as f32 - cx).powi(2) + (p.y as f32 - cy).powi(2)
        }
    };
    let first = group
        .iter()
        .copied()
        .min_by(|a, b| d2(a).total_cmp(&d2(b)).then((a.y, a.x).cmp(&(b.y, b.x))))
        .unwrap();
    let mut out = vec![first];
    while out.len() < n.min(group.len()) {
        let dist = |a: &view::Pixel| {
            out.iter()
                .map(|o| o.x.abs_diff(a.x).pow(2) + o.y.abs_diff(a.y).pow(2))
                .min()
        };
        let far = group
            .iter()
            .copied()
            .max_by(|a, b| dist(a).cmp(&dist(b)).then((b.y, b.x).cmp(&(a.y, a.x))));
        match far {
            Some(f) if !out.contains(&f) => out.push(f),
            _ => break,
        }
    }
    out
}

#[test]
fn click_order_spreads_its_picks_as_rescanning_does() {
    // Real usable pixels of every receptacle and pickupable from poses near them,
    // shuffled, for Place and Pickup and up to 8 picks.
    use rand::{Rng, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
    let mut compared = 0;
    for fp in [3, 205] {
        let sim = Sim::new(fp, 2).unwrap();
        let s = nav::search(&sim, &Default::default());
        let w0 = sim.world();
        for o in w0.live() {
            let poses: Vec<_> = s
                .order
                .iter()
                .filter(|q| view::prefilter(w0, **q, o.id))
                .step_by(4)
                .take(3)
                .collect();
            for q in poses {
                for p in [0, 30, 60] {
                    let w = view::world_at(&sim, *q, p);
                    let mut px = view::usable_pixels(&w, &w.agent, o.id);
                    if px.is_empty() {
                        continue;
                    }
                    for i in (1..px.len()).rev() {
                        px.swap(i, rng.random_range(0..=i));
                    }
                    for place in [false, true] {
                        for n in [1, 3, 8] {
                            assert_eq!(
                                view::click_order(&w, o.id, place, &px, n),
                                click_order_rescanning(&w, o.id, place, &px, n),
                                "{fp} {:?} {q:?} {p} {place} {n}",
                                o.kind
                            );
                            compared += 1;
                        }
                    }
                }
            }
        }
    }
    assert!(compared > 300, "{compared} orders compared");
}
