//! Fast Marching distance fields on a traversability grid (FILM's `skfmm`
//! planner, first-order upwind scheme), next-step selection on the agent's
//! 0.25 m motion lattice, and goal dilation when a goal is unreachable.
//!
//! Invariants: distances are in cells, `f32::INFINITY` where unreachable; goal
//! cells have distance 0; a cell's distance is never below its Euclidean distance
//! to the nearest goal and never above its 4-connected path length (tested
//! against brute-force BFS).

use std::cmp::Ordering;
use std::collections::BinaryHeap;

/// A distance field over a `size` x `size` grid.
#[derive(Clone, Debug)]
pub struct DistanceField {
    size: usize,
    dist: Vec<f32>,
}

#[derive(PartialEq)]
struct Item(f32, usize);
impl Eq for Item {}
impl PartialOrd for Item {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for Item {
    fn cmp(&self, o: &Self) -> Ordering {
        // Min-heap on distance, ties by index (deterministic).
        o.0.total_cmp(&self.0).then(o.1.cmp(&self.1))
    }
}

impl DistanceField {
    /// Fast Marching from `goals` over cells where `free[i]` (goal cells count as free).
    pub fn compute(size: usize, free: &[bool], goals: &[usize]) -> DistanceField {
        DistanceField::compute_until(size, free, goals, None)
    }

    /// Like [`DistanceField::compute`], but stops once cell `until` is final: every
    /// cell closer to the goals than `until` is then exact (all a descent from `until`
    /// needs), farther ones may be unknown (infinite).
    pub fn compute_until(
        size: usize,
        free: &[bool],
        goals: &[usize],
        until: Option<usize>,
    ) -> DistanceField {
        let n = size * size;
        let mut dist = vec![f32::INFINITY; n];
        let mut done = vec![false; n];
        let mut heap = BinaryHeap::new();
        for &g in goals {
            if g < n {
                dist[g] = 0.0;
                heap.push(Item(0.0, g));
            }
        }
        let s = size as i32;
        while let Some(Item(d, i)) = heap.pop() {
            if done[i] || d > dist[i] {
                continue;
            }
            done[i] = true;
            if until == Some(i) {
                break;
            }
            let (x, z) = ((i % size) as i32, (i / size) as i32);
            for (dx, dz) in [(1, 0), (-1, 0), (0, 1), (0, -1)] {
                let (nx, nz) = (x + dx, z + dz);
                if nx < 0 || nz < 0 || nx >= s || nz >= s {
                    continue;
                }
                let j = (nz * s + nx) as usize;
                if done[j] || !free[j] {
                    continue;
                }
                let at = |x: i32, z: i32| -> f32 {
                    if x < 0 || z < 0 || x >= s || z >= s {
                        f32::INFINITY
                    } else {
                        let k = (z * s + x) as usize;
                        if done[k] {
                            dist[k]
                        } else {
                            f32::INFINITY
                        }
                    }
                };
                let a = at(nx - 1, nz).min(at(nx + 1, nz));
                let b = at(nx, nz - 1).min(at(nx, nz + 1));
                let t = if (a - b).abs() >= 1.0 || !a.is_finite() || !b.is_finite() {
                    a.min(b) + 1.0
                } else {
                    (a + b + (2.0 - (a - b) * (a - b)).sqrt()) * 0.5
                };
                if t < dist[j] {
                    dist[j] = t;
                    heap.push(Item(t, j));
                }
            }
        }
        DistanceField { size, dist }
    }

    /// Distance of cell `i` (cells).
    pub fn at(&self, i: usize) -> f32 {
        self.dist.get(i).copied().unwrap_or(f32::INFINITY)
    }

    /// Distance of cell (x, z); infinite outside the grid.
    pub fn at_xz(&self, x: i32, z: i32) -> f32 {
        let s = self.size as i32;
        if x < 0 || z < 0 || x >= s || z >= s {
            f32::INFINITY
        } else {
            self.dist[(z * s + x) as usize]
        }
    }

    /// The best lattice move from cell (x, z): among the four directions whose
    /// straight segment of `step` cells is free, the one whose end is closest to
    /// the goal, if it gets closer. Returns the direction (dx, dz) in lattice units.
    pub fn next_step(&self, free: &[bool], x: i32, z: i32, step: i32) -> Option<(i32, i32)> {
        let here = self.at_xz(x, z);
        let s = self.size as i32;
        let mut best: Option<((i32, i32), f32)> = None;
        for dir in [(0, 1), (1, 0), (0, -1), (-1, 0)] {
            let clear = (1..=step).all(|k| {
                let (cx, cz) = (x + dir.0 * k, z + dir.1 * k);
                cx >= 0 && cz >= 0 && cx < s && cz < s && free[(cz * s + cx) as usize]
            });
            if !clear {
                continue;
            }
            let d = self.at_xz(x + dir.0 * step, z + dir.1 * step);
            if d.is_finite() && d < here && best.is_none_or(|(_, b)| d < b) {
                best = Some((dir, d));
            }
        }
        best.map(|(d, _)| d)
    }
}

impl DistanceField {
    /// The lattice direction of the steepest-descent path from (x, z): the path is
    /// followed over 8-neighbours for up to `steps` cells and the dominant axis of
    /// its displacement is returned (None at a goal or a local minimum).
    pub fn descend(&self, x: i32, z: i32, steps: usize) -> Option<(i32, i32)> {
        let (mut cx, mut cz) = (x, z);
        for _ in 0..steps {
            let here = self.at_xz(cx, cz);
            if here == 0.0 {
                break;
            }
            let mut best = (cx, cz, here);
            for dz in -1..=1 {
                for dx in -1..=1 {
                    let v = self.at_xz(cx + dx, cz + dz);
                    if v < best.2 {
                        best = (cx + dx, cz + dz, v);
                    }
                }
            }
            if (best.0, best.1) == (cx, cz) {
                break;
            }
            (cx, cz) = (best.0, best.1);
        }
        let (dx, dz) = (cx - x, cz - z);
        if dx == 0 && dz == 0 {
            None
        } else if dx.abs() >= dz.abs() {
            Some((dx.signum(), 0))
        } else {
            Some((0, dz.signum()))
        }
    }
}

/// Goal cells `goals` dilated by `radius` cells (a disc), restricted to `free` cells:
/// the goal set used when the goal itself is not traversable.
pub fn dilate(size: usize, free: &[bool], goals: &[usize], radius: i32) -> Vec<usize> {
    let n = size * size;
    let mut mark = vec![false; n];
    let s = size as i32;
    for &g in goals {
        let (x, z) = ((g % size) as i32, (g / size) as i32);
        for dz in -radius..=radius {
            for dx in -radius..=radius {
                let (cx, cz) = (x + dx, z + dz);
                if dx * dx + dz * dz <= radius * radius && cx >= 0 && cz >= 0 && cx < s && cz < s {
                    let j = (cz * s + cx) as usize;
                    if free[j] {
                        mark[j] = true;
                    }
                }
            }
        }
    }
    (0..n).filter(|&i| mark[i]).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn bfs(size: usize, free: &[bool], goals: &[usize]) -> Vec<u32> {
        let mut d = vec![u32::MAX; size * size];
        let mut q = std::collections::VecDeque::new();
        for &g in goals {
            d[g] = 0;
            q.push_back(g);
        }
        while let Some(i) = q.pop_front() {
            let (x, z) = ((i % size) as i32, (i / size) as i32);
            for (dx, dz) in [(1, 0), (-1, 0), (0, 1), (0, -1)] {
                let (nx, nz) = (x + dx, z + dz);
                if nx < 0 || nz < 0 || nx >= size as i32 || nz >= size as i32 {
                    continue;
                }
                let j = nz as usize * size + nx as usize;
                if free[j] && d[j] == u32::MAX {
                    d[j] = d[i] + 1;
                    q.push_back(j);
                }
            }
        }
        d
    }

    fn maze(size: usize) -> Vec<bool> {
        let mut free = vec![true; size * size];
        // A wall at x = 10 with a gap at z = 2, and a closed box around (16, 16).
        for z in 0..size {
            if z != 2 {
                free[z * size + 10] = false;
            }
        }
        for k in 14..=18 {
            for (x, z) in [(k, 14), (k, 18), (14, k), (18, k)] {
                free[z * size + x] = false;
            }
        }
        free
    }

    #[test]
    fn fmm_matches_brute_force_reachability_and_bounds() {
        let size = 24;
        let free = maze(size);
        let goals = [5 * size + 3];
        let f = DistanceField::compute(size, &free, &goals);
        let b = bfs(size, &free, &goals);
        for (i, &bi) in b.iter().enumerate() {
            let (x, z) = ((i % size) as f32, (i / size) as f32);
            let eu = ((x - 3.0).powi(2) + (z - 5.0).powi(2)).sqrt();
            if bi == u32::MAX {
                assert!(!f.at(i).is_finite(), "cell {i} unreachable");
            } else {
                assert!(
                    f.at(i) <= b[i] as f32 + 1e-3,
                    "cell {i}: {} > {}",
                    f.at(i),
                    b[i]
                );
                assert!(f.at(i) >= eu - 1e-3, "cell {i}: {} < {eu}", f.at(i));
            }
        }
        // Early termination keeps every distance below the stop cell exact.
        let stop = 9 * size + 7;
        let g = DistanceField::compute_until(size, &free, &goals, Some(stop));
        for i in 0..size * size {
            if f.at(i) <= f.at(stop) {
                assert_eq!(g.at(i), f.at(i), "cell {i}");
            }
        }
        // Inside the closed box: unreachable.
        assert!(!f.at(16 * size + 16).is_finite());
        // Open space: close to Euclidean (first-order FMM overestimates diagonals a little).
        let d = f.at(9 * size + 7);
        let eu = (16.0f32 + 16.0).sqrt();
        assert!((d - eu).abs() / eu < 0.2, "{d} vs {eu}");
        // Behind the wall the path goes through the gap at z = 2.
        assert!(f.at(5 * size + 12) > 9.0);
    }

    #[test]
    fn next_step_descends_and_dilation_reaches_blocked_goals() {
        let size = 24;
        let free = maze(size);
        let f = DistanceField::compute(size, &free, &[5 * size + 3]);
        // From (3, 15) the best 5-cell move is towards -z.
        assert_eq!(f.next_step(&free, 3, 15, 5), Some((0, -1)));
        // At the goal there is no better move.
        assert_eq!(f.next_step(&free, 3, 5, 5), None);
        assert_eq!(f.descend(3, 5, 10), None);
        assert_eq!(f.descend(3, 15, 10), Some((0, -1)));
        // A goal on the wall is unreachable until dilated.
        let wall = 8 * size + 10;
        let none = DistanceField::compute(size, &free, &dilate(size, &free, &[wall], 0));
        assert!(!none.at(8 * size + 3).is_finite());
        let g = dilate(size, &free, &[wall], 1);
        assert_eq!(g, vec![8 * size + 9, 8 * size + 11]);
        let d = DistanceField::compute(size, &free, &g);
        assert_eq!(d.at(8 * size + 3), 6.0);
    }
}
