//! The benchmark evaluator: runs an agent on EDH, TfD and TATC instances and
//! records, per instance, what TEACh's tables need (success, goal conditions,
//! path lengths, failures by reason, how the episode ended).
//!
//! An [`EvalAgent`] is started with an [`EpisodeStart`] (the dialog and the
//! history a TEACh agent gets) and then asked for one action at a time, given
//! the egocentric frame when it wants one and the previous step's result. The
//! episode ends at Stop, 1000 actions or 30 failures (the simulator's limits,
//! counted from the start of prediction). Privileged agents (the expert) may
//! read [`EpisodeStart::episode`]; agents that play by TEACh's rules must not.
//!
//! Invariant: a record depends only on the instance and the agent (seeded),
//! never on the worker count or timing (`wall_ms` aside); [`evaluate_many`]
//! returns records in instance order. A panic inside an agent or the simulator
//! becomes a crashed record (a failure that counts), never an abort.

mod baselines;
mod human;
mod ideal;
mod jarvis_agent;
pub mod jarvis_run;
pub mod planning;
#[cfg(test)]
pub(crate) mod tests;

pub use crate::commander::{InfoLevel, Message};
pub use baselines::{ExpertAgent, RandomAgent};
pub use human::{human_dialogs, human_instance, HumanDialog, HUMAN_DIALOGS_JSON};
pub use ideal::{IdealExecutor, PlanFn};
pub use jarvis_agent::{JarvisAgent, ABLATIONS};
pub use jarvis_run::semantic_image;

use crate::commander::Commander;
use hearth_env::benchmark::edh::{EdhInstance, TfdInstance};
use hearth_env::benchmark::episode::{Benchmark, Episode, EpisodeError};
use hearth_env::benchmark::game::{Game, Utterance};
pub use hearth_env::benchmark::generate::par_map;
use hearth_env::benchmark::tatc::TatcInstance;
use hearth_env::render::Frame;
use hearth_env::sim::{StepResult, MAX_FAILURES, MAX_STEPS};
use hearth_env::subgoal::{ActionRecord, Subgoal};
use hearth_env::task::InstanceResult;
use hearth_env::{Action, ActionKind};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::time::Instant;

/// Frame size agents see (TEACh's 300 x 300).
pub const FRAME_SIZE: usize = 300;

/// A benchmark instance to evaluate.
#[derive(Clone, Debug)]
pub enum Instance {
    /// An EDH instance with the game it was cut from (its history is replayed).
    Edh(Box<EdhInstance>, Box<Game>),
    /// A TfD instance.
    Tfd(Box<TfdInstance>),
    /// A TATC instance.
    Tatc(Box<TatcInstance>),
}

impl Instance {
    /// Its id.
    pub fn id(&self) -> &str {
        match self {
            Instance::Edh(i, _) => &i.id,
            Instance::Tfd(i) => &i.id,
            Instance::Tatc(i) => &i.id,
        }
    }
    /// Its task family.
    pub fn family(&self) -> &str {
        match self {
            Instance::Edh(i, _) => &i.task.family,
            Instance::Tfd(i) => &i.task.family,
            Instance::Tatc(i) => &i.task.family,
        }
    }
    fn benchmark(&self) -> Benchmark {
        match self {
            Instance::Edh(..) => Benchmark::Edh,
            Instance::Tfd(_) => Benchmark::Tfd,
            Instance::Tatc(_) => Benchmark::Tatc,
        }
    }
}

/// What an agent gets at the start of an episode.
pub struct EpisodeStart<'a> {
    /// The benchmark.
    pub benchmark: Benchmark,
    /// The dialog so far (EDH: the history; TfD: the whole dialog; TATC: none).
    pub dialog: &'a [Utterance],
    /// EDH: the history's step results (actions with their outcomes).
    pub history: &'a [StepResult],
    /// EDH: the history as the follower saw it (action, success, target class).
    pub history_records: &'a [ActionRecord],
    /// EDH: the history's subgoals.
    pub history_subgoals: &'a [Subgoal],
    /// The reference's future subgoals. Privileged: only ground-truth ablations read it.
    pub future_subgoals: &'a [Subgoal],
    /// The running episode. Privileged: only full-state agents (the expert) read it.
    pub episode: &'a Episode,
}

/// What an agent sees at one step.
pub struct View<'a> {
    /// The egocentric frame at [`FRAME_SIZE`], when the agent wants frames.
    pub frame: Option<&'a Frame>,
    /// The ground-truth semantic image (`ObjectType::id() + 1` per pixel, 0 where
    /// nothing), when the agent wants it.
    pub semantic: Option<&'a [u16]>,
    /// The previous step's result (the success flag is only for ablations that
    /// allow it; TEACh's agents do not get it).
    pub last: Option<&'a StepResult>,
}

/// An agent under evaluation.
pub trait EvalAgent {
    /// Its name in reports.
    fn name(&self) -> String;
    /// Whether it needs the egocentric frame at every step.
    fn wants_frames(&self) -> bool;
    /// Whether it needs the ground-truth semantic image too (oracle perception).
    fn wants_semantic(&self) -> bool {
        false
    }
    /// Starts an episode.
    fn start(&mut self, start: &EpisodeStart<'_>);
    /// The next action, given what it may see now.
    fn act(&mut self, view: &View<'_>) -> Action;
    /// TATC: the commander said something (before the follower's next action).
    fn hear(&mut self, _message: &Message) {}
}

/// How an episode ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum End {
    /// The agent said Stop.
    Stop,
    /// 1000 actions.
    MaxSteps,
    /// 30 failed actions.
    MaxFailures,
    /// The agent or the simulator crashed, or the instance could not start.
    Crashed,
}

/// One evaluated instance.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct EvalRecord {
    /// Instance id.
    pub id: String,
    /// "edh", "tfd" or "tatc".
    pub benchmark: String,
    /// Task family.
    pub family: String,
    /// The agent's name.
    pub agent: String,
    /// Success.
    pub success: bool,
    /// Goal conditions satisfied at the start.
    pub init_sat: u32,
    /// Goal conditions at the start.
    pub init_total: u32,
    /// Goal conditions satisfied at the end.
    pub final_sat: u32,
    /// Goal conditions at the end.
    pub final_total: u32,
    /// gc_i.
    pub gc: f64,
    /// Path length L.
    pub path_len: u32,
    /// Reference length L*.
    pub ref_len: u32,
    /// Path-length weight.
    pub weight: f64,
    /// Actions taken (including Stop and Text).
    pub steps: u32,
    /// Failed actions.
    pub failures: u32,
    /// Failed actions by failure code.
    pub failures_by_reason: BTreeMap<String, u32>,
    /// How it ended.
    pub end: End,
    /// Why it crashed, if it did.
    pub error: Option<String>,
    /// TATC: the commander's information level (none for EDH/TfD).
    #[serde(default)]
    pub commander: Option<String>,
    /// TATC: commander utterances.
    #[serde(default)]
    pub utterances: u32,
    /// Wall time in milliseconds (the only field that varies between runs).
    pub wall_ms: u64,
}

impl EvalRecord {
    /// The metrics view of this record.
    pub fn result(&self) -> InstanceResult {
        InstanceResult {
            success: self.success,
            init_sat: self.init_sat,
            init_total: self.init_total,
            final_sat: self.final_sat,
            final_total: self.final_total,
            path_len: self.path_len,
            ref_len: self.ref_len,
            crashed: self.end == End::Crashed,
        }
    }
}

fn bench_name(b: Benchmark) -> &'static str {
    match b {
        Benchmark::Edh => "edh",
        Benchmark::Tfd => "tfd",
        Benchmark::Tatc => "tatc",
    }
}

fn crashed(inst: &Instance, agent: String, ref_len: u32, why: String, t0: Instant) -> EvalRecord {
    EvalRecord {
        id: inst.id().to_string(),
        benchmark: bench_name(inst.benchmark()).into(),
        family: inst.family().to_string(),
        agent,
        success: false,
        init_sat: 0,
        init_total: 0,
        final_sat: 0,
        final_total: 0,
        gc: 0.0,
        path_len: 0,
        ref_len,
        weight: 0.0,
        steps: 0,
        failures: 0,
        failures_by_reason: BTreeMap::new(),
        end: End::Crashed,
        error: Some(why),
        commander: None,
        utterances: 0,
        wall_ms: t0.elapsed().as_millis() as u64,
    }
}

fn start_episode(inst: &Instance) -> Result<(Episode, Vec<StepResult>), EpisodeError> {
    match inst {
        Instance::Edh(i, g) => Episode::edh(i, g),
        Instance::Tfd(i) => Episode::tfd(i).map(|e| (e, Vec::new())),
        Instance::Tatc(i) => Episode::tatc(i).map(|e| (e, Vec::new())),
    }
}

fn ref_len(inst: &Instance) -> u32 {
    match inst {
        Instance::Edh(i, _) => i.ref_len(),
        Instance::Tfd(i) => i.ref_len,
        Instance::Tatc(i) => i.ref_len,
    }
}

/// Runs `agent` on one instance (TATC with a full-information commander).
pub fn evaluate(inst: &Instance, agent: &mut dyn EvalAgent) -> EvalRecord {
    evaluate_with(inst, agent, InfoLevel::Full)
}

/// Runs `agent` on one instance; a TATC instance gets a commander at `level`.
pub fn evaluate_with(inst: &Instance, agent: &mut dyn EvalAgent, level: InfoLevel) -> EvalRecord {
    let t0 = Instant::now();
    let name = agent.name();
    let (mut ep, history) = match start_episode(inst) {
        Ok(x) => x,
        Err(e) => return crashed(inst, name, ref_len(inst), e.to_string(), t0),
    };
    let run = catch_unwind(AssertUnwindSafe(|| {
        let (dialog, subgoals, future): (&[Utterance], &[Subgoal], &[Subgoal]) = match inst {
            Instance::Edh(i, _) => (&i.dialog_history, &i.history_subgoals, &i.future_subgoals),
            Instance::Tfd(i) => (&i.dialog, &[], &i.future_subgoals),
            Instance::Tatc(_) => (&[], &[], &[]),
        };
        let world = ep.sim().world();
        let records: Vec<ActionRecord> = history
            .iter()
            .map(|r| ActionRecord {
                kind: r.action.kind,
                success: r.success,
                target: r
                    .target
                    .and_then(|t| world.objects.get(t.index()))
                    .map(|o| o.kind),
            })
            .collect();
        agent.start(&EpisodeStart {
            benchmark: ep.benchmark,
            dialog,
            history: &history,
            history_records: &records,
            history_subgoals: subgoals,
            future_subgoals: future,
            episode: &ep,
        });
        let mut by_reason: BTreeMap<String, u32> = BTreeMap::new();
        let mut last: Option<StepResult> = None;
        let mut stopped = false;
        let mut commander = match inst {
            Instance::Tatc(_) => Some(Commander::new(ep.task().clone(), level)),
            _ => None,
        };
        let mut said = 0u32;
        while !ep.done() {
            if let Some(c) = commander.as_mut() {
                if let Some(m) = c.act(ep.sim()) {
                    agent.hear(&m);
                    said += 1;
                }
            }
            let frame = if agent.wants_frames() || agent.wants_semantic() {
                ep.sim().render(FRAME_SIZE, FRAME_SIZE).ok()
            } else {
                None
            };
            let semantic = match (&frame, agent.wants_semantic()) {
                (Some(f), true) => Some(semantic_image(ep.sim().world(), f)),
                _ => None,
            };
            let action = agent.act(&View {
                frame: frame.as_ref(),
                semantic: semantic.as_deref(),
                last: last.as_ref(),
            });
            let r = ep.step(action);
            if let Some(f) = r.failure {
                *by_reason.entry(f.code().to_string()).or_default() += 1;
            }
            stopped |= action.kind == ActionKind::Stop;
            last = Some(r);
        }
        (
            by_reason,
            stopped,
            commander.map(|c| c.level().name().to_string()),
            said,
        )
    }));
    let (by_reason, stopped, commander, utterances) = match run {
        Ok(x) => x,
        Err(p) => {
            let why = p
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| p.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "panic".into());
            return crashed(inst, name, ep.ref_len(), format!("panic: {why}"), t0);
        }
    };
    let r = ep.result();
    let sim = ep.sim();
    let end = if stopped {
        End::Stop
    } else if sim.failures() >= MAX_FAILURES {
        End::MaxFailures
    } else {
        debug_assert!(sim.steps() >= MAX_STEPS);
        End::MaxSteps
    };
    EvalRecord {
        id: inst.id().to_string(),
        benchmark: bench_name(ep.benchmark).into(),
        family: inst.family().to_string(),
        agent: name,
        success: r.succeeded(),
        init_sat: r.init_sat,
        init_total: r.init_total,
        final_sat: r.final_sat,
        final_total: r.final_total,
        gc: r.gc(),
        path_len: r.path_len,
        ref_len: r.ref_len,
        weight: r.weight(),
        steps: sim.steps(),
        failures: sim.failures(),
        failures_by_reason: by_reason,
        end,
        error: None,
        commander,
        utterances,
        wall_ms: t0.elapsed().as_millis() as u64,
    }
}

/// Evaluates every instance on `workers` threads (0: one per core), each with a
/// fresh agent from `make(instance index)`; records come back in instance order.
pub fn evaluate_many<A: EvalAgent>(
    instances: &[Instance],
    workers: usize,
    make: impl Fn(usize) -> A + Sync,
) -> Vec<EvalRecord> {
    evaluate_many_with(instances, workers, InfoLevel::Full, make)
}

/// [`evaluate_many`] with TATC commanders at `level`.
pub fn evaluate_many_with<A: EvalAgent>(
    instances: &[Instance],
    workers: usize,
    level: InfoLevel,
    make: impl Fn(usize) -> A + Sync,
) -> Vec<EvalRecord> {
    par_map(instances.len(), workers, |k| {
        let mut agent = make(k);
        evaluate_with(&instances[k], &mut agent, level)
    })
}
