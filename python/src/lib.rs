//! # hearth-py: the Python bindings of Hearth (`hearth._core`)
//!
//! The only crate that links pyo3 and NumPy, and a thin one: each class wraps
//! one core type and delegates to it. `Sim` wraps `hearth_env::Sim` ([`sim`]),
//! `EnvConfig` the core's `EnvConfig` ([`config`]), `EnvCore` one core
//! `Episode` ([`env`]), `VecCore` a core `episode::Batch` ([`vec`]) and
//! `JarvisCore` JARVIS ([`agents`]). [`convert`] and [`obs`] turn core values
//! into plain Python objects and NumPy arrays; [`errors`] maps every core error
//! and caught panic to one exception tree rooted at `HearthError`. The Python
//! package `hearth` (in `python/hearth/`) re-exports these and adds the CLI and
//! environments.

mod agents;
mod commander;
mod config;
mod convert;
mod data;
mod env;
mod errors;
mod eval;
mod explorer;
mod obs;
mod oracle;
mod perception;
mod planner;
mod png;
mod sim;
mod vec;

use hearth_env::action::{ActionKind, NUM_ACTIONS};
use hearth_env::scene;
use hearth_env::sim::{MAX_FAILURES, MAX_STEPS, TARGET_RES};
use hearth_env::{Failure, ObjectType};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

/// All 120 floorplan ids in ascending order.
#[pyfunction]
fn floorplan_ids() -> Vec<u32> {
    scene::floorplan_ids()
}

/// The room type ("kitchen", "living_room", "bedroom", "bathroom") of a floorplan id.
#[pyfunction]
fn room_type(floorplan: i64) -> PyResult<&'static str> {
    u32::try_from(floorplan)
        .ok()
        .and_then(scene::room_type_of)
        .map(|r| r.name())
        .ok_or_else(|| {
            let text = scene::SceneError::UnknownFloorplan(0).to_string();
            let allowed = text.split_once(": ").map(|(_, a)| a).unwrap_or(&text);
            errors::err(
                errors::Kind::UnknownFloorplan,
                format!("unknown floorplan {floorplan}: {allowed}"),
            )
        })
}

/// Every object type of the catalog: dicts of name, id, affordances, fixed, size.
#[pyfunction]
fn object_types(py: Python<'_>) -> PyResult<Bound<'_, PyList>> {
    let items = ObjectType::ALL
        .iter()
        .map(|t| convert::object_type(py, *t))
        .collect::<PyResult<Vec<Bound<'_, PyDict>>>>()?;
    PyList::new(py, items)
}

/// Action names in id order (0 = Stop ... 16 = Pour, 17 = Text).
#[pyfunction]
fn action_names() -> Vec<&'static str> {
    ActionKind::ALL.iter().map(|a| a.name()).collect()
}

/// Every failure code (the `failure` of a step result), in a stable order.
#[pyfunction]
fn failure_codes() -> Vec<&'static str> {
    Failure::ALL.iter().map(|f| f.code()).collect()
}

/// The message and the JARVIS-paper category of a failure code.
#[pyfunction]
fn failure_info(code: &str) -> PyResult<(&'static str, &'static str)> {
    Failure::ALL
        .iter()
        .find(|f| f.code() == code)
        .map(|f| (f.message(), f.category()))
        .ok_or_else(|| {
            pyo3::exceptions::PyKeyError::new_err(format!(
                "unknown failure code {code:?}; see hearth.failure_codes()"
            ))
        })
}

/// The word vocabulary of generated dialogs (sorted; for tokenisers).
#[pyfunction]
fn dialog_vocabulary() -> Vec<String> {
    hearth_env::dialog::vocabulary()
}

/// The compiled core of the `hearth` package.
#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("MAX_STEPS", MAX_STEPS)?;
    m.add("MAX_FAILURES", MAX_FAILURES)?;
    m.add("NUM_ACTIONS", NUM_ACTIONS)?;
    m.add("TARGET_RES", TARGET_RES)?;
    m.add_function(wrap_pyfunction!(floorplan_ids, m)?)?;
    m.add_function(wrap_pyfunction!(room_type, m)?)?;
    m.add_function(wrap_pyfunction!(object_types, m)?)?;
    m.add_function(wrap_pyfunction!(action_names, m)?)?;
    m.add_function(wrap_pyfunction!(failure_codes, m)?)?;
    m.add_function(wrap_pyfunction!(failure_info, m)?)?;
    data::register(m)?;
    eval::register(m)?;
    oracle::register(m)?;
    explorer::register(m)?;
    perception::register(m)?;
    planner::register(m)?;
    png::register(m)?;
    m.add_class::<config::PyEnvConfig>()?;
    m.add_class::<env::EnvCore>()?;
    m.add_class::<agents::JarvisCore>()?;
    m.add_class::<commander::CommanderCore>()?;
    m.add_class::<vec::VecCore>()?;
    m.add_function(wrap_pyfunction!(dialog_vocabulary, m)?)?;
    sim::register(m)
}
