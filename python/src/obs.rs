//! Observations of an [`Episode`] as NumPy arrays, single or batched, and the
//! layout (shapes, dtypes, bounds) the Python side builds its spaces from.
//!
//! Invariants: [`observe`] runs without the GIL (plain Vecs); [`single`] and
//! [`batch`] hand NumPy freshly allocated arrays it owns, never views into a
//! reused buffer; the layout and the arrays agree by construction (both follow
//! [`ObsKeys`] and the config's resolution).

use crate::episode::{Config, Episode, ObsKeys, MAX_DEPTH, MAX_INSTANCE};
use hearth_env::ObjectType;
use numpy::ndarray::{Array1, Array2, Array3, Array4};
use numpy::{PyArray1, PyArray2, PyArray3, PyArray4};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};

/// The observation keys, in this order.
pub const KEYS: [&str; 5] = ["rgb", "depth", "instance", "semantic", "pose"];

/// One episode's observation as plain buffers.
#[derive(Clone, Debug, Default)]
pub struct Obs {
    rgb: Vec<u8>,
    depth: Vec<f32>,
    instance: Vec<i32>,
    semantic: Vec<i32>,
    pose: [f32; 5],
}

/// Parses the `observations` argument.
pub fn keys_of(names: &[String]) -> Result<ObsKeys, String> {
    let mut k = ObsKeys::default();
    for n in names {
        match n.as_str() {
            "rgb" => k.rgb = true,
            "depth" => k.depth = true,
            "instance" => k.instance = true,
            "semantic" => k.semantic = true,
            "pose" => k.pose = true,
            other => {
                return Err(format!(
                    "unknown observation {other:?}: allowed are \"rgb\", \"depth\", \"instance\", \
                     \"semantic\", \"pose\""
                ))
            }
        }
    }
    if k == ObsKeys::default() {
        return Err(
            "observations must name at least one of rgb, depth, instance, semantic, pose".into(),
        );
    }
    Ok(k)
}

fn wanted(k: &ObsKeys) -> [bool; 5] {
    [k.rgb, k.depth, k.instance, k.semantic, k.pose]
}

/// The observation of `ep` now (renders once if any image key is wanted).
pub fn observe(ep: &Episode) -> Obs {
    let k = ep.config().obs;
    let mut o = Obs {
        pose: ep.pose(),
        ..Obs::default()
    };
    if let Some(f) = ep.frame() {
        if k.semantic {
            o.semantic = ep.semantic(&f.instance);
        }
        if k.rgb {
            o.rgb = f.rgb;
        }
        if k.depth {
            o.depth = f.depth.iter().map(|d| d.min(MAX_DEPTH)).collect();
        }
        if k.instance {
            o.instance = f.instance.iter().map(|v| *v as i32).collect();
        }
    }
    o
}

fn bad(what: &str) -> PyErr {
    crate::errors::err(
        crate::errors::Kind::Internal,
        format!("observation buffer {what} has the wrong size"),
    )
}

/// A dict of fresh arrays for one observation.
pub fn single<'py>(py: Python<'py>, cfg: &Config, o: Obs) -> PyResult<Bound<'py, PyDict>> {
    let (h, w) = (cfg.height, cfg.width);
    let d = PyDict::new(py);
    let k = cfg.obs;
    if k.rgb {
        let a = Array3::from_shape_vec((h, w, 3), o.rgb).map_err(|_| bad("rgb"))?;
        d.set_item("rgb", PyArray3::from_owned_array(py, a))?;
    }
    if k.depth {
        let a = Array2::from_shape_vec((h, w), o.depth).map_err(|_| bad("depth"))?;
        d.set_item("depth", PyArray2::from_owned_array(py, a))?;
    }
    if k.instance {
        let a = Array2::from_shape_vec((h, w), o.instance).map_err(|_| bad("instance"))?;
        d.set_item("instance", PyArray2::from_owned_array(py, a))?;
    }
    if k.semantic {
        let a = Array2::from_shape_vec((h, w), o.semantic).map_err(|_| bad("semantic"))?;
        d.set_item("semantic", PyArray2::from_owned_array(py, a))?;
    }
    if k.pose {
        d.set_item(
            "pose",
            PyArray1::from_owned_array(py, Array1::from_vec(o.pose.to_vec())),
        )?;
    }
    Ok(d)
}

/// The buffers of every observation, end to end.
fn concat<T: Copy>(obs: &[Obs], part: impl Fn(&Obs) -> &Vec<T>) -> Vec<T> {
    let mut v = Vec::with_capacity(obs.iter().map(|o| part(o).len()).sum());
    for o in obs {
        v.extend_from_slice(part(o));
    }
    v
}

/// A dict of fresh batched arrays (leading axis = env index).
pub fn batch<'py>(py: Python<'py>, cfg: &Config, obs: Vec<Obs>) -> PyResult<Bound<'py, PyDict>> {
    let (n, h, w) = (obs.len(), cfg.height, cfg.width);
    let k = cfg.obs;
    let d = PyDict::new(py);
    if k.rgb {
        let v: Vec<u8> = concat(&obs, |o| &o.rgb);
        let a = Array4::from_shape_vec((n, h, w, 3), v).map_err(|_| bad("rgb"))?;
        d.set_item("rgb", PyArray4::from_owned_array(py, a))?;
    }
    if k.depth {
        let v: Vec<f32> = concat(&obs, |o| &o.depth);
        let a = Array3::from_shape_vec((n, h, w), v).map_err(|_| bad("depth"))?;
        d.set_item("depth", PyArray3::from_owned_array(py, a))?;
    }
    if k.instance {
        let v: Vec<i32> = obs
            .iter()
            .flat_map(|o| o.instance.iter().copied())
            .collect();
        let a = Array3::from_shape_vec((n, h, w), v).map_err(|_| bad("instance"))?;
        d.set_item("instance", PyArray3::from_owned_array(py, a))?;
    }
    if k.semantic {
        let v: Vec<i32> = obs
            .iter()
            .flat_map(|o| o.semantic.iter().copied())
            .collect();
        let a = Array3::from_shape_vec((n, h, w), v).map_err(|_| bad("semantic"))?;
        d.set_item("semantic", PyArray3::from_owned_array(py, a))?;
    }
    if k.pose {
        let v: Vec<f32> = obs.iter().flat_map(|o| o.pose).collect();
        let a = Array2::from_shape_vec((n, 5), v).map_err(|_| bad("pose"))?;
        d.set_item("pose", PyArray2::from_owned_array(py, a))?;
    }
    Ok(d)
}

/// `{key: (shape, dtype, low, high)}` of one observation, in [`KEYS`] order;
/// `low`/`high` are scalars except for `pose` (lists of 5).
pub fn layout<'py>(py: Python<'py>, cfg: &Config) -> PyResult<Bound<'py, PyDict>> {
    let (h, w) = (cfg.height, cfg.width);
    let d = PyDict::new(py);
    let classes = ObjectType::ALL.len() as i64;
    for (key, on) in KEYS.iter().zip(wanted(&cfg.obs)) {
        if !on {
            continue;
        }
        let entry: Bound<'py, PyTuple> = match *key {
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
        d.set_item(*key, entry)?;
    }
    Ok(d)
}
