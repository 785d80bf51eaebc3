//! Learned perception from Python: the frame preprocessing training uses
//! (`perception_shrink`, `perception_sample_index`, `perception_depth_bins`),
//! and a loaded network (`PerceptionCore`) for checking the exported model
//! against PyTorch and for looking at its predictions.

use crate::errors::{self, Kind};
use hearth_agents::perception::learned::{
    self, depth_bin, Learn, PerceptionModel, DEPTH_BINS, MAX_DEPTH,
};
use numpy::ndarray::Array2;
use numpy::{PyArray2, PyArray3, PyReadonlyArray2, PyReadonlyArray3, PyUntypedArrayMethods};
use pyo3::prelude::*;
use std::path::PathBuf;
use std::sync::Arc;

fn check_size(size: usize) -> PyResult<()> {
    if size == 0 || size > 4096 {
        return Err(errors::err(
            Kind::InvalidOption,
            format!("size must be 1..=4096 pixels, got {size}"),
        ));
    }
    Ok(())
}

/// An RGB frame (HxWx3 uint8) shrunk to `size` x `size` by area averaging, as the
/// learned perception reads it.
#[pyfunction]
fn perception_shrink<'py>(
    py: Python<'py>,
    rgb: PyReadonlyArray3<'py, u8>,
    size: usize,
) -> PyResult<Bound<'py, PyArray3<u8>>> {
    check_size(size)?;
    let shape = rgb.shape().to_vec();
    if shape[2] != 3 {
        return Err(errors::err(
            Kind::InvalidOption,
            format!("rgb must be HxWx3, got {shape:?}"),
        ));
    }
    let data: Vec<u8> = rgb.as_array().iter().copied().collect();
    let out = py.detach(|| learned::shrink_rgb(&data, shape[1], shape[0], size));
    let arr = numpy::ndarray::Array3::from_shape_vec((size, size, 3), out)
        .map_err(|e| errors::err(Kind::Internal, e.to_string()))?;
    Ok(PyArray3::from_owned_array(py, arr))
}

/// The source index of each of `size` cells over `n` pixels (nearest-neighbour
/// sampling at cell centres, as labels and predictions are resampled).
#[pyfunction]
fn perception_sample_index(n: usize, size: usize) -> PyResult<Vec<usize>> {
    check_size(size)?;
    let idx: Vec<usize> = (0..n).collect();
    Ok(learned::resample_nearest(&idx, n, 1, size, 1))
}

/// The depth bin (0-49, 0.1 m each; the last for 4.9 m and beyond) of each pixel.
#[pyfunction]
fn perception_depth_bins<'py>(
    py: Python<'py>,
    depth: PyReadonlyArray2<'py, f32>,
) -> Bound<'py, PyArray2<u8>> {
    PyArray2::from_owned_array(py, depth.as_array().mapv(depth_bin))
}

/// What a perception mode learns: "both", "segmentation" (ground-truth depth)
/// or "depth" (ground-truth segmentation).
pub fn perception_learn(mode: &str) -> PyResult<Learn> {
    match mode {
        "both" => Ok(Learn::Both),
        "segmentation" => Ok(Learn::Segmentation),
        "depth" => Ok(Learn::Depth),
        m => Err(errors::err(
            Kind::InvalidOption,
            format!("unknown perception mode {m:?}: expected both, segmentation or depth"),
        )),
    }
}

/// Classes and depth at the network's size.
type Predicted<'py> = (Bound<'py, PyArray2<i32>>, Bound<'py, PyArray2<f32>>);

/// A trained perception network loaded from its directory.
#[pyclass(name = "PerceptionCore", module = "hearth._core", frozen)]
pub struct PerceptionCore(pub Arc<PerceptionModel>);

/// Loads a perception directory, as a HearthError naming what is wrong.
pub fn load_perception(
    dir: PathBuf,
    dataset_sha256: Option<&str>,
) -> PyResult<Arc<PerceptionModel>> {
    PerceptionModel::load(&dir, dataset_sha256).map_err(errors::model_err)
}

#[pymethods]
impl PerceptionCore {
    /// `PerceptionCore(dir, dataset_sha256=None)`; with a digest, refuses a model
    /// trained on another dataset.
    #[new]
    #[pyo3(signature = (dir, dataset_sha256 = None))]
    fn new(dir: PathBuf, dataset_sha256: Option<&str>) -> PyResult<Self> {
        load_perception(dir, dataset_sha256).map(PerceptionCore)
    }

    /// The side (pixels) the network reads and predicts at.
    #[getter]
    fn size(&self) -> usize {
        self.0.manifest.size
    }

    /// `(classes, depth)` at the network's size for an RGB frame (HxWx3 uint8):
    /// class ids (object type id + 1, 0 background) and depth in metres.
    fn predict<'py>(
        &self,
        py: Python<'py>,
        rgb: PyReadonlyArray3<'py, u8>,
    ) -> PyResult<Predicted<'py>> {
        let shape = rgb.shape().to_vec();
        if shape[2] != 3 {
            return Err(errors::err(
                Kind::InvalidOption,
                format!("rgb must be HxWx3, got {shape:?}"),
            ));
        }
        let data: Vec<u8> = rgb.as_array().iter().copied().collect();
        let p = py
            .detach(|| self.0.predict(&data, shape[1], shape[0]))
            .map_err(|e| errors::err(Kind::Internal, e))?;
        let s = p.size;
        let c = Array2::from_shape_vec((s, s), p.classes.iter().map(|&c| c as i32).collect())
            .map_err(|e| errors::err(Kind::Internal, e.to_string()))?;
        let d = Array2::from_shape_vec((s, s), p.depth)
            .map_err(|e| errors::err(Kind::Internal, e.to_string()))?;
        Ok((
            PyArray2::from_owned_array(py, c),
            PyArray2::from_owned_array(py, d),
        ))
    }

    fn __repr__(&self) -> String {
        format!("PerceptionCore({:?})", self.0.dir.display().to_string())
    }
}

/// Registers the perception functions and classes.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(perception_shrink, m)?)?;
    m.add_function(wrap_pyfunction!(perception_sample_index, m)?)?;
    m.add_function(wrap_pyfunction!(perception_depth_bins, m)?)?;
    m.add_class::<PerceptionCore>()?;
    m.add("PERCEPTION_DEPTH_BINS", DEPTH_BINS)?;
    m.add("PERCEPTION_MAX_DEPTH", MAX_DEPTH)?;
    Ok(())
}
