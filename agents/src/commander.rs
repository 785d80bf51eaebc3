//! The TATC commander (docs/teach-rules.md, "TATC"): it knows the task and sees
//! the home only through the three oracle calls and the follower's view. It
//! speaks as TEACh's commanders do:
//!
//! - first the task (a paraphrase, as a human commander would state it);
//! - the next unmet step (ProgressCheck's first unmet step) when the follower
//!   asks ("what next?"), or when the follower has made no progress for
//!   [`REPEAT_AFTER`] of its actions;
//! - where an object is when the follower asks ("where is the mug?"), with
//!   SearchObject (or SelectOid on the step's own object);
//! - a correction when the follower picks up the wrong thing: another instance of
//!   the step's type ("no, not that mug, the other one") or something that is not
//!   what the step needs ("that's not a tomato slice");
//! - that the task is done, once.
//!
//! Locations go with steps and answers as far as its information level allows:
//!
//! - [`InfoLevel::Full`]: where the object is (the visible container when it is
//!   hidden), as an offset from the follower (metres ahead and to the left), and
//!   the object's pixels in the follower's current view (segmentation).
//! - [`InfoLevel::NoSegmentation`]: the offset, no pixels.
//! - [`InfoLevel::NoLocation`]: names only.
//!
//! Invariants: read-only on the episode (every oracle call is); deterministic
//! (its wording is drawn from the episode's seed); the text is plain language a
//! person could follow (object types as people name them), and the structured
//! [`Hint`] carries only what the level allows.

use crate::listen::objects;
use hearth_env::benchmark::oracle::{progress_check, search_object, select_oid, Located};
use hearth_env::catalog::{classes, Affordances, ObjectType};
use hearth_env::dialog::names;
use hearth_env::dialog::statement::statement;
use hearth_env::geom::heading_dir;
use hearth_env::sim::{Sim, StepResult};
use hearth_env::task::Task;
use hearth_env::world::{ObjectId, GRID};
use hearth_env::ActionKind;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::collections::BTreeSet;

/// Follower actions without progress after which the commander tells the next step.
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

/// What a commander message is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MessageKind {
    /// The task statement.
    Task,
    /// The next step (told unasked, after no progress).
    Step,
    /// The answer to a follower's question.
    Answer,
    /// A correction of the follower's last pickup.
    Correction,
    /// The task is done.
    Done,
}

/// What the commander says.
#[derive(Clone, Debug, PartialEq)]
pub struct Message {
    /// The utterance.
    pub text: String,
    /// The location hint the level allows.
    pub hint: Option<Hint>,
    /// What it is.
    pub kind: MessageKind,
}

/// A follower question the commander understands.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Question {
    /// "What should I do next?" (ProgressCheck).
    Next,
    /// "Where is the X?" (SearchObject).
    Where(ObjectType),
}

/// Reads a follower utterance as a question, if it is one.
pub fn question(text: &str) -> Option<Question> {
    let low = text.to_lowercase();
    if low.contains("where") {
        if let Some(&(_, t)) = objects(text).first() {
            return Some(Question::Where(t));
        }
    }
    let next = [
        "what next",
        "what's next",
        "what now",
        "what should i do",
        "what do i do",
        "what else",
        "next step",
        "anything else",
        "what can i do",
    ];
    next.iter()
        .any(|k| low.contains(k))
        .then_some(Question::Next)
}

/// The commander of one TATC episode.
#[derive(Clone, Debug)]
pub struct Commander {
    level: InfoLevel,
    task: Task,
    rng: ChaCha8Rng,
    last: Option<String>,
    quiet: u32,
    done_said: bool,
    stated: bool,
    asked: Option<Question>,
    corrected: BTreeSet<ObjectId>,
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

fn pick<'a>(rng: &mut ChaCha8Rng, options: &[&'a str]) -> &'a str {
    options[rng.random_range(0..options.len())]
}

/// The offset in words ("2.0 m ahead and 1.5 m to your left").
fn direction(h: &Hint, rng: &mut ChaCha8Rng) -> String {
    let mut side = |v: f32, pos: &[&str], neg: &[&str]| {
        if v.abs() < 0.5 {
            None
        } else {
            let w = if v > 0.0 {
                pick(rng, pos)
            } else {
                pick(rng, neg)
            };
            Some(format!("{:.1} m {w}", v.abs()))
        }
    };
    let parts: Vec<String> = [
        side(h.ahead, &["ahead", "in front of you"], &["behind you"]),
        side(
            h.left,
            &["to your left", "on your left"],
            &["to your right", "on your right"],
        ),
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

fn lower_first(s: &str) -> String {
    let mut c = s.chars();
    match c.next() {
        Some(f) => f.to_lowercase().chain(c).collect(),
        None => String::new(),
    }
}

/// Whether a follower could take `a` for `b`: dishes for dishes, drinkware for
/// drinkware, a food or a slice for another.
fn confusable(a: ObjectType, b: ObjectType) -> bool {
    let both = |set: &[ObjectType]| set.contains(&a) && set.contains(&b);
    both(classes::DISHWARE)
        || both(classes::DRINKWARE)
        || (a.has(Affordances::SLICEABLE) && b.has(Affordances::SLICEABLE))
        || (a.slice_source().is_some() && b.slice_source().is_some())
}

impl Commander {
    /// A commander for `task` at `level` (its wording drawn from `seed`).
    pub fn new(task: Task, level: InfoLevel) -> Commander {
        Commander {
            level,
            task,
            rng: ChaCha8Rng::seed_from_u64(0),
            last: None,
            quiet: 0,
            done_said: false,
            stated: false,
            asked: None,
            corrected: BTreeSet::new(),
        }
    }

    /// Its information level.
    pub fn level(&self) -> InfoLevel {
        self.level
    }

    /// The follower said `text`; a question is answered at the commander's next turn.
    /// Returns the question understood, if any.
    pub fn hear(&mut self, text: &str) -> Option<Question> {
        let q = question(text);
        if q.is_some() {
            self.asked = q;
        }
        q
    }

    /// Where an object is, in words and as a hint (none at [`InfoLevel::NoLocation`]).
    fn locate(&mut self, sim: &Sim, loc: Option<Located>) -> Option<(String, Hint)> {
        self.locate_as(sim, loc, false)
    }

    /// [`Commander::locate`]; with `named` the sentence names the object even
    /// when it is hidden ("the plate is in the cabinet ...", not "it's inside").
    fn locate_as(
        &mut self,
        sim: &Sim,
        loc: Option<Located>,
        named: bool,
    ) -> Option<(String, Hint)> {
        if self.level == InfoLevel::NoLocation {
            return None;
        }
        let loc = loc?;
        let h = hint(sim, &loc, self.level);
        let dir = direction(&h, &mut self.rng);
        let obj = loc.object_type.name();
        let what = sim.world().obj(loc.requested).kind.name();
        let text = if loc.located != loc.requested {
            match if named {
                1
            } else {
                self.rng.random_range(0..2)
            } {
                0 => format!("It's inside the {obj}, {dir}."),
                _ => format!("The {what} is in the {obj} {dir}."),
            }
        } else {
            match self.rng.random_range(0..3) {
                0 => format!("The {obj} is {dir}."),
                1 => format!("You'll find the {obj} {dir}."),
                _ => format!("Look for the {obj} {dir}."),
            }
        };
        Some((text, h))
    }

    fn message(&self, text: String, hint: Option<Hint>, kind: MessageKind) -> Option<Message> {
        Some(Message {
            text: plain_words(&text),
            hint,
            kind,
        })
    }

    /// One commander turn before the follower acts, given the follower's last
    /// step: a message, or nothing.
    pub fn act(&mut self, sim: &Sim, last: Option<&StepResult>) -> Option<Message> {
        if !self.stated {
            self.stated = true;
            self.rng = ChaCha8Rng::seed_from_u64(sim.world().seed ^ 0xc0_ffee);
            let mut rng = ChaCha8Rng::seed_from_u64(sim.world().seed);
            return self.message(statement(&self.task, &mut rng), None, MessageKind::Task);
        }
        let asked = self.asked.take();
        let p = progress_check(sim, &self.task);
        if p.success {
            if self.done_said && asked.is_none() {
                return None;
            }
            self.done_said = true;
            let text = pick(
                &mut self.rng,
                &[
                    "That's everything, we're done. You can stop.",
                    "All done, thank you! You can stop now.",
                    "Great, that's the whole task. We're finished, you can stop.",
                ],
            );
            return self.message(text.into(), None, MessageKind::Done);
        }
        let step = p
            .subgoals
            .iter()
            .flat_map(|s| &s.steps)
            .find(|s| !s.done)?
            .clone();
        let key = format!("{}|{:?}", step.description, step.object_id);
        // A pickup of the wrong object: say so at once.
        let held = sim.world().agent.held;
        let picked = last.is_some_and(|r| r.success && r.action.kind == ActionKind::Pickup);
        if let (true, Some(h), Some(want)) = (picked, held, step.object_type) {
            let got = sim.world().obj(h).kind;
            let steps = || p.subgoals.iter().flat_map(|s| &s.steps);
            let unmet_obj = steps().any(|s| !s.done && s.object_id == Some(h));
            let done_obj = steps().any(|s| s.done && s.object_id == Some(h));
            let unmet_type = steps().any(|s| !s.done && s.object_type == Some(got));
            // Another instance of the step's type that is already done (the mug
            // already clean, the slice already toasted); or something that looks
            // like what the step needs but is not it (a cup for a mug).
            let wrong_instance = got == want && step.object_id != Some(h) && done_obj && !unmet_obj;
            let wrong_type = got != want && confusable(got, want) && !unmet_type && !done_obj;
            if (wrong_instance || wrong_type) && self.corrected.insert(h) {
                let w = names::plain(want);
                let text = if wrong_instance {
                    match self.rng.random_range(0..2) {
                        0 => format!("No, not that {w}. Put it down and take the other one."),
                        _ => format!("Not that one, I mean the other {w}. Please put it back."),
                    }
                } else {
                    format!("That's not a {w}. Put it down, please.")
                };
                let mut out = text;
                let mut hint_out = None;
                if let Some((t, h)) =
                    self.locate(sim, step.object_id.and_then(|i| select_oid(sim, i).ok()))
                {
                    out = format!("{out} {t}");
                    hint_out = Some(h);
                }
                self.last = Some(key);
                self.quiet = 0;
                return self.message(out, hint_out, MessageKind::Correction);
            }
        }
        if let Some(Question::Where(t)) = asked {
            // The step's own object when that is what is asked about, else a search.
            let loc = match step.object_id {
                Some(id) if step.object_type.map(|s| s.task_class()) == Some(t.task_class()) => {
                    select_oid(sim, id).ok()
                }
                _ => search_object(sim, t.name()).ok(),
            };
            let w = names::plain(t);
            return match self.locate(sim, loc) {
                Some((text, h)) => self.message(text, Some(h), MessageKind::Answer),
                None => {
                    let text = match self.rng.random_range(0..2) {
                        0 => {
                            format!("Sorry, I can't tell you where the {w} is. Have a look around.")
                        }
                        _ => format!("I don't know where the {w} is, sorry. Try looking around."),
                    };
                    self.message(text, None, MessageKind::Answer)
                }
            };
        }
        let repeat = self.last.as_deref() == Some(key.as_str());
        if asked.is_none() {
            if !repeat {
                // Progress (or the first look): the first unmet step changed.
                self.last = Some(key);
                self.quiet = 0;
                return None;
            }
            self.quiet += 1;
            if self.quiet < REPEAT_AFTER {
                return None;
            }
        }
        self.quiet = 0;
        self.last = Some(key);
        let lead = if asked.is_some() {
            pick(&mut self.rng, &["", "Next, ", "Now ", "Okay, now "])
        } else {
            pick(&mut self.rng, &["", "Please ", "Remember, "])
        };
        let mut text = if lead.is_empty() {
            format!("{}.", step.description)
        } else {
            format!("{lead}{}.", lower_first(&step.description))
        };
        if repeat {
            if let Some(f) = &step.failure {
                text = format!("{text} {f}");
            }
        }
        let loc = match (step.object_id, step.object_type) {
            (Some(id), _) => select_oid(sim, id).ok(),
            (None, Some(t)) => search_object(sim, t.name()).ok(),
            (None, None) => None,
        };
        let kind = if asked.is_some() {
            MessageKind::Answer
        } else {
            MessageKind::Step
        };
        let mut hint_out = None;
        if let Some((where_, h)) = self.locate(sim, loc) {
            text = format!("{text} {where_}");
            hint_out = Some(h);
        }
        // Slicing needs a knife: where the nearest one is, unless one is in hand.
        let knife_held = held.is_some_and(|h| sim.world().obj(h).kind.is_knife());
        if step.failure.as_deref().is_some_and(|f| f.contains("knife")) && !knife_held {
            if let Some((where_, _)) = self.locate_as(sim, search_object(sim, "Knife").ok(), true) {
                text = format!("{text} {where_}");
            }
        }
        // A placement: where the receptacle it counts towards is, too.
        if let Some(into) = step.into_id {
            if let Some((where_, _)) = self.locate_as(sim, select_oid(sim, into).ok(), true) {
                text = format!("{text} {where_}");
            }
        }
        self.message(text, hint_out, kind)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::listen::hear;

    #[test]
    fn levels_round_trip_by_name() {
        for l in InfoLevel::ALL {
            assert_eq!(InfoLevel::from_name(l.name()), Some(l));
        }
        assert_eq!(InfoLevel::from_name("everything"), None);
    }

    #[test]
    fn questions_are_understood() {
        assert_eq!(
            question("Where is the mug?"),
            Some(Question::Where(ObjectType::Mug))
        );
        assert_eq!(
            question("where can I find a knife"),
            Some(Question::Where(ObjectType::Knife))
        );
        assert_eq!(
            question("Done. What should I do next?"),
            Some(Question::Next)
        );
        assert_eq!(question("what's next"), Some(Question::Next));
        assert_eq!(question("ok"), None);
    }

    #[test]
    fn the_commander_states_the_task_then_answers_with_what_its_level_allows() {
        let sim = Sim::new(1, 0).unwrap();
        let task = Task::new("Coffee", &[]).unwrap();
        let mut full = Commander::new(task.clone(), InfoLevel::Full);
        let statement = full.act(&sim, None).expect("the task statement");
        assert_eq!(statement.kind, MessageKind::Task);
        assert!(statement.hint.is_none() && !statement.text.is_empty());
        // Unasked, it waits for the follower.
        assert_eq!(full.act(&sim, None), None);
        assert_eq!(full.hear("what should I do next?"), Some(Question::Next));
        let m = full.act(&sim, None).expect("the next step");
        assert_eq!(m.kind, MessageKind::Answer);
        assert!(m.text.to_lowercase().contains("mug"), "{}", m.text);
        assert!(!m.text.contains("Mug "), "plain words: {}", m.text);
        let h = m.hint.clone().expect("a location at full information");
        assert!(h.ahead.is_finite() && h.left.is_finite());
        // The follower can read it back: the step and where its object is.
        let heard = hear(&m.text, &[]);
        assert!(!heard.steps.is_empty(), "{}", m.text);
        assert!(!heard.locations.is_empty(), "{}", m.text);
        // Nothing changes: it repeats itself after REPEAT_AFTER quiet turns.
        for _ in 1..REPEAT_AFTER {
            assert_eq!(full.act(&sim, None), None);
        }
        let again = full.act(&sim, None).expect("a repeat");
        assert_eq!(again.kind, MessageKind::Step);
        let mut noseg = Commander::new(task.clone(), InfoLevel::NoSegmentation);
        assert_eq!(noseg.act(&sim, None).unwrap().text, statement.text);
        assert_eq!(noseg.act(&sim, None), None);
        noseg.hear("what next?");
        let m2 = noseg.act(&sim, None).unwrap();
        assert_eq!(m2.text, m.text);
        let h2 = m2.hint.unwrap();
        assert!(h2.hotspots.is_empty());
        assert_eq!((h2.ahead, h2.left), (h.ahead, h.left));
        let mut noloc = Commander::new(task, InfoLevel::NoLocation);
        noloc.act(&sim, None);
        noloc.act(&sim, None);
        noloc.hear("what next?");
        let m3 = noloc.act(&sim, None).unwrap();
        assert!(m3.hint.is_none());
        assert!(hear(&m3.text, &[]).locations.is_empty(), "{}", m3.text);
        noloc.hear("where is the mug?");
        let m4 = noloc.act(&sim, None).unwrap();
        assert!(hear(&m4.text, &[]).unknown_location, "{}", m4.text);
        full.hear("where is the coffee machine?");
        let m5 = full.act(&sim, None).unwrap();
        assert_eq!(m5.kind, MessageKind::Answer);
        assert_eq!(m5.hint.unwrap().requested, ObjectType::CoffeeMachine);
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
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        for _ in 0..8 {
            let d = direction(&h(2.0, 0.0), &mut rng);
            assert_eq!(crate::listen::offset(&d), Some((2.0, 0.0)), "{d}");
            let d = direction(&h(-1.0, -1.5), &mut rng);
            assert_eq!(crate::listen::offset(&d), Some((-1.0, -1.5)), "{d}");
        }
        assert_eq!(direction(&h(0.2, 0.1), &mut rng), "right next to you");
    }
}
