//! Navigation half of the executor: goal fields over the map (cached per map
//! version and agent cell), following them on the motion lattice, the approach and
//! look-around at a destination with false-detection marking, and exploration with
//! the container search.

use super::{bearing_heading, Decision, Executor, CONTAINERS};
use crate::fmm::{dilate, DistanceField};
use crate::semantic_map::{heading_dir, STEP_CELLS};
use hearth_env::catalog::ObjectType as T;
use hearth_env::subgoal::Verb;
use hearth_env::ActionKind;

/// Motions a learned explorer may choose for one subgoal before JARVIS turns to
/// searching containers (and then gives the subgoal up).
const CHOSEN_MOVES: u32 = 150;

impl Executor {
    pub(super) fn goal_field(&mut self, cells: &[usize], radius: i32, mode: u8) -> &DistanceField {
        let (ax, az) = self.map.pose_cell(&self.pose);
        let agent = self.map.idx(ax, az);
        let key = (
            self.map.version() ^ ((agent.unwrap_or(0) as u64) << 40),
            cells.len(),
            radius,
            mode + 2 * self.thin as u8,
        );
        if self.field.as_ref().is_none_or(|(k, _)| *k != key) {
            let s = self.map.size();
            let free = self.free_grid();
            let o = self.map.origin();
            let on_lattice = |i: usize| {
                let (x, z) = ((i % s) as i32 - o, (i / s) as i32 - o);
                x.rem_euclid(STEP_CELLS) == 0 && z.rem_euclid(STEP_CELLS) == 0
            };
            let goals: Vec<usize> = if radius > 0 {
                dilate(s, &free, cells, radius)
                    .into_iter()
                    .filter(|&i| on_lattice(i))
                    .collect()
            } else {
                cells.iter().copied().filter(|&i| free[i]).collect()
            };
            let f = DistanceField::compute_until(s, &free, &goals, agent);
            self.field = Some((key, f));
        }
        &self.field.as_ref().expect("set just above").1
    }

    pub(super) fn free_grid(&self) -> Vec<bool> {
        let s = self.map.size();
        if self.thin {
            (0..s * s).map(|i| self.map.traversable_thin(i)).collect()
        } else {
            (0..s * s).map(|i| self.map.traversable(i)).collect()
        }
    }

    /// Moves along the field towards its goals; None when at a goal or unreachable.
    pub(super) fn follow(&mut self, dist_here: f32) -> Option<Decision> {
        let (x, z) = self.map.pose_cell(&self.pose);
        if dist_here == 0.0 || !dist_here.is_finite() {
            return None;
        }
        let free = self.free_grid();
        let field = &self.field.as_ref()?.1;
        let mut dir = field
            .next_step(&free, x, z, STEP_CELLS)
            .or_else(|| field.descend(x, z, 12))?;
        let failed = |d: (i32, i32)| self.failed_moves.contains(&(x, z, d.0, d.1));
        if failed(dir) {
            // The way down the field failed from here before (the gradient runs
            // through a gap the lattice cannot take): the best other clear step,
            // else a random one.
            let s = self.map.size() as i32;
            let after = |d: (i32, i32)| field.at_xz(x + d.0 * STEP_CELLS, z + d.1 * STEP_CELLS);
            let other = [(0, 1), (1, 0), (0, -1), (-1, 0)]
                .into_iter()
                .filter(|&d| !failed(d) && after(d).is_finite())
                .filter(|&d| {
                    (1..=STEP_CELLS).all(|k| {
                        let (cx, cz) = (x + d.0 * k, z + d.1 * k);
                        cx >= 0 && cz >= 0 && cx < s && cz < s && free[(cz * s + cx) as usize]
                    })
                })
                .min_by(|&a, &b| after(a).total_cmp(&after(b)));
            match other {
                Some(d) => dir = d,
                None => {
                    let k = self.random_move();
                    return Some(self.motion(k));
                }
            }
        }
        if self.pose.pitch != 30 {
            let k = if self.pose.pitch > 30 {
                ActionKind::LookUp
            } else {
                ActionKind::LookDown
            };
            return Some(self.motion(k));
        }
        let (fx, fz) = heading_dir(self.pose.heading);
        let dest = self.map.idx(x + dir.0 * STEP_CELLS, z + dir.1 * STEP_CELLS);
        let seen = dest.is_some_and(|i| self.map.is_floor(i));
        let k = if dir == (fx, fz) {
            ActionKind::Forward
        } else if seen && dir == (-fx, -fz) {
            ActionKind::Backward
        } else if seen && dir == (-fz, fx) {
            ActionKind::PanLeft
        } else if seen && dir == (fz, -fx) {
            ActionKind::PanRight
        } else if dir == (-fz, fx) {
            ActionKind::TurnLeft
        } else {
            ActionKind::TurnRight
        };
        Some(self.motion(k))
    }

    pub(super) fn approach(
        &mut self,
        verb: Verb,
        classes: &[T],
        cells: &[usize],
        visible: bool,
    ) -> Option<Decision> {
        let (x, z) = self.map.pose_cell(&self.pose);
        loop {
            let r = self.sub.radius;
            let here = self.goal_field(cells, r, 0).at_xz(x, z);
            self.debug
                .push_str(&format!(" here={here:.1}/r{r}/thin{}", self.thin));
            if here.is_finite() {
                if let Some(d) = self.follow(here) {
                    return Some(d);
                }
                break;
            }
            if r >= 30 && !self.thin {
                // Unreachable at the full agent radius: try the thin dilation.
                self.thin = true;
                self.sub.radius = 12;
                continue;
            }
            if r >= 30 {
                // Unreachable even dilated: these detections are useless.
                self.map.mark_false_cells(classes, cells);
                return None;
            }
            self.sub.radius += 4;
        }
        // At the destination.
        if verb == Verb::Navigate {
            return Some(Decision::Done);
        }
        if visible && self.sub.radius > 6 {
            // Seen but out of reach: get closer.
            self.sub.radius -= 3;
            self.field = None;
            return match self.approach(verb, classes, cells, false) {
                Some(d) => Some(d),
                None => Some(self.motion(ActionKind::TurnLeft)),
            };
        }
        let s = self.map.size();
        let nearest = cells
            .iter()
            .map(|&i| ((i % s) as i32, (i / s) as i32))
            .min_by_key(|(cx, cz)| (cx - x).pow(2) + (cz - z).pow(2))?;
        let want = bearing_heading(nearest.0 - x, nearest.1 - z);
        if want != self.pose.heading {
            let k = if (want + 360 - self.pose.heading) % 360 == 90 {
                ActionKind::TurnRight
            } else {
                ActionKind::TurnLeft
            };
            return Some(self.motion(k));
        }
        self.sub.looks.insert(self.pose.pitch);
        for pitch in [30i16, 60, 0] {
            if !self.sub.looks.contains(&pitch) {
                let k = if pitch > self.pose.pitch {
                    ActionKind::LookDown
                } else {
                    ActionKind::LookUp
                };
                return Some(self.motion(k));
            }
        }
        if self.sub.small_moves < 2 {
            self.sub.small_moves += 1;
            self.sub.looks.clear();
            let k = self.random_move();
            return Some(self.motion(k));
        }
        // Algorithm 3, step 5: mark the detection false around here.
        self.sub.small_moves = 0;
        self.sub.looks.clear();
        self.sub.false_marks += 1;
        let near: Vec<usize> = cells
            .iter()
            .copied()
            .filter(|&i| {
                let (cx, cz) = ((i % s) as i32, (i / s) as i32);
                (cx - x).pow(2) + (cz - z).pow(2) <= (self.sub.radius + 12).pow(2)
            })
            .collect();
        self.map.mark_false_cells(classes, &near);
        self.field = None;
        None
    }

    pub(super) fn explore(&mut self, verb: Verb) -> Decision {
        self.sub.lost_steps += 1;
        if verb == Verb::Navigate && self.sub.explore_legs > 40 {
            return Decision::GiveUp;
        }
        // A learned explorer picks the motion itself (the repeat of a failed move
        // becomes a random free one in `motion`) for a bounded number of steps; then,
        // as when frontiers run out, JARVIS searches the containers it has seen.
        if self.sub.chosen_moves < CHOSEN_MOVES {
            if let Some(k) = self.explorer.next_motion(&self.upcoming) {
                self.sub.chosen_moves += 1;
                self.field = None;
                return self.motion(k);
            }
        }
        let (x, z) = self.map.pose_cell(&self.pose);
        let s = self.map.size();
        if let Some(g) = self.sub.explore_goal {
            let gone = !self.map.traversable(g) || self.sub.explore_steps > 40;
            let (gx, gz) = ((g % s) as i32, (g / s) as i32);
            let reached = (gx - x).pow(2) + (gz - z).pow(2) <= 9;
            if gone || reached {
                self.sub.explore_goal = None;
                self.explorer.reached();
                if reached {
                    return self.motion(ActionKind::TurnLeft);
                }
            }
        }
        if self.sub.explore_goal.is_none() && self.sub.explore_legs < 30 {
            let goals = self.explorer.goals(&self.map, &self.pose);
            if !goals.is_empty() {
                let free = self.free_grid();
                let me = self.map.idx(x, z).into_iter().collect::<Vec<_>>();
                let from_me = DistanceField::compute(s, &free, &me);
                let best = goals
                    .iter()
                    .copied()
                    .filter(|&g| from_me.at(g).is_finite())
                    .min_by(|a, b| from_me.at(*a).total_cmp(&from_me.at(*b)));
                if let Some(g) = best {
                    self.sub.explore_goal = Some(g);
                    self.sub.explore_steps = 0;
                    self.sub.explore_legs += 1;
                } else if !self.thin {
                    self.thin = true;
                    return self.explore(verb);
                } else {
                    self.explorer.reached();
                }
            }
        }
        if let Some(g) = self.sub.explore_goal {
            self.sub.explore_steps += 1;
            let free = self.free_grid();
            let goals: Vec<usize> = dilate(s, &free, &[g], 3)
                .into_iter()
                .filter(|&i| {
                    let o = self.map.origin();
                    ((i % s) as i32 - o).rem_euclid(STEP_CELLS) == 0
                        && ((i / s) as i32 - o).rem_euclid(STEP_CELLS) == 0
                })
                .collect();
            let f = DistanceField::compute_until(s, &free, &goals, self.map.idx(x, z));
            let here = f.at_xz(x, z);
            self.field = Some(((u64::MAX, 0, 0, 1), f));
            if let Some(d) = self.follow(here) {
                return d;
            }
            self.sub.explore_goal = None;
            self.explorer.reached();
            return self.motion(ActionKind::TurnLeft);
        }
        // Nothing left to explore: open the nearest container not opened yet.
        if self.sub.searching.is_none() && verb != Verb::Open {
            let unopened = self.unsearched(self.map.class_cells(&CONTAINERS));
            if !unopened.is_empty() {
                let (x, z) = self.map.pose_cell(&self.pose);
                let s = self.map.size();
                let best = unopened
                    .iter()
                    .min_by_key(|&&i| ((i % s) as i32 - x).pow(2) + ((i / s) as i32 - z).pow(2))
                    .copied();
                if let Some(i) = best {
                    let c = CONTAINERS
                        .iter()
                        .copied()
                        .find(|&c| self.map.has_class(c, i))
                        .unwrap_or(T::Cabinet);
                    self.sub.searching = Some(c);
                    self.sub.radius = 12;
                    self.field = None;
                    return self.motion(ActionKind::TurnLeft);
                }
            }
        } else if self.sub.searching.is_some() {
            // The searched container class is exhausted.
            if let Some(c) = self.sub.searching.take() {
                let cells = self.map.class_cells(&[c]);
                self.map.mark_false_cells(&[c], &cells);
            }
            return self.motion(ActionKind::TurnLeft);
        }
        Decision::GiveUp
    }
}
