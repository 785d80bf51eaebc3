//! One running episode, whoever drives it: the Gymnasium envs (one or many at a
//! time), the benchmark evaluator and JARVIS's diagnostics. An [`Episode`] is a
//! [`Sim`], its [`Goal`] (a TEACh task, the Pickup curriculum or an EDH segment),
//! the dialog, the progress reward, the end rules, TEACh's path length and the
//! flat-action target slots.
//!
//! - Starts: [`Episode::new`] / [`Episode::reset`] choose a home, task and dialog
//!   from a seed (Household, Pickup); [`Episode::of_instance`] plays an EDH, TfD
//!   or TATC instance (an EDH history is replayed and checked first).
//! - Reward: the change of TEACh's goal-condition progress
//!   `p = 1 - (F_tot - F_sat) / (I_tot - I_sat)` (I = at the start, F = now, F_sat
//!   clamped to F_tot; p = 1 when nothing was left to do), so the rewards of an
//!   episode sum to p at its end, 1 at success.
//! - End: `terminated` = the goal is met (when [`EnvConfig::end_at_success`]),
//!   Stop, or 30 failures; `truncated` = the step limit (`max_steps`, at most
//!   1000) without termination. Stepping an ended episode is refused and changes
//!   nothing.
//! - Path length L: every action the agent takes, Stop and failed actions
//!   included, Text excluded; [`Episode::result`] scores the episode with TEACh's
//!   metrics at any time.
//! - Determinism: a start depends only on (config, seed, spec) or the instance;
//!   the same actions then give the same observations, rewards and records.
//! - Flat slots: recomputed after every start and step when `slots > 0`, from one
//!   render at the targeting resolution (see `flat.rs`).

mod ahead;
mod batch;
mod choose;
mod config;
mod flat;
mod goal;
mod instance;
#[cfg(test)]
mod tests;

pub use ahead::Ahead;
pub use batch::{Batch, Job, Numbers, Outcome, SPIN};
pub use choose::ResetSpec;
use choose::Start;
pub use config::{ConfigError, EnvConfig, Kind, ObsKeys, MAX_RES, MAX_SLOTS};
pub use flat::Slot;
pub use goal::{Goal, PICKUP_FAMILY};
pub use instance::{Benchmark, History, Instance};

use crate::action::{Action, ActionKind, NUM_ACTIONS};
use crate::benchmark::game::ReplayError;
use crate::dialog::Utterance;
use crate::render::{self, Frame};
use crate::sim::{Sim, SimError, Snapshot, StepResult, MAX_FAILURES, MAX_STEPS};
use crate::task::InstanceResult;
use crate::world::World;
use serde::{Deserialize, Serialize};
use std::sync::{Arc, Mutex};

/// Depth values are clamped to this many metres (the renderer's "nothing" is infinity).
pub const MAX_DEPTH: f32 = 20.0;
/// Upper bound of instance ids in observations (object id + 1; 0 = nothing).
pub const MAX_INSTANCE: i32 = 65535;
/// The 8 interactions (action ids 9..=16) in id order.
pub const INTERACTIONS: [ActionKind; 8] = {
    let mut out = [ActionKind::Stop; 8];
    let mut i = 0;
    while i < out.len() {
        out[i] = ActionKind::ALL[9 + i];
        i += 1;
    }
    out
};
/// Flat actions before the per-slot ones: Stop + 8 motions, then 8 interactions at the centre.
pub const FLAT_FIXED: usize = 1 + 8 + INTERACTIONS.len();

/// Why an episode could not start or step.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum EpisodeError {
    /// A bad config.
    #[error(transparent)]
    Config(#[from] ConfigError),
    /// A floorplan id that does not exist.
    #[error("{0}")]
    Floorplan(String),
    /// A task that cannot be built or played here.
    #[error("{0}")]
    Task(String),
    /// Another bad option.
    #[error("{0}")]
    Option(String),
    /// A bad action.
    #[error(transparent)]
    Action(SimError),
    /// The episode is over.
    #[error("{0}")]
    Finished(String),
    /// The EDH history did not replay to its recorded outcomes.
    #[error("instance {0}: history: {1}")]
    History(String, Box<ReplayError>),
    /// The worker threads of a batch could not start.
    #[error("cannot start {0} worker threads: {1}")]
    Threads(usize, String),
    /// The game given is not the instance's game.
    #[error("instance {id}: belongs to game {want}, got game {got}")]
    WrongGame {
        /// Instance id.
        id: String,
        /// Its game.
        want: String,
        /// The game given.
        got: String,
    },
}

/// What one step returned.
#[derive(Clone, Debug)]
pub struct StepOut {
    /// The change of goal progress.
    pub reward: f64,
    /// The goal met (when it ends the episode), Stop or 30 failures.
    pub terminated: bool,
    /// The step limit.
    pub truncated: bool,
    /// What the simulator did.
    pub result: StepResult,
}

/// One observation as plain buffers (the arrays of the config's [`ObsKeys`];
/// the others are empty).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Observation {
    /// RGB, HxWx3.
    pub rgb: Vec<u8>,
    /// Depth in metres, clamped to [`MAX_DEPTH`], HxW.
    pub depth: Vec<f32>,
    /// Object id + 1 (0 = nothing), HxW.
    pub instance: Vec<i32>,
    /// Object type id + 1 (0 = nothing), HxW.
    pub semantic: Vec<i32>,
    /// x, z (metres), heading, pitch (degrees), holding (0/1).
    pub pose: [f32; 5],
}

/// The serialisable state of an episode (pickling).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct State {
    snapshot: Snapshot,
    family: String,
    params: Vec<String>,
    #[serde(default)]
    expected: Vec<crate::benchmark::edh::Expectation>,
    dialog: Vec<Utterance>,
    dialog_generated: bool,
    init: (u32, u32),
    progress: f64,
    terminated: bool,
    truncated: bool,
    seed: u64,
    last: Option<StepResult>,
    path_len: u32,
    ref_len: u32,
    instance: Option<(String, String)>,
}

/// One running episode (see the module docs).
#[derive(Clone, Debug)]
pub struct Episode {
    cfg: EnvConfig,
    sim: Sim,
    goal: Goal,
    dialog: Vec<Utterance>,
    dialog_generated: bool,
    seed: u64,
    /// The benchmark instance played, if any.
    instance: Option<(Benchmark, String)>,
    /// Reference length L* (0 outside benchmark instances).
    ref_len: u32,
    /// Goal conditions at the start (I).
    init: (u32, u32),
    /// Goal conditions now (F), cached after every start and step.
    gc: (u32, u32),
    /// Whether the goal is met now, cached likewise.
    met: bool,
    progress: f64,
    path_len: u32,
    terminated: bool,
    truncated: bool,
    last: Option<StepResult>,
    slots: Vec<Slot>,
    /// The world generation the slots were computed for.
    slots_of: Option<u64>,
    /// The last frame at the configured resolution.
    view: ViewCache,
}

/// The last frame rendered at an episode's resolution and the world generation
/// it shows: a step that leaves the world as it was (a failed action, Stop)
/// reuses it, the same pixels without a second render.
#[derive(Default)]
struct ViewCache(Mutex<Option<(u64, Arc<Frame>)>>);

impl ViewCache {
    fn get(&self, generation: u64) -> Option<Arc<Frame>> {
        let c = self.0.lock().ok()?;
        c.as_ref()
            .filter(|(g, _)| *g == generation)
            .map(|(_, f)| f.clone())
    }
    fn put(&self, generation: u64, f: Arc<Frame>) {
        if let Ok(mut c) = self.0.lock() {
            *c = Some((generation, f));
        }
    }
}

impl Clone for ViewCache {
    fn clone(&self) -> ViewCache {
        ViewCache(Mutex::new(self.0.lock().ok().and_then(|c| c.clone())))
    }
}

impl std::fmt::Debug for ViewCache {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let g = self.0.lock().ok().and_then(|c| c.as_ref().map(|(g, _)| *g));
        f.debug_tuple("ViewCache").field(&g).finish()
    }
}

impl Episode {
    /// A new Household or Pickup episode, started with `seed` and `spec`.
    pub fn new(cfg: EnvConfig, seed: u64, spec: ResetSpec) -> Result<Episode, EpisodeError> {
        cfg.validate()?;
        let start = choose::choose(&cfg, seed, &spec)?;
        Ok(Episode::assemble(cfg, start, seed))
    }

    /// Starts again in place (same config) with `seed` and `spec`; on an error
    /// the episode is left as it was.
    pub fn reset(&mut self, seed: u64, spec: ResetSpec) -> Result<(), EpisodeError> {
        *self = Episode::new(self.cfg.clone(), seed, spec)?;
        Ok(())
    }

    /// An episode at its start (the agent where `start.sim` has it, counters at zero).
    fn assemble(cfg: EnvConfig, start: Start, seed: u64) -> Episode {
        let choose::Start {
            sim,
            goal,
            dialog,
            generated,
        } = start;
        let (gc, met) = goal.judge(sim.world());
        let mut ep = Episode {
            cfg,
            sim,
            goal,
            dialog,
            dialog_generated: generated,
            seed,
            instance: None,
            ref_len: 0,
            init: gc,
            gc,
            met,
            progress: 0.0,
            path_len: 0,
            terminated: false,
            truncated: false,
            last: None,
            slots: Vec::new(),
            slots_of: None,
            view: ViewCache::default(),
        };
        ep.refresh_slots();
        ep
    }

    /// Progress `p` of goal conditions `(sat, tot)` against the start (see the
    /// module docs; raw counts, so a total that grows lowers it).
    fn progress_of(&self, (sat, tot): (u32, u32)) -> f64 {
        let open = f64::from(self.init.1) - f64::from(self.init.0);
        if open <= 0.0 {
            return 1.0;
        }
        1.0 - (f64::from(tot) - f64::from(sat.min(tot))) / open
    }

    /// Takes one action (ids 0..=16, or Text).
    pub fn step(&mut self, action: Action) -> Result<StepOut, EpisodeError> {
        if self.is_over() {
            return Err(EpisodeError::Finished(format!(
                "the episode is over (terminated={}, truncated={}) after {} steps; call reset()",
                self.terminated,
                self.truncated,
                self.sim.steps()
            )));
        }
        if usize::from(action.kind.id()) >= NUM_ACTIONS && action.kind != ActionKind::Text {
            return Err(EpisodeError::Action(SimError::UnknownAction(i64::from(
                action.kind.id(),
            ))));
        }
        let result = self.sim.step(action);
        if action.kind != ActionKind::Text {
            self.path_len += 1;
        }
        // Only a successful interaction changes what goals read (object states and
        // where objects rest); a motion or a failed action cannot.
        if result.success && action.kind.is_interaction() {
            (self.gc, self.met) = self.goal.judge(self.sim.world());
        }
        let p = self.progress_of(self.gc);
        let reward = p - self.progress;
        self.progress = p;
        self.terminated = (self.cfg.end_at_success && self.met)
            || action.kind == ActionKind::Stop
            || self.sim.failures() >= MAX_FAILURES;
        self.truncated = !self.terminated
            && (self.sim.steps() >= self.cfg.max_steps.min(MAX_STEPS) || self.sim.done());
        self.last = Some(result.clone());
        self.refresh_slots();
        Ok(StepOut {
            reward,
            terminated: self.terminated,
            truncated: self.truncated,
            result,
        })
    }

    /// Steps recorded actions without observations, up to the first end of the
    /// episode; returns their results.
    pub fn replay(&mut self, actions: &[Action]) -> Result<Vec<StepResult>, EpisodeError> {
        let mut out = Vec::with_capacity(actions.len());
        for a in actions {
            if self.is_over() {
                break;
            }
            out.push(self.step(*a)?.result);
        }
        Ok(out)
    }

    /// The frame at the configured resolution (`None` without an image key):
    /// rendered once per world state (a step that changes nothing shows the
    /// same frame).
    pub fn frame(&self) -> Option<Arc<Frame>> {
        if !self.cfg.obs.needs_frame() {
            return None;
        }
        let generation = self.sim.generation();
        if let Some(f) = self.view.get(generation) {
            return Some(f);
        }
        let cam = self.sim.camera(self.cfg.width, self.cfg.height);
        let f = Arc::new(render::render(self.sim.world(), &cam));
        self.view.put(generation, f.clone());
        Some(f)
    }

    /// The observation now (renders once if an image key is on).
    pub fn observe(&self) -> Observation {
        let k = self.cfg.obs;
        let mut o = Observation {
            pose: self.pose(),
            ..Observation::default()
        };
        if let Some(f) = self.frame() {
            if k.semantic {
                o.semantic = render::semantic_image(self.sim.world(), &f.instance)
                    .into_iter()
                    .map(i32::from)
                    .collect();
            }
            if k.depth {
                o.depth = f.depth.iter().map(|d| d.min(MAX_DEPTH)).collect();
            }
            if k.instance {
                o.instance = f.instance.iter().map(|v| *v as i32).collect();
            }
            if k.rgb {
                o.rgb = f.rgb.clone();
            }
        }
        o
    }

    /// The pose vector of the observation.
    pub fn pose(&self) -> [f32; 5] {
        let a = &self.sim.world().agent;
        let p = a.position();
        [
            p.x,
            p.z,
            f32::from(a.heading),
            f32::from(a.pitch),
            f32::from(u8::from(a.held.is_some())),
        ]
    }

    /// The simulator.
    pub fn sim(&self) -> &Sim {
        &self.sim
    }
    /// The world now.
    pub fn world(&self) -> &World {
        self.sim.world()
    }
    /// The config.
    pub fn config(&self) -> &EnvConfig {
        &self.cfg
    }
    /// The goal.
    pub fn goal(&self) -> &Goal {
        &self.goal
    }
    /// The dialog the agent was given.
    pub fn dialog(&self) -> &[Utterance] {
        &self.dialog
    }
    /// Replaces the dialog the agent is given (e.g. one a user wrote).
    pub fn set_dialog(&mut self, dialog: Vec<Utterance>) {
        self.dialog = dialog;
        self.dialog_generated = false;
    }
    /// Whether the dialog came from an expert run.
    pub fn dialog_generated(&self) -> bool {
        self.dialog_generated
    }
    /// The benchmark instance played (benchmark, id), if any.
    pub fn instance(&self) -> Option<(Benchmark, &str)> {
        self.instance.as_ref().map(|(b, id)| (*b, id.as_str()))
    }
    /// The last step's result.
    pub fn last(&self) -> Option<&StepResult> {
        self.last.as_ref()
    }
    /// The flat target slots.
    pub fn slots(&self) -> &[Slot] {
        &self.slots
    }
    /// Goal conditions (satisfied, total) now.
    pub fn goal_conditions(&self) -> (u32, u32) {
        self.gc
    }
    /// Goal conditions (satisfied, total) at the start.
    pub fn initial_conditions(&self) -> (u32, u32) {
        self.init
    }
    /// Whether the goal is met now.
    pub fn success(&self) -> bool {
        self.met
    }
    /// Goal progress now (the sum of the rewards so far).
    pub fn progress(&self) -> f64 {
        self.progress
    }
    /// Whether the episode has terminated.
    pub fn terminated(&self) -> bool {
        self.terminated
    }
    /// Whether the episode has been truncated.
    pub fn truncated(&self) -> bool {
        self.truncated
    }
    /// Whether the episode has ended (terminated or truncated).
    pub fn is_over(&self) -> bool {
        self.terminated || self.truncated
    }
    /// Path length L so far.
    pub fn path_len(&self) -> u32 {
        self.path_len
    }
    /// Reference length L* (0 outside benchmark instances).
    pub fn ref_len(&self) -> u32 {
        self.ref_len
    }

    /// A text description of the state (render mode "ansi").
    pub fn describe(&self) -> String {
        let w = self.sim.world();
        let a = &w.agent;
        let p = a.position();
        let (sat, tot) = self.gc;
        let mut s = format!(
            "floorplan {} ({}) seed {} | step {} failures {}\ntask: {} [{}]\n\
             goal conditions {sat}/{tot}\nagent at ({:.2}, {:.2}) heading {} pitch {} holding {}\n",
            w.floorplan,
            w.room.kind.name(),
            w.seed,
            self.sim.steps(),
            self.sim.failures(),
            self.goal.description(),
            self.goal.family(),
            p.x,
            p.z,
            a.heading,
            a.pitch,
            a.held.map_or("nothing".to_string(), |h| format!(
                "{} #{}",
                w.obj(h).kind.name(),
                h.0
            )),
        );
        if let Some(r) = &self.last {
            let outcome = match r.failure {
                None => "ok".to_string(),
                Some(f) => format!("failed: {} ({})", f.code(), f.message()),
            };
            s.push_str(&format!(
                "last action: {} {outcome}\n",
                r.action.kind.name()
            ));
        }
        if let Some(u) = self.dialog.first() {
            s.push_str(&format!(
                "dialog: {} utterances, first {}: {}\n",
                self.dialog.len(),
                u.speaker.name(),
                u.text
            ));
        }
        s
    }

    /// TEACh's metrics of the episode as it stands.
    pub fn result(&self) -> InstanceResult {
        InstanceResult {
            success: self.met,
            init_sat: self.init.0,
            init_total: self.init.1,
            final_sat: self.gc.0,
            final_total: self.gc.1,
            path_len: self.path_len,
            ref_len: self.ref_len,
            crashed: false,
        }
    }

    /// The serialisable state.
    pub fn state(&self) -> State {
        State {
            snapshot: self.sim.snapshot(),
            family: self.goal.family().to_string(),
            params: self.goal.params(),
            expected: self.goal.expected().to_vec(),
            dialog: self.dialog.clone(),
            dialog_generated: self.dialog_generated,
            init: self.init,
            progress: self.progress,
            terminated: self.terminated,
            truncated: self.truncated,
            seed: self.seed,
            last: self.last.clone(),
            path_len: self.path_len,
            ref_len: self.ref_len,
            instance: self
                .instance
                .as_ref()
                .map(|(b, id)| (b.name().to_string(), id.clone())),
        }
    }

    /// An episode from a state of [`Episode::state`] under `cfg`.
    pub fn from_state(cfg: EnvConfig, s: State) -> Result<Episode, EpisodeError> {
        cfg.validate()?;
        let goal =
            Goal::from_parts(&s.family, &s.params, s.expected).map_err(EpisodeError::Task)?;
        let instance = match s.instance {
            Some((b, id)) => Some((
                Benchmark::from_name(&b)
                    .ok_or_else(|| EpisodeError::Option(format!("unknown benchmark {b:?}")))?,
                id,
            )),
            None => None,
        };
        let start = Start {
            sim: Sim::from_snapshot(&s.snapshot),
            goal,
            dialog: s.dialog,
            generated: s.dialog_generated,
        };
        let mut ep = Episode::assemble(cfg, start, s.seed);
        ep.instance = instance;
        ep.ref_len = s.ref_len;
        ep.init = s.init;
        ep.progress = s.progress;
        ep.path_len = s.path_len;
        ep.terminated = s.terminated;
        ep.truncated = s.truncated;
        ep.last = s.last;
        Ok(ep)
    }
}
