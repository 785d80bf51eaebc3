//! The fixed word vocabulary of generated dialogs (for tokenisers), built from
//! the dialog generator's own phrase tables, so it needs no download.
//!
//! Invariant: the result is sorted and deduplicated, and depends only on the
//! compiled phrase tables (the same build gives the same vocabulary). Words are
//! maximal runs of ASCII letters and digits, lower-cased; template slots such
//! as `{o}` contribute nothing.

use super::location::Relation;
use super::{names, statement, templates as t};
use crate::catalog::ObjectType;
use crate::subgoal::Verb;
use crate::task::families::FAMILIES;
use std::collections::BTreeSet;

const VERBS: [Verb; 9] = [
    Verb::Navigate,
    Verb::Pickup,
    Verb::Place,
    Verb::Open,
    Verb::Close,
    Verb::ToggleOn,
    Verb::ToggleOff,
    Verb::Slice,
    Verb::Pour,
];

/// Common words of location phrases, counts and replies not spelled out in a table.
const EXTRA: &str = "a an the one two three four five six seven eight nine ten on in of to \
    left right above below under next near by over underneath inside top it them that this \
    these those and or yes no ok okay sliced slices slice cooked pieces piece some all every \
    pick up place put open close turn on off pour cut water coffee toast";

fn words(text: &str, out: &mut BTreeSet<String>) {
    let mut in_slot = false;
    for w in text.split(|c: char| {
        if c == '{' {
            in_slot = true;
        }
        let split = !c.is_ascii_alphanumeric() || in_slot;
        if c == '}' {
            in_slot = false;
        }
        split
    }) {
        if !w.is_empty() {
            out.insert(w.to_ascii_lowercase());
        }
    }
}

/// The vocabulary: every word of the dialog phrase tables, task statements,
/// object names and synonyms, sorted.
pub fn vocabulary() -> Vec<String> {
    let mut out = BTreeSet::new();
    let tables: [&[&str]; 19] = [
        t::FOLLOWER_OPEN,
        t::COMMANDER_GREET,
        t::FOLLOWER_ASK_TASK,
        t::HINT,
        t::WHERE,
        t::WHICH,
        t::WHICH_ANSWER,
        t::NEXT,
        t::ACK,
        t::DONE,
        t::PRAISE,
        t::FOLLOWER_FILLER,
        t::COMMANDER_FILLER,
        t::CORRECT_OTHER,
        t::CORRECT_WRONG,
        t::SORRY,
        t::FOLLOWER_CLOSE,
        t::COMMANDER_CLOSE,
        t::BYE,
    ];
    for table in tables {
        for s in table {
            words(s, &mut out);
        }
    }
    for f in FAMILIES {
        words(f, &mut out);
        for s in statement::templates(f) {
            words(s, &mut out);
        }
    }
    for ty in ObjectType::ALL {
        words(ty.name(), &mut out);
        words(&names::split_camel(ty.name()), &mut out);
        words(&names::plural(&names::plain(*ty)), &mut out);
        for s in names::synonyms(*ty) {
            words(&s, &mut out);
            words(&names::plural(&s), &mut out);
        }
        for v in VERBS {
            for s in t::instruction(v, *ty) {
                words(s, &mut out);
            }
        }
    }
    for r in [
        Relation::LeftOf,
        Relation::RightOf,
        Relation::Above,
        Relation::Below,
        Relation::NextTo,
    ] {
        for s in r.phrases() {
            words(s, &mut out);
        }
    }
    words(EXTRA, &mut out);
    for n in 0..=20 {
        out.insert(n.to_string());
    }
    out.into_iter().collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_vocabulary_is_sorted_and_covers_the_tables() {
        let v = vocabulary();
        assert!(v.windows(2).all(|w| w[0] < w[1]));
        for w in ["hello", "mug", "countertop", "slice", "left", "20"] {
            assert!(v.binary_search(&w.to_string()).is_ok(), "{w}");
        }
        assert!(v.iter().all(|w| !w.contains('{')));
    }

    #[test]
    fn slots_are_skipped_and_words_lowercased() {
        let mut s = BTreeSet::new();
        words("Grab the {o} {loc}, please!", &mut s);
        let v: Vec<&str> = s.iter().map(String::as_str).collect();
        assert_eq!(v, ["grab", "please", "the"]);
    }
}
