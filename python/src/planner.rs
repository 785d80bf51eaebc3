//! The learned language planner from Python: the tokenisation training uses
//! (`PlannerVocab`, `planner_source_tokens`), loading ONNX Runtime
//! (`set_onnx_runtime`), and a loaded planner (`PlannerCore`) for planning and
//! for checking the exported network against PyTorch.

use crate::agents::{object_type, speaker};
use crate::errors::{self, Kind};
use hearth_agents::planner::learned::{
    self, parse_subgoal_token, subgoal_token, LearnedPlanner, Memory, Vocab,
};
use hearth_env::dialog::Utterance;
use hearth_env::subgoal::Subgoal;
use pyo3::prelude::*;
use std::path::PathBuf;
use std::sync::Arc;

/// `[(a, b)]` from Python: (speaker, text) turns or (verb, class) subgoals.
type Pairs = Vec<(String, String)>;

/// `[(speaker, text)]` as utterances.
pub fn utterances(dialog: Vec<(String, String)>) -> PyResult<Vec<Utterance>> {
    dialog
        .into_iter()
        .map(|(s, text)| {
            Ok(Utterance {
                speaker: speaker(&s)?,
                text,
                at: 0,
            })
        })
        .collect()
}

/// `[(verb, class)]` as subgoals.
pub fn subgoals(items: Vec<(String, String)>) -> PyResult<Vec<Subgoal>> {
    items
        .into_iter()
        .map(|(v, c)| {
            let class = object_type(&c, "a subgoal")?;
            let token = format!("{v}:{}", class.name());
            parse_subgoal_token(&token).ok_or_else(|| {
                errors::err(
                    Kind::InvalidOption,
                    format!(
                        "unknown subgoal verb {v:?}: expected one of Navigate, Pickup, Place, \
                         Open, Close, ToggleOn, ToggleOff, Slice, Pour"
                    ),
                )
            })
        })
        .collect()
}

fn pairs(gs: &[Subgoal]) -> Vec<(String, String)> {
    gs.iter()
        .map(|g| {
            let t = subgoal_token(g);
            let (v, c) = t.split_once(':').unwrap_or(("", ""));
            (v.to_string(), c.to_string())
        })
        .collect()
}

/// The source tokens of a dialog and a history (words, speaker marks, the
/// history's interactions as `Verb:Class`).
#[pyfunction]
#[pyo3(signature = (dialog, history = Vec::new(), canonical = false))]
fn planner_source_tokens(
    dialog: Vec<(String, String)>,
    history: Vec<(String, String)>,
    canonical: bool,
) -> PyResult<Vec<String>> {
    Ok(learned::source_tokens(
        &utterances(dialog)?,
        &subgoals(history)?,
        canonical,
    ))
}

/// The planner's words of one text.
#[pyfunction]
fn planner_words(text: &str) -> Vec<String> {
    learned::words(text)
}

/// Loads ONNX Runtime from its shared library; the first call wins.
#[pyfunction]
fn set_onnx_runtime(path: PathBuf) -> PyResult<()> {
    learned::set_runtime_library(&path).map_err(|e| errors::err(Kind::InvalidOption, e))
}

/// A source vocabulary.
#[pyclass(name = "PlannerVocab", module = "hearth._core", frozen)]
pub struct PlannerVocab(Vocab);

#[pymethods]
impl PlannerVocab {
    /// `PlannerVocab(words)`: the source specials first, then words.
    #[new]
    fn new(words: Vec<String>) -> PyResult<Self> {
        Vocab::new(words)
            .map(PlannerVocab)
            .map_err(|e| errors::err(Kind::InvalidOption, e))
    }

    fn __len__(&self) -> usize {
        self.0.len()
    }

    /// The id of a token (nearest word for a misspelling, else `<unk>`).
    fn id(&self, token: &str) -> i64 {
        self.0.id(token)
    }

    /// Source ids of many (dialog, history) pairs, each at most `max_len`; with
    /// `canonical`, object mentions read as type tokens.
    #[pyo3(signature = (items, max_len, canonical = false))]
    fn ids_many(
        &self,
        py: Python<'_>,
        items: Vec<(Pairs, Pairs)>,
        max_len: usize,
        canonical: bool,
    ) -> PyResult<Vec<Vec<i64>>> {
        let parsed = items
            .into_iter()
            .map(|(d, h)| Ok((utterances(d)?, subgoals(h)?)))
            .collect::<PyResult<Vec<_>>>()?;
        Ok(py.detach(|| {
            parsed
                .iter()
                .map(|(d, h)| self.0.source_ids(d, h, max_len, canonical))
                .collect()
        }))
    }
}

/// A trained planner loaded from its directory.
#[pyclass(name = "PlannerCore", module = "hearth._core", frozen)]
pub struct PlannerCore(pub Arc<LearnedPlanner>);

/// Loads a planner directory, as a HearthError naming what is wrong.
pub fn load_planner(dir: PathBuf, dataset_sha256: Option<&str>) -> PyResult<Arc<LearnedPlanner>> {
    LearnedPlanner::load(&dir, dataset_sha256).map_err(errors::model_err)
}

#[pymethods]
impl PlannerCore {
    /// `PlannerCore(dir, dataset_sha256=None)`; with a digest, refuses a planner
    /// trained on another dataset.
    #[new]
    #[pyo3(signature = (dir, dataset_sha256 = None))]
    fn new(dir: PathBuf, dataset_sha256: Option<&str>) -> PyResult<Self> {
        load_planner(dir, dataset_sha256).map(PlannerCore)
    }

    /// The benchmark it was trained for.
    #[getter]
    fn benchmark(&self) -> String {
        self.0.manifest.benchmark.clone()
    }

    /// Future subgoals `[(verb, class)]` of a dialog `[(speaker, text)]` and the
    /// subgoals already done.
    #[pyo3(signature = (dialog, history = Vec::new()))]
    fn plan(
        &self,
        py: Python<'_>,
        dialog: Vec<(String, String)>,
        history: Vec<(String, String)>,
    ) -> PyResult<Vec<(String, String)>> {
        let (d, h) = (utterances(dialog)?, subgoals(history)?);
        let out = py.detach(|| self.0.try_plan(&d, &h));
        out.map(|g| pairs(&g))
            .map_err(|e| errors::err(Kind::Internal, e))
    }

    /// The output tokens it decodes (subgoal tokens, or a task's `F:` / `P:` tokens).
    #[pyo3(signature = (dialog, history = Vec::new()))]
    fn decode(
        &self,
        py: Python<'_>,
        dialog: Vec<(String, String)>,
        history: Vec<(String, String)>,
    ) -> PyResult<Vec<String>> {
        let (d, h) = (utterances(dialog)?, subgoals(history)?);
        py.detach(|| self.0.decode(&d, &h))
            .map_err(|e| errors::err(Kind::Internal, e))
    }

    /// What it emits: "subgoals" or "task".
    #[getter]
    fn output(&self) -> String {
        self.0.manifest.output.clone()
    }

    /// The source ids it reads.
    #[pyo3(signature = (dialog, history = Vec::new()))]
    fn source_ids(
        &self,
        dialog: Vec<(String, String)>,
        history: Vec<(String, String)>,
    ) -> PyResult<Vec<i64>> {
        Ok(self.0.source_ids(&utterances(dialog)?, &subgoals(history)?))
    }

    /// The encoder on source ids: (memory [S * D] flat, S, D, hidden [H]).
    fn encode(&self, src: Vec<i64>) -> PyResult<(Vec<f32>, usize, usize, Vec<f32>)> {
        let (m, h) = self
            .0
            .encode(&src)
            .map_err(|e| errors::err(Kind::Internal, e))?;
        Ok((m.data, m.len, m.dim, h))
    }

    /// One decoder step: (log-probabilities [B * V] flat, hidden [B * H] flat).
    fn step(
        &self,
        memory: Vec<f32>,
        len: usize,
        dim: usize,
        prev: Vec<i64>,
        hidden: Vec<f32>,
    ) -> PyResult<(Vec<f32>, Vec<f32>)> {
        let m = Memory {
            data: memory,
            len,
            dim,
        };
        self.0
            .step(&m, &prev, &hidden)
            .map_err(|e| errors::err(Kind::Internal, e))
    }
}

/// Adds the planner's functions and classes to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("PLANNER_SOURCE_SPECIALS", learned::SOURCE_SPECIALS.to_vec())?;
    m.add("PLANNER_TARGET_SPECIALS", learned::TARGET_SPECIALS.to_vec())?;
    m.add_function(wrap_pyfunction!(planner_source_tokens, m)?)?;
    m.add_function(wrap_pyfunction!(planner_words, m)?)?;
    m.add_function(wrap_pyfunction!(set_onnx_runtime, m)?)?;
    m.add_class::<PlannerVocab>()?;
    m.add_class::<PlannerCore>()?;
    Ok(())
}
