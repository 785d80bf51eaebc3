//! The Goal Transformer from Python: the subgoal tokens training uses
//! (`goal_subgoal_tokens`) and a loaded model (`GoalTransformerCore`) for checking
//! the exported networks against PyTorch.

use crate::errors::{self, Kind};
use crate::planner::subgoals;
use hearth_agents::explore::goal_transformer::{
    subgoal_tokens, GoalModel, MOTIONS, NO_ACTION, PAD_CLASS, PAD_VERB,
};
use numpy::{PyReadonlyArray2, PyReadonlyArray3, PyUntypedArrayMethods};
use pyo3::prelude::*;
use std::path::PathBuf;
use std::sync::Arc;

/// The (verb index, class id) tokens of the first `n` interaction subgoals of
/// `[(verb, class)]`, padded.
#[pyfunction]
fn goal_subgoal_tokens(items: Vec<(String, String)>, n: usize) -> PyResult<Vec<[i64; 2]>> {
    Ok(subgoal_tokens(&subgoals(items)?, n))
}

/// A trained Goal Transformer loaded from its directory.
#[pyclass(name = "GoalTransformerCore", module = "hearth._core", frozen)]
pub struct GoalTransformerCore(pub Arc<GoalModel>);

/// Loads a Goal Transformer directory, as a HearthError naming what is wrong.
pub fn load_goal_transformer(
    dir: PathBuf,
    dataset_sha256: Option<&str>,
) -> PyResult<Arc<GoalModel>> {
    GoalModel::load(&dir, dataset_sha256).map_err(errors::model_err)
}

#[pymethods]
impl GoalTransformerCore {
    /// `GoalTransformerCore(dir, dataset_sha256=None)`; with a digest, refuses a
    /// model trained on another dataset.
    #[new]
    #[pyo3(signature = (dir, dataset_sha256 = None))]
    fn new(dir: PathBuf, dataset_sha256: Option<&str>) -> PyResult<Self> {
        load_goal_transformer(dir, dataset_sha256).map(GoalTransformerCore)
    }

    /// The frame side its encoder reads.
    #[getter]
    fn size(&self) -> usize {
        self.0.manifest.size
    }

    /// Frames of history it reads.
    #[getter]
    fn history(&self) -> usize {
        self.0.manifest.history
    }

    /// The encoder's feature of a frame already shrunk to `size` (SxSx3 uint8).
    fn encode(&self, py: Python<'_>, small: PyReadonlyArray3<'_, u8>) -> PyResult<Vec<f32>> {
        let data: Vec<u8> = small.as_array().iter().copied().collect();
        py.detach(|| self.0.encode(&data))
            .map_err(|e| errors::err(Kind::Internal, e))
    }

    /// Motion scores (Forward, Backward, Turn Left, Turn Right, Pan Left, Pan
    /// Right) for features [T, F] (oldest first), the action id before each frame
    /// and the subgoals ahead `[(verb, class)]`.
    fn scores(
        &self,
        py: Python<'_>,
        features: PyReadonlyArray2<'_, f32>,
        actions: Vec<i64>,
        upcoming: Vec<(String, String)>,
    ) -> PyResult<Vec<f32>> {
        let shape = features.shape().to_vec();
        if shape[0] != actions.len() {
            return Err(errors::err(
                Kind::InvalidOption,
                format!("{} features but {} actions", shape[0], actions.len()),
            ));
        }
        let arr = features.as_array();
        let history: Vec<(Vec<f32>, i64)> = arr
            .rows()
            .into_iter()
            .zip(actions)
            .map(|(r, a)| (r.to_vec(), a))
            .collect();
        let tokens = subgoal_tokens(&subgoals(upcoming)?, self.0.manifest.subgoals);
        py.detach(|| self.0.scores(&history, &tokens))
            .map_err(|e| errors::err(Kind::Internal, e))
    }

    fn __repr__(&self) -> String {
        format!(
            "GoalTransformerCore({:?})",
            self.0.dir.display().to_string()
        )
    }
}

/// Registers the Goal Transformer functions and classes.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(goal_subgoal_tokens, m)?)?;
    m.add_class::<GoalTransformerCore>()?;
    m.add(
        "GOAL_MOTIONS",
        MOTIONS.iter().map(|k| k.id()).collect::<Vec<u8>>(),
    )?;
    m.add("GOAL_NO_ACTION", NO_ACTION)?;
    m.add("GOAL_PAD_VERB", PAD_VERB)?;
    m.add("GOAL_PAD_CLASS", PAD_CLASS)?;
    Ok(())
}
