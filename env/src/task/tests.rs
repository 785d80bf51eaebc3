//! Task tests: parameter errors, and goal-condition outcomes on hand-built
//! worlds. Every expected (success, satisfied, total) below is the outcome
//! TEACh's own checker gives on the same objects (the world exported with
//! [`super::export::teach_objects`]).
//!
//! Set `HEARTH_TEACH_DUMP=<file>` to append every case checked with
//! [`expect`] to `<file>` as JSON Lines (family, parameters, objects in
//! TEACh's form, the expected outcome), to run another checker on them.

use super::*;
use crate::catalog::ObjectType as T;
use crate::rules::testutil::{counter, kitchen, put, put_in};
use crate::world::ObjectId;

mod scene_tests;
mod sim_tests;

pub(super) fn task(family: &str, params: &[&str]) -> Task {
    let p: Vec<String> = params.iter().map(|s| s.to_string()).collect();
    match Task::new(family, &p) {
        Ok(t) => t,
        Err(e) => panic!("{family}: {e}"),
    }
}

fn err(family: &str, params: &[&str]) -> String {
    let p: Vec<String> = params.iter().map(|s| s.to_string()).collect();
    Task::new(family, &p).map(|_| ()).unwrap_err().to_string()
}

/// Asserts the checker's (success, satisfied, total) of `t` in `w`.
#[track_caller]
pub(super) fn expect(t: &Task, w: &World, want: (bool, u32, u32)) {
    if let Ok(path) = std::env::var("HEARTH_TEACH_DUMP") {
        use std::io::Write;
        let line = serde_json::json!({
            "case": std::panic::Location::caller().to_string(),
            "family": t.family(), "params": t.params(),
            "objects": export::teach_objects(w), "expected": [want.0, want.1, want.2],
        });
        let mut f = std::fs::OpenOptions::new()
            .create(true)
            .append(true)
            .open(path)
            .expect("dump file");
        writeln!(f, "{line}").expect("dump");
    }
    let r = t.check(w);
    assert_eq!(t.is_satisfied(w), want.0, "the early-exit check disagrees");
    assert_eq!(
        (r.success, r.satisfied, r.total),
        want,
        "{} {:?}: {:#?}",
        t.family(),
        t.params(),
        r.subgoals
    );
}

/// Re-parents `id` onto `parent` (the checker reads only the parent links).
pub(super) fn set_on(w: &mut World, id: ObjectId, parent: ObjectId) {
    let c = w.obj(parent).support_box().center();
    let o = w.obj_mut(id);
    o.parent = Some(parent);
    o.pos = crate::geom::Vec3::new(c.x, o.pos.y, c.z);
}

/// A kitchen with a counter, a knife and a sink basin on it.
fn tools() -> (World, ObjectId) {
    let mut w = kitchen();
    let c = counter(&mut w);
    put(&mut w, T::Knife, [1.6, 0.9, 2.0], Some(c));
    put(&mut w, T::SinkBasin, [2.3, 0.75, 2.2], Some(c));
    (w, c)
}

fn breakfast(items: [&str; 14]) -> Task {
    task("Breakfast", &items)
}

#[test]
fn errors_name_the_family_and_what_was_expected() {
    let e = err("Cofee", &[]);
    assert!(
        e.starts_with("unknown family \"Cofee\": expected one of \"Water Plant\", \"Coffee\""),
        "{e}"
    );
    assert!(e.contains("\"Breakfast\""), "{e}");
    assert_eq!(
        err("N Slices Of X In Y", &["2", "Tomato"]),
        "\"N Slices Of X In Y\" takes 4 parameters [N, X, on|in, Y], got 2"
    );
    let e = err("Clean All X", &["Mugg"]);
    assert!(e.contains("\"Mugg\" is not a TEACh object type"), "{e}");
    let e = err("N Slices Of X In Y", &["2", "Mug", "on", "Plate"]);
    assert!(
        e.contains("parameter 1 (X): \"Mug\" must be a sliceable type"),
        "{e}"
    );
    // Eggs crack: there is no EggSliced for TEACh's "Sliced X" to find.
    let e = err("N Slices Of X In Y", &["1", "Egg", "on", "Plate"]);
    assert!(e.contains("must be a sliceable type (Apple, Bread"), "{e}");
    let e = err("N Cooked Slices Of X In Y", &["2", "Tomato", "on", "Plate"]);
    assert!(e.contains("whose slices cook"), "{e}");
    let e = err("Put All X On Y", &["Apple", "under", "Plate"]);
    assert!(e.contains("must be \"on\" or \"in\""), "{e}");
    let e = err("N Slices Of X In Y", &["zero", "Apple", "on", "Plate"]);
    assert!(
        e.contains("parameter 0 (N): \"zero\" must be a whole number in 1..=20"),
        "{e}"
    );
    assert!(err("Coffee", &["Mug"]).contains("takes 0 parameters [], got 1"));
    let zeros = [
        "0",
        "0",
        "0",
        "Plate",
        "0",
        "Plate",
        "0",
        "1",
        "1",
        "0",
        "1",
        "1",
        "1",
        "CounterTop",
    ];
    assert!(err("Breakfast", &zeros).contains("at least one item"));
    // The serving spot is compared by type, so a class can never be served on.
    let mut tables = zeros;
    tables[0] = "1";
    tables[13] = "Tables";
    assert!(err("Breakfast", &tables).contains("must be an object type"));
}

#[test]
fn families_build_and_describe() {
    for (f, p) in [
        ("Water Plant", vec![]),
        ("Put All X On Y", vec!["RemoteControl", "on", "Tables"]),
        ("Salad", vec!["1", "1", "1"]),
        ("Boil X", vec!["Potato"]),
    ] {
        let t = task(f, &p);
        assert_eq!(t.family(), f);
        assert_eq!(
            t.params(),
            p.iter().map(|s| s.to_string()).collect::<Vec<_>>()
        );
        assert_eq!(t.definition().validate(), Ok(()));
    }
    assert_eq!(
        task("Plate Of Toast", &[]).description(),
        "Make a slice of toast and serve it on a clean plate."
    );
    assert_eq!(
        task("N Slices Of X In Y", &["2", "Tomato", "in", "Bowl"]).description(),
        "Serve 2 slices of Tomato in a clean Bowl."
    );
    assert_eq!(
        task("Clean All X", &["Dishware"]).description(),
        "Clean all the Dishware."
    );
    let b = breakfast([
        "1",
        "1",
        "0",
        "Plate",
        "0",
        "Plate",
        "0",
        "1",
        "1",
        "0",
        "1",
        "1",
        "1",
        "DiningTable",
    ]);
    assert_eq!(
        b.description(),
        "Prepare breakfast: 1 coffee, 1 plate of toast, all on the DiningTable."
    );
    // The planning view: the two dishes are served sub-tasks.
    assert_eq!(b.def().subtasks.len(), 2);
    assert_eq!(b.def().subtasks[1].def.name, "Plate Of Toast");
    assert_eq!(b.def().subtasks[1].def.root.as_deref(), Some("plate"));
}

#[test]
fn definitions_nest_teachs_small_tasks() {
    // Sandwich = 2 Toast + Sliced X (Lettuce) + Sliced X (Tomato) + Clean X (Plate),
    // all placed on the Clean X's one plate.
    let d = task("Sandwich", &["1", "2"]).definition().clone();
    let names: Vec<(&str, &str)> = d
        .parts
        .iter()
        .map(|p| match &p.kind {
            definition::PartKind::Task(t) => (p.name.as_str(), t.name.as_str()),
            definition::PartKind::Objects(_) => (p.name.as_str(), "objects"),
        })
        .collect();
    assert_eq!(
        names,
        [
            ("bread", "Toast"),
            ("lettuce", "Sliced X"),
            ("tomato", "Sliced X"),
            ("plate", "Clean X")
        ]
    );
    assert_eq!(d.anchor.as_deref(), Some("plate"));
    assert_eq!(d.placements[0].mode, definition::Tail::One);
    // Parts asked for 0 times are left out.
    let d = task("Sandwich", &["0", "1"]).definition().clone();
    assert!(d.part("lettuce").is_none() && d.placements[0].heads.len() == 2);
    // A broken definition is refused.
    let mut bad = task("Plate Of Toast", &[]).definition().clone();
    bad.placements[0].tail = "cup".into();
    assert!(bad.validate().unwrap_err().contains("no part \"cup\""));
    let mut bad = task("Plate Of Toast", &[]).definition().clone();
    bad.placements[0].heads[0].0 = "plate".into();
    assert!(bad.validate().unwrap_err().contains("placed on itself"));
}

#[test]
fn one_object_may_satisfy_two_parts() {
    // Breakfast of one plate of toast and one apple dish: the toast slice and the
    // apple slice share one clean plate on the counter top. TEACh: success, 18 of
    // 18 (each dish's plate is "a clean plate", checked on its own).
    let t = breakfast([
        "0",
        "1",
        "0",
        "Plate",
        "1",
        "Plate",
        "0",
        "0",
        "0",
        "0",
        "0",
        "0",
        "0",
        "CounterTop",
    ]);
    let (mut w, c) = tools();
    let plate = put_in(&mut w, T::Plate, c);
    let toast = put_in(&mut w, T::BreadSliced, plate);
    w.obj_mut(toast).state.cooked = true;
    let apple = put_in(&mut w, T::AppleSliced, plate);
    expect(&t, &w, (true, 18, 18));
    // Not served: both dishes' serving conditions are unmet.
    let table = put(&mut w, T::DiningTable, [2.0, 0.0, 3.2], None);
    set_on(&mut w, plate, table);
    expect(&t, &w, (false, 16, 18));
    set_on(&mut w, plate, c);
    // The apple slice off the plate: the apple dish's placement fails.
    set_on(&mut w, apple, c);
    expect(&t, &w, (false, 17, 18));
}

#[test]
fn salad_slices_count_for_a_potato_dish_too() {
    // One potato dish (2 cooked potato slices on a plate) and one salad of 1
    // lettuce, 1 tomato and 2 cooked potato slices: one plate does both.
    let t = breakfast([
        "0",
        "0",
        "1",
        "Plate",
        "0",
        "Plate",
        "0",
        "0",
        "0",
        "1",
        "1",
        "1",
        "2",
        "CounterTop",
    ]);
    let (mut w, c) = tools();
    let plate = put_in(&mut w, T::Plate, c);
    put_in(&mut w, T::LettuceSliced, plate);
    put_in(&mut w, T::TomatoSliced, plate);
    for _ in 0..2 {
        let p = put_in(&mut w, T::PotatoSliced, plate);
        w.obj_mut(p).state.cooked = true;
    }
    expect(&t, &w, (true, 32, 32));
}

#[test]
fn on_follows_the_chain_of_parents() {
    // A mug of coffee on a plate on the counter top is on the counter top.
    let t = breakfast([
        "1",
        "0",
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
        "CounterTop",
    ]);
    let (mut w, c) = tools();
    let plate = put_in(&mut w, T::Plate, c);
    let mug = put_in(&mut w, T::Mug, plate);
    w.obj_mut(mug).state.liquid = Some(Liquid::Coffee);
    expect(&t, &w, (true, 6, 6));
    let table = put(&mut w, T::DiningTable, [2.0, 0.0, 3.2], None);
    set_on(&mut w, plate, table);
    expect(&t, &w, (false, 5, 6));
}

#[test]
fn placements_onto_any_object_are_not_capped() {
    // Two mugs of coffee on the counter: the serving placement asks for one and
    // counts both, so satisfied exceeds total (metrics cap it).
    let t = breakfast([
        "1",
        "0",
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
        "CounterTop",
    ]);
    let (mut w, c) = tools();
    for _ in 0..2 {
        let m = put_in(&mut w, T::Mug, c);
        w.obj_mut(m).state.liquid = Some(Liquid::Coffee);
    }
    expect(&t, &w, (true, 7, 6));
}

#[test]
fn placements_credit_only_complete_candidates() {
    // The worked example: a dirty plate, three tomato slices, one on the plate.
    // TEACh: 6 of 9 (the dirty plate holds the slice for no credit); from the
    // start (a whole tomato, the dirty plate) 4 of 9, so gc = 1 - 3/5 = 0.4.
    let t = task("N Slices Of X In Y", &["2", "Tomato", "on", "Plate"]);
    let (mut w, c) = tools();
    let plate = put_in(&mut w, T::Plate, c);
    w.obj_mut(plate).state.dirty = true;
    let tomato = put_in(&mut w, T::Tomato, c);
    let start = w.clone();
    expect(&t, &start, (false, 4, 9));
    w.obj_mut(tomato).alive = false;
    let s: Vec<ObjectId> = (0..3).map(|_| put_in(&mut w, T::TomatoSliced, c)).collect();
    set_on(&mut w, s[0], plate);
    expect(&t, &w, (false, 6, 9));
    let r = InstanceResult {
        success: false,
        init_sat: 4,
        init_total: 9,
        final_sat: 6,
        final_total: 9,
        path_len: 1,
        ref_len: 1,
        crashed: false,
    };
    assert!((r.gc() - 0.4).abs() < 1e-12);
    w.obj_mut(plate).state.dirty = false;
    expect(&t, &w, (false, 8, 9));
    set_on(&mut w, s[1], plate);
    expect(&t, &w, (true, 9, 9));

    // Plate Of Toast with an untoasted slice on a clean plate: 5 of 7, the
    // placement unmet (only toast counts).
    let t = task("Plate Of Toast", &[]);
    let (mut w, c) = tools();
    let plate = put_in(&mut w, T::Plate, c);
    let bread = put_in(&mut w, T::BreadSliced, plate);
    expect(&t, &w, (false, 5, 7));
    w.obj_mut(bread).state.cooked = true;
    expect(&t, &w, (true, 7, 7));
}

#[test]
fn implicit_parts_count_the_sink_and_the_knife() {
    // Clean X carries a sink (type, receptacle), Sliced X a knife (type): without
    // them a task cannot succeed.
    let t = task("N Slices Of X In Y", &["1", "Apple", "on", "Plate"]);
    let mut w = kitchen();
    let c = counter(&mut w);
    let plate = put_in(&mut w, T::Plate, c);
    put_in(&mut w, T::AppleSliced, plate);
    // Slice 1 + knife 0 + plate 2 + sink 0 + placement 1.
    expect(&t, &w, (false, 4, 7));
    put(&mut w, T::ButterKnife, [1.6, 0.9, 2.0], Some(c));
    expect(&t, &w, (false, 4, 7)); // only a Knife is a knife part
    put(&mut w, T::Knife, [1.6, 0.9, 2.1], Some(c));
    put(&mut w, T::SinkBasin, [2.3, 0.75, 2.2], Some(c));
    expect(&t, &w, (true, 7, 7));
}

#[test]
fn coffee_counts_the_best_partial_mug() {
    let t = task("Coffee", &[]);
    let (mut w, c) = tools();
    // No mug: 0 of 3 (type, clean, coffee).
    expect(&t, &w, (false, 0, 3));
    let dirty = put_in(&mut w, T::Mug, c);
    w.obj_mut(dirty).state.dirty = true;
    let clean = put_in(&mut w, T::Mug, c);
    // The clean mug (type + clean) is the best candidate.
    expect(&t, &w, (false, 2, 3));
    w.obj_mut(dirty).state.liquid = Some(Liquid::Coffee);
    expect(&t, &w, (false, 2, 3));
    w.obj_mut(clean).state.liquid = Some(Liquid::Coffee);
    expect(&t, &w, (true, 3, 3));
}

#[test]
fn partial_candidates_choose_the_best_plate() {
    let t = task("N Cooked Slices Of X In Y", &["2", "Potato", "on", "Plate"]);
    let (mut w, c) = tools();
    let a = put_in(&mut w, T::Plate, c); // clean
    let b = put_in(&mut w, T::Plate, c);
    w.obj_mut(b).state.dirty = true;
    let s1 = put_in(&mut w, T::PotatoSliced, b);
    w.obj_mut(s1).state.cooked = true;
    let _s2 = put_in(&mut w, T::PotatoSliced, a); // raw
    let s3 = put_in(&mut w, T::PotatoSliced, c);
    w.obj_mut(s3).state.cooked = true;
    // Slices 4 + knife 1; clean plate a 2 + sink 2; the placement onto a (the
    // only clean plate) holds no cooked slice: 0 of 2.
    expect(&t, &w, (false, 9, 11));
    w.obj_mut(b).state.dirty = false;
    // Plate b now counts and holds s1.
    expect(&t, &w, (false, 10, 11));
    set_on(&mut w, s3, b);
    expect(&t, &w, (true, 11, 11));
}

#[test]
fn all_parts_count_every_object_of_the_class() {
    let t = task("Clean All X", &["Mug"]);
    let (mut w, c) = tools();
    // No mug: the "all" part reports nothing; the sink part holds.
    expect(&t, &w, (true, 2, 2));
    let m: Vec<_> = (0..3).map(|_| put_in(&mut w, T::Mug, c)).collect();
    w.obj_mut(m[0]).state.dirty = true;
    w.obj_mut(m[2]).state.dirty = true;
    // 3 mugs x (class, clean) = 6, 4 met; + sink 2.
    expect(&t, &w, (false, 6, 8));
    // A dead mug does not count.
    w.obj_mut(m[2]).alive = false;
    expect(&t, &w, (false, 5, 6));
    // Dishware = Bowl + Plate: a dirty bowl and a clean plate.
    let d = task("Clean All X", &["Dishware"]);
    let bowl = put_in(&mut w, T::Bowl, c);
    w.obj_mut(bowl).state.dirty = true;
    put_in(&mut w, T::Plate, c);
    expect(&d, &w, (false, 5, 6));
}

#[test]
fn one_receptacle_versus_any() {
    // Three apples, two bowls. The apples' own part (class only) is always met
    // and reports nothing; the bowl part (class, receptacle) 2; the placement 3.
    let one = task("Put All X In One Y", &["Apple", "in", "Bowl"]);
    let any = task("Put All X On Y", &["Apple", "in", "Bowl"]);
    let (mut w, c) = tools();
    let b1 = put(&mut w, T::Bowl, [1.7, 0.9, 2.2], Some(c));
    let b2 = put(&mut w, T::Bowl, [2.0, 0.9, 2.4], Some(c));
    let a: Vec<_> = (0..3).map(|_| put_in(&mut w, T::Apple, c)).collect();
    expect(&one, &w, (false, 2, 5));
    set_on(&mut w, a[0], b1);
    set_on(&mut w, a[1], b1);
    set_on(&mut w, a[2], b2);
    expect(&one, &w, (false, 4, 5));
    expect(&any, &w, (true, 5, 5));
    set_on(&mut w, a[2], b1);
    expect(&one, &w, (true, 5, 5));
    // An apple on a plate in the bowl is in the bowl.
    let plate = put_in(&mut w, T::Plate, b2);
    set_on(&mut w, a[0], plate);
    expect(&any, &w, (true, 5, 5));
    // A sink basin is of class Sink.
    let sink = task("Put All X On Y", &["Apple", "in", "Sink"]);
    let basin = w.find(T::SinkBasin).unwrap();
    expect(&sink, &w, (false, 2, 5));
    for x in &a {
        set_on(&mut w, *x, basin);
    }
    expect(&sink, &w, (true, 5, 5));
}

#[test]
fn copies_of_a_nested_task_ask_for_more_objects() {
    // Breakfast of 2 coffees on the dining table: Coffee asked twice (2 mugs x
    // 3), the serving spot 2, the serving placement 2.
    let t = breakfast([
        "2",
        "0",
        "0",
        "Plate",
        "0",
        "Plate",
        "0",
        "1",
        "1",
        "0",
        "1",
        "1",
        "1",
        "DiningTable",
    ]);
    let (mut w, c) = tools();
    let table = put(&mut w, T::DiningTable, [2.0, 0.0, 3.2], None);
    let m1 = put_in(&mut w, T::Mug, table);
    w.obj_mut(m1).state.liquid = Some(Liquid::Coffee);
    expect(&t, &w, (false, 6, 10));
    let m2 = put_in(&mut w, T::Mug, c);
    expect(&t, &w, (false, 8, 10));
    set_on(&mut w, m2, table);
    w.obj_mut(m2).state.liquid = Some(Liquid::Coffee);
    expect(&t, &w, (true, 10, 10));
    // A plain Coffee in the same world: 3 of 3.
    expect(&task("Coffee", &[]), &w, (true, 3, 3));
}

#[test]
fn salad_water_plant_and_boil_totals() {
    // Salad [1, 2, 1]: lettuce 1 + knife 1, tomato 2 + knife 1, potato 2 + knife
    // 1, plate 2 + sink 2, placement 4: total 16.
    let t = task("Salad", &["1", "2", "1"]);
    let (mut w, c) = tools();
    expect(&t, &w, (false, 5, 16)); // the three knife parts and the sink
    let plate = put_in(&mut w, T::Plate, c);
    put_in(&mut w, T::LettuceSliced, plate);
    let p = put_in(&mut w, T::PotatoSliced, plate);
    expect(&t, &w, (false, 10, 16));
    w.obj_mut(p).state.cooked = true;
    put_in(&mut w, T::TomatoSliced, plate);
    put_in(&mut w, T::TomatoSliced, c);
    expect(&t, &w, (false, 15, 16));
    let plant = put(&mut w, T::HousePlant, [0.5, 0.0, 0.5], None);
    expect(&task("Water Plant", &[]), &w, (false, 1, 2));
    w.obj_mut(plant).state.liquid = Some(Liquid::Water);
    expect(&task("Water Plant", &[]), &w, (true, 2, 2));
    let b = task("Boil X", &["Potato"]);
    let pot = put_in(&mut w, T::Potato, c);
    expect(&b, &w, (false, 1, 2));
    w.obj_mut(pot).state.boiled = true;
    expect(&b, &w, (true, 2, 2));
}

#[test]
fn a_whole_object_fills_one_missing_slice() {
    // Sliced X asks for 3 tomato slices; while a whole tomato could still be cut
    // only one missing place is looked at (it scores 0: not a slice yet).
    let t = task("N Slices Of X In Y", &["3", "Tomato", "on", "Plate"]);
    let (mut w, c) = tools();
    let plate = put_in(&mut w, T::Plate, c);
    put_in(&mut w, T::Tomato, c);
    expect(&t, &w, (false, 5, 11));
    let s = put_in(&mut w, T::TomatoSliced, plate);
    expect(&t, &w, (false, 7, 11));
    let _ = s;
}

#[test]
fn drawable_tasks_are_the_fresh_tasks_the_checker_leaves_undone() {
    // The shared, once-built tasks and the early-exit check give the list that
    // building every candidate afresh and checking it fully gives.
    let mut drawn = 0;
    for fp in [1, 7, 12, 27, 203, 215, 308, 322, 410, 421] {
        for seed in [0, 5] {
            let sim = crate::sim::Sim::new(fp, seed).unwrap();
            let w = sim.world();
            for f in FAMILIES {
                let want: Vec<Task> = sample::candidates(w, f)
                    .into_iter()
                    .filter_map(|p| Task::new(f, &p).ok())
                    .filter(|t| {
                        check::shared_parts_available(t.definition(), w) && !t.check(w).success
                    })
                    .collect();
                let got = drawable_tasks(w, f);
                assert_eq!(
                    got.iter().map(|t| t.params()).collect::<Vec<_>>(),
                    want.iter().map(|t| t.params()).collect::<Vec<_>>(),
                    "{fp} {seed} {f}"
                );
                for (g, t) in got.iter().zip(&want) {
                    assert_eq!(g.definition(), t.definition());
                    assert_eq!(g.description(), t.description());
                }
                drawn += got.len();
            }
        }
    }
    assert!(drawn > 500, "{drawn} tasks drawable");
}
