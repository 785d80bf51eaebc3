//! Free placement spots on a receptacle's support box.
//!
//! The candidates are a fixed grid (5 cm pitch, symmetric about the middle of the
//! allowed range, plus both range ends) preceded by the point nearest to `near`;
//! the first free candidate with the smallest horizontal distance to `near` wins,
//! so the result is deterministic and independent of the query tree's layout.

use super::{id_of, Physics, CLASS_FIXED, CLASS_FLOOR, TOUCH_TOLERANCE};
use crate::geom::{Aabb, Vec3};
use crate::world::{ObjectId, World};
use rapier3d::geometry::{Collider, ColliderHandle, Cuboid};
use rapier3d::math::Pose;
use rapier3d::pipeline::QueryFilter;

/// Grid pitch of placement candidates (metres).
pub const PLACE_STEP: f32 = 0.05;
/// A receptacle embedded in a fixed piece of furniture (a drawer in a counter, a
/// basin in a sink) ignores that furniture's solid box if the box holds the
/// receptacle's box up to this margin (metres).
const EMBED_MARGIN: f32 = 0.01;

/// Candidate centres along one axis: `first`, then `lo ..= hi` on a grid.
fn axis_candidates(lo: f32, hi: f32, first: f32) -> impl Iterator<Item = f32> {
    let mid = (lo + hi) * 0.5;
    let k = ((hi - lo) * 0.5 / PLACE_STEP + 1e-4).floor() as i32;
    std::iter::once(first.clamp(lo, hi))
        .chain((-k - 1..=k + 1).map(move |i| (mid + i as f32 * PLACE_STEP).clamp(lo, hi)))
}

impl Physics {
    /// A free spot for `held` on or in `receptacle`, nearest to `near` (a point on the
    /// receptacle), as the bottom-centre position of the placed object; `None` if no
    /// spot is free or the object does not fit the support box at all.
    ///
    /// The held object's footprint (its current `size.x` by `size.z`) must lie within
    /// the receptacle's `support_box()` and its height must fit under the box top.
    /// The spot must not overlap (deeper than the touch tolerance) any mirrored object
    /// except: the floor, the receptacle itself (its collider is a solid box; the
    /// support box is the allowed region), the furniture it is part of (its
    /// ancestors, and fixed furniture whose box holds it), `held` and its contents.
    pub fn free_spot(
        &self,
        world: &World,
        receptacle: ObjectId,
        held: ObjectId,
        near: Vec3,
    ) -> Option<Vec3> {
        let rec = world.obj(receptacle);
        let sb = rec.support_box();
        let hs = world.obj(held).size;
        if hs.y > sb.max.y - sb.min.y + TOUCH_TOLERANCE {
            return None;
        }
        let (xlo, xhi) = (sb.min.x + hs.x * 0.5, sb.max.x - hs.x * 0.5);
        let (zlo, zhi) = (sb.min.z + hs.z * 0.5, sb.max.z - hs.z * 0.5);
        if xhi < xlo - TOUCH_TOLERANCE || zhi < zlo - TOUCH_TOLERANCE {
            return None;
        }
        // Footprint marginally larger than the box: centre it.
        let (xlo, xhi) = if xhi < xlo {
            ((xlo + xhi) * 0.5, (xlo + xhi) * 0.5)
        } else {
            (xlo, xhi)
        };
        let (zlo, zhi) = if zhi < zlo {
            ((zlo + zhi) * 0.5, (zlo + zhi) * 0.5)
        } else {
            (zlo, zhi)
        };
        let y = sb.min.y;
        let obstacles = self.placement_obstacles(world, receptacle, held, &sb, y + hs.y);
        let mut best: Option<(f32, Vec3)> = None;
        for cz in axis_candidates(zlo, zhi, near.z) {
            for cx in axis_candidates(xlo, xhi, near.x) {
                let c = Vec3::new(cx, y, cz);
                let d = c.distance_xz(near);
                if best.is_some_and(|(bd, _)| d >= bd) {
                    continue;
                }
                let b = Aabb {
                    min: Vec3::new(cx - hs.x * 0.5, y, cz - hs.z * 0.5),
                    max: Vec3::new(cx + hs.x * 0.5, y + hs.y, cz + hs.z * 0.5),
                };
                if !obstacles.iter().any(|o| o.overlaps(&b, TOUCH_TOLERANCE)) {
                    best = Some((d, c));
                }
            }
        }
        best.map(|(_, c)| c)
    }

    /// Boxes of the objects that may block a placement in `sb` up to height `top`.
    fn placement_obstacles(
        &self,
        world: &World,
        receptacle: ObjectId,
        held: ObjectId,
        sb: &Aabb,
        top: f32,
    ) -> Vec<Aabb> {
        let rbox = world.obj(receptacle).aabb();
        let holds_receptacle = |b: &Aabb| {
            b.min.x <= rbox.min.x + EMBED_MARGIN
                && b.min.y <= rbox.min.y + EMBED_MARGIN
                && b.min.z <= rbox.min.z + EMBED_MARGIN
                && b.max.x >= rbox.max.x - EMBED_MARGIN
                && b.max.y >= rbox.max.y - EMBED_MARGIN
                && b.max.z >= rbox.max.z - EMBED_MARGIN
        };
        let pred = |_: ColliderHandle, c: &Collider| {
            let id = id_of(c.user_data);
            if c.user_data & CLASS_FLOOR != 0
                || id == receptacle
                || id == held
                || world.is_inside(id, held)
                || world.is_inside(receptacle, id)
            {
                return false;
            }
            !(c.user_data & CLASS_FIXED != 0
                && self.mirrored_box(id).is_some_and(|b| holds_receptacle(&b)))
        };
        let region = Aabb {
            min: sb.min,
            max: Vec3::new(
                sb.max.x,
                top.max(sb.min.y + 2.0 * TOUCH_TOLERANCE),
                sb.max.z,
            ),
        };
        let mut out = Vec::new();
        let h = region.half();
        let shape = Cuboid::new(super::to_r(Vec3::new(
            h.x.max(1e-5),
            h.y.max(1e-5),
            h.z.max(1e-5),
        )));
        let qp = self.pipeline(QueryFilter::new().predicate(&pred));
        for (_, c) in
            qp.intersect_shape(Pose::from_translation(super::to_r(region.center())), &shape)
        {
            if let Some(b) = self.mirrored_box(id_of(c.user_data)) {
                out.push(b);
            }
        }
        out
    }
}
