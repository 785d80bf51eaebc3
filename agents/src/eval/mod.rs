//! The benchmark evaluator: runs an agent on EDH, TfD and TATC instances and
//! records, per instance, what TEACh's tables need (success, goal conditions,
//! path lengths, failures by reason, how the episode ended).
//!
//! Every instance is played as the core's [`Episode`] (the one the Gymnasium envs
//! run too) under [`EnvConfig::evaluation`]: an EDH history is replayed and
//! checked first, then the agent's episode counts its own limits. An
//! [`EvalAgent`] is started with an [`EpisodeStart`] (the dialog and the history
//! a TEACh agent gets) and then asked for one action at a time, given the
//! egocentric frame when it wants one and the previous step's result. The
//! episode ends at Stop, 1000 actions or 30 failures (counted from the start of
//! prediction); meeting the goal does not end it. Path length L counts every
//! action but Text, Stop and failed actions included. Privileged agents (the
//! expert) may read [`EpisodeStart::episode`]; agents that play by TEACh's rules
//! must not.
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

pub use crate::commander::{InfoLevel, Message, MessageKind};
pub use baselines::{ExpertAgent, RandomAgent};
pub use human::{
    human_dialogs, human_instance, human_instance_with, HumanDialog, HUMAN_DIALOGS_JSON,
};
pub use ideal::{IdealExecutor, PlanFn};
pub use jarvis_agent::{JarvisAgent, ABLATIONS};

use crate::commander::Commander;
pub use hearth_env::benchmark::generate::par_map;
use hearth_env::dialog::Utterance;
pub use hearth_env::episode::{Benchmark, Instance};
use hearth_env::episode::{EnvConfig, Episode};
use hearth_env::render::{self, Frame};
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
    /// TATC: what the agent said with its last action, when that was Text.
    fn utterance(&mut self) -> Option<String> {
        None
    }
    /// TATC: how often it changed its plan after a message (0 if it does not say).
    fn plan_changes(&self) -> u32 {
        0
    }
    /// What it is doing now, for people watching (videos, traces); nothing by default.
    fn inspect(&self) -> Inspect {
        Inspect::default()
    }
}

/// What an agent shows of itself to a person watching an episode.
#[derive(Clone, Debug, Default)]
pub struct Inspect {
    /// The subgoal it is working on ("Pickup Mug").
    pub subgoal: Option<String>,
    /// Its own map of the home, when it keeps one.
    pub map: Option<crate::semantic_map::MapImage>,
}

impl<A: EvalAgent + ?Sized> EvalAgent for Box<A> {
    fn name(&self) -> String {
        (**self).name()
    }
    fn wants_frames(&self) -> bool {
        (**self).wants_frames()
    }
    fn wants_semantic(&self) -> bool {
        (**self).wants_semantic()
    }
    fn start(&mut self, start: &EpisodeStart<'_>) {
        (**self).start(start)
    }
    fn act(&mut self, view: &View<'_>) -> Action {
        (**self).act(view)
    }
    fn hear(&mut self, message: &Message) {
        (**self).hear(message)
    }
    fn utterance(&mut self) -> Option<String> {
        (**self).utterance()
    }
    fn plan_changes(&self) -> u32 {
        (**self).plan_changes()
    }
    fn inspect(&self) -> Inspect {
        (**self).inspect()
    }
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
    /// TATC: the follower's questions the commander understood.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub questions: u32,
    /// TATC: the commander's answers to them.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub answers: u32,
    /// TATC: the commander's corrections of the follower's pickups.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub corrections: u32,
    /// TATC: times the follower changed its plan after a message (agents that report it).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub plan_changes: u32,
    /// TATC: every utterance of both agents, with the follower's step count when it was said.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub dialog: Vec<Turn>,
    /// Wall time in milliseconds (the only field that varies between runs).
    pub wall_ms: u64,
}

fn is_zero(v: &u32) -> bool {
    *v == 0
}

/// One utterance of a TATC episode.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Turn {
    /// Follower steps taken when it was said.
    pub step: u32,
    /// "Commander" or "Follower".
    pub speaker: String,
    /// What was said.
    pub text: String,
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

fn crashed(inst: &Instance, agent: String, why: String, t0: Instant) -> EvalRecord {
    let ref_len = inst.ref_len();
    EvalRecord {
        id: inst.id().to_string(),
        benchmark: inst.benchmark().name().into(),
        family: inst.task().family.clone(),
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
        questions: 0,
        answers: 0,
        corrections: 0,
        plan_changes: 0,
        dialog: Vec::new(),
        wall_ms: t0.elapsed().as_millis() as u64,
    }
}

/// Runs `agent` on one instance (TATC with a full-information commander).
pub fn evaluate(inst: &Instance, agent: &mut dyn EvalAgent) -> EvalRecord {
    evaluate_with(inst, agent, InfoLevel::Full)
}

/// Runs `agent` on one instance; a TATC instance gets a commander at `level`.
pub fn evaluate_with(inst: &Instance, agent: &mut dyn EvalAgent, level: InfoLevel) -> EvalRecord {
    evaluate_watched(inst, agent, level, &mut |_| {})
}

/// One moment of a watched episode: after the agent started (`action` is
/// `None`) and after each of its actions.
pub struct Moment<'a> {
    /// The instance being played (its episode, last result and dialog).
    pub run: &'a EvalRun,
    /// The agent.
    pub agent: &'a dyn EvalAgent,
    /// The action just taken.
    pub action: Option<Action>,
}

/// [`evaluate_with`], calling `watch` at every [`Moment`]. Watching changes
/// nothing: the record is the one [`evaluate_with`] gives.
pub fn evaluate_watched(
    inst: &Instance,
    agent: &mut dyn EvalAgent,
    level: InfoLevel,
    watch: &mut dyn FnMut(&Moment<'_>),
) -> EvalRecord {
    let name = agent.name();
    let frames = agent.wants_frames() || agent.wants_semantic();
    let mut run = match EvalRun::start(inst, name, FRAME_SIZE, frames, level) {
        Ok(r) => r,
        Err(rec) => return *rec,
    };
    let played = catch_unwind(AssertUnwindSafe(|| {
        let records = run.history.records(run.ep.world());
        agent.start(&EpisodeStart {
            benchmark: inst.benchmark(),
            dialog: inst.dialog(),
            history: &run.history.results,
            history_records: &records,
            history_subgoals: inst.history_subgoals(),
            future_subgoals: inst.future_subgoals(),
            episode: &run.ep,
        });
        watch(&Moment {
            run: &run,
            agent: &*agent,
            action: None,
        });
        while !run.is_over() {
            if let Some(m) = run.commander_turn() {
                agent.hear(&m);
            }
            let frame = run.ep.frame();
            let semantic = match (&frame, agent.wants_semantic()) {
                (Some(f), true) => Some(render::semantic_image(run.ep.world(), &f.instance)),
                _ => None,
            };
            let action = agent.act(&View {
                frame: frame.as_deref(),
                semantic: semantic.as_deref(),
                last: run.last.as_ref(),
            });
            run.step(action)?;
            if action.kind == ActionKind::Text {
                if let Some(text) = agent.utterance() {
                    run.follower_says(&text);
                }
            }
            watch(&Moment {
                run: &run,
                agent: &*agent,
                action: Some(action),
            });
        }
        Ok(())
    }));
    run.plan_changes = agent.plan_changes();
    match played {
        Ok(Ok(())) => run.record(),
        Ok(Err(e)) => {
            let e: hearth_env::episode::EpisodeError = e;
            run.crash(e.to_string())
        }
        Err(p) => run.crash(format!("panic: {}", panic_text(&*p))),
    }
}

/// The message of a caught panic.
pub fn panic_text(p: &(dyn std::any::Any + Send)) -> String {
    p.downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| p.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "panic".into())
}

/// One instance being evaluated, a step at a time: the episode under the
/// evaluation config, the TATC commander, and the counts a record needs. The
/// Rust agents ([`evaluate_with`]) and the Python policies (`hearth.evaluate`)
/// both play through it, so they are judged the same way.
pub struct EvalRun {
    inst: Instance,
    agent: String,
    /// The episode (the agent's own limits; an EDH history is already replayed).
    pub ep: Episode,
    /// EDH: the replayed history.
    pub history: hearth_env::episode::History,
    /// The previous step's result.
    pub last: Option<StepResult>,
    by_reason: BTreeMap<String, u32>,
    stopped: bool,
    commander: Option<Commander>,
    said: u32,
    questions: u32,
    answers: u32,
    corrections: u32,
    dialog: Vec<Turn>,
    /// Plan changes the agent reported (written into the record).
    pub plan_changes: u32,
    t0: Instant,
}

impl EvalRun {
    /// Starts `inst` for agent `agent` with `size` x `size` frames (when
    /// `frames`); a TATC instance gets a commander at `level`. An instance that
    /// cannot start gives its crashed record.
    pub fn start(
        inst: &Instance,
        agent: String,
        size: usize,
        frames: bool,
        level: InfoLevel,
    ) -> Result<EvalRun, Box<EvalRecord>> {
        let cfg = EnvConfig {
            width: size,
            height: size,
            ..EnvConfig::evaluation(frames)
        };
        EvalRun::start_with(inst, agent, cfg, level)
    }

    /// [`EvalRun::start`] with a given config (it must come from
    /// [`EnvConfig::evaluation`]; only its frame size and observation keys may differ).
    pub fn start_with(
        inst: &Instance,
        agent: String,
        cfg: EnvConfig,
        level: InfoLevel,
    ) -> Result<EvalRun, Box<EvalRecord>> {
        let t0 = Instant::now();
        let started = catch_unwind(AssertUnwindSafe(|| Episode::of_instance(cfg, inst, false)));
        let (ep, history) = match started {
            Ok(Ok(x)) => x,
            Ok(Err(e)) => return Err(Box::new(crashed(inst, agent, e.to_string(), t0))),
            Err(p) => {
                let why = format!("panic: {}", panic_text(&*p));
                return Err(Box::new(crashed(inst, agent, why, t0)));
            }
        };
        let commander = match (inst, ep.goal().task()) {
            (Instance::Tatc(_), Some(task)) => Some(Commander::new(task.clone(), level)),
            _ => None,
        };
        Ok(EvalRun {
            inst: inst.clone(),
            agent,
            ep,
            history,
            last: None,
            by_reason: BTreeMap::new(),
            stopped: false,
            commander,
            said: 0,
            questions: 0,
            answers: 0,
            corrections: 0,
            dialog: Vec::new(),
            plan_changes: 0,
            t0,
        })
    }

    /// The instance.
    pub fn instance(&self) -> &Instance {
        &self.inst
    }

    /// Whether the episode is over (Stop, 1000 actions or 30 failures).
    pub fn is_over(&self) -> bool {
        self.ep.is_over()
    }

    /// TATC: what was said so far, each turn with its step.
    pub fn dialog(&self) -> &[Turn] {
        &self.dialog
    }

    /// TATC: the commander's turn before the follower's next action (what it
    /// says, if anything). Other benchmarks: nothing.
    pub fn commander_turn(&mut self) -> Option<Message> {
        let m = self
            .commander
            .as_mut()?
            .act(self.ep.sim(), self.last.as_ref())?;
        self.said += 1;
        match m.kind {
            MessageKind::Answer => self.answers += 1,
            MessageKind::Correction => self.corrections += 1,
            _ => {}
        }
        self.dialog.push(Turn {
            step: self.ep.sim().steps(),
            speaker: "Commander".into(),
            text: m.text.clone(),
        });
        Some(m)
    }

    /// TATC: the follower said `text` (with a Text action); the commander hears it.
    /// Other benchmarks: it is only recorded.
    pub fn follower_says(&mut self, text: &str) {
        let text = text.trim();
        if text.is_empty() {
            return;
        }
        self.dialog.push(Turn {
            step: self.ep.sim().steps(),
            speaker: "Follower".into(),
            text: text.to_string(),
        });
        if let Some(c) = self.commander.as_mut() {
            if c.hear(text).is_some() {
                self.questions += 1;
            }
        }
    }

    /// Takes the agent's action.
    pub fn step(&mut self, action: Action) -> Result<(), hearth_env::episode::EpisodeError> {
        let r = self.ep.step(action)?.result;
        if let Some(f) = r.failure {
            *self.by_reason.entry(f.code().to_string()).or_default() += 1;
        }
        self.stopped |= action.kind == ActionKind::Stop;
        self.last = Some(r);
        Ok(())
    }

    /// The crashed record of this instance (the agent failed with `why`).
    pub fn crash(&self, why: String) -> EvalRecord {
        crashed(&self.inst, self.agent.clone(), why, self.t0)
    }

    /// The record of the finished (or abandoned) episode.
    pub fn record(&self) -> EvalRecord {
        let r = self.ep.result();
        let sim = self.ep.sim();
        let end = if self.stopped {
            End::Stop
        } else if sim.failures() >= MAX_FAILURES {
            End::MaxFailures
        } else {
            debug_assert!(sim.steps() >= MAX_STEPS);
            End::MaxSteps
        };
        EvalRecord {
            id: self.inst.id().to_string(),
            benchmark: self.inst.benchmark().name().into(),
            family: self.inst.task().family.clone(),
            agent: self.agent.clone(),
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
            failures_by_reason: self.by_reason.clone(),
            end,
            error: None,
            commander: self
                .commander
                .as_ref()
                .map(|c| c.level().name().to_string()),
            utterances: self.said,
            questions: self.questions,
            answers: self.answers,
            corrections: self.corrections,
            plan_changes: self.plan_changes,
            dialog: self.dialog.clone(),
            wall_ms: self.t0.elapsed().as_millis() as u64,
        }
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
