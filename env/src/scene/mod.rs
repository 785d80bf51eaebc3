//! Procedural homes: floorplans per room type and per-episode object placement.
//!
//! Floorplan ids follow AI2-THOR: 1-30 kitchens, 201-230 living rooms,
//! 301-330 bedrooms, 401-430 bathrooms. A floorplan id fixes the room shape and
//! the furniture forever; the episode seed places the small objects, sets their
//! initial states and the agent's start pose.

use crate::world::World;
use serde::{Deserialize, Serialize};

/// The four room types of TEACh.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
pub enum RoomType {
    /// Kitchen (floorplans 1-30).
    Kitchen,
    /// Living room (201-230).
    LivingRoom,
    /// Bedroom (301-330).
    Bedroom,
    /// Bathroom (401-430).
    Bathroom,
}

impl RoomType {
    /// All room types.
    pub const ALL: [RoomType; 4] = [
        RoomType::Kitchen,
        RoomType::LivingRoom,
        RoomType::Bedroom,
        RoomType::Bathroom,
    ];
    /// The first floorplan id of this room type.
    pub fn base_id(self) -> u32 {
        match self {
            RoomType::Kitchen => 0,
            RoomType::LivingRoom => 200,
            RoomType::Bedroom => 300,
            RoomType::Bathroom => 400,
        }
    }
    /// The catalog room bit.
    pub fn rooms_bit(self) -> u8 {
        1 << (self as u8)
    }
    /// A readable name.
    pub fn name(self) -> &'static str {
        match self {
            RoomType::Kitchen => "kitchen",
            RoomType::LivingRoom => "living_room",
            RoomType::Bedroom => "bedroom",
            RoomType::Bathroom => "bathroom",
        }
    }
}

/// Floorplans per room type.
pub const FLOORPLANS_PER_ROOM: u32 = 30;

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
    let _ = room_type_of(id).ok_or(SceneError::UnknownFloorplan(id))?;
    let _ = seed;
    todo!("scene generation")
}
