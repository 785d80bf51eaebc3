use super::*;
use crate::catalog::{Affordances, ObjectType as T};
use crate::geom::Vec3;
use crate::render::{render, Camera};
use crate::sim::{Sim, TARGET_RES};
use crate::task::Task;
use crate::world::{Liquid, ObjectId};

/// The first generated kitchen (seed 0..) holding every type in `need`.
fn kitchen_with(need: &[T]) -> Sim {
    (0..40)
        .map(|s| Sim::new(1 + (s % 30) as u32, s).unwrap())
        .find(|sim| need.iter().all(|t| sim.world().find(*t).is_some()))
        .expect("some kitchen has them")
}

/// Whether `id` has pixels when the agent stands at `p`.
fn visible_from(sim: &Sim, p: Pose, id: ObjectId) -> bool {
    let mut w = sim.world().clone();
    (w.agent.gx, w.agent.gz, w.agent.heading, w.agent.pitch) = (p.gx, p.gz, p.heading, p.pitch);
    let f = render(&w, &Camera::egocentric(&w.agent, TARGET_RES, TARGET_RES));
    f.instance.contains(&id.instance())
}

fn step<'a>(p: &'a Progress, text: &str) -> Vec<&'a StepStatus> {
    p.subgoals
        .iter()
        .flat_map(|g| &g.steps)
        .filter(|s| s.description == text)
        .collect()
}

#[test]
fn coffee_reports_the_dirty_mug_until_cleaned_and_filled() {
    let mut sim = kitchen_with(&[T::Mug]);
    sim.edit(|w| {
        for o in w.objects.iter_mut().filter(|o| o.kind == T::Mug) {
            o.state.dirty = true;
            o.state.liquid = None;
        }
    });
    let task = Task::new("Coffee", &[]).unwrap();
    let p = progress_check(&sim, &task);
    assert!(!p.success);
    assert_eq!(p.description, task.description());
    assert_eq!(p.subgoals.len(), 1);
    assert!(!p.subgoals[0].done);
    let rinse = step(&p, "Rinse the Mug");
    assert_eq!(rinse.len(), 1);
    assert_eq!(
        rinse[0].failure.as_deref(),
        Some("The mug is dirty. Rinse with water.")
    );
    assert_eq!(rinse[0].object_type, Some(T::Mug));
    let mug = rinse[0].object_id.unwrap();
    assert_eq!(sim.world().obj(mug).kind, T::Mug);
    let fill = step(&p, "Fill the Mug with coffee");
    assert_eq!(fill.len(), 1);
    assert!(fill[0]
        .failure
        .as_deref()
        .unwrap()
        .contains("not filled with coffee"));
    // Cleaning alone is not enough.
    sim.edit(|w| w.obj_mut(mug).state.dirty = false);
    let p = progress_check(&sim, &task);
    assert!(!p.success && step(&p, "Rinse the Mug")[0].done);
    assert_eq!(step(&p, "Rinse the Mug")[0].failure, None);
    sim.edit(|w| w.obj_mut(mug).state.liquid = Some(Liquid::Coffee));
    let p = progress_check(&sim, &task);
    assert!(p.success && p.subgoals.iter().all(|g| g.done));
    assert!(p.subgoals[0].steps.iter().all(|s| s.failure.is_none()));
}

#[test]
fn slices_on_a_plate_show_partial_progress() {
    let mut sim = kitchen_with(&[T::Tomato, T::Plate, T::Knife, T::SinkBasin]);
    let params: Vec<String> = ["2", "Tomato", "on", "Plate"].map(String::from).to_vec();
    let task = Task::new("N Slices Of X In Y", &params).unwrap();
    let p = progress_check(&sim, &task);
    assert!(!p.success);
    // While the whole tomato can still be cut, one slicing is asked for.
    let slice = step(&p, "Slice the Tomato");
    assert_eq!(slice.len(), 1, "{p:#?}");
    assert!(!slice[0].done);
    assert_eq!(
        slice[0].failure.as_deref(),
        Some("The tomato needs to be sliced. Use a knife.")
    );
    let tomato = slice[0].object_id.unwrap();
    assert_eq!(sim.world().obj(tomato).kind, T::Tomato);
    let plate = sim.world().find(T::Plate).unwrap();
    sim.edit(|w| {
        for o in w.objects.iter_mut().filter(|o| o.kind == T::Plate) {
            o.state.dirty = false;
        }
        let top = w.obj(plate).aabb().max;
        let c = w.obj(plate).pos;
        let sz = Vec3::new(0.06, 0.02, 0.06);
        w.add(
            T::TomatoSliced,
            Vec3::new(c.x, top.y, c.z),
            0,
            sz,
            Some(plate),
        );
        let far = w.obj(tomato).pos;
        w.add(T::TomatoSliced, far, 0, sz, w.obj(tomato).parent);
    });
    let p = progress_check(&sim, &task);
    // Slices 2 + knife 1, Clean X 4, the placement 1 of 2.
    assert_eq!(task.goal_conditions(sim.world()), (8, 9));
    assert!(!p.success);
    assert!(step(&p, "Slice the Tomato").iter().all(|s| s.done));
    let todo: Vec<&StepStatus> = p
        .subgoals
        .iter()
        .flat_map(|g| &g.steps)
        .filter(|s| !s.done)
        .collect();
    assert_eq!(todo.len(), 1, "{p:#?}");
    assert_eq!(todo[0].description, "Put a Tomato slice on the Plate");
    assert_eq!(
        todo[0].failure.as_deref(),
        Some("The tomato slice is not on the plate.")
    );
    assert_eq!(todo[0].object_type, Some(T::TomatoSliced));
    assert_ne!(
        sim.world().obj(todo[0].object_id.unwrap()).parent,
        Some(plate)
    );
    let container = p
        .subgoals
        .iter()
        .find(|g| g.description.contains("container"))
        .expect("the container's subgoal");
    assert!(container.done);
}

#[test]
fn selected_poses_see_their_objects_in_every_room_type() {
    let (mut asked, mut near, mut fallback) = (0, 0, 0);
    for fp in [1, 12, 201, 207, 301, 310, 401, 430] {
        for seed in [0, 2] {
            let sim = Sim::new(fp, seed).unwrap();
            let w = sim.world();
            let shown = |o: &&crate::world::Object| {
                !matches!(o.kind, T::Floor | T::Wall) && !w.is_hidden(o.id)
            };
            for o in w.live().filter(shown) {
                asked += 1;
                let l = select_oid(&sim, o.id).unwrap();
                assert_eq!(l.requested, o.id);
                // Itself, or (occluded) one of its receptacles.
                assert!(l.located == o.id || w.is_inside(o.id, l.located), "{l:?}");
                fallback += usize::from(l.located != o.id);
                assert!(sim.nav().is_free(l.pose.gx, l.pose.gz) || l.path_cells == 0);
                assert!(
                    visible_from(&sim, l.pose, l.located),
                    "{fp} {:?} {l:?}",
                    o.kind
                );
                let c = w.obj(l.located).aabb().center();
                assert_eq!(l.world_xz, [c.x, c.z]);
                let eye = crate::world::body_at(l.pose.gx, l.pose.gz);
                near += usize::from((c - eye).length() <= crate::world::REACH);
            }
        }
    }
    assert!(asked >= 500, "{asked}");
    assert!(near * 100 >= asked * 90, "{near} of {asked} within reach");
    assert!(fallback * 100 <= asked, "{fallback} of {asked} fell back");
}

#[test]
fn hidden_objects_fall_back_to_the_closed_fridge() {
    let mut sim = kitchen_with(&[T::Fridge, T::Apple]);
    let (fridge, apple) = (
        sim.world().find(T::Fridge).unwrap(),
        sim.world().find(T::Apple).unwrap(),
    );
    sim.edit(|w| {
        w.obj_mut(fridge).state.open = false;
        let b = w.obj(fridge).aabb();
        let c = b.center();
        let a = w.obj_mut(apple);
        a.pos = Vec3::new(c.x, b.min.y + 0.3, c.z);
        a.parent = Some(fridge);
    });
    assert!(sim.world().is_hidden(apple));
    let l = select_oid(&sim, apple).unwrap();
    assert_eq!(
        (l.requested, l.located, l.object_type),
        (apple, fridge, T::Fridge)
    );
    assert!(visible_from(&sim, l.pose, fridge));
    let c = sim.world().obj(fridge).aabb().center();
    assert_eq!(l.map_px, map_pixel(sim.world(), c.x, c.z, MAP_PX_PER_METRE));
}

#[test]
fn errors_name_the_problem() {
    let mut sim = Sim::new(1, 0).unwrap();
    assert_eq!(
        select_oid(&sim, ObjectId(99_999)),
        Err(OracleError::UnknownObject(99_999))
    );
    let id = sim
        .world()
        .live()
        .find(|o| o.kind.has(Affordances::PICKUPABLE))
        .unwrap()
        .id;
    sim.edit(|w| w.obj_mut(id).alive = false);
    assert_eq!(select_oid(&sim, id), Err(OracleError::DeadObject(id.0)));
    let toilet = search_object(&sim, "toilet");
    let want = OracleError::NotPresent {
        name: "toilet".into(),
        type_name: "Toilet",
    };
    assert_eq!(toilet, Err(want));
    match search_object(&sim, "spaceship") {
        Err(OracleError::NoMatch { name, suggestions }) => {
            assert_eq!(name, "spaceship");
            assert_eq!(suggestions.len(), 3);
            assert!(suggestions.iter().all(|s| T::from_name(s).is_some()));
        }
        r => panic!("{r:?}"),
    }
}

#[test]
fn search_finds_the_nearest_unheld_instance() {
    let mut sim = kitchen_with(&[T::Fridge, T::Knife, T::Plate]);
    let l = search_object(&sim, "refrigerator").unwrap();
    assert_eq!(l.object_type, T::Fridge);
    assert!(visible_from(&sim, l.pose, l.located));
    let k = search_object(&sim, "Knfe").unwrap();
    assert_eq!(sim.world().obj(k.requested).kind, T::Knife);
    let p = search_object(&sim, "plates").unwrap();
    assert_eq!(sim.world().obj(p.requested).kind, T::Plate);
    // The nearest plate wins.
    let eye = sim.world().agent.body();
    let d = |id: ObjectId| (sim.world().obj(id).center() - eye).length();
    assert!(sim
        .world()
        .live()
        .filter(|o| o.kind == T::Plate)
        .all(|o| d(o.id) >= d(p.requested)));
    // A held knife is never returned.
    let held = k.requested;
    sim.edit(|w| w.agent.held = Some(held));
    match search_object(&sim, "knife") {
        Ok(l) => assert_ne!(l.requested, held),
        Err(e) => assert!(matches!(e, OracleError::NotPresent { .. }), "{e}"),
    }
    let living = (0..30).map(|s| Sim::new(201 + s, s as u64).unwrap());
    let sim = living
        .into_iter()
        .find(|s| s.world().find(T::Sofa).is_some())
        .unwrap();
    let s = search_object(&sim, "couch").unwrap();
    assert_eq!(s.object_type, T::Sofa);
    assert!(visible_from(&sim, s.pose, s.located));
}

#[test]
fn hotspots_lie_on_the_visible_mask() {
    let sim = Sim::new(1, 0).unwrap();
    let f = render(sim.world(), &sim.camera(TARGET_RES, TARGET_RES));
    let (id, _) = *sim
        .visible_objects()
        .iter()
        .max_by_key(|(_, n)| *n)
        .unwrap();
    let l = select_oid(&sim, id).unwrap();
    assert!(!l.hotspots.is_empty() && l.hotspots.len() <= MAX_HOTSPOTS);
    for [x, y] in &l.hotspots {
        let (i, j) = ((x * 300.0) as usize, (y * 300.0) as usize);
        assert_eq!(f.instance[j * 300 + i], id.instance());
    }
    // Something out of view has none.
    let seen: Vec<ObjectId> = sim.visible_objects().iter().map(|v| v.0).collect();
    let unseen = sim
        .world()
        .live()
        .find(|o| !seen.contains(&o.id) && o.kind != T::Floor);
    if let Ok(l) = select_oid(&sim, unseen.unwrap().id) {
        assert!(l.hotspots.is_empty());
    }
}

#[test]
fn calls_are_deterministic_and_read_only() {
    let a = Sim::new(5, 9).unwrap();
    let b = Sim::new(5, 9).unwrap();
    let before = a.world().to_bytes();
    for n in ["fridge", "counter", "mug", "apple"] {
        assert_eq!(search_object(&a, n), search_object(&b, n));
    }
    let task = Task::new("Coffee", &[]).unwrap();
    assert_eq!(progress_check(&a, &task), progress_check(&b, &task));
    assert_eq!(a.world().to_bytes(), before);
}

#[test]
fn map_pixels_follow_the_top_down_convention() {
    let sim = Sim::new(1, 0).unwrap();
    let w = sim.world();
    let (mw, mh, _) = crate::render::top_down(w, 40.0);
    assert_eq!(map_pixel(w, 0.0, 0.0, 40.0), [0, mh as i64]);
    assert_eq!(map_pixel(w, w.room.width - 0.01, w.room.depth, 40.0)[1], 0);
    assert!(map_pixel(w, w.room.width - 0.01, 1.0, 40.0)[0] < mw as i64);
}

#[test]
fn progress_agrees_with_the_checker_on_sampled_tasks() {
    use rand_chacha::rand_core::SeedableRng;
    let mut checked = 0;
    for fp in [1, 7, 203, 305, 402] {
        let sim = Sim::new(fp, 1).unwrap();
        let w = sim.world();
        for fam in crate::task::families_for(w) {
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(fp as u64);
            let Some(task) = crate::task::sample_task(w, fam, &mut rng) else {
                continue;
            };
            let r = task.check(w);
            let p = progress_check(&sim, &task);
            assert_eq!(p.success, task.is_satisfied(w));
            assert_eq!(p.subgoals.len(), r.subgoals.len(), "{fam}");
            for (g, c) in p.subgoals.iter().zip(&r.subgoals) {
                assert_eq!(g.done, c.success, "{fam} {}", g.description);
                assert_eq!(g.steps.len(), c.steps.len());
                for st in &g.steps {
                    let id = st.object_id.expect("every step names an object");
                    assert!(w.obj(id).alive && st.failure.is_some() != st.done);
                }
            }
            // Something is left to do, and the first thing to do is named.
            assert!(p.subgoals.iter().any(|g| !g.done), "{fam}");
            checked += 1;
        }
    }
    assert!(checked >= 20, "{checked}");
}

#[test]
fn breakfast_subgoals_name_their_sub_task_copies() {
    let sim = kitchen_with(&[T::Mug, T::Bread]);
    let params: Vec<String> = [
        "2",
        "1",
        "0",
        "Plate",
        "0",
        "Plate",
        "0",
        "0",
        "0",
        "0",
        "0",
        "0",
        "0",
        "DiningTable",
    ]
    .map(String::from)
    .to_vec();
    let task = Task::new("Breakfast", &params).unwrap();
    let p = progress_check(&sim, &task);
    let names: Vec<&str> = p.subgoals.iter().map(|g| g.description.as_str()).collect();
    for want in [
        "2 x coffee (Coffee)",
        "toast (Plate Of Toast)",
        "on the DiningTable",
    ] {
        assert!(
            names.iter().any(|n| n.contains(want)),
            "{want} in {names:?}"
        );
    }
    // Only mugs that hold coffee are dishes to serve.
    let mut sim = sim;
    sim.edit(|w| {
        let m = w.obj(w.find(T::Mug).unwrap()).clone();
        w.add(T::Mug, m.pos, m.yaw, m.size, m.parent);
        for o in w.objects.iter_mut().filter(|o| o.kind == T::Mug) {
            o.state.dirty = false;
            o.state.liquid = Some(crate::world::Liquid::Coffee);
        }
    });
    let p = progress_check(&sim, &task);
    let serve = step(&p, "Put a Mug on the DiningTable");
    assert!(serve.len() >= 2, "{p:#?}");
    assert_eq!(
        serve[0].failure.as_deref(),
        Some("The mug is not on the dining table.")
    );
    let mugs: Vec<_> = serve.iter().map(|s| s.object_id).collect();
    assert_ne!(mugs[0], mugs[1]);
}

#[test]
fn an_object_behind_a_wall_has_no_reachable_pose() {
    let mut sim = Sim::new(201, 0).unwrap();
    let z = sim.world().room.depth * 0.5;
    let mut id = ObjectId(0);
    sim.edit(|w| {
        id = w.add(
            T::Vase,
            Vec3::new(-0.6, 1.0, z),
            0,
            Vec3::new(0.2, 0.3, 0.2),
            None,
        )
    });
    assert_eq!(
        select_oid(&sim, id),
        Err(OracleError::NoReachablePose(id.0, "Vase"))
    );
    let e = select_oid(&sim, id).unwrap_err().to_string();
    assert!(e.contains("no reachable pose") && e.contains("Vase"), "{e}");
}
