//! JARVIS's own diagnostics on TfD and EDH instances (the environment side of
//! the loop): the instance played as the core's [`Episode`] (an EDH history is
//! replayed and checked first, then the agent's counters start at zero), 300 x
//! 300 frames with the ground-truth semantic image, the agent's actions stepped
//! until Stop or a limit, and the instance's judge.

use crate::jarvis::{Jarvis, JarvisConfig, PlannerKind};
use crate::Observation;
use hearth_env::benchmark::edh::{EdhInstance, TfdInstance};
use hearth_env::benchmark::game::Game;
use hearth_env::episode::{EnvConfig, Episode, Instance};
use hearth_env::render;
use hearth_env::sim::{StepResult, MAX_FAILURES};
use hearth_env::subgoal::Subgoal;
use hearth_env::{Action, ActionKind};

/// Observation resolution.
pub const RES: usize = 300;

/// How one episode went.
#[derive(Clone, Debug, PartialEq)]
pub struct Outcome {
    /// Judged successful.
    pub success: bool,
    /// Agent steps taken.
    pub steps: u32,
    /// Failed agent actions.
    pub failures: u32,
    /// Planned subgoals.
    pub plan: Vec<Subgoal>,
    /// Subgoals completed or given up when the episode ended.
    pub progress: usize,
    /// Subgoals given up.
    pub given_up: Vec<Subgoal>,
    /// Why it ended: "stop", "steps" or "failures".
    pub ended: &'static str,
}

/// The episode settings of the diagnostics: TEACh's evaluation at [`RES`].
pub fn config() -> EnvConfig {
    EnvConfig {
        width: RES,
        height: RES,
        ..EnvConfig::evaluation(true)
    }
}

/// One JARVIS step on `ep`: the frame and its semantic image, the agent's
/// action (its point kept inside the image), the step. `None` once the episode
/// is over.
pub fn step(ep: &mut Episode, agent: &mut Jarvis, last: Option<bool>) -> Option<StepResult> {
    let frame = ep.frame()?;
    let sem = render::semantic_image(ep.world(), &frame.instance);
    let obs = Observation {
        rgb: &frame.rgb,
        depth: &frame.depth,
        semantic: &sem,
        instance: &frame.instance,
        width: frame.width,
        height: frame.height,
        last_success: last,
    };
    let (k, x, y) = agent.act(&obs);
    let action = Action::at(k, x.clamp(0.0, 0.999), y.clamp(0.0, 0.999));
    ep.step(action).ok().map(|o| o.result)
}

/// Steps JARVIS in `ep` until Stop or a limit: (steps, failures, how it ended).
pub fn run_episode(ep: &mut Episode, agent: &mut Jarvis) -> (u32, u32, &'static str) {
    let mut last = None;
    let mut ended = "steps";
    while !ep.is_over() {
        let Some(r) = step(ep, agent, last) else {
            break;
        };
        last = Some(r.success);
        if r.action.kind == ActionKind::Stop {
            ended = "stop";
        }
    }
    if ended != "stop" && ep.sim().failures() >= MAX_FAILURES {
        ended = "failures";
    }
    (ep.sim().steps(), ep.sim().failures(), ended)
}

fn outcome(ep: &Episode, agent: &Jarvis, r: (u32, u32, &'static str)) -> Outcome {
    Outcome {
        success: ep.success(),
        steps: r.0,
        failures: r.1,
        plan: agent.plan().to_vec(),
        progress: agent.progress(),
        given_up: agent.given_up().to_vec(),
        ended: r.2,
    }
}

/// Runs a TfD instance; with `ground_truth` the planner gets the reference subgoals.
pub fn run_tfd(inst: &TfdInstance, mut cfg: JarvisConfig, ground_truth: bool) -> Option<Outcome> {
    let (mut ep, _) =
        Episode::of_instance(config(), &Instance::Tfd(Box::new(inst.clone())), false).ok()?;
    if ground_truth {
        cfg.planner = PlannerKind::GroundTruth(inst.future_subgoals.clone());
    }
    let mut agent = Jarvis::new(cfg);
    agent.reset(&inst.dialog, &[]);
    let r = run_episode(&mut ep, &mut agent);
    Some(outcome(&ep, &agent, r))
}

/// Runs an EDH instance of `game`: its history is replayed (and checked), then
/// JARVIS acts from there with the history as its past actions.
pub fn run_edh(
    inst: &EdhInstance,
    game: &Game,
    mut cfg: JarvisConfig,
    ground_truth: bool,
) -> Option<Outcome> {
    let instance = Instance::Edh(Box::new(inst.clone()), Box::new(game.clone()));
    let (mut ep, history) = Episode::of_instance(config(), &instance, false).ok()?;
    if ground_truth {
        cfg.planner = PlannerKind::GroundTruth(inst.future_subgoals.clone());
    }
    let mut agent = Jarvis::new(cfg);
    agent.reset(&inst.dialog_history, &history.records(ep.world()));
    let r = run_episode(&mut ep, &mut agent);
    Some(outcome(&ep, &agent, r))
}

#[cfg(test)]
mod tests {
    use super::*;
    use hearth_env::benchmark::generate::{generate_game, GeneratedGame};
    use hearth_env::expert::Mode;

    fn game(family: &str, floorplan: u32, k: u64) -> GeneratedGame {
        generate_game("t", floorplan, k, family, Mode::HumanLike { seed: k }).expect("a game")
    }

    #[test]
    fn jarvis_solves_tfd_instances_of_eight_families_from_the_dialog_alone() {
        // For each family, the first of a few generated games (fixed seeds) that
        // JARVIS solves from the dialog alone; every family must have one.
        let cases = [
            ("Coffee", [29, 2]),
            ("Put All X On Y", [430, 205]),
            ("Water Plant", [17, 210]),
            ("Clean All X", [19, 5]),
            ("Boil X", [4, 12]),
            ("Plate Of Toast", [23, 8]),
            ("N Slices Of X In Y", [26, 14]),
            ("Salad", [10, 3]),
        ];
        for (family, floorplans) in cases {
            let mut tried = Vec::new();
            let solved = (0..6u64)
                .flat_map(|k| floorplans.map(|fp| (fp, k)))
                .find(|&(fp, k)| {
                    let Ok(g) = generate_game("t", fp, k, family, Mode::HumanLike { seed: k })
                    else {
                        return false;
                    };
                    let o = run_tfd(&g.tfd, JarvisConfig::default(), false).unwrap();
                    tried.push((fp, k, o.success, o.ended));
                    o.success && o.ended == "stop"
                });
            assert!(solved.is_some(), "{family}: none solved of {tried:?}");
        }
    }

    #[test]
    fn jarvis_solves_the_edh_instances_of_a_coffee_game_with_ground_truth_subgoals() {
        let g = game("Coffee", 29, 2);
        assert!(!g.edh.is_empty());
        for inst in &g.edh {
            let o = run_edh(inst, &g.game, JarvisConfig::default(), true).unwrap();
            assert!(o.success, "{}: {o:?}", inst.id);
        }
        // A damaged history is refused, not played.
        let mut bad = g.game.clone();
        let inst = g
            .edh
            .iter()
            .find(|e| e.start > 0)
            .expect("an EDH with a history");
        let i = (0..inst.start as usize)
            .find(|&i| bad.actions[i].success)
            .unwrap();
        bad.actions[i].success = false;
        assert_eq!(run_edh(inst, &bad, JarvisConfig::default(), true), None);
    }
}
