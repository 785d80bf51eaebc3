//! SelectOid: the nearest navigable pose from which an object is visible.
//!
//! Poses are searched in breadth-first order over the free cells of
//! [`Sim::nav`] from the agent's cell (neighbours +x, -x, +z, -z), in three
//! tiers: the object's centre within [`REACH`] of the body centre, then its nearest
//! box point within reach, then its centre within [`FAR`]. At each cell the
//! headings and pitches whose view contains the centre are tried, best aligned
//! first, and a pose is accepted when the object has pixels in the
//! [`TARGET_RES`] instance frame rendered from it (only the pixels of its
//! projected box are rendered: `render_region` is bit-exact with `render`).
//! An object hidden in a closed container is located through that container;
//! one that no pose sees (occluded) through its receptacles, innermost first.
//!
//! Invariants: the episode is never changed (poses are set on a clone);
//! results depend only on the world and the grid.

use super::{map_pixel, Located, OracleError, Pose};
use crate::geom::Vec3;
use crate::render::{render, render_region, Camera, FOV_DEG};
use crate::sim::{Sim, TARGET_RES};
use crate::world::{body_at, ObjectId, World, REACH};
use std::collections::VecDeque;

/// Most hotspots returned.
pub const MAX_HOTSPOTS: usize = 16;
/// Farthest eye-to-centre distance of the last tier (metres).
const FAR: f32 = 8.0;
/// Most candidate poses rendered per call.
const MAX_RENDERS: usize = 600;
const PITCHES: [i16; 4] = [-30, 0, 30, 60];
const HEADINGS: [u16; 4] = [0, 90, 180, 270];

/// SelectOid at the default map scale ([`super::MAP_PX_PER_METRE`]).
pub fn select_oid(sim: &Sim, id: ObjectId) -> Result<Located, OracleError> {
    select_oid_at(sim, id, super::MAP_PX_PER_METRE)
}

/// SelectOid with map pixels for `px_per_metre`.
pub fn select_oid_at(sim: &Sim, id: ObjectId, px_per_metre: f32) -> Result<Located, OracleError> {
    let w = sim.world();
    let o = w
        .objects
        .get(id.index())
        .ok_or(OracleError::UnknownObject(id.0))?;
    if !o.alive {
        return Err(OracleError::DeadObject(id.0));
    }
    let mut target = id;
    let mut guard = 0;
    while w.is_hidden(target) && guard <= w.objects.len() {
        match w.obj(target).parent {
            Some(p) => target = p,
            None => break,
        }
        guard += 1;
    }
    let a = w.agent;
    let (pose, path_cells) = if a
        .held
        .is_some_and(|h| h == target || w.is_inside(target, h))
    {
        let p = Pose {
            gx: a.gx,
            gz: a.gz,
            heading: a.heading,
            pitch: a.pitch,
        };
        (p, 0)
    } else {
        // No pose sees it (occluded inside a shelf, say): its receptacles, innermost first.
        let first = target;
        let mut cur = Some(target);
        loop {
            let Some(t) = cur else {
                return Err(OracleError::NoReachablePose(
                    first.0,
                    w.obj(first).kind.name(),
                ));
            };
            if let Some(found) = find_pose(sim, t) {
                target = t;
                break found;
            }
            cur = w.obj(t).parent.filter(|p| w.obj(*p).alive);
        }
    };
    let c = w.obj(target).aabb().center();
    Ok(Located {
        requested: id,
        located: target,
        object_type: w.obj(target).kind,
        pose,
        path_cells,
        world_xz: [c.x, c.z],
        map_px: map_pixel(w, c.x, c.z, px_per_metre),
        px_per_metre: px_per_metre.max(1.0),
        hotspots: hotspots(sim, target),
    })
}

/// Free cells reachable from the agent's cell with their grid distance, in BFS order.
fn reachable(sim: &Sim) -> Vec<(i32, i32, u32)> {
    let nav = sim.nav();
    let a = &sim.world().agent;
    let idx = |x: i32, z: i32| (z * nav.nx + x) as usize;
    let mut seen = vec![false; (nav.nx.max(0) * nav.nz.max(0)) as usize];
    let mut out = Vec::new();
    let mut q = VecDeque::new();
    if a.gx >= 0 && a.gz >= 0 && a.gx < nav.nx && a.gz < nav.nz {
        seen[idx(a.gx, a.gz)] = true;
        q.push_back((a.gx, a.gz, 0u32));
    }
    while let Some((x, z, d)) = q.pop_front() {
        if nav.is_free(x, z) || d == 0 {
            out.push((x, z, d));
        }
        for (dx, dz) in [(1, 0), (-1, 0), (0, 1), (0, -1)] {
            let (nx, nz) = (x + dx, z + dz);
            if nav.is_free(nx, nz) && !seen[idx(nx, nz)] {
                seen[idx(nx, nz)] = true;
                q.push_back((nx, nz, d + 1));
            }
        }
    }
    out
}

fn camera_at(p: Pose) -> Camera {
    let g = crate::world::GRID;
    Camera {
        eye: Vec3::new(
            p.gx as f32 * g,
            crate::world::CAMERA_HEIGHT,
            p.gz as f32 * g,
        ),
        yaw_deg: p.heading as f32,
        pitch_deg: p.pitch as f32,
        fov_deg: FOV_DEG,
        width: TARGET_RES,
        height: TARGET_RES,
    }
}

/// Camera-space (x/z, y/z, z) of a world point, z along the view axis.
fn project(cam: &Camera, p: Vec3) -> (f32, f32, f32) {
    let (fwd, right, up) = cam.basis();
    let d = p - cam.eye;
    let z = d.dot(fwd);
    (d.dot(right) / z, d.dot(up) / z, z)
}

/// Poses at cell (x, z) whose view contains `c`, best aligned first.
fn facing(x: i32, z: i32, c: Vec3) -> Vec<Pose> {
    let t = (FOV_DEG.to_radians() * 0.5).tan();
    let mut v: Vec<(f32, Pose)> = Vec::new();
    for heading in HEADINGS {
        for pitch in PITCHES {
            let p = Pose {
                gx: x,
                gz: z,
                heading,
                pitch,
            };
            let (u, w, d) = project(&camera_at(p), c);
            if d > 0.05 && u.abs() < t * 0.95 && w.abs() < t * 0.95 {
                v.push((u * u + w * w, p));
            }
        }
    }
    v.sort_by(|a, b| a.0.total_cmp(&b.0));
    v.into_iter().take(2).map(|x| x.1).collect()
}

/// The nearest pose (by tier, then BFS order) from which `target` has pixels.
fn find_pose(sim: &Sim, target: ObjectId) -> Option<(Pose, u32)> {
    let w = sim.world();
    let b = w.obj(target).aabb();
    let c = b.center();
    let cells = reachable(sim);
    let mut scratch = w.clone();
    let mut renders = 0;
    let mut tried = vec![false; cells.len()];
    for tier in 0..3 {
        for (k, &(x, z, d)) in cells.iter().enumerate() {
            if tried[k] {
                continue;
            }
            let body = body_at(x, z);
            let near = body.max(b.min).min(b.max);
            let ok = match tier {
                0 => (c - body).length() <= REACH,
                1 => (near - body).length() <= REACH,
                _ => (c - body).length() <= FAR,
            };
            if !ok {
                continue;
            }
            tried[k] = true;
            for p in facing(x, z, c) {
                if renders >= MAX_RENDERS {
                    return None;
                }
                renders += 1;
                if sees(&mut scratch, p, target) {
                    return Some((p, d));
                }
            }
        }
    }
    None
}

/// Whether `target` has pixels in the instance frame from pose `p` (set on `w`).
fn sees(w: &mut World, p: Pose, target: ObjectId) -> bool {
    let old = w.agent.carry_point();
    w.agent.gx = p.gx;
    w.agent.gz = p.gz;
    w.agent.heading = p.heading;
    w.agent.pitch = p.pitch;
    if let Some(h) = w.agent.held {
        let delta = w.agent.carry_point() - old;
        w.translate(h, delta);
    }
    let cam = camera_at(p);
    let b = w.obj(target).aabb();
    let n = TARGET_RES as f32;
    let t = (FOV_DEG.to_radians() * 0.5).tan();
    let (mut x0, mut y0, mut x1, mut y1) = (f32::MAX, f32::MAX, f32::MIN, f32::MIN);
    let mut behind = false;
    for i in 0..8 {
        let q = Vec3::new(
            if i & 1 == 0 { b.min.x } else { b.max.x },
            if i & 2 == 0 { b.min.y } else { b.max.y },
            if i & 4 == 0 { b.min.z } else { b.max.z },
        );
        let (u, v, d) = project(&cam, q);
        behind |= d <= 0.05;
        let (px, py) = ((u / t + 1.0) * 0.5 * n, (1.0 - v / t) * 0.5 * n);
        (x0, y0, x1, y1) = (x0.min(px), y0.min(py), x1.max(px), y1.max(py));
    }
    let inst = target.instance();
    let f = if behind {
        render(w, &cam)
    } else {
        let clip = |v: f32| (v.max(0.0) as usize).min(TARGET_RES);
        let (x0, y0) = (clip(x0 - 1.0), clip(y0 - 1.0));
        let (x1, y1) = (clip(x1 + 2.0), clip(y1 + 2.0));
        if x0 >= x1 || y0 >= y1 {
            return false;
        }
        render_region(w, &cam, x0, y0, x1, y1)
    };
    f.instance.contains(&inst)
}

/// Up to [`MAX_HOTSPOTS`] relative points spread over `id`'s pixels in the current view.
fn hotspots(sim: &Sim, id: ObjectId) -> Vec<[f32; 2]> {
    let f = render(sim.world(), &sim.camera(TARGET_RES, TARGET_RES));
    let mask: Vec<usize> = (0..f.instance.len())
        .filter(|k| f.instance[*k] == id.instance())
        .collect();
    let n = mask.len().min(MAX_HOTSPOTS);
    (0..n)
        .map(|i| {
            let k = mask[(2 * i + 1) * mask.len() / (2 * n)];
            let (x, y) = (k % f.width, k / f.width);
            [
                (x as f32 + 0.5) / f.width as f32,
                (y as f32 + 0.5) / f.height as f32,
            ]
        })
        .collect()
}
