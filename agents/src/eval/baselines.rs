//! The two sanity rows of every results table: the full-state expert (near
//! 100 %) and uniformly random actions (near 0 %).

use super::{EpisodeStart, EvalAgent, View};
use crate::{Observation, Policy, RandomPolicy};
use hearth_env::benchmark::solve;
use hearth_env::episode::Goal;
use hearth_env::expert::{Expert, Mode};
use hearth_env::{Action, ActionKind};
use std::collections::VecDeque;

/// Uniformly random actions and points, never Stop (the episode runs to a limit).
#[derive(Clone, Debug)]
pub struct RandomAgent {
    policy: RandomPolicy,
}

impl RandomAgent {
    /// A seeded random agent.
    pub fn new(seed: u64) -> RandomAgent {
        RandomAgent {
            policy: RandomPolicy::new(seed),
        }
    }
}

impl EvalAgent for RandomAgent {
    fn name(&self) -> String {
        "random".into()
    }
    fn wants_frames(&self) -> bool {
        false
    }
    fn start(&mut self, _start: &EpisodeStart<'_>) {
        self.policy.reset();
    }
    fn act(&mut self, view: &View<'_>) -> Action {
        let obs = Observation {
            last_success: view.last.map(|r| r.success),
            ..Observation::rgb_only(&[], 0, 0)
        };
        self.policy.act(&obs)
    }
}

/// The privileged expert: at the start it solves the task in a copy of the
/// episode (full state, shortest paths; EDH: then any expected state change
/// still unmet), then plays those actions and says Stop as soon as the
/// instance is solved (EDH: its expected state changes).
#[derive(Clone, Debug, Default)]
pub struct ExpertAgent {
    plan: VecDeque<Action>,
}

impl ExpertAgent {
    /// A new expert.
    pub fn new() -> ExpertAgent {
        ExpertAgent::default()
    }
}

impl EvalAgent for ExpertAgent {
    fn name(&self) -> String {
        "expert".into()
    }
    fn wants_frames(&self) -> bool {
        false
    }
    fn start(&mut self, start: &EpisodeStart<'_>) {
        self.plan.clear();
        let ep = start.episode;
        let Some(task) = ep.goal().task() else {
            return;
        };
        let mut copy = ep.clone();
        let mut sim = ep.sim().clone();
        let mut expert = Expert::new(Mode::Shortest);
        // EDH: the task, then any expected change still unmet. No plan: the
        // expert says Stop at once (a failure, counted as such).
        let steps = match ep.goal() {
            Goal::Edh(_, expected) => solve::solve_edh(task, expected, &mut sim, &mut expert),
            _ => solve::solve(task, &mut sim, &mut expert),
        }
        .unwrap_or_default();
        for r in steps {
            if copy.step(r.action).is_err() {
                break;
            }
            let solved = copy.success();
            self.plan.push_back(r.action);
            if solved {
                break;
            }
        }
    }
    fn act(&mut self, _view: &View<'_>) -> Action {
        match self.plan.pop_front() {
            Some(a) => a,
            None => Action::motion(ActionKind::Stop),
        }
    }
}
