//! Coffee rule: a running coffee machine fills an empty cup with coffee.
//!
//! **What it does.** Looks at every live fillable object whose parent is a
//! `CoffeeMachine` (in id order).
//!
//! **Preconditions.** The machine is on and the object holds no liquid. A mug
//! already full of water stays water (as in TEACh); cleanliness does not
//! matter to the machine (tasks check it separately).
//!
//! **Effects.** The object fills with [`Liquid::Coffee`] ([`Event::Filled`]).

use super::Event;
use crate::catalog::{Affordances, ObjectType};
use crate::world::{Liquid, World};

/// Runs the coffee rule.
pub fn run(world: &mut World, events: &mut Vec<Event>) {
    for i in 0..world.objects.len() {
        let o = &world.objects[i];
        if !o.alive || !o.kind.has(Affordances::FILLABLE) || o.state.liquid.is_some() {
            continue;
        }
        let brewing = o.parent.is_some_and(|p| {
            let m = world.obj(p);
            m.kind == ObjectType::CoffeeMachine && m.state.on
        });
        if brewing {
            let o = &mut world.objects[i];
            o.state.liquid = Some(Liquid::Coffee);
            events.push(Event::Filled(o.id, Liquid::Coffee));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::testutil::*;
    use super::*;

    #[test]
    fn fills_an_empty_mug_only_while_on() {
        let mut w = kitchen();
        let c = counter(&mut w);
        let m = put_in(&mut w, ObjectType::CoffeeMachine, c);
        let mug = put_in(&mut w, ObjectType::Mug, m);
        let mut ev = Vec::new();
        run(&mut w, &mut ev);
        assert_eq!(w.obj(mug).state.liquid, None);
        assert!(ev.is_empty());
        w.obj_mut(m).state.on = true;
        run(&mut w, &mut ev);
        assert_eq!(w.obj(mug).state.liquid, Some(Liquid::Coffee));
        assert!(!w.obj(mug).state.dirty);
        assert_eq!(ev, vec![Event::Filled(mug, Liquid::Coffee)]);
        run(&mut w, &mut ev);
        assert_eq!(ev.len(), 1, "no second event");
    }

    #[test]
    fn a_mug_of_water_stays_water_and_a_plate_is_not_filled() {
        let mut w = kitchen();
        let c = counter(&mut w);
        let m = put_in(&mut w, ObjectType::CoffeeMachine, c);
        w.obj_mut(m).state.on = true;
        let mug = put_in(&mut w, ObjectType::Mug, m);
        w.obj_mut(mug).state.liquid = Some(Liquid::Water);
        let mut ev = Vec::new();
        run(&mut w, &mut ev);
        assert_eq!(w.obj(mug).state.liquid, Some(Liquid::Water));
        assert!(ev.is_empty());
        // A mug beside the machine (on the counter) is not filled either.
        let cup = put(&mut w, ObjectType::Cup, [1.6, 0.9, 2.0], Some(c));
        run(&mut w, &mut ev);
        assert_eq!(w.obj(cup).state.liquid, None);
        assert!(ev.is_empty());
    }
}
