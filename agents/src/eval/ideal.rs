//! The "ideal executor" of the ablations (JARVIS Table 4, first row): a
//! planner's subgoals executed by the full-state expert, so that only the plan
//! is judged. Each interaction subgoal (verb, class) is carried out on the
//! object of the class that allows it in its current state (the one used last,
//! else one that suits the next subgoals, else the nearest; Navigate subgoals
//! are implied: the expert walks to every target, and opens the closed
//! containers a target is in); a subgoal the expert cannot carry out is skipped. The whole run is computed at the start
//! in a copy of the episode and then played action by action, ending with Stop.

use super::{EpisodeStart, EvalAgent, View};
use hearth_env::catalog::Affordances;
use hearth_env::dialog::Utterance;
use hearth_env::expert::{Expert, Mode, Step};
use hearth_env::sim::Sim;
use hearth_env::subgoal::{Subgoal, Verb};
use hearth_env::world::ObjectId;
use hearth_env::{Action, ActionKind};
use std::collections::VecDeque;
use std::sync::Arc;

/// Subgoals from (dialog, history subgoals): the planner under test.
pub type PlanFn = dyn Fn(&[Utterance], &[Subgoal]) -> Vec<Subgoal> + Send + Sync;

/// A planner's subgoals run by the expert.
pub struct IdealExecutor {
    name: String,
    plan: Arc<PlanFn>,
    actions: VecDeque<Action>,
}

impl IdealExecutor {
    /// An ideal executor for `plan`, reported as `name`.
    pub fn new(name: impl Into<String>, plan: Arc<PlanFn>) -> IdealExecutor {
        IdealExecutor {
            name: name.into(),
            plan,
            actions: VecDeque::new(),
        }
    }
}

fn step_for(verb: Verb, id: ObjectId) -> Option<Step> {
    Some(match verb {
        Verb::Navigate => return None,
        Verb::Pickup => Step::Pickup(id),
        Verb::Place => Step::Place(id),
        Verb::Open => Step::Open(id),
        Verb::Close => Step::Close(id),
        Verb::ToggleOn => Step::ToggleOn(id),
        Verb::ToggleOff => Step::ToggleOff(id),
        Verb::Slice => Step::Slice(id),
        Verb::Pour => Step::Pour(id),
    })
}

/// The live object of the subgoal's class that the action suits now: the most
/// recently used one (continuity: the cup just filled is the one to pour), then
/// one that suits what comes next (`rest`: the container holding the next
/// pickup's class; a filled object when a pour follows), then the nearest.
fn target(sim: &Sim, g: Subgoal, rest: &[Subgoal], recent: &[ObjectId]) -> Option<ObjectId> {
    let w = sim.world();
    let a = w.agent;
    let eye = (a.gx as f32 * 0.25, a.gz as f32 * 0.25);
    let kind = step_for(g.verb, ObjectId(0))?.action()?;
    w.live()
        .filter(|o| o.kind.task_class() == g.class && Some(o.id) != a.held)
        .filter(|o| sim.affords(kind, o.id))
        .filter(|o| match g.verb {
            Verb::Open => !o.state.open,
            Verb::Close => o.state.open,
            Verb::ToggleOn => !o.state.on,
            Verb::ToggleOff => o.state.on,
            Verb::Slice => o.kind.has(Affordances::SLICEABLE),
            _ => true,
        })
        .min_by(|x, y| {
            let d = |o: &hearth_env::world::Object| {
                (o.pos.x - eye.0).powi(2) + (o.pos.z - eye.1).powi(2)
            };
            let age = |o: &hearth_env::world::Object| {
                recent
                    .iter()
                    .rev()
                    .position(|&r| r == o.id)
                    .unwrap_or(usize::MAX)
            };
            age(x)
                .cmp(&age(y))
                .then(suits(w, g, rest, y).cmp(&suits(w, g, rest, x)))
                .then(d(x).total_cmp(&d(y)))
                .then(x.id.cmp(&y.id))
        })
        .map(|o| o.id)
}

fn suits(
    w: &hearth_env::World,
    g: Subgoal,
    rest: &[Subgoal],
    o: &hearth_env::world::Object,
) -> bool {
    match g.verb {
        Verb::Open => rest
            .iter()
            .find(|s| s.verb == Verb::Pickup)
            .is_some_and(|p| {
                w.live()
                    .any(|c| c.parent == Some(o.id) && c.kind.task_class() == p.class)
            }),
        Verb::Pickup => {
            let pours = rest
                .iter()
                .take_while(|s| s.verb != Verb::Pickup)
                .any(|s| s.verb == Verb::Pour);
            pours && o.state.liquid.is_some()
        }
        _ => false,
    }
}

impl EvalAgent for IdealExecutor {
    fn name(&self) -> String {
        self.name.clone()
    }
    fn wants_frames(&self) -> bool {
        false
    }
    fn start(&mut self, start: &EpisodeStart<'_>) {
        self.actions.clear();
        let plan = (self.plan)(start.dialog, start.history_subgoals);
        let mut sim = start.episode.sim().clone();
        let mut expert = Expert::new(Mode::Shortest);
        let mut recent = Vec::new();
        for (k, &g) in plan.iter().enumerate() {
            let rest = &plan[k + 1..];
            let Some(step) = target(&sim, g, rest, &recent).and_then(|id| step_for(g.verb, id))
            else {
                continue;
            };
            recent.push(step.target());
            // Ideal execution reaches inside closed containers the plan forgot to open.
            let mut steps = Vec::new();
            let mut p = sim.world().obj(step.target()).parent;
            while let Some(c) = p {
                let o = sim.world().obj(c);
                if o.kind.has(Affordances::OPENABLE) && !o.state.open {
                    steps.insert(0, Step::Open(c));
                }
                p = o.parent;
            }
            steps.push(step);
            let results = match expert.run(&mut sim, &steps) {
                Ok(r) => r,
                Err(e) => e.results,
            };
            self.actions.extend(results.iter().map(|r| r.action));
            if sim.done() {
                break;
            }
        }
    }
    fn act(&mut self, _view: &View<'_>) -> Action {
        self.actions
            .pop_front()
            .unwrap_or(Action::motion(ActionKind::Stop))
    }
}

#[cfg(test)]
mod tests {
    use super::super::{evaluate, tests::instances_for, Instance};
    use super::*;

    #[test]
    fn ground_truth_subgoals_through_the_ideal_executor_solve_tfd() {
        let inst = instances_for(&["Coffee", "Water Plant"]);
        let tfd: Vec<&Instance> = inst
            .iter()
            .filter(|i| matches!(i, Instance::Tfd(_)))
            .collect();
        assert_eq!(tfd.len(), 2);
        for i in tfd {
            let Instance::Tfd(t) = i else { unreachable!() };
            let truth = t.future_subgoals.clone();
            let plan = move |_: &[Utterance], _: &[Subgoal]| truth.clone();
            let r = evaluate(i, &mut IdealExecutor::new("ideal", Arc::new(plan)));
            assert!(r.success, "{}: {r:?}", r.id);
            // An empty plan does nothing and fails.
            let none = |_: &[Utterance], _: &[Subgoal]| Vec::new();
            let r = evaluate(i, &mut IdealExecutor::new("ideal", Arc::new(none)));
            assert!(!r.success && r.path_len == 1, "the Stop counts: {r:?}");
        }
    }
}
