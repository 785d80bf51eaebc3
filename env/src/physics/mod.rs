//! Collision and spatial queries on a rapier3d mirror of the [`World`]. This is the
//! only module that touches rapier, parry or glam types; everything it exposes is
//! plain [`crate::geom`] data and [`ObjectId`]s.
//!
//! `Physics` mirrors the world's objects as colliders and answers queries: can the
//! agent stand here ([`Physics::agent_fits`]), does a box collide
//! ([`Physics::box_collides`]), what does a ray hit first ([`Physics::cast_ray`]),
//! is a segment unobstructed ([`Physics::line_of_sight`]), where is a free spot on a
//! receptacle ([`Physics::free_spot`]). It never changes the world.
//!
//! Invariants of the mirror (restored by every [`Physics::sync`]):
//! - every live object that is neither the held object nor (transitively) inside it
//!   has exactly one collider: an axis-aligned cuboid equal to its `aabb()`, with the
//!   object id and its class bits in `user_data`; no other collider exists;
//! - the query tree (a parry [`Bvh`](rapier3d::geometry::Bvh) whose leaf keys are the
//!   collider indices) holds exactly one leaf per collider, containing its box;
//! - `records[i]` describes what is mirrored for object `i` (handle, box, class), so a
//!   sync compares the world against it and touches only objects that changed.
//!
//! Walls and the floor are mirrored like any object when the world has `Wall` /
//! `Floor` objects; [`Physics::agent_fits`] and [`Physics::box_collides`] also check
//! the room rectangle analytically, so hand-built worlds without wall objects behave
//! correctly (rays leaving such a room hit nothing). Containers are solid boxes: a
//! ray into an open fridge stops at its box ([`Physics::line_of_sight`] ignores the
//! target's containers for that reason).

mod place;
pub use place::PLACE_STEP;
mod query;
#[cfg(test)]
mod tests;

use crate::geom::{Aabb, Vec3};
use crate::world::{ObjectId, World};
use rapier3d::dynamics::{IslandManager, RigidBodySet};
use rapier3d::geometry::{Bvh, BvhBuildStrategy, ColliderBuilder, ColliderHandle, ColliderSet};
use rapier3d::math::{Pose, Vector};
use rapier3d::parry::query::DefaultQueryDispatcher;
use rapier3d::pipeline::{QueryFilter, QueryPipeline};

/// Radius of the agent's capsule (metres).
pub const AGENT_RADIUS: f32 = 0.2;
/// Bottom of the agent's capsule above the floor (metres).
pub const AGENT_BOTTOM: f32 = 0.05;
/// Top of the agent's capsule above the floor (metres).
pub const AGENT_TOP: f32 = 1.8;
/// Overlaps up to this depth (metres) count as touching, not colliding.
pub const TOUCH_TOLERANCE: f32 = 0.001;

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

/// `user_data` bit: fixed furniture that blocks the agent (every fixed type but `Floor`).
const CLASS_BLOCKS_AGENT: u128 = 1 << 32;
/// `user_data` bit: the floor (ignored by box and agent queries).
const CLASS_FLOOR: u128 = 1 << 33;
/// `user_data` bit: fixed to the floorplan (furniture, walls, floor).
const CLASS_FIXED: u128 = 1 << 34;

/// What is mirrored for one object.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Record {
    /// Its collider, if mirrored.
    handle: Option<ColliderHandle>,
    /// The box the collider was built from (meaningful when `handle` is set).
    aabb: Aabb,
    /// The object's `pos` and `size` the box was computed from.
    pos: Vec3,
    /// See `pos`.
    size: Vec3,
    /// Its class bits (see the `CLASS_*` constants).
    class: u128,
}

impl Record {
    const EMPTY: Record = Record {
        handle: None,
        aabb: Aabb {
            min: Vec3::ZERO,
            max: Vec3::ZERO,
        },
        pos: Vec3::ZERO,
        size: Vec3::ZERO,
        class: 0,
    };

    /// The record of object `o` mirrored by collider `h`.
    fn of(o: &crate::world::Object, h: ColliderHandle) -> Record {
        Record {
            handle: Some(h),
            aabb: o.aabb(),
            pos: o.pos,
            size: o.size,
            class: class_of(o),
        }
    }
}

/// The collision world mirrored from a [`World`].
#[derive(Clone, Debug)]
pub struct Physics {
    /// One standalone cuboid collider per mirrored object.
    colliders: ColliderSet,
    /// Always empty; rapier's queries want a body set.
    bodies: RigidBodySet,
    /// Query tree over the colliders, keyed by collider index, updated incrementally.
    bvh: Bvh,
    /// Per-object mirror state, indexed by `ObjectId::index`.
    records: Vec<Record>,
}

/// Converts a geometry vector to rapier's.
fn to_r(v: Vec3) -> Vector {
    Vector::new(v.x, v.y, v.z)
}

/// Converts a rapier vector to a geometry vector.
fn from_r(v: Vector) -> Vec3 {
    Vec3::new(v.x, v.y, v.z)
}

/// The object id stored in a collider's `user_data`.
fn id_of(user_data: u128) -> ObjectId {
    ObjectId(user_data as u32)
}

/// Class bits of an object.
fn class_of(o: &crate::world::Object) -> u128 {
    let floor = matches!(o.kind, crate::ObjectType::Floor);
    let mut c = 0;
    if o.is_fixed() {
        c |= CLASS_FIXED;
        if !floor {
            c |= CLASS_BLOCKS_AGENT;
        }
    }
    if floor {
        c |= CLASS_FLOOR;
    }
    c
}

/// Half extents of a box, never below a tiny positive size (rapier rejects none, but
/// degenerate boxes make contact tests ill-conditioned).
fn half_extents(b: &Aabb) -> Vector {
    let h = b.half();
    Vector::new(h.x.max(1e-5), h.y.max(1e-5), h.z.max(1e-5))
}

/// Whether an object is carried by the agent (the held object or inside it).
fn carried(world: &World, id: ObjectId) -> bool {
    match world.agent.held {
        Some(h) => h == id || world.is_inside(id, h),
        None => false,
    }
}

impl Physics {
    /// Mirrors every live object of the world that the agent does not carry.
    pub fn new(world: &World) -> Physics {
        let mut colliders = ColliderSet::with_capacity(world.objects.len());
        let mut records = vec![Record::EMPTY; world.objects.len()];
        let mut leaves = Vec::with_capacity(world.objects.len());
        for o in world.objects.iter() {
            if !o.alive || carried(world, o.id) {
                continue;
            }
            let aabb = o.aabb();
            let class = class_of(o);
            let h = colliders.insert(Self::build(o.id, &aabb, class));
            let (index, _) = h.into_raw_parts();
            // The collider was just inserted, so the lookup cannot fail; the box is its AABB.
            if let Some(c) = colliders.get(h) {
                leaves.push((index as usize, c.compute_aabb()));
            }
            records[o.id.index()] = Record::of(o, h);
        }
        // Insertions are not fed to a physics pipeline; drop rapier's change lists.
        let _ = colliders.take_modified();
        Physics {
            colliders,
            bodies: RigidBodySet::new(),
            bvh: Bvh::from_iter(BvhBuildStrategy::Binned, leaves),
            records,
        }
    }

    /// The collider of an object with box `aabb`.
    fn build(id: ObjectId, aabb: &Aabb, class: u128) -> rapier3d::geometry::Collider {
        let h = half_extents(aabb);
        ColliderBuilder::cuboid(h.x, h.y, h.z)
            .translation(to_r(aabb.center()))
            .user_data(id.0 as u128 | class)
            .build()
    }

    /// Re-mirrors the world after objects moved, appeared, disappeared or were picked
    /// up. Only objects whose box, class, liveness or carried state changed touch the
    /// collider set and query tree (each in O(log n)); with nothing changed this is a
    /// single allocation-free pass over the objects.
    pub fn sync(&mut self, world: &World) {
        let mut changed = false;
        if self.records.len() < world.objects.len() {
            self.records.resize(world.objects.len(), Record::EMPTY);
        }
        for o in world.objects.iter() {
            let i = o.id.index();
            let want = o.alive && !carried(world, o.id);
            let rec = &self.records[i];
            let handle = rec.handle;
            if !want {
                if let Some(h) = handle {
                    self.remove_collider(h);
                    self.records[i].handle = None;
                    changed = true;
                }
                continue;
            }
            let same = rec.pos == o.pos && rec.size == o.size && rec.class == class_of(o);
            match handle {
                // Objects never change type, but a different world may reuse the index.
                Some(_) if same => {}
                Some(h) => {
                    let r = Record::of(o, h);
                    self.update_collider(h, o.id, &r.aabb, r.class);
                    self.records[i] = r;
                    changed = true;
                }
                None => {
                    let h = self
                        .colliders
                        .insert(Self::build(o.id, &o.aabb(), class_of(o)));
                    self.insert_leaf(h);
                    self.records[i] = Record::of(o, h);
                    changed = true;
                }
            }
        }
        // A different (shorter) world: drop what it no longer has.
        while self.records.len() > world.objects.len() {
            if let Some(Record {
                handle: Some(h), ..
            }) = self.records.pop()
            {
                self.remove_collider(h);
                changed = true;
            }
        }
        if changed {
            // Nothing consumes rapier's change lists; keep them from growing.
            let _ = self.colliders.take_modified();
            let _ = self.colliders.take_removed();
        }
    }

    /// Moves/resizes a collider in place and relocates its tree leaf.
    fn update_collider(&mut self, h: ColliderHandle, id: ObjectId, aabb: &Aabb, class: u128) {
        if let Some(c) = self.colliders.get_mut(h) {
            let he = half_extents(aabb);
            if let Some(cub) = c.shape_mut().as_cuboid_mut() {
                cub.half_extents = he;
            } else {
                c.set_shape(rapier3d::geometry::SharedShape::cuboid(he.x, he.y, he.z));
            }
            c.set_position(Pose::from_translation(to_r(aabb.center())));
            c.user_data = id.0 as u128 | class;
        }
        let (index, _) = h.into_raw_parts();
        self.bvh.remove(index);
        self.insert_leaf(h);
    }

    /// Adds the tree leaf of a collider.
    fn insert_leaf(&mut self, h: ColliderHandle) {
        if let Some(c) = self.colliders.get(h) {
            let (index, _) = h.into_raw_parts();
            self.bvh.insert(c.compute_aabb(), index);
        }
    }

    /// Removes a collider and its tree leaf.
    fn remove_collider(&mut self, h: ColliderHandle) {
        let (index, _) = h.into_raw_parts();
        self.bvh.remove(index);
        let mut islands = IslandManager::new();
        let mut soft = rapier3d::dynamics::SoftBodySet::new();
        let _ = self
            .colliders
            .remove(h, &mut islands, &mut self.bodies, &mut soft, false);
    }

    /// A rapier query pipeline over the mirror with the given filter.
    fn pipeline<'a>(&'a self, filter: QueryFilter<'a>) -> QueryPipeline<'a> {
        QueryPipeline {
            dispatcher: &DefaultQueryDispatcher,
            bvh: &self.bvh,
            bodies: &self.bodies,
            colliders: &self.colliders,
            filter,
        }
    }

    /// Number of colliders in the mirror (one per mirrored object).
    pub fn collider_count(&self) -> usize {
        self.colliders.len()
    }

    /// Whether an object currently has a collider (alive and not carried).
    pub fn is_mirrored(&self, id: ObjectId) -> bool {
        self.records
            .get(id.index())
            .is_some_and(|r| r.handle.is_some())
    }

    /// The box an object is mirrored with, if it is mirrored.
    pub fn mirrored_box(&self, id: ObjectId) -> Option<Aabb> {
        self.records
            .get(id.index())
            .and_then(|r| r.handle.map(|_| r.aabb))
    }
}
