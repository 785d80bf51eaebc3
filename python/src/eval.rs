//! The evaluator for `hearth eval`: runs an agent on benchmark instances in Rust
//! (GIL released, worker threads) and returns one JSON record per instance, and
//! aggregates records into TEACh's split metrics.

use crate::errors::{self, Kind};
use hearth_agents::eval::planning::score_by_family;
use hearth_agents::eval::{
    evaluate_many_with, EvalRecord, ExpertAgent, IdealExecutor, InfoLevel, Instance, JarvisAgent,
    RandomAgent, ABLATIONS,
};
use hearth_agents::eval::{human_dialogs, human_instance};
use hearth_agents::planner::{Lexicon, Planner};
use hearth_env::benchmark::edh::{EdhInstance, TfdInstance};
use hearth_env::benchmark::game::Game;
use hearth_env::benchmark::tatc::TatcInstance;
use hearth_env::subgoal::Subgoal;
use hearth_env::task::SplitMetrics;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::collections::BTreeMap;

/// The agents `evaluate` can run.
pub const AGENTS: [&str; 3] = ["jarvis", "expert", "random"];
/// JARVIS's ablations: its own switches plus the language planner with an ideal executor.
pub const JARVIS_ABLATIONS: [&str; 5] = [
    "ideal_executor",
    ABLATIONS[0],
    ABLATIONS[1],
    ABLATIONS[2],
    ABLATIONS[3],
];
/// The benchmarks.
pub const BENCHMARKS: [&str; 3] = ["edh", "tfd", "tatc"];

fn parse<T: serde::de::DeserializeOwned>(what: &str, s: &str) -> PyResult<T> {
    serde_json::from_str(s)
        .map_err(|e| errors::err(Kind::Dataset, format!("bad {what} record: {e}")))
}

/// The benchmark instance of a JSON record of `benchmark`; an EDH record's game
/// record comes from `game(game id)`.
pub fn instance_of<'a>(
    benchmark: &str,
    record: &str,
    game: impl FnOnce(&str) -> Option<&'a str>,
) -> PyResult<Instance> {
    match benchmark {
        "edh" => {
            let i: EdhInstance = parse("EDH", record)?;
            let g = game(&i.game).ok_or_else(|| {
                errors::err(
                    Kind::Dataset,
                    format!("{}: its game {} is not given", i.id, i.game),
                )
            })?;
            let g: Game = parse("game", g)?;
            Ok(Instance::Edh(Box::new(i), Box::new(g)))
        }
        "tfd" => Ok(Instance::Tfd(Box::new(parse::<TfdInstance>(
            "TfD", record,
        )?))),
        "tatc" => Ok(Instance::Tatc(Box::new(parse::<TatcInstance>(
            "TATC", record,
        )?))),
        other => Err(errors::err(
            Kind::InvalidOption,
            format!("unknown benchmark {other:?}: expected one of {BENCHMARKS:?}"),
        )),
    }
}

fn instances(
    benchmark: &str,
    records: &[String],
    games: &BTreeMap<String, String>,
) -> PyResult<Vec<Instance>> {
    records
        .iter()
        .map(|r| instance_of(benchmark, r, |id| games.get(id).map(String::as_str)))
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
#[pyo3(signature = (benchmark, records, agent, games = None, seed = 0, workers = 0, commander = "full", ablation = None))]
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
    ablation: Option<&str>,
) -> PyResult<Vec<String>> {
    if let Some(a) = ablation {
        if agent != "jarvis" || !JARVIS_ABLATIONS.contains(&a) {
            return Err(errors::err(
                Kind::InvalidOption,
                format!("agent {agent:?} has no ablation {a:?}: jarvis has {JARVIS_ABLATIONS:?}"),
            ));
        }
    }
    let level = InfoLevel::from_name(commander).ok_or_else(|| {
        errors::err(
            Kind::InvalidOption,
            format!(
                "unknown commander information level {commander:?}: expected one of {:?}",
                InfoLevel::ALL.map(|l| l.name())
            ),
        )
    })?;
    if !AGENTS.contains(&agent) {
        return Err(errors::err(
            Kind::InvalidOption,
            format!("unknown agent {agent:?}: expected one of {AGENTS:?}"),
        ));
    }
    let inst = instances(benchmark, &records, &games.unwrap_or_default())?;
    // Per-instance seeds from the ids: a record never depends on batching.
    let seeds: Vec<u64> = inst.iter().map(|i| id_seed(i.id()) ^ seed).collect();
    let out = py.detach(|| {
        errors::guard("evaluate", || match (agent, ablation) {
            ("expert", _) => evaluate_many_with(&inst, workers, level, |_| ExpertAgent::new()),
            ("random", _) => {
                evaluate_many_with(&inst, workers, level, |k| RandomAgent::new(seeds[k]))
            }
            (_, Some("ideal_executor")) => {
                let plan = |d: &[hearth_env::dialog::Utterance],
                            h: &[hearth_env::subgoal::Subgoal]| {
                    Lexicon.plan(d, h)
                };
                evaluate_many_with(&inst, workers, level, |_| {
                    IdealExecutor::new("jarvis (ideal_executor)", &plan)
                })
            }
            (_, a) => evaluate_many_with(&inst, workers, level, |k| {
                // The ablation name was checked above.
                JarvisAgent::new(a, seeds[k]).unwrap_or_else(|| unreachable!())
            }),
        })
    })?;
    out.iter()
        .map(|r| serde_json::to_string(r).map_err(|e| errors::err(Kind::Internal, e.to_string())))
        .collect()
}

/// The TfD instances of the hand-written human-style dialogs (JSON), in fixture order.
#[pyfunction]
fn human_tfd_instances(py: Python<'_>) -> PyResult<Vec<String>> {
    let out = py.detach(|| {
        errors::guard("human_tfd_instances", || -> Result<Vec<String>, String> {
            let ds = human_dialogs()?;
            ds.iter()
                .enumerate()
                .map(|(k, d)| {
                    let t = human_instance(k, d)?;
                    serde_json::to_string(&t).map_err(|e| e.to_string())
                })
                .collect()
        })
    })?;
    out.map_err(|e| errors::err(Kind::Dataset, e))
}

/// The lexicon planner's predicted future subgoals against the instances' ground
/// truth: per family (and "all"), exact-match and edit-distance accuracy, with and
/// without Navigate subgoals.
#[pyfunction]
fn planner_quality<'py>(
    py: Python<'py>,
    benchmark: &str,
    records: Vec<String>,
) -> PyResult<Bound<'py, PyDict>> {
    let items: Vec<(String, Vec<Subgoal>, Vec<Subgoal>)> = match benchmark {
        "edh" => records
            .iter()
            .map(|r| {
                let i: EdhInstance = parse("EDH", r)?;
                let pred = Lexicon.plan(&i.dialog_history, &i.history_subgoals);
                Ok((i.task.family, pred, i.future_subgoals))
            })
            .collect::<PyResult<_>>()?,
        "tfd" => records
            .iter()
            .map(|r| {
                let i: TfdInstance = parse("TfD", r)?;
                let pred = Lexicon.plan(&i.dialog, &[]);
                Ok((i.task.family, pred, i.future_subgoals))
            })
            .collect::<PyResult<_>>()?,
        other => {
            return Err(errors::err(
                Kind::InvalidOption,
                format!("planner quality is measured on edh or tfd, not {other:?}"),
            ))
        }
    };
    let scores = score_by_family(
        items
            .iter()
            .map(|(f, p, t)| (f.as_str(), p.clone(), t.as_slice())),
    );
    let d = PyDict::new(py);
    for (fam, s) in scores {
        let e = PyDict::new(py);
        e.set_item("n", s.n)?;
        e.set_item("exact", s.exact_rate())?;
        e.set_item("edit", s.edit_rate())?;
        e.set_item("exact_no_nav", s.exact_rate_interactions())?;
        e.set_item("edit_no_nav", s.edit_rate_interactions())?;
        d.set_item(fam, e)?;
    }
    Ok(d)
}

/// SR, GC, TLW-SR, TLW-GC, n and crashed of a list of JSON records (docs/teach-rules.md section 6).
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
    d.set_item("crashed", m.crashed)?;
    Ok(d)
}

/// Adds the evaluator to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("EVAL_AGENTS", AGENTS.to_vec())?;
    m.add("JARVIS_ABLATIONS", JARVIS_ABLATIONS.to_vec())?;
    m.add(
        "COMMANDER_LEVELS",
        InfoLevel::ALL.map(|l| l.name()).to_vec(),
    )?;
    m.add_function(wrap_pyfunction!(evaluate, m)?)?;
    m.add_function(wrap_pyfunction!(split_metrics, m)?)?;
    m.add_function(wrap_pyfunction!(human_tfd_instances, m)?)?;
    m.add_function(wrap_pyfunction!(planner_quality, m)?)?;
    Ok(())
}
