//! Pour: empty the held liquid into a container, a basin, or a house plant.
//!
//! **What it does.** Moves the liquid of the held object somewhere else. This
//! file also holds the Water Plant mechanic: a `HousePlant` is a fillable
//! object, and pouring water on it waters it.
//!
//! **Preconditions** (checked in this order, before any change):
//! - the agent holds a fillable object that holds a liquid, else
//!   [`Failure::PourNotAvailable`];
//! - the target is a sink or a bathtub (the fixture or its basin, as TEACh
//!   accepts both), or a fillable object other than the held one that holds no
//!   liquid, else [`Failure::InvalidPourTarget`].
//!
//! **Effects.** Into a sink or bathtub: the liquid drains away. Into an empty fillable: it
//! gets the held liquid ([`Event::Filled`]); a `HousePlant` that gets water
//! reports [`Event::Watered`] instead (another liquid just fills it, and only
//! water counts as watering). In every case the held object then holds nothing
//! ([`Event::Emptied`], reported last).

use super::Event;
use crate::action::Failure;
use crate::catalog::{Affordances, ObjectType};
use crate::world::{Liquid, ObjectId, World};

/// Checks whether the held liquid can be poured onto `target`; returns the
/// held object and its liquid.
pub fn check(world: &World, target: ObjectId) -> Result<(ObjectId, Liquid), Failure> {
    let held = world.agent.held.ok_or(Failure::PourNotAvailable)?;
    let h = world.obj(held);
    let liquid = match h.state.liquid {
        Some(l) if h.kind.has(Affordances::FILLABLE) => l,
        _ => return Err(Failure::PourNotAvailable),
    };
    let t = world.obj(target);
    let fillable = t.kind.has(Affordances::FILLABLE) && t.state.liquid.is_none();
    if target == held || !t.alive || !(t.kind.drains() || fillable) {
        return Err(Failure::InvalidPourTarget);
    }
    Ok((held, liquid))
}

/// Pours the held liquid onto `target`, after [`check`].
pub fn pour(world: &mut World, target: ObjectId, events: &mut Vec<Event>) -> Result<(), Failure> {
    let (held, liquid) = check(world, target)?;
    let t = world.obj_mut(target);
    if !t.kind.drains() {
        t.state.liquid = Some(liquid);
        if t.kind == ObjectType::HousePlant && liquid == Liquid::Water {
            events.push(Event::Watered(target));
        } else {
            events.push(Event::Filled(target, liquid));
        }
    }
    world.obj_mut(held).state.liquid = None;
    events.push(Event::Emptied(held));
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::super::testutil::*;
    use super::*;

    /// A kitchen where the agent holds a mug of `liquid`.
    fn holding(liquid: Option<Liquid>) -> (World, ObjectId, ObjectId) {
        let mut w = kitchen();
        let c = counter(&mut w);
        let mug = put(&mut w, ObjectType::Mug, [2.0, 1.15, 1.45], None);
        w.obj_mut(mug).state.liquid = liquid;
        w.agent.held = Some(mug);
        (w, c, mug)
    }

    #[test]
    fn water_into_an_empty_cup() {
        let (mut w, c, mug) = holding(Some(Liquid::Water));
        let cup = put_in(&mut w, ObjectType::Cup, c);
        let mut ev = Vec::new();
        pour(&mut w, cup, &mut ev).unwrap();
        assert_eq!(w.obj(cup).state.liquid, Some(Liquid::Water));
        assert_eq!(w.obj(mug).state.liquid, None);
        assert_eq!(
            ev,
            vec![Event::Filled(cup, Liquid::Water), Event::Emptied(mug)]
        );
    }

    #[test]
    fn coffee_into_a_sink_drains_away() {
        let (mut w, c, mug) = holding(Some(Liquid::Coffee));
        let basin = put_in(&mut w, ObjectType::SinkBasin, c);
        let mut ev = Vec::new();
        pour(&mut w, basin, &mut ev).unwrap();
        assert_eq!(w.obj(mug).state.liquid, None);
        assert_eq!(w.obj(basin).state.liquid, None);
        assert_eq!(ev, vec![Event::Emptied(mug)]);
    }

    #[test]
    fn sinks_and_bathtubs_drain_as_their_basins_do() {
        for fixture in [
            ObjectType::Sink,
            ObjectType::Bathtub,
            ObjectType::BathtubBasin,
        ] {
            let (mut w, _, mug) = holding(Some(Liquid::Water));
            let t = put(&mut w, fixture, [2.0, 0.0, 2.6], None);
            let mut ev = Vec::new();
            pour(&mut w, t, &mut ev).unwrap();
            assert_eq!(w.obj(mug).state.liquid, None, "{fixture:?}");
            assert_eq!(ev, vec![Event::Emptied(mug)]);
        }
        // A counter top does not take liquid.
        let (w, c, _) = holding(Some(Liquid::Water));
        assert_eq!(check(&w, c), Err(Failure::InvalidPourTarget));
    }

    #[test]
    fn water_on_a_house_plant_waters_it_but_wine_only_fills_it() {
        let (mut w, _, mug) = holding(Some(Liquid::Water));
        let plant = put(&mut w, ObjectType::HousePlant, [3.0, 0.0, 3.0], None);
        let mut ev = Vec::new();
        pour(&mut w, plant, &mut ev).unwrap();
        assert_eq!(w.obj(plant).state.liquid, Some(Liquid::Water));
        assert_eq!(ev, vec![Event::Watered(plant), Event::Emptied(mug)]);

        let plant2 = put(&mut w, ObjectType::HousePlant, [1.0, 0.0, 3.0], None);
        w.obj_mut(mug).state.liquid = Some(Liquid::Wine);
        ev.clear();
        pour(&mut w, plant2, &mut ev).unwrap();
        assert_eq!(w.obj(plant2).state.liquid, Some(Liquid::Wine));
        assert_eq!(
            ev,
            vec![Event::Filled(plant2, Liquid::Wine), Event::Emptied(mug)]
        );
    }

    #[test]
    fn check_reports_each_reason() {
        let (mut w, c, mug) = holding(None);
        let cup = put_in(&mut w, ObjectType::Cup, c);
        assert_eq!(check(&w, cup), Err(Failure::PourNotAvailable));
        w.agent.held = None;
        assert_eq!(check(&w, cup), Err(Failure::PourNotAvailable));
        w.agent.held = Some(mug);
        w.obj_mut(mug).state.liquid = Some(Liquid::Water);
        assert_eq!(check(&w, c), Err(Failure::InvalidPourTarget));
        assert_eq!(check(&w, mug), Err(Failure::InvalidPourTarget));
        w.obj_mut(cup).state.liquid = Some(Liquid::Coffee);
        assert_eq!(check(&w, cup), Err(Failure::InvalidPourTarget));
        w.obj_mut(cup).state.liquid = None;
        assert_eq!(check(&w, cup), Ok((mug, Liquid::Water)));
    }
}
