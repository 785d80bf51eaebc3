//! Small, dependency-free geometry types shared by every module.
//!
//! Coordinates follow AI2-THOR: `y` is up, the floor is `y = 0`, the agent's
//! heading 0 looks along `+z`, heading 90 along `+x`. Lengths are metres.
//! These types are plain data (no rapier or nalgebra types leak out of
//! `physics`).

use crate::action::ActionKind;
use serde::{Deserialize, Serialize};
use std::ops::{Add, Mul, Neg, Sub};

/// A point or direction in world space (metres).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Vec3 {
    /// East-west.
    pub x: f32,
    /// Up.
    pub y: f32,
    /// North-south.
    pub z: f32,
}

impl Vec3 {
    /// The zero vector.
    pub const ZERO: Vec3 = Vec3 {
        x: 0.0,
        y: 0.0,
        z: 0.0,
    };

    /// Builds a vector.
    pub const fn new(x: f32, y: f32, z: f32) -> Self {
        Vec3 { x, y, z }
    }
    /// Dot product.
    pub fn dot(self, o: Vec3) -> f32 {
        self.x * o.x + self.y * o.y + self.z * o.z
    }
    /// Cross product.
    pub fn cross(self, o: Vec3) -> Vec3 {
        Vec3::new(
            self.y * o.z - self.z * o.y,
            self.z * o.x - self.x * o.z,
            self.x * o.y - self.y * o.x,
        )
    }
    /// Euclidean length.
    pub fn length(self) -> f32 {
        self.dot(self).sqrt()
    }
    /// Unit vector in the same direction (the zero vector stays zero).
    pub fn normalized(self) -> Vec3 {
        let l = self.length();
        if l > 0.0 {
            self * (1.0 / l)
        } else {
            self
        }
    }
    /// Component-wise minimum.
    pub fn min(self, o: Vec3) -> Vec3 {
        Vec3::new(self.x.min(o.x), self.y.min(o.y), self.z.min(o.z))
    }
    /// Component-wise maximum.
    pub fn max(self, o: Vec3) -> Vec3 {
        Vec3::new(self.x.max(o.x), self.y.max(o.y), self.z.max(o.z))
    }
    /// Distance between two points.
    pub fn distance(self, o: Vec3) -> f32 {
        (self - o).length()
    }
    /// Horizontal (x, z) distance between two points.
    pub fn distance_xz(self, o: Vec3) -> f32 {
        ((self.x - o.x).powi(2) + (self.z - o.z).powi(2)).sqrt()
    }
}

impl Add for Vec3 {
    type Output = Vec3;
    fn add(self, o: Vec3) -> Vec3 {
        Vec3::new(self.x + o.x, self.y + o.y, self.z + o.z)
    }
}
impl Sub for Vec3 {
    type Output = Vec3;
    fn sub(self, o: Vec3) -> Vec3 {
        Vec3::new(self.x - o.x, self.y - o.y, self.z - o.z)
    }
}
impl Mul<f32> for Vec3 {
    type Output = Vec3;
    fn mul(self, s: f32) -> Vec3 {
        Vec3::new(self.x * s, self.y * s, self.z * s)
    }
}
impl Neg for Vec3 {
    type Output = Vec3;
    fn neg(self) -> Vec3 {
        Vec3::new(-self.x, -self.y, -self.z)
    }
}

/// An axis-aligned box in world space.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Aabb {
    /// Minimum corner.
    pub min: Vec3,
    /// Maximum corner.
    pub max: Vec3,
}

impl Aabb {
    /// Corner `k` (0..8): bit 0 picks max x, bit 1 max y, bit 2 max z.
    pub fn corner(&self, k: usize) -> Vec3 {
        let pick = |bit: usize, lo: f32, hi: f32| if k & bit == 0 { lo } else { hi };
        Vec3::new(
            pick(1, self.min.x, self.max.x),
            pick(2, self.min.y, self.max.y),
            pick(4, self.min.z, self.max.z),
        )
    }
    /// A box from its centre and half extents.
    pub fn from_center(center: Vec3, half: Vec3) -> Aabb {
        Aabb {
            min: center - half,
            max: center + half,
        }
    }
    /// Centre of the box.
    pub fn center(&self) -> Vec3 {
        (self.min + self.max) * 0.5
    }
    /// Half extents of the box.
    pub fn half(&self) -> Vec3 {
        (self.max - self.min) * 0.5
    }
    /// Whether two boxes overlap by more than `eps` on every axis.
    pub fn overlaps(&self, o: &Aabb, eps: f32) -> bool {
        self.min.x < o.max.x - eps
            && o.min.x < self.max.x - eps
            && self.min.y < o.max.y - eps
            && o.min.y < self.max.y - eps
            && self.min.z < o.max.z - eps
            && o.min.z < self.max.z - eps
    }
    /// Whether the footprints (x, z) of two boxes overlap by more than `eps`.
    pub fn overlaps_xz(&self, o: &Aabb, eps: f32) -> bool {
        self.min.x < o.max.x - eps
            && o.min.x < self.max.x - eps
            && self.min.z < o.max.z - eps
            && o.min.z < self.max.z - eps
    }
    /// Whether a point lies inside (inclusive).
    pub fn contains(&self, p: Vec3) -> bool {
        p.x >= self.min.x
            && p.x <= self.max.x
            && p.y >= self.min.y
            && p.y <= self.max.y
            && p.z >= self.min.z
            && p.z <= self.max.z
    }
    /// The smallest box holding both.
    pub fn union(&self, o: &Aabb) -> Aabb {
        Aabb {
            min: self.min.min(o.min),
            max: self.max.max(o.max),
        }
    }
    /// The box both hold, if they meet (touching counts).
    pub fn intersection(&self, o: &Aabb) -> Option<Aabb> {
        let (min, max) = (self.min.max(o.min), self.max.min(o.max));
        (min.x <= max.x && min.y <= max.y && min.z <= max.z).then_some(Aabb { min, max })
    }
}

/// The heading of the agent, in quarter turns clockwise from `+z`.
pub fn heading_dir(heading_deg: u16) -> (i32, i32) {
    match heading_deg % 360 {
        0 => (0, 1),
        90 => (1, 0),
        180 => (0, -1),
        _ => (-1, 0),
    }
}

/// The grid step `(dx, dz)` of a translation (Forward, Backward, Pan Left, Pan
/// Right) at a heading; `(0, 0)` for every other action. The one definition of
/// where the motions go: the simulator, the expert's search and JARVIS's pose
/// integration all use it.
pub fn grid_delta(heading_deg: u16, kind: ActionKind) -> (i32, i32) {
    let (fx, fz) = heading_dir(heading_deg);
    match kind {
        ActionKind::Forward => (fx, fz),
        ActionKind::Backward => (-fx, -fz),
        ActionKind::PanLeft => (-fz, fx),
        ActionKind::PanRight => (fz, -fx),
        _ => (0, 0),
    }
}

/// Where an agent stands and looks on the 0.25 m grid: cell, heading (0, 90,
/// 180, 270; 0 looks along +z) and camera pitch (degrees, positive looks down).
/// The world's agent, the expert's search states (pitch 0: its motions never
/// change it), the oracle's answers and JARVIS's map frame (offsets from its
/// start) all speak in it.
#[derive(
    Clone, Copy, Debug, Default, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize,
)]
pub struct Pose {
    /// Grid cell x.
    pub gx: i32,
    /// Grid cell z.
    pub gz: i32,
    /// Heading in degrees (0, 90, 180, 270).
    pub heading: u16,
    /// Camera pitch in degrees.
    pub pitch: i16,
}

impl Pose {
    /// The pose at cell (0, 0), heading 0, pitched `pitch` (a map frame's start).
    pub fn origin(pitch: i16) -> Pose {
        Pose {
            pitch,
            ..Pose::default()
        }
    }

    /// The pose after `kind` went through (moves, turns and looks; interactions,
    /// Stop and Text leave it unchanged). Whether the motion is allowed is not
    /// checked here.
    pub fn after(self, kind: ActionKind) -> Pose {
        let (dx, dz) = grid_delta(self.heading, kind);
        let mut p = Pose {
            gx: self.gx + dx,
            gz: self.gz + dz,
            ..self
        };
        match kind {
            ActionKind::TurnLeft => p.heading = (p.heading + 270) % 360,
            ActionKind::TurnRight => p.heading = (p.heading + 90) % 360,
            ActionKind::LookUp => p.pitch -= 30,
            ActionKind::LookDown => p.pitch += 30,
            _ => {}
        }
        p
    }
}

/// The front direction (x, z) of an object with yaw `k` quarter turns: (0, 0, -1)
/// turned `k` quarter turns clockwise seen from above: 0 -> -z, 1 -> -x, 2 -> +z,
/// 3 -> +x. THE yaw convention of scenes, rendering and dialog.
pub fn yaw_front(yaw: u8) -> (f32, f32) {
    match yaw % 4 {
        0 => (0.0, -1.0),
        1 => (-1.0, 0.0),
        2 => (0.0, 1.0),
        _ => (1.0, 0.0),
    }
}
