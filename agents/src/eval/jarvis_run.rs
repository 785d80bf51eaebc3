//! Running JARVIS on TfD and EDH instances (the environment side of the loop):
//! a fresh [`Sim`] of the instance's home, 300 x 300 frames with the ground-truth
//! semantic image (instance ids mapped to classes here, by the environment), the
//! agent's actions stepped until Stop or a limit, and the instance's judge.

use crate::jarvis::{Jarvis, JarvisConfig, PlannerKind};
use crate::Observation;
use hearth_env::benchmark::edh::{judge, EdhInstance, TfdInstance};
use hearth_env::benchmark::game::Game;
use hearth_env::render::Frame;
use hearth_env::subgoal::{ActionRecord, Subgoal};
use hearth_env::task::Task;
use hearth_env::{ObjectId, Sim, World};

/// Observation resolution.
pub const RES: usize = 300;

/// The ground-truth semantic image of a frame: `ObjectType::id() + 1` per pixel.
pub fn semantic_image(world: &World, frame: &Frame) -> Vec<u16> {
    frame
        .instance
        .iter()
        .map(|&v| {
            ObjectId::from_instance(v)
                .and_then(|id| world.objects.get(id.index()))
                .map_or(0, |o| o.kind.id() + 1)
        })
        .collect()
}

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

/// Steps JARVIS in `sim` until Stop or a limit.
pub fn run_episode(sim: &mut Sim, agent: &mut Jarvis) -> (u32, u32, &'static str) {
    let (s0, f0) = (sim.steps(), sim.failures());
    let mut last = None;
    let mut ended = "steps";
    while !sim.done() {
        let frame = match sim.render(RES, RES) {
            Ok(f) => f,
            Err(_) => break,
        };
        let sem = semantic_image(sim.world(), &frame);
        let obs = Observation {
            rgb: &frame.rgb,
            depth: &frame.depth,
            semantic: &sem,
            instance: &frame.instance,
            width: RES,
            height: RES,
            last_success: last,
        };
        let (k, x, y) = agent.act(&obs);
        let r = sim.step(hearth_env::Action::at(
            k,
            x.clamp(0.0, 0.999),
            y.clamp(0.0, 0.999),
        ));
        last = Some(r.success);
        if k == hearth_env::ActionKind::Stop {
            ended = "stop";
        }
    }
    if ended != "stop" && sim.failures() >= hearth_env::sim::MAX_FAILURES {
        ended = "failures";
    }
    (sim.steps() - s0, sim.failures() - f0, ended)
}

fn outcome(success: bool, agent: &Jarvis, r: (u32, u32, &'static str)) -> Outcome {
    Outcome {
        success,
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
    let task = Task::new(&inst.task.family, &inst.task.params).ok()?;
    let mut sim = Sim::new(inst.floorplan, inst.seed).ok()?;
    if ground_truth {
        cfg.planner = PlannerKind::GroundTruth(inst.future_subgoals.clone());
    }
    let mut agent = Jarvis::new(cfg);
    agent.reset(&inst.dialog, &[]);
    let r = run_episode(&mut sim, &mut agent);
    Some(outcome(task.is_satisfied(sim.world()), &agent, r))
}

/// Runs an EDH instance of `game`: replays the history actions, then JARVIS acts.
pub fn run_edh(
    inst: &EdhInstance,
    game: &Game,
    mut cfg: JarvisConfig,
    ground_truth: bool,
) -> Option<Outcome> {
    let mut sim = Sim::new(inst.floorplan, inst.seed).ok()?;
    let mut history = Vec::new();
    for a in game.actions.iter().take(inst.start as usize) {
        let action = Sim::decode_action(a.action as i64, a.x, a.y).ok()?;
        let target = a.target.map(|t| sim.world().obj(t).kind);
        let r = sim.step(action);
        history.push(ActionRecord {
            kind: action.kind,
            success: r.success,
            target,
        });
    }
    if ground_truth {
        cfg.planner = PlannerKind::GroundTruth(inst.future_subgoals.clone());
    }
    let mut agent = Jarvis::new(cfg);
    agent.reset(&inst.dialog_history, &history);
    // The agent's own episode: fresh step and failure counters, the history's world
    // (the home's cached navigation grid is reused).
    let mut fresh = Sim::new(inst.floorplan, inst.seed).ok()?;
    let world = sim.world().clone();
    fresh.edit(|w| *w = world);
    let r = run_episode(&mut fresh, &mut agent);
    Some(outcome(judge(fresh.world(), &inst.expected), &agent, r))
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
    fn semantic_image_maps_instances_to_classes() {
        let sim = Sim::new(29, 2).unwrap();
        let f = sim.render(40, 40).unwrap();
        let sem = semantic_image(sim.world(), &f);
        for (s, i) in sem.iter().zip(&f.instance) {
            match ObjectId::from_instance(*i) {
                Some(id) => assert_eq!(*s, sim.world().obj(id).kind.id() + 1),
                None => assert_eq!(*s, 0),
            }
        }
        assert!(sem.iter().any(|&s| s > 0));
    }

    #[test]
    fn jarvis_solves_tfd_instances_of_eight_families_from_the_dialog_alone() {
        let cases = [
            ("Coffee", 29, 4),
            ("Put All X On Y", 430, 21),
            ("Water Plant", 17, 89),
            ("Clean All X", 19, 55),
            ("Boil X", 4, 73),
            ("Plate Of Toast", 23, 227),
            ("N Slices Of X In Y", 26, 183),
            ("Salad", 10, 125),
        ];
        for (family, fp, k) in cases {
            let g = game(family, fp, k);
            let o = run_tfd(&g.tfd, JarvisConfig::default(), false).unwrap();
            assert!(o.success, "{family} fp{fp}: {o:?}");
            assert_eq!(o.ended, "stop");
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
    }
}
