//! The object vocabulary: every catalog type with the names people give it
//! (TEACh players say "coffee cup" for a mug, "couch" for the sofa, "fridge",
//! "stove top", "tv"), and the matcher that finds those names in a dialog's
//! words despite typos.
//!
//! A dialog word fits a vocabulary word when it is the same word (plurals
//! folded), or a near spelling of it: one edit for words of five to seven
//! letters and two from eight, with the first letter kept; an adjacent swap or
//! a doubled letter for four-letter words; or the same phonetic key
//! ([`phonetic`], a small Metaphone-like code) within two edits, which catches
//! misspellings by sound ("kabinet", "fawcet", "mikrowave"). Words of three
//! letters or fewer must be spelled exactly, so "up" is never "cup" and "plan"
//! never "pan"; and ordinary English words that sit near a name ("place" and
//! "plate", "same" and "safe", "toasted" and "toaster") are never read as the
//! name ([`is_common_word`]: a fixed list plus the generated dialogs' own word
//! vocabulary, less the words of object names).
//!
//! Phrases are tried longest first ("coffee table" before "table"); among
//! phrases of one length an exact spelling wins over a near one. The first
//! entries are the lexicon's original phrases, in their original order, so
//! everything the original phrases read is read the same way.

use super::lexicon::singular;
use hearth_env::catalog::ObjectType as T;
use std::collections::BTreeSet;
use std::sync::OnceLock;

/// Names beyond the split type name, by type. Every type of the catalog has
/// at least one name of five letters or more here or in its own name.
pub const NAMES: &[(&str, T)] = &[
    ("alarm", T::AlarmClock),
    ("clock", T::AlarmClock),
    ("aluminium foil", T::AluminumFoil),
    ("tin foil", T::AluminumFoil),
    ("tinfoil", T::AluminumFoil),
    ("foil", T::AluminumFoil),
    ("red fruit", T::Apple),
    ("fruit", T::Apple),
    ("slice of apple", T::AppleSliced),
    ("piece of apple", T::AppleSliced),
    ("apple wedge", T::AppleSliced),
    ("bat", T::BaseballBat),
    ("basketball", T::BasketBall),
    ("ball", T::BasketBall),
    ("novel", T::Book),
    ("boot", T::Boots),
    ("water bottle", T::Bottle),
    ("glass bottle", T::Bottle),
    ("cereal bowl", T::Bowl),
    ("mixing bowl", T::Bowl),
    ("cardboard box", T::Box),
    ("carton", T::Box),
    ("loaf of bread", T::Bread),
    ("baguette", T::Bread),
    ("bread slice", T::BreadSliced),
    ("slice of bread", T::BreadSliced),
    ("piece of bread", T::BreadSliced),
    ("toasted bread", T::BreadSliced),
    ("table knife", T::ButterKnife),
    ("dinner knife", T::ButterKnife),
    ("compact disc", T::CD),
    ("disc", T::CD),
    ("dvd", T::CD),
    ("cell phone", T::CellPhone),
    ("mobile phone", T::CellPhone),
    ("smartphone", T::CellPhone),
    ("mobile", T::CellPhone),
    ("dish cloth", T::Cloth),
    ("dishcloth", T::Cloth),
    ("washcloth", T::Cloth),
    ("dish rag", T::Cloth),
    ("debit card", T::CreditCard),
    ("bank card", T::CreditCard),
    ("tumbler", T::Cup),
    ("scrub sponge", T::DishSponge),
    ("dumb bell", T::Dumbbell),
    ("weights", T::Dumbbell),
    ("chicken egg", T::Egg),
    ("cracked egg", T::EggCracked),
    ("broken egg", T::EggCracked),
    ("dinner fork", T::Fork),
    ("small towel", T::HandTowel),
    ("tea kettle", T::Kettle),
    ("teakettle", T::Kettle),
    ("teapot", T::Kettle),
    ("key chain", T::KeyChain),
    ("key ring", T::KeyChain),
    ("key", T::KeyChain),
    ("cutting knife", T::Knife),
    ("kitchen knife", T::Knife),
    ("bread knife", T::Knife),
    ("chef knife", T::Knife),
    ("sharp knife", T::Knife),
    ("soup ladle", T::Ladle),
    ("computer", T::Laptop),
    ("head of lettuce", T::Lettuce),
    ("greens", T::Lettuce),
    ("lettuce leaf", T::LettuceSliced),
    ("slice of lettuce", T::LettuceSliced),
    ("piece of lettuce", T::LettuceSliced),
    ("coffee cup", T::Mug),
    ("coffee mug", T::Mug),
    ("tea cup", T::Mug),
    ("teacup", T::Mug),
    ("paper", T::Newspaper),
    ("frying pan", T::Pan),
    ("fry pan", T::Pan),
    ("frypan", T::Pan),
    ("skillet", T::Pan),
    ("paper towel roll", T::PaperTowelRoll),
    ("paper towel", T::PaperTowelRoll),
    ("kitchen roll", T::PaperTowelRoll),
    ("ballpoint", T::Pen),
    ("pepper mill", T::PepperShaker),
    ("pepper grinder", T::PepperShaker),
    ("cushion", T::Pillow),
    ("dinner plate", T::Plate),
    ("saucer", T::Plate),
    ("toilet plunger", T::Plunger),
    ("saucepan", T::Pot),
    ("sauce pan", T::Pot),
    ("cooking pot", T::Pot),
    ("stockpot", T::Pot),
    ("spud", T::Potato),
    ("slice of potato", T::PotatoSliced),
    ("piece of potato", T::PotatoSliced),
    ("potato wedge", T::PotatoSliced),
    ("remote control", T::RemoteControl),
    ("tv remote", T::RemoteControl),
    ("clicker", T::RemoteControl),
    ("controller", T::RemoteControl),
    ("salt cellar", T::SaltShaker),
    ("scrubbing brush", T::ScrubBrush),
    ("toilet brush", T::ScrubBrush),
    ("brush", T::ScrubBrush),
    ("bar of soap", T::SoapBar),
    ("soapbar", T::SoapBar),
    ("dish soap", T::SoapBottle),
    ("hand soap", T::SoapBottle),
    ("liquid soap", T::SoapBottle),
    ("soap dispenser", T::SoapBottle),
    ("turner", T::Spatula),
    ("teaspoon", T::Spoon),
    ("tablespoon", T::Spoon),
    ("spritzer", T::SprayBottle),
    ("figurine", T::Statue),
    ("sculpture", T::Statue),
    ("statuette", T::Statue),
    ("decoration", T::TableTopDecor),
    ("ornament", T::TableTopDecor),
    ("centerpiece", T::TableTopDecor),
    ("decor", T::TableTopDecor),
    ("stuffed animal", T::TeddyBear),
    ("teddy", T::TeddyBear),
    ("racket", T::TennisRacket),
    ("racquet", T::TennisRacket),
    ("box of tissues", T::TissueBox),
    ("kleenex", T::TissueBox),
    ("loo roll", T::ToiletPaper),
    ("slice of tomato", T::TomatoSliced),
    ("piece of tomato", T::TomatoSliced),
    ("bath towel", T::Towel),
    ("flower vase", T::Vase),
    ("wristwatch", T::Watch),
    ("wrist watch", T::Watch),
    ("water can", T::WateringCan),
    ("bottle of wine", T::WineBottle),
    ("wine", T::WineBottle),
    ("arm chair", T::ArmChair),
    ("recliner", T::ArmChair),
    ("bath tub", T::Bathtub),
    ("tub basin", T::BathtubBasin),
    ("mattress", T::Bed),
    ("window blinds", T::Blinds),
    ("shades", T::Blinds),
    ("kitchen cabinet", T::Cabinet),
    ("dining chair", T::Chair),
    ("espresso machine", T::CoffeeMachine),
    ("coffee brewer", T::CoffeeMachine),
    ("cocktail table", T::CoffeeTable),
    ("kitchen counter", T::CounterTop),
    ("worktop", T::CounterTop),
    ("writing desk", T::Desk),
    ("lamp", T::DeskLamp),
    ("reading lamp", T::DeskLamp),
    ("table lamp", T::DeskLamp),
    ("dinner table", T::DiningTable),
    ("water tap", T::Faucet),
    ("spigot", T::Faucet),
    ("ground", T::Floor),
    ("standing lamp", T::FloorLamp),
    ("refridgerator", T::Fridge),
    ("icebox", T::Fridge),
    ("freezer", T::Fridge),
    ("garbage can", T::GarbageCan),
    ("trash bin", T::GarbageCan),
    ("garbage bin", T::GarbageCan),
    ("rubbish bin", T::GarbageCan),
    ("waste basket", T::GarbageCan),
    ("wastebasket", T::GarbageCan),
    ("dustbin", T::GarbageCan),
    ("hand towel rack", T::HandTowelHolder),
    ("house plant", T::HousePlant),
    ("potted plant", T::HousePlant),
    ("flowers", T::HousePlant),
    ("flower", T::HousePlant),
    ("fern", T::HousePlant),
    ("succulent", T::HousePlant),
    ("cactus", T::HousePlant),
    ("bonsai", T::HousePlant),
    ("orchid", T::HousePlant),
    ("hamper", T::LaundryHamper),
    ("laundry basket", T::LaundryHamper),
    ("lights", T::LightSwitch),
    ("microwave oven", T::Microwave),
    ("looking glass", T::Mirror),
    ("footstool", T::Ottoman),
    ("foot stool", T::Ottoman),
    ("picture", T::Painting),
    ("artwork", T::Painting),
    ("strongbox", T::Safe),
    ("lockbox", T::Safe),
    ("bookshelf", T::Shelf),
    ("shelving", T::Shelf),
    ("curtain", T::ShowerCurtain),
    ("shower screen", T::ShowerGlass),
    ("showerhead", T::ShowerHead),
    ("shower", T::ShowerHead),
    ("nightstand", T::SideTable),
    ("night stand", T::SideTable),
    ("bedside table", T::SideTable),
    ("night table", T::SideTable),
    ("kitchen sink", T::Sink),
    ("washbasin", T::Sink),
    ("sink basin", T::SinkBasin),
    ("settee", T::Sofa),
    ("loveseat", T::Sofa),
    ("bar stool", T::Stool),
    ("barstool", T::Stool),
    ("hob", T::StoveBurner),
    ("cooktop", T::StoveBurner),
    ("stove knob", T::StoveKnob),
    ("burner knob", T::StoveKnob),
    ("knob", T::StoveKnob),
    ("television set", T::Television),
    ("telly", T::Television),
    ("toaster oven", T::Toaster),
    ("loo", T::Toilet),
    ("commode", T::Toilet),
    ("toilet paper holder", T::ToiletPaperHanger),
    ("toilet roll holder", T::ToiletPaperHanger),
    ("towel rack", T::TowelHolder),
    ("towel rail", T::TowelHolder),
    ("towel bar", T::TowelHolder),
    ("tv table", T::TVStand),
    ("tv cabinet", T::TVStand),
    ("media console", T::TVStand),
    ("partition", T::Wall),
    ("windowpane", T::Window),
];

/// Ordinary English words that are never read as a near spelling of an object
/// name (each is one or two edits, or one sound, from a name).
const COMMON: &[&str] = &[
    "place", "placed", "plated", "plans", "planet", "pilot", "polite", "same", "some", "side",
    "sides", "save", "toasted", "toasting", "toasts", "break", "breaks", "broad", "breed", "store",
    "stone", "stood", "stole", "apply", "battle", "tower", "clothes", "spine", "spawn", "boil",
    "boils", "boiled", "ball", "bell", "bill", "later", "litter", "little", "letter", "cattle",
    "settle", "potty", "table", "stable", "cable", "chain", "watched", "matter", "water", "waiter",
    "wafer", "cooker", "cooked", "cooking", "slicer", "sliced", "washer", "pointed", "plant",
    "plane", "plain", "close", "closed", "knows", "known", "spoon", "sponge", "potter", "patter",
    "bowling", "mugging", "coffer", "coffin", "faucets", "mirrors", "stover", "drawn", "drawing",
    "sofas", "safer", "cups", "shell", "shall", "towels", "plenty", "pillar", "bottom", "button",
    "laptops", "candy", "handle", "dresses", "dressed", "dressing", "closer", "closet", "tables",
    "desks", "lamps", "toilets", "sinks", "counters", "pants", "plants", "paint", "point",
    "paints", "pints", "potted", "panel", "penny", "penal", "pencils", "kettles", "knifes",
    "forks", "form", "forms", "works", "boxes", "boxer", "stools", "shelve", "shelved", "sofa",
    "spatial", "special", "speak", "spray", "sprayed", "bread", "apples", "eggs", "potatos",
    "tomatos", "thanks", "there", "three", "these", "those", "their", "where", "which", "while",
    "white", "whole", "would", "could", "should", "other", "after", "again", "about", "above",
    "below", "under", "right", "first", "next", "clean", "cleaned", "clear", "cleat", "dirty",
    "rinse", "slice", "slices", "piece", "pieces", "please", "plates", "cool", "cold", "hold",
    "holder", "holds", "think", "thing", "things", "sure", "great", "good", "nice", "fine", "wait",
    "sorry", "maybe", "mean", "done", "found",
];

/// A Metaphone-like sound key: letters that sound alike share a code
/// (c/k/q, s/z, f/v/ph, t/d, j/g before e, i, y), doubled codes collapse, and
/// vowels count only as the first letter. Non-letters are dropped.
pub fn phonetic(word: &str) -> String {
    let s: Vec<char> = word
        .to_lowercase()
        .chars()
        .filter(|c| c.is_ascii_alphabetic())
        .collect();
    let vowel = |c: char| matches!(c, 'a' | 'e' | 'i' | 'o' | 'u' | 'y');
    let at = |i: usize| s.get(i).copied().unwrap_or(' ');
    let mut out = String::new();
    let mut i = 0;
    // Silent first letters.
    if s.len() > 1
        && matches!(
            (s[0], s[1]),
            ('k', 'n') | ('g', 'n') | ('w', 'r') | ('p', 's')
        )
    {
        i = 1;
    }
    while i < s.len() {
        let c = s[i];
        let next = at(i + 1);
        let code: Option<char> = match c {
            'a' | 'e' | 'i' | 'o' | 'u' | 'y' => (i == 0).then_some('A'),
            'b' | 'p' if c == 'p' && next == 'h' => {
                i += 1;
                Some('F')
            }
            'b' | 'p' => Some('P'),
            'c' if next == 'h' => {
                i += 1;
                Some('X')
            }
            'c' if matches!(next, 'e' | 'i' | 'y') => Some('S'),
            'c' | 'k' | 'q' => Some('K'),
            'g' if next == 'h' => {
                i += 1;
                None
            }
            'g' | 'j' if c == 'j' || matches!(next, 'e' | 'i' | 'y') => Some('J'),
            'g' => Some('K'),
            'd' if next == 'g' => None,
            'd' | 't' if next == 'h' => {
                i += 1;
                Some('0')
            }
            'd' | 't' => Some('T'),
            'f' | 'v' => Some('F'),
            's' if next == 'h' => {
                i += 1;
                Some('X')
            }
            's' | 'z' => Some('S'),
            'x' => Some('S'),
            'h' => (i == 0 && vowel(next)).then_some('H'),
            'w' => (vowel(next)).then_some('W'),
            'l' | 'm' | 'n' | 'r' => Some(c.to_ascii_uppercase()),
            _ => None,
        };
        if let Some(k) = code {
            if !out.ends_with(k) {
                out.push(k);
            }
        }
        i += 1;
    }
    out
}

/// Damerau-Levenshtein distance (optimal string alignment).
fn distance(a: &str, b: &str) -> usize {
    super::lexicon::edit_distance(a, b)
}

/// Whether `w` is an ordinary word that is never a near spelling of a name
/// (see the module docs).
pub fn is_common_word(w: &str) -> bool {
    static SET: OnceLock<BTreeSet<String>> = OnceLock::new();
    SET.get_or_init(|| {
        let names: BTreeSet<String> = entries()
            .iter()
            .flat_map(|e| e.words.iter().cloned())
            .collect();
        let mut set: BTreeSet<String> = COMMON.iter().map(|s| s.to_string()).collect();
        set.extend(
            hearth_env::dialog::vocabulary()
                .into_iter()
                .filter(|w| !names.contains(w) && !names.contains(&singular(w))),
        );
        set
    })
    .contains(w)
}

/// Whether `w` is a word the lexicon knows as spelled: a word of an object
/// name or an ordinary word. Such a word is not a typo of another word ("plate"
/// is not a near spelling of "place", nor "oven" of "open").
pub fn is_known_word(w: &str) -> bool {
    static NAMES: OnceLock<BTreeSet<String>> = OnceLock::new();
    let names = NAMES.get_or_init(|| {
        entries()
            .iter()
            .flat_map(|e| e.words.iter().cloned())
            .collect()
    });
    names.contains(w) || names.contains(&singular(w)) || is_common_word(w)
}

/// How a dialog word fits a vocabulary word.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Fit {
    /// Not at all.
    No,
    /// A near spelling (typo or same sound).
    Near,
    /// The same word, plurals folded.
    Exact,
}

/// How dialog word `w` fits vocabulary word `k` whose phonetic key is `key`.
pub fn fit(w: &str, k: &str, key: &str) -> Fit {
    if w == k {
        return Fit::Exact;
    }
    let s = singular(w);
    if s == k || w.trim_end_matches("'s") == k {
        return Fit::Exact;
    }
    if is_common_word(w) || is_common_word(&s) {
        return Fit::No;
    }
    let m = k.chars().count();
    let near = |s: &str| {
        let n = s.chars().count();
        // A three-letter name with one letter doubled ("armm", "cupp").
        if m == 3 {
            return n == 4 && doubled(s, k);
        }
        if n < 4 || m < 4 {
            return false;
        }
        let d = distance(s, k);
        let same_first = s.chars().next() == k.chars().next();
        let typo = match m {
            // A swap of two adjacent letters or one doubled letter only.
            4 => d == 1 && same_first && (n == m || (n == m + 1 && doubled(s, k))),
            5..=7 => d <= 1 && same_first && n >= 5,
            _ => d <= 2 && same_first && n + 2 >= m,
        };
        typo || (n >= 5 && m >= 5 && key.len() >= 2 && d <= 2 && phonetic(s) == key)
    };
    if near(w) || near(&s) {
        Fit::Near
    } else {
        Fit::No
    }
}

/// Whether `w` is `k` with one letter doubled.
fn doubled(w: &str, k: &str) -> bool {
    let w: Vec<char> = w.chars().collect();
    (1..w.len()).any(|i| {
        w[i] == w[i - 1] && {
            let mut v = w.clone();
            v.remove(i);
            v.iter().collect::<String>() == k
        }
    })
}

/// A type's name as words: "CoffeeMachine" is "coffee machine", "TVStand"
/// "tv stand", "CD" "cd".
pub fn plain_name(t: T) -> Vec<String> {
    let c: Vec<char> = t.name().chars().collect();
    let mut out = String::new();
    for (i, &x) in c.iter().enumerate() {
        let prev_lower = i > 0 && c[i - 1].is_lowercase();
        let acronym_end =
            i > 0 && c[i - 1].is_uppercase() && c.get(i + 1).is_some_and(|n| n.is_lowercase());
        if x.is_uppercase() && (prev_lower || acronym_end) {
            out.push(' ');
        }
        out.extend(x.to_lowercase());
    }
    super::lexicon::words(&out)
}

/// One vocabulary phrase.
#[derive(Clone, Debug)]
pub struct Entry {
    /// Its words, lower case.
    pub words: Vec<String>,
    /// The phonetic key of each word.
    pub keys: Vec<String>,
    /// The type it names.
    pub ty: T,
}

/// Every phrase of the vocabulary: the lexicon's original phrases first (in
/// their order), then every type's split name and [`NAMES`]; longest first,
/// the order kept within a length.
pub fn entries() -> &'static [Entry] {
    static E: OnceLock<Vec<Entry>> = OnceLock::new();
    E.get_or_init(|| {
        let mut out: Vec<(Vec<String>, T)> = super::lexicon::trained_phrases().to_vec();
        for &t in T::ALL {
            out.push((plain_name(t), t));
        }
        out.extend(NAMES.iter().map(|(s, t)| (super::lexicon::words(s), *t)));
        let mut seen = BTreeSet::new();
        out.retain(|(w, _)| seen.insert(w.clone()));
        out.sort_by_key(|(w, _)| std::cmp::Reverse(w.len()));
        out.into_iter()
            .map(|(words, ty)| Entry {
                keys: words.iter().map(|w| phonetic(w)).collect(),
                words,
                ty,
            })
            .collect()
    })
}

/// The phrase the words `ws` spell from word `i` on: (its length in words, its
/// type). Longest phrases first; within a length an exact spelling wins.
pub fn match_at(ws: &[String], i: usize) -> Option<(usize, T)> {
    let es = entries();
    let mut k = 0;
    while k < es.len() {
        let len = es[k].words.len();
        let end = es[k..]
            .iter()
            .position(|e| e.words.len() != len)
            .map_or(es.len(), |p| k + p);
        if i + len <= ws.len() {
            let mut best: Option<(Fit, T)> = None;
            for e in &es[k..end] {
                let f = e
                    .words
                    .iter()
                    .zip(&e.keys)
                    .enumerate()
                    .map(|(j, (pw, key))| fit(&ws[i + j], pw, key))
                    .min()
                    .unwrap_or(Fit::No);
                if f > Fit::No && best.is_none_or(|(b, _)| f > b) {
                    best = Some((f, e.ty));
                    if f == Fit::Exact {
                        break;
                    }
                }
            }
            if let Some((_, t)) = best {
                return Some((len, t));
            }
        }
        k = end;
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::planner::lexicon::mentions;

    fn read(text: &str) -> Vec<T> {
        mentions(text).into_iter().map(|m| m.1).collect()
    }

    /// The longest vocabulary word (five letters or more) naming `t`.
    fn long_name(t: T) -> Option<String> {
        entries()
            .iter()
            .filter(|e| e.ty == t)
            .flat_map(|e| e.words.iter())
            .filter(|w| w.len() >= 5 && w.chars().all(|c| c.is_ascii_alphabetic()))
            .max_by_key(|w| w.len())
            .cloned()
    }

    /// `long_name(t)`, a phrase of `t` holding it, and where it stands there.
    fn long_name_in_phrase(t: T) -> (String, Vec<String>, usize) {
        let name = long_name(t).unwrap();
        let phrase = entries()
            .iter()
            .find(|e| e.ty == t && e.words.contains(&name))
            .unwrap();
        let at = phrase.words.iter().position(|w| *w == name).unwrap();
        (name, phrase.words.clone(), at)
    }

    /// The single word naming `t` alone, if it does (a one-word phrase).
    fn reads_alone(w: &str, t: T) -> bool {
        match_at(&[w.to_string()], 0) == Some((1, t))
    }

    #[test]
    fn every_type_has_a_plain_name() {
        for &t in T::ALL {
            let plain = plain_name(t);
            let got = match_at(&plain, 0);
            assert_eq!(got.map(|g| g.1), Some(t), "{t:?} by its own name {plain:?}");
            assert!(long_name(t).is_some(), "{t:?} has no name of five letters");
        }
    }

    #[test]
    fn every_type_is_reached_by_a_one_edit_misspelling() {
        for &t in T::ALL {
            let (name, words, at) = long_name_in_phrase(t);
            // Replace the third letter by another one.
            let mut c: Vec<char> = name.chars().collect();
            c[2] = if c[2] == 'x' { 'z' } else { 'x' };
            let typo: String = c.iter().collect();
            let mut ws = words.clone();
            ws[at] = typo.clone();
            assert_eq!(
                match_at(&ws, 0).map(|m| m.1),
                Some(t),
                "{t:?}: {ws:?} (typo of {name})"
            );
        }
    }

    #[test]
    fn every_type_is_reached_by_its_phonetic_key() {
        for &t in T::ALL {
            let (name, words, at) = long_name_in_phrase(t);
            // Two edits that keep the sound: a consonant doubled and an
            // inner vowel changed (or a second consonant doubled).
            let mut c: Vec<char> = name.chars().collect();
            let vowel = |x: char| "aeiou".contains(x);
            let plain = |i: usize| "lmnrbf".contains(c[i]) && c[i] != c[i - 1];
            let other = |i: usize| {
                !vowel(c[i]) && c[i] != c[i - 1] && c[i] != 'h' && c.get(i + 1) != Some(&'h')
            };
            let cons = (1..c.len())
                .find(|&i| plain(i))
                .or_else(|| (1..c.len()).find(|&i| other(i)))
                .unwrap();
            c.insert(cons, c[cons]);
            let soft = |x: char| "cg".contains(x);
            if let Some(v) =
                (1..c.len()).find(|&i| vowel(c[i]) && !vowel(c[i - 1]) && !soft(c[i - 1]))
            {
                c[v] = if c[v] == 'o' { 'u' } else { 'o' };
            } else if let Some(k) = (cons + 2..c.len()).find(|&i| !vowel(c[i])) {
                c.insert(k, c[k]);
            }
            let sound: String = c.iter().collect();
            assert_eq!(phonetic(&sound), phonetic(&name), "{sound} vs {name}");
            let mut ws = words.clone();
            ws[at] = sound.clone();
            assert_eq!(
                match_at(&ws, 0).map(|m| m.1),
                Some(t),
                "{t:?}: {ws:?} (sounds like {name})"
            );
        }
    }

    #[test]
    fn phonetic_keys_group_sounds() {
        assert_eq!(phonetic("cabinet"), phonetic("kabinet"));
        assert_eq!(phonetic("faucet"), phonetic("fawcet"));
        assert_eq!(phonetic("microwave"), phonetic("mikrowave"));
        assert_eq!(phonetic("phone"), phonetic("fone"));
        assert_ne!(phonetic("plate"), phonetic("place"));
        assert_ne!(phonetic("knife"), phonetic("fork"));
        assert_eq!(read("open the kabinet"), vec![T::Cabinet]);
        assert_eq!(read("turn on the fawcet"), vec![T::Faucet]);
        assert_eq!(
            read("the letuce and the tomatoe"),
            vec![T::Lettuce, T::Tomato]
        );
    }

    #[test]
    fn names_people_use() {
        let cases: &[(&str, T)] = &[
            ("grab the coffee cup", T::Mug),
            ("use the cutting knife", T::Knife),
            ("the butter knife is there", T::ButterKnife),
            ("open the refrigerator", T::Fridge),
            ("put it on the stove top", T::StoveBurner),
            ("on the burner", T::StoveBurner),
            ("by the tv", T::Television),
            ("on the couch", T::Sofa),
            ("in the sink basin", T::SinkBasin),
            ("the red fruit", T::Apple),
            ("a frying pan", T::Pan),
            ("the nightstand", T::SideTable),
            ("the trash can", T::GarbageCan),
            ("water the potted plant", T::HousePlant),
            ("the watering can", T::WateringCan),
        ];
        for (text, t) in cases {
            assert_eq!(read(text), vec![*t], "{text}");
        }
    }

    #[test]
    fn the_generators_folk_names_read_as_their_types() {
        // Every name the varied dialogs call a type by is read as that type.
        let mut named = 0;
        for t in T::ALL {
            for name in hearth_env::dialog::names::folk(*t) {
                assert_eq!(
                    read(&format!("grab the {name}")),
                    vec![t.task_class()],
                    "{name}"
                );
                named += 1;
            }
        }
        assert!(named >= 40, "{named}");
    }

    #[test]
    fn near_words_are_not_names() {
        // Short words are exact; ordinary words near a name are not the name.
        assert_eq!(read("pick it up"), vec![]);
        assert_eq!(read("can you make a plan"), vec![]);
        assert_eq!(read("place it there"), vec![]);
        assert_eq!(read("put them all on the same one"), vec![]);
        assert_eq!(read("two toasted slices"), vec![]);
        assert_eq!(read("a little bit"), vec![]);
        assert_eq!(read("put it in the pan"), vec![T::Pan]);
        assert_eq!(read("a cup"), vec![T::Cup]);
        assert_eq!(read("a pen"), vec![T::Pen]);
        assert!(!reads_alone("can", T::GarbageCan));
        assert!(!reads_alone("can", T::WateringCan));
        assert!(!reads_alone("pot", T::Potato));
        assert!(!reads_alone("put", T::Pot));
        assert!(!reads_alone("boil", T::Bowl));
        assert!(!reads_alone("store", T::StoveBurner));
        assert!(!reads_alone("soon", T::Spoon));
        assert_eq!(fit("plan", "pan", &phonetic("pan")), Fit::No);
        assert_eq!(fit("up", "cup", &phonetic("cup")), Fit::No);
        assert_eq!(fit("bwol", "bowl", &phonetic("bowl")), Fit::Near);
        assert_eq!(fit("mugs", "mug", &phonetic("mug")), Fit::Exact);
    }
}
