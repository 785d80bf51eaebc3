//! Turning a task into expert steps: for a [`Task`] and the full initial state,
//! the sequence of [`Step`]s that completes it (using the expert's planners).
//! `None` means this scene cannot be solved this way; the generator then rejects
//! the task instead of shipping it.

use crate::catalog::ObjectType;
use crate::expert::{plan_coffee, Step};
use crate::task::Task;
use crate::world::World;

/// The expert steps that complete `task` from state `world`, if it can be planned.
pub fn plan_task(task: &Task, world: &World) -> Option<Vec<Step>> {
    match task.family() {
        "Coffee" => {
            let mug = world.find(ObjectType::Mug)?;
            plan_coffee(world, mug)
        }
        _ => None,
    }
}
