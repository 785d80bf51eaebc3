//! [`Goal`]: what an episode is judged by. A TEACh [`Task`] (Household, TfD,
//! TATC), the Pickup curriculum, or an EDH segment (the game's task, judged by
//! the reference segment's expected state changes, counted by object type).
//!
//! Invariant: goals judge only through [`Task::goal_conditions`],
//! [`Task::is_satisfied`], [`edh::conditions`] and [`edh::judge`]; counts are
//! passed on as they are (satisfied may exceed total; nothing here assumes it
//! cannot).

use crate::benchmark::edh::{self, Expectation};
use crate::catalog::ObjectType;
use crate::task::Task;
use crate::world::World;

/// The family name of the Pickup curriculum goal.
pub const PICKUP_FAMILY: &str = "Pickup";

/// What an episode is judged by.
#[derive(Clone, Debug, PartialEq)]
pub enum Goal {
    /// A TEACh task: its goal conditions.
    Task(Task),
    /// Hold an object (any pickupable); the type is the one the agent faces.
    Pickup(ObjectType),
    /// An EDH segment: the game's task, judged by the segment's expectations.
    Edh(Task, Vec<Expectation>),
}

impl Goal {
    /// (satisfied, total) goal conditions in `w`.
    pub fn conditions(&self, w: &World) -> (u32, u32) {
        match self {
            Goal::Task(t) => t.goal_conditions(w),
            Goal::Pickup(_) => (u32::from(w.agent.held.is_some()), 1),
            Goal::Edh(_, ex) => edh::conditions(w, ex),
        }
    }

    /// (satisfied, total) goal conditions in `w` and whether the goal is met,
    /// from one check.
    pub fn judge(&self, w: &World) -> ((u32, u32), bool) {
        match self {
            Goal::Task(t) => {
                let r = t.check(w);
                ((r.satisfied, r.total), r.success)
            }
            Goal::Pickup(_) => (self.conditions(w), self.is_met(w)),
            Goal::Edh(_, ex) => {
                let r = edh::report(w, ex);
                ((r.satisfied, r.total), r.success)
            }
        }
    }

    /// Whether the goal is met in `w`.
    pub fn is_met(&self, w: &World) -> bool {
        match self {
            Goal::Task(t) => t.is_satisfied(w),
            Goal::Pickup(_) => w.agent.held.is_some(),
            Goal::Edh(_, ex) => edh::judge(w, ex),
        }
    }

    /// The task, if the goal has one.
    pub fn task(&self) -> Option<&Task> {
        match self {
            Goal::Task(t) | Goal::Edh(t, _) => Some(t),
            Goal::Pickup(_) => None,
        }
    }

    /// The EDH expectations (empty for other goals).
    pub fn expected(&self) -> &[Expectation] {
        match self {
            Goal::Edh(_, ex) => ex,
            _ => &[],
        }
    }

    /// The family name (TEACh's, or [`PICKUP_FAMILY`]).
    pub fn family(&self) -> &str {
        match self.task() {
            Some(t) => t.family(),
            None => PICKUP_FAMILY,
        }
    }

    /// The parameters (TEACh's order; Pickup: the object type's name).
    pub fn params(&self) -> Vec<String> {
        match self {
            Goal::Pickup(k) => vec![k.name().to_string()],
            _ => self.task().map_or_else(Vec::new, |t| t.params().to_vec()),
        }
    }

    /// A short English statement of the goal.
    pub fn description(&self) -> String {
        match self {
            Goal::Pickup(k) => format!("Pick up the {}.", k.name()),
            _ => self
                .task()
                .map_or_else(String::new, |t| t.description().to_string()),
        }
    }

    /// The goal named by a family and parameters (the EDH expectations, when any,
    /// make it an EDH goal): the inverse of `family`, `params` and `expected`.
    pub fn from_parts(
        family: &str,
        params: &[String],
        expected: Vec<Expectation>,
    ) -> Result<Goal, String> {
        if family == PICKUP_FAMILY {
            let name = params.first().map_or("", String::as_str);
            return ObjectType::from_name(name)
                .map(Goal::Pickup)
                .ok_or_else(|| format!("unknown object type {name:?} of a Pickup goal"));
        }
        let t = Task::new(family, params).map_err(|e| e.to_string())?;
        Ok(if expected.is_empty() {
            Goal::Task(t)
        } else {
            Goal::Edh(t, expected)
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Sim;

    #[test]
    fn goals_round_trip_through_their_parts_and_judge_the_world() {
        let sim = Sim::new(1, 0).unwrap();
        let w = sim.world();
        let t = Task::new("Coffee", &[]).unwrap();
        let goals = [
            Goal::Task(t.clone()),
            Goal::Pickup(ObjectType::Mug),
            Goal::Edh(
                t.clone(),
                vec![Expectation {
                    object_type: ObjectType::Mug,
                    change: edh::Change::Dirty(false),
                    count: 99,
                }],
            ),
        ];
        for g in &goals {
            let back = Goal::from_parts(g.family(), &g.params(), g.expected().to_vec()).unwrap();
            assert_eq!(&back, g);
            assert!(!g.is_met(w), "{g:?}");
        }
        assert_eq!(goals[0].conditions(w), t.goal_conditions(w));
        for g in &goals {
            assert_eq!(g.judge(w), (g.conditions(w), g.is_met(w)));
        }
        assert_eq!(goals[1].conditions(w), (0, 1));
        assert_eq!(goals[1].description(), "Pick up the Mug.");
        assert_eq!(
            goals[2].conditions(w),
            edh::conditions(w, goals[2].expected())
        );
        assert!(Goal::from_parts(PICKUP_FAMILY, &["Dragon".into()], vec![]).is_err());
        assert!(Goal::from_parts("Fly", &[], vec![]).is_err());
    }
}
