//! Toasting rule: a running toaster toasts the bread slices in it.
//!
//! **What it does.** Looks at every live `BreadSliced` whose parent is a
//! `Toaster` (in id order). A toasted slice is a cooked slice (TEACh's toast is
//! a BreadSliced cooked in a toaster); there is no separate flag.
//!
//! **Preconditions.** The toaster is on and the slice is not yet cooked. Only
//! bread slices toast: other cookables in a toaster stay as they are.
//!
//! **Effects.** The slice becomes cooked ([`Event::Cooked`]).

use super::Event;
use crate::catalog::ObjectType;
use crate::world::World;

/// Runs the toasting rule.
pub fn run(world: &mut World, events: &mut Vec<Event>) {
    for i in 0..world.objects.len() {
        let o = &world.objects[i];
        if !o.alive || o.kind != ObjectType::BreadSliced || o.state.cooked {
            continue;
        }
        let toasting = o.parent.is_some_and(|p| {
            let t = world.obj(p);
            t.kind == ObjectType::Toaster && t.state.on
        });
        if toasting {
            let o = &mut world.objects[i];
            o.state.cooked = true;
            events.push(Event::Cooked(o.id));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::testutil::*;
    use super::*;

    #[test]
    fn toaster_toasts_bread_slices_only_when_on() {
        let mut w = kitchen();
        let c = counter(&mut w);
        let t = put_in(&mut w, ObjectType::Toaster, c);
        let bread = put_in(&mut w, ObjectType::BreadSliced, t);
        let egg = put(&mut w, ObjectType::EggCracked, [2.1, 1.1, 2.2], Some(t));
        let mut ev = Vec::new();
        run(&mut w, &mut ev);
        assert!(!w.obj(bread).state.cooked);
        assert!(ev.is_empty());
        w.obj_mut(t).state.on = true;
        super::super::run(&mut w, &mut ev);
        assert!(w.obj(bread).state.cooked);
        assert!(!w.obj(egg).state.cooked, "only bread toasts");
        assert_eq!(ev, vec![Event::Cooked(bread)]);
        run(&mut w, &mut ev);
        assert_eq!(ev.len(), 1);
    }

    #[test]
    fn bread_beside_a_running_toaster_stays_raw() {
        let mut w = kitchen();
        let c = counter(&mut w);
        let t = put_in(&mut w, ObjectType::Toaster, c);
        w.obj_mut(t).state.on = true;
        let bread = put(&mut w, ObjectType::BreadSliced, [1.6, 0.9, 2.0], Some(c));
        let mut ev = Vec::new();
        super::super::run(&mut w, &mut ev);
        assert!(!w.obj(bread).state.cooked);
        assert!(ev.is_empty());
    }
}
