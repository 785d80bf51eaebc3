//! The state-change rules of TEACH_FACTS section 3, one file per mechanic.
//!
//! Action effects (slice, pour, open/close, toggle) live in their mechanic's file
//! and are called by [`interact`](crate::interact); each checks every
//! precondition before it changes anything, so a failure leaves the world as it
//! was. The passive rules run as an ordered pipeline after every successful
//! action, see [`run`]:
//!
//! 1. [`sink`]: a running faucet cleans and fills what is in its basin;
//! 2. [`coffee`]: a running coffee machine fills an empty cup with coffee;
//! 3. [`cook`]: lit burners (directly or through a pan or pot) and running
//!    microwaves cook cookables;
//! 4. [`toast`]: a running toaster cooks bread slices;
//! 5. [`boil`]: a cookable heated in a container that holds liquid is boiled.
//!
//! Sink runs first so that water from a faucet is there before anything reads
//! it; boil runs after cook so a boiling reads "cooked, then boiled" in the
//! events. Every pass walks objects in id order (deterministic), changes a flag
//! only when it differs (idempotent: a second `run` changes nothing) and reports
//! an [`Event`] only for a real change.

pub mod boil;
pub mod coffee;
pub mod cook;
pub mod open;
pub mod pour;
pub mod sink;
pub mod slice;
pub mod toast;
pub mod toggle;

use crate::world::{Liquid, ObjectId, World};
use serde::{Deserialize, Serialize};

/// A state change, reported in `StepResult::events`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Event {
    /// An object was picked up.
    PickedUp(ObjectId),
    /// An object was placed on or in a receptacle.
    Placed(ObjectId, ObjectId),
    /// An object was opened (true) or closed (false).
    Opened(ObjectId, bool),
    /// An object was switched on (true) or off (false).
    Toggled(ObjectId, bool),
    /// A source was sliced; the slices are the ids from `.1` to `.2` inclusive.
    Sliced(ObjectId, ObjectId, ObjectId),
    /// An object became clean.
    Cleaned(ObjectId),
    /// An object was filled with a liquid.
    Filled(ObjectId, Liquid),
    /// An object was emptied.
    Emptied(ObjectId),
    /// An object became cooked.
    Cooked(ObjectId),
    /// An object became boiled.
    Boiled(ObjectId),
    /// A house plant was watered.
    Watered(ObjectId),
}

/// Runs every passive rule, in order, after an action.
pub fn run(world: &mut World, events: &mut Vec<Event>) {
    sink::run(world, events);
    coffee::run(world, events);
    cook::run(world, events);
    toast::run(world, events);
    boil::run(world, events);
}

/// Hand-built worlds for the rule and interaction tests.
#[cfg(test)]
pub(crate) mod testutil {
    use crate::catalog::ObjectType;
    use crate::geom::Vec3;
    use crate::scene::RoomType;
    use crate::world::{Agent, ObjectId, Room, World};

    /// An empty 4 x 4 m kitchen; the agent stands at (2.0, 1.0) looking along +z.
    pub fn kitchen() -> World {
        World {
            floorplan: 0,
            seed: 0,
            room: Room {
                kind: RoomType::Kitchen,
                width: 4.0,
                depth: 4.0,
                height: 2.6,
            },
            objects: vec![],
            agent: Agent {
                gx: 8,
                gz: 4,
                heading: 0,
                pitch: 30,
                held: None,
            },
        }
    }

    /// Adds an object of its catalog size with its bottom-centre at `pos`.
    pub fn put(
        w: &mut World,
        kind: ObjectType,
        pos: [f32; 3],
        parent: Option<ObjectId>,
    ) -> ObjectId {
        let s = kind.info().size;
        w.add(
            kind,
            Vec3::new(pos[0], pos[1], pos[2]),
            0,
            Vec3::new(s[0], s[1], s[2]),
            parent,
        )
    }

    /// Adds `kind` resting on the top (or floor) of `parent`'s support box, at its centre.
    pub fn put_in(w: &mut World, kind: ObjectType, parent: ObjectId) -> ObjectId {
        let sb = w.obj(parent).support_box();
        let c = sb.center();
        put(w, kind, [c.x, sb.min.y, c.z], Some(parent))
    }

    /// A counter top in front of the agent: x 1.5..2.5, z 1.9..2.5, top at 0.9 m.
    pub fn counter(w: &mut World) -> ObjectId {
        put(w, ObjectType::CounterTop, [2.0, 0.0, 2.2], None)
    }
}

#[cfg(test)]
mod tests {
    use super::testutil::*;
    use super::*;
    use crate::catalog::ObjectType;

    #[test]
    fn run_is_idempotent_and_quiet_when_nothing_changes() {
        let mut w = kitchen();
        let c = counter(&mut w);
        let basin = put_in(&mut w, ObjectType::SinkBasin, c);
        let f = put(&mut w, ObjectType::Faucet, [2.0, 0.9, 2.45], None);
        w.obj_mut(f).state.on = true;
        let plate = put_in(&mut w, ObjectType::Plate, basin);
        w.obj_mut(plate).state.dirty = true;
        let mut ev = Vec::new();
        run(&mut w, &mut ev);
        assert_eq!(ev, vec![Event::Cleaned(plate)]);
        let bytes = w.to_bytes();
        let mut ev2 = Vec::new();
        run(&mut w, &mut ev2);
        assert!(ev2.is_empty(), "{ev2:?}");
        assert_eq!(w.to_bytes(), bytes);
    }

    #[test]
    fn empty_world_runs() {
        let mut w = kitchen();
        let mut ev = Vec::new();
        run(&mut w, &mut ev);
        assert!(ev.is_empty());
    }
}
