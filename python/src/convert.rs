//! Conversions from core values to plain Python objects: the step result, the
//! symbolic state view, events and catalog facts.
//!
//! Everything returned is a fresh Python object (dicts, lists, tuples, ints,
//! floats, strings); nothing aliases simulator memory. Events go through their
//! serde form, so event variants added to the core appear here without code
//! changes: `Event::Placed(a, b)` becomes `("Placed", a, b)`.

use hearth_env::catalog::Affordances;
use hearth_env::rules::Event;
use hearth_env::world::{Object, World};
use hearth_env::{ObjectType, StepResult};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyTuple};
use serde_json::Value;

/// The type name of a Python object, for error messages.
pub fn type_name(obj: &Bound<'_, PyAny>) -> String {
    obj.get_type()
        .name()
        .map(|n| n.to_string())
        .unwrap_or_else(|_| "?".to_string())
}

/// Affordance names in the order of their bits.
pub const AFFORDANCES: &[(&str, Affordances)] = &[
    ("pickupable", Affordances::PICKUPABLE),
    ("receptacle", Affordances::RECEPTACLE),
    ("openable", Affordances::OPENABLE),
    ("toggleable", Affordances::TOGGLEABLE),
    ("sliceable", Affordances::SLICEABLE),
    ("cookable", Affordances::COOKABLE),
    ("dirtyable", Affordances::DIRTYABLE),
    ("fillable", Affordances::FILLABLE),
    ("breakable", Affordances::BREAKABLE),
    ("can_be_used_up", Affordances::USED_UP),
];

/// A JSON value as a Python object (arrays become lists).
fn json_to_py<'py>(py: Python<'py>, v: &Value) -> PyResult<Bound<'py, PyAny>> {
    Ok(match v {
        Value::Null => py.None().into_bound(py),
        Value::Bool(b) => b.into_pyobject(py)?.to_owned().into_any(),
        Value::Number(n) => match (n.as_u64(), n.as_i64()) {
            (Some(u), _) => u.into_pyobject(py)?.into_any(),
            (None, Some(i)) => i.into_pyobject(py)?.into_any(),
            _ => n.as_f64().unwrap_or(f64::NAN).into_pyobject(py)?.into_any(),
        },
        Value::String(s) => s.into_pyobject(py)?.into_any(),
        Value::Array(a) => {
            let items = a
                .iter()
                .map(|x| json_to_py(py, x))
                .collect::<PyResult<Vec<_>>>()?;
            PyList::new(py, items)?.into_any()
        }
        Value::Object(m) => {
            let d = PyDict::new(py);
            for (k, x) in m {
                d.set_item(k, json_to_py(py, x)?)?;
            }
            d.into_any()
        }
    })
}

/// An event as a tuple `(name, *payload)`, e.g. `("Toggled", 12, True)`.
pub fn event<'py>(py: Python<'py>, e: &Event) -> PyResult<Bound<'py, PyTuple>> {
    // Events are plain enums of ids, bools and liquids: serialising cannot fail.
    let v = serde_json::to_value(e).unwrap_or(Value::Null);
    let mut items: Vec<Bound<'py, PyAny>> = Vec::new();
    match v {
        Value::String(name) => items.push(name.into_pyobject(py)?.into_any()),
        Value::Object(m) => {
            for (name, payload) in m {
                items.push(name.into_pyobject(py)?.into_any());
                match payload {
                    Value::Array(a) => {
                        for x in &a {
                            items.push(json_to_py(py, x)?);
                        }
                    }
                    x => items.push(json_to_py(py, &x)?),
                }
            }
        }
        other => items.push(json_to_py(py, &other)?),
    }
    PyTuple::new(py, items)
}

/// The dict returned by `Sim.step`.
pub fn step_result<'py>(py: Python<'py>, r: &StepResult) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("action", r.action.kind.id())?;
    d.set_item("success", r.success)?;
    d.set_item("failure", r.failure.map(|f| f.code()))?;
    d.set_item("failure_message", r.failure.map(|f| f.message()))?;
    d.set_item("target", r.target.map(|t| t.0))?;
    let events = r
        .events
        .iter()
        .map(|e| event(py, e))
        .collect::<PyResult<Vec<_>>>()?;
    d.set_item("events", PyList::new(py, events)?)?;
    d.set_item("done", r.done)?;
    Ok(d)
}

fn object<'py>(py: Python<'py>, w: &World, o: &Object) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let s = &o.state;
    d.set_item("id", o.id.0)?;
    d.set_item("type", o.kind.name())?;
    d.set_item("type_id", o.kind.id())?;
    d.set_item("position", [o.pos.x, o.pos.y, o.pos.z])?;
    d.set_item("size", [o.size.x, o.size.y, o.size.z])?;
    d.set_item("yaw", o.yaw)?;
    d.set_item("parent", o.parent.map(|p| p.0))?;
    d.set_item("link", o.link.map(|p| p.0))?;
    d.set_item("alive", o.alive)?;
    d.set_item("visible", o.alive && !w.is_hidden(o.id))?;
    d.set_item("picked_up", w.agent.held == Some(o.id))?;
    d.set_item("open", s.open)?;
    d.set_item("on", s.on)?;
    d.set_item("cooked", s.cooked)?;
    d.set_item("boiled", s.boiled)?;
    d.set_item("dirty", s.dirty)?;
    d.set_item("liquid", s.liquid.map(|l| format!("{l:?}")))?;
    d.set_item("used_up", s.used_up)?;
    d.set_item("broken", s.broken)?;
    Ok(d)
}

/// The symbolic view returned by `Sim.state`.
pub fn state<'py>(
    py: Python<'py>,
    w: &World,
    steps: u32,
    failures: u32,
    done: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let a = &w.agent;
    let p = a.position();
    let agent = PyDict::new(py);
    agent.set_item("x", p.x)?;
    agent.set_item("z", p.z)?;
    agent.set_item("gx", a.gx)?;
    agent.set_item("gz", a.gz)?;
    agent.set_item("heading", a.heading)?;
    agent.set_item("pitch", a.pitch)?;
    agent.set_item("held", a.held.map(|h| h.0))?;
    let room = PyDict::new(py);
    room.set_item("type", w.room.kind.name())?;
    room.set_item("width", w.room.width)?;
    room.set_item("depth", w.room.depth)?;
    room.set_item("height", w.room.height)?;
    let objects = w
        .objects
        .iter()
        .map(|o| object(py, w, o))
        .collect::<PyResult<Vec<_>>>()?;
    let d = PyDict::new(py);
    d.set_item("floorplan", w.floorplan)?;
    d.set_item("seed", w.seed)?;
    d.set_item("steps", steps)?;
    d.set_item("failures", failures)?;
    d.set_item("done", done)?;
    d.set_item("agent", agent)?;
    d.set_item("room", room)?;
    d.set_item("objects", PyList::new(py, objects)?)?;
    Ok(d)
}

/// The catalog entry of a type, as returned by `object_types()`.
pub fn object_type<'py>(py: Python<'py>, t: ObjectType) -> PyResult<Bound<'py, PyDict>> {
    let info = t.info();
    let d = PyDict::new(py);
    d.set_item("name", t.name())?;
    d.set_item("id", t.id())?;
    let aff: Vec<&str> = AFFORDANCES
        .iter()
        .filter(|(_, a)| info.affordances.has(*a))
        .map(|(n, _)| *n)
        .collect();
    d.set_item("affordances", aff)?;
    d.set_item("fixed", info.fixed)?;
    d.set_item("size", info.size)?;
    Ok(d)
}
