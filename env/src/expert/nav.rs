//! Navigation for the expert: breadth-first search over agent states
//! (grid cell, heading) with the follower's real motions, each costing one step.
//!
//! A transition is allowed when the simulator would allow it: the destination
//! cell is free on the navigation grid and, while something is held, the held
//! object's box at the new pose stays inside the room and collides with nothing
//! (the same test `Sim` runs, through [`Sim::held_box`] and
//! [`Physics::box_collides`](crate::physics::Physics::box_collides)). Transitions
//! that failed anyway are passed in as `forbidden` and never used again.
//!
//! Invariant: the search visits states in non-decreasing distance and, among
//! equal distances, in a fixed order (motions tried in [`MOTIONS`] order), so
//! paths are deterministic.

use crate::action::ActionKind;
use crate::geom::Pose;
use crate::sim::Sim;
use crate::world::Agent;
use std::collections::{BTreeSet, VecDeque};

/// The motions the planner uses, in the order they are tried.
pub const MOTIONS: [ActionKind; 6] = [
    ActionKind::Forward,
    ActionKind::TurnLeft,
    ActionKind::TurnRight,
    ActionKind::PanLeft,
    ActionKind::PanRight,
    ActionKind::Backward,
];

/// The search state of an agent: its pose with pitch 0 (no motion the planner
/// uses changes the pitch, so states that differ only in pitch are one).
pub fn grid_pose(a: &Agent) -> Pose {
    Pose {
        pitch: 0,
        ..a.pose()
    }
}

/// Whether motion `m` from `from` would succeed in `sim` (nav grid and held object).
pub fn allowed(sim: &Sim, from: Pose, m: ActionKind) -> bool {
    let to = from.after(m);
    if !sim.nav().is_free(to.gx, to.gz) {
        return false;
    }
    let a = sim.world().agent.moved_to(to);
    match (a.held, sim.held_box(&a)) {
        (Some(h), Some(b)) => {
            let r = &sim.world().room;
            let outside = b.min.x < 0.0 || b.min.z < 0.0 || b.max.x > r.width || b.max.z > r.depth;
            !(outside || sim.physics().box_collides(sim.world(), &b, &[h]))
        }
        _ => true,
    }
}

/// A breadth-first search from the agent's pose, run as far as it is read:
/// distances and back-pointers of the states reached so far.
pub struct Search {
    nx: i32,
    /// Distance of each state, `u32::MAX` where not reached (yet).
    dist: Vec<u32>,
    /// The state and motion each state was reached from.
    prev: Vec<Option<(usize, ActionKind)>>,
    /// States reached and not yet expanded, in order.
    queue: VecDeque<Pose>,
    /// Expanded states in visiting order (non-decreasing distance).
    pub order: Vec<Pose>,
}

impl Search {
    /// A search from the agent's current pose, nothing expanded yet.
    pub fn start(sim: &Sim) -> Search {
        let nav = sim.nav();
        let n = (nav.nx * nav.nz * 4).max(0) as usize;
        let mut s = Search {
            nx: nav.nx,
            dist: vec![u32::MAX; n],
            prev: vec![None; n],
            queue: VecDeque::new(),
            order: Vec::new(),
        };
        let start = grid_pose(&sim.world().agent);
        if nav.is_free(start.gx, start.gz) {
            let si = s.index(start);
            s.dist[si] = 0;
            s.queue.push_back(start);
        }
        s
    }

    /// Expands the next state and returns it (`None`: every reachable state
    /// was); `sim` and `forbidden` must be those of every call.
    pub fn next(&mut self, sim: &Sim, forbidden: &BTreeSet<(Pose, ActionKind)>) -> Option<Pose> {
        let p = self.queue.pop_front()?;
        self.order.push(p);
        let nav = sim.nav();
        let pi = self.index(p);
        for m in MOTIONS {
            let q = p.after(m);
            if !nav.is_free(q.gx, q.gz) {
                continue;
            }
            let qi = self.index(q);
            if self.dist[qi] != u32::MAX || forbidden.contains(&(p, m)) || !allowed(sim, p, m) {
                continue;
            }
            self.dist[qi] = self.dist[pi] + 1;
            self.prev[qi] = Some((pi, m));
            self.queue.push_back(q);
        }
        Some(p)
    }

    fn index(&self, p: Pose) -> usize {
        ((p.gz * self.nx + p.gx) * 4) as usize + (p.heading / 90) as usize
    }
    fn pose(&self, i: usize) -> Pose {
        let cell = (i / 4) as i32;
        Pose {
            gx: cell % self.nx,
            gz: cell / self.nx,
            heading: (i % 4) as u16 * 90,
            pitch: 0,
        }
    }
    /// Distance of a reached pose.
    pub fn dist(&self, p: Pose) -> u32 {
        self.dist[self.index(p)]
    }
    /// The motions from the start to `goal` (empty if it is the start or not reached).
    pub fn path(&self, goal: Pose) -> Vec<ActionKind> {
        let mut out = Vec::new();
        let mut cur = self.index(goal);
        if self.dist[cur] == u32::MAX {
            return out;
        }
        while let Some((p, m)) = self.prev[cur] {
            out.push(m);
            cur = p;
        }
        out.reverse();
        out
    }
}

/// Breadth-first search from the agent's current pose over every reachable state.
pub fn search(sim: &Sim, forbidden: &BTreeSet<(Pose, ActionKind)>) -> Search {
    let mut s = Search::start(sim);
    while s.next(sim, forbidden).is_some() {}
    debug_assert!(s.order.iter().all(|p| s.pose(s.index(*p)) == *p));
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::action::Action;

    #[test]
    fn paths_reach_their_goal_with_real_motions() {
        let mut sim = Sim::new(1, 0).unwrap();
        let s = search(&sim, &BTreeSet::new());
        assert!(s.order.len() > 40, "{}", s.order.len());
        let goal = *s.order.last().unwrap();
        let path = s.path(goal);
        assert_eq!(path.len() as u32, s.dist(goal));
        for m in path {
            assert!(sim.step(Action::motion(m)).success);
        }
        assert_eq!(grid_pose(&sim.world().agent), goal);
        // Distances never decrease along the visiting order.
        assert!(s.order.windows(2).all(|w| s.dist(w[0]) <= s.dist(w[1])));
    }

    #[test]
    fn forbidden_transitions_are_not_used() {
        let sim = Sim::new(2, 0).unwrap();
        let start = grid_pose(&sim.world().agent);
        let all: BTreeSet<_> = MOTIONS.iter().map(|m| (start, *m)).collect();
        let s = search(&sim, &all);
        assert_eq!(s.order, vec![start]);
    }
}
