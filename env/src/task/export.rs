//! A world's objects in TEACh's object-metadata form (AI2-THOR's metadata plus
//! TEACh's `simbot*` properties), so that TEACh's own tools can be run on
//! Hearth's states (EDH expectations: `benchmark::edh::teach_state_changes`).
//!
//! Object ids follow AI2-THOR's shape, which TEACh reads types from:
//! `Type|<id>|0|0` for an object, `Sink|<id>|0|0|SinkBasin` for a basin and
//! `Tomato|<source id>|0|0|TomatoSliced_<id>` for a slice. Properties TEACh
//! adds only once they become true (`simbotIsCooked`, `simbotIsBoiled`,
//! `simbotIsFilledWithCoffee`) are present only then; `simbotLastParentReceptacle`
//! is present once the agent has moved the object (null while it is held).
//! `simbotObjectClass` lists the object's type, the basin's twin type, and
//! the task classes it belongs to (a slice: those of what it was cut from).

use super::check;
use super::definition::Flag;
use crate::catalog::{classes, Affordances, ObjectType};
use crate::world::{Object, ObjectId, World};
use serde_json::{json, Map, Value};

/// The AI2-THOR-style id of object `id`.
pub fn object_id(world: &World, id: ObjectId) -> String {
    let o = world.obj(id);
    match (o.kind, o.source) {
        (ObjectType::SinkBasin, _) => format!("Sink|{}|0|0|SinkBasin", id.0),
        (ObjectType::BathtubBasin, _) => format!("Bathtub|{}|0|0|BathtubBasin", id.0),
        (t, Some(src)) => format!(
            "{}|{}|0|0|{}_{}",
            world.obj(src).kind.name(),
            src.0,
            t.name(),
            id.0
        ),
        (t, None) => format!("{}|{}|0|0", t.name(), id.0),
    }
}

/// The task classes of an object, as TEACh lists them.
fn object_classes(o: &Object) -> Vec<&'static str> {
    let k = o.kind.slice_source().unwrap_or(o.kind);
    let mut out = vec![k.name()];
    match k {
        ObjectType::Sink => out.push("SinkBasin"),
        ObjectType::SinkBasin => out.push("Sink"),
        ObjectType::Bathtub => out.push("BathtubBasin"),
        ObjectType::BathtubBasin => out.push("Bathtub"),
        _ => {}
    }
    for (name, set) in [
        ("Tables", classes::TABLES),
        ("Drinkware", classes::DRINKWARE),
        ("Dishware", classes::DISHWARE),
    ] {
        if set.contains(&k) {
            out.push(name);
        }
    }
    out
}

/// Every live object of `world`, in id order, as TEACh's checker reads it.
pub fn teach_objects(world: &World) -> Vec<Value> {
    world
        .live()
        .map(|o| {
            let f = |flag| check::flag(world, o, flag);
            let parents: Vec<String> = world.ancestors(o.id).map(|p| object_id(world, p)).collect();
            let mut m = Map::new();
            m.insert("objectId".into(), json!(object_id(world, o.id)));
            m.insert("objectType".into(), json!(o.kind.name()));
            m.insert(
                "parentReceptacles".into(),
                if parents.is_empty() {
                    Value::Null
                } else {
                    json!(parents)
                },
            );
            m.insert("receptacle".into(), json!(f(Flag::Receptacle)));
            m.insert(
                "pickupable".into(),
                json!(o.kind.has(Affordances::PICKUPABLE)),
            );
            m.insert("isDirty".into(), json!(f(Flag::Dirty)));
            m.insert("isCooked".into(), json!(f(Flag::Cooked)));
            m.insert(
                "isFilledWithLiquid".into(),
                json!(f(Flag::FilledWithLiquid)),
            );
            m.insert("isToggled".into(), json!(f(Flag::Toggled)));
            m.insert("isOpen".into(), json!(f(Flag::Open)));
            m.insert("isPickedUp".into(), json!(f(Flag::PickedUp)));
            m.insert("isBroken".into(), json!(f(Flag::Broken)));
            m.insert("isUsedUp".into(), json!(f(Flag::UsedUp)));
            m.insert("isSliced".into(), json!(false));
            m.insert("simbotObjectClass".into(), json!(object_classes(o)));
            for (flag, name) in [
                (Flag::Cooked, "simbotIsCooked"),
                (Flag::Boiled, "simbotIsBoiled"),
                (Flag::FilledWithCoffee, "simbotIsFilledWithCoffee"),
            ] {
                if f(flag) {
                    m.insert(name.into(), json!(true));
                }
            }
            if let Some(p) = check::last_placed_on(world, o) {
                m.insert(
                    "simbotLastParentReceptacle".into(),
                    p.map_or(Value::Null, |p| json!(object_id(world, p))),
                );
            }
            Value::Object(m)
        })
        .collect()
}
