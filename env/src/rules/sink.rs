//! Sink rule: a running faucet cleans and fills what is in its basin.
//!
//! **What it does.** For every `SinkBasin` and `BathtubBasin` (in id order) it
//! finds the basin's faucet: the `Faucet`s whose `link` is the basin, or, when
//! no faucet links to it, the nearest `Faucet` with no link at all (TEACh pairs
//! every sink or bathtub basin with its nearest faucet; ties go to the lower id).
//!
//! **Preconditions.** One of the basin's faucets is on.
//!
//! **Effects.** Every live object inside the basin, directly or through other
//! objects (a cup on a plate in the sink), that is dirtyable and dirty becomes
//! clean ([`Event::Cleaned`]); every fillable one that holds no liquid fills
//! with water ([`Event::Filled`]). A cup of coffee stays coffee. Nothing happens
//! while the faucet is off, and nothing is reported twice.

use super::Event;
use crate::catalog::{Affordances, ObjectType};
use crate::world::{Liquid, ObjectId, World};

/// Runs the sink rule over every basin.
pub fn run(world: &mut World, events: &mut Vec<Event>) {
    for bi in 0..world.objects.len() {
        let b = &world.objects[bi];
        if !b.alive || !b.kind.is_basin() {
            continue;
        }
        let basin = b.id;
        if !faucet_running(world, basin) {
            continue;
        }
        for i in 0..world.objects.len() {
            let id = ObjectId(i as u32);
            if !world.objects[i].alive || !world.is_inside(id, basin) {
                continue;
            }
            let o = &mut world.objects[i];
            if o.kind.has(Affordances::DIRTYABLE) && o.state.dirty {
                o.state.dirty = false;
                events.push(Event::Cleaned(id));
            }
            if o.kind.has(Affordances::FILLABLE) && o.state.liquid.is_none() {
                o.state.liquid = Some(Liquid::Water);
                events.push(Event::Filled(id, Liquid::Water));
            }
        }
    }
}

/// The faucets that feed `basin`: those linked to it, else the nearest unlinked one.
pub fn faucets_of(world: &World, basin: ObjectId) -> Vec<ObjectId> {
    let faucets = || {
        world
            .live()
            .filter(|o| o.kind == ObjectType::Faucet)
            .map(|o| (o.id, o.link))
    };
    let linked: Vec<ObjectId> = faucets()
        .filter(|(_, l)| *l == Some(basin))
        .map(|(f, _)| f)
        .collect();
    if !linked.is_empty() {
        return linked;
    }
    let c = world.obj(basin).center();
    let mut best: Option<(f32, ObjectId)> = None;
    for (f, _) in faucets().filter(|(_, l)| l.is_none()) {
        let d = world.obj(f).center().distance(c);
        if best.is_none_or(|(bd, _)| d < bd) {
            best = Some((d, f));
        }
    }
    best.map(|(_, f)| vec![f]).unwrap_or_default()
}

/// Whether water runs into `basin` (one of its faucets is on).
pub fn faucet_running(world: &World, basin: ObjectId) -> bool {
    faucets_of(world, basin)
        .iter()
        .any(|f| world.obj(*f).state.on)
}

#[cfg(test)]
mod tests {
    use super::super::testutil::*;
    use super::*;

    /// A sink basin on the counter with a dirty plate, an empty mug on the plate,
    /// and a faucet linked to the basin.
    fn scene() -> (World, ObjectId, ObjectId, ObjectId, ObjectId) {
        let mut w = kitchen();
        let c = counter(&mut w);
        let basin = put_in(&mut w, ObjectType::SinkBasin, c);
        let f = put(&mut w, ObjectType::Faucet, [2.0, 0.9, 2.45], None);
        w.obj_mut(f).link = Some(basin);
        let plate = put_in(&mut w, ObjectType::Plate, basin);
        w.obj_mut(plate).state.dirty = true;
        let mug = put_in(&mut w, ObjectType::Mug, plate);
        (w, basin, f, plate, mug)
    }

    #[test]
    fn cleans_and_fills_only_while_the_faucet_is_on() {
        let (mut w, _, f, plate, mug) = scene();
        let mut ev = Vec::new();
        run(&mut w, &mut ev);
        assert!(ev.is_empty());
        assert!(w.obj(plate).state.dirty);
        assert_eq!(w.obj(mug).state.liquid, None);

        w.obj_mut(f).state.on = true;
        run(&mut w, &mut ev);
        assert_eq!(
            ev,
            vec![Event::Cleaned(plate), Event::Filled(mug, Liquid::Water)]
        );
        assert!(!w.obj(plate).state.dirty);
        assert_eq!(w.obj(plate).state.liquid, None, "a plate is not fillable");
        assert_eq!(w.obj(mug).state.liquid, Some(Liquid::Water));

        ev.clear();
        run(&mut w, &mut ev);
        assert!(ev.is_empty(), "nothing changes twice: {ev:?}");
    }

    #[test]
    fn coffee_stays_coffee_and_outside_objects_are_untouched() {
        let (mut w, _, f, _, mug) = scene();
        w.obj_mut(mug).state.liquid = Some(Liquid::Coffee);
        let c = w.find(ObjectType::CounterTop).unwrap();
        let cup = put(&mut w, ObjectType::Cup, [1.6, 0.9, 2.0], Some(c));
        w.obj_mut(cup).state.dirty = true;
        w.obj_mut(f).state.on = true;
        let mut ev = Vec::new();
        run(&mut w, &mut ev);
        assert_eq!(w.obj(mug).state.liquid, Some(Liquid::Coffee));
        assert!(w.obj(cup).state.dirty);
        assert_eq!(w.obj(cup).state.liquid, None);
        assert!(!ev.iter().any(|e| matches!(e, Event::Filled(..))));
    }

    #[test]
    fn unlinked_basin_uses_the_nearest_unlinked_faucet() {
        let mut w = kitchen();
        let c = counter(&mut w);
        let basin = put_in(&mut w, ObjectType::SinkBasin, c);
        let near = put(&mut w, ObjectType::Faucet, [2.0, 0.9, 2.45], None);
        let far = put(&mut w, ObjectType::Faucet, [3.5, 0.9, 3.5], None);
        let other_basin = put(&mut w, ObjectType::SinkBasin, [3.5, 0.9, 3.2], None);
        // A faucet linked elsewhere never feeds this basin, however close.
        let linked_elsewhere = put(&mut w, ObjectType::Faucet, [2.0, 0.9, 2.2], None);
        w.obj_mut(linked_elsewhere).link = Some(other_basin);
        assert_eq!(faucets_of(&w, basin), vec![near]);
        assert_eq!(faucets_of(&w, other_basin), vec![linked_elsewhere]);

        let plate = put_in(&mut w, ObjectType::Plate, basin);
        w.obj_mut(plate).state.dirty = true;
        let mut ev = Vec::new();
        w.obj_mut(far).state.on = true;
        w.obj_mut(linked_elsewhere).state.on = true;
        run(&mut w, &mut ev);
        assert!(
            w.obj(plate).state.dirty,
            "the far faucet is not this basin's"
        );
        assert!(ev.is_empty());
        w.obj_mut(near).state.on = true;
        run(&mut w, &mut ev);
        assert_eq!(ev, vec![Event::Cleaned(plate)]);
    }

    #[test]
    fn bathtub_basin_counts_and_no_faucet_means_nothing() {
        let mut w = kitchen();
        let tub = put(&mut w, ObjectType::BathtubBasin, [2.0, 0.0, 3.0], None);
        let cloth = put_in(&mut w, ObjectType::Cloth, tub);
        w.obj_mut(cloth).state.dirty = true;
        let mut ev = Vec::new();
        run(&mut w, &mut ev);
        assert!(w.obj(cloth).state.dirty);
        let f = put(&mut w, ObjectType::Faucet, [2.0, 0.4, 3.4], None);
        w.obj_mut(f).state.on = true;
        run(&mut w, &mut ev);
        assert_eq!(ev, vec![Event::Cleaned(cloth)]);
    }
}
