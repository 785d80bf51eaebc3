//! TATC instances (docs/teach-rules.md section 8): a home and a task, played by two of
//! our agents, a commander who knows the task and has the oracle calls, and a
//! follower who acts. An instance carries no dialog and no actions: only what
//! both agents start from, the reference length of the game it came from (L*,
//! for the path-length weight) and the goal conditions at the start (TATC GC is
//! (final satisfied - initial satisfied) / (total - initial satisfied)).

use super::edh::TfdInstance;
use super::game::TaskSpec;
use serde::{Deserialize, Serialize};

/// One TATC instance.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct TatcInstance {
    /// `<game id>.tatc`.
    pub id: String,
    /// The game it comes from.
    pub game: String,
    /// Floorplan id.
    pub floorplan: u32,
    /// Scene seed.
    pub seed: u64,
    /// The task the commander knows.
    pub task: TaskSpec,
    /// Reference length L*: the recorded game's follower actions.
    pub ref_len: u32,
    /// Goal conditions (satisfied, total) at the start.
    pub init_gc: (u32, u32),
}

impl TatcInstance {
    /// The TATC instance of the game a TfD instance was cut from.
    pub fn from_tfd(tfd: &TfdInstance) -> TatcInstance {
        TatcInstance {
            id: format!("{}.tatc", tfd.game),
            game: tfd.game.clone(),
            floorplan: tfd.floorplan,
            seed: tfd.seed,
            task: tfd.task.clone(),
            ref_len: tfd.ref_len,
            init_gc: tfd.init_gc,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::benchmark::generate::generate_game;
    use crate::expert::Mode;
    use crate::sim::Sim;
    use crate::task::Task;

    #[test]
    fn a_tatc_instance_starts_from_the_games_home_and_task() {
        let g = generate_game("valid_unseen-00000", 25, 3, "Water Plant", Mode::Shortest)
            .or_else(|_| generate_game("valid_unseen-00000", 1, 3, "Coffee", Mode::Shortest))
            .expect("a game");
        let t = TatcInstance::from_tfd(&g.tfd);
        assert_eq!(t.id, format!("{}.tatc", g.game.id));
        assert_eq!((t.floorplan, t.seed), (g.game.floorplan, g.game.seed));
        assert_eq!(t.task, g.game.task);
        assert_eq!(t.ref_len as usize, g.game.actions.len());
        let task = Task::new(&t.task.family, &t.task.params).unwrap();
        let sim = Sim::new(t.floorplan, t.seed).unwrap();
        assert_eq!(task.goal_conditions(sim.world()), t.init_gc);
        assert!(t.init_gc.0 < t.init_gc.1);
        let json = serde_json::to_string(&t).unwrap();
        assert_eq!(serde_json::from_str::<TatcInstance>(&json).unwrap(), t);
    }
}
