//! Procedural homes: floorplans per room type and per-episode object placement.
//!
//! Floorplan ids follow AI2-THOR: 1-30 kitchens, 201-230 living rooms,
//! 301-330 bedrooms, 401-430 bathrooms. A floorplan id fixes the room shape and
//! the furniture forever; the episode seed places the small objects, sets their
//! initial states and the agent's start pose.
//!
//! # Conventions (shared with `render` and `physics`)
//!
//! - Yaw: an object's front faces `-z` rotated by `yaw` quarter turns:
//!   yaw 0 = front faces `-z`, yaw 1 = `-x`, yaw 2 = `+z`, yaw 3 = `+x`.
//!   Furniture against a wall faces into the room (against the wall at z = 0:
//!   yaw 2; at z = depth: yaw 0; at x = 0: yaw 3; at x = width: yaw 1).
//! - `size` is the full extent after rotation (x and z swapped for odd yaw).
//! - The room spans `[0, width] x [0, depth]` (3-8 m a side). The `Floor`
//!   object is a 1 cm slab just below y = 0; the four `Wall` objects (2.6 m
//!   high, 10 cm thick) stand just outside the rectangle.
//! - Counter tops, the sink deck and dresser tops are slabs; cabinets and
//!   drawers fill the space below them, so nothing sits inside a solid box.
//!   Nested fixtures (a basin in a sink, burners and appliances on a counter,
//!   knobs on its front, drawers under a desk top) have `parent = None`.
//! - Links: a `Faucet` links its basin, a `StoveKnob` its burner.
//!
//! # Invariants (tested over all 120 floorplans)
//!
//! - Furniture does not overlap other furniture except the intended nesting.
//! - The free cells of the navigation grid form one connected region covering
//!   at least a quarter of the grid, and every interactive fixture has a free
//!   cell within 1.0 m of its front face; a layout that fails is re-rolled from
//!   a derived sub-seed, deterministically.
//! - Every small object rests on or in a receptacle (`parent`), inside its
//!   support box, overlapping neither furniture nor other small objects.
//! - The same (id, seed) gives the same [`World::to_bytes`].

mod bathroom;
mod bedroom;
mod kitchen;
mod layout;
mod living;
mod placement;
#[cfg(test)]
mod tests;

use crate::catalog::ObjectType;
use crate::physics::Physics;
use crate::world::World;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::sync::OnceLock;

pub use crate::world::RoomType;

/// Floorplans per room type.
pub const FLOORPLANS_PER_ROOM: u32 = 30;

pub use placement::{receptacles_of, staple_objects};

/// The receptacle furniture that at least half of the floorplans of a room
/// type have (tested against the 120 floorplans): the pieces a task about
/// such a home can count on, where the others (a living room's dining table,
/// dresser or ottoman, a bedroom's safe, a bathroom's laundry hamper) turn up
/// only now and then.
pub fn usual_furniture(room: RoomType) -> &'static [ObjectType] {
    use ObjectType::*;
    match room {
        RoomType::Kitchen => &[
            Cabinet,
            CoffeeMachine,
            CounterTop,
            DiningTable,
            Drawer,
            Fridge,
            GarbageCan,
            Microwave,
            Shelf,
            Sink,
            SinkBasin,
            StoveBurner,
            Toaster,
        ],
        RoomType::LivingRoom => &[
            ArmChair,
            CoffeeTable,
            GarbageCan,
            Shelf,
            SideTable,
            Sofa,
            TVStand,
        ],
        RoomType::Bedroom => &[
            Bed,
            Chair,
            Desk,
            Drawer,
            Dresser,
            GarbageCan,
            LaundryHamper,
            Shelf,
            SideTable,
        ],
        RoomType::Bathroom => &[
            Bathtub,
            BathtubBasin,
            Cabinet,
            GarbageCan,
            HandTowelHolder,
            Shelf,
            Sink,
            SinkBasin,
            Toilet,
            ToiletPaperHanger,
            TowelHolder,
        ],
    }
}

/// Why a scene could not be made.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SceneError {
    /// The id is not one of the 120 floorplans.
    #[error("unknown floorplan {0}: valid ids are 1-30 (kitchens), 201-230 (living rooms), 301-330 (bedrooms), 401-430 (bathrooms)")]
    UnknownFloorplan(u32),
}

/// The room type of a floorplan id, if the id is valid.
pub fn room_type_of(id: u32) -> Option<RoomType> {
    RoomType::ALL
        .into_iter()
        .find(|r| id > r.base_id() && id <= r.base_id() + FLOORPLANS_PER_ROOM)
}

/// All 120 floorplan ids in ascending order.
pub fn floorplan_ids() -> Vec<u32> {
    RoomType::ALL
        .iter()
        .flat_map(|r| (1..=FLOORPLANS_PER_ROOM).map(move |i| r.base_id() + i))
        .collect()
}

/// Builds the episode world of floorplan `id` with objects placed from `seed`.
pub fn generate(id: u32, seed: u64) -> Result<World, SceneError> {
    let plan = plan(id)?;
    Ok(placement::populate(plan, seed))
}

/// The furniture-only world of floorplan `id` (no small objects; the agent
/// stands on a free cell chosen from the id).
pub fn floorplan(id: u32) -> Result<World, SceneError> {
    Ok(plan(id)?.world.clone())
}

/// How many layout attempts floorplan `id` needed before one passed the
/// checks (1 = the first), or `None` when every attempt failed and the plain
/// fallback room was used.
pub fn layout_attempts(id: u32) -> Result<Option<u32>, SceneError> {
    Ok(plan(id)?.attempts)
}

/// Layout attempts before the fallback room (never reached by the 120 ids; tested).
const MAX_ATTEMPTS: u32 = 500;

/// A floorplan's furniture and what episode placement needs to know about it.
#[derive(Debug)]
pub(crate) struct Plan {
    /// The furniture-only world.
    pub world: World,
    /// For each object, the piece it is set into.
    pub hosts: Vec<Option<crate::world::ObjectId>>,
    /// Free navigation cells (gx, gz), row-major.
    pub free: Vec<(i32, i32)>,
    /// Attempts used (see [`layout_attempts`]).
    pub attempts: Option<u32>,
}

fn slot(id: u32) -> Result<usize, SceneError> {
    let kind = room_type_of(id).ok_or(SceneError::UnknownFloorplan(id))?;
    Ok(kind as usize * FLOORPLANS_PER_ROOM as usize + (id - kind.base_id() - 1) as usize)
}

fn plan(id: u32) -> Result<&'static Plan, SceneError> {
    static PLANS: [OnceLock<Plan>; 4 * FLOORPLANS_PER_ROOM as usize] =
        [const { OnceLock::new() }; 4 * FLOORPLANS_PER_ROOM as usize];
    let i = slot(id)?;
    if let Some(p) = PLANS[i].get() {
        return Ok(p);
    }
    // Built outside the cell, so that no thread waits on another's build (a
    // process forked during one would wait forever); a plan is a pure function of
    // the id, so whichever thread stores it first stores the same plan.
    let built = build_plan(id);
    Ok(PLANS[i].get_or_init(|| built))
}

/// The room extents range (min, max) along x and z of a room type.
fn extents(kind: RoomType) -> ([f32; 2], [f32; 2]) {
    match kind {
        RoomType::Kitchen => ([3.5, 7.0], [3.5, 7.0]),
        RoomType::LivingRoom => ([4.0, 8.0], [4.0, 8.0]),
        RoomType::Bedroom => ([3.5, 6.5], [3.5, 6.5]),
        RoomType::Bathroom => ([3.0, 4.5], [3.0, 5.0]),
    }
}

fn build_plan(id: u32) -> Plan {
    // room_type_of succeeded in `slot` before any call here.
    let kind = room_type_of(id).unwrap_or(RoomType::Kitchen);
    for attempt in 0..MAX_ATTEMPTS {
        let sub = (id as u64) << 32 | attempt as u64;
        let mut rng = ChaCha8Rng::seed_from_u64(sub ^ 0x5EED_F100_0000_0000);
        let (ex, ez) = extents(kind);
        let w = layout::round5(rng.random_range(ex[0]..ex[1]));
        let d = layout::round5(rng.random_range(ez[0]..ez[1]));
        let mut b = layout::Builder::new(kind, id, w, d, rng);
        let built = match kind {
            RoomType::Kitchen => kitchen::build(&mut b),
            RoomType::LivingRoom => living::build(&mut b),
            RoomType::Bedroom => bedroom::build(&mut b),
            RoomType::Bathroom => bathroom::build(&mut b),
        };
        if built.is_none() {
            continue;
        }
        let grid = Physics::new(&b.world).nav_grid(&b.world);
        if layout::validate(&b.world, &grid).is_err() {
            continue;
        }
        if !placement::light_switch(&mut b, &layout::free_cells(&grid)) {
            continue;
        }
        // The switch sits on the wall, where it can touch cells next to it.
        let grid = Physics::new(&b.world).nav_grid(&b.world);
        if layout::validate(&b.world, &grid).is_err() {
            continue;
        }
        return finish(b, layout::free_cells(&grid), Some(attempt + 1));
    }
    // Fallback: the bare room (valid by construction).
    let rng = ChaCha8Rng::seed_from_u64(id as u64);
    let b = layout::Builder::new(kind, id, 4.0, 4.0, rng);
    let grid = Physics::new(&b.world).nav_grid(&b.world);
    let free = layout::free_cells(&grid);
    finish(b, free, None)
}

fn finish(mut b: layout::Builder, free: Vec<(i32, i32)>, attempts: Option<u32>) -> Plan {
    if !free.is_empty() {
        let (gx, gz) = free[b.rng.random_range(0..free.len())];
        b.world.agent.gx = gx;
        b.world.agent.gz = gz;
        b.world.agent.heading = 90 * b.rng.random_range(0..4u16);
    }
    Plan {
        world: b.world,
        hosts: b.hosts,
        free,
        attempts,
    }
}
