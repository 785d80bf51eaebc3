//! The commander's task statement: many paraphrases per family, with slots
//! filled from the task's parameters.
//!
//! Slots: `{x}` / `{xs}` the X class singular / plural, `{y}` / `{ys}` the Y
//! class, `{prep}` on / in, `{ay}` "a plate" / "an ...", `{slices}` a slice
//! phrase ("two slices of tomato", "a tomato slice"), `{food}` the sliced
//! food, `{parts}` a list of sandwich / salad / breakfast parts. Invariant:
//! every template of a family names its key objects (X and Y where the family
//! has them, otherwise the dish: plant, coffee, toast, sandwich, salad,
//! breakfast), so a statement always mentions what the task is about.

use super::names::{self, article, class_noun, count, plural, slices_phrase};
use crate::catalog::ObjectType as T;
use crate::task::{Class, Task};
use rand::Rng;
use rand_chacha::ChaCha8Rng;

/// The templates of a family (at least 8 each).
pub fn templates(family: &str) -> &'static [&'static str] {
    match family {
        "Water Plant" => &[
            "Water the plant.",
            "Please water the plant.",
            "The plant needs water.",
            "Can you water the plant?",
            "Pour some water on the house plant.",
            "We need to water the plant today.",
            "Give the plant some water.",
            "Let's water the plant.",
            "Today you'll water the plant.",
            "Get some water and water the plant.",
            "The house plant looks dry, can you water it?",
            "Fill something with water and pour it on the plant.",
        ],
        "Coffee" => &[
            "Make a cup of coffee.",
            "Make coffee in a clean mug.",
            "I'd like a mug of coffee.",
            "Prepare a coffee please.",
            "We need coffee in a clean mug.",
            "Can you make me a coffee?",
            "Brew a mug of coffee.",
            "Today you make coffee.",
            "Let's make some coffee. The mug has to be clean.",
            "Fill a clean mug with coffee.",
            "Coffee please! Use a clean mug.",
            "I need a coffee. Rinse the mug first if it's dirty.",
        ],
        "Clean All X" => &[
            "Clean all the {xs}.",
            "Rinse all {xs}.",
            "Wash every {x}.",
            "All the {xs} need to be cleaned.",
            "Please clean all {xs} in the room.",
            "We need to wash the {xs}.",
            "Can you rinse all of the {xs}?",
            "Make sure every {x} is clean.",
            "Today we clean {xs}. All of them.",
            "The {xs} are dirty, please wash them all.",
        ],
        "Put All X On Y" => &[
            "Put all the {xs} {prep} any {y}.",
            "Place every {x} {prep} a {y}.",
            "All {xs} go {prep} a {y}.",
            "Please put all {xs} {prep} {ys}.",
            "Move every {x} {prep} a {y}.",
            "Can you put the {xs} {prep} a {y}? All of them.",
            "Collect all the {xs} and put them {prep} a {y}.",
            "Every {x} needs to be {prep} a {y}.",
            "Find all {xs} and place them {prep} {ays}.",
            "Today we tidy up: {xs} {prep} the {ys}.",
        ],
        "Put All X In One Y" => &[
            "Put all the {xs} {prep} one {y}.",
            "Place all {xs} {prep} a single {y}.",
            "All {xs} go {prep} the same {y}.",
            "Put every {x} {prep} one {y}.",
            "Collect the {xs} and put them all {prep} one {y}.",
            "Can you gather all {xs} {prep} a single {y}?",
            "Every {x} should end up {prep} the same {y}.",
            "Pick one {y} and put all the {xs} {prep} it.",
            "Move all {xs} {prep} just one {y}.",
        ],
        "Boil X" => &[
            "Boil a {x}.",
            "Boil the {x}.",
            "Cook a {x} in boiling water.",
            "Please boil a {x}.",
            "We need a boiled {x}.",
            "Can you boil a {x} for me?",
            "Put a {x} in water and boil it.",
            "Today we boil a {x}.",
            "I want a boiled {x}.",
            "Boil a {x} in a pot of water.",
        ],
        "Plate Of Toast" => &[
            "Make a slice of toast.",
            "Make toast and put it on a clean plate.",
            "Make a plate of toast.",
            "Toast a slice of bread and serve it on a plate.",
            "I'd like some toast on a clean plate.",
            "Can you make me toast? Put it on a plate.",
            "We need one slice of toast on a clean plate.",
            "Slice the bread, toast it, and put the toast on a plate.",
            "Prepare toast please, on a clean plate.",
            "Toast please. Serve it on a clean plate.",
        ],
        "N Slices Of X In Y" | "N Cooked Slices Of X In Y" => &[
            "Serve {slices} {prep} a clean {y}.",
            "Put {slices} {prep} a {y}.",
            "I need {slices} {prep} a clean {y}.",
            "Cut the {food} and put {slices} {prep} the {y}.",
            "Please place {slices} {prep} a {y}.",
            "We need {slices} {prep} a clean {y}.",
            "Can you serve {slices} {prep} {ay}?",
            "Make {slices} and put them {prep} the {y}.",
            "Slice a {food}. {slices} should go {prep} a clean {y}.",
            "Today: {slices} {prep} {ay}.",
        ],
        "Sandwich" => &[
            "Make a sandwich.",
            "Make a sandwich: two slices of toast with {parts}.",
            "I'd like a sandwich with {parts} on a clean plate.",
            "Let's make a sandwich. Toast two slices of bread and add {parts}.",
            "Can you make me a sandwich? {parts}, on a plate.",
            "We need a sandwich on a clean plate with {parts}.",
            "Prepare a sandwich please: toast and {parts}.",
            "Make a toast sandwich with {parts}.",
            "Today we make a sandwich with {parts}.",
        ],
        "Salad" => &[
            "Make a salad.",
            "Make a salad: {parts} on a clean plate.",
            "I'd like a salad with {parts}.",
            "Let's make a salad. Put {parts} on a plate.",
            "Can you make a salad? {parts}.",
            "We need a salad on a clean plate: {parts}.",
            "Prepare a salad with {parts} please.",
            "Today we make salad, {parts}.",
            "Make a plate of salad with {parts}.",
        ],
        _ => &[
            "Prepare breakfast: {parts}, all on the {y}.",
            "Make breakfast. I need {parts}. Put everything on the {y}.",
            "Let's make breakfast: {parts}. Serve it all on the {y}.",
            "We're making breakfast today: {parts} on the {y}.",
            "Can you make breakfast? {parts}, served on the {y}.",
            "Breakfast time! {parts}, and put it all on the {y}.",
            "Please prepare a breakfast of {parts} on the {y}.",
            "I'd like breakfast: {parts}. Everything goes on the {y}.",
        ],
    }
}

/// Indirect task statements of a family, for the varied dialogs: a need or
/// a wish first ("I'm hungry, toast would be great"), with the same slots and
/// the same invariant as [`templates`] (the key objects are named).
pub fn indirect_templates(family: &str) -> &'static [&'static str] {
    match family {
        "Water Plant" => &[
            "The plant looks thirsty.",
            "My poor plant is drying out, it needs some water.",
            "The house plant hasn't been watered in days.",
            "I think the plant is dying... could you give it some water?",
        ],
        "Coffee" => &[
            "I could really use a coffee.",
            "I'm so sleepy, a mug of coffee would be great.",
            "Coffee would save my morning. In a clean mug please.",
            "I can't wake up without my coffee. Clean mug please.",
        ],
        "Clean All X" => &[
            "The {xs} are all dirty.",
            "There are dirty {xs} everywhere, they all need a wash.",
            "I hate dirty {xs}... could you rinse every one of them?",
            "Guests are coming and the {xs} are filthy. All of them need washing.",
        ],
        "Put All X On Y" => &[
            "I can never find the {xs}. They should all be {prep} a {y}.",
            "The {xs} are all over the place, I want every one {prep} {ays}.",
            "It would be nice if all the {xs} were {prep} a {y}.",
            "Why are the {xs} everywhere? Every {x} belongs {prep} a {y}.",
        ],
        "Put All X In One Y" => &[
            "I want all my {xs} together {prep} one {y}.",
            "The {xs} are scattered, could they all go {prep} a single {y}?",
            "I'd like to keep every {x} {prep} the same {y}.",
            "Can't keep track of the {xs}. Gather them all {prep} one {y}.",
        ],
        "Boil X" => &[
            "I'm in the mood for a boiled {x}.",
            "A boiled {x} would be great right now.",
            "I'm hungry, could you boil me a {x}?",
            "I feel like eating a {x}, boiled.",
        ],
        "Plate Of Toast" => &[
            "I'm hungry, toast would be great.",
            "I'd love some toast on a clean plate.",
            "Toast sounds good right now. On a plate please.",
            "I'm starving. Could I get a slice of toast on a clean plate?",
        ],
        "N Slices Of X In Y" | "N Cooked Slices Of X In Y" => &[
            "I'm hungry. {slices} {prep} a clean {y} would be perfect.",
            "I could eat {slices}. Serve them {prep} {ay}?",
            "A snack would be nice: {slices} {prep} a clean {y}.",
            "I'm peckish, {slices} {prep} the {y} please.",
        ],
        "Sandwich" => &[
            "I'm starving, a sandwich with {parts} would be great.",
            "Lunch time! I feel like a sandwich: toast with {parts}.",
            "I could go for a sandwich. Toasted bread, {parts}, on a plate.",
        ],
        "Salad" => &[
            "I want to eat healthy today. A salad with {parts} please.",
            "Something light for lunch: a salad, {parts}.",
            "I'm in the mood for salad. {parts} on a clean plate.",
        ],
        _ => &[
            "Good morning! I'd love breakfast: {parts}, all on the {y}.",
            "I'm starving and guests are coming. Breakfast please: {parts} on the {y}.",
            "Breakfast would make my day. {parts}, served on the {y}.",
        ],
    }
}

/// The task named in a word, before its details (for the families whose
/// details can wait for the follower's question); empty for the others.
pub fn short_templates(family: &str) -> &'static [&'static str] {
    match family {
        "Breakfast" => &[
            "Let's make breakfast.",
            "Breakfast time!",
            "Can you make breakfast?",
        ],
        "Sandwich" => &[
            "Let's make a sandwich.",
            "I'd like a sandwich.",
            "Sandwich time.",
        ],
        "Salad" => &[
            "Let's make a salad.",
            "Salad time.",
            "Can you make a salad?",
        ],
        "Put All X On Y" | "Put All X In One Y" => &[
            "Let's tidy up a bit.",
            "Time to tidy up.",
            "Can you help me tidy the room?",
        ],
        _ => &[],
    }
}

fn class_of(name: &str) -> Class {
    match name {
        "Tables" => Class::Set("Tables", crate::catalog::classes::TABLES),
        "Drinkware" => Class::Set("Drinkware", crate::catalog::classes::DRINKWARE),
        "Dishware" => Class::Set("Dishware", crate::catalog::classes::DISHWARE),
        n => Class::Type(T::from_name(n).unwrap_or(T::CounterTop)),
    }
}

fn num(p: &[String], i: usize) -> u32 {
    p.get(i).and_then(|s| s.parse().ok()).unwrap_or(0)
}

fn join(parts: &[String]) -> String {
    match parts {
        [] => String::new(),
        [a] => a.clone(),
        [rest @ .., last] => format!("{} and {last}", rest.join(", ")),
    }
}

/// Slice parts ("one slice of lettuce and two tomato slices"), cooked for the third.
fn slice_parts(counts: &[(u32, &str, bool)], rng: &mut ChaCha8Rng) -> String {
    let parts: Vec<String> = counts
        .iter()
        .filter(|(n, ..)| *n > 0)
        .map(|&(n, food, cooked)| slices_phrase(n, food, cooked, rng))
        .collect();
    if parts.is_empty() {
        "nothing else".to_string()
    } else {
        join(&parts)
    }
}

fn breakfast_parts(p: &[String], rng: &mut ChaCha8Rng) -> String {
    let mut parts = vec![];
    let many = |n: u32, one: &str, more: &str, rng: &mut ChaCha8Rng| {
        if n == 1 {
            format!("{} {one}", article(one))
        } else {
            format!("{} {more}", count(n, rng))
        }
    };
    let (c, t, pd, ad, sw, sl) = (
        num(p, 0),
        num(p, 1),
        num(p, 2),
        num(p, 4),
        num(p, 6),
        num(p, 9),
    );
    if c > 0 {
        parts.push(many(c, "coffee", "coffees", rng));
    }
    if t > 0 {
        parts.push(many(t, "plate of toast", "plates of toast", rng));
    }
    if pd > 0 {
        let y = class_noun(&class_of(&p[3]), rng);
        let s = slices_phrase(2, "potato", true, rng);
        parts.push(format!("{} with {s}", many(pd, &y, &plural(&y), rng)));
    }
    if ad > 0 {
        let y = class_noun(&class_of(&p[5]), rng);
        parts.push(format!(
            "{} with an apple slice",
            many(ad, &y, &plural(&y), rng)
        ));
    }
    if sw > 0 {
        parts.push(many(sw, "sandwich", "sandwiches", rng));
    }
    if sl > 0 {
        parts.push(many(sl, "salad", "salads", rng));
    }
    join(&parts)
}

/// How a statement is worded beyond its template table.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Wording {
    /// An indirect statement ([`indirect_templates`]) instead of a plain one.
    pub indirect: bool,
    /// Per X / Y noun: a TEACh player's name for it ([`names::folk`]).
    pub folk_rate: f64,
}

/// A task statement for `task` (sentence case, before noise).
pub fn statement(task: &Task, rng: &mut ChaCha8Rng) -> String {
    worded(task, rng, Wording::default())
}

/// A class noun, a folk name at `folk_rate` (no draw at rate 0).
fn noun_of(c: &Class, rng: &mut ChaCha8Rng, folk_rate: f64) -> String {
    if let Class::Type(t) = c {
        if let Some(f) = names::folk_name(*t, rng, folk_rate) {
            return f;
        }
    }
    class_noun(c, rng)
}

/// A task statement worded as `w` says; with the default wording it is
/// [`statement`], draw for draw.
pub fn worded(task: &Task, rng: &mut ChaCha8Rng, w: Wording) -> String {
    let fam = task.family();
    let p = task.params();
    let ts = if w.indirect {
        indirect_templates(fam)
    } else {
        templates(fam)
    };
    let mut s = ts[rng.random_range(0..ts.len())].to_string();
    if !w.indirect && rng.random_bool(0.35) && !s.starts_with("Today") {
        let lead = LEADS[rng.random_range(0..LEADS.len())];
        if !lead.ends_with("! ") {
            s = lower_first(&s);
        }
        s = format!("{lead}{s}");
    }
    let (xi, yi, prepi) = match fam {
        "Clean All X" | "Boil X" => (Some(0), None, None),
        "Put All X On Y" | "Put All X In One Y" => (Some(0), Some(2), Some(1)),
        "N Slices Of X In Y" | "N Cooked Slices Of X In Y" => (Some(1), Some(3), Some(2)),
        "Breakfast" => (None, Some(13), None),
        _ => (None, None, None),
    };
    if let Some(i) = xi {
        let x = noun_of(&class_of(&p[i]), rng, w.folk_rate);
        s = s.replace("{xs}", &plural(&x)).replace("{x}", &x);
    }
    if let Some(i) = yi {
        let y = noun_of(&class_of(&p[i]), rng, w.folk_rate);
        let ay = format!("{} {y}", article(&y));
        s = s
            .replace("{ays}", &ay)
            .replace("{ay}", &ay)
            .replace("{ys}", &plural(&y))
            .replace("{y}", &y);
    }
    if let Some(i) = prepi {
        s = s.replace("{prep}", &p[i]);
    }
    if fam.starts_with("N ") {
        let product = T::from_name(&p[1]).unwrap_or(T::TomatoSliced);
        let food = names::slice_source(product).map_or_else(|| names::plain(product), names::plain);
        let sl = slices_phrase(num(p, 0), &food, fam.contains("Cooked"), rng);
        s = s.replace("{slices}", &sl).replace("{food}", &food);
    }
    let parts = match fam {
        "Sandwich" => slice_parts(
            &[(num(p, 0), "lettuce", false), (num(p, 1), "tomato", false)],
            rng,
        ),
        "Salad" => slice_parts(
            &[
                (num(p, 0), "lettuce", false),
                (num(p, 1), "tomato", false),
                (num(p, 2), "potato", true),
            ],
            rng,
        ),
        "Breakfast" => breakfast_parts(p, rng),
        _ => String::new(),
    };
    s = s.replace("{parts}", &parts);
    if rng.random_bool(0.2) {
        s.push_str(TAILS[rng.random_range(0..TAILS.len())]);
    }
    capitalise_sentences(&s)
}

/// Optional lead-ins before a statement.
const LEADS: &[&str] = &[
    "Today, ",
    "Ok so ",
    "Alright, ",
    "Your task: ",
    "Hi! ",
    "So, ",
    "Today's task: ",
    "Hello! ",
];

/// Optional endings after a statement.
const TAILS: &[&str] = &[
    " Thanks!",
    " Thank you.",
    " Let's start.",
    " Ready?",
    " Thanks in advance.",
];

/// Lower-cases the first letter (not of "I" and "I'd").
pub fn lower_first(s: &str) -> String {
    let mut c = s.chars();
    match c.next() {
        // Keep "I" and "I'd" upper case.
        Some('I') if s.starts_with("I ") || s.starts_with("I'") => s.to_string(),
        Some(f) => f.to_lowercase().chain(c).collect(),
        None => String::new(),
    }
}

/// Upper-cases the first letter of each sentence.
pub fn capitalise_sentences(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    let mut up = true;
    for c in s.chars() {
        if up && c.is_alphabetic() {
            out.extend(c.to_uppercase());
            up = false;
        } else {
            out.push(c);
        }
        if matches!(c, '.' | '!' | '?' | ':') {
            up = c != ':';
        }
    }
    out
}
