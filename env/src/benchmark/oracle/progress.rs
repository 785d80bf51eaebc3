//! ProgressCheck: the task's subgoals and steps with their status and a
//! human-readable failure description per unmet condition.
//!
//! Invariants: built only from the checker's report ([`Task::check`]), so
//! `success` agrees with [`Task::is_satisfied`], the subgoals are the
//! checker's and a step is done exactly when the checker reports it done;
//! the output depends only on the world.

use crate::catalog::ObjectType;
use crate::sim::Sim;
use crate::task::check::{Need, Step, Subgoal, SubgoalKind};
use crate::task::{Class, Definition, Task};
use crate::task::{Cond, Determiner, Flag};
use crate::world::{ObjectId, World};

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
    /// A placement's receptacle: the one it counts towards (`None` for other steps).
    pub into_id: Option<ObjectId>,
    /// Why it is not done, naming the unmet condition; `None` when done.
    pub failure: Option<String>,
}

/// ProgressCheck on a running episode.
pub fn progress_check(sim: &Sim, task: &Task) -> Progress {
    progress_of(sim.world(), task)
}

/// ProgressCheck of `task` in `world`: the checker's report in words.
pub fn progress_of(world: &World, task: &Task) -> Progress {
    let r = task.check(world);
    let def = task.definition();
    Progress {
        description: task.description().to_string(),
        success: r.success,
        subgoals: r
            .subgoals
            .iter()
            .map(|g| SubgoalStatus {
                description: subgoal_text(def, g),
                done: g.success,
                steps: g.steps.iter().map(|st| step_status(world, st)).collect(),
            })
            .collect(),
    }
}

fn subgoal_text(def: &Definition, g: &Subgoal) -> String {
    let times = match def.part(&g.part).map(|p| p.det) {
        Some(Determiner::N(n)) => format!("{n} x "),
        _ => String::new(),
    };
    match &g.kind {
        SubgoalKind::Objects(c) => format!("{}: {times}{} ({})", def.name, g.part, c.name()),
        SubgoalKind::Task(name, params) if params.is_empty() => {
            format!("{}: {times}{} ({name})", def.name, g.part)
        }
        SubgoalKind::Task(name, params) => {
            format!(
                "{}: {times}{} ({name} [{}])",
                def.name,
                g.part,
                params.join(", ")
            )
        }
        SubgoalKind::Placement(prep, c) => {
            format!("{}: everything {} the {}", def.name, prep.word(), c.name())
        }
    }
}

fn step_status(world: &World, st: &Step) -> StepStatus {
    let t = world.obj(st.object).kind;
    let (description, failure) = match &st.need {
        Need::Exists(c) => {
            let src = match c {
                Class::Type(p) => p.slice_source().unwrap_or(t),
                Class::Set(..) => t,
            };
            (
                format!("Slice the {}", src.name()),
                format!("The {} needs to be sliced. Use a knife.", words(src)),
            )
        }
        Need::Cond(c) => cond_text(*c, t),
        Need::Placed(prep, c) => {
            let (name, noun) = class_words(c);
            (
                format!("Put {} {} {} the {name}", article(t), title(t), prep.word()),
                format!("The {} is not {} the {noun}.", words(t), prep.word()),
            )
        }
    };
    StepStatus {
        description,
        done: st.done,
        object_id: Some(st.object),
        object_type: Some(t),
        into_id: st.into,
        failure: (!st.done).then_some(failure),
    }
}

/// Display name with a capital ("Tomato slice", "CoffeeMachine").
fn title(t: ObjectType) -> String {
    match t.slice_source() {
        Some(s) => format!("{} slice", s.name()),
        None => t.name().to_string(),
    }
}

/// Lower-case words ("tomato slice", "coffee machine").
fn words(t: ObjectType) -> String {
    let base = t.slice_source().unwrap_or(t).name();
    let mut s = String::new();
    for (i, ch) in base.chars().enumerate() {
        if ch.is_uppercase() && i > 0 {
            s.push(' ');
        }
        s.extend(ch.to_lowercase());
    }
    if t.slice_source().is_some() {
        s.push_str(" slice");
    }
    s
}

/// (instruction, failure) of a condition on an object of type `t`.
fn cond_text(c: Cond, t: ObjectType) -> (String, String) {
    let (n, w) = (title(t), words(t));
    let toast = t == ObjectType::BreadSliced;
    match c {
        Cond::Is(Flag::Dirty, false) => (
            format!("Rinse the {n}"),
            format!("The {w} is dirty. Rinse with water."),
        ),
        Cond::Is(Flag::FilledWithCoffee, true) => (
            format!("Fill the {n} with coffee"),
            format!(
                "The {w} is not filled with coffee. Put it in the coffee machine and turn it on."
            ),
        ),
        Cond::Is(Flag::FilledWithLiquid, true) if t == ObjectType::HousePlant => (
            format!("Water the {n}"),
            format!("The {w} needs water. Bring water in a container from the sink and pour it."),
        ),
        Cond::Is(Flag::FilledWithLiquid, true) => (
            format!("Fill the {n} with water"),
            format!("The {w} is empty. Fill it with water at the sink."),
        ),
        Cond::Is(Flag::Cooked, true) if toast => (
            format!("Toast the {n}"),
            format!("The {w} is not toasted. Toast it in the toaster."),
        ),
        Cond::Is(Flag::Cooked, true) => (
            format!("Cook the {n}"),
            format!("The {w} is not cooked. Cook it on the stove or in the microwave."),
        ),
        Cond::Is(Flag::Boiled, true) => (
            format!("Boil the {n}"),
            format!("The {w} is not boiled. Cook it in a pot of water on the stove."),
        ),
        Cond::Is(f, v) => (
            format!("Make the {n} {}{}", if v { "" } else { "not " }, f.name()),
            format!("The {w} needs {} to be {v}.", f.name()),
        ),
        Cond::LastPlacedOn(Some(r)) => (
            format!("Put the {n} on the {}", r.name()),
            format!("The {w} is not on the {}.", words(r)),
        ),
        Cond::LastPlacedOn(None) => (
            format!("Pick up the {n}"),
            format!("The {w} needs to be picked up."),
        ),
    }
}

/// (class name, lower-case noun) of a class.
fn class_words(c: &Class) -> (String, String) {
    match c {
        Class::Type(t) => (t.name().to_string(), words(*t)),
        Class::Set(n, _) => (n.to_string(), n.to_lowercase()),
    }
}

fn article(t: ObjectType) -> &'static str {
    match words(t).chars().next() {
        Some('a' | 'e' | 'i' | 'o' | 'u') => "an",
        _ => "a",
    }
}
