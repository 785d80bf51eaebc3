//! A family's parameters from its statement and the rest of the dialog: the
//! (X, prep, Y) of "put" and "clean" statements, slice counts (given in the
//! statement, when the follower asks, or corrected later), the slices of a
//! sandwich or salad per food, a breakfast's items and serving spot. What a
//! statement leaves out is taken from the commander's other messages (the
//! object of "wash every one of them", the menu after "set breakfast on the
//! table").

use super::lexicon::{corrected_mentions, count_word, words, Task};
use hearth_env::catalog::ObjectType as T;
use hearth_env::dialog::{Speaker, Utterance};

fn class_word(ws: &[String], m: &[(usize, T)], i: usize) -> Option<String> {
    // Class sets by their nouns.
    let w = ws.get(i).map(String::as_str).unwrap_or("");
    let _ = m;
    Some(
        match w {
            "dish" | "dishes" | "dishware" => "Dishware",
            "drinkware" => "Drinkware",
            "tables" | "surface" | "surfaces" => "Tables",
            _ => return None,
        }
        .to_string(),
    )
}

/// The (X, prep, Y) of a "put"/"clean"/"slices" statement.
fn xy(text: &str) -> (Option<String>, String, Option<String>) {
    let ws = words(text);
    let m = corrected_mentions(text);
    // "to" ("move all the keys to the end table") only when no other
    // preposition says where ("go to the fridge and put them on the table").
    let prep_at = ws
        .iter()
        .position(|w| {
            matches!(
                w.as_str(),
                "in" | "on" | "into" | "onto" | "inside" | "atop"
            )
        })
        .or_else(|| ws.iter().position(|w| w == "to"));
    let prep = prep_at.map_or("on", |i| {
        if matches!(ws[i].as_str(), "on" | "onto" | "atop") {
            "on"
        } else {
            "in"
        }
    });
    let mut x = None;
    let mut y = None;
    for i in 0..ws.len() {
        let set = class_word(&ws, &m, i);
        let ty = m
            .iter()
            .find(|(k, _)| *k == i)
            .map(|(_, t)| t.name().to_string());
        let Some(name) = set.or(ty) else {
            continue;
        };
        if prep_at.is_some_and(|p| i > p) {
            if y.is_none() {
                y = Some(name);
            }
        } else if x.is_none() {
            x = Some(name);
        }
    }
    let prep = match prep_at.map(|i| ws[i].as_str()) {
        Some("to") => {
            use hearth_env::catalog::Surface;
            let inside = y
                .as_deref()
                .and_then(T::from_name)
                .is_some_and(|t| matches!(t.info().surface, Surface::Inside | Surface::Basin));
            if inside {
                "in"
            } else {
                "on"
            }
        }
        _ => prep,
    };
    (x, prep.to_string(), y)
}

fn is_slice_word(w: &str) -> bool {
    w.starts_with("slice") || w.starts_with("piece") || w.starts_with("wedge")
}

/// How many slices a text asks for: the count just before a slice word
/// ("two slices", "three pieces", "2 cooked potato slices", "a slice"), or
/// before "of them".
fn asked_slices(ws: &[String]) -> Option<u32> {
    for (i, w) in ws.iter().enumerate() {
        let of_them = w == "of" && ws.get(i + 1).is_some_and(|n| n == "them");
        if is_slice_word(w) || of_them {
            for back in 1..=3 {
                let Some(j) = i.checked_sub(back) else { break };
                if let Some(n) = count_word(&ws[j]) {
                    return Some(n);
                }
                if matches!(ws[j].as_str(), "and" | "the" | "then" | "on" | "in") {
                    break;
                }
            }
        }
    }
    None
}

/// The commander utterances after the one `text` starts with (the statement).
fn after_statement<'a>(dialog: &'a [Utterance], text: &str) -> Vec<&'a Utterance> {
    let first = dialog.iter().position(|u| {
        u.speaker == Speaker::Commander && !u.text.trim().is_empty() && text.contains(u.text.trim())
    });
    let Some(k) = first else { return vec![] };
    let last_of_text = (k..dialog.len())
        .take_while(|&j| {
            dialog[j].speaker != Speaker::Commander || text.contains(dialog[j].text.trim())
        })
        .last()
        .unwrap_or(k);
    dialog[last_of_text + 1..].iter().collect()
}

/// A count the commander gives after the statement in answer to a question
/// ("how many?" / "two") or as a correction ("sorry, i said two? it's three"):
/// the last count word of that answer (not "a").
fn late_count(dialog: &[Utterance], text: &str) -> Option<u32> {
    let later = after_statement(dialog, text);
    let mut out = None;
    let mut prev_follower_question = false;
    for u in dialog {
        let ws = words(&u.text);
        if u.speaker == Speaker::Follower {
            prev_follower_question =
                u.text.contains('?') || u.text.to_lowercase().contains("how many");
            continue;
        }
        if !later.iter().any(|l| std::ptr::eq(*l, u)) {
            prev_follower_question = false;
            continue;
        }
        let fixes = ws
            .iter()
            .any(|w| matches!(w.as_str(), "sorry" | "actually" | "mean" | "said"));
        if prev_follower_question || fixes {
            let n = ws
                .iter()
                .filter(|w| !matches!(w.as_str(), "a" | "an"))
                .filter_map(|w| count_word(w))
                .next_back();
            if n.is_some() {
                out = n;
            }
        }
        prev_follower_question = false;
    }
    out
}

/// Commander text from the statement on (the statement, then what the
/// commander adds after it).
fn from_statement(dialog: &[Utterance], text: &str) -> String {
    let mut out = text.to_string();
    for u in after_statement(dialog, text) {
        if u.speaker == Speaker::Commander {
            out.push_str(". ");
            out.push_str(&u.text);
        }
    }
    out
}

/// The slice counts of `foods` in a recipe description ("two lettuce
/// slices, one tomato slice", "2 lettuce and 1 tomato slice", "one slice
/// each of lettuce, tomato and cooked potato", "one slice of lettuce and two
/// of tomato", "no potato"): a food's count is the count word of its part of
/// the text, "each" carries a count over the list, "no"/"without" is 0.
/// `None` for a food the text does not name.
fn food_counts(text: &str, foods: &[&str]) -> Vec<Option<u32>> {
    let lower = text.to_lowercase();
    let mut out: Vec<Option<u32>> = vec![None; foods.len()];
    // Counts read from "a"/"an" or from no count word at all ("a lettuce
    // sandwich"): a later explicit count of the same food ("2 slices of
    // lettuce") replaces them.
    let mut vague = vec![false; foods.len()];
    for sentence in lower.split(['.', ';', '!', '?', ':']) {
        let mut each: Option<u32> = None;
        for part in sentence.split(',').flat_map(|p| p.split(" and ")) {
            let ws = words(part);
            let first_count = ws.iter().find(|w| count_word(w).is_some());
            let none = ws
                .iter()
                .any(|w| matches!(w.as_str(), "no" | "without" | "not" | "skip"));
            if ws.iter().any(|w| w == "each") {
                each = first_count.and_then(|w| count_word(w));
            }
            for (k, f) in foods.iter().enumerate() {
                let Some(at) = ws.iter().position(|w| super::lexicon::word_matches(w, f)) else {
                    continue;
                };
                // The count nearest before the food, else the part's count.
                let word = ws[..at]
                    .iter()
                    .rev()
                    .find(|w| count_word(w).is_some())
                    .or(first_count);
                let count = word.and_then(|w| count_word(w)).or(each);
                let loose = each.is_none() && word.is_none_or(|w| w == "a" || w == "an");
                if out[k].is_some_and(|n| n > 0) && !none && (!vague[k] || loose) {
                    continue;
                }
                out[k] = Some(if none { 0 } else { count.unwrap_or(1) });
                vague[k] = loose && !none;
            }
        }
    }
    out
}

/// The parameters of `family` from its statement `text` (and the dialog for
/// what the statement leaves out: the object of "wash every one of them",
/// a count given when the follower asks, the recipe's slices, the menu).
pub fn arguments(family: &'static str, text: &str, dialog: &[Utterance]) -> Option<Task> {
    use hearth_env::catalog::Affordances as A;
    let context = super::lexicon::commander_text(dialog);
    let later = from_statement(dialog, text);
    let params: Vec<String> = match family {
        "Water Plant" | "Coffee" | "Plate Of Toast" => vec![],
        "Boil X" => vec!["Potato".into()],
        "Clean All X" => {
            let (x, _, _) = xy(text);
            let dirty = || {
                corrected_mentions(&context)
                    .into_iter()
                    .map(|(_, t)| t)
                    .find(|t| t.has(A::DIRTYABLE) && t.has(A::PICKUPABLE))
                    .map(|t| t.name().to_string())
            };
            // The object washed, not where ("clean em all under the faucet").
            let washable = |n: &String| {
                n == "Dishware"
                    || T::from_name(n).is_some_and(|t| t.has(A::DIRTYABLE) && t.has(A::PICKUPABLE))
            };
            vec![x
                .filter(washable)
                .or_else(dirty)
                .unwrap_or_else(|| "Dishware".into())]
        }
        "Put All X On Y" | "Put All X In One Y" => {
            let (mut x, prep, mut y) = xy(text);
            // The place named first ("pick one shelf and put all the keys on
            // it"): the thing to move is the one that can be carried.
            let carried = |n: &String| T::from_name(n).is_some_and(|t| t.has(A::PICKUPABLE));
            if y.is_none() && x.as_ref().is_some_and(|n| !carried(n)) {
                if let Some(t) = corrected_mentions(text)
                    .into_iter()
                    .map(|(_, t)| t)
                    .find(|t| t.has(A::PICKUPABLE))
                {
                    y = x.take();
                    x = Some(t.name().to_string());
                }
            }
            let x = x.or_else(|| {
                corrected_mentions(&context)
                    .into_iter()
                    .map(|(_, t)| t)
                    .find(|t| t.has(A::PICKUPABLE))
                    .map(|t| t.name().to_string())
            });
            let (prep, y) = match y {
                Some(y) => (prep, Some(y)),
                None => {
                    let (_, p2, y2) = xy(&later);
                    (p2, y2)
                }
            };
            vec![x?, prep, y?]
        }
        "N Slices Of X In Y" | "N Cooked Slices Of X In Y" => {
            let food = super::lexicon::food(text).or_else(|| super::lexicon::food(&later))?;
            let product = food.info().slices_into.map(|(p, _)| p)?;
            let ws = words(text);
            let n = late_count(dialog, text)
                .or_else(|| asked_slices(&ws))
                .unwrap_or(1)
                .max(1);
            let receptacle = |y: &String| T::from_name(y).is_some_and(|t| t.has(A::RECEPTACLE));
            let (_, prep, y) = xy(text);
            let (prep, y) = match y.filter(receptacle) {
                Some(y) => (prep, y),
                None => {
                    let (_, p2, y2) = xy(&later);
                    match y2.filter(receptacle) {
                        Some(y) => (p2, y),
                        None => (prep, "Plate".into()),
                    }
                }
            };
            vec![n.to_string(), product.name().into(), prep, y]
        }
        "Sandwich" | "Salad" => {
            let foods: &[&str] = if family == "Salad" {
                &["lettuce", "tomato", "potato"]
            } else {
                &["lettuce", "tomato"]
            };
            let counts = food_counts(&later, foods);
            let said = counts.iter().any(Option::is_some);
            counts
                .iter()
                .map(|c| c.unwrap_or(u32::from(!said)).to_string())
                .collect()
        }
        "Breakfast" => breakfast_arguments(text, &later),
        _ => return None,
    };
    Some(Task { family, params })
}

/// Where a breakfast is served: tables, counters and seats, not appliances.
fn serving_spot(t: T) -> bool {
    matches!(
        t,
        T::CounterTop
            | T::DiningTable
            | T::CoffeeTable
            | T::SideTable
            | T::Desk
            | T::Shelf
            | T::Dresser
            | T::TVStand
            | T::Sofa
            | T::ArmChair
            | T::Bed
            | T::Chair
            | T::Stool
            | T::Ottoman
    )
}

/// Breakfast's 14 parameters from its statement ("a coffee, two plates of
/// toast, a bowl with two cooked potato slices, a plate with an apple slice, a
/// sandwich and a salad, all on the counter"), or, when the statement names no
/// item ("set breakfast on the table"), from what the commander says after
/// it (`later`): counts per item, the dishes' receptacles, and the serving
/// spot (the last one named). A potato dish holds two slices and an apple
/// dish one, so a count of slices there is not a count of dishes. A sandwich
/// and a salad default to one slice of each of their foods (the statement
/// does not say).
fn breakfast_arguments(text: &str, later: &str) -> Vec<String> {
    let items = breakfast_items(text);
    let items = if items.iter().take(6).all(|n| *n == 0) {
        breakfast_items(later)
    } else {
        items
    };
    let spot = |t: &str| {
        corrected_mentions(t)
            .into_iter()
            .rev()
            .map(|(_, t)| t)
            .find(|t| serving_spot(*t))
    };
    let serve = spot(text)
        .or_else(|| {
            later
                .split(['.', '!', '?', ';'])
                .filter(|s| {
                    let ws = words(s);
                    ws.iter().any(|w| {
                        matches!(
                            w.as_str(),
                            "serve" | "served" | "leave" | "set" | "put" | "all"
                        )
                    })
                })
                .filter_map(spot)
                .next_back()
        })
        .unwrap_or(T::CounterTop);
    let [coffee, toast, potato, potato_y, apple, apple_y, sandwich, salad] = items;
    let dish = |k: u32| if k == 1 { T::Bowl } else { T::Plate };
    let one = |k: u32| if k > 0 { "1" } else { "0" };
    [
        coffee.to_string(),
        toast.to_string(),
        potato.to_string(),
        dish(potato_y).name().to_string(),
        apple.to_string(),
        dish(apple_y).name().to_string(),
        sandwich.to_string(),
        one(sandwich).into(),
        one(sandwich).into(),
        salad.to_string(),
        one(salad).into(),
        one(salad).into(),
        one(salad).into(),
        serve.name().to_string(),
    ]
    .to_vec()
}

/// Breakfast items of a text: counts of coffee, toast, potato dishes, (potato
/// dish is a bowl: 1), apple dishes, (apple dish is a bowl), sandwiches,
/// salads.
fn breakfast_items(text: &str) -> [u32; 8] {
    let lower = text.to_lowercase();
    let (mut coffee, mut toast, mut potato, mut apple, mut sandwich, mut salad) =
        (0, 0, 0, 0, 0, 0);
    let (mut potato_y, mut apple_y) = (0, 0);
    let segments = lower
        .split([',', ';', '.', ':', '!'])
        .flat_map(|s| s.split(" and "))
        .collect::<Vec<_>>();
    for seg in segments {
        let ws = words(seg);
        // A count of dishes or items ("two plates of toast", "one coffee"),
        // not of slices ("two cooked potato slices").
        let item = |x: &str| {
            matches!(
                x,
                "plate" | "plates" | "bowl" | "bowls" | "dish" | "dishes" | "mug" | "mugs"
            )
        };
        let n = ws
            .iter()
            .enumerate()
            .find_map(|(i, w)| {
                let c = count_word(w)?;
                for x in ws.iter().skip(i + 1).take(3) {
                    if is_slice_word(x) {
                        return None;
                    }
                    if item(x) {
                        break;
                    }
                }
                Some(c)
            })
            .unwrap_or(1);
        let has = |k: &str| ws.iter().any(|w| super::lexicon::word_matches(w, k));
        let bowl = || {
            corrected_mentions(seg)
                .into_iter()
                .map(|(_, t)| t)
                .find(|t| matches!(t, T::Plate | T::Bowl))
                .is_some_and(|t| t == T::Bowl)
        };
        if has("toast") {
            toast = n;
        } else if has("coffee") && !has("table") {
            coffee = n;
        } else if has("potato") {
            potato = n;
            potato_y = u32::from(bowl());
        } else if has("apple") {
            apple = n;
            apple_y = u32::from(bowl());
        } else if has("sandwich") {
            sandwich = n;
        } else if has("salad") {
            salad = n;
        }
    }
    [
        coffee, toast, potato, potato_y, apple, apple_y, sandwich, salad,
    ]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::planner::recipes::{expand, sg};
    use crate::planner::say;
    use hearth_env::subgoal::Verb;

    #[test]
    fn arguments_of_put_and_slices() {
        let d = [say("x")];
        let t = arguments(
            "Put All X On Y",
            "so, move every potato on a kitchen table.",
            &d,
        )
        .unwrap();
        assert_eq!(t.params, vec!["Potato", "on", "DiningTable"]);
        let t = arguments("Put All X In One Y", "put every potato in one trash.", &d).unwrap();
        assert_eq!(t.params, vec!["Potato", "in", "GarbageCan"]);
        let t = arguments(
            "N Slices Of X In Y",
            "please place two slices of tomatoo on a plate.",
            &d,
        )
        .unwrap();
        assert_eq!(t.params, vec!["2", "TomatoSliced", "on", "Plate"]);
        let t = arguments(
            "N Slices Of X In Y",
            "today: two bread slices on a plate.",
            &d,
        );
        assert_eq!(t.unwrap().params, vec!["2", "BreadSliced", "on", "Plate"]);
        let t = arguments(
            "N Cooked Slices Of X In Y",
            "place three cooked bread slices on a plate",
            &d,
        );
        assert_eq!(t.unwrap().params, vec!["3", "BreadSliced", "on", "Plate"]);
        assert_eq!(
            arguments("Boil X", "Bol the potato in a bowl", &d)
                .unwrap()
                .params,
            vec!["Potato"]
        );
        let t = arguments(
            "Clean All X",
            "So, please clean all dishes in thee room",
            &d,
        )
        .unwrap();
        assert_eq!(t.params, vec!["Dishware"]);
        let t = arguments(
            "Salad",
            "Make a salad: a slice of lettuce and 2 tomato slices on a plate.",
            &d,
        )
        .unwrap();
        assert_eq!(t.params, vec!["1", "2", "0"]);
    }

    #[test]
    fn breakfast_statements_give_their_items_and_serving_spot() {
        let text = "Prepare breakfast: a coffee, two plates of toast, a bowl with two cooked \
                    potato slices, a plate with an apple slice and a salad, all on the dining table.";
        let t = arguments("Breakfast", text, &[say(text)]).unwrap();
        assert_eq!(
            t.params,
            [
                "1",
                "2",
                "1",
                "Bowl",
                "1",
                "Plate",
                "0",
                "0",
                "0",
                "1",
                "1",
                "1",
                "1",
                "DiningTable"
            ]
        );
        let g = expand(&t, &[say(text)]);
        let serve = sg(Verb::Place, T::DiningTable);
        // The mug, two toast plates, the bowl, the apple plate and the salad plate are served.
        assert_eq!(g.iter().filter(|x| **x == serve).count(), 6);
        assert_eq!(
            g[..9],
            [
                sg(Verb::Pickup, T::Mug),
                sg(Verb::Place, T::Sink),
                sg(Verb::ToggleOn, T::Faucet),
                sg(Verb::ToggleOff, T::Faucet),
                sg(Verb::Pickup, T::Mug),
                sg(Verb::Pour, T::Sink),
                sg(Verb::Place, T::CoffeeMachine),
                sg(Verb::ToggleOn, T::CoffeeMachine),
                sg(Verb::Pickup, T::Mug),
            ]
        );
        // Each cooked slice is picked up twice (to cook it, then to plate it).
        let pickups = |c: T| {
            g.iter()
                .filter(|x| x.verb == Verb::Pickup && x.class == c)
                .count()
        };
        assert_eq!(pickups(T::BreadSliced), 2 * 2);
        assert_eq!(
            pickups(T::PotatoSliced),
            2 * 2 + 2,
            "two for the dish, one for the salad"
        );
        assert_eq!(pickups(T::AppleSliced), 1);
        let sandwich = "Can you make breakfast? A sandwich, served on the counter.";
        let t = arguments("Breakfast", sandwich, &[say(sandwich)]).unwrap();
        assert_eq!(t.params[6..9], ["1", "1", "1"]);
        assert_eq!(t.params[13], "CounterTop");
    }
}
