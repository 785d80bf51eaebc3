//! The fuzzy lexicon: what a commander's words say about the task.
//!
//! - Objects: [`mentions`] reads object names with the vocabulary of
//!   [`vocab`](super::vocab) (every catalog type, the names people use,
//!   typos by edit distance and by sound, ordinary words never read as
//!   names); [`corrected_mentions`] drops the names a speaker takes back
//!   ("not a cup", "the sofa? no, the bed"). [`phrase_at`] and
//!   [`word_matches`] are the original word-by-word matcher, which the
//!   learned planner's tokenisation keeps with [`trained_phrases`].
//! - Families: [`family_cue`] names the family of one text by cue words,
//!   indirect ones included ("the plant looks thirsty", "coffee and toast
//!   please" is a breakfast); [`detect`] finds the statement, reading two
//!   consecutive messages together when neither names a family alone, and
//!   hands it to [`recipes::arguments`](super::recipes::arguments), which
//!   fills what the statement leaves out from the rest of the dialog.
//! - Steps: [`instruction`] is the (verb, object) of one step;
//!   [`instructions`] splits a message into its steps ([`steps`]: at
//!   sentence ends, commas, "and", "then", "after that") and lets a bare
//!   correction ("sorry, i mean the cup") replace the object of the step
//!   before it.
//! - Counts: [`count_word`] ("a", "two", "3").
//!
//! Everything is a pure function of the text: lower-cased words, no state.

use hearth_env::catalog::ObjectType as T;
use hearth_env::dialog::{Speaker, Utterance};
use hearth_env::subgoal::Verb;

/// A detected task: TEACh family name and parameters (as strings, TEACh's order).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Task {
    /// Family name.
    pub family: &'static str,
    /// Parameters.
    pub params: Vec<String>,
}

impl Task {
    /// Whether this is the task `family` with `params`, the parameters that
    /// do not change the task compared equal: a slice product and its food,
    /// "in" and "on", and the details of a breakfast item asked 0 times.
    pub fn is(&self, family: &str, params: &[String]) -> bool {
        fn norm(p: &[String]) -> Vec<String> {
            let mut v: Vec<String> = p
                .iter()
                .map(|s| match s.as_str() {
                    "in" => "on".to_string(),
                    s => s.trim_end_matches("Sliced").to_string(),
                })
                .collect();
            if v.len() == 14 {
                for (count, details) in [(2, 3..4), (4, 5..6), (6, 7..9), (9, 10..13)] {
                    if v[count] == "0" {
                        for i in details {
                            v[i] = "*".into();
                        }
                    }
                }
            }
            v
        }
        self.family == family && norm(&self.params) == norm(params)
    }
}

/// The lexicon's original names beyond the split type name (the
/// vocabulary's first entries; see [`trained_phrases`]).
const SYNONYMS: &[(&str, T)] = &[
    ("refrigerator", T::Fridge),
    ("fridge", T::Fridge),
    ("counter", T::CounterTop),
    ("countertop", T::CounterTop),
    ("cupboard", T::Cabinet),
    ("stove", T::StoveBurner),
    ("burner", T::StoveBurner),
    ("stove top", T::StoveBurner),
    ("stovetop", T::StoveBurner),
    ("coffee maker", T::CoffeeMachine),
    ("coffeemaker", T::CoffeeMachine),
    ("tap", T::Faucet),
    ("table", T::DiningTable),
    ("kitchen table", T::DiningTable),
    ("low table", T::CoffeeTable),
    ("end table", T::SideTable),
    ("little table", T::SideTable),
    ("trash", T::GarbageCan),
    ("trash can", T::GarbageCan),
    ("bin", T::GarbageCan),
    ("garbage", T::GarbageCan),
    ("plant", T::HousePlant),
    ("houseplant", T::HousePlant),
    ("couch", T::Sofa),
    ("armchair", T::ArmChair),
    ("tv", T::Television),
    ("remote", T::RemoteControl),
    ("phone", T::CellPhone),
    ("cellphone", T::CellPhone),
    ("card", T::CreditCard),
    ("keys", T::KeyChain),
    ("keychain", T::KeyChain),
    ("pepper", T::PepperShaker),
    ("salt", T::SaltShaker),
    ("soap", T::SoapBottle),
    ("sponge", T::DishSponge),
    ("paper towels", T::PaperTowelRoll),
    ("toilet roll", T::ToiletPaper),
    ("spray", T::SprayBottle),
    ("tissues", T::TissueBox),
    ("loaf", T::Bread),
    ("toast", T::BreadSliced),
    ("tub", T::Bathtub),
    ("bath", T::Bathtub),
    ("rag", T::Cloth),
    ("basin", T::SinkBasin),
    ("chest of drawers", T::Dresser),
    ("drinking glass", T::Cup),
    ("glass", T::Cup),
];

/// Lower-case words of a text (letters and digits).
pub fn words(text: &str) -> Vec<String> {
    text.to_lowercase()
        .split(|c: char| !c.is_alphanumeric() && c != '\'')
        .filter(|w| !w.is_empty())
        .map(|w| w.trim_matches('\'').to_string())
        .collect()
}

/// A word's singular ("knives" -> "knife", "mugs" -> "mug"); other words unchanged.
pub(crate) fn singular(w: &str) -> String {
    match w {
        "knives" => "knife".into(),
        "shelves" => "shelf".into(),
        "potatoes" => "potato".into(),
        "tomatoes" => "tomato".into(),
        "dishes" => "dish".into(),
        "glasses" => "glass".into(),
        "boxes" => "box".into(),
        "cds" => "cd".into(),
        _ if w.len() > 4
            && ["ches", "shes", "xes", "sses"]
                .iter()
                .any(|e| w.ends_with(e)) =>
        {
            w[..w.len() - 2].into()
        }
        _ if w.len() > 3 && w.ends_with('s') && !w.ends_with("ss") => w[..w.len() - 1].into(),
        _ => w.into(),
    }
}

/// Damerau-Levenshtein distance (optimal string alignment), bounded use only.
pub fn edit_distance(a: &str, b: &str) -> usize {
    let (a, b): (Vec<char>, Vec<char>) = (a.chars().collect(), b.chars().collect());
    let (n, m) = (a.len(), b.len());
    let mut d = vec![vec![0usize; m + 1]; n + 1];
    for (i, row) in d.iter_mut().enumerate() {
        row[0] = i;
    }
    for (j, v) in d[0].iter_mut().enumerate() {
        *v = j;
    }
    for i in 1..=n {
        for j in 1..=m {
            let c = usize::from(a[i - 1] != b[j - 1]);
            d[i][j] = (d[i - 1][j] + 1)
                .min(d[i][j - 1] + 1)
                .min(d[i - 1][j - 1] + c);
            if i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] {
                d[i][j] = d[i][j].min(d[i - 2][j - 2] + 1);
            }
        }
    }
    d[n][m]
}

/// Whether word `w` (from a dialog) matches lexicon word `k`, tolerating typos.
pub fn word_matches(w: &str, k: &str) -> bool {
    let w = singular(w);
    if w == k {
        return true;
    }
    let tol = match k.len() {
        0..=3 => 0,
        4..=7 => 1,
        _ => 2,
    };
    tol > 0
        && w.len() >= 4
        && w.len() + 2 > k.len()
        && w.chars().next() == k.chars().next()
        && edit_distance(&w, k) <= tol
}

fn split_camel(name: &str) -> String {
    let mut out = String::new();
    for (i, c) in name.char_indices() {
        if c.is_uppercase() && i > 0 && !name[..i].ends_with("TV") {
            out.push(' ');
        }
        out.extend(c.to_lowercase());
    }
    out.replace("t v", "tv")
}

/// Every object phrase the lexicon knows (the whole [`vocab`](super::vocab):
/// type names split into words, synonyms, the names people use), longest
/// first, with its type.
pub fn phrases() -> &'static [(Vec<String>, T)] {
    static PHRASES: std::sync::OnceLock<Vec<(Vec<String>, T)>> = std::sync::OnceLock::new();
    PHRASES.get_or_init(|| {
        super::vocab::entries()
            .iter()
            .map(|e| (e.words.clone(), e.ty))
            .collect()
    })
}

/// The lexicon's original phrases (type names split into words and the first
/// synonym list, longest first), frozen: the learned planner's type tokens
/// were trained on them, so its tokenisation reads them and only them.
pub fn trained_phrases() -> &'static [(Vec<String>, T)] {
    static PHRASES: std::sync::OnceLock<Vec<(Vec<String>, T)>> = std::sync::OnceLock::new();
    PHRASES.get_or_init(|| {
        let mut out: Vec<(Vec<String>, T)> = T::ALL
            .iter()
            .filter(|t| !matches!(t, T::Floor | T::Wall))
            .map(|&t| (words(&split_camel(t.name())), t))
            .collect();
        out.extend(SYNONYMS.iter().map(|(s, t)| (words(s), *t)));
        // Longest phrases first, so "coffee table" wins over "table".
        out.sort_by_key(|(w, _)| std::cmp::Reverse(w.len()));
        out
    })
}

/// The first phrase of `lex` (longest first) that words `ws` spell from word
/// `i` on, typos and plurals tolerated: (its length in words, its type).
pub fn phrase_at(ws: &[String], i: usize, lex: &[(Vec<String>, T)]) -> Option<(usize, T)> {
    lex.iter()
        .find(|(p, _)| {
            i + p.len() <= ws.len()
                && p.iter()
                    .enumerate()
                    .all(|(k, pw)| word_matches(&ws[i + k], pw))
        })
        .map(|(p, t)| (p.len(), *t))
}

/// Object mentions in a text, in order: (word index, type), read with the
/// whole vocabulary and its matcher ([`vocab::match_at`](super::vocab::match_at)).
pub fn mentions(text: &str) -> Vec<(usize, T)> {
    let ws = words(text);
    let mut out = Vec::new();
    let mut i = 0;
    while i < ws.len() {
        match super::vocab::match_at(&ws, i) {
            Some((n, t)) => {
                out.push((i, t));
                i += n;
            }
            None => i += 1,
        }
    }
    out
}

/// A count word or digit ("a", "one", "2").
pub fn count_word(w: &str) -> Option<u32> {
    const N: [&str; 11] = [
        "zero", "one", "two", "three", "four", "five", "six", "seven", "eight", "nine", "ten",
    ];
    if let Ok(n) = w.parse::<u32>() {
        return Some(n);
    }
    if w == "a" || w == "an" {
        return Some(1);
    }
    if let Some(p) = N.iter().position(|n| *n == w) {
        return Some(p as u32);
    }
    // A near spelling ("thre", "fuor"), unless it is an ordinary word ("fine",
    // "tree", "won" are not numbers) or one misspelt ("thee" is "the").
    if super::vocab::is_common_word(w) || squeezed(w) == "the" {
        return None;
    }
    N.iter()
        .position(|n| word_matches(w, n) && w.len() >= 3)
        .map(|p| p as u32)
}

/// `w` with each run of one letter written once ("thhe" -> "the", "armm" -> "arm").
pub(crate) fn squeezed(w: &str) -> String {
    let mut out = String::with_capacity(w.len());
    for c in w.chars() {
        if !out.ends_with(c) {
            out.push(c);
        }
    }
    out
}

fn has(ws: &[String], k: &str) -> bool {
    ws.iter().any(|w| word_matches(w, k))
}

/// Whether some word of `ws` is verb `k`: as spelled, with an ending ("takes",
/// "sliced", "opening"), or misspelled, but not another word the lexicon knows
/// ("plate" is not "place", "oven" is not "open", "cool" is not "cook").
fn said(ws: &[String], k: &str) -> bool {
    let stem = k.strip_suffix('e').unwrap_or(k);
    ws.iter().any(|w| {
        w == k
            || ["s", "d", "ed", "ing"]
                .iter()
                .any(|e| w.strip_suffix(e).is_some_and(|r| r == k || r == stem))
            || (word_matches(w, k) || SHORT_VERBS.contains(&k) && short_typo(w, k))
                && !super::vocab::is_known_word(w)
    })
}

/// Three-letter verbs whose misspellings [`said`] reads.
const SHORT_VERBS: [&str; 5] = ["put", "set", "get", "cut", "run"];

/// A misspelt three-letter word: one letter doubled, dropped or changed, the
/// first kept ("putt", "pt", "sett" for "put" and "set").
fn short_typo(w: &str, k: &str) -> bool {
    k.len() == 3
        && (2..=4).contains(&w.len())
        && w.chars().next() == k.chars().next()
        && edit_distance(w, k) <= 1
}

/// Sliceable foods by name.
pub const FOODS: [(&str, T); 6] = [
    ("apple", T::Apple),
    ("bread", T::Bread),
    ("lettuce", T::Lettuce),
    ("potato", T::Potato),
    ("tomato", T::Tomato),
    ("egg", T::Egg),
];

/// The first sliceable food a text names.
pub fn food(text: &str) -> Option<T> {
    let ws = words(text);
    ws.iter()
        .find_map(|w| FOODS.iter().find(|(k, _)| word_matches(w, k)).map(|f| f.1))
}

/// Whether some word starts like `stem` (a typo allowed in the stem).
fn stem(ws: &[String], stem: &str) -> bool {
    ws.iter().any(|w| {
        w.starts_with(stem)
            || (w.len() >= stem.len() - 1
                && stem.len() >= 4
                && w.chars().next() == stem.chars().next()
                && edit_distance(&w[..w.len().min(stem.len())], stem) <= 1)
    })
}

/// Whether a word is a form of "cook" (cook, cooked, fry, fried, microwaved...).
fn cooking(ws: &[String]) -> bool {
    ws.iter().any(|w| {
        w.starts_with("cook")
            || w.starts_with("fri")
            || w.starts_with("fry")
            || w.starts_with("roast")
            || w.starts_with("microwav")
            || w == "heat"
            || w == "heated"
    })
}

/// Whether the text asks for slices ("slice", "slices", "pieces", "wedges").
fn slices_asked(ws: &[String]) -> bool {
    has(ws, "slice")
        || has(ws, "slices")
        || ws
            .iter()
            .any(|w| w == "piece" || w == "pieces" || w.starts_with("wedge"))
}

/// The family a statement names, by cue words. Indirect phrasings count
/// ("the plant looks thirsty", "i'm hungry, toast would be great"), and a
/// statement that names two meals (coffee and toast) is a breakfast.
pub fn family_cue(text: &str) -> Option<&'static str> {
    let ws = words(text);
    let m = corrected_mentions(text);
    let slice = slices_asked(&ws);
    let tidy = ws
        .windows(2)
        .any(|p| p[1] == "up" && p[0].starts_with("ti"));
    let all = has(&ws, "all") || has(&ws, "every") || has(&ws, "them") || tidy;
    // The drink itself, not the machine or the table ("next to the coffee
    // maker" asks for nothing).
    let drink = ws.iter().enumerate().any(|(i, w)| {
        word_matches(w, "coffee")
            && !ws
                .get(i + 1)
                .is_some_and(|n| matches!(n.as_str(), "table" | "machine" | "maker" | "pot"))
    });
    // Coffee by another name ("a caffeine fix", "a cup of joe", "an espresso").
    let drink = drink
        || ws.iter().enumerate().any(|(i, w)| {
            w.starts_with("caffein")
                || matches!(
                    w.as_str(),
                    "espresso" | "latte" | "cappuccino" | "americano" | "brew"
                )
                || w == "joe" && i >= 2 && ws[i - 1] == "of" && ws[i - 2] == "cup"
        });
    let coffee = drink && !m.iter().any(|(_, t)| *t == T::CoffeeTable);
    let toast = has(&ws, "toast") || has(&ws, "tost");
    let meals = [
        drink,
        toast && !has(&ws, "sandwich"),
        has(&ws, "sandwich") || has(&ws, "sandwhich"),
        has(&ws, "salad"),
    ];
    let plant = m.iter().any(|(_, t)| *t == T::HousePlant) || has(&ws, "plant");
    let thirsty = has(&ws, "water")
        || has(&ws, "dry")
        || ws.iter().any(|w| {
            w.starts_with("drying")
                || w.starts_with("dried")
                || w.starts_with("hydrat")
                || w.starts_with("thirst")
                || w.starts_with("drink")
                || w.starts_with("wilt")
                || w.starts_with("watr")
                || w == "pour"
        });
    let plural_x = m.first().is_some_and(|(i, _)| {
        let w = &ws[*i..];
        w.iter()
            .take(3)
            .any(|x| x.len() > 3 && x.ends_with('s') && !x.ends_with("ss"))
    });
    let moving = ["move", "put", "bring", "gather", "collect", "place", "take"]
        .iter()
        .any(|k| ws.iter().any(|w| w == k));
    Some(
        if has(&ws, "breakfast") || meals.iter().filter(|x| **x).count() >= 2 {
            "Breakfast"
        } else if has(&ws, "sandwich") || has(&ws, "sandwhich") {
            "Sandwich"
        } else if has(&ws, "salad") {
            "Salad"
        } else if ws.iter().any(|w| {
            w.starts_with("boil") || (w != "bowl" && w.len() >= 3 && edit_distance(w, "boil") <= 1)
        }) {
            "Boil X"
        } else if toast && (!slice || has(&ws, "plate") || food(text).is_none_or(|f| f == T::Bread))
        {
            "Plate Of Toast"
        } else if slice && food(text).is_some() {
            if has(&ws, "cooked") || cooking(&ws) {
                "N Cooked Slices Of X In Y"
            } else {
                "N Slices Of X In Y"
            }
        } else if coffee {
            "Coffee"
        } else if plant && thirsty {
            "Water Plant"
        } else if (stem(&ws, "clean")
            || stem(&ws, "rinse")
            || stem(&ws, "wash")
            || stem(&ws, "scrub"))
            && (all || plural_x || ws.iter().any(|w| w == "dishes"))
        {
            "Clean All X"
        } else if all && (one_receptacle(&ws) || has(&ws, "single") || has(&ws, "same")) {
            "Put All X In One Y"
        } else if all && m.len() >= 2 || moving && plural_x && m.len() >= 2 {
            "Put All X On Y"
        } else {
            return None;
        },
    )
}

/// Whether "one" says the objects go together ("all in one box"), not that each
/// of them does ("every one of them", "each one", "one by one").
fn one_receptacle(ws: &[String]) -> bool {
    ws.iter().enumerate().any(|(i, w)| {
        word_matches(w, "one")
            && !(i > 0 && matches!(ws[i - 1].as_str(), "every" | "each" | "by" | "no"))
            && ws.get(i + 1).is_none_or(|n| n != "of" && n != "by")
    })
}

/// The first commander utterance that names a family (the task statement).
pub fn statement(dialog: &[Utterance]) -> Option<(&'static str, &str)> {
    let said: Vec<&Utterance> = dialog
        .iter()
        .filter(|u| u.speaker == Speaker::Commander)
        .collect();
    if let Some(found) = said
        .iter()
        .find_map(|u| family_cue(&u.text).map(|f| (f, u.text.as_str())))
    {
        return Some(found);
    }
    None
}

/// Every commander utterance as one text, in order, each ending a sentence.
pub fn commander_text(dialog: &[Utterance]) -> String {
    dialog
        .iter()
        .filter(|u| u.speaker == Speaker::Commander)
        .map(|u| {
            let t = u.text.trim();
            if t.ends_with(['.', '!', '?']) {
                t.to_string()
            } else {
                format!("{t}.")
            }
        })
        .collect::<Vec<_>>()
        .join(" ")
}

/// Words that take back what was just said ("the mug, sorry, i mean the cup").
const CORRECTIONS: &[&str] = &[
    "sorry", "mean", "meant", "actually", "rather", "instead", "oops",
];

/// [`mentions`] less the names the speaker takes back: a name negated ("the
/// mug, not a cup": the cup) and a name corrected by a later one of the same
/// kind ("the sofa? no, the bed", "the mug, sorry i mean the cup": the sofa,
/// the mug). Kinds: things to carry, and places to put them.
pub fn corrected_mentions(text: &str) -> Vec<(usize, T)> {
    use hearth_env::catalog::Affordances;
    let ws = words(text);
    let m = mentions(text);
    let kind = |t: T| t.has(Affordances::PICKUPABLE);
    let mut keep = vec![true; m.len()];
    for (k, &(i, _)) in m.iter().enumerate() {
        // "not a cup", "no potato"; not "no, the bed" (a correction).
        let before = &ws[i.saturating_sub(2)..i];
        if before.iter().any(|w| w == "not") || i > 0 && ws[i - 1] == "no" {
            keep[k] = false;
        }
        if let Some(&(j, u)) = m.get(k + 1) {
            let between = &ws[i + 1..j];
            let corrected = between
                .iter()
                .any(|w| CORRECTIONS.contains(&w.as_str()) || w == "no" || w == "wait");
            if corrected && kind(u) == kind(m[k].1) && j - i <= 8 {
                keep[k] = false;
            }
        }
    }
    m.into_iter()
        .zip(keep)
        .filter_map(|(x, k)| k.then_some(x))
        .collect()
}

/// The (verb, object) a step instruction asks for, e.g. "now put that in the sink"
/// -> (Place, Sink), "turn the water on" -> (ToggleOn, Faucet).
pub fn instruction(text: &str) -> Option<(Verb, Option<T>)> {
    let ws = words(text);
    let m = corrected_mentions(text);
    let first = m.first().map(|(_, t)| t.task_class());
    let last = m.last().map(|(_, t)| t.task_class());
    let w = |k: &str| said(&ws, k);
    let on = w("on") || w("start");
    let off = w("off");
    if w("wash")
        || w("rinse")
        || (w("run") && w("under"))
        || (w("water") && (on || off))
        || w("tap") && on
    {
        return Some((
            if off { Verb::ToggleOff } else { Verb::ToggleOn },
            Some(T::Faucet),
        ));
    }
    if (w("turn") || w("switch")) && off {
        return Some((Verb::ToggleOff, first));
    }
    if w("turn") || w("switch") || w("start") || w("toast") && w("it") || w("cook") && w("it") {
        return Some((Verb::ToggleOn, first));
    }
    // "slice the bread" asks to slice; "put a slice on the plate" does not.
    // "thhe", "te": a misspelt article.
    let article = |w: &str| {
        (2..=4).contains(&w.len())
            && w.starts_with('t')
            && edit_distance(w, "the") <= 1
            && !super::vocab::is_known_word(w)
    };
    let noun = |k: usize| {
        let Some(before) = k.checked_sub(1).map(|j| ws[j].as_str()) else {
            return false;
        };
        matches!(
            before,
            "a" | "an"
                | "the"
                | "one"
                | "two"
                | "three"
                | "each"
                | "that"
                | "this"
                | "another"
                | "other"
                | "second"
                | "first"
                | "third"
                | "cooked"
                | "toasted"
                | "of"
        ) || article(before)
            // "the potato slice", "apple slices"
            || FOODS.iter().any(|(f, _)| word_matches(before, f))
    };
    let slicing = ws
        .iter()
        .enumerate()
        .any(|(k, x)| said(std::slice::from_ref(x), "slice") && !noun(k));
    if slicing || w("cut") {
        return Some((
            Verb::Slice,
            m.iter()
                .map(|(_, t)| *t)
                .find(|t| t.info().slices_into.is_some()),
        ));
    }
    if w("open") {
        return Some((Verb::Open, first));
    }
    if w("close") || w("shut") {
        return Some((Verb::Close, first));
    }
    if w("pour") || w("empty") || (w("water") && w("plant")) {
        return Some((Verb::Pour, last));
    }
    if w("put") || w("place") || w("set") {
        return Some((Verb::Place, last));
    }
    if w("grab") || w("pick") || w("get") || w("take") || w("need") {
        return Some((Verb::Pickup, first));
    }
    None
}

/// Splits a message into its steps: at sentence ends, commas, semicolons,
/// "and", "then", "after that", "first", "next", "finally".
pub fn steps(text: &str) -> Vec<String> {
    let lower = text.to_lowercase();
    let mut out = vec![];
    for sentence in lower.split(['.', ';', '!', '?', ',']) {
        let ws = words(sentence);
        let mut cur: Vec<String> = vec![];
        let mut k = 0;
        while k < ws.len() {
            let w = ws[k].as_str();
            let two = ws.get(k + 1).map(String::as_str);
            let cut = matches!(w, "and" | "then" | "next" | "finally" | "afterwards")
                || (w == "after" && two == Some("that"));
            if cut {
                if !cur.is_empty() {
                    out.push(cur.join(" "));
                    cur.clear();
                }
                k += if w == "after" { 2 } else { 1 };
                continue;
            }
            cur.push(ws[k].clone());
            k += 1;
        }
        if !cur.is_empty() {
            out.push(cur.join(" "));
        }
    }
    out
}

/// Every (verb, object) a message asks for, in order: "grab the knife and
/// slice the bread, then put a slice on the plate" -> (Pickup, Knife),
/// (Slice, Bread), (Place, Plate). A part that names an object but no verb
/// ("the mug, sorry i mean the cup") corrects the step before it; a step that
/// names no verb is dropped. The correcting word may stand in a part of its
/// own: "slice the apple. no wait, the tomato", "oops, not the mug, the cup".
pub fn instructions(text: &str) -> Vec<(Verb, Option<T>)> {
    let mut out: Vec<(Verb, Option<T>)> = vec![];
    let mut correcting = false;
    for part in steps(text) {
        match instruction(&part) {
            Some(step) => {
                out.push(step);
                correcting = false;
            }
            None => {
                // An object alone takes the place of the last step's object.
                let m = corrected_mentions(&part);
                let fixes = correcting
                    || words(&part)
                        .iter()
                        .any(|w| CORRECTIONS.contains(&w.as_str()) || w == "no" || w == "not");
                match (out.last_mut(), m.last()) {
                    (Some(last), Some(&(_, t))) if fixes && last.1.is_some() => {
                        last.1 = Some(t.task_class());
                        correcting = false;
                    }
                    _ => correcting |= fixes,
                }
            }
        }
    }
    out
}

/// Every type the commander mentions anywhere, in order of first mention.
pub fn all_mentions(dialog: &[Utterance]) -> Vec<T> {
    let mut out: Vec<T> = Vec::new();
    for u in dialog.iter().filter(|u| u.speaker == Speaker::Commander) {
        for (_, t) in corrected_mentions(&u.text) {
            if !out.contains(&t) {
                out.push(t);
            }
        }
    }
    out
}

/// `dialog` with each follower question the commander answers with a yes
/// ("coffee?" / "yep, in a clean mug") read as part of that answer: "coffee?
/// yep, in a clean mug" is what the commander asked for.
pub fn with_confirmed_guesses(dialog: &[Utterance]) -> Vec<Utterance> {
    const YES: [&str; 11] = [
        "yes", "yep", "yeah", "yea", "yup", "ya", "right", "correct", "exactly", "indeed", "sure",
    ];
    let mut out: Vec<Utterance> = dialog.to_vec();
    for j in 1..dialog.len() {
        let (q, a) = (&dialog[j - 1], &dialog[j]);
        let yes = words(&a.text)
            .first()
            .is_some_and(|w| YES.contains(&w.as_str()));
        if q.speaker == Speaker::Follower
            && a.speaker == Speaker::Commander
            && q.text.contains('?')
            && yes
        {
            out[j].text = format!("{} {}", q.text.trim(), a.text);
        }
    }
    out
}

/// The task a dialog describes: family from the statement, arguments from it (and
/// from later instructions where the statement is vague).
///
/// The statement is the first commander utterance that names a family; when
/// none does, two consecutive commander utterances read together ("the mugs
/// are all dirty" / "could you wash every one of them"), then all of them.
pub fn detect(dialog: &[Utterance]) -> Option<Task> {
    let dialog = &with_confirmed_guesses(dialog);
    if let Some((family, text)) = statement(dialog) {
        return super::recipes::arguments(family, text, dialog);
    }
    let said: Vec<&str> = dialog
        .iter()
        .filter(|u| u.speaker == Speaker::Commander)
        .map(|u| u.text.as_str())
        .collect();
    let joined = said
        .windows(2)
        .map(|p| format!("{} {}", p[0], p[1]))
        .chain(std::iter::once(commander_text(dialog)));
    for text in joined {
        if let Some(family) = family_cue(&text) {
            return super::recipes::arguments(family, &text, dialog);
        }
    }
    None
}

#[cfg(test)]
mod tests;
