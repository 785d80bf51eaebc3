//! The TATC commander's oracle calls (docs/teach-rules.md section 8): [`progress_check`],
//! [`select_oid`] and [`search_object`], usable on any running [`Sim`].
//!
//! Invariants: every call is read-only on the episode (candidate poses are
//! rendered in a cloned world) and deterministic: ties are broken by grid
//! order, object id and catalog order, never by hash iteration.
//!
//! # Map coordinates
//!
//! [`Located::world_xz`] is the located object's AABB centre (x, z) in metres.
//! [`Located::map_px`] is the pixel of that point on [`render::top_down`] at
//! [`Located::px_per_metre`] (default [`MAP_PX_PER_METRE`]): with
//! `s = max(px_per_metre, 1)` and map height `h = ceil(depth * s)`,
//! column = floor(x * s) and row = floor(h - z * s) (+x right, +z up, row 0 at
//! the top), exactly the convention `top_down` draws with; see [`map_pixel`].
//!
//! [`render::top_down`]: crate::render::top_down

mod locate;
mod progress;
mod search;
#[cfg(test)]
mod tests;

use crate::catalog::ObjectType;
use crate::world::{ObjectId, World};

pub use crate::geom::Pose;
pub use locate::{select_oid, select_oid_at, MAX_HOTSPOTS};
pub use progress::{progress_check, Progress, StepStatus, SubgoalStatus};
pub use search::{match_types, search_object};

/// Default top-down map scale of [`Located::map_px`].
pub const MAP_PX_PER_METRE: f32 = 50.0;

/// What SelectOid (and SearchObject) return.
#[derive(Clone, Debug, PartialEq)]
pub struct Located {
    /// The object asked for.
    pub requested: ObjectId,
    /// The object actually located: `requested`, or the nearest visible ancestor
    /// receptacle when `requested` is hidden inside a closed container.
    pub located: ObjectId,
    /// The located object's type.
    pub object_type: ObjectType,
    /// The nearest navigable pose from which `located` is visible.
    pub pose: Pose,
    /// Grid steps (4-neighbour) from the agent's cell to the pose's cell.
    pub path_cells: u32,
    /// The located object's centre (x, z) in metres.
    pub world_xz: [f32; 2],
    /// Its pixel (column, row) on the top-down map at `px_per_metre`.
    pub map_px: [i64; 2],
    /// The map scale `map_px` is for.
    pub px_per_metre: f32,
    /// Relative (x, y) image points on the located object's visible pixels in the
    /// current egocentric 300 x 300 view; empty when it is not visible now.
    pub hotspots: Vec<[f32; 2]>,
}

/// Why an oracle call failed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum OracleError {
    /// No object has this id.
    #[error("unknown object id {0}")]
    UnknownObject(u32),
    /// The object no longer exists (sliced, cracked, ...).
    #[error("object {0} no longer exists")]
    DeadObject(u32),
    /// No free cell reachable from the agent sees the object.
    #[error("no reachable pose sees object {0} ({1})")]
    NoReachablePose(u32, &'static str),
    /// The name matches no object type.
    #[error("no object type matches {name:?}; did you mean {}?", suggestions.join(", "))]
    NoMatch {
        /// The name asked for.
        name: String,
        /// The closest type names.
        suggestions: Vec<String>,
    },
    /// The name matched types of which no live, unheld object is in the room.
    #[error("no {type_name} in this room (matched {name:?})")]
    NotPresent {
        /// The name asked for.
        name: String,
        /// The matched type name.
        type_name: &'static str,
    },
}

/// The top-down map pixel (column, row) of world point (x, z); see the module docs.
pub fn map_pixel(world: &World, x: f32, z: f32, px_per_metre: f32) -> [i64; 2] {
    let s = px_per_metre.max(1.0);
    let h = ((world.room.depth * s).ceil() as usize).max(1) as f32;
    [(x * s).floor() as i64, (h - z * s).floor() as i64]
}
