//! Subgoals, the planner's vocabulary (docs/teach-rules.md section 7), and the rule that
//! turns an action sequence into ground-truth subgoals.
//!
//! A subgoal is (verb, object class). Each successful interaction gives (its verb,
//! its target's class); each maximal run of motions becomes one (Navigate, class
//! of the next interaction's target). Failed actions and Text/Stop do not end a run
//! of motions and give no subgoal of their own; a run of motions with no later
//! interaction gives nothing (there is no destination to name).

use crate::action::ActionKind;
use crate::catalog::ObjectType;
use serde::{Deserialize, Serialize};

/// The verb of a subgoal.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
pub enum Verb {
    /// Go to where an object of the class can be interacted with.
    Navigate,
    /// Pick it up.
    Pickup,
    /// Place the held object on or in it.
    Place,
    /// Open it.
    Open,
    /// Close it.
    Close,
    /// Switch it on.
    ToggleOn,
    /// Switch it off.
    ToggleOff,
    /// Slice it.
    Slice,
    /// Pour the held liquid into it.
    Pour,
}

impl Verb {
    /// The verb of an interaction action (`None` for motions, Stop and Text).
    pub fn of(kind: ActionKind) -> Option<Verb> {
        Some(match kind {
            ActionKind::Pickup => Verb::Pickup,
            ActionKind::Place => Verb::Place,
            ActionKind::Open => Verb::Open,
            ActionKind::Close => Verb::Close,
            ActionKind::ToggleOn => Verb::ToggleOn,
            ActionKind::ToggleOff => Verb::ToggleOff,
            ActionKind::Slice => Verb::Slice,
            ActionKind::Pour => Verb::Pour,
            _ => return None,
        })
    }
}

/// One subgoal: a verb and the class of its object (TEACh's type names).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
pub struct Subgoal {
    /// What to do.
    pub verb: Verb,
    /// To an object of which class (`ObjectType::task_class`, so SinkBasin reads as Sink).
    pub class: ObjectType,
}

/// One recorded action, as far as subgoal extraction needs it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ActionRecord {
    /// The action.
    pub kind: ActionKind,
    /// Whether it succeeded.
    pub success: bool,
    /// The type of the object it acted on (interactions only).
    pub target: Option<ObjectType>,
}

/// Ground-truth subgoals of an action sequence (the rule of the module docs).
pub fn extract(actions: &[ActionRecord]) -> Vec<Subgoal> {
    let mut out = Vec::new();
    let mut moving = false;
    for a in actions {
        if a.kind.is_motion() && a.success {
            moving = true;
            continue;
        }
        let (Some(verb), true, Some(t)) = (Verb::of(a.kind), a.success, a.target) else {
            continue;
        };
        let class = t.task_class();
        if moving {
            out.push(Subgoal {
                verb: Verb::Navigate,
                class,
            });
            moving = false;
        }
        out.push(Subgoal { verb, class });
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use ActionKind::*;
    use ObjectType as T;

    fn m(kind: ActionKind) -> ActionRecord {
        ActionRecord {
            kind,
            success: true,
            target: None,
        }
    }
    fn i(kind: ActionKind, t: T, success: bool) -> ActionRecord {
        ActionRecord {
            kind,
            success,
            target: Some(t),
        }
    }
    fn sg(verb: Verb, class: T) -> Subgoal {
        Subgoal { verb, class }
    }

    #[test]
    fn motion_runs_become_navigate_to_the_next_target() {
        let seq = [
            m(Forward),
            m(TurnLeft),
            m(Forward),
            i(Pickup, T::Mug, true),
            m(TurnRight),
            m(LookDown),
            i(Place, T::SinkBasin, true),
            i(ToggleOn, T::Faucet, true),
        ];
        assert_eq!(
            extract(&seq),
            vec![
                sg(Verb::Navigate, T::Mug),
                sg(Verb::Pickup, T::Mug),
                sg(Verb::Navigate, T::Sink),
                sg(Verb::Place, T::Sink),
                sg(Verb::ToggleOn, T::Faucet),
            ]
        );
    }

    #[test]
    fn failures_and_text_do_not_count_and_trailing_motion_is_dropped() {
        let seq = [
            m(Forward),
            ActionRecord {
                kind: Forward,
                success: false,
                target: None,
            },
            i(Pickup, T::Apple, false),
            ActionRecord {
                kind: Text,
                success: true,
                target: None,
            },
            m(Forward),
            i(Pickup, T::Apple, true),
            m(Backward),
            m(TurnLeft),
        ];
        assert_eq!(
            extract(&seq),
            vec![sg(Verb::Navigate, T::Apple), sg(Verb::Pickup, T::Apple)]
        );
        assert_eq!(extract(&[]), vec![]);
        assert_eq!(
            extract(&[i(Open, T::Fridge, true)]),
            vec![sg(Verb::Open, T::Fridge)]
        );
    }
}
