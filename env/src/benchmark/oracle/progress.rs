//! ProgressCheck: the task's subgoals and steps with their status and a
//! human-readable failure description per unmet condition.
//!
//! Invariants: built only from [`eval::slots`], so `success` agrees with
//! [`Task::is_satisfied`] and a step is done exactly when its goal condition
//! holds for the slot's chosen object; the output depends only on the world.

use crate::catalog::ObjectType;
use crate::sim::Sim;
use crate::task::{eval, Class, Prop, Target, Task, TaskDef};
use crate::world::{Liquid, ObjectId, World};

/// The result of a progress check.
#[derive(Clone, Debug, PartialEq)]
pub struct Progress {
    /// The task description.
    pub description: String,
    /// Whether every goal condition holds.
    pub success: bool,
    /// One subgoal per component (sub-task components included), in evaluation order.
    pub subgoals: Vec<SubgoalStatus>,
}

/// One component of the task (or of a nested sub-task copy).
#[derive(Clone, Debug, PartialEq)]
pub struct SubgoalStatus {
    /// What the component asks for, e.g. "Coffee: mug" or "Breakfast > Coffee #1: mug".
    pub description: String,
    /// Whether every step is done.
    pub done: bool,
    /// The steps of every slot of the component.
    pub steps: Vec<StepStatus>,
}

/// One goal condition of one slot.
#[derive(Clone, Debug, PartialEq)]
pub struct StepStatus {
    /// An instruction, e.g. "Slice the Tomato" or "Put a Tomato slice on a clean Plate".
    pub description: String,
    /// Whether the condition holds.
    pub done: bool,
    /// The best candidate object (for a missing slice product, a whole object to slice).
    pub object_id: Option<ObjectId>,
    /// Its type (or the class's first type when there is no candidate).
    pub object_type: Option<ObjectType>,
    /// Why it is not done, naming the unmet condition; `None` when done.
    pub failure: Option<String>,
}

/// ProgressCheck on a running episode.
pub fn progress_check(sim: &Sim, task: &Task) -> Progress {
    let world = sim.world();
    let def = task.def();
    let mut subgoals: Vec<SubgoalStatus> = Vec::new();
    let mut keys: Vec<(Vec<(usize, u32)>, String)> = Vec::new();
    for slot in eval::slots(def, world) {
        let key = (slot.path.clone(), slot.component.clone());
        let i = match keys.iter().position(|k| *k == key) {
            Some(i) => i,
            None => {
                keys.push(key);
                subgoals.push(SubgoalStatus {
                    description: subgoal_text(def, &slot.path, &slot.component),
                    done: true,
                    steps: Vec::new(),
                });
                subgoals.len() - 1
            }
        };
        let steps = slot_steps(world, sub_def(def, &slot.path), &slot);
        let g = &mut subgoals[i];
        g.done &= steps.iter().all(|s| s.done);
        g.steps.extend(steps);
    }
    Progress {
        description: task.description().to_string(),
        success: task.is_satisfied(world),
        subgoals,
    }
}

fn subgoal_text(def: &TaskDef, path: &[(usize, u32)], comp: &str) -> String {
    let mut parts = vec![def.name.clone()];
    let mut d = def;
    for (i, c) in path {
        match d.subtasks.get(*i) {
            Some(s) => {
                parts.push(format!("{} #{}", s.family, c + 1));
                d = &s.def;
            }
            None => break,
        }
    }
    format!("{}: {comp}", parts.join(" > "))
}

/// The whole type a slice product comes from (Tomato for TomatoSliced).
pub(super) fn slice_source(t: ObjectType) -> Option<ObjectType> {
    ObjectType::ALL
        .iter()
        .copied()
        .find(|s| s.info().slices_into.is_some_and(|(p, _)| p == t))
}

/// Display name with a capital ("Tomato slice", "CoffeeMachine").
fn title(t: ObjectType) -> String {
    match slice_source(t) {
        Some(s) => format!("{} slice", s.name()),
        None => t.name().to_string(),
    }
}

/// Lower-case words ("tomato slice", "coffee machine").
fn words(t: ObjectType) -> String {
    let base = slice_source(t).unwrap_or(t).name();
    let mut s = String::new();
    for (i, ch) in base.chars().enumerate() {
        if ch.is_uppercase() && i > 0 {
            s.push(' ');
        }
        s.extend(ch.to_lowercase());
    }
    if slice_source(t).is_some() {
        s.push_str(" slice");
    }
    s
}

fn liquid_word(l: Liquid) -> &'static str {
    match l {
        Liquid::Water => "water",
        Liquid::Coffee => "coffee",
        Liquid::Wine => "wine",
    }
}

/// (instruction, failure) of a property.
fn prop_text(p: Prop, t: ObjectType) -> (String, String) {
    let (n, w) = (title(t), words(t));
    let toast = t == ObjectType::BreadSliced;
    match p {
        Prop::Clean => (
            format!("Rinse the {n}"),
            format!("The {w} is dirty. Rinse with water."),
        ),
        Prop::FilledWith(Liquid::Coffee) => (
            format!("Fill the {n} with coffee"),
            format!(
                "The {w} is not filled with coffee. Put it in the coffee machine and turn it on."
            ),
        ),
        Prop::FilledWith(l) => (
            format!("Fill the {n} with {}", liquid_word(l)),
            format!("The {w} is not filled with {}.", liquid_word(l)),
        ),
        Prop::FilledWithLiquid => (
            format!("Fill the {n} with water"),
            format!("The {w} is empty. Fill it with water at the sink."),
        ),
        Prop::Cooked if toast => (
            format!("Toast the {n}"),
            format!("The {w} is not toasted. Toast it in the toaster."),
        ),
        Prop::Cooked => (
            format!("Cook the {n}"),
            format!("The {w} is not cooked. Cook it on the stove or in the microwave."),
        ),
        Prop::Boiled => (
            format!("Boil the {n}"),
            format!("The {w} is not boiled. Boil it in a pot of water on the stove."),
        ),
        Prop::Sliced => (
            format!("Slice the {n}"),
            format!("The {w} needs to be sliced. Use a knife."),
        ),
        Prop::Watered => (
            format!("Water the {n}"),
            format!("The {w} is not watered. Pour water on it."),
        ),
        Prop::ToggledOn => (
            format!("Turn on the {n}"),
            format!("The {w} is off. Turn it on."),
        ),
        Prop::Open => (
            format!("Open the {n}"),
            format!("The {w} is closed. Open it."),
        ),
    }
}

fn adjectives(props: &[Prop]) -> String {
    props
        .iter()
        .map(|p| match p {
            Prop::Clean => "clean ",
            Prop::Cooked => "cooked ",
            Prop::Boiled => "boiled ",
            Prop::ToggledOn => "switched-on ",
            Prop::Open => "open ",
            _ => "",
        })
        .collect()
}

/// (phrase with article, bare lower-case noun) of a relation's target.
fn target_text(def: &TaskDef, y: &Target) -> (String, String) {
    let comp = |n: &str| def.components.iter().find(|c| c.name == n);
    let class_words = |c: &Class| match c {
        Class::Type(t) => (t.name().to_string(), words(*t)),
        Class::Set(n, _) => (n.to_string(), n.to_lowercase()),
    };
    match y {
        Target::Instance(n) | Target::Any(n) => match comp(n) {
            Some(c) => {
                let (name, w) = class_words(&c.class);
                let art = if matches!(y, Target::Instance(_)) {
                    "the"
                } else {
                    "a"
                };
                (format!("{art} {}{name}", adjectives(&c.props)), w)
            }
            None => (format!("the {n}"), n.clone()),
        },
        Target::Class(c) => {
            let (name, w) = class_words(c);
            (format!("a {name}"), w)
        }
    }
}

fn slot_steps(world: &World, def: &TaskDef, slot: &eval::Slot) -> Vec<StepStatus> {
    let obj = slot.object.map(|id| world.obj(id));
    let kind = obj.map(|o| o.kind).or(slot.class.types().first().copied());
    let Some(t) = kind else {
        return Vec::new();
    };
    let mut steps = Vec::new();
    let step = |description: String, done: bool, failure: String| StepStatus {
        description,
        done,
        object_id: slot.object,
        object_type: Some(t),
        failure: (!done).then_some(failure),
    };
    // The object must exist: slice products are made by slicing.
    match (obj, slice_source(t)) {
        (None, Some(src)) => {
            let whole = world.live().find(|o| o.kind == src).map(|o| o.id);
            steps.push(StepStatus {
                description: format!("Slice the {}", src.name()),
                done: false,
                object_id: whole,
                object_type: Some(src),
                failure: Some(format!(
                    "The {} needs to be sliced. Use a knife.",
                    words(src)
                )),
            });
        }
        (None, None) => steps.push(step(
            format!("Find a {}", slot.class.name()),
            false,
            format!("There is no {} left to use.", words(t)),
        )),
        (Some(_), Some(src)) => steps.push(step(
            format!("Slice the {}", src.name()),
            true,
            String::new(),
        )),
        // A bare class condition still gets a (done) step.
        (Some(_), None) if slot.props.is_empty() && slot.relations.is_empty() => steps.push(step(
            format!("Find a {}", slot.class.name()),
            true,
            String::new(),
        )),
        (Some(_), None) => {}
    }
    for (p, met) in &slot.props {
        let (d, f) = prop_text(*p, t);
        steps.push(step(d, *met, f));
    }
    for (r, met) in &slot.relations {
        let (phrase, noun) = target_text(def, &r.y);
        let d = format!("Put {} {} {} {phrase}", article(t), title(t), r.prep.word());
        let f = format!("The {} is not {} the {noun}.", words(t), r.prep.word());
        steps.push(step(d, *met, f));
    }
    steps
}

fn article(t: ObjectType) -> &'static str {
    match words(t).chars().next() {
        Some('a' | 'e' | 'i' | 'o' | 'u') => "an",
        _ => "a",
    }
}

/// The definition at a sub-task path.
fn sub_def<'a>(def: &'a TaskDef, path: &[(usize, u32)]) -> &'a TaskDef {
    let mut d = def;
    for (i, _) in path {
        match d.subtasks.get(*i) {
            Some(s) => d = &s.def,
            None => break,
        }
    }
    d
}
