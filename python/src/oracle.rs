//! The TATC commander's oracle calls on any running episode (a `Sim` or an
//! environment's `EnvCore`): ProgressCheck, SelectOid and SearchObject
//! (docs/teach-rules.md section 8), returned as plain dicts. Every call is read-only on
//! the episode.

use crate::env::EnvCore;
use crate::errors::{self, Kind};
use crate::sim::PySim;
use hearth_env::benchmark::oracle::{self, Located, OracleError, MAP_PX_PER_METRE};
use hearth_env::task::Task;
use hearth_env::{ObjectId, Sim};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

/// Runs `f` on the simulator of a `Sim` or an `EnvCore`.
fn with_sim<T>(obj: &Bound<'_, PyAny>, f: impl FnOnce(&Sim) -> PyResult<T>) -> PyResult<T> {
    if let Ok(s) = obj.cast::<PySim>() {
        return f(s.borrow().sim()?);
    }
    if let Ok(c) = obj.cast::<EnvCore>() {
        return f(c.borrow().sim()?);
    }
    Err(pyo3::exceptions::PyTypeError::new_err(format!(
        "expected a hearth.Sim or an environment core (env.unwrapped.core), got {}",
        obj.get_type().name()?
    )))
}

fn oracle_error(e: OracleError) -> PyErr {
    errors::err(Kind::Oracle, e.to_string())
}

fn located<'py>(py: Python<'py>, l: &Located) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("requested", l.requested.index())?;
    d.set_item("object_id", l.located.index())?;
    d.set_item("object_type", l.object_type.name())?;
    let pose = PyDict::new(py);
    pose.set_item("cell", (l.pose.gx, l.pose.gz))?;
    pose.set_item("heading", l.pose.heading)?;
    pose.set_item("pitch", l.pose.pitch)?;
    d.set_item("pose", pose)?;
    d.set_item("path_cells", l.path_cells)?;
    d.set_item("world_xz", (l.world_xz[0], l.world_xz[1]))?;
    d.set_item("map_px", (l.map_px[0], l.map_px[1]))?;
    d.set_item("px_per_metre", l.px_per_metre)?;
    let hs = PyList::empty(py);
    for h in &l.hotspots {
        hs.append((h[0], h[1]))?;
    }
    d.set_item("hotspots", hs)?;
    Ok(d)
}

/// ProgressCheck: the task description, success, and each subgoal with its
/// steps (status, object id and type, failure description).
#[pyfunction]
fn progress_check<'py>(
    py: Python<'py>,
    sim: &Bound<'py, PyAny>,
    family: &str,
    params: Vec<String>,
) -> PyResult<Bound<'py, PyDict>> {
    let task =
        Task::new(family, &params).map_err(|e| errors::err(Kind::InvalidTask, e.to_string()))?;
    let p = with_sim(sim, |inner| {
        errors::guard("progress_check", || oracle::progress_check(inner, &task))
    })?;
    let d = PyDict::new(py);
    d.set_item("description", &p.description)?;
    d.set_item("success", p.success)?;
    let subgoals = PyList::empty(py);
    for s in &p.subgoals {
        let sd = PyDict::new(py);
        sd.set_item("description", &s.description)?;
        sd.set_item("done", s.done)?;
        let steps = PyList::empty(py);
        for st in &s.steps {
            let x = PyDict::new(py);
            x.set_item("description", &st.description)?;
            x.set_item("done", st.done)?;
            x.set_item("object_id", st.object_id.map(|o| o.index()))?;
            x.set_item("object_type", st.object_type.map(|t| t.name()))?;
            x.set_item("into_id", st.into_id.map(|o| o.index()))?;
            x.set_item("failure", &st.failure)?;
            steps.append(x)?;
        }
        sd.set_item("steps", steps)?;
        subgoals.append(sd)?;
    }
    d.set_item("subgoals", subgoals)?;
    Ok(d)
}

/// SelectOid: where object `object_id` is (or its visible container).
#[pyfunction]
#[pyo3(signature = (sim, object_id, px_per_metre = MAP_PX_PER_METRE))]
fn select_oid<'py>(
    py: Python<'py>,
    sim: &Bound<'py, PyAny>,
    object_id: i64,
    px_per_metre: f32,
) -> PyResult<Bound<'py, PyDict>> {
    let id = u32::try_from(object_id)
        .map_err(|_| errors::err(Kind::Oracle, format!("unknown object id {object_id}")))?;
    let r = with_sim(sim, |inner| {
        errors::guard("select_oid", || {
            oracle::select_oid_at(inner, ObjectId(id), px_per_metre)
        })
    })?
    .map_err(oracle_error)?;
    located(py, &r)
}

/// SearchObject: the nearest object whose type fuzzily matches `name`.
#[pyfunction]
fn search_object<'py>(
    py: Python<'py>,
    sim: &Bound<'py, PyAny>,
    name: &str,
) -> PyResult<Bound<'py, PyDict>> {
    let r = with_sim(sim, |inner| {
        errors::guard("search_object", || oracle::search_object(inner, name))
    })?
    .map_err(oracle_error)?;
    located(py, &r)
}

/// Adds the oracle calls to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(progress_check, m)?)?;
    m.add_function(wrap_pyfunction!(select_oid, m)?)?;
    m.add_function(wrap_pyfunction!(search_object, m)?)?;
    Ok(())
}
