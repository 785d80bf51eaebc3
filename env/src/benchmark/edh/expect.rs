//! What an EDH segment is judged by: per (object type, property, value) the
//! number of objects that must show it ([`Expectation`]), checked as parts of
//! a [`Definition`] by the task checker, and written in TEACh's forms.

use crate::catalog::ObjectType;
use crate::task::check::{self, Report};
use crate::task::Class;
use crate::task::{Cond, Definition, Determiner, Flag, ObjectsPart, Part, PartKind};
use crate::world::World;
use serde::{Deserialize, Serialize};
use serde_json::{json, Map, Value};

/// What changed about an object in a reference segment (records name each
/// property as TEACh's state changes do: `objectType`, `isDirty`, ...).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Change {
    /// `objectType`: the object is new, cut from another (a slice).
    Cut,
    /// `isDirty`.
    Dirty(bool),
    /// `isCooked`.
    Cooked(bool),
    /// `simbotIsBoiled`.
    Boiled(bool),
    /// `isFilledWithLiquid`.
    FilledWithLiquid(bool),
    /// `simbotIsFilledWithCoffee`.
    FilledWithCoffee(bool),
    /// `isToggled`.
    Toggled(bool),
    /// `isOpen`.
    Open(bool),
    /// `isPickedUp`.
    PickedUp(bool),
    /// `isBroken`.
    Broken(bool),
    /// `isUsedUp`.
    UsedUp(bool),
    /// `simbotLastParentReceptacle`: the type of the receptacle the agent last
    /// placed it on or in (`None`: picked up since).
    LastPlacedOn(Option<ObjectType>),
}

/// The flags whose changes are recorded, in a fixed order.
pub(super) const FLAGS: [Flag; 10] = [
    Flag::Dirty,
    Flag::Cooked,
    Flag::Boiled,
    Flag::FilledWithLiquid,
    Flag::FilledWithCoffee,
    Flag::Toggled,
    Flag::Open,
    Flag::PickedUp,
    Flag::Broken,
    Flag::UsedUp,
];

impl Change {
    /// TEACh's name of the property.
    pub fn property(self) -> &'static str {
        match self {
            Change::Cut => "objectType",
            Change::LastPlacedOn(_) => "simbotLastParentReceptacle",
            c => c.flag().map_or("?", Flag::name),
        }
    }

    /// The new value of a boolean change.
    pub fn bool_value(self) -> Option<bool> {
        match self {
            Change::Dirty(v)
            | Change::Cooked(v)
            | Change::Boiled(v)
            | Change::FilledWithLiquid(v)
            | Change::FilledWithCoffee(v)
            | Change::Toggled(v)
            | Change::Open(v)
            | Change::PickedUp(v)
            | Change::Broken(v)
            | Change::UsedUp(v) => Some(v),
            Change::Cut | Change::LastPlacedOn(_) => None,
        }
    }

    /// The flag of a boolean change.
    fn flag(self) -> Option<Flag> {
        Some(match self {
            Change::Dirty(_) => Flag::Dirty,
            Change::Cooked(_) => Flag::Cooked,
            Change::Boiled(_) => Flag::Boiled,
            Change::FilledWithLiquid(_) => Flag::FilledWithLiquid,
            Change::FilledWithCoffee(_) => Flag::FilledWithCoffee,
            Change::Toggled(_) => Flag::Toggled,
            Change::Open(_) => Flag::Open,
            Change::PickedUp(_) => Flag::PickedUp,
            Change::Broken(_) => Flag::Broken,
            Change::UsedUp(_) => Flag::UsedUp,
            Change::Cut | Change::LastPlacedOn(_) => return None,
        })
    }

    pub(super) fn of_flag(f: Flag, v: bool) -> Change {
        match f {
            Flag::Dirty => Change::Dirty(v),
            Flag::Cooked => Change::Cooked(v),
            Flag::Boiled => Change::Boiled(v),
            Flag::FilledWithLiquid => Change::FilledWithLiquid(v),
            Flag::FilledWithCoffee => Change::FilledWithCoffee(v),
            Flag::Toggled => Change::Toggled(v),
            Flag::Open => Change::Open(v),
            Flag::PickedUp => Change::PickedUp(v),
            Flag::Broken => Change::Broken(v),
            Flag::UsedUp => Change::UsedUp(v),
            Flag::Receptacle => Change::Cut, // never recorded: not in FLAGS
        }
    }

    /// The condition an object must meet besides its type (`None`: the type alone).
    pub fn cond(self) -> Option<Cond> {
        let is = |f, v| Some(Cond::Is(f, v));
        match self {
            Change::Cut => None,
            Change::Dirty(v) => is(Flag::Dirty, v),
            Change::Cooked(v) => is(Flag::Cooked, v),
            Change::Boiled(v) => is(Flag::Boiled, v),
            Change::FilledWithLiquid(v) => is(Flag::FilledWithLiquid, v),
            Change::FilledWithCoffee(v) => is(Flag::FilledWithCoffee, v),
            Change::Toggled(v) => is(Flag::Toggled, v),
            Change::Open(v) => is(Flag::Open, v),
            Change::PickedUp(v) => is(Flag::PickedUp, v),
            Change::Broken(v) => is(Flag::Broken, v),
            Change::UsedUp(v) => is(Flag::UsedUp, v),
            Change::LastPlacedOn(t) => Some(Cond::LastPlacedOn(t)),
        }
    }
}

/// "At least `count` live objects of `object_type` show `change` at the end."
///
/// Records hold it as `{"object_type", "property", "value", "count"}`, with
/// TEACh's property names; the value of `objectType` is the slice type, of
/// `simbotLastParentReceptacle` a receptacle type or null.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(try_from = "ExpectationRecord", into = "ExpectationRecord")]
pub struct Expectation {
    /// The object type (SinkBasin reads as Sink).
    pub object_type: ObjectType,
    /// The property and its value.
    pub change: Change,
    /// How many objects of the type changed that way in the reference.
    pub count: u32,
}

/// The record form of an [`Expectation`].
#[derive(Serialize, Deserialize)]
struct ExpectationRecord {
    object_type: ObjectType,
    property: String,
    value: serde_json::Value,
    count: u32,
}

impl From<Expectation> for ExpectationRecord {
    fn from(e: Expectation) -> Self {
        use serde_json::Value;
        let value = match e.change {
            Change::Cut => Value::from(e.object_type.name()),
            Change::LastPlacedOn(t) => t.map_or(Value::Null, |t| Value::from(t.name())),
            c => c.bool_value().map_or(Value::Null, Value::from),
        };
        ExpectationRecord {
            object_type: e.object_type,
            property: e.change.property().to_string(),
            value,
            count: e.count,
        }
    }
}

impl TryFrom<ExpectationRecord> for Expectation {
    type Error = String;
    fn try_from(r: ExpectationRecord) -> Result<Self, String> {
        let change = match r.property.as_str() {
            "objectType" => Change::Cut,
            "simbotLastParentReceptacle" => Change::LastPlacedOn(match &r.value {
                serde_json::Value::Null => None,
                serde_json::Value::String(s) => Some(
                    ObjectType::from_name(s).ok_or_else(|| format!("unknown object type {s:?}"))?,
                ),
                v => {
                    return Err(format!(
                        "simbotLastParentReceptacle: expected a type, got {v}"
                    ))
                }
            }),
            p => {
                let f = FLAGS
                    .iter()
                    .copied()
                    .find(|f| f.name() == p)
                    .ok_or_else(|| format!("unknown property {p:?}"))?;
                let v = r
                    .value
                    .as_bool()
                    .ok_or_else(|| format!("{p}: expected true or false, got {}", r.value))?;
                Change::of_flag(f, v)
            }
        };
        Ok(Expectation {
            object_type: r.object_type,
            change,
            count: r.count,
        })
    }
}

/// The checker's definition of a segment's expectations: one part per
/// expectation, asking `count` objects of its type with its property.
pub fn definition(expected: &[Expectation]) -> Definition {
    let parts = expected
        .iter()
        .map(|e| Part {
            name: format!("{} {:?}", e.object_type.name(), e.change),
            det: if e.count == 1 {
                Determiner::A
            } else {
                Determiner::N(e.count)
            },
            kind: PartKind::Objects(ObjectsPart {
                class: Class::Type(e.object_type),
                by_type: true,
                conds: e.change.cond().into_iter().collect(),
                shareable: false,
                describe_primary: e.change == Change::Cut,
                describe_conds: true,
            }),
        })
        .collect();
    Definition {
        name: "EDH".into(),
        params: vec![],
        anchor: None,
        parts,
        placements: vec![],
    }
}

/// The checker's report on `expected` in `w`.
pub fn report(w: &World, expected: &[Expectation]) -> Report {
    check::check(&definition(expected), w, 1)
}

/// EDH goal conditions (satisfied, total) in `w`.
pub fn conditions(w: &World, expected: &[Expectation]) -> (u32, u32) {
    let r = report(w, expected);
    (r.satisfied, r.total)
}

/// Whether every expectation is met in `w` (an instance with none is trivially met).
pub fn judge(w: &World, expected: &[Expectation]) -> bool {
    report(w, expected).success
}

/// EDH expectations as TEACh's `state_changes` (`{"objects": {id: {property:
/// value}}}`), one made-up object per counted change, so that TEACh builds
/// the same check from them.
pub fn teach_state_changes(expected: &[Expectation]) -> Value {
    let mut objects = Map::new();
    let mut k = 0;
    for e in expected {
        for _ in 0..e.count {
            k += 1;
            let t = e.object_type;
            let id = match (t, t.slice_source()) {
                (ObjectType::SinkBasin, _) => format!("Sink|x{k}|0|0|SinkBasin"),
                (ObjectType::BathtubBasin, _) => format!("Bathtub|x{k}|0|0|BathtubBasin"),
                (t, Some(src)) => format!("{}|x{k}|0|0|{}_1", src.name(), t.name()),
                (t, None) => format!("{}|x{k}|0|0", t.name()),
            };
            let (prop, value) = match e.change {
                Change::Cut => ("objectType".to_string(), json!(t.name())),
                Change::LastPlacedOn(r) => (
                    "simbotLastParentReceptacle".to_string(),
                    r.map_or(Value::Null, |r| json!(format!("{}|r|0|0", r.name()))),
                ),
                c => (
                    c.property().to_string(),
                    c.bool_value().map_or(Value::Null, Value::from),
                ),
            };
            let mut m = Map::new();
            m.insert(prop, value);
            objects.insert(id, Value::Object(m));
        }
    }
    json!({ "objects": objects, "agents": {} })
}
