//! The evaluator for `hearth eval`: runs an agent on benchmark instances in Rust
//! (GIL released, worker threads) and returns one JSON record per instance, and
//! aggregates records into TEACh's split metrics.

use crate::errors::{self, Kind};
use hearth_agents::eval::{
    evaluate_many_with, EvalRecord, ExpertAgent, InfoLevel, Instance, RandomAgent,
};
use hearth_env::benchmark::edh::{EdhInstance, TfdInstance};
use hearth_env::benchmark::game::Game;
use hearth_env::benchmark::tatc::TatcInstance;
use hearth_env::task::SplitMetrics;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::collections::BTreeMap;

/// The agents `evaluate` can run.
pub const AGENTS: [&str; 2] = ["expert", "random"];
/// The benchmarks.
pub const BENCHMARKS: [&str; 3] = ["edh", "tfd", "tatc"];

fn parse<T: serde::de::DeserializeOwned>(what: &str, s: &str) -> PyResult<T> {
    serde_json::from_str(s)
        .map_err(|e| errors::err(Kind::Dataset, format!("bad {what} record: {e}")))
}

fn instances(
    benchmark: &str,
    records: &[String],
    games: &BTreeMap<String, String>,
) -> PyResult<Vec<Instance>> {
    records
        .iter()
        .map(|r| match benchmark {
            "edh" => {
                let i: EdhInstance = parse("EDH", r)?;
                let g = games.get(&i.game).ok_or_else(|| {
                    errors::err(
                        Kind::Dataset,
                        format!("{}: its game {} is not given", i.id, i.game),
                    )
                })?;
                let g: Game = parse("game", g)?;
                Ok(Instance::Edh(Box::new(i), Box::new(g)))
            }
            "tfd" => Ok(Instance::Tfd(Box::new(parse::<TfdInstance>("TfD", r)?))),
            "tatc" => Ok(Instance::Tatc(Box::new(parse::<TatcInstance>("TATC", r)?))),
            other => Err(pyo3::exceptions::PyValueError::new_err(format!(
                "unknown benchmark {other:?}: expected one of {BENCHMARKS:?}"
            ))),
        })
        .collect()
}

/// FNV-1a of an instance id.
fn id_seed(id: &str) -> u64 {
    id.bytes().fold(0xcbf2_9ce4_8422_2325, |h, b| {
        (h ^ b as u64).wrapping_mul(0x0100_0000_01b3)
    })
}

/// Evaluates `agent` on instance records (JSON lines of `benchmark`); EDH
/// instances need their games (`games`: id -> JSON). Returns JSON records in order.
#[pyfunction]
#[pyo3(signature = (benchmark, records, agent, games = None, seed = 0, workers = 0, commander = "full"))]
#[allow(clippy::too_many_arguments)]
fn evaluate(
    py: Python<'_>,
    benchmark: &str,
    records: Vec<String>,
    agent: &str,
    games: Option<BTreeMap<String, String>>,
    seed: u64,
    workers: usize,
    commander: &str,
) -> PyResult<Vec<String>> {
    let level = InfoLevel::from_name(commander).ok_or_else(|| {
        pyo3::exceptions::PyValueError::new_err(format!(
            "unknown commander information level {commander:?}: expected one of {:?}",
            InfoLevel::ALL.map(|l| l.name())
        ))
    })?;
    if !AGENTS.contains(&agent) {
        return Err(pyo3::exceptions::PyValueError::new_err(format!(
            "unknown agent {agent:?}: expected one of {AGENTS:?}"
        )));
    }
    let inst = instances(benchmark, &records, &games.unwrap_or_default())?;
    // Per-instance seeds from the ids: a record never depends on batching.
    let seeds: Vec<u64> = inst.iter().map(|i| id_seed(i.id()) ^ seed).collect();
    let out = py.detach(|| {
        errors::guard("evaluate", || match agent {
            "expert" => evaluate_many_with(&inst, workers, level, |_| ExpertAgent::new()),
            _ => evaluate_many_with(&inst, workers, level, |k| RandomAgent::new(seeds[k])),
        })
    })?;
    out.iter()
        .map(|r| serde_json::to_string(r).map_err(|e| errors::err(Kind::Internal, e.to_string())))
        .collect()
}

/// SR, GC, TLW-SR, TLW-GC and n of a list of JSON records (TEACH_FACTS 5).
#[pyfunction]
fn split_metrics<'py>(py: Python<'py>, records: Vec<String>) -> PyResult<Bound<'py, PyDict>> {
    let rs = records
        .iter()
        .map(|r| parse::<EvalRecord>("evaluation", r).map(|r| r.result()))
        .collect::<PyResult<Vec<_>>>()?;
    let m = SplitMetrics::from_results(&rs);
    let d = PyDict::new(py);
    d.set_item("sr", m.sr)?;
    d.set_item("gc", m.gc)?;
    d.set_item("tlw_sr", m.tlw_sr)?;
    d.set_item("tlw_gc", m.tlw_gc)?;
    d.set_item("n", m.n)?;
    Ok(d)
}

/// Adds the evaluator to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("EVAL_AGENTS", AGENTS.to_vec())?;
    m.add(
        "COMMANDER_LEVELS",
        InfoLevel::ALL.map(|l| l.name()).to_vec(),
    )?;
    m.add_function(wrap_pyfunction!(evaluate, m)?)?;
    m.add_function(wrap_pyfunction!(split_metrics, m)?)?;
    Ok(())
}
