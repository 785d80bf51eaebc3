//! Choosing the object to act on in the current frame and the image point to click:
//! pixels of the subgoal's classes are grouped by instance; the click is an interior
//! pixel of the instance near its pixel centroid, preferring points within reach.
//! The distance of a click is from the agent's body centre to the point, computed
//! from the pixel's planar depth and the camera pitch (what the simulator's reach
//! check measures).

use crate::perception::Percept;
use crate::semantic_map::{Pose, SemanticMap, CELL, EYE_HEIGHT, FOV_DEG, STEP_CELLS};
use crate::Observation;
use hearth_env::catalog::ObjectType as T;
use hearth_env::subgoal::Verb;
use std::collections::BTreeSet;

/// Pixels nearer than this belong to the held object.
const HELD_DEPTH: f32 = 0.45;
/// Pixel sampling stride when looking for targets.
const STRIDE: usize = 2;

/// The object classes that satisfy a subgoal class for a verb: only the basin for
/// placing into or pouring into a sink or bathtub, any knife for a knife.
pub fn target_classes(verb: Verb, class: T) -> Vec<T> {
    match class {
        // Objects go into the basin (only there do they get washed or filled).
        T::Sink | T::SinkBasin if matches!(verb, Verb::Place | Verb::Pour) => vec![T::SinkBasin],
        T::Bathtub | T::BathtubBasin if matches!(verb, Verb::Place | Verb::Pour) => {
            vec![T::BathtubBasin]
        }
        T::Sink | T::SinkBasin => vec![T::SinkBasin, T::Sink],
        T::Bathtub | T::BathtubBasin => vec![T::BathtubBasin, T::Bathtub],
        T::Knife | T::ButterKnife if verb == Verb::Pickup => vec![class, other_knife(class)],
        c => vec![c],
    }
}

fn other_knife(c: T) -> T {
    if c == T::Knife {
        T::ButterKnife
    } else {
        T::Knife
    }
}

/// A visible object to act on.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Candidate {
    /// Its instance id (0 if unknown).
    pub instance: u32,
    /// Its class.
    pub class: T,
    /// The relative image point to click.
    pub point: [f32; 2],
    /// Eye-to-point distance of the click (metres).
    pub distance: f32,
    /// Map cell (x, z) of the clicked point.
    pub cell: (i32, i32),
    /// Sampled pixels of the instance.
    pub pixels: u32,
}

struct Acc {
    inst: u32,
    class: T,
    rank: usize,
    n: u32,
    su: f32,
    sv: f32,
}

/// How far (metres) a candidate may be from where the agent was told its object
/// is and still count as that object (the told offsets are rounded to 0.1 m and
/// name the object's centre, the candidate's cell is where its click lands).
pub const NEAR_TOLD: f32 = 0.35;

/// What to look for in a frame.
#[derive(Clone, Copy, Debug)]
pub struct Want<'a> {
    /// Acceptable classes, best first.
    pub classes: &'a [T],
    /// Instances to skip.
    pub exclude: &'a BTreeSet<u32>,
    /// The instance that wins when it is reachable.
    pub prefer: Option<u32>,
    /// Only the preferred instance will do.
    pub only: bool,
    /// Clicks within this distance (metres) are in reach.
    pub reach: f32,
    /// The instance the agent was told is the one (it wins, reachable or not).
    pub favour: Option<u32>,
    /// The map cell the agent was told the object is at: the instance nearest it
    /// wins, instances far from it are not candidates.
    pub near: Option<(i32, i32)>,
}

/// The best visible candidate among `want.classes`, skipping excluded instances; the
/// preferred instance wins when it is reachable.
pub fn pick(
    obs: &Observation<'_>,
    p: &Percept<'_>,
    pose: &Pose,
    map: &SemanticMap,
    want: &Want<'_>,
) -> Option<Candidate> {
    let (classes, exclude, prefer, only) = (want.classes, want.exclude, want.prefer, want.only);
    let reach_m = want.reach;
    let (w, h) = (obs.width, obs.height);
    if w == 0 || h == 0 || p.semantic.len() != w * h {
        return None;
    }
    let mut accs: Vec<Acc> = Vec::new();
    for v in (0..h).step_by(STRIDE) {
        for u in (0..w).step_by(STRIDE) {
            let i = v * w + u;
            let Some(c) = p.semantic[i].checked_sub(1).and_then(T::from_id) else {
                continue;
            };
            let Some(rank) = classes.iter().position(|&k| k == c) else {
                continue;
            };
            if p.depth[i] < HELD_DEPTH {
                continue;
            }
            let inst = if p.instance[i] != 0 {
                p.instance[i]
            } else {
                0x8000_0000 | c.id() as u32
            };
            if exclude.contains(&inst) || (only && prefer.is_some_and(|p| p != inst)) {
                continue;
            }
            match accs.iter_mut().find(|a| a.inst == inst) {
                Some(a) => {
                    a.n += 1;
                    a.su += u as f32;
                    a.sv += v as f32;
                }
                None => accs.push(Acc {
                    inst,
                    class: c,
                    rank,
                    n: 1,
                    su: u as f32,
                    sv: v as f32,
                }),
            }
        }
    }
    let inst_at = |u: usize, v: usize| -> u32 {
        let i = v * w + u;
        if p.instance[i] != 0 {
            p.instance[i]
        } else {
            p.semantic[i]
                .checked_sub(1)
                .map_or(0, |c| 0x8000_0000 | c as u32)
        }
    };
    let t = (FOV_DEG.to_radians() * 0.5).tan();
    let dist_at = |u: usize, v: usize| -> f32 {
        let sx = (2.0 * (u as f32 + 0.5) / w as f32 - 1.0) * t;
        let sy = (1.0 - 2.0 * (v as f32 + 0.5) / h as f32) * t;
        let d = p.depth[v * w + u];
        hearth_env::world::body_distance(d, d * sx, d * sy, pose.pitch)
    };
    let mut best: Option<(f32, Candidate)> = None;
    for a in accs.iter().filter(|a| a.n >= 3) {
        let (cu, cv) = (a.su / a.n as f32, a.sv / a.n as f32);
        let mut click: Option<(f32, usize, usize, f32)> = None;
        for v in (0..h).step_by(STRIDE) {
            for u in (0..w).step_by(STRIDE) {
                if inst_at(u, v) != a.inst || p.depth[v * w + u] < HELD_DEPTH {
                    continue;
                }
                let interior = u >= STRIDE
                    && v >= STRIDE
                    && u + STRIDE < w
                    && v + STRIDE < h
                    && inst_at(u - STRIDE, v) == a.inst
                    && inst_at(u + STRIDE, v) == a.inst
                    && inst_at(u, v - STRIDE) == a.inst
                    && inst_at(u, v + STRIDE) == a.inst;
                let d = dist_at(u, v);
                let off = ((u as f32 - cu).powi(2) + (v as f32 - cv).powi(2)).sqrt() / w as f32;
                let score = off
                    + if interior { 0.0 } else { 0.3 }
                    + if d > reach_m {
                        1.0 + (d - reach_m)
                    } else {
                        0.0
                    };
                if click.is_none_or(|c| score < c.0) {
                    click = Some((score, u, v, d));
                }
            }
        }
        let Some((_, u, v, d)) = click else { continue };
        let cell = hit_cell(pose, map, u, v, w, h, p.depth[v * w + u]);
        let c = Candidate {
            instance: if a.inst & 0x8000_0000 != 0 { 0 } else { a.inst },
            class: a.class,
            point: [(u as f32 + 0.5) / w as f32, (v as f32 + 0.5) / h as f32],
            distance: d,
            cell,
            pixels: a.n,
        };
        let reach = d <= reach_m;
        let score = if !reach { 100.0 + d } else { 0.0 }
            + if prefer == Some(a.inst) && reach {
                -50.0
            } else {
                0.0
            }
            + a.rank as f32 * 10.0
            + d
            + if want.favour == Some(a.inst) {
                -150.0
            } else {
                0.0
            }
            + match want.near {
                // Near where it was said to be (closer is better); elsewhere it
                // is not the object meant.
                Some((x, z)) => {
                    let e = (((c.cell.0 - x).pow(2) + (c.cell.1 - z).pow(2)) as f32).sqrt()
                        * crate::semantic_map::CELL;
                    let size = a.class.info().size;
                    if e <= NEAR_TOLD + 0.5 * size[0].max(size[2]) {
                        -150.0 + e
                    } else if want.favour == Some(a.inst) {
                        0.0
                    } else {
                        continue;
                    }
                }
                None => 0.0,
            };
        if best.as_ref().is_none_or(|b| score < b.0) {
            best = Some((score, c));
        }
    }
    best.map(|b| b.1)
}

/// The map cell of the point seen at pixel (u, v) with planar depth `d`.
fn hit_cell(
    pose: &Pose,
    map: &SemanticMap,
    u: usize,
    v: usize,
    w: usize,
    h: usize,
    d: f32,
) -> (i32, i32) {
    let (f, r, up) = crate::semantic_map::basis(pose);
    let t = (FOV_DEG.to_radians() * 0.5).tan();
    let sx = (2.0 * (u as f32 + 0.5) / w as f32 - 1.0) * t;
    let sy = (1.0 - 2.0 * (v as f32 + 0.5) / h as f32) * t;
    let ex = pose.gx as f32 * STEP_CELLS as f32 * CELL;
    let ez = pose.gz as f32 * STEP_CELLS as f32 * CELL;
    let _ = EYE_HEIGHT;
    let px = ex + (f[0] + r[0] * sx + up[0] * sy) * d;
    let pz = ez + (f[2] + r[2] * sx + up[2] * sy) * d;
    map.cell_of(px, pz)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::executor::REACH;
    use crate::perception::{Oracle, Perception};

    #[test]
    fn clicks_land_inside_the_nearest_reachable_instance() {
        let (w, h) = (30usize, 30usize);
        let mut sem = vec![0u16; w * h];
        let mut inst = vec![0u32; w * h];
        let mut depth = vec![3.0f32; w * h];
        // Mug A: far (2.5 m); mug B: near (1.0 m); a plate that is not a mug.
        for v in 10..20 {
            for u in 2..8 {
                sem[v * w + u] = T::Mug.id() + 1;
                inst[v * w + u] = 7;
                depth[v * w + u] = 2.5;
            }
            for u in 18..26 {
                sem[v * w + u] = T::Mug.id() + 1;
                inst[v * w + u] = 9;
                depth[v * w + u] = 1.0;
            }
            sem[v * w + 12] = T::Plate.id() + 1;
            inst[v * w + 12] = 11;
        }
        let rgb = vec![0u8; w * h * 3];
        let obs = Observation {
            rgb: &rgb,
            depth: &depth,
            semantic: &sem,
            instance: &inst,
            width: w,
            height: h,
            last_success: None,
        };
        let p = Oracle.perceive(&obs);
        let map = SemanticMap::new(60);
        let pose = Pose::origin(0);
        let none = BTreeSet::new();
        let c = pick(
            &obs,
            &p,
            &pose,
            &map,
            &Want {
                classes: &[T::Mug],
                exclude: &none,
                prefer: None,
                only: false,
                reach: REACH,
                favour: None,
                near: None,
            },
        )
        .unwrap();
        assert_eq!(c.instance, 9);
        let (u, v) = (
            (c.point[0] * w as f32) as usize,
            (c.point[1] * h as f32) as usize,
        );
        assert_eq!(inst[v * w + u], 9, "the click is on the mug");
        assert!(c.distance <= REACH);
        // Excluding the near mug leaves the far one, out of reach.
        let ex: BTreeSet<u32> = [9].into_iter().collect();
        let far = pick(
            &obs,
            &p,
            &pose,
            &map,
            &Want {
                classes: &[T::Mug],
                exclude: &ex,
                prefer: None,
                only: false,
                reach: REACH,
                favour: None,
                near: None,
            },
        )
        .unwrap();
        assert_eq!(far.instance, 7);
        assert!(far.distance > REACH);
        let only = pick(
            &obs,
            &p,
            &pose,
            &map,
            &Want {
                classes: &[T::Mug],
                exclude: &none,
                prefer: Some(7),
                only: true,
                reach: REACH,
                favour: None,
                near: None,
            },
        )
        .unwrap();
        assert_eq!(only.instance, 7);
        assert!(pick(
            &obs,
            &p,
            &pose,
            &map,
            &Want {
                classes: &[T::Apple],
                exclude: &none,
                prefer: None,
                only: false,
                reach: REACH,
                favour: None,
                near: None,
            }
        )
        .is_none());
        assert_eq!(target_classes(Verb::Place, T::Sink), vec![T::SinkBasin]);
        assert_eq!(
            target_classes(Verb::Navigate, T::Sink),
            vec![T::SinkBasin, T::Sink]
        );
        assert_eq!(
            target_classes(Verb::Pickup, T::Knife),
            vec![T::Knife, T::ButterKnife]
        );
    }
}
