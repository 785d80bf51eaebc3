//! EDH and TfD instances cut from game records.
//!
//! EDH (Execution from Dialog History): a segment of a game that starts right
//! after a dialog act and ends at a later one. Segments between consecutive
//! dialog acts that contain no successful object interaction are merged with the
//! next one. Each instance carries the dialog and action history, history and
//! future subgoals, the state changes that judge success and the goal-condition
//! counts at its start. TfD (Trajectory from Dialog) is the whole game.
//!
//! EDH judging is TEACh's: every object that changed in the reference segment
//! gives (its type, the property, the new value); equal triples are counted,
//! and the segment is solved when, for each triple, at least that many objects
//! of the type have that value at the end ([`Expectation`]). Each such object
//! carries 2 goal conditions (type and property; a slice that was cut carries
//! only its type), judged with the task checker's rules, so any objects of the
//! right type count, whoever changed them. Only changes that contribute to the
//! game's task are kept ([`contributes`]); a segment without one, or whose
//! expectations already hold at its start, is no instance.
//!
//! Files: `expect.rs` (what a segment is judged by: [`Change`], [`Expectation`],
//! their check and their TEACh forms), `changes.rs` (the changes between two
//! worlds and which of them a task gains from), this file (instances and
//! cutting).

mod changes;
mod expect;
#[cfg(test)]
mod tests;

pub use changes::{changes, contributes, expectations};
pub use expect::{conditions, definition, judge, report, teach_state_changes, Change, Expectation};

use super::game::{Game, ReplayError, TaskSpec, Utterance};
use crate::subgoal::{extract, ActionRecord, Subgoal};
use crate::task::Task;
use crate::world::World;
use serde::{Deserialize, Serialize};
use std::collections::BTreeSet;

/// One EDH instance.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct EdhInstance {
    /// `<game id>.edh<k>`.
    pub id: String,
    /// The game it was cut from.
    pub game: String,
    /// Floorplan id.
    pub floorplan: u32,
    /// Scene seed.
    pub seed: u64,
    /// The game's task.
    pub task: TaskSpec,
    /// First action of the segment (the history is `actions[..start]`).
    pub start: u32,
    /// One past the last action of the reference segment.
    pub end: u32,
    /// Dialog said before `start` (the history the agent reads).
    pub dialog_history: Vec<Utterance>,
    /// Subgoals of the history actions.
    pub history_subgoals: Vec<Subgoal>,
    /// Subgoals of the reference segment.
    pub future_subgoals: Vec<Subgoal>,
    /// The state changes that judge success.
    pub expected: Vec<Expectation>,
    /// EDH goal conditions (satisfied, total) of `expected` at `start`.
    pub expected_init: (u32, u32),
    /// Task goal conditions (satisfied, total) at `start`.
    pub init_gc: (u32, u32),
    /// Task goal conditions (satisfied, total) at `end` of the reference.
    pub final_gc: (u32, u32),
}

impl EdhInstance {
    /// The reference length L* (actions in the segment).
    pub fn ref_len(&self) -> u32 {
        self.end - self.start
    }
}

/// The TfD instance of a game: the whole dialog, the initial state, no actions.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TfdInstance {
    /// `<game id>.tfd`.
    pub id: String,
    /// The game.
    pub game: String,
    /// Floorplan id.
    pub floorplan: u32,
    /// Scene seed.
    pub seed: u64,
    /// The task (success = all its goal conditions).
    pub task: TaskSpec,
    /// The whole dialog.
    pub dialog: Vec<Utterance>,
    /// Subgoals of the whole reference trajectory.
    pub future_subgoals: Vec<Subgoal>,
    /// Reference length L*.
    pub ref_len: u32,
    /// Goal conditions at the start and at the end of the reference.
    pub init_gc: (u32, u32),
    /// Goal conditions at the end of the reference.
    pub final_gc: (u32, u32),
}

/// Cuts a game into its EDH instances and its TfD instance (replaying it once).
pub fn cut(game: &Game, task: &Task) -> Result<(Vec<EdhInstance>, TfdInstance), ReplayError> {
    let mut sim = crate::Sim::new(game.floorplan, game.seed)
        .map_err(|e| ReplayError::Sim(game.id.clone(), e))?;
    let n = game.actions.len();
    let mut worlds: Vec<Option<World>> = vec![None; n + 1];
    let mut bounds: BTreeSet<usize> = game.dialog.iter().map(|u| (u.at as usize).min(n)).collect();
    bounds.insert(n);
    let mut records = Vec::with_capacity(n);
    for (i, slot) in worlds.iter_mut().enumerate() {
        if bounds.contains(&i) || i == 0 {
            *slot = Some(sim.world().clone());
        }
        if i == n {
            break;
        }
        let a = &game.actions[i];
        let action = crate::Sim::decode_action(a.action as i64, a.x, a.y).map_err(|error| {
            ReplayError::BadAction {
                id: game.id.clone(),
                index: i,
                error,
            }
        })?;
        let target = a.target.map(|t| sim.world().obj(t).kind);
        let r = sim.step(action);
        if (r.success, r.failure, r.target) != (a.success, a.failure, a.target) {
            return Err(ReplayError::Diverged {
                id: game.id.clone(),
                index: i,
                action: action.kind.name(),
                got: format!("{:?}", (r.success, r.failure, r.target)),
                recorded: format!("{:?}", (a.success, a.failure, a.target)),
            });
        }
        records.push(ActionRecord {
            kind: action.kind,
            success: r.success,
            target,
        });
    }
    let world_at = |i: usize| {
        worlds[i]
            .as_ref()
            .expect("snapshots are taken at every boundary")
    };
    let bounds: Vec<usize> = bounds.into_iter().collect();
    let mut edh = Vec::new();
    let mut k = 0;
    while k + 1 < bounds.len() {
        let start = bounds[k];
        // Extend to the next boundary until the segment holds a successful interaction.
        let mut j = k + 1;
        while j + 1 < bounds.len()
            && !records[start..bounds[j]]
                .iter()
                .any(|r| r.success && r.kind.is_interaction())
        {
            j += 1;
        }
        let end = bounds[j];
        let seg = &records[start..end];
        if seg.iter().any(|r| r.success && r.kind.is_interaction()) {
            let (a, b) = (world_at(start), world_at(end));
            let expected = expectations(a, b, task.definition());
            // A segment whose expectations already hold where it starts would be
            // solved by stopping at once: no instance.
            if !expected.is_empty() && !judge(a, &expected) {
                edh.push(EdhInstance {
                    id: format!("{}.edh{}", game.id, edh.len()),
                    game: game.id.clone(),
                    floorplan: game.floorplan,
                    seed: game.seed,
                    task: game.task.clone(),
                    start: start as u32,
                    end: end as u32,
                    dialog_history: game
                        .dialog
                        .iter()
                        .filter(|u| (u.at as usize) <= start)
                        .cloned()
                        .collect(),
                    history_subgoals: extract(&records[..start]),
                    future_subgoals: extract(seg),
                    expected_init: conditions(a, &expected),
                    expected,
                    init_gc: task.goal_conditions(a),
                    final_gc: task.goal_conditions(b),
                });
            }
        }
        k = j;
    }
    let tfd = TfdInstance {
        id: format!("{}.tfd", game.id),
        game: game.id.clone(),
        floorplan: game.floorplan,
        seed: game.seed,
        task: game.task.clone(),
        dialog: game.dialog.clone(),
        future_subgoals: extract(&records),
        ref_len: n as u32,
        init_gc: task.goal_conditions(world_at(0)),
        final_gc: task.goal_conditions(world_at(n)),
    };
    Ok((edh, tfd))
}
