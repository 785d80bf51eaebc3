//! Game records: everything needed to reproduce one commander/follower session
//! bit for bit, stored as versioned JSON.
//!
//! A game names its home (floorplan id + scene seed), its task (TEACh family and
//! parameters, as strings), the dialog with the action index at which each
//! utterance was said, the follower's actions with their points and recorded
//! outcomes, the commander's oracle calls, and a hash of the final world state.
//! Frames are never stored: replay regenerates them. [`Game::replay`] re-runs the
//! actions from the initial state and checks every outcome and the final hash.

use crate::action::{Action, ActionKind, Failure};
use crate::sim::{Sim, SimError, StepResult};
use crate::world::{ObjectId, World};
use serde::{Deserialize, Serialize};

pub use crate::dialog::{Speaker, Utterance};

/// Version of the game record format; bumped on any incompatible change.
pub const GAME_FORMAT_VERSION: u32 = 2;

/// One follower action and its recorded outcome.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ActionEntry {
    /// Stable action id (`ActionKind::id`).
    pub action: u8,
    /// Image point x (column / width).
    pub x: f32,
    /// Image point y (row / height).
    pub y: f32,
    /// Whether it succeeded.
    pub success: bool,
    /// Why it failed.
    pub failure: Option<Failure>,
    /// The object it acted on.
    pub target: Option<ObjectId>,
}

/// A commander oracle call and when it was made.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct CommanderCall {
    /// `ProgressCheck`, `SelectOid` or `SearchObject`.
    pub call: String,
    /// Its argument (object id or name), if any.
    pub arg: Option<String>,
    /// Index of the first follower action after it.
    pub at: u32,
}

/// The task of a game, as TEACh writes it.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct TaskSpec {
    /// TEACh's family name, e.g. "N Slices Of X In Y".
    pub family: String,
    /// Parameters in TEACh's order, as strings.
    pub params: Vec<String>,
}

/// A whole game.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Game {
    /// Record format version ([`GAME_FORMAT_VERSION`]).
    pub format: u32,
    /// Unique id within its dataset.
    pub id: String,
    /// Floorplan id.
    pub floorplan: u32,
    /// Scene seed (object placement and initial states).
    pub seed: u64,
    /// The task.
    pub task: TaskSpec,
    /// The dialog in order.
    pub dialog: Vec<Utterance>,
    /// The follower's actions in order.
    pub actions: Vec<ActionEntry>,
    /// The commander's oracle calls in order.
    pub commander: Vec<CommanderCall>,
    /// `state_hash` of the world after the last action.
    pub final_state: String,
}

/// Why a game could not be replayed exactly.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ReplayError {
    /// The record is of another format version.
    #[error("game {id}: format version {found}, this build reads version {expected}")]
    Version {
        /// Game id.
        id: String,
        /// Version in the record.
        found: u32,
        /// Version this build reads.
        expected: u32,
    },
    /// The home could not be built.
    #[error("game {0}: {1}")]
    Sim(String, SimError),
    /// An action id or point in the record is invalid.
    #[error("game {id}: action {index} is invalid: {error}")]
    BadAction {
        /// Game id.
        id: String,
        /// Action index.
        index: usize,
        /// What was wrong.
        error: SimError,
    },
    /// A replayed outcome differs from the recorded one.
    #[error("game {id}: action {index} ({action}) replayed as {got}, recorded as {recorded}")]
    Diverged {
        /// Game id.
        id: String,
        /// Action index.
        index: usize,
        /// The action's name.
        action: &'static str,
        /// Replayed outcome.
        got: String,
        /// Recorded outcome.
        recorded: String,
    },
    /// The final state differs.
    #[error("game {id}: final state {got} differs from the recorded {recorded}")]
    FinalState {
        /// Game id.
        id: String,
        /// Replayed hash.
        got: String,
        /// Recorded hash.
        recorded: String,
    },
}

/// A 64-bit FNV-1a hash of the world's bytes, as 16 hex digits (stable across
/// runs and machines; a fingerprint for replay checks, not a security hash).
pub fn state_hash(world: &World) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in world.to_bytes() {
        h ^= b as u64;
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    format!("{h:016x}")
}

fn outcome(success: bool, failure: Option<Failure>, target: Option<ObjectId>) -> String {
    match (success, failure) {
        (true, _) => format!("success on {target:?}"),
        (false, f) => format!("failure {} on {target:?}", f.map_or("?", |f| f.code())),
    }
}

/// Records a game while it is played.
#[derive(Debug)]
pub struct Recorder {
    game: Game,
}

impl Recorder {
    /// Starts a record of a game in (floorplan, seed) with a task.
    pub fn new(id: impl Into<String>, floorplan: u32, seed: u64, task: TaskSpec) -> Recorder {
        Recorder {
            game: Game {
                format: GAME_FORMAT_VERSION,
                id: id.into(),
                floorplan,
                seed,
                task,
                dialog: Vec::new(),
                actions: Vec::new(),
                commander: Vec::new(),
                final_state: String::new(),
            },
        }
    }
    /// Takes an action in `sim` and records it with its outcome.
    pub fn step(&mut self, sim: &mut Sim, action: Action) -> StepResult {
        let r = sim.step(action);
        self.push(&r);
        r
    }
    /// Records a step that was already taken on the game's simulator (by an expert
    /// or an agent that calls `Sim::step` itself).
    pub fn push(&mut self, r: &StepResult) {
        self.game.actions.push(ActionEntry {
            action: r.action.kind.id(),
            x: r.action.point[0],
            y: r.action.point[1],
            success: r.success,
            failure: r.failure,
            target: r.target,
        });
    }
    /// Records an utterance said now.
    pub fn say(&mut self, speaker: Speaker, text: impl Into<String>) {
        let at = self.game.actions.len() as u32;
        self.game.dialog.push(Utterance {
            speaker,
            text: text.into(),
            at,
        });
    }
    /// Records a commander call made now.
    pub fn call(&mut self, call: impl Into<String>, arg: Option<String>) {
        let at = self.game.actions.len() as u32;
        self.game.commander.push(CommanderCall {
            call: call.into(),
            arg,
            at,
        });
    }
    /// Finishes the record with the final state of `sim`.
    pub fn finish(mut self, sim: &Sim) -> Game {
        self.game.final_state = state_hash(sim.world());
        self.game
    }
}

impl Game {
    /// Replays the game from its initial state, checking every recorded outcome and
    /// the final state; returns the final simulator and the step results.
    pub fn replay(&self) -> Result<(Sim, Vec<StepResult>), ReplayError> {
        if self.format != GAME_FORMAT_VERSION {
            return Err(ReplayError::Version {
                id: self.id.clone(),
                found: self.format,
                expected: GAME_FORMAT_VERSION,
            });
        }
        let mut sim = Sim::new(self.floorplan, self.seed)
            .map_err(|e| ReplayError::Sim(self.id.clone(), e))?;
        let results = self.replay_on(&mut sim, self.actions.len(), |_| {})?;
        let got = state_hash(sim.world());
        if got != self.final_state {
            return Err(ReplayError::FinalState {
                id: self.id.clone(),
                got,
                recorded: self.final_state.clone(),
            });
        }
        Ok((sim, results))
    }

    /// Steps the first `n` recorded actions on `sim` (which must be at the game's
    /// initial state, or where an earlier call left it), checking every outcome;
    /// `before` sees the simulator before each action (e.g. to render the frame
    /// the follower saw). Returns the step results.
    pub fn replay_on(
        &self,
        sim: &mut Sim,
        n: usize,
        mut before: impl FnMut(&Sim),
    ) -> Result<Vec<StepResult>, ReplayError> {
        let mut results = Vec::with_capacity(n.min(self.actions.len()));
        for (index, a) in self.actions.iter().take(n).enumerate() {
            let action = Sim::decode_action(a.action as i64, a.x, a.y).map_err(|error| {
                ReplayError::BadAction {
                    id: self.id.clone(),
                    index,
                    error,
                }
            })?;
            before(sim);
            let r = sim.step(action);
            if (r.success, r.failure, r.target) != (a.success, a.failure, a.target) {
                return Err(ReplayError::Diverged {
                    id: self.id.clone(),
                    index,
                    action: ActionKind::from_id(a.action).map_or("?", |k| k.name()),
                    got: outcome(r.success, r.failure, r.target),
                    recorded: outcome(a.success, a.failure, a.target),
                });
            }
            results.push(r);
        }
        Ok(results)
    }

    /// The record as one line of JSON.
    pub fn to_json(&self) -> String {
        // A struct of strings, numbers and Vecs always serialises.
        serde_json::to_string(self).unwrap_or_default()
    }

    /// Parses a record written by [`Game::to_json`].
    pub fn from_json(s: &str) -> Result<Game, serde_json::Error> {
        serde_json::from_str(s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn play(floorplan: u32, seed: u64, n: usize) -> Game {
        let task = TaskSpec {
            family: "Coffee".into(),
            params: vec![],
        };
        let mut rec = Recorder::new(format!("g{floorplan}-{seed}"), floorplan, seed, task);
        let mut sim = Sim::new(floorplan, seed).unwrap();
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        rec.say(Speaker::Commander, "hi, we need a coffee");
        for i in 0..n {
            let kind = ActionKind::from_id(rng.random_range(1..17)).unwrap();
            rec.step(
                &mut sim,
                Action::at(kind, rng.random_range(0.0..1.0), rng.random_range(0.3..1.0)),
            );
            if i == n / 2 {
                rec.call("ProgressCheck", None);
                rec.say(Speaker::Follower, "ok, what next?");
            }
        }
        rec.finish(&sim)
    }

    #[test]
    fn a_recorded_game_replays_exactly_through_json() {
        for (fp, seed) in [(1, 3), (210, 4), (322, 5), (411, 6)] {
            let g = play(fp, seed, 300);
            let back = Game::from_json(&g.to_json()).unwrap();
            assert_eq!(back, g);
            let (sim, results) = back.replay().unwrap();
            assert_eq!(results.len(), 300);
            assert_eq!(state_hash(sim.world()), g.final_state);
            assert_eq!(g.dialog[1].at, 151);
            assert_eq!(g.commander[0].at, 151);
        }
    }

    #[test]
    fn tampered_records_are_refused_with_the_step_named() {
        let g = play(5, 9, 120);
        let mut bad = g.clone();
        let i = bad.actions.iter().position(|a| !a.success).unwrap();
        bad.actions[i].success = true;
        bad.actions[i].failure = None;
        match bad.replay() {
            Err(ReplayError::Diverged { index, .. }) => assert_eq!(index, i),
            other => panic!("{other:?}"),
        }
        let mut bad = g.clone();
        bad.final_state = "0000000000000000".into();
        assert!(matches!(bad.replay(), Err(ReplayError::FinalState { .. })));
        let mut bad = g.clone();
        bad.format = 99;
        assert!(bad
            .replay()
            .unwrap_err()
            .to_string()
            .contains("format version 99"));
        let mut bad = g;
        bad.floorplan = 31;
        assert!(bad
            .replay()
            .unwrap_err()
            .to_string()
            .contains("unknown floorplan 31"));
    }
}
