//! Task language tests: parameter errors and hand-computed goal-condition counts.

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

/// Re-parents `id` onto `parent` (goal counting reads only the parent link).
pub(super) fn set_on(w: &mut World, id: ObjectId, parent: ObjectId) {
    let c = w.obj(parent).support_box().center();
    let o = w.obj_mut(id);
    o.parent = Some(parent);
    o.pos = crate::geom::Vec3::new(c.x, o.pos.y, c.z);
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
    let b = task(
        "Breakfast",
        &[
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
        ],
    );
    assert_eq!(
        b.description(),
        "Prepare breakfast: 1 coffee, 1 plate of toast, all on the DiningTable."
    );
    assert_eq!(b.def().subtasks.len(), 2);
    assert_eq!(b.def().subtasks[1].def.name, "Plate Of Toast");
}

#[test]
fn coffee_counts_the_best_partial_mug() {
    let t = task("Coffee", &[]);
    let mut w = kitchen();
    let c = counter(&mut w);
    // No mug: 0 of k = 3 (class, clean, coffee).
    assert_eq!(t.goal_conditions(&w), (0, 3));
    let dirty = put_in(&mut w, T::Mug, c);
    w.obj_mut(dirty).state.dirty = true;
    let clean = put_in(&mut w, T::Mug, c);
    // dirty mug: 1 (class); clean mug: 1 + 1 = 2 -> the best partial gives 2.
    assert_eq!(t.goal_conditions(&w), (2, 3));
    w.obj_mut(dirty).state.liquid = Some(Liquid::Coffee);
    // Now both score 2 (class + one property); still 2 of 3.
    assert_eq!(t.goal_conditions(&w), (2, 3));
    w.obj_mut(clean).state.liquid = Some(Liquid::Coffee);
    assert_eq!(t.goal_conditions(&w), (3, 3));
    assert!(t.is_satisfied(&w));
}

#[test]
fn partial_candidates_choose_the_best_instance() {
    // 2 cooked potato slices on a clean plate: slices k = 2 (class, cooked) + 1
    // relation = 3 each, n = 2 -> 6; plate k = 2 -> 2. Total 8.
    let t = task("N Cooked Slices Of X In Y", &["2", "Potato", "on", "Plate"]);
    let mut w = kitchen();
    let c = counter(&mut w);
    let a = put_in(&mut w, T::Plate, c); // clean
    let b = put_in(&mut w, T::Plate, c);
    w.obj_mut(b).state.dirty = true;
    let s1 = put_in(&mut w, T::PotatoSliced, b);
    w.obj_mut(s1).state.cooked = true;
    let _s2 = put_in(&mut w, T::PotatoSliced, a); // raw
    let s3 = put_in(&mut w, T::PotatoSliced, c);
    w.obj_mut(s3).state.cooked = true;
    // Plate a: 2 + best two of s1 (1+1+0), s2 (1+0+1), s3 (1+1+0) = 2 + 4 = 6.
    // Plate b: 1 + s1 (1+1+1 = 3) + one of the 2s = 1 + 5 = 6. Tie -> plate a: 6.
    assert_eq!(t.goal_conditions(&w), (6, 8));
    w.obj_mut(b).state.dirty = false;
    // Plate b: 2 + 3 + 2 = 7 beats plate a's 6.
    assert_eq!(t.goal_conditions(&w), (7, 8));
    set_on(&mut w, s3, b);
    // Plate b: 2 + 3 + 3 = 8.
    assert_eq!(t.goal_conditions(&w), (8, 8));
}

#[test]
fn all_components_count_every_object_of_the_class() {
    let t = task("Clean All X", &["Mug"]);
    let mut w = kitchen();
    let c = counter(&mut w);
    // No mug at all: nothing to count, vacuously satisfied.
    assert_eq!(t.goal_conditions(&w), (0, 0));
    let m: Vec<_> = (0..3).map(|_| put_in(&mut w, T::Mug, c)).collect();
    w.obj_mut(m[0]).state.dirty = true;
    w.obj_mut(m[2]).state.dirty = true;
    // 3 mugs x k = 2 (class, clean) = 6; satisfied 2 + 1 + 2... = 3 classes + 1 clean = 4.
    assert_eq!(t.goal_conditions(&w), (4, 6));
    // A dead mug does not count.
    w.obj_mut(m[2]).alive = false;
    assert_eq!(t.goal_conditions(&w), (3, 4));
    // Dishware = Bowl + Plate: a dirty bowl and a clean plate -> 4 conditions, 3 met.
    let d = task("Clean All X", &["Dishware"]);
    let bowl = put_in(&mut w, T::Bowl, c);
    w.obj_mut(bowl).state.dirty = true;
    put_in(&mut w, T::Plate, c);
    assert_eq!(d.goal_conditions(&w), (3, 4));
}

#[test]
fn one_instance_versus_any_instance() {
    // 3 apples, 2 bowls. Total = 3 (apple class) + 3 (relation) + 1 (bowl class) = 7.
    let one = task("Put All X In One Y", &["Apple", "in", "Bowl"]);
    let any = task("Put All X On Y", &["Apple", "in", "Bowl"]);
    let mut w = kitchen();
    let c = counter(&mut w);
    let b1 = put(&mut w, T::Bowl, [1.7, 0.9, 2.2], Some(c));
    let b2 = put(&mut w, T::Bowl, [2.3, 0.9, 2.2], Some(c));
    let a: Vec<_> = (0..3).map(|_| put_in(&mut w, T::Apple, c)).collect();
    assert_eq!(one.goal_conditions(&w), (4, 7));
    set_on(&mut w, a[0], b1);
    set_on(&mut w, a[1], b1);
    set_on(&mut w, a[2], b2);
    // One bowl: b1 scores 1 + (2 + 2 + 1) = 6; b2 1 + (1 + 1 + 2) = 5 -> 6.
    assert_eq!(one.goal_conditions(&w), (6, 7));
    // Any bowl: every apple is in some bowl -> 7.
    assert_eq!(any.goal_conditions(&w), (7, 7));
    set_on(&mut w, a[2], b1);
    assert_eq!(one.goal_conditions(&w), (7, 7));
    // A sink basin is a Sink: "in Sink" accepts the basin.
    let sink = task("Put All X On Y", &["Apple", "in", "Sink"]);
    let basin = put_in(&mut w, T::SinkBasin, c);
    assert_eq!(sink.goal_conditions(&w), (4, 7));
    for x in &a {
        set_on(&mut w, *x, basin);
    }
    assert_eq!(sink.goal_conditions(&w), (7, 7));
}

#[test]
fn nested_copies_use_distinct_objects_and_serving_counts() {
    // Breakfast of 2 coffees on the dining table: each copy has a mug with k = 3
    // plus its serving relation = 4; total 8.
    let t = task(
        "Breakfast",
        &[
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
        ],
    );
    let mut w = kitchen();
    let table = put(&mut w, T::DiningTable, [2.0, 0.0, 3.0], None);
    let c = counter(&mut w);
    let m1 = put_in(&mut w, T::Mug, table);
    w.obj_mut(m1).state.liquid = Some(Liquid::Coffee);
    // Copy 1 takes m1 (4 of 4); copy 2 finds no mug (0 of 4).
    assert_eq!(t.goal_conditions(&w), (4, 8));
    let m2 = put_in(&mut w, T::Mug, c);
    // Copy 2: m2 is clean (1 + 1), empty, on the counter -> 2.
    assert_eq!(t.goal_conditions(&w), (6, 8));
    set_on(&mut w, m2, table);
    w.obj_mut(m2).state.liquid = Some(Liquid::Coffee);
    assert_eq!(t.goal_conditions(&w), (8, 8));
    // A plain "Coffee" with the same world ignores serving: 3 of 3.
    assert_eq!(task("Coffee", &[]).goal_conditions(&w), (3, 3));
}

#[test]
fn language_validation_rejects_broken_definitions() {
    let mut d = task("Plate Of Toast", &[]).def().clone();
    assert_eq!(eval::validate(&d), Ok(()));
    d.relations[0].y = Target::Instance("cup".into());
    assert!(eval::validate(&d).is_err());
    let mut d2 = task("Plate Of Toast", &[]).def().clone();
    d2.components[1].count = Count::N(2);
    let e = eval::validate(&d2).unwrap_err().to_string();
    assert!(e.contains("must have count A"), "{e}");
}

#[test]
fn props_read_object_state() {
    let mut w = kitchen();
    let c = counter(&mut w);
    let s = put_in(&mut w, T::TomatoSliced, c);
    let tom = put_in(&mut w, T::Tomato, c);
    assert!(Prop::Sliced.holds(w.obj(s)) && !Prop::Sliced.holds(w.obj(tom)));
    let plant = put(&mut w, T::HousePlant, [0.5, 0.0, 0.5], None);
    assert!(!Prop::Watered.holds(w.obj(plant)));
    w.obj_mut(plant).state.liquid = Some(Liquid::Water);
    assert!(Prop::Watered.holds(w.obj(plant)) && Prop::FilledWithLiquid.holds(w.obj(plant)));
    assert_eq!(task("Water Plant", &[]).goal_conditions(&w), (2, 2));
}

#[test]
fn salad_and_boil_totals() {
    // Salad [1, 2, 1]: lettuce 1 x (class + on) = 2, tomato 2 x 2 = 4, potato
    // 1 x (class + cooked + on) = 3, plate class + clean = 2. Total 11.
    let t = task("Salad", &["1", "2", "1"]);
    let mut w = kitchen();
    let c = counter(&mut w);
    assert_eq!(t.goal_conditions(&w), (0, 11));
    let plate = put_in(&mut w, T::Plate, c);
    let l = put_in(&mut w, T::LettuceSliced, plate);
    let p = put_in(&mut w, T::PotatoSliced, plate);
    // plate 2 + lettuce 2 + potato (1 + 0 + 1) = 6.
    assert_eq!(t.goal_conditions(&w), (6, 11));
    w.obj_mut(p).state.cooked = true;
    put_in(&mut w, T::TomatoSliced, plate);
    put_in(&mut w, T::TomatoSliced, c);
    // + 1 cooked + tomato on it 2 + tomato on the counter 1 = 10.
    assert_eq!(t.goal_conditions(&w), (10, 11));
    assert!(!t.is_satisfied(&w));
    assert!(w.obj(l).parent == Some(plate));
    // Boil X: a potato, class + boiled = 2.
    let b = task("Boil X", &["Potato"]);
    let pot = put_in(&mut w, T::Potato, c);
    assert_eq!(b.goal_conditions(&w), (1, 2));
    w.obj_mut(pot).state.boiled = true;
    assert_eq!(b.goal_conditions(&w), (2, 2));
}
