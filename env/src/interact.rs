//! Object interactions: the preconditions and effects of Pickup, Place, Open,
//! Close, ToggleOn, ToggleOff, Slice and Pour on a resolved target.
//!
//! Every precondition is checked before any effect, so a failed interaction
//! leaves the world unchanged.

use crate::action::{ActionKind, Failure};
use crate::geom::Vec3;
use crate::physics::Physics;
use crate::rules::Event;
use crate::world::{ObjectId, World};

/// Applies interaction `kind` to `target`, hit at world point `hit`.
pub fn apply(
    world: &mut World,
    physics: &Physics,
    kind: ActionKind,
    target: ObjectId,
    hit: Vec3,
    events: &mut Vec<Event>,
) -> Result<(), Failure> {
    let _ = (world, physics, kind, target, hit, events);
    Err(Failure::NoTarget)
}
