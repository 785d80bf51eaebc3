//! The commander/follower conversation of a game, aligned with the expert's
//! plan.
//!
//! [`generate`] writes an opening (greetings, "what's my task?"), the task
//! statement ([`statement::statement`], many paraphrases per family), then for
//! each plan step the talk around it: an instruction when the follower reaches
//! the step, location hints computed from the initial scene
//! ([`location::hint`]), follower questions ("where is the knife?", "which
//! plate?", "what next?"), acknowledgements, occasional corrections ("no, the
//! other mug", "that's a cup, I need the mug"), fillers, and a closing.
//! [`Style::varied`] adds the turns people take beyond these: indirect and
//! two-part task statements, two instructions in one message, slips corrected
//! at once, TEACh players' object names ([`names::folk`]), unsure hints and
//! answers after a look. Their rates are 0 in [`Style::default`], and a rate
//! of 0 draws nothing, so the standard dialogs are draw for draw what they
//! were without them.
//!
//! Invariants: `at` values are non-decreasing and lie in `[0, last step at]`
//! (0 for an empty plan); the output depends only on the inputs and the rng
//! state (same seed, same dialog); content choices draw from `rng`, noise from
//! a generator seeded once from it, so noise rates never change content; with
//! [`Style::clean`] no word is altered. Location hints describe the initial
//! scene, so they are given only before an object's first pickup.

pub mod location;
pub mod names;
pub mod noise;
pub mod statement;
pub mod templates;
#[cfg(test)]
mod tests;
mod utterance;
mod vocabulary;

pub use utterance::{Speaker, Utterance};
pub use vocabulary::vocabulary;

use crate::catalog::ObjectType as T;
use crate::subgoal::{Subgoal, Verb};
use crate::task::Task;
use crate::world::{ObjectId, World};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::collections::BTreeSet;
use templates as tp;

/// One step of the expert's plan.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlanStep {
    /// What the step does.
    pub subgoal: Subgoal,
    /// The object it acts on (in the initial world; a slice step may name its source).
    pub object: ObjectId,
    /// Index of the follower action where this step starts.
    pub at: u32,
}

/// How people talk: noise rates (per word or per utterance) and how often
/// each kind of turn happens (probabilities in [0, 1]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Style {
    /// Per word: a typo (swap, drop or double a letter).
    pub typo_rate: f64,
    /// Per utterance: all lower case.
    pub lowercase_rate: f64,
    /// Per utterance: final punctuation dropped.
    pub drop_punct_rate: f64,
    /// Per eligible word: chat spelling ("u", "pls", "ok").
    pub slang_rate: f64,
    /// Per step: the commander gives an instruction.
    pub instruction_rate: f64,
    /// Per pickup: a location hint comes with it.
    pub hint_rate: f64,
    /// Per pickup: the follower asks where the object is (half this rate per
    /// other step: "what next?").
    pub question_rate: f64,
    /// Per pickup: the commander corrects the choice.
    pub correction_rate: f64,
    /// Per step: a filler or acknowledgement.
    pub chatter_rate: f64,
    /// Per dialog: the task stated indirectly, by a need or a wish ("I'm
    /// hungry, toast would be great").
    pub indirect_rate: f64,
    /// Per dialog (Breakfast, Sandwich, Salad, the Put All families): the task
    /// named in a word first, its details after the follower asks.
    pub split_rate: f64,
    /// Per instruction: the next instructed step said in the same message
    /// ("Grab the knife, then slice the bread.").
    pub merge_rate: f64,
    /// Per instruction naming a type with a confusable one: the commander
    /// names the wrong one and corrects itself ("Grab the cup. Sorry, mug!").
    pub slip_rate: f64,
    /// Per object noun: a TEACh player's name ("coffee cup", "cutting knife").
    pub folk_rate: f64,
    /// Per location hint: an unsure one ("I think it's in the fridge").
    pub hedge_rate: f64,
    /// Per answer to "where is it?": the commander looks it up first ("One
    /// sec, let me look.").
    pub late_rate: f64,
}

impl Default for Style {
    fn default() -> Style {
        Style {
            typo_rate: 0.05,
            lowercase_rate: 0.8,
            drop_punct_rate: 0.4,
            slang_rate: 0.15,
            instruction_rate: 0.7,
            hint_rate: 0.5,
            question_rate: 0.3,
            correction_rate: 0.06,
            chatter_rate: 0.3,
            indirect_rate: 0.0,
            split_rate: 0.0,
            merge_rate: 0.0,
            slip_rate: 0.0,
            folk_rate: 0.0,
            hedge_rate: 0.0,
            late_rate: 0.0,
        }
    }
}

impl Style {
    /// The default noise and turn rates with the varied turns people take
    /// beyond them: indirect and two-part task statements, several steps in
    /// one message, the commander's slips, TEACh players' names, unsure
    /// hints and answers given after a look.
    pub fn varied() -> Style {
        Style {
            indirect_rate: 0.3,
            split_rate: 0.35,
            merge_rate: 0.3,
            slip_rate: 0.12,
            folk_rate: 0.2,
            hedge_rate: 0.3,
            late_rate: 0.3,
            ..Style::default()
        }
    }

    /// The default turn rates with no noise at all.
    pub fn clean() -> Style {
        Style {
            typo_rate: 0.0,
            lowercase_rate: 0.0,
            drop_punct_rate: 0.0,
            slang_rate: 0.0,
            ..Style::default()
        }
    }
}

/// The dialog builder: content rng, noise rng, style, output.
struct Talk<'a> {
    rng: &'a mut ChaCha8Rng,
    noise: ChaCha8Rng,
    style: &'a Style,
    out: Vec<Utterance>,
    /// Objects whose location was already given.
    hinted: BTreeSet<ObjectId>,
    /// Objects picked up by an earlier step (no longer where the scene has them).
    moved: BTreeSet<ObjectId>,
    /// The plan step whose instruction an earlier message already gave.
    told_ahead: Option<usize>,
}

impl Talk<'_> {
    fn pick(&mut self, t: &[&str]) -> String {
        t[self.rng.random_range(0..t.len())].to_string()
    }
    fn chance(&mut self, p: f64) -> bool {
        p > 0.0 && self.rng.random_bool(p.min(1.0))
    }
    fn say(&mut self, speaker: Speaker, text: &str, at: u32) {
        let at = self.out.last().map_or(at, |u| u.at.max(at));
        let text = statement::capitalise_sentences(text);
        let text = noise::apply(&text, self.style, &mut self.noise);
        self.out.push(Utterance { speaker, text, at });
    }
    fn noun(&mut self, t: T) -> String {
        names::folk_name(t, self.rng, self.style.folk_rate)
            .unwrap_or_else(|| names::noun(t, self.rng))
    }
    fn loc(&mut self, world: &World, id: ObjectId) -> (String, String) {
        let h = location::hint(world, id);
        let loc = location::phrase(&h, &mut |n| self.rng.random_range(0..n));
        let np = loc
            .strip_prefix("in ")
            .or_else(|| loc.strip_prefix("on "))
            .unwrap_or(&loc)
            .to_string();
        (loc, np)
    }
}

/// Generates the dialog of a game: `task` in the initial `world`, following
/// `plan` (steps in order, `at` non-decreasing; every step's object must be an
/// object of `world`, or this panics on the index).
pub fn generate(
    task: &Task,
    world: &World,
    plan: &[PlanStep],
    rng: &mut ChaCha8Rng,
    style: &Style,
) -> Vec<Utterance> {
    let noise = ChaCha8Rng::seed_from_u64(rng.random());
    let mut t = Talk {
        rng,
        noise,
        style,
        out: vec![],
        hinted: BTreeSet::new(),
        moved: BTreeSet::new(),
        told_ahead: None,
    };
    let last = plan.iter().map(|s| s.at).max().unwrap_or(0);
    opening(&mut t, task);
    for (i, step) in plan.iter().enumerate() {
        let at = step.at.min(last);
        let next_at = plan.get(i + 1).map_or(last, |s| s.at.min(last));
        // The next step the commander would instruct, for a merged message.
        let ahead = plan
            .iter()
            .enumerate()
            .skip(i + 1)
            .find(|(_, s)| s.subgoal.verb != Verb::Navigate)
            .map(|(j, s)| (j, s, world.obj(s.object).kind));
        step_talk(&mut t, world, (i, step), ahead, at, next_at);
    }
    closing(&mut t, last);
    t.out
}

fn opening(t: &mut Talk, task: &Task) {
    use Speaker::*;
    match t.rng.random_range(0..4) {
        0 => {
            let g = t.pick(tp::COMMANDER_GREET);
            t.say(Commander, &g, 0);
        }
        1 => {
            let g = t.pick(tp::FOLLOWER_OPEN);
            t.say(Follower, &g, 0);
        }
        2 => {
            let g = t.pick(tp::FOLLOWER_OPEN);
            t.say(Follower, &g, 0);
            let c = t.pick(tp::COMMANDER_GREET);
            t.say(Commander, &c, 0);
            if t.chance(0.5) {
                let a = t.pick(tp::FOLLOWER_ASK_TASK);
                t.say(Follower, &a, 0);
            }
        }
        _ => {}
    }
    let short = statement::short_templates(task.family());
    if !short.is_empty() && t.chance(t.style.split_rate) {
        let first = t.pick(short);
        t.say(Commander, &first, 0);
        let ask = t.pick(tp::DETAILS_ASK);
        t.say(Follower, &ask, 0);
    }
    let wording = statement::Wording {
        indirect: t.chance(t.style.indirect_rate),
        folk_rate: t.style.folk_rate,
    };
    let s = statement::worded(task, t.rng, wording);
    t.say(Commander, &s, 0);
    if t.chance(t.style.chatter_rate) {
        let a = t.pick(tp::ACK);
        t.say(Follower, &a, 0);
    }
}

/// The next instructed step after the current one: its index, the step and
/// its acted-on object's type.
type Ahead<'p> = Option<(usize, &'p PlanStep, T)>;

fn step_talk(
    t: &mut Talk,
    world: &World,
    (i, step): (usize, &PlanStep),
    ahead: Ahead,
    at: u32,
    next_at: u32,
) {
    use Speaker::*;
    let verb = step.subgoal.verb;
    if verb == Verb::Navigate {
        return;
    }
    // Instructed already, in the previous instruction's message.
    let told = t.told_ahead.take_if(|j| *j == i).is_some();
    let kind = step.subgoal.class;
    let o = t.noun(kind);
    let obj = world.obj(step.object);
    let others = world
        .live()
        .filter(|x| x.kind == obj.kind && x.id != obj.id)
        .count();
    let pickup = verb == Verb::Pickup;
    // Hints describe the initial scene: only for objects not yet moved.
    let unmoved = !t.moved.contains(&step.object);
    if pickup {
        t.moved.insert(step.object);
    }
    let ask = if pickup {
        t.style.question_rate
    } else {
        t.style.question_rate * 0.5
    };
    if !told && t.chance(ask) {
        if pickup && unmoved {
            let q = t.pick(tp::WHERE).replace("{o}", &o);
            t.say(Follower, &q, at);
            if t.chance(t.style.late_rate) {
                let h = t.pick(tp::HOLD_ON);
                t.say(Commander, &h, at);
            }
            hint(t, world, step.object, &o, at);
        } else {
            let q = t.pick(tp::NEXT);
            t.say(Follower, &q, at);
            instruct(t, (verb, kind, obj.kind), &o, ahead, at);
        }
    } else if told || t.chance(instruction_rate(t.style, verb)) {
        if !told {
            instruct(t, (verb, kind, obj.kind), &o, ahead, at);
        }
        let fresh = unmoved && !t.hinted.contains(&step.object);
        if pickup && fresh && obj.parent.is_some() && t.chance(t.style.hint_rate) {
            hint(t, world, step.object, &o, at);
        }
        if verb == Verb::Pickup && others > 0 && t.chance(t.style.question_rate * 0.5) {
            let q = t.pick(tp::WHICH).replace("{o}", &o);
            t.say(Follower, &q, at);
            let (loc, _) = t.loc(world, step.object);
            let a = t.pick(tp::WHICH_ANSWER);
            t.say(Commander, &a.replace("{o}", &o).replace("{loc}", &loc), at);
        } else if t.chance(t.style.chatter_rate) {
            let a = t.pick(tp::ACK);
            t.say(Follower, &a, at);
        }
    }
    if verb == Verb::Pickup && t.chance(t.style.correction_rate) {
        correct(t, world, kind, &o, others, next_at);
    }
    if t.chance(t.style.chatter_rate * 0.5) {
        let (who, table) = if t.chance(0.5) {
            let f = t.chance(0.5);
            (Follower, if f { tp::DONE } else { tp::FOLLOWER_FILLER })
        } else {
            let p = t.chance(0.6);
            (Commander, if p { tp::PRAISE } else { tp::COMMANDER_FILLER })
        };
        let f = t.pick(table);
        t.say(who, &f, next_at);
    }
}

/// How often the commander instructs a step of this verb.
fn instruction_rate(style: &Style, verb: Verb) -> f64 {
    match verb {
        Verb::Pickup | Verb::Slice | Verb::Place | Verb::ToggleOn | Verb::Pour => {
            style.instruction_rate
        }
        _ => style.instruction_rate * 0.25,
    }
}

/// One instruction's text: `verb` on `class` (noun `o`); `target` is the
/// acted-on object's type.
fn instruction_text(t: &mut Talk, (verb, class, target): (Verb, T, T), o: &str) -> String {
    let inside = location::holds_inside(target);
    let ins = t.pick(tp::instruction(verb, class));
    ins.replace("{o}", o)
        .replace("{prep}", if inside { "in" } else { "on" })
}

/// The commander's instruction for one step (verb, class, acted-on type),
/// with the varied style's turns: a slip corrected at once, or the next
/// instructed step (`ahead`) in the same message.
fn instruct(t: &mut Talk, step: (Verb, T, T), o: &str, ahead: Ahead, at: u32) {
    let wrong = tp::confusable(step.1).first().copied();
    if let Some(w) = wrong.filter(|_| t.chance(t.style.slip_rate)) {
        let wn = t.noun(w);
        let ins = instruction_text(t, step, &wn);
        let fix = t.pick(tp::SELF_CORRECT);
        let fix = fix.replace("{o}", o).replace("{w}", &wn);
        t.say(Speaker::Commander, &format!("{ins} {fix}"), at);
        return;
    }
    let mut ins = instruction_text(t, step, o);
    if let Some((j, next, target)) = ahead.filter(|_| t.chance(t.style.merge_rate)) {
        let (verb, class) = (next.subgoal.verb, next.subgoal.class);
        let no = t.noun(class);
        let second = instruction_text(t, (verb, class, target), &no);
        // "Now ...", "Then ..." lose their lead after the joining words.
        let second = ["Now ", "Then ", "First ", "Next ", "And "]
            .iter()
            .find_map(|lead| second.strip_prefix(lead))
            .unwrap_or(&second);
        let join = t.pick(tp::THEN);
        let first = ins.trim_end_matches(['.', '!']);
        ins = format!("{first}{join}{}", statement::lower_first(second));
        t.told_ahead = Some(j);
    }
    t.say(Speaker::Commander, &ins, at);
}

/// The commander says where object `id` is.
fn hint(t: &mut Talk, world: &World, id: ObjectId, o: &str, at: u32) {
    t.hinted.insert(id);
    let (loc, np) = t.loc(world, id);
    let table = if t.chance(t.style.hedge_rate) {
        tp::HEDGED_HINT
    } else {
        tp::HINT
    };
    let h = t.pick(table);
    let h = h
        .replace("{o}", o)
        .replace("{loc}", &loc)
        .replace("{np}", &np);
    t.say(Speaker::Commander, &h, at);
}

/// A correction after a pickup: a confusable type in the scene, or the other
/// object of the same type; the follower apologises.
fn correct(t: &mut Talk, world: &World, kind: T, o: &str, others: usize, at: u32) {
    let wrong: Vec<T> = tp::confusable(kind)
        .iter()
        .copied()
        .filter(|w| world.live().any(|x| x.kind == *w))
        .collect();
    let c = match wrong.first() {
        Some(&w) if others == 0 || t.chance(0.5) => {
            let wn = t.noun(w);
            let c = t.pick(tp::CORRECT_WRONG);
            Some(c.replace("{w}", &wn).replace("{o}", o))
        }
        _ if others > 0 => Some(t.pick(tp::CORRECT_OTHER).replace("{o}", o)),
        _ => None,
    };
    if let Some(c) = c {
        t.say(Speaker::Commander, &c, at);
        let s = t.pick(tp::SORRY);
        t.say(Speaker::Follower, &s, at);
    }
}

fn closing(t: &mut Talk, last: u32) {
    use Speaker::*;
    if t.chance(0.7) {
        let f = t.pick(tp::FOLLOWER_CLOSE);
        t.say(Follower, &f, last);
    }
    let c = t.pick(tp::COMMANDER_CLOSE);
    t.say(Commander, &c, last);
    if t.chance(0.3) {
        let b = t.pick(tp::BYE);
        t.say(Follower, &b, last);
    }
}
