//! What a TATC follower understands in one commander message: whether the task
//! is finished, the step it asks for (expanded into subgoals), a correction of
//! the follower's last choice, and where the object is.
//!
//! The reading is rule-based, sentence by sentence, on the lexicon's fuzzy object
//! names ([`crate::planner::lexicon`]):
//!
//! - The first sentence that asks for something is the step. A step that names a
//!   state ("rinse the mug", "toast the bread slice", "boil the potato") expands
//!   into the interactions that reach it; a plain action ("open the fridge", "put
//!   the knife on the counter") is that action.
//! - "No, not that mug, the other one" corrects the instance; "that's not a knife"
//!   corrects the class.
//! - "The mug is 2.0 m ahead and 1.5 m to your left", "it's inside the fridge",
//!   "next to the sink", "right next to you": where the object is, as offsets in
//!   metres from the follower (ahead, left), a container it is in, or a landmark
//!   it is near.
//! - "we're done, you can stop": the task is finished.
//!
//! Invariant: pure functions of the text (and the object types the dialog has
//! mentioned before); nothing here reads the home.

use crate::planner::lexicon::{instruction, mentions, word_matches, words};
use crate::planner::recipes::{cook_in_microwave, cook_on_stove};
use hearth_env::catalog::{Affordances, ObjectType as T};
use hearth_env::subgoal::{Subgoal, Verb};

/// A correction of the follower's last choice.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Correction {
    /// Not that instance: another object of this type.
    Other(T),
    /// What the follower took is not of this type.
    NotA(T),
}

/// Where an object is, as the commander said it.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Whereabouts {
    /// The object the location is about (the step's object when none is named).
    pub object: Option<T>,
    /// Metres (ahead, to the left) of the follower; negative: behind, to the right.
    pub offset: Option<(f32, f32)>,
    /// The closed container it is in.
    pub inside: Option<T>,
    /// A landmark it is near or on.
    pub near: Option<T>,
}

impl Whereabouts {
    /// Whether it says anything about a place.
    pub fn is_empty(&self) -> bool {
        self.offset.is_none() && self.inside.is_none() && self.near.is_none()
    }
}

/// What one commander message says, as the follower reads it.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Heard {
    /// The task is finished: stop.
    pub done: bool,
    /// The step asked for, as subgoals (empty when the message asks for nothing).
    pub steps: Vec<Subgoal>,
    /// The step's sentence, lower case (to tell a repeated step from a new one).
    pub step_text: String,
    /// A correction of the follower's last choice.
    pub correction: Option<Correction>,
    /// Where things are: the step's object, and others the message places (a
    /// receptacle to put it on), one entry per object, in the order said.
    pub locations: Vec<Whereabouts>,
    /// The commander said it does not know where the object is.
    pub unknown_location: bool,
}

fn sg(verb: Verb, class: T) -> Subgoal {
    Subgoal { verb, class }
}

/// The message's sentences (split at . ! ? ; but not inside numbers like 2.0).
pub fn sentences(text: &str) -> Vec<String> {
    let chars: Vec<char> = text.chars().collect();
    let mut out = Vec::new();
    let mut cur = String::new();
    for (i, &c) in chars.iter().enumerate() {
        let in_number = c == '.'
            && i > 0
            && chars[i - 1].is_ascii_digit()
            && chars.get(i + 1).is_some_and(|d| d.is_ascii_digit());
        if matches!(c, '.' | '!' | '?' | ';') && !in_number {
            if !cur.trim().is_empty() {
                out.push(cur.trim().to_string());
            }
            cur.clear();
        } else {
            cur.push(c);
        }
    }
    if !cur.trim().is_empty() {
        out.push(cur.trim().to_string());
    }
    out
}

/// Whether a keyword is among the words: the word itself, or a near spelling
/// that is not the name of an object ("bowl" is not "boil", "plate" not "place").
fn has(ws: &[String], k: &str) -> bool {
    ws.iter()
        .any(|w| w == k || (word_matches(w, k) && mentions(w).is_empty()))
}

fn has_exact(ws: &[String], k: &str) -> bool {
    ws.iter().any(|w| w == k)
}

/// Verbs of instructions that the fuzzy object names could take for objects
/// ("place" is one letter from "plate", "boil" from "bowl").
const VERBS: [&str; 14] = [
    "place", "boil", "put", "pour", "cook", "fill", "slice", "open", "close", "turn", "grab",
    "take", "bring", "serve",
];

/// Object mentions with slices read as the sliced type ("tomato slice", "slices
/// of bread", "sliced potato" -> TomatoSliced, BreadSliced, PotatoSliced).
pub fn objects(text: &str) -> Vec<(usize, T)> {
    let ws = words(text);
    let verb = |i: usize| ws.get(i).is_some_and(|w| VERBS.contains(&w.as_str()));
    let sliced = |t: T| t.info().slices_into.map(|(s, _)| s);
    let is_slice = |i: usize| ws.get(i).is_some_and(|w| w.starts_with("slice"));
    mentions(text)
        .into_iter()
        .filter(|&(i, _)| !verb(i))
        .map(|(i, t)| match sliced(t) {
            Some(s)
                if is_slice(i + 1)
                    || (i >= 1 && is_slice(i - 1))
                    || (i >= 2 && ws[i - 1] == "of" && is_slice(i - 2))
                    || (i >= 3
                        && ws[i - 1] == "cooked"
                        && ws[i - 2] == "of"
                        && is_slice(i - 3)) =>
            {
                (i, s)
            }
            _ => (i, t),
        })
        .collect()
}

/// Containers that carry water to a plant, in the order a follower would try them.
const FILLABLE: [T; 8] = [
    T::WateringCan,
    T::Cup,
    T::Mug,
    T::Bowl,
    T::Pot,
    T::Kettle,
    T::Bottle,
    T::WineBottle,
];

fn fill_at_sink(out: &mut Vec<Subgoal>, x: T) {
    out.extend([
        sg(Verb::Pickup, x),
        sg(Verb::Place, T::Sink),
        sg(Verb::ToggleOn, T::Faucet),
        sg(Verb::ToggleOff, T::Faucet),
    ]);
}

/// The subgoals of one step sentence; `mentioned` are the types the dialog named
/// before (they choose the container for water and the microwave over the stove).
pub fn step_subgoals(sentence: &str, mentioned: &[T]) -> Vec<Subgoal> {
    let ws = words(sentence);
    let m = objects(sentence);
    let first = m.first().map(|&(_, t)| t);
    let w = |k: &str| has(&ws, k);
    let mut out = Vec::new();
    let plant = m.iter().any(|&(_, t)| t == T::HousePlant);
    if (w("rinse") || w("wash") || w("clean")) && first.is_some() {
        fill_at_sink(&mut out, first.unwrap_or(T::Mug));
    } else if w("fill") && w("coffee") || w("coffee") && w("make") {
        let x = first.filter(|t| *t != T::CoffeeMachine).unwrap_or(T::Mug);
        out.extend([
            sg(Verb::Pickup, x),
            sg(Verb::Place, T::CoffeeMachine),
            sg(Verb::ToggleOn, T::CoffeeMachine),
        ]);
    } else if plant && (w("water") || w("pour")) {
        let c = mentioned
            .iter()
            .chain(m.iter().map(|(_, t)| t))
            .copied()
            .find(|t| FILLABLE.contains(t))
            .unwrap_or(T::Cup);
        fill_at_sink(&mut out, c);
        out.extend([sg(Verb::Pickup, c), sg(Verb::Pour, T::HousePlant)]);
    } else if w("fill") && w("water") {
        fill_at_sink(&mut out, first.unwrap_or(T::Cup));
    } else if has_exact(&ws, "toast") && !w("put") && !w("place") {
        out.extend([
            sg(Verb::Pickup, T::BreadSliced),
            sg(Verb::Place, T::Toaster),
            sg(Verb::ToggleOn, T::Toaster),
            sg(Verb::ToggleOff, T::Toaster),
        ]);
    } else if w("boil") {
        // In a bowl of water in the microwave (a bowl fits any sink; a pot may
        // not), unless the sentence itself says pot or stove.
        let x = first
            .filter(|t| !matches!(t, T::Pot | T::StoveBurner | T::Microwave | T::Bowl))
            .unwrap_or(T::Potato);
        let stove = m.iter().any(|&(_, t)| matches!(t, T::Pot | T::StoveBurner));
        if stove {
            fill_at_sink(&mut out, T::Pot);
            out.extend([
                sg(Verb::Pickup, T::Pot),
                sg(Verb::Place, T::StoveBurner),
                sg(Verb::Pickup, x),
                sg(Verb::Place, T::Pot),
                sg(Verb::ToggleOn, T::StoveBurner),
            ]);
        } else {
            fill_at_sink(&mut out, T::Bowl);
            out.extend([
                sg(Verb::Pickup, T::Bowl),
                sg(Verb::Open, T::Microwave),
                sg(Verb::Place, T::Microwave),
                sg(Verb::Pickup, x),
                sg(Verb::Place, T::Bowl),
                sg(Verb::Close, T::Microwave),
                sg(Verb::ToggleOn, T::Microwave),
                sg(Verb::ToggleOff, T::Microwave),
            ]);
        }
    } else if w("cook") || w("fry") || w("microwave") {
        let x = first
            .filter(|t| !matches!(t, T::Microwave | T::StoveBurner | T::Pan))
            .unwrap_or(T::PotatoSliced);
        out.push(sg(Verb::Pickup, x));
        if mentioned.contains(&T::Microwave) || w("microwave") {
            cook_in_microwave(&mut out);
        } else {
            cook_on_stove(&mut out);
        }
    } else if (w("slice") || w("cut")) && !w("put") && !w("place") {
        let food = m
            .iter()
            .map(|&(_, t)| t)
            .find(|t| t.info().slices_into.is_some())
            .or_else(|| m.iter().find_map(|&(_, t)| t.slice_source()));
        if let Some(f) = food {
            let knife = if mentioned.contains(&T::ButterKnife) {
                T::ButterKnife
            } else {
                T::Knife
            };
            // The knife stays in hand: the next step puts it down if it needs the hand.
            out.extend([sg(Verb::Pickup, knife), sg(Verb::Slice, f)]);
        }
    } else if (w("put") || w("place") || w("set") || w("bring") || w("move") || w("serve"))
        && m.len() >= 2
    {
        let prep = ws
            .iter()
            .position(|w| matches!(w.as_str(), "on" | "in" | "into" | "onto" | "inside"));
        let (before, after): (Vec<T>, Vec<T>) = match prep {
            Some(p) => (
                m.iter().filter(|(i, _)| *i < p).map(|&(_, t)| t).collect(),
                m.iter().filter(|(i, _)| *i > p).map(|&(_, t)| t).collect(),
            ),
            None => (vec![m[0].1], vec![m[m.len() - 1].1]),
        };
        if let (Some(&x), Some(&y)) = (before.first(), after.first()) {
            out.extend([sg(Verb::Pickup, x), sg(Verb::Place, y)]);
        }
    } else if let Some((verb, class)) = instruction(sentence) {
        // A plain action ("open the fridge", "pick up the knife", "turn on the stove").
        let class = match verb {
            Verb::Pickup => first.or(class),
            _ => class,
        };
        if let Some(c) = class {
            out.push(sg(verb, c));
        }
    }
    out
}

/// Another way to do a step that was done and is still unmet (`attempt` 1 is
/// the first time it is told again): a mug that stays without coffee may hold
/// water, so it is emptied into the sink before it goes into the machine.
pub fn retry(steps: &[Subgoal], attempt: u32) -> Vec<Subgoal> {
    let mut out = steps.to_vec();
    if attempt == 0 {
        return out;
    }
    let coffee = out
        .iter()
        .position(|g| g.verb == Verb::Place && g.class == T::CoffeeMachine);
    if let Some(k) = coffee {
        if k == 0 || out[k - 1].verb != Verb::Pour {
            out.insert(k, sg(Verb::Pour, T::Sink));
        }
    }
    out
}

/// A step sentence without the fillers a commander puts in front ("now", "next,",
/// "okay", "please", "remember"), so a repeated step reads as the same step.
pub fn step_key(sentence: &str) -> String {
    const FILLERS: [&str; 8] = [
        "now", "next", "okay", "ok", "please", "remember", "then", "so",
    ];
    let ws = words(sentence);
    let start = ws
        .iter()
        .position(|w| !FILLERS.contains(&w.as_str()))
        .unwrap_or(ws.len());
    ws[start..].join(" ")
}

/// A sentence that says where something is or how it is ("the plate is in the
/// cabinet", "it's inside the fridge", "you'll find the mug ...", "look for the
/// knife ..."), not an instruction.
fn states_a_place(ws: &[String]) -> bool {
    let w = |i: usize| ws.get(i).map_or("", String::as_str);
    (w(0) == "the" && (has_exact(ws, "is") || has_exact(ws, "are")))
        || matches!(w(0), "it's" | "it" | "there's")
        || (w(0) == "you'll" && w(1) == "find")
        || (w(0) == "look" && w(1) == "for")
}

fn is_done(ws: &[String]) -> bool {
    let stop = has_exact(ws, "stop");
    let done = has_exact(ws, "done") || has_exact(ws, "finished") || has_exact(ws, "everything");
    (stop && (done || has_exact(ws, "can") || has_exact(ws, "now")))
        || (done && (has_exact(ws, "all") || has_exact(ws, "we're") || has_exact(ws, "that's")))
}

fn correction(sentence: &str) -> Option<Correction> {
    let ws = words(sentence);
    let low = sentence.to_lowercase();
    let negated = ws.first().is_some_and(|w| w == "no" || w == "nope")
        || low.contains("not that")
        || low.contains("that's not")
        || low.contains("that is not")
        || low.contains("isn't")
        || has_exact(&ws, "wrong");
    if !negated {
        return None;
    }
    let t = objects(sentence).first().map(|&(_, t)| t)?;
    if has_exact(&ws, "other") || has_exact(&ws, "another") || has_exact(&ws, "different") {
        Some(Correction::Other(t))
    } else if low.contains("not a ")
        || low.contains("not an ")
        || low.contains("isn't a")
        || low.contains("isn't an")
    {
        Some(Correction::NotA(t))
    } else {
        Some(Correction::Other(t))
    }
}

/// Tokens for distances: lower case, split at white space and commas, with
/// sentence punctuation trimmed but decimal points kept ("2.0m" -> "2.0", "m").
fn distance_tokens(text: &str) -> Vec<String> {
    let mut out = Vec::new();
    for raw in text
        .to_lowercase()
        .split(|c: char| c.is_whitespace() || c == ',')
    {
        let t = raw.trim_matches(|c: char| !c.is_alphanumeric() && c != '.');
        let t = t.trim_end_matches('.');
        if t.is_empty() {
            continue;
        }
        // "2.0m" -> "2.0" "m"
        let split = t
            .char_indices()
            .find(|&(i, c)| i > 0 && c.is_alphabetic() && t[..i].parse::<f32>().is_ok());
        match split {
            Some((i, _)) => {
                out.push(t[..i].to_string());
                out.push(t[i..].to_string());
            }
            None => out.push(t.to_string()),
        }
    }
    out
}

/// Offsets in metres (ahead, left) from phrases like "2.0 m ahead and 1.5 m to
/// your left", "3 metres behind you", "1 m on the right"; "right next to you" is
/// (0, 0).
pub fn offset(text: &str) -> Option<(f32, f32)> {
    let ts = distance_tokens(text);
    let unit = |s: &str| matches!(s, "m" | "metre" | "metres" | "meter" | "meters");
    let (mut ahead, mut left, mut any) = (0.0f32, 0.0f32, false);
    let mut i = 0;
    while i < ts.len() {
        let Ok(v) = ts[i].parse::<f32>() else {
            i += 1;
            continue;
        };
        if !ts.get(i + 1).is_some_and(|u| unit(u)) {
            i += 1;
            continue;
        }
        // The direction words up to the next number.
        let mut j = i + 2;
        let mut dir = None;
        while j < ts.len() && ts[j].parse::<f32>().is_err() {
            let d = match ts[j].as_str() {
                "ahead" | "forward" | "front" => Some((1.0, 0.0)),
                "behind" | "back" | "backwards" => Some((-1.0, 0.0)),
                "left" => Some((0.0, 1.0)),
                "right" => Some((0.0, -1.0)),
                _ => None,
            };
            if dir.is_none() {
                dir = d;
            }
            j += 1;
        }
        if let Some((a, l)) = dir {
            ahead += a * v;
            left += l * v;
            any = true;
        }
        i = j;
    }
    let low = text.to_lowercase();
    if !any
        && (low.contains("next to you")
            || low.contains("right here")
            || low.contains("in front of you"))
    {
        return Some((0.0, 0.0));
    }
    any.then_some((ahead, left))
}

fn container(t: T) -> bool {
    t.has(Affordances::OPENABLE)
}

fn whereabouts(sentence: &str, step_object: Option<T>) -> Whereabouts {
    let ws = words(sentence);
    // A statement of where something is ("the knife is next to the sink", "you'll
    // find it in the fridge"), not a how-to ("cook it in a pot on the stove").
    let states = ["is", "are", "it's", "find", "look", "see", "there's"]
        .iter()
        .any(|k| has_exact(&ws, k));
    let m = objects(sentence);
    let mut w = Whereabouts {
        offset: offset(sentence),
        ..Whereabouts::default()
    };
    for &(i, t) in &m {
        let before = |k: usize| i.checked_sub(k).and_then(|j| ws.get(j)).map(String::as_str);
        let prep1 = before(1);
        let prep2 = before(2);
        let after_in = matches!(prep1, Some("inside" | "in" | "into"))
            || matches!((prep2, prep1), (Some("inside" | "in"), Some("the" | "a")));
        let after_near = matches!(prep1, Some("near" | "by" | "beside" | "of" | "on" | "at"))
            || matches!(
                (prep2, prep1),
                (
                    Some("near" | "by" | "beside" | "of" | "on" | "at" | "to"),
                    Some("the" | "a")
                )
            );
        if after_in && container(t) && w.inside.is_none() && Some(t) != step_object && states {
            w.inside = Some(t);
        } else if after_near && w.near.is_none() && Some(t) != step_object && states {
            w.near = Some(t);
        } else if w.object.is_none() && !after_in && !after_near {
            w.object = Some(t);
        }
    }
    w.object = w.object.or(step_object);
    w
}

/// Reads one commander message; `mentioned` are the object types the dialog named
/// before it.
pub fn hear(text: &str, mentioned: &[T]) -> Heard {
    let mut h = Heard::default();
    let mut step_object = None;
    for s in sentences(text) {
        let ws = words(&s);
        let low = s.to_lowercase();
        if is_done(&ws) {
            h.done = true;
            continue;
        }
        if h.correction.is_none() {
            if let Some(c) = correction(&s) {
                h.correction = Some(c);
                step_object = step_object.or(match c {
                    Correction::Other(t) | Correction::NotA(t) => Some(t),
                });
                continue;
            }
        }
        if low.contains("can't tell")
            || low.contains("cannot tell")
            || low.contains("don't know where")
            || low.contains("not sure where")
        {
            h.unknown_location = true;
            step_object = step_object.or(objects(&s).first().map(|&(_, t)| t));
            continue;
        }
        if h.steps.is_empty() && !states_a_place(&ws) {
            let steps = step_subgoals(&s, mentioned);
            if !steps.is_empty() {
                // The object of the sentence (what "it" in the location refers to).
                step_object = objects(&s)
                    .first()
                    .map(|&(_, t)| t)
                    .or(steps.first().map(|g| g.class));
                h.steps = steps;
                h.step_text = step_key(&low);
                // "Pick up the knife 2 m to your left": a distance in the step itself.
                if let Some(o) = offset(&s) {
                    h.locations.push(Whereabouts {
                        object: step_object,
                        offset: Some(o),
                        ..Whereabouts::default()
                    });
                }
                continue;
            }
        }
        // "The slice is not on the plate": why a step is unmet, not a place.
        if has_exact(&ws, "not") || has_exact(&ws, "isn't") || has_exact(&ws, "needs") {
            continue;
        }
        let w = whereabouts(&s, step_object);
        if w.is_empty() {
            continue;
        }
        // One entry per object: a later sentence with distances improves it.
        match h.locations.iter_mut().find(|l| l.object == w.object) {
            Some(l) if l.offset.is_none() && w.offset.is_some() => {
                let o = l.offset;
                *l = w;
                l.offset = l.offset.or(o);
            }
            Some(_) => {}
            None => h.locations.push(w),
        }
    }
    for l in &mut h.locations {
        l.object = l.object.or(step_object);
    }
    h
}

#[cfg(test)]
mod tests {
    use super::*;

    fn heard(text: &str) -> Heard {
        hear(text, &[])
    }

    #[test]
    fn sentences_split_at_punctuation_but_not_inside_numbers() {
        assert_eq!(
            sentences("Rinse the mug. It is 2.0 m ahead! Done?"),
            vec!["Rinse the mug", "It is 2.0 m ahead", "Done"]
        );
    }

    #[test]
    fn state_steps_expand_into_their_interactions() {
        let h = heard("Rinse the mug. The mug is dirty. Rinse with water.");
        assert_eq!(
            h.steps,
            vec![
                sg(Verb::Pickup, T::Mug),
                sg(Verb::Place, T::Sink),
                sg(Verb::ToggleOn, T::Faucet),
                sg(Verb::ToggleOff, T::Faucet),
            ]
        );
        assert_eq!(
            heard("Put a Tomato slice on the plate").steps,
            vec![sg(Verb::Pickup, T::TomatoSliced), sg(Verb::Place, T::Plate)]
        );
        assert_eq!(
            heard("Slice the tomato. The tomato needs to be sliced. Use a knife.").steps,
            vec![sg(Verb::Pickup, T::Knife), sg(Verb::Slice, T::Tomato)]
        );
        let toast = heard("Toast the Bread slice").steps;
        assert_eq!(toast[0], sg(Verb::Pickup, T::BreadSliced));
        assert!(toast.contains(&sg(Verb::ToggleOn, T::Toaster)));
        let coffee = heard("Fill the mug with coffee").steps;
        assert_eq!(coffee.last(), Some(&sg(Verb::ToggleOn, T::CoffeeMachine)));
        let plant = hear("Water the plant", &[T::Bowl]).steps;
        assert_eq!(plant[0], sg(Verb::Pickup, T::Bowl));
        assert_eq!(plant.last(), Some(&sg(Verb::Pour, T::HousePlant)));
        let boil = heard("Boil the potato").steps;
        assert!(boil.contains(&sg(Verb::Place, T::Bowl)), "{boil:?}");
        assert!(boil.contains(&sg(Verb::Pickup, T::Potato)), "{boil:?}");
        assert!(boil.contains(&sg(Verb::ToggleOn, T::Microwave)), "{boil:?}");
        let pot = heard("Boil the potato in a pot on the stove").steps;
        assert!(pot.contains(&sg(Verb::Place, T::Pot)), "{pot:?}");
        assert!(pot.contains(&sg(Verb::Pickup, T::Potato)), "{pot:?}");
        assert_eq!(
            heard("Place the mug on the counter").steps,
            vec![sg(Verb::Pickup, T::Mug), sg(Verb::Place, T::CounterTop)],
            "place is not plate"
        );
        let cook = hear("Cook the Potato slice", &[T::Microwave]).steps;
        assert_eq!(cook[0], sg(Verb::Pickup, T::PotatoSliced));
        assert!(cook.contains(&sg(Verb::ToggleOn, T::Microwave)));
        assert_eq!(
            heard("Pick up the knife").steps,
            vec![sg(Verb::Pickup, T::Knife)]
        );
        assert_eq!(
            heard("open the fridge").steps,
            vec![sg(Verb::Open, T::Fridge)]
        );
        assert!(heard("hello there, how are you").steps.is_empty());
    }

    #[test]
    fn locations_read_as_offsets_containers_and_landmarks() {
        assert_eq!(
            offset("The mug is 2.0 m ahead and 1.5 m to your left."),
            Some((2.0, 1.5))
        );
        assert_eq!(
            offset("about 3 metres behind you, 1m on the right"),
            Some((-3.0, -1.0))
        );
        assert_eq!(offset("It's right next to you"), Some((0.0, 0.0)));
        assert_eq!(offset("turn left at the fridge"), None);
        let h = heard("Rinse the mug. It's inside the fridge 2.0 m ahead.");
        assert_eq!(h.locations.len(), 1);
        assert_eq!(h.locations[0].inside, Some(T::Fridge));
        assert_eq!(h.locations[0].object, Some(T::Mug));
        assert_eq!(h.locations[0].offset, Some((2.0, 0.0)));
        let n = heard("Pick up the knife. The knife is next to the sink.");
        assert_eq!(n.locations[0].near, Some(T::Sink));
        assert_eq!(n.locations[0].object, Some(T::Knife));
        assert!(heard("Pick up the knife.").locations.is_empty());
        // The step's object and where to put it.
        let two = heard(
            "Put a bread slice on the plate. The bread slice is 0.9 m to your right. \
             The plate is in the cabinet 1.0 m behind you.",
        );
        assert_eq!(two.locations.len(), 2, "{two:?}");
        assert_eq!(two.locations[0].object, Some(T::BreadSliced));
        assert_eq!(two.locations[0].offset, Some((0.0, -0.9)));
        assert_eq!(two.locations[1].object, Some(T::Plate));
        assert_eq!(two.locations[1].inside, Some(T::Cabinet));
        assert_eq!(two.locations[1].offset, Some((-1.0, 0.0)));
        // A how-to is not a place; the distances said after it are.
        let b = heard(
            "Boil the potato. The potato is not boiled. Cook it in a pot of water on the stove. \
             The potato is 2.9 m ahead and 1.9 m to your right.",
        );
        assert_eq!(b.locations.len(), 1, "{b:?}");
        assert_eq!(b.locations[0].near, None);
        assert_eq!(b.locations[0].offset, Some((2.9, -1.9)));
        assert_eq!(b.locations[0].object, Some(T::Potato));
    }

    #[test]
    fn object_names_are_not_verbs_and_places_are_not_steps() {
        assert_eq!(
            heard("Put a potato slice on the bowl. The potato slice is not on the bowl.").steps,
            vec![sg(Verb::Pickup, T::PotatoSliced), sg(Verb::Place, T::Bowl)],
            "bowl is not boil"
        );
        let b = heard("The bowl is in the cabinet 1.0 m ahead.");
        assert!(b.steps.is_empty(), "{b:?}");
        assert_eq!(b.locations[0].object, Some(T::Bowl));
        assert_eq!(b.locations[0].inside, Some(T::Cabinet));
        assert!(heard("The plate is in the cabinet 0.8 m behind you.")
            .steps
            .is_empty());
        // Why a step is unmet is not where its object is.
        let f = heard("Put a bread slice on the plate. The bread slice is not on the plate.");
        assert!(f.locations.is_empty(), "{f:?}");
    }

    #[test]
    fn a_step_told_again_is_done_another_way() {
        let coffee = heard("Fill the mug with coffee").steps;
        assert_eq!(retry(&coffee, 0), coffee);
        let again = retry(&coffee, 1);
        let k = again
            .iter()
            .position(|g| *g == sg(Verb::Place, T::CoffeeMachine))
            .unwrap();
        assert_eq!(again[k - 1], sg(Verb::Pour, T::Sink));
        assert_eq!(retry(&again, 2), again, "emptied once");
    }

    #[test]
    fn a_repeated_step_reads_the_same_whatever_the_fillers() {
        let a = heard("Now toast the bread slice. The bread slice is 1.2 m behind you.");
        let b = heard("Okay, now toast the bread slice.");
        let c = heard("Remember, toast the bread slice");
        assert_eq!(a.step_text, b.step_text);
        assert_eq!(b.step_text, c.step_text);
        assert_ne!(a.step_text, heard("Slice the bread").step_text);
    }

    #[test]
    fn corrections_and_the_end_are_recognised() {
        assert_eq!(
            heard("No, not that mug. Put it down and take the other one.").correction,
            Some(Correction::Other(T::Mug))
        );
        assert_eq!(
            heard("That's not a knife.").correction,
            Some(Correction::NotA(T::Knife))
        );
        assert_eq!(heard("Put the knife on the counter").correction, None);
        for t in [
            "That's everything, we're done. You can stop.",
            "All done, thank you! You can stop now.",
            "Great, that's the whole task. We're finished.",
        ] {
            assert!(heard(t).done, "{t}");
        }
        assert!(!heard("When you're done with the mug, put it in the sink").done);
        assert!(heard("Sorry, I can't tell where the mug is.").unknown_location);
    }
}
