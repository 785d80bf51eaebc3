//! Collision and spatial queries. The only module that may touch rapier types
//! (the implementation below is being moved onto rapier3d; the API is fixed).
//!
//! `Physics` mirrors the world's objects as colliders and answers queries:
//! can the agent stand here, does a box collide, what does a ray hit first,
//! where is a free spot on a receptacle. It never changes the world.

use crate::geom::{Aabb, Vec3};
use crate::world::{ObjectId, World};

/// Radius of the agent's capsule (metres).
pub const AGENT_RADIUS: f32 = 0.2;

/// What a ray hit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RayHit {
    /// The object hit (walls and floor are objects too).
    pub object: ObjectId,
    /// Distance along the (unit) ray.
    pub distance: f32,
    /// The hit point.
    pub point: Vec3,
}

/// Free agent cells of a room: which 0.25 m grid positions the agent capsule fits.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct NavGrid {
    /// Cells along x (gx in 0..nx).
    pub nx: i32,
    /// Cells along z (gz in 0..nz).
    pub nz: i32,
    /// Row-major free flags, index gz * nx + gx.
    pub free: Vec<bool>,
}

impl NavGrid {
    /// Whether the agent may stand at grid cell (gx, gz).
    pub fn is_free(&self, gx: i32, gz: i32) -> bool {
        gx >= 0
            && gz >= 0
            && gx < self.nx
            && gz < self.nz
            && self.free[(gz * self.nx + gx) as usize]
    }
    /// Number of free cells.
    pub fn count(&self) -> usize {
        self.free.iter().filter(|f| **f).count()
    }
}

/// The collision world mirrored from a [`World`].
#[derive(Clone, Debug)]
pub struct Physics {
    boxes: Vec<(ObjectId, Aabb, bool)>,
}

impl Physics {
    /// Mirrors every live object of the world.
    pub fn new(world: &World) -> Physics {
        let mut p = Physics { boxes: Vec::new() };
        p.sync(world);
        p
    }
    /// Re-mirrors the world after objects moved, appeared or disappeared.
    pub fn sync(&mut self, world: &World) {
        self.boxes = world
            .live()
            .filter(|o| world.agent.held != Some(o.id))
            .map(|o| (o.id, o.aabb(), o.is_fixed()))
            .collect();
    }
    /// Whether the agent capsule (radius [`AGENT_RADIUS`], 0..1.8 m tall) fits at (x, z)
    /// without touching static furniture or walls.
    pub fn agent_fits(&self, world: &World, x: f32, z: f32) -> bool {
        let r = AGENT_RADIUS;
        if x - r < 0.0 || z - r < 0.0 || x + r > world.room.width || z + r > world.room.depth {
            return false;
        }
        let me = Aabb {
            min: Vec3::new(x - r, 0.05, z - r),
            max: Vec3::new(x + r, 1.8, z + r),
        };
        !self.boxes.iter().any(|(id, b, fixed)| {
            *fixed
                && !matches!(world.obj(*id).kind, crate::ObjectType::Floor)
                && b.overlaps(&me, 0.0)
        })
    }
    /// Computes the navigation grid of the agent positions.
    pub fn nav_grid(&self, world: &World) -> NavGrid {
        let nx = (world.room.width / crate::world::GRID).floor() as i32 + 1;
        let nz = (world.room.depth / crate::world::GRID).floor() as i32 + 1;
        let mut free = vec![false; (nx * nz) as usize];
        for gz in 0..nz {
            for gx in 0..nx {
                free[(gz * nx + gx) as usize] = self.agent_fits(
                    world,
                    gx as f32 * crate::world::GRID,
                    gz as f32 * crate::world::GRID,
                );
            }
        }
        NavGrid { nx, nz, free }
    }
    /// Whether a box collides with any live object except those in `ignore`
    /// (and anything resting inside them).
    pub fn box_collides(&self, world: &World, b: &Aabb, ignore: &[ObjectId]) -> bool {
        self.boxes.iter().any(|(id, ob, _)| {
            !ignore.iter().any(|i| *i == *id || world.is_inside(*id, *i))
                && !matches!(world.obj(*id).kind, crate::ObjectType::Floor)
                && ob.overlaps(b, 0.0)
        })
    }
    /// The first object a ray hits within `max_distance`.
    pub fn cast_ray(&self, origin: Vec3, dir: Vec3, max_distance: f32) -> Option<RayHit> {
        let d = dir.normalized();
        let mut best: Option<RayHit> = None;
        for (id, b, _) in &self.boxes {
            if let Some(t) = ray_aabb(origin, d, b) {
                if t <= max_distance && best.is_none_or(|h| t < h.distance) {
                    best = Some(RayHit {
                        object: *id,
                        distance: t,
                        point: origin + d * t,
                    });
                }
            }
        }
        best
    }
    /// A free spot for `held` on or in `receptacle`, nearest to `near` (a point on the
    /// receptacle), as the bottom-centre position of the placed object; `None` if full.
    pub fn free_spot(
        &self,
        world: &World,
        receptacle: ObjectId,
        held: ObjectId,
        near: Vec3,
    ) -> Option<Vec3> {
        let sb = world.obj(receptacle).support_box();
        let hs = world.obj(held).size;
        let mut best: Option<(f32, Vec3)> = None;
        let step = 0.05;
        let nx = ((sb.max.x - sb.min.x - hs.x) / step).floor() as i32;
        let nz = ((sb.max.z - sb.min.z - hs.z) / step).floor() as i32;
        if nx < 0 || nz < 0 || hs.y > sb.max.y - sb.min.y + 0.001 {
            return None;
        }
        for iz in 0..=nz {
            for ix in 0..=nx {
                let c = Vec3::new(
                    sb.min.x + hs.x * 0.5 + ix as f32 * step,
                    sb.min.y,
                    sb.min.z + hs.z * 0.5 + iz as f32 * step,
                );
                let b = Aabb {
                    min: Vec3::new(c.x - hs.x * 0.5, c.y + 0.001, c.z - hs.z * 0.5),
                    max: Vec3::new(c.x + hs.x * 0.5, c.y + hs.y, c.z + hs.z * 0.5),
                };
                if self.box_collides(world, &b, &[held, receptacle]) {
                    continue;
                }
                let d = c.distance_xz(near);
                if best.is_none_or(|(bd, _)| d < bd) {
                    best = Some((d, c));
                }
            }
        }
        best.map(|(_, c)| c)
    }
}

fn ray_aabb(o: Vec3, d: Vec3, b: &Aabb) -> Option<f32> {
    let mut tmin = 0.0f32;
    let mut tmax = f32::INFINITY;
    for (oo, dd, lo, hi) in [
        (o.x, d.x, b.min.x, b.max.x),
        (o.y, d.y, b.min.y, b.max.y),
        (o.z, d.z, b.min.z, b.max.z),
    ] {
        if dd.abs() < 1e-9 {
            if oo < lo || oo > hi {
                return None;
            }
        } else {
            let (t1, t2) = ((lo - oo) / dd, (hi - oo) / dd);
            tmin = tmin.max(t1.min(t2));
            tmax = tmax.min(t1.max(t2));
            if tmin > tmax {
                return None;
            }
        }
    }
    Some(tmin)
}
