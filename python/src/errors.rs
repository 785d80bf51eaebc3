//! The Python exception tree of `hearth._core`, and the one place where core
//! errors and caught panics become Python exceptions.
//!
//! ```text
//! HearthError(Exception)
//! ├── UnknownFloorplanError(HearthError, ValueError)
//! ├── InvalidActionError(HearthError, ValueError)
//! │   └── InvalidPointError(InvalidActionError)
//! ├── InvalidResolutionError(HearthError, ValueError)
//! ├── InvalidSnapshotError(HearthError, ValueError)
//! ├── InvalidSeedError(HearthError, ValueError)
//! ├── InvalidOptionError(HearthError, ValueError)
//! │   └── InvalidTaskError(InvalidOptionError)
//! ├── UnknownSplitError(HearthError, ValueError)
//! ├── DatasetError(HearthError, ValueError)
//! │   └── ReplayError(DatasetError)
//! ├── OracleError(HearthError, LookupError)
//! ├── EpisodeFinishedError(HearthError, RuntimeError)
//! └── InternalError(HearthError, RuntimeError)
//! ```
//!
//! The classes need two bases (so `except ValueError` still works), which
//! `create_exception!` cannot express; they are made once per interpreter with
//! `type(name, bases, dict)` and cached. Invariant: every error raised by this
//! crate is an instance of `HearthError` (argument-parsing `TypeError`s aside).

use hearth_env::episode::{ConfigError, EpisodeError};
use hearth_env::scene::SceneError;
use hearth_env::SimError;
use pyo3::exceptions::{PyException, PyLookupError, PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{PyDict, PyTuple, PyType};
use std::panic::{catch_unwind, AssertUnwindSafe};

/// One class of the exception tree.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// The root of the tree.
    Hearth,
    /// A floorplan id that does not exist.
    UnknownFloorplan,
    /// An action id (or its type) that is not allowed.
    InvalidAction,
    /// An image point outside [0, 1] or not a number.
    InvalidPoint,
    /// A render resolution outside 1..=4096.
    InvalidResolution,
    /// Something that is not a `Snapshot` passed to `restore`.
    InvalidSnapshot,
    /// An episode seed that is not an integer in 0..2**64.
    InvalidSeed,
    /// A bad environment option (reset options, constructor arguments).
    InvalidOption,
    /// A task that cannot be built, or is infeasible or already done where asked.
    InvalidTask,
    /// A split name that does not exist.
    UnknownSplit,
    /// A dataset that is missing, corrupt, edited or of another version.
    Dataset,
    /// A game record that does not replay to its recorded outcome.
    Replay,
    /// An oracle call about an object that does not exist or is not in the room.
    Oracle,
    /// Stepping an episode that is over.
    EpisodeFinished,
    /// A bug: a panic caught inside the simulator.
    Internal,
}

/// Parent in the tree (`None` for the root) and the standard exception it also derives from.
enum Base {
    Std(fn(Python<'_>) -> Bound<'_, PyType>),
    Tree(Kind),
}

struct Spec {
    kind: Kind,
    name: &'static str,
    bases: &'static [Base],
    doc: &'static str,
}

fn exception(py: Python<'_>) -> Bound<'_, PyType> {
    py.get_type::<PyException>()
}
fn value_error(py: Python<'_>) -> Bound<'_, PyType> {
    py.get_type::<PyValueError>()
}
fn lookup_error(py: Python<'_>) -> Bound<'_, PyType> {
    py.get_type::<PyLookupError>()
}
fn runtime_error(py: Python<'_>) -> Bound<'_, PyType> {
    py.get_type::<PyRuntimeError>()
}

/// The tree in creation order: parents before children.
const SPECS: &[Spec] = &[
    Spec {
        kind: Kind::Hearth,
        name: "HearthError",
        bases: &[Base::Std(exception)],
        doc: "Base class of every error raised by hearth.",
    },
    Spec {
        kind: Kind::UnknownFloorplan,
        name: "UnknownFloorplanError",
        bases: &[Base::Tree(Kind::Hearth), Base::Std(value_error)],
        doc: "The floorplan id is not one of the 120 floorplans.",
    },
    Spec {
        kind: Kind::InvalidAction,
        name: "InvalidActionError",
        bases: &[Base::Tree(Kind::Hearth), Base::Std(value_error)],
        doc: "The action id is not an integer in 0..=17.",
    },
    Spec {
        kind: Kind::InvalidPoint,
        name: "InvalidPointError",
        bases: &[Base::Tree(Kind::InvalidAction)],
        doc: "The image point is not a pair of finite numbers in [0, 1].",
    },
    Spec {
        kind: Kind::InvalidResolution,
        name: "InvalidResolutionError",
        bases: &[Base::Tree(Kind::Hearth), Base::Std(value_error)],
        doc: "The render width or height is outside 1..=4096.",
    },
    Spec {
        kind: Kind::InvalidSnapshot,
        name: "InvalidSnapshotError",
        bases: &[Base::Tree(Kind::Hearth), Base::Std(value_error)],
        doc: "Sim.restore() was given something that is not a Snapshot.",
    },
    Spec {
        kind: Kind::InvalidSeed,
        name: "InvalidSeedError",
        bases: &[Base::Tree(Kind::Hearth), Base::Std(value_error)],
        doc: "The episode seed is not an integer in 0..2**64.",
    },
    Spec {
        kind: Kind::InvalidOption,
        name: "InvalidOptionError",
        bases: &[Base::Tree(Kind::Hearth), Base::Std(value_error)],
        doc: "An environment option (reset option or constructor argument) is not allowed.",
    },
    Spec {
        kind: Kind::InvalidTask,
        name: "InvalidTaskError",
        bases: &[Base::Tree(Kind::InvalidOption)],
        doc: "The task cannot be built (unknown family, wrong parameters) or played where asked.",
    },
    Spec {
        kind: Kind::UnknownSplit,
        name: "UnknownSplitError",
        bases: &[Base::Tree(Kind::Hearth), Base::Std(value_error)],
        doc: "The split is not one of train, valid_seen, valid_unseen, test_seen, test_unseen.",
    },
    Spec {
        kind: Kind::Dataset,
        name: "DatasetError",
        bases: &[Base::Tree(Kind::Hearth), Base::Std(value_error)],
        doc: "A dataset file is missing, truncated, edited or of another version.",
    },
    Spec {
        kind: Kind::Replay,
        name: "ReplayError",
        bases: &[Base::Tree(Kind::Dataset)],
        doc: "A game record does not replay to its recorded outcomes and final state.",
    },
    Spec {
        kind: Kind::Oracle,
        name: "OracleError",
        bases: &[Base::Tree(Kind::Hearth), Base::Std(lookup_error)],
        doc: "A commander oracle call named an object or type that is not in the room.",
    },
    Spec {
        kind: Kind::EpisodeFinished,
        name: "EpisodeFinishedError",
        bases: &[Base::Tree(Kind::Hearth), Base::Std(runtime_error)],
        doc: "The episode is over (Stop, 1000 steps or 30 failures); create a new Sim.",
    },
    Spec {
        kind: Kind::Internal,
        name: "InternalError",
        bases: &[Base::Tree(Kind::Hearth), Base::Std(runtime_error)],
        doc: "A bug inside the simulator (a caught Rust panic). Please report it.",
    },
];

static TYPES: PyOnceLock<Vec<Py<PyType>>> = PyOnceLock::new();

fn types(py: Python<'_>) -> PyResult<&Vec<Py<PyType>>> {
    TYPES.get_or_try_init(py, || {
        let builtin_type = py.get_type::<PyType>();
        let mut made: Vec<Py<PyType>> = Vec::with_capacity(SPECS.len());
        for spec in SPECS {
            let bases: Vec<Bound<'_, PyType>> = spec
                .bases
                .iter()
                .map(|b| match b {
                    Base::Std(f) => f(py),
                    // Parents come earlier in SPECS, so their index is already in `made`.
                    Base::Tree(k) => made[index(*k)].bind(py).clone(),
                })
                .collect();
            let dict = PyDict::new(py);
            dict.set_item("__module__", "hearth._core")?;
            dict.set_item("__doc__", spec.doc)?;
            let ty = builtin_type.call1((spec.name, PyTuple::new(py, bases)?, dict))?;
            made.push(ty.cast_into::<PyType>()?.unbind());
        }
        Ok(made)
    })
}

fn index(kind: Kind) -> usize {
    // Every Kind has exactly one entry in SPECS (checked by the Python tests that
    // import every class), so the fallback is never taken.
    SPECS.iter().position(|s| s.kind == kind).unwrap_or(0)
}

/// The Python class of `kind`.
pub fn class(py: Python<'_>, kind: Kind) -> PyResult<Bound<'_, PyType>> {
    Ok(types(py)?[index(kind)].bind(py).clone())
}

/// A new exception of class `kind` with a message.
pub fn err(kind: Kind, msg: impl Into<String>) -> PyErr {
    let msg = msg.into();
    Python::attach(|py| match class(py, kind) {
        Ok(ty) => PyErr::from_type(ty, msg),
        Err(e) => e,
    })
}

/// Adds every class to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    for spec in SPECS {
        m.add(spec.name, class(m.py(), spec.kind)?)?;
    }
    Ok(())
}

/// The single mapping of core errors to the Python tree.
pub fn sim_error(e: SimError) -> PyErr {
    let kind = match &e {
        SimError::Scene(SceneError::UnknownFloorplan(_)) => Kind::UnknownFloorplan,
        SimError::UnknownAction(_) => Kind::InvalidAction,
        SimError::InvalidPoint(..) => Kind::InvalidPoint,
        SimError::InvalidResolution(..) => Kind::InvalidResolution,
    };
    err(kind, e.to_string())
}

/// Maps a refused environment config.
pub fn config_error(e: ConfigError) -> PyErr {
    let kind = match &e {
        ConfigError::Resolution(..) => Kind::InvalidResolution,
        ConfigError::Floorplan(_) => Kind::UnknownFloorplan,
        _ => Kind::InvalidOption,
    };
    err(kind, e.to_string())
}

/// Maps an episode error.
pub fn episode_error(e: EpisodeError) -> PyErr {
    match e {
        EpisodeError::Config(c) => config_error(c),
        EpisodeError::Action(a) => sim_error(a),
        EpisodeError::Floorplan(m) => err(Kind::UnknownFloorplan, m),
        EpisodeError::Task(m) => err(Kind::InvalidTask, m),
        EpisodeError::Finished(m) => err(Kind::EpisodeFinished, m),
        e @ EpisodeError::History(..) => err(Kind::Replay, e.to_string()),
        e @ EpisodeError::Threads(..) => err(Kind::Internal, e.to_string()),
        e @ (EpisodeError::Option(_) | EpisodeError::WrongGame { .. }) => {
            err(Kind::InvalidOption, e.to_string())
        }
    }
}

/// Runs `f`, turning a panic into `InternalError` so that it never aborts Python.
pub fn guard<T>(what: &str, f: impl FnOnce() -> T) -> PyResult<T> {
    catch_unwind(AssertUnwindSafe(f)).map_err(|payload| {
        let detail = payload
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| payload.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "unknown panic".to_string());
        err(
            Kind::Internal,
            format!(
                "internal error in {what}: {detail} (this is a bug in hearth; please report it)"
            ),
        )
    })
}

/// A learned module that will not load: a `DatasetError` when it was trained on
/// another dataset, an `InvalidOptionError` otherwise.
pub fn model_err(e: String) -> PyErr {
    let kind = if e.contains("trained on dataset") {
        Kind::Dataset
    } else {
        Kind::InvalidOption
    };
    err(kind, e)
}
