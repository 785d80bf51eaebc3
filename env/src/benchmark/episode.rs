//! Running one benchmark instance (EDH, TfD or TATC) and scoring it with the
//! metrics of TEACH_FACTS section 5.
//!
//! An [`Episode`] owns the simulator positioned where the agent starts: for EDH
//! the game's history actions are replayed first (checked against their recorded
//! outcomes), then the step and failure counters restart, so the agent has its
//! own 1000-step / 30-failure budget. The agent's actions go through
//! [`Episode::step`]; [`Episode::result`] gives the [`InstanceResult`] at any
//! time.
//!
//! Goal conditions: TfD and TATC count the task's goal conditions (initial
//! counts from the instance's start). EDH counts its expected state changes: an
//! expectation "count of class C with property P rises from s to c" is c - s
//! conditions, of which min(now - s, c - s) are satisfied; success is all of them
//! ([`super::edh::judge`]). Path length L counts the agent's actions except Stop
//! and Text (the reference L* has neither).

use super::edh::{EdhInstance, Expectation, TfdInstance};
use super::game::{Game, ReplayError};
use super::tatc::TatcInstance;
use crate::action::{Action, ActionKind};
use crate::sim::{Sim, SimError, StepResult};
use crate::task::{InstanceResult, Task, TaskError};

/// Which benchmark an episode belongs to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Benchmark {
    /// Execution from dialog history.
    Edh,
    /// Trajectory from dialog.
    Tfd,
    /// Two-agent task completion.
    Tatc,
}

/// Why an episode could not start.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum EpisodeError {
    /// The instance's task is not a valid task (the error's text).
    #[error("instance {0}: {1}")]
    Task(String, String),
    /// The home could not be built.
    #[error("instance {0}: {1}")]
    Sim(String, SimError),
    /// The EDH history did not replay.
    #[error("instance {0}: history: {1}")]
    History(String, Box<ReplayError>),
    /// The game given is not the instance's game.
    #[error("instance {id}: belongs to game {want}, got game {got}")]
    WrongGame {
        /// Instance id.
        id: String,
        /// Its game.
        want: String,
        /// The game given.
        got: String,
    },
}

/// One running benchmark instance.
#[derive(Clone, Debug)]
pub struct Episode {
    /// Its benchmark.
    pub benchmark: Benchmark,
    /// The instance id.
    pub id: String,
    sim: Sim,
    task: Task,
    expected: Vec<Expectation>,
    init: (u32, u32),
    ref_len: u32,
    path_len: u32,
}

fn task_of(id: &str, spec: &super::game::TaskSpec) -> Result<Task, EpisodeError> {
    Task::new(&spec.family, &spec.params)
        .map_err(|e: TaskError| EpisodeError::Task(id.to_string(), e.to_string()))
}

fn sim_of(id: &str, floorplan: u32, seed: u64) -> Result<Sim, EpisodeError> {
    Sim::new(floorplan, seed).map_err(|e| EpisodeError::Sim(id.to_string(), e))
}

/// Replays the first `n` actions of `game` from its initial state, checking every outcome.
pub fn replay_prefix(game: &Game, n: usize) -> Result<(Sim, Vec<StepResult>), ReplayError> {
    let mut sim =
        Sim::new(game.floorplan, game.seed).map_err(|e| ReplayError::Sim(game.id.clone(), e))?;
    let results = game.replay_on(&mut sim, n, |_| {})?;
    Ok((sim, results))
}

impl Episode {
    /// An EDH episode: `game` is the instance's game; its first `inst.start`
    /// actions are replayed. Also returns the history's step results.
    pub fn edh(
        inst: &EdhInstance,
        game: &Game,
    ) -> Result<(Episode, Vec<StepResult>), EpisodeError> {
        if inst.game != game.id {
            return Err(EpisodeError::WrongGame {
                id: inst.id.clone(),
                want: inst.game.clone(),
                got: game.id.clone(),
            });
        }
        let task = task_of(&inst.id, &inst.task)?;
        let (mut sim, history) = replay_prefix(game, inst.start as usize)
            .map_err(|e| EpisodeError::History(inst.id.clone(), Box::new(e)))?;
        sim.restart_counters();
        let init = super::edh::conditions(sim.world(), &inst.expected);
        let ep = Episode {
            benchmark: Benchmark::Edh,
            id: inst.id.clone(),
            sim,
            task,
            expected: inst.expected.clone(),
            init,
            ref_len: inst.ref_len(),
            path_len: 0,
        };
        Ok((ep, history))
    }

    /// A TfD episode from the initial state.
    pub fn tfd(inst: &TfdInstance) -> Result<Episode, EpisodeError> {
        Self::fresh(
            Benchmark::Tfd,
            &inst.id,
            inst.floorplan,
            inst.seed,
            &inst.task,
            inst.ref_len,
        )
    }

    /// A TATC episode from the initial state.
    pub fn tatc(inst: &TatcInstance) -> Result<Episode, EpisodeError> {
        Self::fresh(
            Benchmark::Tatc,
            &inst.id,
            inst.floorplan,
            inst.seed,
            &inst.task,
            inst.ref_len,
        )
    }

    fn fresh(
        benchmark: Benchmark,
        id: &str,
        floorplan: u32,
        seed: u64,
        spec: &super::game::TaskSpec,
        ref_len: u32,
    ) -> Result<Episode, EpisodeError> {
        let task = task_of(id, spec)?;
        let sim = sim_of(id, floorplan, seed)?;
        let init = task.goal_conditions(sim.world());
        Ok(Episode {
            benchmark,
            id: id.to_string(),
            sim,
            task,
            expected: Vec::new(),
            init,
            ref_len,
            path_len: 0,
        })
    }

    /// The simulator (for rendering and the commander's oracle calls).
    pub fn sim(&self) -> &Sim {
        &self.sim
    }

    /// The task of the game.
    pub fn task(&self) -> &Task {
        &self.task
    }

    /// The EDH expectations (empty for TfD and TATC).
    pub fn expected(&self) -> &[Expectation] {
        &self.expected
    }

    /// The agent takes one action.
    pub fn step(&mut self, action: Action) -> StepResult {
        if !self.sim.done() && !matches!(action.kind, ActionKind::Stop | ActionKind::Text) {
            self.path_len += 1;
        }
        self.sim.step(action)
    }

    /// Whether the episode is over (Stop, 1000 steps or 30 failures).
    pub fn done(&self) -> bool {
        self.sim.done()
    }

    /// Goal conditions (satisfied, total) now.
    pub fn conditions(&self) -> (u32, u32) {
        match self.benchmark {
            Benchmark::Edh => super::edh::conditions(self.sim.world(), &self.expected),
            Benchmark::Tfd | Benchmark::Tatc => self.task.goal_conditions(self.sim.world()),
        }
    }

    /// Goal conditions (satisfied, total) at the start.
    pub fn initial_conditions(&self) -> (u32, u32) {
        self.init
    }

    /// Whether the instance is solved now.
    pub fn success(&self) -> bool {
        match self.benchmark {
            Benchmark::Edh => super::edh::judge(self.sim.world(), &self.expected),
            Benchmark::Tfd | Benchmark::Tatc => self.task.is_satisfied(self.sim.world()),
        }
    }

    /// The agent's path length L so far.
    pub fn path_len(&self) -> u32 {
        self.path_len
    }

    /// The reference length L*.
    pub fn ref_len(&self) -> u32 {
        self.ref_len
    }

    /// The metrics of the episode as it stands.
    pub fn result(&self) -> InstanceResult {
        let (final_sat, final_total) = self.conditions();
        InstanceResult {
            success: self.success(),
            init_sat: self.init.0,
            init_total: self.init.1,
            final_sat,
            final_total,
            path_len: self.path_len,
            ref_len: self.ref_len,
            crashed: false,
        }
    }
}

#[cfg(test)]
mod tests;
