//! ONNX Runtime for the learned modules (language planner, perception).
//!
//! The runtime is loaded at run time from its shared library
//! ([`set_runtime_library`], or the `ORT_DYLIB_PATH` environment variable); the
//! `onnxruntime` Python wheel ships one. Sessions use one thread each: the
//! evaluator's parallelism is its worker threads.

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

/// The runtime environment, created once per process.
static RUNTIME: OnceLock<Result<ort::environment::Environment, String>> = OnceLock::new();

/// Loads ONNX Runtime from its shared library (`libonnxruntime.so`). The first
/// call wins; later calls report whether the runtime is up.
pub fn set_runtime_library(path: &Path) -> Result<(), String> {
    runtime_from(Some(path.to_path_buf())).map(|_| ())
}

fn runtime_from(path: Option<PathBuf>) -> Result<&'static ort::environment::Environment, String> {
    RUNTIME
        .get_or_init(|| {
            let path = path
                .or_else(|| std::env::var_os("ORT_DYLIB_PATH").map(PathBuf::from))
                .ok_or_else(|| {
                    "learned modules need ONNX Runtime: install the onnxruntime wheel \
                     (pip install 'hearth[learn]') or set ORT_DYLIB_PATH to libonnxruntime.so"
                        .to_string()
                })?;
            ort::init_from(&path)
                .map_err(|e| format!("cannot load ONNX Runtime from {}: {e}", path.display()))?
                .with_name("hearth")
                .build()
                .map_err(|e| format!("cannot start ONNX Runtime: {e}"))
        })
        .as_ref()
        .map_err(Clone::clone)
}

/// An ONNX session with one thread.
pub fn session(file: &Path) -> Result<ort::session::Session, String> {
    let env = runtime_from(None)?;
    let what = |e: ort::Error| format!("{}: {e}", file.display());
    ort::session::Session::builder(env)
        .map_err(what)?
        .with_intra_threads(1)
        .map_err(|e| what(e.into()))?
        .with_inter_threads(1)
        .map_err(|e| what(e.into()))?
        .commit_from_file(file)
        .map_err(what)
}

/// A float tensor.
pub fn tensor_f32(shape: Vec<usize>, data: Vec<f32>) -> Result<ort::value::Tensor<f32>, String> {
    ort::value::Tensor::from_array((shape, data)).map_err(|e| e.to_string())
}

/// An integer tensor.
pub fn tensor_i64(shape: Vec<usize>, data: Vec<i64>) -> Result<ort::value::Tensor<i64>, String> {
    ort::value::Tensor::from_array((shape, data)).map_err(|e| e.to_string())
}

/// A float output of a run, with its shape.
pub fn output(
    out: &ort::session::SessionOutputs,
    name: &str,
) -> Result<(Vec<usize>, Vec<f32>), String> {
    let v = out
        .get(name)
        .ok_or_else(|| format!("the model has no output {name:?}"))?;
    let (shape, data) = v
        .try_extract_tensor::<f32>()
        .map_err(|e| format!("output {name:?}: {e}"))?;
    Ok((shape.iter().map(|&d| d as usize).collect(), data.to_vec()))
}

/// The `kind` and `dataset_sha256` every learned module's manifest carries.
#[derive(serde::Deserialize)]
struct Common {
    kind: String,
    dataset_sha256: String,
}

/// A learned module's `manifest.json` in `dir`, parsed as `T`, once checked: its
/// `kind` must be `kind` (named `what` in errors) and, with `dataset_sha256`,
/// it must have been trained on that dataset.
pub fn read_manifest<T: serde::de::DeserializeOwned>(
    dir: &Path,
    kind: &str,
    what: &str,
    dataset_sha256: Option<&str>,
) -> Result<T, String> {
    let text = std::fs::read_to_string(dir.join("manifest.json"))
        .map_err(|e| format!("{}: no {what} manifest ({e})", dir.display()))?;
    let bad = |e: serde_json::Error| format!("{}/manifest.json: {e}", dir.display());
    let common: Common = serde_json::from_str(&text).map_err(bad)?;
    if common.kind != kind {
        return Err(format!(
            "{} holds a {:?} model, not a {what}",
            dir.display(),
            common.kind
        ));
    }
    if let Some(want) = dataset_sha256 {
        if common.dataset_sha256 != want {
            return Err(format!(
                "{} was trained on dataset {}…, not on this one ({}…)",
                dir.display(),
                common.dataset_sha256.get(..12).unwrap_or(""),
                want.get(..12).unwrap_or("")
            ));
        }
    }
    serde_json::from_str(&text).map_err(bad)
}
