//! Driving a `Sim` through state edits (the real rules produce the states) and
//! checking the outcome after every edit (each the outcome TEACh's checker gives).

use super::{expect, set_on, task};
use crate::catalog::ObjectType as T;
use crate::rules::testutil::{counter, kitchen, put, put_in};
use crate::rules::{self, pour, slice, toggle};
use crate::world::{Liquid, ObjectId, World};
use crate::Sim;

/// Ids of the fixtures of the test kitchen.
#[derive(Clone, Copy)]
struct K {
    counter: ObjectId,
    basin: ObjectId,
    faucet: ObjectId,
    toaster: ObjectId,
    machine: ObjectId,
    table: ObjectId,
    knife: ObjectId,
}

fn setup() -> (World, K) {
    let mut w = kitchen();
    let counter = counter(&mut w);
    let right = put(&mut w, T::CounterTop, [3.0, 0.0, 2.2], None);
    let basin = put(&mut w, T::SinkBasin, [3.2, 0.75, 2.2], Some(right));
    let faucet = put(&mut w, T::Faucet, [3.2, 0.9, 2.47], None);
    w.obj_mut(faucet).link = Some(basin);
    let toaster = put(&mut w, T::Toaster, [2.3, 0.9, 2.4], Some(counter));
    let machine = put(&mut w, T::CoffeeMachine, [1.65, 0.9, 1.98], Some(counter));
    let table = put(&mut w, T::DiningTable, [1.0, 0.0, 3.3], None);
    let knife = put(&mut w, T::Knife, [2.2, 0.9, 2.0], Some(counter));
    let k = K {
        counter,
        basin,
        faucet,
        toaster,
        machine,
        table,
        knife,
    };
    (w, k)
}

fn hold(w: &mut World, id: ObjectId) {
    if let Some(h) = w.agent.held {
        w.obj_mut(h).parent = None;
    }
    w.obj_mut(id).parent = None;
    w.agent.held = Some(id);
}

/// Places the held object (or moves any object) onto `parent`.
fn place(w: &mut World, id: ObjectId, parent: ObjectId) {
    if w.agent.held == Some(id) {
        w.agent.held = None;
    }
    set_on(w, id, parent);
}

fn run(w: &mut World) {
    rules::run(w, &mut Vec::new());
}

/// Slices `id` with the kitchen's knife, puts the knife back; returns the slices.
fn cut(w: &mut World, k: K, id: ObjectId) -> Vec<ObjectId> {
    hold(w, k.knife);
    let (a, b) = slice::slice(w, id, &mut Vec::new()).expect("slice");
    place(w, k.knife, k.counter);
    (a.0..=b.0).map(ObjectId).collect()
}

/// Puts `id` in the sink, runs the water once, turns it off again.
fn rinse(w: &mut World, k: K, id: ObjectId) {
    place(w, id, k.basin);
    toggle::set_on(w, k.faucet, true, &mut Vec::new()).expect("faucet on");
    run(w);
    toggle::set_on(w, k.faucet, false, &mut Vec::new()).expect("faucet off");
}

fn toast(w: &mut World, k: K, ids: &[ObjectId]) {
    for id in ids {
        place(w, *id, k.toaster);
    }
    toggle::set_on(w, k.toaster, true, &mut Vec::new()).expect("toaster on");
    run(w);
    toggle::set_on(w, k.toaster, false, &mut Vec::new()).expect("toaster off");
}

fn brew(w: &mut World, k: K, mug: ObjectId) {
    place(w, mug, k.machine);
    toggle::set_on(w, k.machine, true, &mut Vec::new()).expect("machine on");
    run(w);
    toggle::set_on(w, k.machine, false, &mut Vec::new()).expect("machine off");
}

#[test]
fn coffee_step_by_step() {
    let t = task("Coffee", &[]);
    let (mut w, k) = setup();
    let mug = put_in(&mut w, T::Mug, k.counter);
    w.obj_mut(mug).state.dirty = true;
    w.obj_mut(mug).state.liquid = Some(Liquid::Water);
    let mut sim = Sim::from_world(w);
    expect(&t, sim.world(), (false, 1, 3)); // only the class
    sim.edit(|w| rinse(w, k, mug));
    expect(&t, sim.world(), (false, 2, 3)); // clean, still water
    sim.edit(|w| brew(w, k, mug));
    expect(&t, sim.world(), (false, 2, 3)); // water does not turn into coffee
    sim.edit(|w| {
        hold(w, mug);
        pour::pour(w, k.basin, &mut Vec::new()).expect("pour out");
        brew(w, k, mug);
    });
    expect(&t, sim.world(), (true, 3, 3));
    assert!(t.is_satisfied(sim.world()));
}

#[test]
fn plate_of_toast_step_by_step() {
    // Toast (class, cooked) 2; Clean X: plate (class, clean) 2 + sink 2; placement 1. Total 7.
    let t = task("Plate Of Toast", &[]);
    let (mut w, k) = setup();
    let bread = put_in(&mut w, T::Bread, k.counter);
    let plate = put(&mut w, T::Plate, [1.8, 0.9, 2.3], Some(k.counter));
    w.obj_mut(plate).state.dirty = true;
    let mut sim = Sim::from_world(w);
    expect(&t, sim.world(), (false, 3, 7));
    let mut slices = vec![];
    sim.edit(|w| slices = cut(w, k, bread));
    assert_eq!(slices.len(), 6);
    expect(&t, sim.world(), (false, 4, 7)); // a bread slice: its class
    sim.edit(|w| toast(w, k, &slices[..1]));
    expect(&t, sim.world(), (false, 5, 7));
    sim.edit(|w| rinse(w, k, plate));
    expect(&t, sim.world(), (false, 6, 7));
    sim.edit(|w| place(w, slices[0], plate));
    expect(&t, sim.world(), (true, 7, 7));
}

#[test]
fn n_slices_step_by_step() {
    // 3 slices 3 + knife 1; Clean X 4; placement 3. Total 11.
    let t = task("N Slices Of X In Y", &["3", "Tomato", "on", "Plate"]);
    let (mut w, k) = setup();
    let tomato = put_in(&mut w, T::Tomato, k.counter);
    let plate = put(&mut w, T::Plate, [1.8, 0.9, 2.3], Some(k.counter));
    let mut sim = Sim::from_world(w);
    expect(&t, sim.world(), (false, 5, 11));
    let mut s = vec![];
    sim.edit(|w| s = cut(w, k, tomato));
    expect(&t, sim.world(), (false, 8, 11));
    for (i, id) in s.iter().take(3).enumerate() {
        sim.edit(|w| place(w, *id, plate));
        expect(&t, sim.world(), (i == 2, 9 + i as u32, 11));
    }
    // A fourth slice on the plate changes nothing (at most N count).
    sim.edit(|w| place(w, s[3], plate));
    expect(&t, sim.world(), (true, 11, 11));
}

#[test]
fn put_all_in_one_step_by_step() {
    // Bowl part (class, receptacle) 2; placement of both apples 2. Total 4.
    let t = task("Put All X In One Y", &["Apple", "in", "Bowl"]);
    let (mut w, k) = setup();
    let a1 = put_in(&mut w, T::Apple, k.counter);
    let a2 = put_in(&mut w, T::Apple, k.table);
    let b1 = put_in(&mut w, T::Bowl, k.counter);
    let b2 = put_in(&mut w, T::Bowl, k.table);
    let mut sim = Sim::from_world(w);
    expect(&t, sim.world(), (false, 2, 4));
    sim.edit(|w| place(w, a1, b1));
    expect(&t, sim.world(), (false, 3, 4));
    sim.edit(|w| place(w, a2, b2));
    expect(&t, sim.world(), (false, 3, 4)); // two different bowls
    sim.edit(|w| place(w, a2, b1));
    expect(&t, sim.world(), (true, 4, 4));
    // A third apple appears on the table: "all" grows the total.
    sim.edit(|w| {
        put_in(w, T::Apple, k.table);
    });
    expect(&t, sim.world(), (false, 4, 5));
}

#[test]
fn clean_all_step_by_step() {
    let t = task("Clean All X", &["Plate"]);
    let (mut w, k) = setup();
    let p1 = put(&mut w, T::Plate, [1.7, 0.9, 2.3], Some(k.counter));
    let p2 = put(&mut w, T::Plate, [2.0, 0.0, 3.3], Some(k.table));
    w.obj_mut(p1).state.dirty = true;
    w.obj_mut(p2).state.dirty = true;
    let mut sim = Sim::from_world(w);
    expect(&t, sim.world(), (false, 4, 6));
    sim.edit(|w| rinse(w, k, p1));
    expect(&t, sim.world(), (false, 5, 6));
    sim.edit(|w| {
        place(w, p1, k.counter);
        rinse(w, k, p2);
    });
    expect(&t, sim.world(), (true, 6, 6));
}

#[test]
fn sandwich_step_by_step() {
    // 2 toasts 4; lettuce 1 + knife 1; tomato 1 + knife 1; Clean X 4; placement 4. Total 16.
    let t = task("Sandwich", &["1", "1"]);
    let (mut w, k) = setup();
    let bread = put_in(&mut w, T::Bread, k.counter);
    let lettuce = put_in(&mut w, T::Lettuce, k.table);
    let tomato = put(&mut w, T::Tomato, [0.7, 0.76, 3.3], Some(k.table));
    let plate = put(&mut w, T::Plate, [1.8, 0.9, 2.3], Some(k.counter));
    let mut sim = Sim::from_world(w);
    expect(&t, sim.world(), (false, 6, 16));
    let (mut b, mut l, mut tm) = (vec![], vec![], vec![]);
    sim.edit(|w| b = cut(w, k, bread));
    expect(&t, sim.world(), (false, 8, 16));
    sim.edit(|w| l = cut(w, k, lettuce));
    expect(&t, sim.world(), (false, 9, 16));
    sim.edit(|w| tm = cut(w, k, tomato));
    expect(&t, sim.world(), (false, 10, 16));
    sim.edit(|w| toast(w, k, &b[..2]));
    expect(&t, sim.world(), (false, 12, 16));
    for (i, id) in [b[0], b[1], l[0], tm[0]].into_iter().enumerate() {
        sim.edit(|w| place(w, id, plate));
        expect(&t, sim.world(), (i == 3, 13 + i as u32, 16));
    }
    assert!(t.is_satisfied(sim.world()));
}

#[test]
fn breakfast_step_by_step() {
    // Coffee 3; Plate Of Toast: toast 2, Clean X 4, placement 1; serving spot 2;
    // serving placement 2. Total 14.
    let t = task(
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
    let (mut w, k) = setup();
    let mug = put_in(&mut w, T::Mug, k.counter);
    let plate = put(&mut w, T::Plate, [1.8, 0.9, 2.3], Some(k.counter));
    let bread = put(&mut w, T::Bread, [2.0, 0.9, 2.35], Some(k.counter));
    let mut sim = Sim::from_world(w);
    expect(&t, sim.world(), (false, 8, 14));
    sim.edit(|w| brew(w, k, mug));
    expect(&t, sim.world(), (false, 9, 14));
    sim.edit(|w| place(w, mug, k.table));
    expect(&t, sim.world(), (false, 10, 14));
    let mut b = vec![];
    sim.edit(|w| b = cut(w, k, bread));
    expect(&t, sim.world(), (false, 11, 14));
    sim.edit(|w| toast(w, k, &b[..1]));
    expect(&t, sim.world(), (false, 12, 14));
    sim.edit(|w| place(w, b[0], plate));
    expect(&t, sim.world(), (false, 13, 14));
    sim.edit(|w| place(w, plate, k.table));
    expect(&t, sim.world(), (true, 14, 14));
    assert!(t.is_satisfied(sim.world()));
}
