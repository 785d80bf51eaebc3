//! The words of a conversation: who speaks ([`Speaker`]) and what was said when
//! ([`Utterance`]). Game records, benchmark instances, the environments and the
//! agents all speak in these.

use serde::{Deserialize, Serialize};

/// Who spoke.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Speaker {
    /// The commander (knows the task, has oracle access).
    Commander,
    /// The follower (acts in the home).
    Follower,
}

impl Speaker {
    /// Both speakers.
    pub const ALL: [Speaker; 2] = [Speaker::Commander, Speaker::Follower];

    /// "Commander" or "Follower".
    pub fn name(self) -> &'static str {
        match self {
            Speaker::Commander => "Commander",
            Speaker::Follower => "Follower",
        }
    }

    /// The speaker of a name ("Commander" or "Follower").
    pub fn from_name(name: &str) -> Option<Speaker> {
        Speaker::ALL.into_iter().find(|s| s.name() == name)
    }
}

/// One utterance and when it was said: before follower action number `at`.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Utterance {
    /// The speaker.
    pub speaker: Speaker,
    /// What was said.
    pub text: String,
    /// Index of the first follower action after it (= number of actions before it).
    pub at: u32,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn speakers_round_trip_through_their_names_and_serde() {
        for s in Speaker::ALL {
            assert_eq!(Speaker::from_name(s.name()), Some(s));
            let json = serde_json::to_string(&s).unwrap();
            assert_eq!(json, format!("\"{}\"", s.name()));
        }
        assert_eq!(Speaker::from_name("Robot"), None);
    }
}
