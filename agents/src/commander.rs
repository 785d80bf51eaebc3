//! The TATC commander (docs/teach-rules.md section 8): it knows the task and sees
//! the home only through the three oracle calls. Its first message states the
//! task (a paraphrase, as a human commander would); then each turn it runs
//! ProgressCheck, takes the first unmet step, and when that step changes (or the
//! follower has made no progress for [`REPEAT_AFTER`] of its actions) tells the
//! follower what to do next in plain words (object types as people name them),
//! with as much help as its information level allows:
//!
//! - [`InfoLevel::Full`]: the step, where the object is (SelectOid on the step's
//!   object, or SearchObject on its type; the visible container when it is
//!   hidden), as an offset from the follower (metres ahead and to the left) and
//!   the object's pixels in the follower's current view (segmentation).
//! - [`InfoLevel::NoSegmentation`]: the step and the offset, no pixels.
//! - [`InfoLevel::NoLocation`]: the step only.
//!
//! Invariants: read-only on the episode (every oracle call is); deterministic;
//! the message text is plain language a follower's planner must parse, the
//! structured [`Hint`] carries only what the level allows.

use hearth_env::benchmark::oracle::{progress_check, search_object, select_oid, Located};
use hearth_env::catalog::ObjectType;
use hearth_env::dialog::names;
use hearth_env::dialog::statement::statement;
use hearth_env::geom::heading_dir;
use hearth_env::sim::Sim;
use hearth_env::task::Task;
use hearth_env::world::GRID;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// Follower actions without progress after which the commander repeats itself.
pub const REPEAT_AFTER: u32 = 40;

/// How much the commander may tell (the JARVIS paper's three TATC settings).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum InfoLevel {
    /// Steps, object locations and segmentation of the follower's view.
    Full,
    /// Steps and object locations, no segmentation.
    NoSegmentation,
    /// Steps only.
    NoLocation,
}

impl InfoLevel {
    /// All levels, most information first.
    pub const ALL: [InfoLevel; 3] = [
        InfoLevel::Full,
        InfoLevel::NoSegmentation,
        InfoLevel::NoLocation,
    ];
    /// Its name: "full", "no_segmentation", "no_location".
    pub fn name(self) -> &'static str {
        match self {
            InfoLevel::Full => "full",
            InfoLevel::NoSegmentation => "no_segmentation",
            InfoLevel::NoLocation => "no_location",
        }
    }
    /// The level of a name.
    pub fn from_name(name: &str) -> Option<InfoLevel> {
        InfoLevel::ALL.into_iter().find(|l| l.name() == name)
    }
}

/// Where the step's object is, relative to the follower when the message is sent.
#[derive(Clone, Debug, PartialEq)]
pub struct Hint {
    /// The type asked about (the step's object).
    pub requested: ObjectType,
    /// The object's type (its visible container's when it is hidden).
    pub object_type: ObjectType,
    /// Metres ahead of the follower (negative: behind).
    pub ahead: f32,
    /// Metres to the follower's left (negative: right).
    pub left: f32,
    /// Its pixels (x, y in [0, 1]) in the follower's current 300 x 300 view
    /// (only at [`InfoLevel::Full`]; empty when it is not in view).
    pub hotspots: Vec<[f32; 2]>,
}

/// What the commander says.
#[derive(Clone, Debug, PartialEq)]
pub struct Message {
    /// The utterance.
    pub text: String,
    /// The location hint the level allows.
    pub hint: Option<Hint>,
}

/// The commander of one TATC episode.
#[derive(Clone, Debug)]
pub struct Commander {
    level: InfoLevel,
    task: Task,
    last: Option<String>,
    quiet: u32,
    done_said: bool,
    stated: bool,
}

/// `text` with every catalog type name ("RemoteControl") in plain words ("remote control").
pub fn plain_words(text: &str) -> String {
    let mut types: Vec<ObjectType> = ObjectType::ALL.to_vec();
    types.sort_by_key(|t| std::cmp::Reverse(t.name().len()));
    let mut out = text.to_string();
    for t in types {
        if out.contains(t.name()) {
            out = out.replace(t.name(), &names::plain(t));
        }
    }
    out
}

fn hint(sim: &Sim, loc: &Located, level: InfoLevel) -> Hint {
    let a = sim.world().agent;
    let (fx, fz) = heading_dir(a.heading);
    let (px, pz) = (a.gx as f32 * GRID, a.gz as f32 * GRID);
    let (dx, dz) = (loc.world_xz[0] - px, loc.world_xz[1] - pz);
    Hint {
        requested: sim.world().obj(loc.requested).kind,
        object_type: loc.object_type,
        ahead: dx * fx as f32 + dz * fz as f32,
        left: -dx * fz as f32 + dz * fx as f32,
        hotspots: if level == InfoLevel::Full {
            loc.hotspots.clone()
        } else {
            Vec::new()
        },
    }
}

fn direction(h: &Hint) -> String {
    let side = |v: f32, pos: &str, neg: &str| {
        if v.abs() < 0.5 {
            None
        } else {
            Some(format!(
                "{:.1} m {}",
                v.abs(),
                if v > 0.0 { pos } else { neg }
            ))
        }
    };
    let parts: Vec<String> = [
        side(h.ahead, "ahead", "behind you"),
        side(h.left, "to your left", "to your right"),
    ]
    .into_iter()
    .flatten()
    .collect();
    if parts.is_empty() {
        "right next to you".into()
    } else {
        parts.join(" and ")
    }
}

impl Commander {
    /// A commander for `task` at `level`.
    pub fn new(task: Task, level: InfoLevel) -> Commander {
        Commander {
            level,
            task,
            last: None,
            quiet: 0,
            done_said: false,
            stated: false,
        }
    }

    /// Its information level.
    pub fn level(&self) -> InfoLevel {
        self.level
    }

    /// One commander turn before the follower acts: a message, or nothing.
    pub fn act(&mut self, sim: &Sim) -> Option<Message> {
        if !self.stated {
            self.stated = true;
            let mut rng = ChaCha8Rng::seed_from_u64(sim.world().seed);
            return Some(Message {
                text: statement(&self.task, &mut rng),
                hint: None,
            });
        }
        let p = progress_check(sim, &self.task);
        if p.success {
            if self.done_said {
                return None;
            }
            self.done_said = true;
            return Some(Message {
                text: "That's everything, we're done. You can stop.".into(),
                hint: None,
            });
        }
        let step = p.subgoals.iter().flat_map(|s| &s.steps).find(|s| !s.done)?;
        let key = format!("{}|{:?}", step.description, step.object_id);
        let repeat = self.last.as_deref() == Some(key.as_str());
        if repeat {
            self.quiet += 1;
            if self.quiet < REPEAT_AFTER {
                return None;
            }
        }
        self.quiet = 0;
        self.last = Some(key);
        let mut text = step.description.clone();
        if let Some(f) = &step.failure {
            text = format!("{text}. {f}");
        }
        let mut h = None;
        if self.level != InfoLevel::NoLocation {
            let loc = match (step.object_id, step.object_type) {
                (Some(id), _) => select_oid(sim, id).ok(),
                (None, Some(t)) => search_object(sim, t.name()).ok(),
                (None, None) => None,
            };
            if let Some(loc) = loc {
                let hh = hint(sim, &loc, self.level);
                let what = if loc.located != loc.requested {
                    format!("It's inside the {}", loc.object_type.name())
                } else {
                    format!("The {} is", loc.object_type.name())
                };
                text = format!("{text} {what} {}.", direction(&hh));
                h = Some(hh);
            }
        }
        Some(Message {
            text: plain_words(&text),
            hint: h,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn levels_round_trip_by_name() {
        for l in InfoLevel::ALL {
            assert_eq!(InfoLevel::from_name(l.name()), Some(l));
        }
        assert_eq!(InfoLevel::from_name("everything"), None);
    }

    #[test]
    fn the_commander_tells_the_next_step_with_what_its_level_allows() {
        let sim = Sim::new(1, 0).unwrap();
        let task = Task::new("Coffee", &[]).unwrap();
        let mut full = Commander::new(task.clone(), InfoLevel::Full);
        let statement = full.act(&sim).expect("the task statement");
        assert!(statement.hint.is_none() && !statement.text.is_empty());
        let m = full.act(&sim).expect("a first instruction");
        assert!(m.text.contains("mug"), "{}", m.text);
        assert!(!m.text.contains("Mug "), "plain words: {}", m.text);
        let h = m.hint.expect("a location at full information");
        assert!(h.ahead.is_finite() && h.left.is_finite());
        // Nothing changed: it stays quiet until REPEAT_AFTER turns have passed.
        for _ in 1..REPEAT_AFTER {
            assert_eq!(full.act(&sim), None);
        }
        assert!(full.act(&sim).is_some());
        let mut noseg = Commander::new(task.clone(), InfoLevel::NoSegmentation);
        assert_eq!(noseg.act(&sim).unwrap().text, statement.text);
        let m2 = noseg.act(&sim).unwrap();
        assert_eq!(m2.text, m.text);
        let h2 = m2.hint.unwrap();
        assert!(h2.hotspots.is_empty());
        assert_eq!((h2.ahead, h2.left), (h.ahead, h.left));
        let mut noloc = Commander::new(task, InfoLevel::NoLocation);
        noloc.act(&sim);
        let m3 = noloc.act(&sim).unwrap();
        assert!(m3.hint.is_none());
        assert!(m.text.starts_with(&m3.text), "{} / {}", m.text, m3.text);
    }

    #[test]
    fn type_names_read_as_plain_words() {
        assert_eq!(
            plain_words("Put a RemoteControl on a CoffeeTable."),
            "Put a remote on a coffee table."
        );
        assert_eq!(plain_words("Rinse the Mug"), "Rinse the mug");
    }

    #[test]
    fn direction_words_follow_the_offset() {
        let h = |ahead, left| Hint {
            requested: ObjectType::Mug,
            object_type: ObjectType::Mug,
            ahead,
            left,
            hotspots: vec![],
        };
        assert_eq!(direction(&h(2.0, 0.0)), "2.0 m ahead");
        assert_eq!(
            direction(&h(-1.0, -1.5)),
            "1.0 m behind you and 1.5 m to your right"
        );
        assert_eq!(direction(&h(0.2, 0.1)), "right next to you");
    }
}
