//! Exploration when the target is not in the map (Algorithm 3, step 3):
//! [`Frontier`] (nearest explored-floor cells next to unexplored space, HLSM's
//! "ground edge", the default), [`RandomGoal`] (the "No Goal Transformer"
//! ablation) and the learned [`goal_transformer::GoalTransformer`]. The first two
//! name goal cells that the executor reaches with Fast Marching; the Goal
//! Transformer picks the motion itself from the frames, actions and subgoals.

pub mod goal_transformer;

use crate::semantic_map::{Pose, SemanticMap};
use hearth_env::subgoal::Subgoal;
use hearth_env::ActionKind;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Chooses where to explore.
pub trait Explorer {
    /// Goal cells for the next exploration leg (empty: nothing left to explore).
    fn goals(&mut self, map: &SemanticMap, pose: &Pose) -> Vec<usize>;
    /// Called when the agent reached the previous goal or gave up on it.
    fn reached(&mut self) {}
    /// Sees every frame (RGB, `w` x `h`) with the action that led to it (`None`
    /// for an episode's first frame).
    fn observe(&mut self, _rgb: &[u8], _w: usize, _h: usize, _prev: Option<ActionKind>) {}
    /// The motion to explore with, chosen directly, given the subgoals ahead (the
    /// current one first); `None` to explore towards [`Explorer::goals`].
    fn next_motion(&mut self, _upcoming: &[Subgoal]) -> Option<ActionKind> {
        None
    }
}

/// Frontier exploration: every frontier cell farther than `min_dist` cells from the agent.
#[derive(Clone, Debug)]
pub struct Frontier {
    /// Frontiers closer than this (cells) are ignored (standing there reveals nothing new).
    pub min_dist: i32,
}

impl Default for Frontier {
    fn default() -> Self {
        Frontier { min_dist: 10 }
    }
}

impl Explorer for Frontier {
    fn goals(&mut self, map: &SemanticMap, pose: &Pose) -> Vec<usize> {
        let (ax, az) = map.pose_cell(pose);
        let s = map.size();
        map.frontiers()
            .into_iter()
            .filter(|&i| {
                let (x, z) = ((i % s) as i32, (i / s) as i32);
                (x - ax).pow(2) + (z - az).pow(2) > self.min_dist * self.min_dist
            })
            .collect()
    }
}

/// Random exploration: a seeded random traversable cell within `range` cells of
/// the start, kept until reached.
#[derive(Clone, Debug)]
pub struct RandomGoal {
    rng: ChaCha8Rng,
    goal: Option<usize>,
    /// Half-width of the square goals are drawn from (cells).
    pub range: i32,
}

impl RandomGoal {
    /// A random explorer with its own seed.
    pub fn new(seed: u64) -> RandomGoal {
        RandomGoal {
            rng: ChaCha8Rng::seed_from_u64(seed),
            goal: None,
            range: 80,
        }
    }
}

impl Explorer for RandomGoal {
    fn goals(&mut self, map: &SemanticMap, _pose: &Pose) -> Vec<usize> {
        if let Some(g) = self.goal.filter(|&g| map.traversable(g)) {
            return vec![g];
        }
        let o = map.origin();
        for _ in 0..100 {
            let x = o + self.rng.random_range(-self.range..=self.range);
            let z = o + self.rng.random_range(-self.range..=self.range);
            if let Some(i) = map.idx(x, z).filter(|&i| map.traversable(i)) {
                self.goal = Some(i);
                return vec![i];
            }
        }
        vec![]
    }
    fn reached(&mut self) {
        self.goal = None;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frontier_goals_are_explored_floor_next_to_unknown_and_away_from_the_agent() {
        let mut m = SemanticMap::new(60);
        // Nothing explored: no frontier.
        let p = Pose::origin(30);
        assert!(Frontier::default().goals(&m, &p).is_empty());
        // Visit a line of lattice points: their cells are explored floor with unknown around.
        let mut q = p;
        for _ in 0..4 {
            q = q.after(hearth_env::ActionKind::Forward);
            m.mark_visited(&q);
        }
        let g = Frontier { min_dist: 10 }.goals(&m, &p);
        let o = m.origin();
        assert_eq!(
            g,
            vec![m.idx(o, o + 15).unwrap(), m.idx(o, o + 20).unwrap()]
        );
    }

    #[test]
    fn random_goals_are_seeded_and_kept_until_reached() {
        let m = SemanticMap::new(60);
        let p = Pose::origin(30);
        let mut a = RandomGoal::new(1);
        a.range = 20;
        let g1 = a.goals(&m, &p);
        assert_eq!(g1.len(), 1);
        assert_eq!(a.goals(&m, &p), g1);
        let mut b = RandomGoal::new(1);
        b.range = 20;
        assert_eq!(b.goals(&m, &p), g1);
        a.reached();
        assert_ne!(a.goals(&m, &p), g1);
    }
}
