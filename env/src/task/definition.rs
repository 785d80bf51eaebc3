//! Task definitions in TEACh's shape: named parts (objects with conditions, or
//! nested tasks), each with a determiner, and placements between them.
//!
//! A [`Definition`] is what the goal-condition checker ([`super::check`])
//! reads; the families in [`super::families`] build one per task, nesting the
//! same small tasks TEACh nests (Toast, Clean X, Sliced X, Cooked Slice Of X,
//! Coffee inside Plate Of Toast, Sandwich, Breakfast, ...). The planning view
//! the expert and the dialog read ([`super::TaskDef`]) is derived from it
//! ([`super::plan`]), so the two never disagree about what a task asks.
//!
//! Vocabulary:
//! - an [`ObjectsPart`] asks for objects that match a primary condition (an
//!   object type, or membership of a class) and a list of [`Cond`]itions;
//!   each object in it carries `1 + conds.len()` goal conditions. A
//!   *shareable* part (the sink of Clean X, the knife of Sliced X, the serving
//!   spot of Breakfast) needs one object however many copies ask for it.
//! - a [`Determiner`] says how many: one, N, or every object of the class.
//!   A nested task with determiner N is checked as N copies of itself.
//! - a [`Placement`] says that the objects of its head parts rest (anywhere in
//!   their chain of parent receptacles) on an object of its tail part: on any
//!   such object ([`Tail::Any`]) or all on one of them ([`Tail::One`]).
//! - a definition's *anchor* is the part whose satisfied objects stand for the
//!   whole task when another definition places it (the plate of a Plate Of
//!   Toast, the mug of a Coffee).

use super::{Class, Prep};
use crate::catalog::ObjectType;
use serde::{Deserialize, Serialize};

/// How many objects (or copies of a nested task) a part asks for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Determiner {
    /// One ("a").
    A,
    /// Exactly this many (at least 1; parts with 0 are left out of a definition).
    N(u32),
    /// Every object of the class in the world.
    All,
}

/// A boolean object attribute, named as TEACh's object metadata names it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
pub enum Flag {
    /// `receptacle`: things can be placed on or in it.
    Receptacle,
    /// `isDirty`.
    #[serde(rename = "isDirty")]
    Dirty,
    /// `isCooked` / `simbotIsCooked` (one flag here: toasting counts as cooking).
    #[serde(rename = "isCooked")]
    Cooked,
    /// `simbotIsBoiled`: became cooked while its container held water.
    #[serde(rename = "simbotIsBoiled")]
    Boiled,
    /// `isFilledWithLiquid`.
    #[serde(rename = "isFilledWithLiquid")]
    FilledWithLiquid,
    /// `simbotIsFilledWithCoffee`.
    #[serde(rename = "simbotIsFilledWithCoffee")]
    FilledWithCoffee,
    /// `isToggled`: switched on.
    #[serde(rename = "isToggled")]
    Toggled,
    /// `isOpen`.
    #[serde(rename = "isOpen")]
    Open,
    /// `isPickedUp`: in the agent's hand.
    #[serde(rename = "isPickedUp")]
    PickedUp,
    /// `isBroken`.
    #[serde(rename = "isBroken")]
    Broken,
    /// `isUsedUp`.
    #[serde(rename = "isUsedUp")]
    UsedUp,
}

impl Flag {
    /// TEACh's name of the attribute.
    pub fn name(self) -> &'static str {
        match self {
            Flag::Receptacle => "receptacle",
            Flag::Dirty => "isDirty",
            Flag::Cooked => "isCooked",
            Flag::Boiled => "simbotIsBoiled",
            Flag::FilledWithLiquid => "isFilledWithLiquid",
            Flag::FilledWithCoffee => "simbotIsFilledWithCoffee",
            Flag::Toggled => "isToggled",
            Flag::Open => "isOpen",
            Flag::PickedUp => "isPickedUp",
            Flag::Broken => "isBroken",
            Flag::UsedUp => "isUsedUp",
        }
    }
}

/// One condition on an object, besides its primary (type or class) condition.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Cond {
    /// The attribute has this value.
    Is(Flag, bool),
    /// The receptacle the agent last placed it on or in is of this type (or
    /// belongs to this class); `None`: it was picked up and not placed since.
    LastPlacedOn(Option<ObjectType>),
}

/// A part that asks for objects.
#[derive(Clone, Debug, PartialEq)]
pub struct ObjectsPart {
    /// The primary condition's class.
    pub class: Class,
    /// Whether the primary condition compares the object type (SinkBasin
    /// counting as Sink, BathtubBasin as Bathtub) rather than class membership
    /// (where a slice belongs to the classes of what it was cut from).
    pub by_type: bool,
    /// The other conditions.
    pub conds: Vec<Cond>,
    /// One object serves every copy that asks for this part.
    pub shareable: bool,
    /// Whether progress reports name an unmet primary condition (a slice that
    /// does not exist yet: "slice the tomato").
    pub describe_primary: bool,
    /// Whether progress reports name unmet conditions of `conds`.
    pub describe_conds: bool,
}

/// What a part is.
#[derive(Clone, Debug, PartialEq)]
pub enum PartKind {
    /// Objects with conditions.
    Objects(ObjectsPart),
    /// A nested task.
    Task(Box<Definition>),
}

/// One named part of a definition.
#[derive(Clone, Debug, PartialEq)]
pub struct Part {
    /// Its name, unique in its definition.
    pub name: String,
    /// How many.
    pub det: Determiner,
    /// What it is.
    pub kind: PartKind,
}

/// How the tail of a placement is chosen.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Tail {
    /// Each head object rests on any object of the tail part.
    Any,
    /// All head objects rest on one and the same object of the tail part.
    One,
}

/// The objects of the head parts rest on or in objects of the tail part.
#[derive(Clone, Debug, PartialEq)]
pub struct Placement {
    /// Head parts with how many of their objects must be placed.
    pub heads: Vec<(String, Determiner)>,
    /// The tail part.
    pub tail: String,
    /// Any tail object, or one for all.
    pub mode: Tail,
    /// "on" or "in" (both mean the chain of parent receptacles; kept for text).
    pub prep: Prep,
}

/// A task definition in TEACh's shape.
#[derive(Clone, Debug, PartialEq)]
pub struct Definition {
    /// The family (or nested task) name, e.g. "Plate Of Toast", "Clean X".
    pub name: String,
    /// Its parameters.
    pub params: Vec<String>,
    /// The part whose satisfied objects stand for the task in a placement.
    pub anchor: Option<String>,
    /// The parts, checked in order.
    pub parts: Vec<Part>,
    /// The placements, checked after the parts.
    pub placements: Vec<Placement>,
}

impl Definition {
    /// The part named `name`.
    pub fn part(&self, name: &str) -> Option<&Part> {
        self.parts.iter().find(|p| p.name == name)
    }

    /// The objects part a placement of this definition stands for: the anchor,
    /// followed down through nested anchors.
    pub fn anchor_objects(&self) -> Option<&ObjectsPart> {
        match &self.part(self.anchor.as_deref()?)?.kind {
            PartKind::Objects(o) => Some(o),
            PartKind::Task(d) => d.anchor_objects(),
        }
    }

    /// Checks the language's rules: names are unique, placements and the
    /// anchor name existing parts, tails of a placement are not its heads,
    /// and nested definitions are valid.
    pub fn validate(&self) -> Result<(), String> {
        for (i, p) in self.parts.iter().enumerate() {
            if self.parts[..i].iter().any(|q| q.name == p.name) {
                return Err(format!("two parts are named {:?}", p.name));
            }
            if p.det == Determiner::N(0) {
                return Err(format!("part {:?} asks for 0 objects", p.name));
            }
            if let PartKind::Task(d) = &p.kind {
                if p.det == Determiner::All {
                    return Err(format!("nested task {:?} cannot be \"all\"", p.name));
                }
                d.validate()?;
            }
        }
        if let Some(a) = &self.anchor {
            if self.part(a).is_none() {
                return Err(format!("anchor names no part {a:?}"));
            }
        }
        for pl in &self.placements {
            let Some(tail) = self.part(&pl.tail) else {
                return Err(format!("placement names no part {:?}", pl.tail));
            };
            let anchorless = |p: &Part| matches!(&p.kind, PartKind::Task(d) if d.anchor.is_none());
            if anchorless(tail) {
                return Err(format!("tail {:?} has no anchor", pl.tail));
            }
            for (h, _) in &pl.heads {
                match self.part(h) {
                    None => return Err(format!("placement names no part {h:?}")),
                    Some(_) if *h == pl.tail => {
                        return Err(format!("part {h:?} is placed on itself"))
                    }
                    Some(p) if anchorless(p) => {
                        return Err(format!("nested task {h:?} is placed but has no anchor"))
                    }
                    Some(_) => {}
                }
            }
        }
        Ok(())
    }
}
