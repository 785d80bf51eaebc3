//! The evaluator for `hearth eval`: runs an agent on benchmark instances in Rust
//! (GIL released, worker threads) and returns one JSON record per instance, and
//! aggregates records into TEACh's split metrics.

use crate::errors::{self, Kind};
use crate::explorer::load_goal_transformer;
use crate::perception::{load_perception, perception_learn};
use crate::planner::load_planner;
use hearth_agents::eval::planning::score_by_family;
use hearth_agents::eval::PlanFn;
use hearth_agents::eval::{
    evaluate_many_with, EvalAgent, EvalRecord, EvalRun, ExpertAgent, IdealExecutor, InfoLevel,
    Inspect, Instance, JarvisAgent, Message, RandomAgent, ABLATIONS,
};
use hearth_agents::eval::{human_dialogs, human_instance_with};
use hearth_agents::jarvis::{ExplorerKind, PerceptionKind, PlannerKind};
use hearth_env::benchmark::edh::{EdhInstance, TfdInstance};
use hearth_env::benchmark::game::Game;
use hearth_env::benchmark::tatc::TatcInstance;
use hearth_env::dialog::Utterance;
use hearth_env::episode::{EnvConfig, ObsKeys};
use hearth_env::render;
use hearth_env::subgoal::Subgoal;
use hearth_env::task::SplitMetrics;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use std::collections::BTreeMap;
use std::path::PathBuf;
use std::sync::Arc;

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

/// An agent of `hearth eval`, checked and with its learned modules loaded; it
/// makes a fresh agent per instance.
struct AgentChoice {
    agent: String,
    ablation: Option<String>,
    planner: PlannerKind,
    perception: PerceptionKind,
    explorer: Option<ExplorerKind>,
}

/// What an agent is made of: its name, ablation and learned modules' folders.
struct AgentSpec<'a> {
    agent: &'a str,
    ablation: Option<&'a str>,
    planner: Option<PathBuf>,
    perception: Option<PathBuf>,
    perception_mode: &'a str,
    explorer: Option<PathBuf>,
    dataset_sha256: Option<&'a str>,
}

impl AgentChoice {
    fn new(spec: AgentSpec<'_>) -> PyResult<AgentChoice> {
        let AgentSpec {
            agent,
            ablation,
            planner,
            perception,
            perception_mode,
            explorer,
            dataset_sha256,
        } = spec;
        if explorer.is_some()
            && (agent != "jarvis"
                || matches!(ablation, Some("ideal_executor") | Some("no_exploration")))
        {
            return Err(errors::err(
                Kind::InvalidOption,
                format!(
                    "agent {agent:?}{} has no explorer to replace: only jarvis takes a Goal \
                     Transformer (and not in the ideal_executor or no_exploration ablations)",
                    ablation.map(|a| format!(" ({a})")).unwrap_or_default()
                ),
            ));
        }
        let exploring = match explorer {
            Some(dir) => Some(ExplorerKind::GoalTransformer(load_goal_transformer(
                dir,
                dataset_sha256,
            )?)),
            None => None,
        };
        if perception.is_some() && (agent != "jarvis" || ablation == Some("ideal_executor")) {
            return Err(errors::err(
                Kind::InvalidOption,
                format!(
                    "agent {agent:?}{} does not perceive: only jarvis takes a perception model",
                    ablation.map(|a| format!(" ({a})")).unwrap_or_default()
                ),
            ));
        }
        let seeing = match perception {
            Some(dir) => PerceptionKind::Learned(
                load_perception(dir, dataset_sha256)?,
                perception_learn(perception_mode)?,
            ),
            None => PerceptionKind::Oracle,
        };
        if planner.is_some() && agent != "jarvis" {
            return Err(errors::err(
                Kind::InvalidOption,
                format!("agent {agent:?} has no language planner: only jarvis takes one"),
            ));
        }
        let kind = match planner {
            Some(dir) => PlannerKind::Learned(load_planner(dir, dataset_sha256)?),
            None => PlannerKind::Lexicon,
        };
        if let Some(a) = ablation {
            if agent != "jarvis" || !JARVIS_ABLATIONS.contains(&a) {
                return Err(errors::err(
                    Kind::InvalidOption,
                    format!(
                        "agent {agent:?} has no ablation {a:?}: jarvis has {JARVIS_ABLATIONS:?}"
                    ),
                ));
            }
        }
        if !AGENTS.contains(&agent) {
            return Err(errors::err(
                Kind::InvalidOption,
                format!("unknown agent {agent:?}: expected one of {AGENTS:?}"),
            ));
        }
        Ok(AgentChoice {
            agent: agent.to_string(),
            ablation: ablation.map(str::to_string),
            planner: kind,
            perception: seeing,
            explorer: exploring,
        })
    }

    /// A fresh agent for an instance whose seed is `seed`.
    fn make(&self, seed: u64) -> Box<dyn EvalAgent> {
        match (self.agent.as_str(), self.ablation.as_deref()) {
            ("expert", _) => Box::new(ExpertAgent::new()),
            ("random", _) => Box::new(RandomAgent::new(seed)),
            (_, Some("ideal_executor")) => {
                let k = self.planner.clone();
                let plan: Arc<PlanFn> =
                    Arc::new(move |d: &[Utterance], h: &[Subgoal]| k.plan(d, h));
                Box::new(IdealExecutor::new("jarvis (ideal_executor)", plan))
            }
            (_, a) => Box::new(
                // The ablation name was checked in `new`.
                JarvisAgent::new(a, seed)
                    .unwrap_or_else(|| unreachable!())
                    .with_planner(self.planner.clone())
                    .with_perception(self.perception.clone())
                    .with_explorer(self.explorer.clone()),
            ),
        }
    }
}

/// Evaluates `agent` on instance records (JSON lines of `benchmark`); EDH
/// instances need their games (`games`: id -> JSON). Returns JSON records in order.
#[pyfunction]
#[pyo3(signature = (benchmark, records, agent, games = None, seed = 0, workers = 0, commander = "full", ablation = None, planner = None, dataset_sha256 = None, perception = None, perception_mode = "both", explorer = None))]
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
    planner: Option<PathBuf>,
    dataset_sha256: Option<&str>,
    perception: Option<PathBuf>,
    perception_mode: &str,
    explorer: Option<PathBuf>,
) -> PyResult<Vec<String>> {
    let choice = AgentChoice::new(AgentSpec {
        agent,
        ablation,
        planner,
        perception,
        perception_mode,
        explorer,
        dataset_sha256,
    })?;
    let level = level_of(commander)?;
    let inst = instances(benchmark, &records, &games.unwrap_or_default())?;
    // Per-instance seeds from the ids: a record never depends on batching.
    let seeds: Vec<u64> = inst.iter().map(|i| id_seed(i.id()) ^ seed).collect();
    let out = py.detach(|| {
        errors::guard("evaluate", || {
            evaluate_many_with(&inst, workers, level, |k| choice.make(seeds[k]))
        })
    })?;
    out.iter()
        .map(|r| serde_json::to_string(r).map_err(|e| errors::err(Kind::Internal, e.to_string())))
        .collect()
}

/// Plays `agent` on one instance (JSON `record` of `benchmark`; EDH needs its
/// `game`) exactly as `evaluate` does, calling `watch(moment)` after the start
/// and after every action with a dict: `step`, `action` (name or None), `x`,
/// `y` (an interaction's image point, else None), `success`, `failure`, `rgb` (the egocentric view at `size` px),
/// `top_down` (north-up at `px_per_metre`), `position` (x, z in metres),
/// `dialog` ([(step, speaker, text)]: the instance's dialog, then what was said
/// in the episode), `subgoal` and `map` (the agent's own, or None). Returns the
/// record (JSON), the same as `evaluate` gives.
#[pyfunction]
#[pyo3(signature = (benchmark, record, agent, watch, game = None, seed = 0, commander = "full", ablation = None, planner = None, dataset_sha256 = None, perception = None, perception_mode = "both", explorer = None, size = 300, px_per_metre = 40.0))]
#[allow(clippy::too_many_arguments)]
fn watch_episode(
    py: Python<'_>,
    benchmark: &str,
    record: &str,
    agent: &str,
    watch: Bound<'_, PyAny>,
    game: Option<&str>,
    seed: u64,
    commander: &str,
    ablation: Option<&str>,
    planner: Option<PathBuf>,
    dataset_sha256: Option<&str>,
    perception: Option<PathBuf>,
    perception_mode: &str,
    explorer: Option<PathBuf>,
    size: usize,
    px_per_metre: f32,
) -> PyResult<String> {
    check_watch(size, px_per_metre)?;
    let choice = AgentChoice::new(AgentSpec {
        agent,
        ablation,
        planner,
        perception,
        perception_mode,
        explorer,
        dataset_sha256,
    })?;
    let level = level_of(commander)?;
    let inst = instance_of(benchmark, record, |_| game)?;
    let mut a = choice.make(id_seed(inst.id()) ^ seed);
    let mut failed: Option<PyErr> = None;
    let rec = errors::guard("watch_episode", || {
        hearth_agents::eval::evaluate_watched(&inst, &mut a, level, &mut |m| {
            if failed.is_some() {
                return;
            }
            let seen = m.agent.inspect();
            let r = moment(py, m.run, m.action, seen, size, px_per_metre)
                .and_then(|d| watch.call1((d,)).map(|_| ()));
            if let Err(e) = r {
                failed = Some(e);
            }
        })
    })?;
    if let Some(e) = failed {
        return Err(e);
    }
    serde_json::to_string(&rec).map_err(|e| errors::err(Kind::Internal, e.to_string()))
}

fn check_watch(size: usize, px_per_metre: f32) -> PyResult<()> {
    if !(16..=1024).contains(&size) {
        return Err(errors::err(
            Kind::InvalidResolution,
            format!("invalid video frame size {size}: 16 to 1024 px"),
        ));
    }
    if !(px_per_metre.is_finite() && (5.0..=200.0).contains(&px_per_metre)) {
        return Err(errors::err(
            Kind::InvalidResolution,
            format!("invalid px_per_metre {px_per_metre}: 5 to 200"),
        ));
    }
    Ok(())
}

/// The dict `watch_episode` gives its callback for one moment.
fn moment<'py>(
    py: Python<'py>,
    run: &EvalRun,
    action: Option<hearth_env::Action>,
    seen: Inspect,
    size: usize,
    px_per_metre: f32,
) -> PyResult<Bound<'py, PyDict>> {
    use numpy::{ndarray::Array3, PyArray3};
    let ep = &run.ep;
    let sim = ep.sim();
    let d = PyDict::new(py);
    d.set_item("step", sim.steps())?;
    let last = run.last.as_ref();
    match action {
        Some(a) => {
            d.set_item("action", a.kind.name())?;
            // The image point only where it chose the target (an interaction).
            let point = a.kind.is_interaction().then_some(a.point);
            d.set_item("x", point.map(|p| p[0]))?;
            d.set_item("y", point.map(|p| p[1]))?;
            d.set_item("success", last.map(|r| r.success))?;
            d.set_item(
                "failure",
                last.and_then(|r| r.failure).map(|f| f.to_string()),
            )?;
        }
        None => {
            for k in ["action", "x", "y", "success", "failure"] {
                d.set_item(k, py.None())?;
            }
        }
    }
    let frame = render::render(ep.world(), &sim.camera(size, size));
    let rgb = Array3::from_shape_vec((size, size, 3), frame.rgb.clone())
        .map_err(|_| errors::err(Kind::Internal, "renderer returned a bad buffer"))?;
    d.set_item("rgb", PyArray3::from_owned_array(py, rgb))?;
    let (w, h, top) = render::top_down(ep.world(), px_per_metre);
    let top = Array3::from_shape_vec((h, w, 3), top)
        .map_err(|_| errors::err(Kind::Internal, "top-down renderer returned a bad buffer"))?;
    d.set_item("top_down", PyArray3::from_owned_array(py, top))?;
    let p = ep.world().agent.position();
    d.set_item("position", (p.x, p.z))?;
    let dialog = PyList::empty(py);
    for u in run.instance().dialog() {
        dialog.append((0, u.speaker.name(), u.text.as_str()))?;
    }
    for t in run.dialog() {
        dialog.append((t.step, t.speaker.as_str(), t.text.as_str()))?;
    }
    d.set_item("dialog", dialog)?;
    d.set_item("subgoal", seen.subgoal)?;
    match seen.map {
        Some(img) => {
            let a = Array3::from_shape_vec((img.height, img.width, 3), img.rgb)
                .map_err(|_| errors::err(Kind::Internal, "agent map has a bad buffer"))?;
            d.set_item("map", PyArray3::from_owned_array(py, a))?;
        }
        None => d.set_item("map", py.None())?,
    }
    Ok(d)
}

/// Whether each hand-written dialog is held out of tuning, in fixture order.
#[pyfunction]
fn human_dialogs_heldout() -> PyResult<Vec<bool>> {
    human_dialogs()
        .map(|ds| ds.iter().map(|d| d.heldout).collect())
        .map_err(|e| errors::err(Kind::Dataset, e))
}

/// The TfD instances of the hand-written human-style dialogs (JSON), in fixture
/// order; with `generated`, the same instances with the generator's dialogs (the
/// control). Built once per process.
#[pyfunction]
#[pyo3(signature = (generated = false))]
fn human_tfd_instances(py: Python<'_>, generated: bool) -> PyResult<Vec<String>> {
    static CACHE: [std::sync::OnceLock<Result<Vec<String>, String>>; 2] =
        [std::sync::OnceLock::new(), std::sync::OnceLock::new()];
    let out = py.detach(|| {
        errors::guard("human_tfd_instances", || {
            CACHE[usize::from(generated)]
                .get_or_init(|| {
                    let ds = human_dialogs()?;
                    ds.iter()
                        .enumerate()
                        .map(|(k, d)| {
                            let t = human_instance_with(k, d, generated)?;
                            serde_json::to_string(&t).map_err(|e| e.to_string())
                        })
                        .collect()
                })
                .clone()
        })
    })?;
    out.map_err(|e| errors::err(Kind::Dataset, e))
}

/// A planner's predicted future subgoals against the instances' ground truth
/// (the lexicon's, or a learned planner's from its directory): per family (and
/// "all"), exact-match and edit-distance accuracy, with and without Navigate
/// subgoals.
#[pyfunction]
#[pyo3(signature = (benchmark, records, planner = None, dataset_sha256 = None))]
fn planner_quality<'py>(
    py: Python<'py>,
    benchmark: &str,
    records: Vec<String>,
    planner: Option<PathBuf>,
    dataset_sha256: Option<&str>,
) -> PyResult<Bound<'py, PyDict>> {
    let kind = match planner {
        Some(dir) => PlannerKind::Learned(load_planner(dir, dataset_sha256)?),
        None => PlannerKind::Lexicon,
    };
    type Item = (String, Vec<Utterance>, Vec<Subgoal>, Vec<Subgoal>);
    let items: Vec<Item> = match benchmark {
        "edh" => records
            .iter()
            .map(|r| {
                let i: EdhInstance = parse("EDH", r)?;
                Ok((
                    i.task.family,
                    i.dialog_history,
                    i.history_subgoals,
                    i.future_subgoals,
                ))
            })
            .collect::<PyResult<_>>()?,
        "tfd" => records
            .iter()
            .map(|r| {
                let i: TfdInstance = parse("TfD", r)?;
                Ok((i.task.family, i.dialog, vec![], i.future_subgoals))
            })
            .collect::<PyResult<_>>()?,
        other => {
            return Err(errors::err(
                Kind::InvalidOption,
                format!("planner quality is measured on edh or tfd, not {other:?}"),
            ))
        }
    };
    let preds: Vec<Vec<Subgoal>> = py.detach(|| {
        errors::guard("planner_quality", || {
            items.iter().map(|(_, d, h, _)| kind.plan(d, h)).collect()
        })
    })?;
    let scores = score_by_family(
        items
            .iter()
            .zip(preds)
            .map(|((f, _, _, t), p)| (f.as_str(), p, t.as_slice())),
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
    m.add_function(wrap_pyfunction!(watch_episode, m)?)?;
    m.add_function(wrap_pyfunction!(split_metrics, m)?)?;
    m.add_function(wrap_pyfunction!(human_tfd_instances, m)?)?;
    m.add_function(wrap_pyfunction!(human_dialogs_heldout, m)?)?;
    m.add_function(wrap_pyfunction!(planner_quality, m)?)?;
    m.add_function(wrap_pyfunction!(instance_seed, m)?)?;
    m.add_class::<EvalSession>()?;
    Ok(())
}

/// One instance played a step at a time by a Python policy, through the same
/// [`EvalRun`] as the Rust agents (same config, limits, commander and judging).
#[pyclass(name = "EvalSession", module = "hearth._core", unsendable)]
pub struct EvalSession {
    cfg: EnvConfig,
    run: Result<EvalRun, Box<EvalRecord>>,
    heard: Vec<Message>,
    started: bool,
    last_action: Option<hearth_env::Action>,
}

impl EvalSession {
    fn run(&self) -> PyResult<&EvalRun> {
        self.run
            .as_ref()
            .map_err(|r| errors::err(Kind::Dataset, r.error.clone().unwrap_or_default()))
    }

    fn commander_turn(&mut self) {
        self.heard.clear();
        if let Ok(run) = self.run.as_mut() {
            if !run.is_over() {
                if let Some(m) = run.commander_turn() {
                    self.heard.push(m);
                }
            }
        }
    }

    fn view<'py>(&self, py: Python<'py>) -> PyResult<(Bound<'py, PyDict>, Bound<'py, PyDict>)> {
        let run = self.run()?;
        let ep = &run.ep;
        let o = py.detach(|| errors::guard("observe", || ep.observe()))?;
        let info = crate::env::info(py, ep)?;
        let inst = run.instance();
        info.set_item("instance", inst.id())?;
        info.set_item("benchmark", inst.benchmark().name())?;
        info.set_item("ref_len", inst.ref_len())?;
        let heard = PyList::empty(py);
        let hints = PyList::empty(py);
        for m in &self.heard {
            heard.append(m.text.as_str())?;
            match &m.hint {
                Some(h) => {
                    let d = PyDict::new(py);
                    d.set_item("requested", h.requested.name())?;
                    d.set_item("object_type", h.object_type.name())?;
                    d.set_item("ahead", h.ahead)?;
                    d.set_item("left", h.left)?;
                    d.set_item(
                        "hotspots",
                        h.hotspots.iter().map(|p| (p[0], p[1])).collect::<Vec<_>>(),
                    )?;
                    hints.append(d)?;
                }
                None => hints.append(py.None())?,
            }
        }
        info.set_item("heard", heard)?;
        info.set_item("heard_hints", hints)?;
        Ok((crate::obs::single(py, &self.cfg, o)?, info))
    }
}

#[pymethods]
impl EvalSession {
    /// `EvalSession(benchmark, record, game=None, agent="python", size=300,
    /// observations=None, commander="full")`: the instance of JSON `record` of
    /// `benchmark` (an EDH record needs its game's JSON), for a policy that sees
    /// `observations` (default rgb, depth, instance, semantic) at `size` px.
    /// An instance that cannot start gives a crashed record (see `record`).
    #[new]
    #[pyo3(signature = (benchmark, record, game = None, agent = "python", size = 300, observations = None, commander = "full"))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        benchmark: &str,
        record: &str,
        game: Option<&str>,
        agent: &str,
        size: i64,
        observations: Option<Vec<String>>,
        commander: &str,
    ) -> PyResult<Self> {
        let level = level_of(commander)?;
        let inst = instance_of(benchmark, record, |_| game)?;
        let mut cfg = EnvConfig::evaluation(true)
            .with_resolution(size, size)
            .map_err(errors::config_error)?;
        if let Some(o) = observations {
            cfg.obs = ObsKeys::from_names(&o).map_err(errors::config_error)?;
        }
        let c = cfg.clone();
        let name = agent.to_string();
        let run = py.detach(|| EvalRun::start_with(&inst, name, c, level));
        let mut s = EvalSession {
            cfg,
            run,
            heard: Vec::new(),
            started: false,
            last_action: None,
        };
        s.commander_turn();
        Ok(s)
    }

    /// Whether the instance started (otherwise `record()` is its crashed record).
    #[getter]
    fn ok(&self) -> bool {
        self.run.is_ok()
    }

    /// Whether the episode is over (Stop, 1000 actions or 30 failures).
    #[getter]
    fn done(&self) -> bool {
        self.run.as_ref().map_or(true, |r| r.is_over())
    }

    /// The first `(obs, info)`; EDH's `info["history"]` holds the history
    /// actions `[[id, x, y, success, failure, target type], ...]` and subgoals.
    fn start<'py>(
        &mut self,
        py: Python<'py>,
    ) -> PyResult<(Bound<'py, PyDict>, Bound<'py, PyDict>)> {
        if self.started {
            return Err(errors::err(
                Kind::EpisodeFinished,
                "start() was already called",
            ));
        }
        self.started = true;
        let (obs, info) = self.view(py)?;
        let run = self.run()?;
        let h = crate::env::history(
            py,
            &run.ep,
            hearth_env::episode::History {
                results: run.history.results.clone(),
                frames: Vec::new(),
            },
        )?;
        h.del_item("frames")?;
        let subgoals = PyList::empty(py);
        for g in run.instance().history_subgoals() {
            // The dataset's spelling (as `hearth.data.Subgoal` reads it).
            let v =
                serde_json::to_value(g).map_err(|e| errors::err(Kind::Internal, e.to_string()))?;
            subgoals.append((
                v["verb"].as_str().unwrap_or_default().to_string(),
                v["class"].as_str().unwrap_or_default().to_string(),
            ))?;
        }
        h.set_item("subgoals", subgoals)?;
        info.set_item("history", h)?;
        Ok((obs, info))
    }

    /// Takes action id `action` (0..=16) at image point (x, y), or 17 (Text) saying
    /// `text`; returns `(obs, info, done)` (TATC: `info["heard"]` is what the
    /// commander then said; it hears the follower's text first).
    #[pyo3(signature = (action, x, y, text = None))]
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        action: &Bound<'py, PyAny>,
        x: &Bound<'py, PyAny>,
        y: &Bound<'py, PyAny>,
        text: Option<String>,
    ) -> PyResult<(Bound<'py, PyDict>, Bound<'py, PyDict>, bool)> {
        if !self.started {
            return Err(errors::err(
                Kind::EpisodeFinished,
                "call start() before step()",
            ));
        }
        let allowed = "an action id in 0..=17; see hearth.action_names()";
        let id = crate::sim::int_arg(action, Kind::InvalidAction, "action", allowed)?;
        if !(0..=17).contains(&id) {
            return Err(errors::err(
                Kind::InvalidAction,
                format!(
                    "unknown action id {id}: valid ids are 0-16 (the 17 follower actions) \
                     and 17 (Text, with text=...)"
                ),
            ));
        }
        let a = hearth_env::sim::Sim::decode_action(
            id,
            crate::sim::coord_arg(x, "x")?,
            crate::sim::coord_arg(y, "y")?,
        )
        .map_err(errors::sim_error)?;
        let run = self
            .run
            .as_mut()
            .map_err(|r| errors::err(Kind::Dataset, r.error.clone().unwrap_or_default()))?;
        py.detach(|| errors::guard("step", || run.step(a)))?
            .map_err(errors::episode_error)?;
        self.last_action = Some(a);
        if id == 17 {
            if let Some(t) = &text {
                run.follower_says(t);
            }
        }
        self.commander_turn();
        let (obs, info) = self.view(py)?;
        let done = self.done();
        Ok((obs, info, done))
    }

    /// What a person watching sees now: the dict `watch_episode` gives its
    /// callback (no agent map; `subgoal` as the policy reports it, or None).
    #[pyo3(signature = (size = 300, px_per_metre = 40.0, subgoal = None))]
    fn watch<'py>(
        &self,
        py: Python<'py>,
        size: usize,
        px_per_metre: f32,
        subgoal: Option<String>,
    ) -> PyResult<Bound<'py, PyDict>> {
        check_watch(size, px_per_metre)?;
        let seen = Inspect { subgoal, map: None };
        moment(py, self.run()?, self.last_action, seen, size, px_per_metre)
    }

    /// The instance's record (JSON, as `evaluate` returns); `error` makes it a
    /// crashed record with that reason (the policy failed).
    /// `plan_changes` is what the policy reports (TATC followers that replan).
    #[pyo3(signature = (error = None, plan_changes = 0))]
    fn record(&self, error: Option<String>, plan_changes: u32) -> PyResult<String> {
        let r = match (&self.run, error) {
            (Err(r), _) => (**r).clone(),
            (Ok(run), Some(e)) => run.crash(e),
            (Ok(run), None) => {
                let mut r = run.record();
                r.plan_changes = plan_changes;
                r
            }
        };
        serde_json::to_string(&r).map_err(|e| errors::err(Kind::Internal, e.to_string()))
    }
}

fn level_of(commander: &str) -> PyResult<InfoLevel> {
    InfoLevel::from_name(commander).ok_or_else(|| {
        errors::err(
            Kind::InvalidOption,
            format!(
                "unknown commander information level {commander:?}: expected one of {:?}",
                InfoLevel::ALL.map(|l| l.name())
            ),
        )
    })
}

/// The seed of an instance's agent: `hearth eval --seed S` gives the agent of
/// instance `id` this seed, whatever the batching.
#[pyfunction]
#[pyo3(signature = (id, seed = 0))]
fn instance_seed(id: &str, seed: u64) -> u64 {
    id_seed(id) ^ seed
}
