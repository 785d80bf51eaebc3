//! Observations of the core's episodes ([`Observation`]) as NumPy arrays, single
//! or batched, and the layout (shapes, dtypes, bounds) the Python side builds its
//! spaces from.
//!
//! Invariants: arrays are fresh, owned by NumPy, never views into a reused
//! buffer; the layout and the arrays agree by construction (both follow the
//! config's `ObsKeys` and resolution).

use crate::errors::{err, Kind};
use hearth_env::episode::{EnvConfig, ObsKeys, Observation, MAX_DEPTH, MAX_INSTANCE};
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

/// A dict of fresh arrays for `obs` (one observation, or a batch with a leading
/// env axis when `batch`).
fn arrays<'py>(
    py: Python<'py>,
    cfg: &EnvConfig,
    obs: &[Observation],
    batch: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let (n, h, w) = (obs.len(), cfg.height, cfg.width);
    let k: ObsKeys = cfg.obs;
    let d = PyDict::new(py);
    // One shape for both forms: the leading axis is dropped for a single observation.
    let dims = |rest: &[usize]| -> Vec<usize> {
        let mut s = if batch { vec![n] } else { vec![] };
        s.extend_from_slice(rest);
        s
    };
    if k.rgb {
        let a = array(py, dims(&[h, w, 3]), concat(obs, |o| &o.rgb), "rgb")?;
        d.set_item("rgb", a)?;
    }
    if k.depth {
        let a = array(py, dims(&[h, w]), concat(obs, |o| &o.depth), "depth")?;
        d.set_item("depth", a)?;
    }
    if k.instance {
        let a = array(py, dims(&[h, w]), concat(obs, |o| &o.instance), "instance")?;
        d.set_item("instance", a)?;
    }
    if k.semantic {
        let a = array(py, dims(&[h, w]), concat(obs, |o| &o.semantic), "semantic")?;
        d.set_item("semantic", a)?;
    }
    if k.pose {
        let a = array(py, dims(&[5]), concat(obs, |o| &o.pose[..]), "pose")?;
        d.set_item("pose", a)?;
    }
    Ok(d)
}

/// A dict of fresh arrays for one observation.
pub fn single<'py>(
    py: Python<'py>,
    cfg: &EnvConfig,
    o: Observation,
) -> PyResult<Bound<'py, PyDict>> {
    arrays(py, cfg, std::slice::from_ref(&o), false)
}

/// A dict of fresh batched arrays (leading axis = env index).
pub fn batch<'py>(
    py: Python<'py>,
    cfg: &EnvConfig,
    obs: &[Observation],
) -> PyResult<Bound<'py, PyDict>> {
    arrays(py, cfg, obs, true)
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
