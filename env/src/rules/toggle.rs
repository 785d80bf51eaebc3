//! ToggleOn and ToggleOff: switches, and the stove's knob-to-burner links.
//!
//! **What it does.** Sets the `on` flag of a toggleable object (faucets, coffee
//! machines, toasters, microwaves, lamps, burners, knobs, ...). The stove is two
//! linked parts: a `StoveKnob`'s `link` is its `StoveBurner`. Switching a knob
//! switches its burner to the same state, and switching a burner directly (the
//! knob is the usual handle; the burner is toggleable too) sets every knob
//! linked to it to match, so knob and burner never disagree. A `Faucet`'s `link`
//! is its basin; that is read by the [`sink`](super::sink) rule, not here.
//!
//! **Preconditions** (checked before any change):
//! - the type is toggleable, else [`Failure::NotToggleable`];
//! - ToggleOn: it is off, else [`Failure::AlreadyOn`];
//! - ToggleOff: it is on, else [`Failure::AlreadyOff`].
//!
//! **Effects.** The target flips, then the linked burner (for a knob) and the
//! other knobs of that burner follow; [`Event::Toggled`] is reported for every
//! object whose state changed, the target first, then by id. Heat, water and
//! coffee follow from the passive rules.

use super::Event;
use crate::action::Failure;
use crate::catalog::{Affordances, ObjectType};
use crate::world::{ObjectId, World};

/// Checks whether `target` can be switched to `on`.
pub fn check(world: &World, target: ObjectId, on: bool) -> Result<(), Failure> {
    let o = world.obj(target);
    if !o.kind.has(Affordances::TOGGLEABLE) {
        return Err(Failure::NotToggleable);
    }
    match (on, o.state.on) {
        (true, true) => Err(Failure::AlreadyOn),
        (false, false) => Err(Failure::AlreadyOff),
        _ => Ok(()),
    }
}

/// Switches `target` on (`on`) or off, after [`check`], with its stove links.
pub fn set_on(
    world: &mut World,
    target: ObjectId,
    on: bool,
    events: &mut Vec<Event>,
) -> Result<(), Failure> {
    check(world, target, on)?;
    world.obj_mut(target).state.on = on;
    events.push(Event::Toggled(target, on));
    let t = world.obj(target);
    let burner = match t.kind {
        ObjectType::StoveBurner => Some(target),
        ObjectType::StoveKnob => t
            .link
            .filter(|b| world.obj(*b).alive && world.obj(*b).kind == ObjectType::StoveBurner),
        _ => None,
    };
    let Some(burner) = burner else {
        return Ok(());
    };
    for i in 0..world.objects.len() {
        let o = &world.objects[i];
        let follows = o.id == burner || (o.kind == ObjectType::StoveKnob && o.link == Some(burner));
        if o.alive && follows && o.id != target && o.state.on != on {
            world.objects[i].state.on = on;
            events.push(Event::Toggled(ObjectId(i as u32), on));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::super::testutil::*;
    use super::*;

    /// A burner with two knobs linked to it, and an unlinked knob.
    fn stove() -> (World, ObjectId, ObjectId, ObjectId, ObjectId) {
        let mut w = kitchen();
        let c = counter(&mut w);
        let burner = put_in(&mut w, ObjectType::StoveBurner, c);
        let k1 = put(&mut w, ObjectType::StoveKnob, [1.9, 0.8, 1.88], None);
        let k2 = put(&mut w, ObjectType::StoveKnob, [2.1, 0.8, 1.88], None);
        let loose = put(&mut w, ObjectType::StoveKnob, [2.3, 0.8, 1.88], None);
        w.obj_mut(k1).link = Some(burner);
        w.obj_mut(k2).link = Some(burner);
        (w, burner, k1, k2, loose)
    }

    #[test]
    fn a_knob_switches_its_burner_and_the_sibling_knob() {
        let (mut w, burner, k1, k2, loose) = stove();
        let mut ev = Vec::new();
        set_on(&mut w, k1, true, &mut ev).unwrap();
        assert!(w.obj(k1).state.on && w.obj(burner).state.on && w.obj(k2).state.on);
        assert!(!w.obj(loose).state.on);
        assert_eq!(
            ev,
            vec![
                Event::Toggled(k1, true),
                Event::Toggled(burner, true),
                Event::Toggled(k2, true)
            ]
        );
        ev.clear();
        set_on(&mut w, k2, false, &mut ev).unwrap();
        assert!(!w.obj(k1).state.on && !w.obj(burner).state.on);
        assert_eq!(ev[0], Event::Toggled(k2, false));
        assert_eq!(ev.len(), 3);
    }

    #[test]
    fn a_burner_switched_directly_sets_its_knobs() {
        let (mut w, burner, k1, k2, loose) = stove();
        let mut ev = Vec::new();
        set_on(&mut w, burner, true, &mut ev).unwrap();
        assert!(w.obj(k1).state.on && w.obj(k2).state.on);
        assert!(!w.obj(loose).state.on);
        assert_eq!(
            ev,
            vec![
                Event::Toggled(burner, true),
                Event::Toggled(k1, true),
                Event::Toggled(k2, true)
            ]
        );
    }

    #[test]
    fn an_unlinked_knob_and_a_faucet_switch_alone() {
        let (mut w, burner, _, _, loose) = stove();
        let f = put(&mut w, ObjectType::Faucet, [1.0, 0.9, 2.4], None);
        let mut ev = Vec::new();
        set_on(&mut w, loose, true, &mut ev).unwrap();
        set_on(&mut w, f, true, &mut ev).unwrap();
        assert!(!w.obj(burner).state.on);
        assert_eq!(
            ev,
            vec![Event::Toggled(loose, true), Event::Toggled(f, true)]
        );
    }

    #[test]
    fn check_reports_each_reason() {
        let (mut w, burner, ..) = stove();
        let c = w.find(ObjectType::CounterTop).unwrap();
        assert_eq!(check(&w, c, true), Err(Failure::NotToggleable));
        assert_eq!(check(&w, burner, false), Err(Failure::AlreadyOff));
        w.obj_mut(burner).state.on = true;
        assert_eq!(check(&w, burner, true), Err(Failure::AlreadyOn));
        assert_eq!(check(&w, burner, false), Ok(()));
    }
}
