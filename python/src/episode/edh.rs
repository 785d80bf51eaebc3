//! EDH episodes: a recorded game replayed up to the segment's start, then the
//! agent's own episode (counters at zero) judged by the segment's expected state
//! changes (TEACh's EDH rule, by object type).
//!
//! Invariants: the history must replay to its recorded outcomes (else the
//! instance is refused); goal conditions of an EDH goal are the expectations'
//! units: an expectation "count of C with P rises from s to c" is c - s
//! conditions, min(now - s, c - s) of them satisfied.

use super::{EnvError, Episode, Goal};
use hearth_env::benchmark::edh::{count, EdhInstance, Expectation};
use hearth_env::benchmark::game::Game;
use hearth_env::render::{self, Frame};
use hearth_env::task::Task;
use hearth_env::{Sim, StepResult, World};

/// (satisfied, total) expectation units in `w`.
pub fn conditions(w: &World, expected: &[Expectation]) -> (u32, u32) {
    expected.iter().fold((0, 0), |(s, t), e| {
        let need = e.count.saturating_sub(e.start);
        let got = count(w, e.class, e.property)
            .saturating_sub(e.start)
            .min(need);
        (s + got, t + need)
    })
}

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
        let mut out = Vec::new();
        let mut seen = Vec::new();
        for (i, a) in game.actions.iter().take(inst.start as usize).enumerate() {
            let action = Sim::decode_action(a.action as i64, a.x, a.y).map_err(EnvError::Action)?;
            if frames {
                let cam = self.sim.camera(self.cfg.width, self.cfg.height);
                seen.push(render::render(self.sim.world(), &cam));
            }
            let r = self.sim.step(action);
            if (r.success, r.failure, r.target) != (a.success, a.failure, a.target) {
                return Err(EnvError::Option(format!(
                    "instance {}: history action {i} replayed as {:?}, recorded as {:?}",
                    inst.id,
                    (r.success, r.failure),
                    (a.success, a.failure)
                )));
            }
            out.push(r);
        }
        self.sim.restart_counters();
        self.goal = Goal::Edh(task, inst.expected.clone());
        self.start();
        Ok((out, seen))
    }
}
