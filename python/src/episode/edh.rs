//! EDH episodes: a recorded game replayed up to the segment's start, then the
//! agent's own episode (counters at zero) judged by the segment's expected state
//! changes (TEACh's EDH rule, by object type).
//!
//! Invariants: the history must replay to its recorded outcomes (else the
//! instance is refused, `Game::replay_on`); goal conditions of an EDH goal are
//! `benchmark::edh::conditions` of the segment's expectations.

use super::{EnvError, Episode, Goal};
use hearth_env::benchmark::edh::EdhInstance;
use hearth_env::benchmark::game::Game;
use hearth_env::render::{self, Frame};
use hearth_env::task::Task;
use hearth_env::StepResult;

pub use hearth_env::benchmark::edh::conditions;

impl Episode {
    /// Replays `game`'s actions before `inst.start` (checking their recorded
    /// outcomes), then starts the agent's episode with the EDH goal. Returns the
    /// history's results and, when `frames`, the frame seen before each action.
    pub fn start_edh(
        &mut self,
        inst: &EdhInstance,
        game: &Game,
        frames: bool,
    ) -> Result<(Vec<StepResult>, Vec<Frame>), EnvError> {
        if inst.game != game.id {
            return Err(EnvError::Option(format!(
                "instance {} belongs to game {}, not {}",
                inst.id, inst.game, game.id
            )));
        }
        let task = Task::new(&inst.task.family, &inst.task.params)
            .map_err(|e| EnvError::Task(e.to_string()))?;
        let mut seen = Vec::new();
        let (w, h) = (self.cfg.width, self.cfg.height);
        let out = game
            .replay_on(&mut self.sim, inst.start as usize, |sim| {
                if frames {
                    seen.push(render::render(sim.world(), &sim.camera(w, h)));
                }
            })
            .map_err(|e| EnvError::Option(format!("instance {}: history: {e}", inst.id)))?;
        self.sim.restart_counters();
        self.goal = Goal::Edh(task, inst.expected.clone());
        self.start();
        Ok((out, seen))
    }
}
