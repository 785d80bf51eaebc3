//! What the expert sees: the target's visible, reachable pixels at a pose, and
//! the image point it clicks.
//!
//! Views are rendered at `sim::TARGET_RES` (the resolution at which `Sim`
//! resolves points), so a pixel chosen here is the pixel `Sim::resolve` reads.
//! A pixel is *usable* when it shows the target and its world hit point lies
//! within [`REACH_MARGIN`] of the agent's body centre (where reach is measured). A hypothetical pose is rendered from a
//! copy of the world with the agent (and the held object) moved there; the real
//! world is never edited.

use crate::catalog::{Affordances, Surface};
use crate::geom::Aabb;
use crate::geom::Pose;
use crate::geom::Vec3;
use crate::render::{box_rect, mesh_bounds, with_region_within, Camera, Rays};
use crate::sim::{Sim, TARGET_RES};
use crate::world::{body_at, Agent, ObjectId, World, REACH};

/// Hit points must be this close to the body centre (metres): the reach less a margin.
pub const REACH_MARGIN: f32 = REACH - 0.01;
/// Candidate pitches, in degrees (positive looks down).
pub const PITCHES: [i16; 4] = [-30, 0, 30, 60];

/// A usable pixel: its column and row in the `TARGET_RES` frame and its hit point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pixel {
    /// Column.
    pub x: usize,
    /// Row.
    pub y: usize,
    /// World point under it.
    pub hit: Vec3,
}

impl Pixel {
    /// The relative image point of the pixel's centre.
    pub fn point(&self) -> [f32; 2] {
        let r = TARGET_RES as f32;
        [(self.x as f32 + 0.5) / r, (self.y as f32 + 0.5) / r]
    }
}

/// The usable pixels of `target` seen by `agent` in `world`, in row-major order.
/// Only the rectangle the target can cover is rendered (its pixels there are its
/// pixels in the full frame, bit for bit).
pub fn usable_pixels(world: &World, agent: &Agent, target: ObjectId) -> Vec<Pixel> {
    let mut out = Vec::new();
    scan_usable(world, agent, target, |p| {
        out.push(p);
        false
    });
    out
}

/// Whether `target` shows at least `n` usable pixels: `usable_pixels(..).len() >= n`,
/// stopping at the `n`-th.
pub fn shows_usable(world: &World, agent: &Agent, target: ObjectId, n: usize) -> bool {
    let mut found = 0;
    n == 0
        || scan_usable(world, agent, target, |_| {
            found += 1;
            found >= n
        })
}

/// [`shows_usable`] with the agent at `pose` and pitch `pitch` ([`world_at`]):
/// the world is copied only when the agent carries something (the renderer
/// never reads where the agent stands, only the camera does).
pub fn shows_usable_at(sim: &Sim, pose: Pose, pitch: i16, target: ObjectId, n: usize) -> bool {
    let world = sim.world();
    if world.agent.held.is_some() {
        let w = world_at(sim, pose, pitch);
        return shows_usable(&w, &w.agent, target, n);
    }
    let mut a = world.agent.moved_to(pose);
    a.pitch = pitch;
    shows_usable(world, &a, target, n)
}

/// Calls `f` on the usable pixels of `target` in row-major order until it
/// returns true; returns whether it did.
fn scan_usable(
    world: &World,
    agent: &Agent,
    target: ObjectId,
    mut f: impl FnMut(Pixel) -> bool,
) -> bool {
    let cam = Camera::egocentric(agent, TARGET_RES, TARGET_RES);
    let body = agent.body();
    // Only the part of the target's box within reach can hold usable pixels
    // (padded well beyond rounding): render just where that part projects.
    let pad = REACH_MARGIN + 0.05;
    let reach = Aabb::from_center(body, Vec3::new(pad, pad, pad));
    let Some(near) = world
        .objects
        .get(target.index())
        .and_then(|o| mesh_bounds(o).intersection(&reach))
    else {
        return false;
    };
    let (x0, y0, x1, y1) = box_rect(&cam, &near);
    // A hit lies at least its planar depth from the eye, so a pixel deeper than
    // this is out of reach whatever its direction (the slack covers rounding);
    // what lies wholly beyond it cannot change the nearer pixels.
    let deepest = REACH_MARGIN + body.distance(cam.eye) + 0.01;
    let want = target.instance();
    let r = TARGET_RES as f32;
    let rays = cam.rays();
    with_region_within(world, &cam, (x0, y0, x1, y1), deepest, |frame| {
        // The target's pixels within the depth, their hits computed four at a time.
        let mut queued = [(0usize, 0usize, 0f32); 4];
        let mut n = 0;
        for (i, (v, depth)) in frame.instance.iter().zip(&frame.depth).enumerate() {
            if *v != want || *depth > deepest {
                continue;
            }
            queued[n] = (x0 + i % frame.width, y0 + i / frame.width, *depth);
            n += 1;
            if n == 4 {
                n = 0;
                let at = |k: usize| (queued[k].0 as f32 + 0.5) / r;
                let up = |k: usize| (queued[k].1 as f32 + 0.5) / r;
                let hits = hits4(
                    &rays,
                    [at(0), at(1), at(2), at(3)],
                    [up(0), up(1), up(2), up(3)],
                    [queued[0].2, queued[1].2, queued[2].2, queued[3].2],
                    body,
                );
                for (&(x, y, _), (hit, near)) in queued.iter().zip(hits) {
                    if near && f(Pixel { x, y, hit }) {
                        return true;
                    }
                }
            }
        }
        for &(x, y, depth) in &queued[..n] {
            let (hit, near) = hit_of(
                &rays,
                (x as f32 + 0.5) / r,
                (y as f32 + 0.5) / r,
                depth,
                body,
            );
            if near && f(Pixel { x, y, hit }) {
                return true;
            }
        }
        false
    })
}

/// The world point under relative image point (`x`, `y`) at planar depth `depth`,
/// and whether it lies within [`REACH_MARGIN`] of `body`.
#[inline]
fn hit_of(rays: &Rays, x: f32, y: f32, depth: f32, body: Vec3) -> (Vec3, bool) {
    let (o, dir) = rays.ray(x, y);
    let hit = o + dir * (depth / dir.dot(rays.fwd));
    (hit, body.distance(hit) <= REACH_MARGIN)
}

/// [`hit_of`] for four points at once: with SSE2 on x86-64 (every x86-64 has
/// it), the same IEEE operations in the same order, so the same bits.
#[inline]
fn hits4(rays: &Rays, x: [f32; 4], y: [f32; 4], depth: [f32; 4], body: Vec3) -> [(Vec3, bool); 4] {
    #[cfg(target_arch = "x86_64")]
    {
        use std::arch::x86_64::*;
        // SAFETY: SSE2 is part of the x86-64 baseline; the loads and stores are of
        // local four-lane arrays.
        unsafe {
            let s = _mm_set1_ps;
            let (one, two) = (s(1.0), s(2.0));
            let (vx, vy) = (_mm_loadu_ps(x.as_ptr()), _mm_loadu_ps(y.as_ptr()));
            // Rays::ray: sx = (2x - 1) t aspect, sy = (1 - 2y) t, v = fwd + right sx + up sy.
            let sx = _mm_mul_ps(
                _mm_mul_ps(_mm_sub_ps(_mm_mul_ps(two, vx), one), s(rays.t)),
                s(rays.aspect),
            );
            let sy = _mm_mul_ps(_mm_sub_ps(one, _mm_mul_ps(two, vy)), s(rays.t));
            let (f, r, u) = (rays.fwd, rays.right, rays.up);
            let axis = |fc: f32, rc: f32, uc: f32| {
                _mm_add_ps(
                    _mm_add_ps(s(fc), _mm_mul_ps(s(rc), sx)),
                    _mm_mul_ps(s(uc), sy),
                )
            };
            let (dx, dy, dz) = (
                axis(f.x, r.x, u.x),
                axis(f.y, r.y, u.y),
                axis(f.z, r.z, u.z),
            );
            let dot = |a: [__m128; 3], b: [__m128; 3]| {
                _mm_add_ps(
                    _mm_add_ps(_mm_mul_ps(a[0], b[0]), _mm_mul_ps(a[1], b[1])),
                    _mm_mul_ps(a[2], b[2]),
                )
            };
            // normalized(): v * (1 / |v|) where |v| > 0, else v.
            let len = _mm_sqrt_ps(dot([dx, dy, dz], [dx, dy, dz]));
            let pos = _mm_cmpgt_ps(len, _mm_setzero_ps());
            let inv = _mm_div_ps(one, len);
            let pick =
                |v: __m128| _mm_or_ps(_mm_and_ps(pos, _mm_mul_ps(v, inv)), _mm_andnot_ps(pos, v));
            let (nx, ny, nz) = (pick(dx), pick(dy), pick(dz));
            let k = _mm_div_ps(
                _mm_loadu_ps(depth.as_ptr()),
                dot([nx, ny, nz], [s(f.x), s(f.y), s(f.z)]),
            );
            let e = rays.eye;
            let hx = _mm_add_ps(s(e.x), _mm_mul_ps(nx, k));
            let hy = _mm_add_ps(s(e.y), _mm_mul_ps(ny, k));
            let hz = _mm_add_ps(s(e.z), _mm_mul_ps(nz, k));
            let (bx, by, bz) = (
                _mm_sub_ps(s(body.x), hx),
                _mm_sub_ps(s(body.y), hy),
                _mm_sub_ps(s(body.z), hz),
            );
            let dist = _mm_sqrt_ps(dot([bx, by, bz], [bx, by, bz]));
            let near = _mm_movemask_ps(_mm_cmple_ps(dist, s(REACH_MARGIN)));
            let (mut ox, mut oy, mut oz) = ([0f32; 4], [0f32; 4], [0f32; 4]);
            _mm_storeu_ps(ox.as_mut_ptr(), hx);
            _mm_storeu_ps(oy.as_mut_ptr(), hy);
            _mm_storeu_ps(oz.as_mut_ptr(), hz);
            std::array::from_fn(|i| (Vec3::new(ox[i], oy[i], oz[i]), near >> i & 1 == 1))
        }
    }
    #[cfg(not(target_arch = "x86_64"))]
    std::array::from_fn(|i| hit_of(rays, x[i], y[i], depth[i], body))
}

/// The world as it would be with the agent at `pose` and pitch `pitch`: the
/// agent moved and the held object carried along (translated to the new carry point).
pub fn world_at(sim: &Sim, pose: Pose, pitch: i16) -> World {
    let mut w = sim.world().clone();
    let mut a = w.agent.moved_to(pose);
    a.pitch = pitch;
    if let (Some(h), Some(b)) = (a.held, sim.held_box(&a)) {
        let to = Vec3::new(b.center().x, b.min.y, b.center().z);
        let delta = to - w.obj(h).pos;
        w.translate(h, delta);
    }
    w.agent = a;
    w
}

/// A necessary condition for `target` to be usable from `pose`: the nearest point
/// of its box is within reach of the body centre, and part of its footprint lies
/// within the horizontal field of view (sampled on a 7 x 7 grid, with some slack).
pub fn prefilter(world: &World, pose: Pose, target: ObjectId) -> bool {
    let b = world.obj(target).aabb();
    let eye = body_at(pose.gx, pose.gz);
    let near = eye.max(b.min).min(b.max);
    if near.distance(eye) > REACH_MARGIN {
        return false;
    }
    let (fx, fz) = crate::geom::heading_dir(pose.heading);
    // Sample the footprint: a point in front within the 45-degree half-angle (plus slack).
    const N: usize = 6;
    for i in 0..=N {
        for j in 0..=N {
            let px = b.min.x + (b.max.x - b.min.x) * i as f32 / N as f32;
            let pz = b.min.z + (b.max.z - b.min.z) * j as f32 / N as f32;
            let (dx, dz) = (px - eye.x, pz - eye.z);
            let len = (dx * dx + dz * dz).sqrt();
            if len < 0.05 || (dx * fx as f32 + dz * fz as f32) / len > 0.65 {
                return true;
            }
        }
    }
    false
}

/// Orders usable pixels by preference for clicking: for Place into an interior or
/// basin, pixels whose hit point is inside the support box come first; within a
/// group, nearest the group's centroid first (for Place on a pickupable surface,
/// farthest from its middle first). Returns at most `n` pixels, spread out.
pub fn click_order(
    world: &World,
    target: ObjectId,
    place: bool,
    px: &[Pixel],
    n: usize,
) -> Vec<Pixel> {
    let o = world.obj(target);
    let interior = place && matches!(o.kind.info().surface, Surface::Inside | Surface::Basin);
    let sb = o.support_box();
    let grown = crate::geom::Aabb {
        min: sb.min - Vec3::new(0.02, 0.02, 0.02),
        max: sb.max + Vec3::new(0.02, 0.02, 0.02),
    };
    let inside: Vec<Pixel> = if interior {
        px.iter()
            .copied()
            .filter(|p| grown.contains(p.hit))
            .collect()
    } else {
        Vec::new()
    };
    let group: &[Pixel] = if inside.is_empty() { px } else { &inside };
    if group.is_empty() {
        return Vec::new();
    }
    let cx = group.iter().map(|p| p.x as f32).sum::<f32>() / group.len() as f32;
    let cy = group.iter().map(|p| p.y as f32).sum::<f32>() / group.len() as f32;
    // Small movable receptacles (a plate, a tray) are filled from a corner: the
    // placed object lands nearest the clicked point, so clicking farthest from
    // the middle packs objects along the rim and leaves room for the next ones.
    let pack =
        place && o.kind.has(Affordances::PICKUPABLE) && o.kind.info().surface == Surface::Top;
    let mid = sb.center();
    let d2 = |p: &Pixel| {
        if pack {
            -((p.hit.x - mid.x).abs() + (p.hit.z - mid.z).abs())
        } else {
            (p.x as f32 - cx).powi(2) + (p.y as f32 - cy).powi(2)
        }
    };
    // Both orders below are total (ties end on the pixel's row and column, unique
    // per pixel), so the first choice is the minimum and each spread pick the
    // maximum whatever order `group` is in: no sort needed.
    let first = group
        .iter()
        .copied()
        .min_by(|a, b| d2(a).total_cmp(&d2(b)).then((a.y, a.x).cmp(&(b.y, b.x))));
    let Some(first) = first else {
        return Vec::new();
    };
    // Farthest-point spreading for the retries after the first choice: each pick
    // is the pixel farthest from those picked (ties to the lower row, then
    // column), with every pixel's squared distance to its nearest pick kept.
    let sq = |a: &Pixel, b: &Pixel| a.x.abs_diff(b.x).pow(2) + a.y.abs_diff(b.y).pow(2);
    let mut out = vec![first];
    let mut near: Vec<usize> = group.iter().map(|p| sq(&first, p)).collect();
    while out.len() < n.min(group.len()) {
        let mut far: Option<usize> = None;
        for (i, (p, &d)) in group.iter().zip(&near).enumerate() {
            let better = match far {
                None => true,
                Some(f) => {
                    let q = &group[f];
                    d > near[f] || d == near[f] && (p.y, p.x) < (q.y, q.x)
                }
            };
            if better {
                far = Some(i);
            }
        }
        match far {
            Some(f) if near[f] > 0 => {
                let pick = group[f];
                for (d, p) in near.iter_mut().zip(group) {
                    *d = (*d).min(sq(&pick, p));
                }
                out.push(pick);
            }
            _ => break,
        }
    }
    out
}
