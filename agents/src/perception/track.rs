//! Steady object ids for perception that sees classes, not objects.
//!
//! A learned segmenter gives, per frame, regions of one class
//! ([`super::learned::components`]); their ids mean nothing from one frame to
//! the next. The executor remembers objects by id (the one it is walking to, the
//! ones it has placed or given up on), so [`Tracker`] turns each region into a
//! track: the region's mean 3D point (from its depth and the agent's integrated
//! pose) is matched to the nearest track of the same class within
//! [`MATCH_RADIUS`], or starts a new one. A track's point follows its latest
//! region.

use crate::semantic_map::{basis, Pose, CELL, EYE_HEIGHT, FOV_DEG, STEP_CELLS};

/// Regions whose mean points are this close (metres) are the same object.
pub const MATCH_RADIUS: f32 = 0.35;
/// Pixels are sampled with this stride when measuring regions.
const STRIDE: usize = 2;

#[derive(Clone, Debug)]
struct Track {
    class: u16,
    point: [f32; 3],
    id: u32,
}

/// Object tracks of one episode.
#[derive(Clone, Debug, Default)]
pub struct Tracker {
    tracks: Vec<Track>,
}

impl Tracker {
    /// No tracks yet.
    pub fn new() -> Tracker {
        Tracker::default()
    }

    /// Tracks so far.
    pub fn len(&self) -> usize {
        self.tracks.len()
    }

    /// Whether there are no tracks.
    pub fn is_empty(&self) -> bool {
        self.tracks.is_empty()
    }

    /// Replaces per-frame region ids (`regions`, 0 none) by track ids (1, 2, ...),
    /// given each pixel's class and depth and the camera pose of the frame.
    pub fn relabel(
        &mut self,
        regions: &[u32],
        classes: &[u16],
        depth: &[f32],
        (w, h): (usize, usize),
        pose: &Pose,
    ) -> Vec<u32> {
        let n_regions = regions.iter().copied().max().unwrap_or(0) as usize;
        if n_regions == 0 {
            return vec![0; regions.len()];
        }
        // Sum of points and count per region.
        let mut sum = vec![([0f32; 3], 0u32, 0u16); n_regions + 1];
        let (f, r, up) = basis(pose);
        let t = (FOV_DEG.to_radians() * 0.5).tan();
        let eye = [
            pose.gx as f32 * STEP_CELLS as f32 * CELL,
            EYE_HEIGHT,
            pose.gz as f32 * STEP_CELLS as f32 * CELL,
        ];
        for v in (0..h).step_by(STRIDE) {
            let sy = (1.0 - 2.0 * (v as f32 + 0.5) / h as f32) * t;
            for u in (0..w).step_by(STRIDE) {
                let i = v * w + u;
                let k = regions[i] as usize;
                let d = depth[i];
                if k == 0 || !d.is_finite() {
                    continue;
                }
                let sx = (2.0 * (u as f32 + 0.5) / w as f32 - 1.0) * t;
                let e = &mut sum[k];
                for a in 0..3 {
                    e.0[a] += eye[a] + (f[a] + r[a] * sx + up[a] * sy) * d;
                }
                e.1 += 1;
                e.2 = classes[i];
            }
        }
        // Biggest regions claim their tracks first.
        let mut order: Vec<usize> = (1..=n_regions).filter(|&k| sum[k].1 > 0).collect();
        order.sort_by_key(|&k| (std::cmp::Reverse(sum[k].1), k));
        let mut ids = vec![0u32; n_regions + 1];
        let mut taken = vec![false; self.tracks.len()];
        for k in order {
            let (s, n, class) = sum[k];
            let p = s.map(|x| x / n as f32);
            let best = self
                .tracks
                .iter()
                .enumerate()
                .filter(|(j, tr)| tr.class == class && !taken.get(*j).copied().unwrap_or(true))
                .map(|(j, tr)| {
                    let d2: f32 = (0..3).map(|a| (tr.point[a] - p[a]).powi(2)).sum();
                    (j, d2)
                })
                .filter(|&(_, d2)| d2 <= MATCH_RADIUS * MATCH_RADIUS)
                .min_by(|a, b| a.1.total_cmp(&b.1));
            let j = match best {
                Some((j, _)) => {
                    self.tracks[j].point = p;
                    j
                }
                None => {
                    self.tracks.push(Track {
                        class,
                        point: p,
                        id: self.tracks.len() as u32 + 1,
                    });
                    self.tracks.len() - 1
                }
            };
            if let Some(t) = taken.get_mut(j) {
                *t = true;
            }
            ids[k] = self.tracks[j].id;
        }
        regions.iter().map(|&k| ids[k as usize]).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::perception::learned::components;

    const W: usize = 60;

    fn frame(cols: std::ops::Range<usize>, class: u16) -> (Vec<u16>, Vec<f32>) {
        let mut c = vec![0u16; W * W];
        for v in 25..35 {
            for u in cols.clone() {
                c[v * W + u] = class;
            }
        }
        (c, vec![2.0; W * W])
    }

    fn ids(t: &mut Tracker, (c, d): (Vec<u16>, Vec<f32>)) -> Vec<u32> {
        t.relabel(&components(&c, W, W), &c, &d, (W, W), &Pose::origin(0))
    }

    #[test]
    fn the_same_object_keeps_its_id_and_another_gets_a_new_one() {
        let mut t = Tracker::new();
        let at = 30 * W + 15;
        let id = ids(&mut t, frame(10..20, 5))[at];
        assert_ne!(id, 0);
        // Shifted by a pixel (7 cm at 2 m): the same object.
        assert_eq!(ids(&mut t, frame(11..21, 5))[at], id);
        // A metre to the side: another object of the class.
        let far = ids(&mut t, frame(40..50, 5));
        assert_ne!(far[30 * W + 45], id);
        assert_eq!(t.len(), 2);
        // Another class at the first place is another object; background stays 0.
        let other = ids(&mut t, frame(10..20, 6));
        assert_eq!(t.len(), 3);
        assert_eq!(other[0], 0);
        assert_ne!(other[at], id);
    }
}
