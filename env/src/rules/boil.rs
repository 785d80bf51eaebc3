//! Boiling rule: an object that becomes cooked in a container of liquid is boiled.
//!
//! **What it does.** For every object that became cooked during this action
//! (the cook and toast passes reported [`Event::Cooked`] for it) while some
//! receptacle it rests in, up its chain of parents, holds a liquid: the
//! canonical case is a potato in a pot of water on a lit burner, or in a bowl
//! of water in a running microwave.
//!
//! **Preconditions.** It became cooked in this same action, so an object that
//! was cooked before it went into the water is never boiled (as in TEACh: a
//! task to boil a potato needs an uncooked one); a container in its chain holds
//! a liquid.
//!
//! **Effects.** The object becomes boiled ([`Event::Boiled`], after its
//! `Cooked` event).

use super::Event;
use crate::world::World;

/// Runs the boiling rule over the events of the current action.
pub fn run(world: &mut World, events: &mut Vec<Event>) {
    let cooked: Vec<_> = events
        .iter()
        .filter_map(|e| match e {
            Event::Cooked(id) => Some(*id),
            _ => None,
        })
        .collect();
    for id in cooked {
        if world.obj(id).state.boiled {
            continue;
        }
        let wet = world
            .ancestors(id)
            .any(|p| world.obj(p).state.liquid.is_some());
        if wet {
            world.obj_mut(id).state.boiled = true;
            events.push(Event::Boiled(id));
        }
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
    fn a_potato_cooked_before_the_water_arrives_never_boils() {
        let (mut w, burner, pot, potato) = stove();
        w.obj_mut(burner).state.on = true;
        super::super::run(&mut w, &mut Vec::new());
        w.obj_mut(pot).state.liquid = Some(Liquid::Water);
        let mut ev = Vec::new();
        super::super::run(&mut w, &mut ev);
        assert!(ev.is_empty(), "{ev:?}");
        assert!(w.obj(potato).state.cooked && !w.obj(potato).state.boiled);
    }

    #[test]
    fn water_anywhere_up_the_chain_counts() {
        // A potato on a plate in a bowl of water in a running microwave.
        let mut w = kitchen();
        let c = counter(&mut w);
        let mw = put_in(&mut w, ObjectType::Microwave, c);
        let bowl = put_in(&mut w, ObjectType::Bowl, mw);
        w.obj_mut(bowl).state.liquid = Some(Liquid::Water);
        let plate = put_in(&mut w, ObjectType::Plate, bowl);
        let potato = put_in(&mut w, ObjectType::Potato, plate);
        w.obj_mut(mw).state.on = true;
        let mut ev = Vec::new();
        super::super::run(&mut w, &mut ev);
        assert_eq!(ev, vec![Event::Cooked(potato), Event::Boiled(potato)]);
    }

    #[test]
    fn this_pass_reads_only_this_actions_cooking() {
        let (mut w, _, pot, potato) = stove();
        w.obj_mut(pot).state.liquid = Some(Liquid::Water);
        w.obj_mut(potato).state.cooked = true;
        let mut ev = Vec::new();
        run(&mut w, &mut ev);
        assert!(ev.is_empty() && !w.obj(potato).state.boiled);
        let mut ev = vec![Event::Cooked(potato)];
        run(&mut w, &mut ev);
        assert!(w.obj(potato).state.boiled);
        assert_eq!(ev, vec![Event::Cooked(potato), Event::Boiled(potato)]);
    }
}
