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

/// The result of a search from the agent's pose: distances and back-pointers.
pub struct Search {
    nx: i32,
    /// Distance of each state, `u32::MAX` where unreachable.
    dist: Vec<u32>,
    /// The state and motion each state was reached from.
    prev: Vec<Option<(usize, ActionKind)>>,
    /// Reached states in visiting order (non-decreasing distance).
    pub order: Vec<Pose>,
}

impl Search {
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
    /// The motions from the start to `goal` (empty if it is the start or unreachable).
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
    let nav = sim.nav();
    let n = (nav.nx * nav.nz * 4).max(0) as usize;
    let mut s = Search {
        nx: nav.nx,
        dist: vec![u32::MAX; n],
        prev: vec![None; n],
        order: Vec::new(),
    };
    let start = grid_pose(&sim.world().agent);
    if !nav.is_free(start.gx, start.gz) {
        return s;
    }
    let si = s.index(start);
    s.dist[si] = 0;
    let mut queue = VecDeque::from([start]);
    while let Some(p) = queue.pop_front() {
        s.order.push(p);
        let pi = s.index(p);
        for m in MOTIONS {
            let q = p.after(m);
            if !nav.is_free(q.gx, q.gz) {
                continue;
            }
            let qi = s.index(q);
            if s.dist[qi] != u32::MAX || forbidden.contains(&(p, m)) || !allowed(sim, p, m) {
                continue;
            }
            s.dist[qi] = s.dist[pi] + 1;
            s.prev[qi] = Some((pi, m));
            queue.push_back(q);
        }
    }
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
