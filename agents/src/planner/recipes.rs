//! Per-family recipes: a detected task (family + arguments, read by
//! [`arguments`]) expanded into subgoals,
//! FILM-style templates of (verb, object) steps. Navigation is implicit (the executor
//! goes to each interaction's object). Choices the family leaves open (which
//! container carries water, microwave or stove, knife or butter knife, which table)
//! follow what the commander mentions anywhere in the dialog.

pub use super::arguments::arguments;
use super::lexicon::{all_mentions, words, Task};
use hearth_env::catalog::{classes, ObjectType as T};
use hearth_env::dialog::{Speaker, Utterance};
use hearth_env::subgoal::{Subgoal, Verb};

/// A subgoal (shorthand for the recipes and the planner's tests).
pub(crate) fn sg(verb: Verb, class: T) -> Subgoal {
    Subgoal { verb, class }
}

/// How many instances an "all" recipe handles (the planner cannot count them).
pub const ALL_REPEAT: usize = 3;

/// The containers a plant is watered with, in the order a follower tries them
/// when the one asked for is not to be had.
pub const WATER_VESSELS: [T; 8] = [
    T::Mug,
    T::Cup,
    T::Bowl,
    T::Pot,
    T::WateringCan,
    T::Bottle,
    T::Kettle,
    T::WineBottle,
];

/// The first of `options` the commander mentions, else `default`.
fn choose(mentioned: &[T], options: &[T], default: T) -> T {
    mentioned
        .iter()
        .copied()
        .find(|t| options.contains(t))
        .unwrap_or(default)
}

fn class_members(name: &str, mentioned: &[T]) -> Vec<T> {
    let set: &[T] = match name {
        "Dishware" => classes::DISHWARE,
        "Drinkware" => classes::DRINKWARE,
        "Tables" => classes::TABLES,
        n => return T::from_name(n).into_iter().collect(),
    };
    let named: Vec<T> = set
        .iter()
        .copied()
        .filter(|t| mentioned.contains(t))
        .collect();
    if named.is_empty() {
        set.to_vec()
    } else {
        named
    }
}

/// Washes the held `x` (or fills it): into the sink, the water on and off, and
/// picked up again.
fn wash(out: &mut Vec<Subgoal>, x: T) {
    out.extend([
        sg(Verb::Place, T::Sink),
        sg(Verb::ToggleOn, T::Faucet),
        sg(Verb::ToggleOff, T::Faucet),
        sg(Verb::Pickup, x),
    ]);
}

/// Washes the dish `x` before it is used (when `wash_dish`) and leaves it on the
/// counter.
fn clean_first(out: &mut Vec<Subgoal>, x: T, wash_dish: bool) {
    if wash_dish {
        out.push(sg(Verb::Pickup, x));
        wash(out, x);
        out.push(sg(Verb::Place, T::CounterTop));
    }
}

/// Boils `x`: in a pot of water on a stove burner, or with `micro` in a bowl of
/// water in the microwave.
pub(crate) fn boil(x: T, micro: bool) -> Vec<Subgoal> {
    let c = if micro { T::Bowl } else { T::Pot };
    let mut out = vec![sg(Verb::Pickup, c)];
    wash(&mut out, c);
    if micro {
        out.extend([sg(Verb::Open, T::Microwave), sg(Verb::Place, T::Microwave)]);
    } else {
        out.push(sg(Verb::Place, T::StoveBurner));
    }
    out.extend([sg(Verb::Pickup, x), sg(Verb::Place, c)]);
    if micro {
        out.extend([
            sg(Verb::Close, T::Microwave),
            sg(Verb::ToggleOn, T::Microwave),
            sg(Verb::ToggleOff, T::Microwave),
        ]);
    } else {
        out.push(sg(Verb::ToggleOn, T::StoveBurner));
    }
    out
}

/// Cooks the held object in the microwave: open, put it in, close, run it, open.
pub(crate) fn cook_in_microwave(out: &mut Vec<Subgoal>) {
    out.extend([
        sg(Verb::Open, T::Microwave),
        sg(Verb::Place, T::Microwave),
        sg(Verb::Close, T::Microwave),
        sg(Verb::ToggleOn, T::Microwave),
        sg(Verb::ToggleOff, T::Microwave),
        sg(Verb::Open, T::Microwave),
    ]);
}

/// Cooks the held object on a stove burner: put it on, switch it on and off.
pub(crate) fn cook_on_stove(out: &mut Vec<Subgoal>) {
    out.extend([
        sg(Verb::Place, T::StoveBurner),
        sg(Verb::ToggleOn, T::StoveBurner),
        sg(Verb::ToggleOff, T::StoveBurner),
    ]);
}

/// Cooks the held slice `s` and picks it up again: in the microwave, unless the
/// commander names the stove or a pan and not the microwave (a slice needs a
/// pan on a burner, which a home may not have ready).
fn cook_held(out: &mut Vec<Subgoal>, s: T, mentioned: &[T]) {
    if s == T::BreadSliced && mentioned.contains(&T::Toaster) {
        out.extend([
            sg(Verb::Place, T::Toaster),
            sg(Verb::ToggleOn, T::Toaster),
            sg(Verb::ToggleOff, T::Toaster),
        ]);
    } else if mentioned.contains(&T::Microwave)
        || !mentioned
            .iter()
            .any(|t| matches!(t, T::StoveBurner | T::StoveKnob | T::Pan))
    {
        cook_in_microwave(out);
    } else {
        cook_on_stove(out);
    }
    out.push(sg(Verb::Pickup, s));
}

fn slice_all(out: &mut Vec<Subgoal>, foods: &[T], mentioned: &[T]) {
    let knife = choose(mentioned, &[T::Knife, T::ButterKnife], T::Knife);
    out.push(sg(Verb::Pickup, knife));
    for &f in foods {
        out.push(sg(Verb::Slice, f));
    }
    out.push(sg(Verb::Place, T::CounterTop));
}

fn n(p: &[String], i: usize) -> usize {
    p.get(i).and_then(|s| s.parse().ok()).unwrap_or(0)
}

/// Whether the commander speaks of washing, the sink, the tap or water ("rinse
/// it first", "it needs washing", "put it in the sink", "turn on the tap"; not "a
/// clean mug": statements say that whether or not it is dirty).
fn wash_said(dialog: &[Utterance], mentioned: &[T]) -> bool {
    mentioned
        .iter()
        .any(|t| matches!(t, T::Sink | T::SinkBasin | T::Faucet))
        || dialog
            .iter()
            .filter(|u| u.speaker == Speaker::Commander)
            .flat_map(|u| words(&u.text))
            .any(|w| {
                w.starts_with("wash")
                    || w.starts_with("rins")
                    || w.starts_with("dirt")
                    || w.starts_with("water")
                    || w == "filthy"
                    || w == "tap"
            })
}

/// The subgoals of a whole task (TfD): every dish it wants clean is washed first.
pub fn expand(task: &Task, dialog: &[Utterance]) -> Vec<Subgoal> {
    expand_washing(task, dialog, true)
}

/// The subgoals of a task. A dish it wants clean (the coffee's mug, the plate of
/// a toast or a salad) is washed before it is used: with `always`, whether or not
/// anyone says it is dirty (the follower cannot see dirt, people often do not
/// mention it, and washing a clean dish only costs steps); otherwise (the rest of a
/// task under way, where the commander tells each step) only when the commander
/// speaks of washing.
pub fn expand_washing(task: &Task, dialog: &[Utterance], always: bool) -> Vec<Subgoal> {
    let mentioned = all_mentions(dialog);
    let p = &task.params;
    let mut out = Vec::new();
    let wash_dish = always || wash_said(dialog, &mentioned);
    match task.family {
        "Water Plant" => {
            let c = choose(&mentioned, &WATER_VESSELS, T::Cup);
            out.push(sg(Verb::Pickup, c));
            // Filled at the sink whether or not the commander says so: the
            // container found may be empty, and filling a full one is harmless.
            wash(&mut out, c);
            out.push(sg(Verb::Pour, T::HousePlant));
        }
        "Coffee" => {
            out.push(sg(Verb::Pickup, T::Mug));
            if wash_dish {
                wash(&mut out, T::Mug);
                out.push(sg(Verb::Pour, T::Sink));
            }
            out.extend([
                sg(Verb::Place, T::CoffeeMachine),
                sg(Verb::ToggleOn, T::CoffeeMachine),
            ]);
        }
        "Clean All X" => {
            for x in class_members(&p[0], &mentioned) {
                for _ in 0..ALL_REPEAT.min(2) {
                    out.push(sg(Verb::Pickup, x));
                    wash(&mut out, x);
                    out.push(sg(Verb::Place, T::CounterTop));
                }
            }
        }
        "Put All X On Y" | "Put All X In One Y" => {
            let ys = class_members(&p[2], &mentioned);
            let y = ys.first().copied().unwrap_or(T::CounterTop);
            for x in class_members(&p[0], &mentioned) {
                for _ in 0..ALL_REPEAT {
                    out.extend([sg(Verb::Pickup, x), sg(Verb::Place, y)]);
                }
            }
        }
        "Boil X" => {
            let x = T::from_name(&p[0]).unwrap_or(T::Potato);
            let micro = mentioned.contains(&T::Microwave) || mentioned.contains(&T::Bowl);
            out.extend(boil(x, micro));
        }
        "Plate Of Toast" => {
            clean_first(&mut out, T::Plate, wash_dish);
            slice_all(&mut out, &[T::Bread], &mentioned);
            out.push(sg(Verb::Pickup, T::BreadSliced));
            let m: Vec<T> = vec![T::Toaster];
            cook_held(&mut out, T::BreadSliced, &m);
            out.push(sg(Verb::Place, T::Plate));
        }
        "N Slices Of X In Y" | "N Cooked Slices Of X In Y" => {
            let s = T::from_name(&p[1]).unwrap_or(T::TomatoSliced);
            let src = T::ALL
                .iter()
                .copied()
                .find(|t| t.info().slices_into.is_some_and(|(q, _)| q == s))
                .unwrap_or(T::Tomato);
            let y = T::from_name(&p[3]).unwrap_or(T::Plate);
            clean_first(&mut out, y, wash_dish);
            slice_all(&mut out, &[src], &mentioned);
            for _ in 0..n(p, 0).max(1) {
                out.push(sg(Verb::Pickup, s));
                if task.family.contains("Cooked") {
                    cook_held(&mut out, s, &mentioned);
                }
                out.push(sg(Verb::Place, y));
            }
        }
        "Sandwich" | "Salad" => {
            let np = if task.family == "Salad" { n(p, 2) } else { 0 };
            let sandwich = task.family == "Sandwich";
            clean_first(&mut out, T::Plate, wash_dish);
            plated(&mut out, sandwich, n(p, 0), n(p, 1), np, &mentioned);
        }
        "Breakfast" => {
            let serve = p
                .get(13)
                .and_then(|s| T::from_name(s))
                .unwrap_or(T::CounterTop);
            let dish = |i: usize| p.get(i).and_then(|s| T::from_name(s)).unwrap_or(T::Plate);
            // Each item in the order the parameters list them; a dish goes on
            // the serving receptacle before it is filled, as a person would.
            // A dish is washed on its way to the table (the coffee's mug before
            // the machine, not after).
            let serve_it = |out: &mut Vec<Subgoal>, x: T| {
                out.push(sg(Verb::Pickup, x));
                if wash_dish && x != T::Mug {
                    wash(out, x);
                }
                out.push(sg(Verb::Place, serve));
            };
            for _ in 0..n(p, 0) {
                out.push(sg(Verb::Pickup, T::Mug));
                if wash_dish {
                    wash(&mut out, T::Mug);
                    out.push(sg(Verb::Pour, T::Sink));
                }
                out.extend([
                    sg(Verb::Place, T::CoffeeMachine),
                    sg(Verb::ToggleOn, T::CoffeeMachine),
                ]);
                serve_it(&mut out, T::Mug);
            }
            for _ in 0..n(p, 1) {
                serve_it(&mut out, T::Plate);
                slice_all(&mut out, &[T::Bread], &mentioned);
                out.push(sg(Verb::Pickup, T::BreadSliced));
                cook_held(&mut out, T::BreadSliced, &[T::Toaster]);
                out.push(sg(Verb::Place, T::Plate));
            }
            for _ in 0..n(p, 2) {
                let y = dish(3);
                serve_it(&mut out, y);
                slice_all(&mut out, &[T::Potato], &mentioned);
                for _ in 0..2 {
                    out.push(sg(Verb::Pickup, T::PotatoSliced));
                    cook_held(&mut out, T::PotatoSliced, &mentioned);
                    out.push(sg(Verb::Place, y));
                }
            }
            for _ in 0..n(p, 4) {
                let y = dish(5);
                serve_it(&mut out, y);
                slice_all(&mut out, &[T::Apple], &mentioned);
                out.extend([sg(Verb::Pickup, T::AppleSliced), sg(Verb::Place, y)]);
            }
            for _ in 0..n(p, 6) {
                serve_it(&mut out, T::Plate);
                plated(&mut out, true, n(p, 7), n(p, 8), 0, &mentioned);
            }
            for _ in 0..n(p, 9) {
                serve_it(&mut out, T::Plate);
                plated(&mut out, false, n(p, 10), n(p, 11), n(p, 12), &mentioned);
            }
        }
        _ => {}
    }
    out
}

/// A sandwich (two toasted bread slices and `nl` lettuce, `nt` tomato slices)
/// or a salad (`nl` lettuce, `nt` tomato, `np` cooked potato slices) on a plate.
fn plated(
    out: &mut Vec<Subgoal>,
    sandwich: bool,
    nl: usize,
    nt: usize,
    np: usize,
    mentioned: &[T],
) {
    let mut foods = vec![];
    if sandwich {
        foods.push(T::Bread);
    }
    for (k, f) in [(nl, T::Lettuce), (nt, T::Tomato), (np, T::Potato)] {
        if k > 0 {
            foods.push(f);
        }
    }
    slice_all(out, &foods, mentioned);
    if sandwich {
        for _ in 0..2 {
            out.push(sg(Verb::Pickup, T::BreadSliced));
            cook_held(out, T::BreadSliced, &[T::Toaster]);
            out.push(sg(Verb::Place, T::Plate));
        }
    }
    for (k, s) in [(nl, T::LettuceSliced), (nt, T::TomatoSliced)] {
        for _ in 0..k {
            out.extend([sg(Verb::Pickup, s), sg(Verb::Place, T::Plate)]);
        }
    }
    for _ in 0..np {
        out.push(sg(Verb::Pickup, T::PotatoSliced));
        cook_held(out, T::PotatoSliced, mentioned);
        out.push(sg(Verb::Place, T::Plate));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::planner::say;

    #[test]
    fn recipes_expand_families() {
        let t = Task {
            family: "N Slices Of X In Y",
            params: vec![
                "2".into(),
                "TomatoSliced".into(),
                "on".into(),
                "Plate".into(),
            ],
        };
        let g = expand(&t, &[say("grab the butter knife")]);
        assert_eq!(
            g,
            vec![
                // The plate is washed first, dirty or not.
                sg(Verb::Pickup, T::Plate),
                sg(Verb::Place, T::Sink),
                sg(Verb::ToggleOn, T::Faucet),
                sg(Verb::ToggleOff, T::Faucet),
                sg(Verb::Pickup, T::Plate),
                sg(Verb::Place, T::CounterTop),
                sg(Verb::Pickup, T::ButterKnife),
                sg(Verb::Slice, T::Tomato),
                sg(Verb::Place, T::CounterTop),
                sg(Verb::Pickup, T::TomatoSliced),
                sg(Verb::Place, T::Plate),
                sg(Verb::Pickup, T::TomatoSliced),
                sg(Verb::Place, T::Plate),
            ]
        );
        let w = expand(
            &Task {
                family: "Water Plant",
                params: vec![],
            },
            &[say("get the pot")],
        );
        // The container is filled at the sink even when nobody says so.
        assert_eq!(
            w,
            vec![
                sg(Verb::Pickup, T::Pot),
                sg(Verb::Place, T::Sink),
                sg(Verb::ToggleOn, T::Faucet),
                sg(Verb::ToggleOff, T::Faucet),
                sg(Verb::Pickup, T::Pot),
                sg(Verb::Pour, T::HousePlant)
            ]
        );
    }

    #[test]
    fn breakfast_washes_its_dishes_and_never_the_coffee() {
        let t = Task {
            family: "Breakfast",
            params: [
                "1",
                "1",
                "0",
                "Plate",
                "0",
                "Plate",
                "0",
                "1",
                "1",
                "0",
                "1",
                "1",
                "1",
                "DiningTable",
            ]
            .map(String::from)
            .to_vec(),
        };
        let washed = expand(&t, &[say("make breakfast: a coffee and a plate of toast")]);
        let faucet = |p: &[Subgoal]| {
            p.iter()
                .filter(|g| g.verb == Verb::ToggleOn && g.class == T::Faucet)
                .count()
        };
        // The mug before the machine, the plate before it is served.
        assert_eq!(faucet(&washed), 2);
        // The rest of a task under way washes only when the commander says so.
        let plain = expand_washing(&t, &[say("a coffee and a plate of toast")], false);
        assert_eq!(faucet(&plain), 0);
        let told = expand_washing(&t, &[say("rinse the plate, it's dirty")], false);
        assert_eq!(faucet(&told), 2);
        let machine = washed
            .iter()
            .position(|g| g.verb == Verb::ToggleOn && g.class == T::CoffeeMachine)
            .unwrap();
        assert_eq!(washed[machine + 1], sg(Verb::Pickup, T::Mug));
        assert_eq!(washed[machine + 2], sg(Verb::Place, T::DiningTable));
    }
}
