//! Agent, box, ray and line-of-sight queries over the rapier mirror.
//!
//! All queries are read-only, allocation-free (except [`Physics::overlapping`],
//! which writes into a caller's buffer) and deterministic: results never depend on
//! the query tree's internal layout (ray ties go to the lowest object id).

use super::{
    from_r, id_of, to_r, Physics, RayHit, AGENT_BOTTOM, AGENT_RADIUS, AGENT_TOP,
    CLASS_BLOCKS_AGENT, CLASS_FLOOR, TOUCH_TOLERANCE,
};
use super::{half_extents, NavGrid};
use crate::geom::{Aabb, Vec3};
use crate::world::{ObjectId, World, GRID};
use rapier3d::geometry::{Capsule, Collider, ColliderHandle, Cuboid, Ray};
use rapier3d::math::{Pose, Vector};
use rapier3d::pipeline::QueryFilter;

/// Hits within this distance of the nearest one count as ties (metres).
const RAY_TIE: f32 = 1e-5;

/// Whether `id` is one of `ignore` or (transitively) inside one of them.
fn ignored(world: &World, id: ObjectId, ignore: &[ObjectId]) -> bool {
    ignore.iter().any(|i| *i == id || world.is_inside(id, *i))
}

impl Physics {
    /// Whether the agent capsule (radius [`AGENT_RADIUS`], from [`AGENT_BOTTOM`] to
    /// [`AGENT_TOP`] above the floor) fits at (x, z): inside the room rectangle and
    /// not intersecting any fixed furniture or wall (the floor and small objects do
    /// not block). Touching (within [`TOUCH_TOLERANCE`]) is allowed.
    pub fn agent_fits(&self, world: &World, x: f32, z: f32) -> bool {
        let r = AGENT_RADIUS;
        if x - r < 0.0 || z - r < 0.0 || x + r > world.room.width || z + r > world.room.depth {
            return false;
        }
        let radius = r - TOUCH_TOLERANCE;
        let half_height = ((AGENT_TOP - AGENT_BOTTOM) * 0.5 - r).max(0.0);
        let capsule = Capsule::new_y(half_height, radius);
        let pose = Pose::from_translation(Vector::new(x, (AGENT_TOP + AGENT_BOTTOM) * 0.5, z));
        let pred = |_: ColliderHandle, c: &Collider| c.user_data & CLASS_BLOCKS_AGENT != 0;
        let qp = self.pipeline(QueryFilter::new().predicate(&pred));
        let blocked = qp.intersect_shape(pose, &capsule).next().is_some();
        !blocked
    }

    /// Computes the navigation grid of the agent positions (cell (gx, gz) is at
    /// (gx * 0.25, gz * 0.25)).
    pub fn nav_grid(&self, world: &World) -> NavGrid {
        let nx = (world.room.width / GRID).floor() as i32 + 1;
        let nz = (world.room.depth / GRID).floor() as i32 + 1;
        let mut free = vec![false; (nx * nz) as usize];
        for gz in 0..nz {
            for gx in 0..nx {
                free[(gz * nx + gx) as usize] =
                    self.agent_fits(world, gx as f32 * GRID, gz as f32 * GRID);
            }
        }
        NavGrid { nx, nz, free }
    }

    /// Whether a box collides with any mirrored object except the floor, those in
    /// `ignore` and anything resting (transitively) inside them, or leaves the room
    /// (crosses the room rectangle's walls or sinks below the floor; checked
    /// analytically, so this holds without `Wall` objects). Overlaps no deeper than
    /// [`TOUCH_TOLERANCE`] on some axis (touching faces) do not count.
    pub fn box_collides(&self, world: &World, b: &Aabb, ignore: &[ObjectId]) -> bool {
        let t = TOUCH_TOLERANCE;
        let r = &world.room;
        if b.min.x < -t
            || b.min.z < -t
            || b.min.y < -t
            || b.max.x > r.width + t
            || b.max.z > r.depth + t
        {
            return true;
        }
        let pred = |_: ColliderHandle, c: &Collider| {
            c.user_data & CLASS_FLOOR == 0 && !ignored(world, id_of(c.user_data), ignore)
        };
        self.box_query(b, &pred).is_some()
    }

    /// Appends to `out`, in id order, every mirrored object except the floor and
    /// `ignore` (and their contents) whose box overlaps `b` deeper than
    /// [`TOUCH_TOLERANCE`]. `out` is cleared first.
    pub fn overlapping(
        &self,
        world: &World,
        b: &Aabb,
        ignore: &[ObjectId],
        out: &mut Vec<ObjectId>,
    ) {
        out.clear();
        let pred = |_: ColliderHandle, c: &Collider| {
            c.user_data & CLASS_FLOOR == 0 && !ignored(world, id_of(c.user_data), ignore)
        };
        let Some((pose, shape)) = shrunk(b) else {
            return;
        };
        let qp = self.pipeline(QueryFilter::new().predicate(&pred));
        out.extend(
            qp.intersect_shape(pose, &shape)
                .map(|(_, c)| id_of(c.user_data)),
        );
        out.sort_unstable();
    }

    /// The first collider (any, by the filter `pred`) that overlaps `b` deeper than
    /// the touch tolerance.
    pub(super) fn box_query(
        &self,
        b: &Aabb,
        pred: &dyn Fn(ColliderHandle, &Collider) -> bool,
    ) -> Option<ObjectId> {
        let (pose, shape) = shrunk(b)?;
        let filter = QueryFilter {
            predicate: Some(pred),
            ..QueryFilter::new()
        };
        let qp = self.pipeline(filter);
        let hit = qp.intersect_shape(pose, &shape).next();
        hit.map(|(_, c)| id_of(c.user_data))
    }

    /// The first object a ray hits within `max_distance` (`dir` need not be unit; the
    /// distance is along the normalised direction). A ray starting inside a box hits
    /// it at distance 0. Ties (within 10 µm) go to the lowest object id.
    pub fn cast_ray(&self, origin: Vec3, dir: Vec3, max_distance: f32) -> Option<RayHit> {
        self.cast_ray_filtered(origin, dir, max_distance, &|_| true)
    }

    /// Like [`Physics::cast_ray`], skipping the objects in `ignore`, anything inside
    /// them, and (with `skip_floor`) the floor.
    pub fn cast_ray_ignoring(
        &self,
        world: &World,
        origin: Vec3,
        dir: Vec3,
        max_distance: f32,
        ignore: &[ObjectId],
        skip_floor: bool,
    ) -> Option<RayHit> {
        self.cast_ray_filtered(origin, dir, max_distance, &|c: &Collider| {
            let floor = skip_floor && c.user_data & CLASS_FLOOR != 0;
            !floor && !ignored(world, id_of(c.user_data), ignore)
        })
    }

    /// Whether the segment from `a` to `b` is unobstructed: no mirrored object other
    /// than those in `ignore`, their contents and their containers (the receptacles
    /// they are transitively in) is hit strictly before `b` (within 1 mm). Use it with
    /// `ignore = [target]` to test whether a target is visible from the eye; whether
    /// the target is shut inside a closed container is [`World::is_hidden`]'s job.
    pub fn line_of_sight(&self, world: &World, a: Vec3, b: Vec3, ignore: &[ObjectId]) -> bool {
        let d = b - a;
        let len = d.length();
        if len <= TOUCH_TOLERANCE {
            return true;
        }
        let filter = |c: &Collider| {
            let id = id_of(c.user_data);
            !ignored(world, id, ignore) && !ignore.iter().any(|i| world.is_inside(*i, id))
        };
        self.cast_ray_filtered(a, d, len - TOUCH_TOLERANCE, &filter)
            .is_none()
    }

    /// The nearest hit among colliders accepted by `keep`, ties to the lowest id.
    fn cast_ray_filtered(
        &self,
        origin: Vec3,
        dir: Vec3,
        max_distance: f32,
        keep: &dyn Fn(&Collider) -> bool,
    ) -> Option<RayHit> {
        let d = dir.normalized();
        if d.length() == 0.0 || max_distance.is_nan() || max_distance < 0.0 {
            return None;
        }
        let ray = Ray::new(to_r(origin), to_r(d));
        let pred = |_: ColliderHandle, c: &Collider| keep(c);
        let qp = self.pipeline(QueryFilter::new().predicate(&pred));
        let (h, toi) = qp.cast_ray(&ray, max_distance, true)?;
        let mut best = (toi, id_of(self.colliders.get(h)?.user_data));
        // Deterministic tie-break independent of the tree layout.
        let window = (toi + RAY_TIE).min(max_distance);
        for (_, c, hit) in qp.intersect_ray(ray, window, true) {
            let id = id_of(c.user_data);
            if hit.time_of_impact <= toi + RAY_TIE && id < best.1 {
                best = (hit.time_of_impact, id);
            }
        }
        Some(RayHit {
            object: best.1,
            distance: best.0,
            point: from_r(ray.origin + ray.dir * best.0),
        })
    }
}

/// The query shape of a box shrunk by the touch tolerance on every side (so that
/// touching faces do not intersect; an axis thinner than twice the tolerance keeps a
/// sliver at its centre), or `None` for a box with a non-finite coordinate.
fn shrunk(b: &Aabb) -> Option<(Pose, Cuboid)> {
    let c = b.center();
    if !(c.x.is_finite() && c.y.is_finite() && c.z.is_finite()) {
        return None;
    }
    let hb = b.half();
    let t = TOUCH_TOLERANCE;
    let h = half_extents(&Aabb::from_center(
        c,
        Vec3::new(hb.x - t, hb.y - t, hb.z - t),
    ));
    Some((Pose::from_translation(to_r(c)), Cuboid::new(h)))
}
