//! The built-in TATC commander from Python (`hearth.tatc.OracleCommander`): the
//! evaluator's own commander, acting on a running TATC env's episode through
//! the oracle calls and the follower's view, at an information level.

use crate::env::EnvCore;
use crate::errors::{self, Kind};
use hearth_agents::commander::{Commander, InfoLevel, MessageKind, Question};
use hearth_env::task::Task;
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// The built-in commander of one TATC episode.
#[pyclass(name = "CommanderCore", module = "hearth._core", unsendable)]
pub struct CommanderCore {
    c: Commander,
}

fn kind_name(k: MessageKind) -> &'static str {
    match k {
        MessageKind::Task => "task",
        MessageKind::Step => "step",
        MessageKind::Answer => "answer",
        MessageKind::Correction => "correction",
        MessageKind::Done => "done",
    }
}

#[pymethods]
impl CommanderCore {
    /// `CommanderCore(family, params, level)`: a commander for the task at
    /// information level `level` ("full", "no_segmentation", "no_location").
    #[new]
    fn new(family: &str, params: Vec<String>, level: &str) -> PyResult<CommanderCore> {
        let task = Task::new(family, &params)
            .map_err(|e| errors::err(Kind::InvalidTask, e.to_string()))?;
        let level = InfoLevel::from_name(level).ok_or_else(|| {
            errors::err(
                Kind::InvalidOption,
                format!(
                    "unknown commander information level {level:?}: expected one of {:?}",
                    InfoLevel::ALL.map(|l| l.name())
                ),
            )
        })?;
        Ok(CommanderCore {
            c: Commander::new(task, level),
        })
    }

    /// The follower said `text`; returns the question understood ("next",
    /// "where") or None.
    fn hear(&mut self, text: &str) -> Option<&'static str> {
        self.c.hear(text).map(|q| match q {
            Question::Next => "next",
            Question::Where(_) => "where",
        })
    }

    /// One commander turn on the running episode of `core` (an env's
    /// `unwrapped.core`): None, or `{"text", "kind", "hint"}` where `hint` is None
    /// or `{"requested", "object_type", "ahead", "left", "hotspots"}`.
    fn act<'py>(
        &mut self,
        py: Python<'py>,
        core: PyRef<'py, EnvCore>,
    ) -> PyResult<Option<Bound<'py, PyDict>>> {
        let sim = core.sim()?;
        let last = core.last_result()?;
        let m = errors::guard("commander", || self.c.act(sim, last))?;
        let Some(m) = m else { return Ok(None) };
        let d = PyDict::new(py);
        d.set_item("text", &m.text)?;
        d.set_item("kind", kind_name(m.kind))?;
        match &m.hint {
            Some(h) => {
                let x = PyDict::new(py);
                x.set_item("requested", h.requested.name())?;
                x.set_item("object_type", h.object_type.name())?;
                x.set_item("ahead", h.ahead)?;
                x.set_item("left", h.left)?;
                x.set_item(
                    "hotspots",
                    h.hotspots.iter().map(|p| (p[0], p[1])).collect::<Vec<_>>(),
                )?;
                d.set_item("hint", x)?;
            }
            None => d.set_item("hint", py.None())?,
        }
        Ok(Some(d))
    }
}
