//! The core's PNG codec (`hearth_env::render::{encode_png, decode_png}`) for
//! Python: `encode_png`, `decode_png`, `write_png` and `read_png` on uint8 HxW
//! or HxWx3 arrays.

use crate::errors::{err, Kind};
use hearth_env::render::{decode_png as decode, encode_png as encode, Channels, PngError};
use numpy::ndarray::{Array2, Array3};
use numpy::{PyArray2, PyArray3, PyArrayDyn, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyBytes;
use std::path::PathBuf;

fn png_error(e: PngError) -> PyErr {
    match e {
        PngError::Io(e) => e.into(),
        e => err(Kind::InvalidOption, e.to_string()),
    }
}

/// The shape and bytes of an image argument (any array-like of uint8, HxW or HxWx3).
fn pixels(obj: &Bound<'_, PyAny>) -> PyResult<(usize, usize, Channels, Vec<u8>)> {
    let a = obj
        .py()
        .import("numpy")?
        .call_method1("ascontiguousarray", (obj,))?;
    let dtype = a.getattr("dtype")?.str()?.to_string();
    let arr = a.cast::<PyArrayDyn<u8>>().map_err(|_| {
        err(
            Kind::InvalidOption,
            format!("PNG images must be uint8, got {dtype}"),
        )
    })?;
    let shape = arr.shape().to_vec();
    let (h, w, c) = match shape[..] {
        [h, w] => (h, w, Channels::Grey),
        [h, w, 3] => (h, w, Channels::Rgb),
        _ => {
            return Err(err(
                Kind::InvalidOption,
                format!("PNG images must be HxW or HxWx3, got shape {shape:?}"),
            ))
        }
    };
    Ok((w, h, c, arr.readonly().as_slice()?.to_vec()))
}

/// PNG bytes of an 8-bit ``HxW`` (grey) or ``HxWx3`` (RGB) image.
#[pyfunction]
fn encode_png<'py>(py: Python<'py>, image: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyBytes>> {
    let (w, h, c, data) = pixels(image)?;
    let bytes = py.detach(|| encode(w, h, c, &data)).map_err(png_error)?;
    Ok(PyBytes::new(py, &bytes))
}

/// The image of 8-bit grey or RGB PNG bytes (``HxW`` or ``HxWx3`` uint8).
#[pyfunction]
fn decode_png<'py>(py: Python<'py>, data: &[u8]) -> PyResult<Bound<'py, PyAny>> {
    let img = py.detach(|| decode(data)).map_err(png_error)?;
    let bad = || err(Kind::Internal, "the PNG decoder returned a bad buffer");
    Ok(match img.channels {
        Channels::Grey => {
            let a = Array2::from_shape_vec((img.height, img.width), img.data).map_err(|_| bad())?;
            PyArray2::from_owned_array(py, a).into_any()
        }
        Channels::Rgb => {
            let a =
                Array3::from_shape_vec((img.height, img.width, 3), img.data).map_err(|_| bad())?;
            PyArray3::from_owned_array(py, a).into_any()
        }
    })
}

/// Writes an image to a PNG file (creating parent folders); returns the path.
#[pyfunction]
fn write_png(py: Python<'_>, path: PathBuf, image: &Bound<'_, PyAny>) -> PyResult<PathBuf> {
    let (w, h, c, data) = pixels(image)?;
    let bytes = py.detach(|| encode(w, h, c, &data)).map_err(png_error)?;
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir)?;
    }
    std::fs::write(&path, bytes)?;
    Ok(path)
}

/// Reads an 8-bit grey or RGB PNG file.
#[pyfunction]
fn read_png<'py>(py: Python<'py>, path: PathBuf) -> PyResult<Bound<'py, PyAny>> {
    let data = std::fs::read(&path)?;
    decode_png(py, &data)
}

/// Adds the codec to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(encode_png, m)?)?;
    m.add_function(wrap_pyfunction!(decode_png, m)?)?;
    m.add_function(wrap_pyfunction!(write_png, m)?)?;
    m.add_function(wrap_pyfunction!(read_png, m)?)?;
    Ok(())
}
