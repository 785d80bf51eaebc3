//! The follower's 17 actions plus Text, their stable integer encoding, and
//! [`Failure`]: every reason an action can fail (docs/teach-rules.md sections 2 and 8).
//!
//! A failed action leaves the world unchanged; that is enforced by the step
//! pipeline (preconditions are checked before any effect is applied).

use serde::{Deserialize, Serialize};

/// One of the 17 actions of TEACh's follower, or Text.
///
/// The discriminant is the stable action id used by every API.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[repr(u8)]
pub enum ActionKind {
    /// End the episode.
    Stop = 0,
    /// Move 0.25 m forward.
    Forward = 1,
    /// Move 0.25 m backward.
    Backward = 2,
    /// Rotate 90 degrees left.
    TurnLeft = 3,
    /// Rotate 90 degrees right.
    TurnRight = 4,
    /// Pitch the camera 30 degrees up.
    LookUp = 5,
    /// Pitch the camera 30 degrees down.
    LookDown = 6,
    /// Strafe 0.25 m left.
    PanLeft = 7,
    /// Strafe 0.25 m right.
    PanRight = 8,
    /// Pick up the object at the point.
    Pickup = 9,
    /// Place the held object on or in the receptacle at the point.
    Place = 10,
    /// Open the object at the point.
    Open = 11,
    /// Close the object at the point.
    Close = 12,
    /// Switch the object at the point on.
    ToggleOn = 13,
    /// Switch the object at the point off.
    ToggleOff = 14,
    /// Slice the object at the point (a knife must be held).
    Slice = 15,
    /// Pour the held liquid into the object at the point.
    Pour = 16,
    /// Say something (TATC only; no effect on the world).
    Text = 17,
}

/// Number of actions a follower policy chooses from (Text excluded).
pub const NUM_ACTIONS: usize = 17;

impl ActionKind {
    /// Every action in id order, Text last.
    pub const ALL: [ActionKind; 18] = [
        ActionKind::Stop,
        ActionKind::Forward,
        ActionKind::Backward,
        ActionKind::TurnLeft,
        ActionKind::TurnRight,
        ActionKind::LookUp,
        ActionKind::LookDown,
        ActionKind::PanLeft,
        ActionKind::PanRight,
        ActionKind::Pickup,
        ActionKind::Place,
        ActionKind::Open,
        ActionKind::Close,
        ActionKind::ToggleOn,
        ActionKind::ToggleOff,
        ActionKind::Slice,
        ActionKind::Pour,
        ActionKind::Text,
    ];

    /// The action with this id.
    pub fn from_id(id: u8) -> Option<ActionKind> {
        ActionKind::ALL.get(id as usize).copied()
    }
    /// The stable id.
    pub fn id(self) -> u8 {
        self as u8
    }
    /// TEACh's name for it.
    pub fn name(self) -> &'static str {
        match self {
            ActionKind::Stop => "Stop",
            ActionKind::Forward => "Forward",
            ActionKind::Backward => "Backward",
            ActionKind::TurnLeft => "Turn Left",
            ActionKind::TurnRight => "Turn Right",
            ActionKind::LookUp => "Look Up",
            ActionKind::LookDown => "Look Down",
            ActionKind::PanLeft => "Pan Left",
            ActionKind::PanRight => "Pan Right",
            ActionKind::Pickup => "Pickup",
            ActionKind::Place => "Place",
            ActionKind::Open => "Open",
            ActionKind::Close => "Close",
            ActionKind::ToggleOn => "ToggleOn",
            ActionKind::ToggleOff => "ToggleOff",
            ActionKind::Slice => "Slice",
            ActionKind::Pour => "Pour",
            ActionKind::Text => "Text",
        }
    }
    /// Looks an action up by TEACh's name.
    pub fn from_name(name: &str) -> Option<ActionKind> {
        ActionKind::ALL.iter().copied().find(|a| a.name() == name)
    }
    /// Whether the action targets an object through an image point.
    pub fn is_interaction(self) -> bool {
        (9..=16).contains(&(self as u8))
    }
    /// Whether it is a motion (moves, turns, looks).
    pub fn is_motion(self) -> bool {
        (1..=8).contains(&(self as u8))
    }
}

/// An action with its image point (relative (x, y) = (column / width, row / height)).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Action {
    /// What to do.
    pub kind: ActionKind,
    /// Where on the egocentric image, for interactions; ignored otherwise.
    pub point: [f32; 2],
}

impl Action {
    /// A motion (or Stop/Text) with no point.
    pub fn motion(kind: ActionKind) -> Action {
        Action {
            kind,
            point: [0.5, 0.5],
        }
    }
    /// An interaction at a point.
    pub fn at(kind: ActionKind, x: f32, y: f32) -> Action {
        Action {
            kind,
            point: [x, y],
        }
    }
}

/// Why an action failed. Every variant is one of TEACh's failure categories
/// (docs/teach-rules.md section 8) or a precondition of a state rule (section 2).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
pub enum Failure {
    /// Forward/Backward/Pan would leave free floor.
    BlockedMove,
    /// A held object would collide with the scene after the turn.
    RotationCollision,
    /// Looking past the pitch range -30..60.
    PitchLimit,
    /// No object with the needed affordance at the point.
    NoTarget,
    /// The object at the point cannot be picked up.
    NotPickupable,
    /// Pickup while already holding something.
    HandOccupied,
    /// The object would collide with the scene when lifted to the hand.
    PickupCollision,
    /// The object is inside a closed container.
    TargetHidden,
    /// The target is farther than 1.5 m.
    TooFar,
    /// Place without holding anything.
    NothingHeld,
    /// Place where the point is not on a receptacle.
    InvalidPlacePosition,
    /// Place into a closed container.
    ReceptacleClosed,
    /// The held object would collide with the receptacle's contents or walls.
    PlaceCollision,
    /// The receptacle has no free space left for the held object.
    ReceptacleFull,
    /// Open/Close of something that does not open.
    NotOpenable,
    /// Open of something already open.
    AlreadyOpen,
    /// Close of something already closed.
    AlreadyClosed,
    /// Opening a microwave that is on.
    CannotOpenWhileRunning,
    /// Toggle of something that does not switch.
    NotToggleable,
    /// ToggleOn of something already on.
    AlreadyOn,
    /// ToggleOff of something already off.
    AlreadyOff,
    /// Slice without a knife in hand.
    KnifeNotInHand,
    /// Slice of something that is not sliceable (or already sliced).
    NotSliceable,
    /// Pour while holding nothing, or something with no liquid in it.
    PourNotAvailable,
    /// Pour onto something that is neither an empty fillable nor a basin.
    InvalidPourTarget,
    /// The episode is over (Stop was taken or a limit reached).
    EpisodeOver,
}

impl Failure {
    /// Every failure reason.
    pub const ALL: [Failure; 26] = [
        Failure::BlockedMove,
        Failure::RotationCollision,
        Failure::PitchLimit,
        Failure::NoTarget,
        Failure::NotPickupable,
        Failure::HandOccupied,
        Failure::PickupCollision,
        Failure::TargetHidden,
        Failure::TooFar,
        Failure::NothingHeld,
        Failure::InvalidPlacePosition,
        Failure::ReceptacleClosed,
        Failure::PlaceCollision,
        Failure::ReceptacleFull,
        Failure::NotOpenable,
        Failure::AlreadyOpen,
        Failure::AlreadyClosed,
        Failure::CannotOpenWhileRunning,
        Failure::NotToggleable,
        Failure::AlreadyOn,
        Failure::AlreadyOff,
        Failure::KnifeNotInHand,
        Failure::NotSliceable,
        Failure::PourNotAvailable,
        Failure::InvalidPourTarget,
        Failure::EpisodeOver,
    ];

    /// A stable snake_case code.
    pub fn code(self) -> &'static str {
        match self {
            Failure::BlockedMove => "blocked_move",
            Failure::RotationCollision => "rotation_collision",
            Failure::PitchLimit => "pitch_limit",
            Failure::NoTarget => "no_target",
            Failure::NotPickupable => "not_pickupable",
            Failure::HandOccupied => "hand_occupied",
            Failure::PickupCollision => "pickup_collision",
            Failure::TargetHidden => "target_hidden",
            Failure::TooFar => "too_far",
            Failure::NothingHeld => "nothing_held",
            Failure::InvalidPlacePosition => "invalid_place_position",
            Failure::ReceptacleClosed => "receptacle_closed",
            Failure::PlaceCollision => "place_collision",
            Failure::ReceptacleFull => "receptacle_full",
            Failure::NotOpenable => "not_openable",
            Failure::AlreadyOpen => "already_open",
            Failure::AlreadyClosed => "already_closed",
            Failure::CannotOpenWhileRunning => "cannot_open_while_running",
            Failure::NotToggleable => "not_toggleable",
            Failure::AlreadyOn => "already_on",
            Failure::AlreadyOff => "already_off",
            Failure::KnifeNotInHand => "knife_not_in_hand",
            Failure::NotSliceable => "not_sliceable",
            Failure::PourNotAvailable => "pour_not_available",
            Failure::InvalidPourTarget => "invalid_pour_target",
            Failure::EpisodeOver => "episode_over",
        }
    }

    /// A sentence for people.
    pub fn message(self) -> &'static str {
        match self {
            Failure::BlockedMove => "The way is blocked.",
            Failure::RotationCollision => "The held object would hit something while turning.",
            Failure::PitchLimit => {
                "Cannot look further; the pitch range is -30 (up) to 60 (down) degrees."
            }
            Failure::NoTarget => "No object that supports this action at that point.",
            Failure::NotPickupable => "That object cannot be picked up.",
            Failure::HandOccupied => "The hand is already holding an object.",
            Failure::PickupCollision => "The object would hit something when lifted.",
            Failure::TargetHidden => "That object is inside a closed container.",
            Failure::TooFar => "The object is too far away to interact with (more than 1.5 m).",
            Failure::NothingHeld => "Cannot place without holding an object.",
            Failure::InvalidPlacePosition => "That point is not on a receptacle.",
            Failure::ReceptacleClosed => "The receptacle is closed; open it first.",
            Failure::PlaceCollision => "The held object does not fit there.",
            Failure::ReceptacleFull => "The receptacle is full.",
            Failure::NotOpenable => "That object does not open or close.",
            Failure::AlreadyOpen => "That object is already open.",
            Failure::AlreadyClosed => "That object is already closed.",
            Failure::CannotOpenWhileRunning => "Cannot open a microwave while it is running.",
            Failure::NotToggleable => "That object cannot be switched on or off.",
            Failure::AlreadyOn => "That object is already on.",
            Failure::AlreadyOff => "That object is already off.",
            Failure::KnifeNotInHand => "Must be holding a knife to slice.",
            Failure::NotSliceable => "That object cannot be sliced.",
            Failure::PourNotAvailable => "Pouring needs a held object filled with liquid.",
            Failure::InvalidPourTarget => {
                "Can only pour into an empty container, a sink or a bathtub."
            }
            Failure::EpisodeOver => "The episode has ended.",
        }
    }

    /// The failure category of the JARVIS paper's Table 6.
    pub fn category(self) -> &'static str {
        match self {
            Failure::HandOccupied => "hand occupied when picking up",
            Failure::KnifeNotInHand => "knife not in hand when slicing",
            Failure::NotOpenable | Failure::AlreadyOpen | Failure::AlreadyClosed => {
                "target does not open/close"
            }
            Failure::CannotOpenWhileRunning => "cannot open while running",
            Failure::BlockedMove | Failure::PitchLimit => "blocked when moving",
            Failure::RotationCollision => "collision when rotating",
            Failure::PickupCollision => "collision when picking up",
            Failure::InvalidPlacePosition => "invalid position for placing",
            Failure::TooFar => "too far to interact",
            Failure::PourNotAvailable | Failure::InvalidPourTarget => {
                "pouring not available for the held object"
            }
            Failure::NoTarget
            | Failure::NotPickupable
            | Failure::TargetHidden
            | Failure::NotToggleable
            | Failure::NotSliceable
            | Failure::AlreadyOn
            | Failure::AlreadyOff => "object not found at the point or cannot be picked up",
            Failure::NothingHeld => "cannot place without holding an object",
            Failure::PlaceCollision | Failure::ReceptacleClosed => "collision when placing",
            Failure::ReceptacleFull => "receptacle full",
            Failure::EpisodeOver => "episode over",
        }
    }
}

impl std::fmt::Display for Failure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.message())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ids_are_stable_and_round_trip() {
        for (i, a) in ActionKind::ALL.iter().enumerate() {
            assert_eq!(a.id() as usize, i);
            assert_eq!(ActionKind::from_id(i as u8), Some(*a));
            assert_eq!(ActionKind::from_name(a.name()), Some(*a));
        }
        assert_eq!(ActionKind::from_id(18), None);
        assert_eq!(
            ActionKind::ALL
                .iter()
                .filter(|a| a.is_interaction())
                .count(),
            8
        );
        assert_eq!(ActionKind::ALL.iter().filter(|a| a.is_motion()).count(), 8);
    }

    #[test]
    fn failure_codes_unique() {
        let mut codes: Vec<_> = Failure::ALL.iter().map(|f| f.code()).collect();
        codes.sort();
        codes.dedup();
        assert_eq!(codes.len(), Failure::ALL.len());
    }
}
