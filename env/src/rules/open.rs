//! Open and Close: doors, drawers, lids and covers.
//!
//! **What it does.** Sets the `open` flag of an openable object: cabinets,
//! drawers, fridges, microwaves, safes, boxes, kettles, the toilet lid,
//! laptops, books, blinds and shower doors and curtains. Opening a container
//! makes its contents visible and reachable (`World::is_hidden`).
//!
//! **Preconditions** (checked in this order, before any change):
//! - the type is openable, else [`Failure::NotOpenable`];
//! - Open: it is closed, else [`Failure::AlreadyOpen`]; a `Microwave` that is
//!   on cannot be opened, [`Failure::CannotOpenWhileRunning`];
//! - Close: it is open, else [`Failure::AlreadyClosed`].
//!
//! **Effects.** `open` flips and [`Event::Opened`] reports it. A drawer's tray
//! slides out by `Object::drawer_offset` (back in on Close) and its contents move
//! with it. A running microwave may be closed, and closing does not switch
//! anything off.

use super::Event;
use crate::action::Failure;
use crate::catalog::{Affordances, ObjectType};
use crate::world::{ObjectId, World};

/// Checks whether `target` can be opened (`open`) or closed (`!open`).
pub fn check(world: &World, target: ObjectId, open: bool) -> Result<(), Failure> {
    let o = world.obj(target);
    if !o.kind.has(Affordances::OPENABLE) {
        return Err(Failure::NotOpenable);
    }
    match (open, o.state.open) {
        (true, true) => Err(Failure::AlreadyOpen),
        (false, false) => Err(Failure::AlreadyClosed),
        (true, false) if o.kind == ObjectType::Microwave && o.state.on => {
            Err(Failure::CannotOpenWhileRunning)
        }
        _ => Ok(()),
    }
}

/// Opens (`open`) or closes `target`, after [`check`].
pub fn set_open(
    world: &mut World,
    target: ObjectId,
    open: bool,
    events: &mut Vec<Event>,
) -> Result<(), Failure> {
    check(world, target, open)?;
    world.obj_mut(target).state.open = open;
    // A drawer's contents ride on its tray as it slides out or back in.
    let slide = {
        let mut o = world.obj(target).clone();
        o.state.open = true;
        o.drawer_offset()
    };
    if slide != crate::geom::Vec3::ZERO {
        let delta = if open { slide } else { -slide };
        let children: Vec<ObjectId> = world.children(target).map(|c| c.id).collect();
        for c in children {
            world.translate(c, delta);
        }
    }
    events.push(Event::Opened(target, open));
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::super::testutil::*;
    use super::*;

    #[test]
    fn open_and_close_a_fridge_hides_and_shows_contents() {
        let mut w = kitchen();
        let f = put(&mut w, ObjectType::Fridge, [2.0, 0.0, 3.0], None);
        let apple = put_in(&mut w, ObjectType::Apple, f);
        assert!(w.is_hidden(apple));
        let mut ev = Vec::new();
        set_open(&mut w, f, true, &mut ev).unwrap();
        assert!(w.obj(f).state.open);
        assert!(!w.is_hidden(apple));
        set_open(&mut w, f, false, &mut ev).unwrap();
        assert!(!w.obj(f).state.open);
        assert!(w.is_hidden(apple));
        assert_eq!(ev, vec![Event::Opened(f, true), Event::Opened(f, false)]);
    }

    #[test]
    fn toilet_laptop_book_and_box_open_too() {
        let mut w = kitchen();
        let c = counter(&mut w);
        let mut ev = Vec::new();
        for kind in [
            ObjectType::Toilet,
            ObjectType::Laptop,
            ObjectType::Book,
            ObjectType::Box,
            ObjectType::Kettle,
        ] {
            let id = put_in(&mut w, kind, c);
            set_open(&mut w, id, true, &mut ev).unwrap();
            assert!(w.obj(id).state.open, "{}", kind.name());
        }
        assert_eq!(ev.len(), 5);
    }

    #[test]
    fn a_running_microwave_closes_but_does_not_open() {
        let mut w = kitchen();
        let m = put(&mut w, ObjectType::Microwave, [2.0, 0.9, 2.2], None);
        w.obj_mut(m).state.on = true;
        w.obj_mut(m).state.open = true;
        let mut ev = Vec::new();
        set_open(&mut w, m, false, &mut ev).unwrap();
        assert!(w.obj(m).state.on, "closing does not switch it off");
        assert_eq!(
            set_open(&mut w, m, true, &mut ev),
            Err(Failure::CannotOpenWhileRunning)
        );
        assert!(!w.obj(m).state.open);
        w.obj_mut(m).state.on = false;
        assert_eq!(check(&w, m, true), Ok(()));
    }

    #[test]
    fn check_reports_each_reason() {
        let mut w = kitchen();
        let c = counter(&mut w);
        let cab = put(&mut w, ObjectType::Cabinet, [1.0, 0.0, 3.0], None);
        assert_eq!(check(&w, c, true), Err(Failure::NotOpenable));
        assert_eq!(check(&w, c, false), Err(Failure::NotOpenable));
        assert_eq!(check(&w, cab, false), Err(Failure::AlreadyClosed));
        w.obj_mut(cab).state.open = true;
        assert_eq!(check(&w, cab, true), Err(Failure::AlreadyOpen));
    }
}
