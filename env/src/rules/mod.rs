//! The state-change rules of TEACH_FACTS section 3, one file per mechanic.
//!
//! Action effects (slice, pour, open/close, toggle) live in their mechanic's file
//! and are called by `interact`; the passive rules (sink, coffee, cooking,
//! toasting, boiling) run as an ordered pipeline after every action, see [`run`].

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
    let _ = (world, events);
}
