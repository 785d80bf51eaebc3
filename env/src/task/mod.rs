//! Tasks: the 12 TEACh families, their goal conditions judged exactly as
//! TEACh's checker judges them, split metrics and parameter sampling.
//!
//! A [`Task`] is a family with TEACh's parameters. Its [`Definition`] is in
//! TEACh's shape (parts with determiners, nested tasks, placements; see
//! [`definition`]) and is what [`check`] judges: [`Task::check`] gives the
//! full progress report (subgoals, steps, satisfied and total goal
//! conditions), [`Task::goal_conditions`] and [`Task::is_satisfied`] its
//! numbers. The rules are written out in the repository's docs/teach-rules.md.
//!
//! The planning view [`TaskDef`] (components with a [`Class`], required
//! [`Prop`]s and a [`Count`], relations onto a [`Target`], served
//! [`SubTask`]s) is derived from the definition ([`plan`]) for the expert's
//! solver and the dialog generator.
//!
//! Worked example, "N Slices Of X In Y" ["2", "Tomato", "on", "Plate"]: two
//! Sliced X (a tomato slice, 1 condition each, and a knife, 1) on the plate of
//! a Clean X (a plate: class and clean, 2; a sink: type and receptacle, 2);
//! the placement has 2 conditions. With a knife, a sink, one dirty plate and
//! three tomato slices, one of them on the plate: slices 2 + knife 1 + plate 1
//! (class only) + sink 2 + placement 0 (only a clean plate can hold them) = 6
//! of 9. From a start with the whole tomato and the dirty plate (4 of 9), the
//! goal-condition fraction of that end state is 1 - 3 / 5 = 0.4.

pub mod check;
mod definition;
mod export;
pub mod families;
mod metrics;
mod params;
mod plan;
mod sample;
#[cfg(test)]
mod tests;

use crate::catalog::ObjectType;
use crate::world::{Liquid, Object, World};

pub use check::{check, cond_holds, Report};
pub use definition::{
    Cond, Definition, Determiner, Flag, ObjectsPart, Part, PartKind, Placement, Tail,
};
pub use export::{object_id, teach_objects};
pub use families::FAMILIES;
pub use metrics::{InstanceResult, SplitMetrics};
pub use params::param_names;
pub use plan::plan_of;
pub use sample::{drawable_tasks, families_for, sample_task, sample_task_staged};
/// An object class: one type or a named class set.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Class {
    /// A single type (compared through `task_class`).
    Type(ObjectType),
    /// A named set of types (Tables, Drinkware, Dishware).
    Set(&'static str, &'static [ObjectType]),
}

impl Class {
    /// Whether objects of `t` belong to the class.
    pub fn matches(&self, t: ObjectType) -> bool {
        match self {
            Class::Type(c) => c.task_class() == t.task_class(),
            Class::Set(_, s) => s.iter().any(|c| c.task_class() == t.task_class()),
        }
    }
    /// The class name (TEACh spelling).
    pub fn name(&self) -> &'static str {
        match self {
            Class::Type(t) => t.name(),
            Class::Set(n, _) => n,
        }
    }
    /// The member types.
    pub fn types(&self) -> Vec<ObjectType> {
        match self {
            Class::Type(t) => vec![*t],
            Class::Set(_, s) => s.to_vec(),
        }
    }
}

/// A required object property.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Prop {
    /// Not dirty.
    Clean,
    /// Holds this liquid.
    FilledWith(Liquid),
    /// Holds any liquid.
    FilledWithLiquid,
    /// Cooked (a toasted bread slice is cooked).
    Cooked,
    /// Boiled.
    Boiled,
    /// Is a slice product (its type is some sliceable's `slices_into`).
    Sliced,
    /// A house plant that holds liquid.
    Watered,
    /// Switched on.
    ToggledOn,
    /// Open.
    Open,
}

impl Prop {
    /// Whether `o` has the property.
    pub fn holds(self, o: &Object) -> bool {
        let s = &o.state;
        match self {
            Prop::Clean => !s.dirty,
            Prop::FilledWith(l) => s.liquid == Some(l),
            Prop::FilledWithLiquid => s.liquid.is_some(),
            Prop::Cooked => s.cooked,
            Prop::Boiled => s.boiled,
            Prop::Sliced => ObjectType::ALL
                .iter()
                .any(|t| t.info().slices_into.is_some_and(|(p, _)| p == o.kind)),
            Prop::Watered => o.kind == ObjectType::HousePlant && s.liquid.is_some(),
            Prop::ToggledOn => s.on,
            Prop::Open => s.open,
        }
    }
}

/// How many objects a component needs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Count {
    /// One ("a").
    A,
    /// Exactly this many.
    N(u32),
    /// Every object of the class in the world.
    All,
}

/// On or in (both mean the direct parent receptacle; kept for descriptions).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Prep {
    /// "on".
    On,
    /// "in".
    In,
}

impl Prep {
    /// "on" or "in".
    pub fn word(self) -> &'static str {
        match self {
            Prep::On => "on",
            Prep::In => "in",
        }
    }
}

/// One named part of a task.
#[derive(Clone, Debug, PartialEq)]
pub struct Component {
    /// Its name, unique in its task definition.
    pub name: String,
    /// The object class.
    pub class: Class,
    /// Required properties.
    pub props: Vec<Prop>,
    /// How many objects.
    pub count: Count,
}

/// What a relation's objects must rest on.
#[derive(Clone, Debug, PartialEq)]
pub enum Target {
    /// The one chosen instance of this component (which must have `Count::A`).
    Instance(String),
    /// Any object that fully satisfies this component.
    Any(String),
    /// Any object of the class.
    Class(Class),
}

/// Every object of component `x` rests directly on or in `y`.
#[derive(Clone, Debug, PartialEq)]
pub struct Relation {
    /// The component whose objects are placed.
    pub x: String,
    /// On or in.
    pub prep: Prep,
    /// Where they must be.
    pub y: Target,
}

/// A nested task, by family name and parameters.
#[derive(Clone, Debug, PartialEq)]
pub struct SubTask {
    /// The family name.
    pub family: String,
    /// Its parameters.
    pub params: Vec<String>,
    /// How many independent copies (each takes its own objects).
    pub copies: u32,
    /// A class the root object of every copy must rest on.
    pub serve: Option<(Prep, Class)>,
    /// The resolved definition.
    pub def: TaskDef,
}

/// A task definition: components, relations and sub-tasks.
#[derive(Clone, Debug, PartialEq)]
pub struct TaskDef {
    /// The family name.
    pub name: String,
    /// Components, evaluated in order.
    pub components: Vec<Component>,
    /// Relations between them.
    pub relations: Vec<Relation>,
    /// Nested tasks, evaluated after the components.
    pub subtasks: Vec<SubTask>,
    /// The component that is "the result" (the mug of a coffee), for serving.
    pub root: Option<String>,
}

/// Why a task could not be built.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum TaskError {
    /// The family name is not one of the 12.
    #[error("unknown family {0:?}: expected one of {1}")]
    UnknownFamily(String, String),
    /// Wrong number of parameters.
    #[error("{family:?} takes {n} parameters [{expected}], got {got}")]
    ParamCount {
        /// The family.
        family: String,
        /// How many it takes.
        n: usize,
        /// Their names.
        expected: String,
        /// How many were given.
        got: usize,
    },
    /// A bad parameter value.
    #[error("{family:?} parameter {index} ({what}): {value:?} {why}")]
    BadParam {
        /// The family.
        family: String,
        /// 0-based parameter position.
        index: usize,
        /// The parameter's name.
        what: String,
        /// The value given.
        value: String,
        /// What was wrong.
        why: String,
    },
    /// A definition that breaks the language's rules (a relation naming a missing component).
    #[error("invalid task definition {0:?}: {1}")]
    Invalid(String, String),
}

/// A task instance: a family with parameters and its definition.
#[derive(Clone, Debug, PartialEq)]
pub struct Task {
    family: &'static str,
    params: Vec<String>,
    definition: Definition,
    def: TaskDef,
    description: String,
}

impl Task {
    /// Builds a task of a TEACh family from TEACh's parameter strings.
    pub fn new(family: &str, params: &[String]) -> Result<Task, TaskError> {
        let (family, definition, description) = families::build(family, params)?;
        let def = plan::plan_of(&definition);
        Ok(Task {
            family,
            params: params.to_vec(),
            definition,
            def,
            description,
        })
    }
    /// The family name.
    pub fn family(&self) -> &'static str {
        self.family
    }
    /// The parameters, as given.
    pub fn params(&self) -> &[String] {
        &self.params
    }
    /// The definition the checker judges.
    pub fn definition(&self) -> &Definition {
        &self.definition
    }
    /// The planning view (derived from the definition).
    pub fn def(&self) -> &TaskDef {
        &self.def
    }
    /// A short English statement of the goal.
    pub fn description(&self) -> &str {
        &self.description
    }
    /// The full check of the task in `world`: subgoals, steps and counts.
    pub fn check(&self, world: &World) -> Report {
        check::check(&self.definition, world, 1)
    }
    /// (satisfied, total) goal conditions in `world`, as TEACh counts them:
    /// satisfied may exceed total (metrics cap it).
    pub fn goal_conditions(&self, world: &World) -> (u32, u32) {
        let r = self.check(world);
        (r.satisfied, r.total)
    }
    /// Whether the task is done: every subgoal of [`Task::check`] is met.
    pub fn is_satisfied(&self, world: &World) -> bool {
        check::is_met(&self.definition, world, 1)
    }
}
