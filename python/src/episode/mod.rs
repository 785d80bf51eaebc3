//! The episode logic behind the Gymnasium environments (no pyo3 here): one
//! [`Episode`] = a [`Sim`], its goal (a TEACh [`Task`] or the Pickup curriculum
//! goal), the dialog, reward bookkeeping and the flat-action target slots.
//!
//! Invariants:
//! - `reset` depends only on (config, seed, spec): the floorplan, the task and
//!   the dialog are chosen with `ChaCha8Rng`s seeded from `seed`.
//! - Reward is the change of TEACh's per-instance goal-condition progress
//!   `p = 1 - (F_tot - F_sat) / (I_tot - I_sat)` (I = at reset, F = now), so the
//!   rewards of an episode sum to `p` at its end, exactly 1 at success.
//! - `terminated` = success, Stop or the 30-failure limit; `truncated` = the
//!   step limit (`max_steps`, at most 1000) without termination. Stepping an
//!   ended episode is refused and changes nothing.
//! - The flat target slots are recomputed after every reset and step when
//!   `flat_k > 0`, from one render at the targeting resolution: the visible
//!   objects that afford some interaction, ranked: a plausible interaction now
//!   first, then pickupable before fixed, then most pixels (ties: lower id).

use hearth_env::action::NUM_ACTIONS;
use hearth_env::benchmark::edh::Expectation;
use hearth_env::benchmark::game::Speaker;
use hearth_env::benchmark::generate::play_task;
use hearth_env::benchmark::solve::plan_task;
use hearth_env::catalog::Affordances;
use hearth_env::expert::{Expert, Mode, Step};
use hearth_env::render::{self, Frame};
use hearth_env::scene;
use hearth_env::sim::{Snapshot, MAX_FAILURES, MAX_STEPS};
use hearth_env::task::families::FAMILIES;
use hearth_env::task::{sample_task, Task};
use hearth_env::{Action, ActionKind, ObjectId, Sim, SimError, StepResult};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

/// The family name of the Pickup curriculum goal.
pub const PICKUP_FAMILY: &str = "Pickup";
/// Depth values are clamped to this many metres (the renderer's "nothing" is infinity).
pub const MAX_DEPTH: f32 = 20.0;
/// Upper bound of instance ids in observations (object id + 1; 0 = nothing).
pub const MAX_INSTANCE: i32 = 65535;
/// The 8 interactions (action ids 9..=16) in id order.
pub const INTERACTIONS: [ActionKind; 8] = [
    ActionKind::Pickup,
    ActionKind::Place,
    ActionKind::Open,
    ActionKind::Close,
    ActionKind::ToggleOn,
    ActionKind::ToggleOff,
    ActionKind::Slice,
    ActionKind::Pour,
];
/// Tasks tried per scene when a reset names no task (the expert must complete one).
const TASKS_PER_SCENE: usize = 3;
/// Scenes tried when a reset names neither task nor floorplan, before the fallback.
const MAX_SCENES: usize = 4;
/// Flat actions before the per-slot ones: Stop + 8 motions, then 8 interactions at the centre.
pub const FLAT_FIXED: usize = 17;

mod edh;
mod flat;
pub use flat::Slot;

/// Which kind of episode.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// A TEACh task in a generated home, with a generated dialog.
    Household,
    /// Pick up the object the expert walked the agent up to.
    Pickup,
}

/// Which observation arrays an episode produces.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ObsKeys {
    /// RGB uint8 HxWx3.
    pub rgb: bool,
    /// Depth float32 HxW (metres, clamped to [`MAX_DEPTH`]).
    pub depth: bool,
    /// Instance ids int32 HxW.
    pub instance: bool,
    /// Class ids int32 HxW (object type id + 1, 0 = nothing).
    pub semantic: bool,
    /// Pose float32 (5,): x, z metres, heading, pitch degrees, holding (0/1).
    pub pose: bool,
}

impl ObsKeys {
    /// Whether a frame must be rendered.
    pub fn needs_frame(&self) -> bool {
        self.rgb || self.depth || self.instance || self.semantic
    }
}

/// Fixed settings of an episode (from the env's constructor arguments).
#[derive(Clone, Debug, PartialEq)]
pub struct Config {
    /// Household or Pickup.
    pub kind: Kind,
    /// Observation width in pixels.
    pub width: usize,
    /// Observation height in pixels.
    pub height: usize,
    /// Observation arrays.
    pub obs: ObsKeys,
    /// Truncation limit (at most `MAX_STEPS`).
    pub max_steps: u32,
    /// Floorplans sampled when a reset names none.
    pub floorplans: Vec<u32>,
    /// Flat-action target slots (0 = off).
    pub flat_k: usize,
    /// Whether Household resets generate the dialog with an expert run.
    pub generate_dialog: bool,
}

/// What a reset asks for (every field optional).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ResetSpec {
    /// A floorplan id.
    pub floorplan: Option<u32>,
    /// A task: family and parameters.
    pub task: Option<(String, Vec<String>)>,
    /// A dialog that replaces the generated one.
    pub dialog: Option<Vec<(Speaker, String)>>,
}

/// Errors of reset and step (mapped to the Python tree by `env.rs`).
#[derive(Clone, Debug, PartialEq)]
pub enum EnvError {
    /// A floorplan id that does not exist.
    Floorplan(String),
    /// A task that cannot be built or played here.
    Task(String),
    /// Another bad option.
    Option(String),
    /// A bad action.
    Action(SimError),
    /// The episode is over.
    Finished(String),
}

/// The serialisable state of an episode (pickling).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct State {
    snapshot: Snapshot,
    family: String,
    params: Vec<String>,
    dialog: Vec<(Speaker, String)>,
    dialog_generated: bool,
    base: (u32, u32),
    progress: f64,
    terminated: bool,
    truncated: bool,
    seed: u64,
    last: Option<StepResult>,
    /// EDH: the expected state changes (empty otherwise).
    #[serde(default)]
    expected: Vec<Expectation>,
}

enum Goal {
    Task(Task),
    Pickup,
    /// An EDH segment: the game's task, judged by the reference segment's
    /// expected state changes (see `edh.rs`).
    Edh(Task, Vec<Expectation>),
}

/// What one step returned.
#[derive(Clone, Debug)]
pub struct StepOut {
    /// The change of goal progress.
    pub reward: f64,
    /// Success, Stop or 30 failures.
    pub terminated: bool,
    /// The step limit.
    pub truncated: bool,
}

/// One episode.
pub struct Episode {
    cfg: Config,
    sim: Sim,
    goal: Goal,
    family: String,
    params: Vec<String>,
    description: String,
    dialog: Vec<(Speaker, String)>,
    dialog_generated: bool,
    base: (u32, u32),
    gc: (u32, u32),
    progress: f64,
    terminated: bool,
    truncated: bool,
    seed: u64,
    last: Option<StepResult>,
    slots: Vec<Slot>,
}

pub use hearth_env::benchmark::generate::mix;

fn unknown_floorplan(fp: u32) -> EnvError {
    EnvError::Floorplan(scene::SceneError::UnknownFloorplan(fp).to_string())
}

fn new_sim(fp: u32, seed: u64) -> Result<Sim, EnvError> {
    Sim::new(fp, seed).map_err(|_| unknown_floorplan(fp))
}

/// `pool` in a seeded random order.
fn shuffled(pool: &[u32], rng: &mut ChaCha8Rng) -> Vec<u32> {
    let mut v = pool.to_vec();
    for i in (1..v.len()).rev() {
        let j = rng.random_range(0..=i);
        v.swap(i, j);
    }
    v
}

fn pickup_description(sim: &Sim, id: ObjectId) -> String {
    format!("Pick up the {}.", sim.world().obj(id).kind.name())
}

impl Episode {
    /// A new episode, reset with `seed` and `spec`.
    pub fn new(cfg: Config, seed: u64, spec: ResetSpec) -> Result<Episode, EnvError> {
        if let Some(fp) = cfg
            .floorplans
            .iter()
            .find(|f| scene::room_type_of(**f).is_none())
        {
            return Err(unknown_floorplan(*fp));
        }
        let (sim, goal, description, dialog, generated) = Self::choose(&cfg, seed, &spec)?;
        let mut ep = Episode {
            cfg,
            sim,
            goal,
            family: String::new(),
            params: vec![],
            description,
            dialog,
            dialog_generated: generated,
            base: (0, 0),
            gc: (0, 0),
            progress: 0.0,
            terminated: false,
            truncated: false,
            seed,
            last: None,
            slots: vec![],
        };
        ep.start();
        Ok(ep)
    }

    /// Resets in place (same config).
    pub fn reset(&mut self, seed: u64, spec: ResetSpec) -> Result<(), EnvError> {
        let (sim, goal, description, dialog, generated) = Self::choose(&self.cfg, seed, &spec)?;
        self.sim = sim;
        self.goal = goal;
        self.description = description;
        self.dialog = dialog;
        self.dialog_generated = generated;
        self.seed = seed;
        self.start();
        Ok(())
    }

    fn start(&mut self) {
        let (family, params) = match &self.goal {
            Goal::Task(t) | Goal::Edh(t, _) => (t.family().to_string(), t.params().to_vec()),
            Goal::Pickup => (
                PICKUP_FAMILY.to_string(),
                vec![self
                    .description
                    .trim_start_matches("Pick up the ")
                    .trim_end_matches('.')
                    .to_string()],
            ),
        };
        self.family = family;
        self.params = params;
        self.gc = self.eval_goal();
        self.base = self.gc;
        self.progress = 0.0;
        self.terminated = false;
        self.truncated = false;
        self.last = None;
        self.refresh_slots();
    }

    #[allow(clippy::type_complexity)]
    fn choose(
        cfg: &Config,
        seed: u64,
        spec: &ResetSpec,
    ) -> Result<(Sim, Goal, String, Vec<(Speaker, String)>, bool), EnvError> {
        let mut rng = ChaCha8Rng::seed_from_u64(mix(seed ^ 0x4e57));
        if let Some(fp) = spec.floorplan {
            if scene::room_type_of(fp).is_none() {
                return Err(unknown_floorplan(fp));
            }
        }
        if cfg.kind == Kind::Pickup {
            if spec.task.is_some() {
                return Err(EnvError::Option(
                    "Pickup-v0 takes no task option (its goal is always to pick up an object); \
                     allowed options: floorplan, dialog"
                        .into(),
                ));
            }
            let pool = match spec.floorplan {
                Some(fp) => vec![fp],
                None => shuffled(&cfg.floorplans, &mut rng),
            };
            for fp in pool {
                if let Some((sim, id)) = Self::pickup_start(fp, seed, &mut rng) {
                    let d = pickup_description(&sim, id);
                    let (dialog, generated) = match &spec.dialog {
                        Some(d) => (d.clone(), false),
                        None => (vec![(Speaker::Commander, d.clone())], true),
                    };
                    return Ok((sim, Goal::Pickup, d, dialog, generated));
                }
            }
            return Err(EnvError::Option(format!(
                "no pickupable object can be reached in floorplan(s) {:?} with seed {seed}",
                spec.floorplan
                    .map(|f| vec![f])
                    .unwrap_or_else(|| cfg.floorplans.clone())
            )));
        }
        let task = match &spec.task {
            Some((f, p)) => Some(Task::new(f, p).map_err(|e| EnvError::Task(e.to_string()))?),
            None => None,
        };
        let want_dialog = spec.dialog.is_none() && cfg.generate_dialog;
        let pool = match spec.floorplan {
            Some(fp) => vec![fp],
            None => shuffled(&cfg.floorplans, &mut rng),
        };
        // The first feasible (scene, task) is the fallback when no expert run succeeds.
        let mut fallback: Option<(Sim, Task)> = None;
        for (n, &fp) in pool.iter().enumerate() {
            let sim = new_sim(fp, seed)?;
            let tasks: Vec<Task> = match &task {
                Some(t) => {
                    if t.is_satisfied(sim.world()) {
                        if spec.floorplan.is_some() {
                            return Err(EnvError::Task(format!(
                                "task {:?} {:?} is already satisfied in floorplan {fp} with \
                                 seed {seed}; choose another task, floorplan or seed",
                                t.family(),
                                t.params()
                            )));
                        }
                        continue;
                    }
                    // Skip (or, with a floorplan given, refuse) scenes where the family is
                    // infeasible: what it needs is missing.
                    if sample_task(sim.world(), t.family(), &mut rng.clone()).is_none() {
                        if spec.floorplan.is_some() {
                            return Err(EnvError::Task(format!(
                                "family {:?} is not feasible in floorplan {fp} ({}) with seed \
                                 {seed}: the scene lacks what it needs; omit the floorplan to \
                                 draw one where it is feasible",
                                t.family(),
                                scene::room_type_of(fp).map_or("?", |r| r.name())
                            )));
                        }
                        continue;
                    }
                    vec![t.clone()]
                }
                None => {
                    // Families in a seeded random order; the first feasible ones are
                    // uniform over the feasible families (cheaper than `families_for`).
                    let mut fams = FAMILIES.to_vec();
                    let mut picked = Vec::new();
                    while !fams.is_empty() && picked.len() < TASKS_PER_SCENE {
                        let f = fams.swap_remove(rng.random_range(0..fams.len()));
                        if let Some(t) = sample_task(sim.world(), f, &mut rng) {
                            picked.push(t);
                        }
                    }
                    picked
                }
            };
            for t in tasks {
                if !want_dialog {
                    if task.is_none()
                        || spec.floorplan.is_some()
                        || plan_task(&t, sim.world()).is_some()
                    {
                        return Ok(Self::with_dialog(sim, t, spec.dialog.clone(), false));
                    }
                    continue;
                }
                let mode = Mode::HumanLike { seed: mix(seed) };
                if let Ok(g) = play_task("env", fp, seed, t.clone(), mode) {
                    let d = g
                        .game
                        .dialog
                        .into_iter()
                        .map(|u| (u.speaker, u.text))
                        .collect();
                    return Ok(Self::with_dialog(sim, t, Some(d), true));
                }
                if fallback.is_none() {
                    fallback = Some((sim.clone(), t));
                }
            }
            if task.is_none() && fallback.is_some() && n + 1 >= MAX_SCENES {
                break;
            }
        }
        match fallback {
            Some((sim, t)) if spec.floorplan.is_some() || task.is_none() => {
                Ok(Self::with_dialog(sim, t, None, false))
            }
            _ => Err(EnvError::Task(match task {
                Some(t) => format!(
                    "task {:?} {:?} is not feasible (or the expert cannot complete it) in any \
                     of the {} floorplans tried with seed {seed}",
                    t.family(),
                    t.params(),
                    pool.len()
                ),
                None => {
                    format!("no task family is feasible in floorplan(s) {pool:?} with seed {seed}")
                }
            })),
        }
    }

    /// The chosen scene and task with a dialog (the task statement when `None`).
    #[allow(clippy::type_complexity)]
    fn with_dialog(
        sim: Sim,
        task: Task,
        dialog: Option<Vec<(Speaker, String)>>,
        generated: bool,
    ) -> (Sim, Goal, String, Vec<(Speaker, String)>, bool) {
        let description = task.description().to_string();
        let dialog = dialog.unwrap_or_else(|| vec![(Speaker::Commander, description.clone())]);
        (sim, Goal::Task(task), description, dialog, generated)
    }

    /// Builds `fp` and walks the agent (shortest expert) up to a pickupable object.
    fn pickup_start(fp: u32, seed: u64, rng: &mut ChaCha8Rng) -> Option<(Sim, ObjectId)> {
        let base = Sim::new(fp, seed).ok()?;
        let w = base.world();
        let mut ids: Vec<ObjectId> = w
            .live()
            .filter(|o| o.kind.has(Affordances::PICKUPABLE) && !w.is_hidden(o.id))
            .map(|o| o.id)
            .collect();
        for _ in 0..4 {
            if ids.is_empty() {
                return None;
            }
            let id = ids.swap_remove(rng.random_range(0..ids.len()));
            let mut sim = base.clone();
            let mut expert = Expert::new(Mode::Shortest);
            if expert.run(&mut sim, &[Step::Goto(id)]).is_err() || sim.done() {
                continue;
            }
            if sim.visible_objects().iter().any(|(v, _)| *v == id) {
                sim.restart_counters();
                return Some((sim, id));
            }
        }
        None
    }

    /// (satisfied, total) goal conditions now (cached after every reset and step).
    pub fn goal_conditions(&self) -> (u32, u32) {
        self.gc
    }

    fn eval_goal(&self) -> (u32, u32) {
        match &self.goal {
            Goal::Task(t) => t.goal_conditions(self.sim.world()),
            Goal::Pickup => (u32::from(self.sim.world().agent.held.is_some()), 1),
            Goal::Edh(_, ex) => edh::conditions(self.sim.world(), ex),
        }
    }

    fn progress_of(&self, (sat, tot): (u32, u32)) -> f64 {
        let open = f64::from(self.base.1) - f64::from(self.base.0);
        if open <= 0.0 {
            return 1.0;
        }
        1.0 - (f64::from(tot) - f64::from(sat)) / open
    }

    /// Takes one action (ids 0..=16).
    pub fn step(&mut self, action: Action) -> Result<StepOut, EnvError> {
        if self.terminated || self.truncated {
            return Err(EnvError::Finished(format!(
                "the episode is over (terminated={}, truncated={}) after {} steps; call reset()",
                self.terminated,
                self.truncated,
                self.sim.steps()
            )));
        }
        if usize::from(action.kind.id()) >= NUM_ACTIONS {
            return Err(EnvError::Action(SimError::UnknownAction(i64::from(
                action.kind.id(),
            ))));
        }
        let r = self.sim.step(action);
        let gc = self.eval_goal();
        self.gc = gc;
        let p = self.progress_of(gc);
        let reward = p - self.progress;
        self.progress = p;
        let success = gc.0 == gc.1;
        self.terminated =
            success || action.kind == ActionKind::Stop || self.sim.failures() >= MAX_FAILURES;
        self.truncated = !self.terminated
            && (self.sim.steps() >= self.cfg.max_steps.min(MAX_STEPS) || self.sim.done());
        self.last = Some(r);
        self.refresh_slots();
        Ok(StepOut {
            reward,
            terminated: self.terminated,
            truncated: self.truncated,
        })
    }

    /// Steps recorded actions without producing observations; stops at the first
    /// end of episode. Returns the results.
    pub fn replay(&mut self, actions: &[Action]) -> Result<Vec<StepResult>, EnvError> {
        let mut out = Vec::with_capacity(actions.len());
        for a in actions {
            if self.is_over() {
                break;
            }
            self.step(*a)?;
            if let Some(r) = &self.last {
                out.push(r.clone());
            }
        }
        Ok(out)
    }

    /// Renders the observation frame at the configured resolution (None if no image key).
    pub fn frame(&self) -> Option<Frame> {
        if !self.cfg.obs.needs_frame() {
            return None;
        }
        let cam = self.sim.camera(self.cfg.width, self.cfg.height);
        Some(render::render(self.sim.world(), &cam))
    }

    /// The pose vector.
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

    /// Class ids (type id + 1) of an instance buffer.
    pub fn semantic(&self, instance: &[u32]) -> Vec<i32> {
        let objs = &self.sim.world().objects;
        instance
            .iter()
            .map(|v| match ObjectId::from_instance(*v) {
                Some(id) => objs
                    .get(id.index())
                    .map_or(0, |o| i32::from(o.kind.id()) + 1),
                None => 0,
            })
            .collect()
    }

    /// The flat target slots.
    pub fn slots(&self) -> &[Slot] {
        &self.slots
    }
    /// The simulator.
    pub fn sim(&self) -> &Sim {
        &self.sim
    }
    /// The config.
    pub fn config(&self) -> &Config {
        &self.cfg
    }
    /// Family name.
    pub fn family(&self) -> &str {
        &self.family
    }
    /// Parameters.
    pub fn params(&self) -> &[String] {
        &self.params
    }
    /// Task description.
    pub fn description(&self) -> &str {
        &self.description
    }
    /// The dialog.
    pub fn dialog(&self) -> &[(Speaker, String)] {
        &self.dialog
    }
    /// Whether the dialog came from an expert run.
    pub fn dialog_generated(&self) -> bool {
        self.dialog_generated
    }
    /// The last step's result.
    pub fn last(&self) -> Option<&StepResult> {
        self.last.as_ref()
    }
    /// Whether the episode has terminated or been truncated.
    pub fn is_over(&self) -> bool {
        self.terminated || self.truncated
    }
    /// Goal progress now (sums of rewards so far).
    pub fn progress(&self) -> f64 {
        self.progress
    }

    /// The serialisable state.
    pub fn state(&self) -> State {
        State {
            snapshot: self.sim.snapshot(),
            family: self.family.clone(),
            params: self.params.clone(),
            dialog: self.dialog.clone(),
            dialog_generated: self.dialog_generated,
            base: self.base,
            progress: self.progress,
            terminated: self.terminated,
            truncated: self.truncated,
            seed: self.seed,
            last: self.last.clone(),
            expected: match &self.goal {
                Goal::Edh(_, ex) => ex.clone(),
                _ => Vec::new(),
            },
        }
    }

    /// Restores a state from [`Episode::state`].
    pub fn set_state(&mut self, s: State) -> Result<(), EnvError> {
        self.goal = if s.family == PICKUP_FAMILY {
            Goal::Pickup
        } else {
            let t = Task::new(&s.family, &s.params).map_err(|e| EnvError::Task(e.to_string()))?;
            if s.expected.is_empty() {
                Goal::Task(t)
            } else {
                Goal::Edh(t, s.expected.clone())
            }
        };
        self.description = match &self.goal {
            Goal::Task(t) | Goal::Edh(t, _) => t.description().to_string(),
            Goal::Pickup => format!(
                "Pick up the {}.",
                s.params.first().cloned().unwrap_or_default()
            ),
        };
        self.sim.restore(&s.snapshot);
        self.family = s.family;
        self.params = s.params;
        self.dialog = s.dialog;
        self.dialog_generated = s.dialog_generated;
        self.base = s.base;
        self.progress = s.progress;
        self.terminated = s.terminated;
        self.truncated = s.truncated;
        self.seed = s.seed;
        self.last = s.last;
        self.gc = self.eval_goal();
        self.refresh_slots();
        Ok(())
    }
}
