//! Cooking rule: lit stove burners and running microwaves cook what they heat.
//!
//! **What it does.** For every live cookable object (in id order) it looks for a
//! heat source with [`heat_source`]:
//! - a `StoveBurner` that is on and is the object's parent, or the parent of the
//!   `Pan` or `Pot` the object is in (burners are switched directly or through
//!   their linked `StoveKnob`, see [`toggle`](super::toggle));
//! - a `Microwave` that is on and holds the object, directly or through
//!   containers (a potato in a bowl in the microwave).
//!
//! Toasters are the [`toast`](super::toast) rule's.
//!
//! **Preconditions.** The object is cookable and not yet cooked; a heat source
//! is on.
//!
//! **Effects.** The object becomes cooked ([`Event::Cooked`]). Cooking is
//! permanent: switching the heat off does not undo it.

use super::Event;
use crate::catalog::{Affordances, ObjectType};
use crate::world::{ObjectId, World};

/// The active burner or microwave heating `id`, if any.
pub fn heat_source(world: &World, id: ObjectId) -> Option<ObjectId> {
    let lit = |p: ObjectId, kind: ObjectType| {
        let o = world.obj(p);
        o.alive && o.kind == kind && o.state.on
    };
    let parent = world.obj(id).parent?;
    if lit(parent, ObjectType::StoveBurner) {
        return Some(parent);
    }
    let pk = world.obj(parent).kind;
    if matches!(pk, ObjectType::Pan | ObjectType::Pot) {
        if let Some(burner) = world.obj(parent).parent {
            if lit(burner, ObjectType::StoveBurner) {
                return Some(burner);
            }
        }
    }
    let mut cur = Some(parent);
    let mut guard = 0;
    while let Some(p) = cur {
        if lit(p, ObjectType::Microwave) {
            return Some(p);
        }
        cur = world.obj(p).parent;
        guard += 1;
        if guard > world.objects.len() {
            break;
        }
    }
    None
}

/// Runs the cooking rule.
pub fn run(world: &mut World, events: &mut Vec<Event>) {
    for i in 0..world.objects.len() {
        let o = &world.objects[i];
        if !o.alive || o.state.cooked || !o.kind.has(Affordances::COOKABLE) {
            continue;
        }
        let id = o.id;
        if heat_source(world, id).is_some() {
            world.objects[i].state.cooked = true;
            events.push(Event::Cooked(id));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::testutil::*;
    use super::*;
    use crate::action::ActionKind;
    use crate::interact;
    use crate::physics::Physics;

    #[test]
    fn knob_lights_the_burner_and_cooks_through_a_pan() {
        let mut w = kitchen();
        let c = counter(&mut w);
        let burner = put_in(&mut w, ObjectType::StoveBurner, c);
        let knob = put(&mut w, ObjectType::StoveKnob, [2.0, 0.8, 1.88], None);
        w.obj_mut(knob).link = Some(burner);
        let pan = put_in(&mut w, ObjectType::Pan, burner);
        let egg = put_in(&mut w, ObjectType::EggCracked, pan);
        let potato = put(&mut w, ObjectType::Potato, [1.6, 0.9, 2.0], Some(c));

        let mut ev = Vec::new();
        run(&mut w, &mut ev);
        assert!(!w.obj(egg).state.cooked, "the burner is off");
        assert!(ev.is_empty());

        let p = Physics::new(&w);
        let hit = w.obj(knob).center();
        interact::apply(&mut w, &p, ActionKind::ToggleOn, knob, hit, &mut ev).unwrap();
        assert!(w.obj(burner).state.on);
        super::super::run(&mut w, &mut ev);
        assert_eq!(
            ev,
            vec![
                Event::Toggled(knob, true),
                Event::Toggled(burner, true),
                Event::Cooked(egg)
            ]
        );
        assert!(w.obj(egg).state.cooked);
        assert!(!w.obj(egg).state.boiled);
        assert!(!w.obj(potato).state.cooked, "the counter is not hot");
        assert!(!w.obj(pan).state.cooked, "a pan is not cookable");

        // Turning the heat off keeps it cooked.
        interact::apply(&mut w, &p, ActionKind::ToggleOff, knob, hit, &mut ev).unwrap();
        assert!(!w.obj(burner).state.on);
        super::super::run(&mut w, &mut ev);
        assert!(w.obj(egg).state.cooked);
    }

    #[test]
    fn directly_on_a_burner_cooks_but_not_on_a_plate_on_it() {
        let mut w = kitchen();
        let c = counter(&mut w);
        let burner = put_in(&mut w, ObjectType::StoveBurner, c);
        w.obj_mut(burner).state.on = true;
        let potato = put_in(&mut w, ObjectType::Potato, burner);
        let mut ev = Vec::new();
        run(&mut w, &mut ev);
        assert!(w.obj(potato).state.cooked);
        assert_eq!(heat_source(&w, potato), Some(burner));

        let b2 = put(&mut w, ObjectType::StoveBurner, [1.7, 0.9, 2.3], Some(c));
        w.obj_mut(b2).state.on = true;
        let plate = put_in(&mut w, ObjectType::Plate, b2);
        let slice = put_in(&mut w, ObjectType::BreadSliced, plate);
        run(&mut w, &mut ev);
        assert!(!w.obj(slice).state.cooked);
        assert_eq!(ev, vec![Event::Cooked(potato)]);
    }

    #[test]
    fn microwave_cooks_only_when_on_even_through_a_bowl() {
        let mut w = kitchen();
        let c = counter(&mut w);
        let mw = put_in(&mut w, ObjectType::Microwave, c);
        let bowl = put_in(&mut w, ObjectType::Bowl, mw);
        let potato = put_in(&mut w, ObjectType::PotatoSliced, bowl);
        let egg = put_in(&mut w, ObjectType::EggCracked, mw);
        let mut ev = Vec::new();
        run(&mut w, &mut ev);
        assert!(!w.obj(potato).state.cooked && !w.obj(egg).state.cooked);
        assert!(ev.is_empty());
        w.obj_mut(mw).state.on = true;
        run(&mut w, &mut ev);
        assert!(w.obj(potato).state.cooked && w.obj(egg).state.cooked);
        assert_eq!(ev, vec![Event::Cooked(potato), Event::Cooked(egg)]);
    }
}
