//! Episodes of benchmark instances: an EDH segment (the game's history replayed
//! first), a TfD game or a TATC home and task.
//!
//! Invariants: an EDH history replays to its recorded outcomes or the instance
//! is refused ([`Game::replay_on`]), and the agent's episode then counts its own
//! 1000 steps and 30 failures; EDH goal conditions at the start are
//! [`edh::conditions`] of the world at the start; TfD and TATC start from the
//! game's initial state with the task's goal conditions there.

use super::{Episode, EpisodeError, Goal, Start};
use crate::benchmark::edh::{EdhInstance, TfdInstance};
use crate::benchmark::game::{Game, TaskSpec};
use crate::benchmark::tatc::TatcInstance;
use crate::dialog::Utterance;
use crate::render::Frame;
use crate::sim::{Sim, StepResult};
use crate::subgoal::{ActionRecord, Subgoal};
use crate::task::Task;
use crate::world::World;

use super::config::EnvConfig;

/// Which benchmark an instance belongs to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Benchmark {
    /// Execution from dialog history.
    Edh,
    /// Trajectory from dialog.
    Tfd,
    /// Two-agent task completion.
    Tatc,
}

impl Benchmark {
    /// Every benchmark.
    pub const ALL: [Benchmark; 3] = [Benchmark::Edh, Benchmark::Tfd, Benchmark::Tatc];

    /// "edh", "tfd" or "tatc".
    pub fn name(self) -> &'static str {
        match self {
            Benchmark::Edh => "edh",
            Benchmark::Tfd => "tfd",
            Benchmark::Tatc => "tatc",
        }
    }

    /// The benchmark of a name.
    pub fn from_name(name: &str) -> Option<Benchmark> {
        Benchmark::ALL.into_iter().find(|b| b.name() == name)
    }
}

/// A benchmark instance to play.
#[derive(Clone, Debug)]
pub enum Instance {
    /// An EDH instance with the game it was cut from (its history is replayed).
    Edh(Box<EdhInstance>, Box<Game>),
    /// A TfD instance.
    Tfd(Box<TfdInstance>),
    /// A TATC instance.
    Tatc(Box<TatcInstance>),
}

impl Instance {
    /// Its benchmark.
    pub fn benchmark(&self) -> Benchmark {
        match self {
            Instance::Edh(..) => Benchmark::Edh,
            Instance::Tfd(_) => Benchmark::Tfd,
            Instance::Tatc(_) => Benchmark::Tatc,
        }
    }
    /// Its id.
    pub fn id(&self) -> &str {
        match self {
            Instance::Edh(i, _) => &i.id,
            Instance::Tfd(i) => &i.id,
            Instance::Tatc(i) => &i.id,
        }
    }
    /// Its task.
    pub fn task(&self) -> &TaskSpec {
        match self {
            Instance::Edh(i, _) => &i.task,
            Instance::Tfd(i) => &i.task,
            Instance::Tatc(i) => &i.task,
        }
    }
    /// The reference length L*.
    pub fn ref_len(&self) -> u32 {
        match self {
            Instance::Edh(i, _) => i.ref_len(),
            Instance::Tfd(i) => i.ref_len,
            Instance::Tatc(i) => i.ref_len,
        }
    }
    /// The dialog the agent starts with (EDH: the history's; TfD: all; TATC: none).
    pub fn dialog(&self) -> &[Utterance] {
        match self {
            Instance::Edh(i, _) => &i.dialog_history,
            Instance::Tfd(i) => &i.dialog,
            Instance::Tatc(_) => &[],
        }
    }
    /// The history's subgoals (EDH; empty otherwise).
    pub fn history_subgoals(&self) -> &[Subgoal] {
        match self {
            Instance::Edh(i, _) => &i.history_subgoals,
            _ => &[],
        }
    }
    /// The reference's future subgoals (privileged: for ground-truth ablations).
    pub fn future_subgoals(&self) -> &[Subgoal] {
        match self {
            Instance::Edh(i, _) => &i.future_subgoals,
            Instance::Tfd(i) => &i.future_subgoals,
            Instance::Tatc(_) => &[],
        }
    }
}

/// The EDH history as replayed: the step results and, when asked for, the frame
/// the follower saw before each action. Empty for TfD and TATC.
#[derive(Clone, Debug, Default)]
pub struct History {
    /// Step results of the history actions, in order.
    pub results: Vec<StepResult>,
    /// The frame before each history action (when frames were asked for).
    pub frames: Vec<Frame>,
}

impl History {
    /// The history as the follower saw it: action, success and the class acted on
    /// (looked up in `world`; object ids are never reused, so any later world of
    /// the episode names the same classes).
    pub fn records(&self, world: &World) -> Vec<ActionRecord> {
        self.results
            .iter()
            .map(|r| ActionRecord {
                kind: r.action.kind,
                success: r.success,
                target: r
                    .target
                    .and_then(|t| world.objects.get(t.index()))
                    .map(|o| o.kind),
            })
            .collect()
    }
}

fn task_of(id: &str, spec: &TaskSpec) -> Result<Task, EpisodeError> {
    Task::new(&spec.family, &spec.params)
        .map_err(|e| EpisodeError::Task(format!("instance {id}: {e}")))
}

fn sim_of(id: &str, floorplan: u32, seed: u64) -> Result<Sim, EpisodeError> {
    Sim::new(floorplan, seed).map_err(|e| EpisodeError::Floorplan(format!("instance {id}: {e}")))
}

impl Episode {
    /// The episode of a benchmark instance under `cfg`: EDH replays the game's
    /// history first (checking every recorded outcome; with `frames`, the frame
    /// before each history action is kept at the config's resolution). Returns the
    /// episode and the history.
    pub fn of_instance(
        cfg: EnvConfig,
        inst: &Instance,
        frames: bool,
    ) -> Result<(Episode, History), EpisodeError> {
        cfg.validate()?;
        let id = inst.id();
        let task = task_of(id, inst.task())?;
        let mut history = History::default();
        let (sim, goal) = match inst {
            Instance::Edh(e, game) => {
                if e.game != game.id {
                    return Err(EpisodeError::WrongGame {
                        id: e.id.clone(),
                        want: e.game.clone(),
                        got: game.id.clone(),
                    });
                }
                let mut sim = sim_of(id, game.floorplan, game.seed)?;
                let (w, h) = (cfg.width, cfg.height);
                let seen = &mut history.frames;
                history.results = game
                    .replay_on(&mut sim, e.start as usize, |s| {
                        if frames {
                            seen.push(crate::render::render(s.world(), &s.camera(w, h)));
                        }
                    })
                    .map_err(|err| EpisodeError::History(e.id.clone(), Box::new(err)))?;
                sim.restart_counters();
                (sim, Goal::Edh(task, e.expected.clone()))
            }
            Instance::Tfd(t) => (sim_of(id, t.floorplan, t.seed)?, Goal::Task(task)),
            Instance::Tatc(t) => (sim_of(id, t.floorplan, t.seed)?, Goal::Task(task)),
        };
        let seed = sim.world().seed;
        let start = Start {
            sim,
            goal,
            dialog: inst.dialog().to_vec(),
            generated: false,
        };
        let mut ep = Episode::assemble(cfg, start, seed);
        ep.instance = Some((inst.benchmark(), id.to_string()));
        ep.ref_len = inst.ref_len();
        Ok((ep, history))
    }
}
