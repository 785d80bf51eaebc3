//! Dataset generation and game replay for `hearth.data` and `hearth generate`.
//!
//! Python owns the files (manifest, checksums, atomic writes); this module turns
//! the Rust generator's output into JSON lines. Generation runs with the GIL
//! released on the generator's own worker threads; its output depends only on
//! the arguments, never on `workers`.

use crate::errors::{self, Kind};
use hearth_env::benchmark::game::{Game, GAME_FORMAT_VERSION};
use hearth_env::benchmark::generate::{
    generate_slots as gen_slots, split_floorplans as floorplans, Dialogs, Rejection, Split,
    SplitConfig, GENERATOR_VERSION,
};
use hearth_env::scene;
use hearth_env::task::{param_names, Task, FAMILIES};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

fn split_arg(name: &str) -> PyResult<Split> {
    name.parse::<Split>()
        .map_err(|e| errors::err(Kind::UnknownSplit, e.to_string()))
}

fn json<T: serde::Serialize>(v: &T) -> PyResult<String> {
    serde_json::to_string(v).map_err(|e| errors::err(Kind::Internal, e.to_string()))
}

fn outcome_name(o: &Result<(), Rejection>) -> &'static str {
    match o {
        Ok(()) => "ok",
        Err(Rejection::Scene(_)) => "scene",
        Err(Rejection::Infeasible) => "infeasible",
        Err(Rejection::Unsolvable) => "unsolvable",
        Err(Rejection::ExpertFailed { .. }) => "expert_failed",
        Err(Rejection::Cut(_)) => "cut",
    }
}

/// Generates slots `start..start+count` of a split; one dict per slot, in order.
#[pyfunction]
#[pyo3(signature = (split, seed, start, count, families = None, expert = "human", workers = 0, dialogs = "standard"))]
#[allow(clippy::too_many_arguments)]
fn generate_slots<'py>(
    py: Python<'py>,
    split: &str,
    seed: u64,
    start: usize,
    count: usize,
    families: Option<Vec<String>>,
    expert: &str,
    workers: usize,
    dialogs: &str,
) -> PyResult<Bound<'py, PyList>> {
    let split = split_arg(split)?;
    if let Some(fs) = &families {
        if fs.is_empty() {
            return Err(errors::err(Kind::InvalidTask, "families is empty"));
        }
        if let Some(bad) = fs.iter().find(|f| !FAMILIES.contains(&f.as_str())) {
            return Err(errors::err(
                Kind::InvalidTask,
                format!("unknown task family {bad:?}: expected one of {FAMILIES:?}"),
            ));
        }
    }
    let shortest = match expert {
        "human" => false,
        "shortest" => true,
        other => {
            return Err(errors::err(
                Kind::InvalidOption,
                format!("unknown expert mode {other:?}: expected \"human\" or \"shortest\""),
            ))
        }
    };
    let dialogs: Dialogs = dialogs
        .parse()
        .map_err(|e: String| errors::err(Kind::InvalidOption, e))?;
    let config = SplitConfig {
        families,
        shortest,
        workers,
        dialogs,
    };
    let slots = py.detach(|| {
        errors::guard("generate_slots", || {
            gen_slots(split, seed, start, count, &config)
        })
    })?;
    let out = PyList::empty(py);
    for s in slots {
        let d = PyDict::new(py);
        d.set_item("index", s.index)?;
        d.set_item("family", &s.family)?;
        let attempts = PyList::empty(py);
        for a in &s.attempts {
            attempts.append((a.floorplan, a.seed, outcome_name(&a.outcome)))?;
        }
        d.set_item("attempts", attempts)?;
        match &s.game {
            Some(g) => {
                d.set_item("game", g.game.to_json())?;
                d.set_item(
                    "room",
                    scene::room_type_of(g.game.floorplan).map(|r| r.name()),
                )?;
                d.set_item("params", g.game.task.params.clone())?;
                d.set_item("ref_len", g.game.actions.len())?;
                let edh = g.edh.iter().map(json).collect::<PyResult<Vec<_>>>()?;
                d.set_item("edh", edh)?;
                d.set_item("tfd", json(&g.tfd)?)?;
                let tatc = hearth_env::benchmark::tatc::TatcInstance::from_tfd(&g.tfd);
                d.set_item("tatc", json(&tatc)?)?;
            }
            None => d.set_item("game", py.None())?,
        }
        out.append(d)?;
    }
    Ok(out)
}

/// Replays a game record (JSON) from its initial state; returns the number of
/// actions and the final state hash, or raises `ReplayError` naming the first
/// divergence.
#[pyfunction]
fn replay_game(py: Python<'_>, game: &str) -> PyResult<(usize, String)> {
    let game = Game::from_json(game)
        .map_err(|e| errors::err(Kind::Dataset, format!("not a game record: {e}")))?;
    let result = py.detach(|| errors::guard("replay_game", || game.replay()))?;
    match result {
        Ok((sim, steps)) => Ok((
            steps.len(),
            hearth_env::benchmark::game::state_hash(sim.world()),
        )),
        Err(e) => Err(errors::err(Kind::Replay, e.to_string())),
    }
}

/// The floorplans a split draws from, ascending.
#[pyfunction]
fn split_floorplans(split: &str) -> PyResult<Vec<u32>> {
    Ok(floorplans(split_arg(split)?))
}

/// The 12 TEACh task families, in TEACh's order.
#[pyfunction]
fn task_families() -> Vec<&'static str> {
    FAMILIES.to_vec()
}

/// The parameter names of a family, in TEACh's order.
#[pyfunction]
fn task_params(family: &str) -> PyResult<Vec<&'static str>> {
    param_names(family).map(|p| p.to_vec()).ok_or_else(|| {
        errors::err(
            Kind::InvalidTask,
            format!("unknown task family {family:?}: expected one of {FAMILIES:?}"),
        )
    })
}

/// The natural-language description of a task, or `InvalidTaskError`.
#[pyfunction]
fn task_description(family: &str, params: Vec<String>) -> PyResult<String> {
    Task::new(family, &params)
        .map(|t| t.description().to_string())
        .map_err(|e| errors::err(Kind::InvalidTask, e.to_string()))
}

/// Adds the functions and versions to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("GAME_FORMAT_VERSION", GAME_FORMAT_VERSION)?;
    m.add("GENERATOR_VERSION", GENERATOR_VERSION)?;
    m.add(
        "SPLITS",
        Split::ALL.iter().map(|s| s.name()).collect::<Vec<_>>(),
    )?;
    m.add_function(wrap_pyfunction!(generate_slots, m)?)?;
    m.add_function(wrap_pyfunction!(replay_game, m)?)?;
    m.add_function(wrap_pyfunction!(split_floorplans, m)?)?;
    m.add_function(wrap_pyfunction!(task_families, m)?)?;
    m.add_function(wrap_pyfunction!(task_params, m)?)?;
    m.add_function(wrap_pyfunction!(task_description, m)?)?;
    Ok(())
}
