//! Boiling rule: a cookable heated in a container of liquid is boiled.
//!
//! **What it does.** For every live cookable object (in id order) that is being
//! heated (see [`cook::heat_source`](super::cook::heat_source): a lit burner
//! under its pot or pan, or a running microwave around it) while its parent
//! container holds a liquid: the canonical case is a potato in a pot of water
//! on a lit burner.
//!
//! TEACH_FACTS 3 says "boiled when it becomes cooked while its container holds
//! liquid"; Hearth also boils an object that was cooked before it went into the
//! water, so a task is never made impossible by cooking too early.
//!
//! **Preconditions.** Not yet boiled; heated; the direct parent holds a liquid.
//! Without liquid the object is only cooked (by [`cook`](super::cook)).
//!
//! **Effects.** The object becomes boiled ([`Event::Boiled`]) and cooked (a
//! boiled object is always cooked; [`cook`](super::cook) runs first and has
//! already reported that).

use super::cook::heat_source;
use super::Event;
use crate::catalog::Affordances;
use crate::world::World;

/// Runs the boiling rule.
pub fn run(world: &mut World, events: &mut Vec<Event>) {
    for i in 0..world.objects.len() {
        let o = &world.objects[i];
        if !o.alive || o.state.boiled || !o.kind.has(Affordances::COOKABLE) {
            continue;
        }
        let Some(parent) = o.parent else { continue };
        let id = o.id;
        if world.obj(parent).state.liquid.is_none() || heat_source(world, id).is_none() {
            continue;
        }
        let o = &mut world.objects[i];
        if !o.state.cooked {
            o.state.cooked = true;
            events.push(Event::Cooked(id));
        }
        o.state.boiled = true;
        events.push(Event::Boiled(id));
    }
}

#[cfg(test)]
mod tests {
    use super::super::testutil::*;
    use super::*;
    use crate::catalog::ObjectType;
    use crate::world::{Liquid, ObjectId};

    fn stove() -> (World, ObjectId, ObjectId, ObjectId) {
        let mut w = kitchen();
        let c = counter(&mut w);
        let burner = put_in(&mut w, ObjectType::StoveBurner, c);
        let pot = put_in(&mut w, ObjectType::Pot, burner);
        let potato = put_in(&mut w, ObjectType::Potato, pot);
        (w, burner, pot, potato)
    }

    #[test]
    fn potato_in_a_pot_of_water_on_a_lit_burner_boils() {
        let (mut w, burner, pot, potato) = stove();
        w.obj_mut(pot).state.liquid = Some(Liquid::Water);
        let mut ev = Vec::new();
        super::super::run(&mut w, &mut ev);
        assert!(!w.obj(potato).state.boiled, "burner off");
        assert!(ev.is_empty());
        w.obj_mut(burner).state.on = true;
        super::super::run(&mut w, &mut ev);
        assert!(w.obj(potato).state.boiled);
        assert!(w.obj(potato).state.cooked);
        assert_eq!(ev, vec![Event::Cooked(potato), Event::Boiled(potato)]);
        super::super::run(&mut w, &mut ev);
        assert_eq!(ev.len(), 2, "idempotent");
    }

    #[test]
    fn without_water_it_is_only_cooked() {
        let (mut w, burner, _, potato) = stove();
        w.obj_mut(burner).state.on = true;
        let mut ev = Vec::new();
        super::super::run(&mut w, &mut ev);
        assert!(w.obj(potato).state.cooked);
        assert!(!w.obj(potato).state.boiled);
        assert_eq!(ev, vec![Event::Cooked(potato)]);
    }

    #[test]
    fn already_cooked_potato_boils_when_the_water_arrives() {
        let (mut w, burner, pot, potato) = stove();
        w.obj_mut(burner).state.on = true;
        let mut ev = Vec::new();
        super::super::run(&mut w, &mut ev);
        w.obj_mut(pot).state.liquid = Some(Liquid::Water);
        run(&mut w, &mut ev);
        assert_eq!(ev, vec![Event::Cooked(potato), Event::Boiled(potato)]);
        assert!(w.obj(potato).state.boiled);
    }

    #[test]
    fn this_pass_alone_also_sets_cooked() {
        let (mut w, burner, pot, potato) = stove();
        w.obj_mut(burner).state.on = true;
        w.obj_mut(pot).state.liquid = Some(Liquid::Water);
        let mut ev = Vec::new();
        run(&mut w, &mut ev);
        assert!(w.obj(potato).state.cooked && w.obj(potato).state.boiled);
        assert_eq!(ev, vec![Event::Cooked(potato), Event::Boiled(potato)]);
    }
}
