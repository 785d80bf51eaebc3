use super::*;
use crate::benchmark::game::{Recorder, Speaker};
use crate::expert::{plan_coffee, plan_slice, Expert, Mode, Step};
use crate::{ObjectType, Sim};

/// Plays `steps` with the expert, one dialog act before each step.
fn play(id: &str, floorplan: u32, seed: u64, task: &Task, steps: &[Step]) -> (Game, Sim) {
    let spec = TaskSpec {
        family: task.family().to_string(),
        params: task.params().to_vec(),
    };
    let mut rec = Recorder::new(id, floorplan, seed, spec);
    let mut sim = Sim::new(floorplan, seed).unwrap();
    let mut expert = Expert::new(Mode::Shortest);
    rec.say(Speaker::Follower, "hi, what should I do?");
    rec.say(Speaker::Commander, task.description());
    for (i, s) in steps.iter().enumerate() {
        for r in expert.run(&mut sim, std::slice::from_ref(s)).unwrap() {
            rec.push(&r);
        }
        if i % 2 == 1 {
            rec.say(Speaker::Commander, format!("good, now step {}", i + 2));
        }
    }
    (rec.finish(&sim), sim)
}

fn replay_to(game: &Game, n: u32) -> Sim {
    let mut sim = Sim::new(game.floorplan, game.seed).unwrap();
    for a in &game.actions[..n as usize] {
        sim.step(Sim::decode_action(a.action as i64, a.x, a.y).unwrap());
    }
    sim
}

#[test]
fn coffee_game_cuts_into_judgeable_edh_instances_and_a_tfd() {
    let task = Task::new("Coffee", &[]).unwrap();
    let sim = Sim::new(1, 0).unwrap();
    let mug = sim.world().find(ObjectType::Mug).unwrap();
    let steps = plan_coffee(sim.world(), mug).expect("kitchen 1 can make coffee");
    let (game, end) = play("k1", 1, 0, &task, &steps);
    assert!(task.is_satisfied(end.world()), "the expert made the coffee");
    game.replay().unwrap();
    let (edh, tfd) = cut(&game, &task).unwrap();
    assert!(!edh.is_empty());
    assert_eq!(tfd.ref_len as usize, game.actions.len());
    assert_eq!(
        tfd.final_gc.0, tfd.final_gc.1,
        "the reference completes the task"
    );
    assert!(tfd.init_gc.0 < tfd.init_gc.1);
    assert!(tfd.future_subgoals.len() >= steps.len());
    let mut last_end = 0;
    for e in &edh {
        assert!(e.start < e.end && e.start >= last_end, "{e:?}");
        last_end = e.end;
        assert!(!e.expected.is_empty());
        // The reference's own actions meet the expectations; the start state does not.
        let start = replay_to(&game, e.start);
        assert!(
            !judge(start.world(), &e.expected),
            "{}: already met at the start",
            e.id
        );
        assert_eq!(conditions(start.world(), &e.expected), e.expected_init);
        let stop = replay_to(&game, e.end);
        assert!(
            judge(stop.world(), &e.expected),
            "{}: not met by the reference",
            e.id
        );
        assert_eq!(task.goal_conditions(stop.world()), e.final_gc);
        assert!(e.dialog_history.iter().all(|u| u.at <= e.start));
        assert!(!e.future_subgoals.is_empty());
    }
    // Cutting is deterministic.
    assert_eq!(cut(&game, &task).unwrap().0, edh);
}

/// Asserts the checker's (success, satisfied, total) of `expected` in `w`
/// (each value below is what TEACh's checker gives on the same objects and
/// state changes; `HEARTH_TEACH_DUMP` as in the task tests).
#[track_caller]
fn expect(expected: &[Expectation], w: &World, want: (bool, u32, u32)) {
    if let Ok(path) = std::env::var("HEARTH_TEACH_DUMP") {
        use std::io::Write;
        let line = serde_json::json!({
            "case": std::panic::Location::caller().to_string(),
            "state_changes": teach_state_changes(expected),
            "objects": crate::task::teach_objects(w),
            "expected": [want.0, want.1, want.2],
        });
        let mut f = std::fs::OpenOptions::new()
            .create(true)
            .append(true)
            .open(path)
            .expect("dump file");
        writeln!(f, "{line}").expect("dump");
    }
    let r = report(w, expected);
    assert_eq!((r.success, r.satisfied, r.total), want, "{:#?}", r.subgoals);
}

fn ex(object_type: ObjectType, change: Change, count: u32) -> Expectation {
    Expectation {
        object_type,
        change,
        count,
    }
}

#[test]
fn slicing_is_judged_by_type_not_identity() {
    let task = Task::new(
        "N Slices Of X In Y",
        &["1", "Tomato", "on", "Plate"].map(String::from),
    )
    .unwrap();
    let sim = Sim::new(2, 1).unwrap();
    let tomato = sim.world().find(ObjectType::Tomato).unwrap();
    let steps = plan_slice(sim.world(), tomato).expect("kitchen 2 has a knife");
    let (game, end) = play("k2", 2, 1, &task, &steps);
    let made = end
        .world()
        .live()
        .filter(|o| o.kind == ObjectType::TomatoSliced)
        .count();
    assert!(made > 1);
    let (edh, _) = cut(&game, &task).unwrap();
    let slicing = edh
        .iter()
        .find(|e| e.expected.iter().any(|x| x.change == Change::Cut))
        .expect("a segment that slices the tomato");
    let x = *slicing
        .expected
        .iter()
        .find(|x| x.change == Change::Cut)
        .unwrap();
    assert_eq!(x.object_type, ObjectType::TomatoSliced);
    assert_eq!(x.count as usize, made, "every slice cut counts");
    // Any tomato slices count, whoever made them.
    let mut w = replay_to(&game, slicing.start).world().clone();
    assert!(!judge(&w, &[x]));
    let p = w.find(ObjectType::CounterTop).unwrap();
    for _ in 0..made {
        let pos = w.obj(p).support_box().center();
        w.add(
            ObjectType::TomatoSliced,
            pos,
            0,
            crate::geom::Vec3::new(0.07, 0.015, 0.07),
            Some(p),
        );
    }
    assert!(judge(&w, &[x]));
}

#[test]
fn partial_credit_counts_objects_of_the_type() {
    use crate::rules::testutil::{counter, kitchen, put_in};
    let mut w = kitchen();
    let c = counter(&mut w);
    let tomato = put_in(&mut w, ObjectType::Tomato, c);
    let cut3 = [ex(ObjectType::TomatoSliced, Change::Cut, 3)];
    // The whole tomato could still give every slice: one missing place, 0 met.
    expect(&cut3, &w, (false, 0, 3));
    put_in(&mut w, ObjectType::TomatoSliced, c);
    expect(&cut3, &w, (false, 1, 3));
    w.obj_mut(tomato).alive = false;
    put_in(&mut w, ObjectType::TomatoSliced, c);
    put_in(&mut w, ObjectType::TomatoSliced, c);
    expect(&cut3, &w, (true, 3, 3));
    // Two mugs must be clean: one is, the other meets its type only.
    let clean2 = [ex(ObjectType::Mug, Change::Dirty(false), 2)];
    let m1 = put_in(&mut w, ObjectType::Mug, c);
    let m2 = put_in(&mut w, ObjectType::Mug, c);
    w.obj_mut(m2).state.dirty = true;
    expect(&clean2, &w, (false, 3, 4));
    w.obj_mut(m2).state.dirty = false;
    expect(&clean2, &w, (true, 4, 4));
    // Both together: each expectation is checked on its own.
    let both = [cut3[0], clean2[0]];
    w.obj_mut(m1).state.dirty = true;
    expect(&both, &w, (false, 6, 7));
}

#[test]
fn placements_count_only_what_the_agent_placed() {
    use crate::rules::testutil::{counter, kitchen, put_in};
    let mut w = kitchen();
    let c = counter(&mut w);
    let plate = put_in(&mut w, ObjectType::Plate, c);
    let on_counter = [ex(
        ObjectType::Plate,
        Change::LastPlacedOn(Some(ObjectType::CounterTop)),
        1,
    )];
    // A plate that was always on the counter was never placed there.
    expect(&on_counter, &w, (false, 1, 2));
    w.obj_mut(plate).state.placed = true;
    expect(&on_counter, &w, (true, 2, 2));
    // Held, it was last picked up.
    w.obj_mut(plate).parent = None;
    w.obj_mut(plate).state.placed = false;
    w.agent.held = Some(plate);
    expect(&on_counter, &w, (false, 1, 2));
}

#[test]
fn changes_go_both_ways_and_only_the_tasks_are_kept() {
    use crate::rules::testutil::{counter, kitchen, put, put_in};
    let mut a = kitchen();
    let c = counter(&mut a);
    let fridge = put(&mut a, ObjectType::Fridge, [0.5, 0.0, 3.0], None);
    a.obj_mut(fridge).state.open = true;
    let basin = put_in(&mut a, ObjectType::SinkBasin, c);
    let mug = put_in(&mut a, ObjectType::Mug, c);
    a.obj_mut(mug).state.dirty = true;
    let apple = put_in(&mut a, ObjectType::Apple, c);
    let potato = put_in(&mut a, ObjectType::Potato, c);
    let mut b = a.clone();
    b.obj_mut(fridge).state.open = false;
    b.obj_mut(mug).state.dirty = false;
    b.obj_mut(mug).parent = Some(basin);
    b.obj_mut(mug).state.placed = true;
    b.obj_mut(apple).parent = None;
    b.agent.held = Some(apple);
    b.obj_mut(potato).state.cooked = true;
    b.obj_mut(potato).state.boiled = true;
    let ch = changes(&a, &b);
    assert_eq!(
        ch,
        vec![
            (ObjectType::Fridge, Change::Open(false)),
            (ObjectType::Mug, Change::Dirty(false)),
            (
                ObjectType::Mug,
                Change::LastPlacedOn(Some(ObjectType::Sink))
            ),
            (ObjectType::Apple, Change::PickedUp(true)),
            (ObjectType::Apple, Change::LastPlacedOn(None)),
            // Boiling is recorded as boiled, not also as cooked.
            (ObjectType::Potato, Change::Boiled(true)),
        ]
    );
    let coffee = Task::new("Coffee", &[]).unwrap();
    let kept = expectations(&a, &b, coffee.definition());
    assert_eq!(kept, vec![ex(ObjectType::Mug, Change::Dirty(false), 1)]);
    let boil = Task::new("Boil X", &["Potato".into()]).unwrap();
    let kept = expectations(&a, &b, boil.definition());
    assert_eq!(kept, vec![ex(ObjectType::Potato, Change::Boiled(true), 1)]);
    let put_all = Task::new("Put All X On Y", &["Mug", "in", "Sink"].map(String::from)).unwrap();
    let kept = expectations(&a, &b, put_all.definition());
    assert_eq!(
        kept,
        vec![ex(
            ObjectType::Mug,
            Change::LastPlacedOn(Some(ObjectType::Sink)),
            1
        )]
    );
}

#[test]
fn expectations_serialize_with_teachs_property_names() {
    let e = ex(ObjectType::Mug, Change::FilledWithCoffee(true), 2);
    let j = serde_json::to_value(e).unwrap();
    assert_eq!(
        j,
        serde_json::json!({"object_type": "Mug", "property": "simbotIsFilledWithCoffee",
                           "value": true, "count": 2})
    );
    let back: Expectation = serde_json::from_value(j).unwrap();
    assert_eq!(back, e);
    let cut = serde_json::to_value(ex(ObjectType::AppleSliced, Change::Cut, 1)).unwrap();
    assert_eq!(
        (&cut["property"], &cut["value"]),
        (&"objectType".into(), &"AppleSliced".into())
    );
    let on = ex(
        ObjectType::Mug,
        Change::LastPlacedOn(Some(ObjectType::Sink)),
        1,
    );
    let j = serde_json::to_value(on).unwrap();
    assert_eq!(j["value"], "Sink");
    assert_eq!(serde_json::from_value::<Expectation>(j).unwrap(), on);
    let off = ex(ObjectType::Fridge, Change::Open(false), 1);
    let j = serde_json::to_value(off).unwrap();
    assert_eq!(
        (&j["property"], &j["value"]),
        (&"isOpen".into(), &false.into())
    );
    assert_eq!(serde_json::from_value::<Expectation>(j).unwrap(), off);
    let bad =
        serde_json::json!({"object_type": "Mug", "property": "isShiny", "value": true, "count": 1});
    let e = serde_json::from_value::<Expectation>(bad)
        .unwrap_err()
        .to_string();
    assert!(e.contains("unknown property \"isShiny\""), "{e}");
}
