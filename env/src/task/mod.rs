//! Tasks: a small task-definition language, the 12 TEACh families written in
//! it, goal-condition counting (TEACH_FACTS section 5), split metrics and
//! parameter sampling.
//!
//! # The language
//!
//! A [`TaskDef`] has named [`Component`]s, [`Relation`]s between them and
//! nested [`SubTask`]s. A component asks for `count` objects of a [`Class`]
//! (one type or a class set, matched through [`ObjectType::task_class`], so a
//! SinkBasin is a Sink) with required [`Prop`]s. A relation says that the
//! objects of component `x` rest directly (their `parent`) on or in a
//! [`Target`]: the single chosen instance of another component
//! ([`Target::Instance`], "all on one plate"), any object that satisfies
//! another component ([`Target::Any`]) or any object of a class
//! ([`Target::Class`], "served on a dining table"). A sub-task names a family
//! with its parameters, a number of copies and optionally a class its root
//! object must rest on (Breakfast = n Coffees + n Plates Of Toast + ... all on
//! a serving receptacle). Families are constructors in [`families`].
//!
//! # Counting goal conditions (exactly the rule of `eval`)
//!
//! Each object in a component slot has `k = 1 + props.len()` conditions: its
//! class (the object-type condition counts) and each required property. Each
//! relation adds one condition per object of its `x` component (a sub-task's
//! serving relation one per copy). A component with `Count::N(n)` contributes
//! `k * n` conditions, `Count::A` is `N(1)`, and `Count::All` contributes `k`
//! per live object of the class in the world (all of them are its slot
//! objects). Slots are filled greedily: candidates are live, not yet used
//! objects of the class; each is scored by its satisfied conditions (class +
//! properties + the relation conditions it carries); the `n` best are taken,
//! ties to the lower object id, and each object fills at most one slot of the
//! whole task. So satisfied = `k` per fully satisfied object (at most `n`)
//! plus the satisfied conditions of the best partial candidates, and an empty
//! slot adds 0. For a component that is the `Target::Instance` of relations,
//! every candidate instance is tried with the best tails it would get, and the
//! instance with the highest total wins (ties: lower id). Instances and copies
//! are evaluated in definition order, so copy 1 takes its objects before copy
//! 2. A task is satisfied when satisfied == total.
//!
//! Worked example, "N Slices Of X In Y" ["2", "Tomato", "on", "Plate"]:
//! components `slices` (TomatoSliced, no props, n = 2, k = 1) and `container`
//! (Plate, Clean, n = 1, k = 2), relation slices on Instance(container).
//! Total = 1*2 + 2*1 + 2 (relation) = 6. A world with one dirty plate and
//! three tomato slices, one of them on the plate: the plate scores 1 (class)
//! plus 0 (dirty) plus the best two slices, (1 + 1 on it) + (1 + 0), = 4, so
//! satisfied = 4 of 6. Cleaning the plate makes it 5; a second slice on it, 6.

pub mod eval;
pub mod families;
pub mod metrics;
pub mod params;
pub mod sample;
#[cfg(test)]
mod tests;

use crate::catalog::ObjectType;
use crate::world::{Liquid, Object, World};

pub use metrics::{InstanceResult, SplitMetrics};
pub use sample::{families_for, sample_task, sample_task_staged};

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
    def: TaskDef,
    description: String,
}

impl Task {
    /// Builds a task of a TEACh family from TEACh's parameter strings.
    pub fn new(family: &str, params: &[String]) -> Result<Task, TaskError> {
        let (family, def, description) = families::build(family, params)?;
        eval::validate(&def)?;
        Ok(Task {
            family,
            params: params.to_vec(),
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
    /// The definition.
    pub fn def(&self) -> &TaskDef {
        &self.def
    }
    /// A short English statement of the goal.
    pub fn description(&self) -> &str {
        &self.description
    }
    /// (satisfied, total) goal conditions in `world`.
    pub fn goal_conditions(&self, world: &World) -> (u32, u32) {
        eval::goal_conditions(&self.def, world)
    }
    /// Whether every goal condition holds.
    pub fn is_satisfied(&self, world: &World) -> bool {
        let (s, t) = self.goal_conditions(world);
        s == t
    }
}
