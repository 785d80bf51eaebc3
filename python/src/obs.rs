//! Observations of the core's episodes ([`Observation`]) as NumPy arrays, single
//! or batched, and the layout (shapes, dtypes, bounds) the Python side builds its
//! spaces from.
//!
//! Invariants: arrays are fresh, owned by NumPy, never views into a reused
//! buffer; the layout and the arrays agree by construction (both follow the
//! config's `ObsKeys` and resolution).

use crate::errors::{err, Kind};
use hearth_env::episode::{EnvConfig, Observation, MAX_DEPTH, MAX_INSTANCE};
use hearth_env::ObjectType;
use numpy::ndarray::{Array, Dimension, IntoDimension};
use numpy::{Element, PyArray};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};

fn bad(what: &str) -> PyErr {
    err(
        Kind::Internal,
        format!("observation buffer {what} has the wrong size"),
    )
}

fn array<'py, T: Element, D: Dimension>(
    py: Python<'py>,
    shape: impl IntoDimension<Dim = D>,
    v: Vec<T>,
    what: &str,
) -> PyResult<Bound<'py, PyArray<T, D>>> {
    let a = Array::from_shape_vec(shape, v).map_err(|_| bad(what))?;
    Ok(PyArray::from_owned_array(py, a))
}

/// The buffers of every observation, end to end.
fn concat<T: Copy>(obs: &[Observation], part: impl Fn(&Observation) -> &[T]) -> Vec<T> {
    let mut v = Vec::with_capacity(obs.iter().map(|o| part(o).len()).sum());
    for o in obs {
        v.extend_from_slice(part(o));
    }
    v
}

/// A dict of fresh arrays of observation `o`, whose buffers become the arrays.
pub fn single<'py>(
    py: Python<'py>,
    cfg: &EnvConfig,
    o: Observation,
) -> PyResult<Bound<'py, PyDict>> {
    let (h, w, k) = (cfg.height, cfg.width, cfg.obs);
    let d = PyDict::new(py);
    if k.rgb {
        d.set_item("rgb", array(py, [h, w, 3], o.rgb, "rgb")?)?;
    }
    if k.depth {
        d.set_item("depth", array(py, [h, w], o.depth, "depth")?)?;
    }
    if k.instance {
        d.set_item("instance", array(py, [h, w], o.instance, "instance")?)?;
    }
    if k.semantic {
        d.set_item("semantic", array(py, [h, w], o.semantic, "semantic")?)?;
    }
    if k.pose {
        d.set_item("pose", array(py, [5], o.pose.to_vec(), "pose")?)?;
    }
    Ok(d)
}

/// A dict of fresh batched arrays (leading axis = env index).
pub fn batch<'py>(
    py: Python<'py>,
    cfg: &EnvConfig,
    obs: &[Observation],
) -> PyResult<Bound<'py, PyDict>> {
    let (n, h, w, k) = (obs.len(), cfg.height, cfg.width, cfg.obs);
    let d = PyDict::new(py);
    if k.rgb {
        let a = array(py, [n, h, w, 3], concat(obs, |o| &o.rgb), "rgb")?;
        d.set_item("rgb", a)?;
    }
    if k.depth {
        let a = array(py, [n, h, w], concat(obs, |o| &o.depth), "depth")?;
        d.set_item("depth", a)?;
    }
    if k.instance {
        let a = array(py, [n, h, w], concat(obs, |o| &o.instance), "instance")?;
        d.set_item("instance", a)?;
    }
    if k.semantic {
        let a = array(py, [n, h, w], concat(obs, |o| &o.semantic), "semantic")?;
        d.set_item("semantic", a)?;
    }
    if k.pose {
        let a = array(py, [n, 5], concat(obs, |o| &o.pose[..]), "pose")?;
        d.set_item("pose", a)?;
    }
    Ok(d)
}

/// `{key: (shape, dtype, low, high)}` of one observation, in `ObsKeys::NAMES`
/// order; `low`/`high` are scalars except for `pose` (lists of 5).
pub fn layout<'py>(py: Python<'py>, cfg: &EnvConfig) -> PyResult<Bound<'py, PyDict>> {
    let (h, w) = (cfg.height, cfg.width);
    let d = PyDict::new(py);
    let classes = ObjectType::ALL.len() as i64;
    for key in cfg.obs.names() {
        let entry: Bound<'py, PyTuple> = match key {
            "rgb" => (vec![h, w, 3], "uint8", 0, 255).into_pyobject(py)?,
            "depth" => (vec![h, w], "float32", 0.0f32, MAX_DEPTH).into_pyobject(py)?,
            "instance" => (vec![h, w], "int32", 0, i64::from(MAX_INSTANCE)).into_pyobject(py)?,
            "semantic" => (vec![h, w], "int32", 0, classes).into_pyobject(py)?,
            _ => (
                vec![5usize],
                "float32",
                vec![0.0f32, 0.0, 0.0, -30.0, 0.0],
                vec![64.0f32, 64.0, 270.0, 60.0, 1.0],
            )
                .into_pyobject(py)?,
        };
        d.set_item(key, entry)?;
    }
    Ok(d)
}
