//! The start of a Household or Pickup episode from a seed and a [`ResetSpec`]:
//! the floorplan, the task and the dialog.
//!
//! Invariant: the choice depends only on (config, seed, spec): floorplans,
//! families and Pickup objects are drawn with a `ChaCha8Rng` seeded from the
//! seed; a task given with a floorplan is refused (not replaced) when it is
//! already satisfied or infeasible there.

use super::{EpisodeError, Goal};
use crate::benchmark::generate::mix;
use crate::catalog::Affordances;
use crate::dialog::{Speaker, Utterance};
use crate::expert::{Expert, Mode, Step};
use crate::scene;
use crate::sim::Sim;
use crate::task::families::FAMILIES;
use crate::task::{sample_task, Task};
use crate::world::ObjectId;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::config::{EnvConfig, Kind};

/// Tasks tried per scene when a reset names no task (the expert must complete one).
const TASKS_PER_SCENE: usize = 3;
/// Scenes tried when a reset names neither task nor floorplan, before the fallback.
const MAX_SCENES: usize = 4;

/// What a reset asks for (every field optional).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ResetSpec {
    /// A floorplan id.
    pub floorplan: Option<u32>,
    /// A task: family and parameters.
    pub task: Option<(String, Vec<String>)>,
    /// A dialog that replaces the generated one.
    pub dialog: Option<Vec<Utterance>>,
}

/// A chosen start: the home, the goal and the dialog.
pub(super) struct Start {
    pub sim: Sim,
    pub goal: Goal,
    pub dialog: Vec<Utterance>,
    /// Whether the dialog came from an expert run.
    pub generated: bool,
}

pub(super) fn unknown_floorplan(fp: u32) -> EpisodeError {
    EpisodeError::Floorplan(scene::SceneError::UnknownFloorplan(fp).to_string())
}

fn new_sim(fp: u32, seed: u64) -> Result<Sim, EpisodeError> {
    Sim::new(fp, seed).map_err(|_| unknown_floorplan(fp))
}

/// The commander's one utterance: the goal's statement.
pub(super) fn statement(text: String) -> Vec<Utterance> {
    vec![Utterance {
        speaker: Speaker::Commander,
        text,
        at: 0,
    }]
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

/// Chooses the start of a plain reset.
pub(super) fn choose(cfg: &EnvConfig, seed: u64, spec: &ResetSpec) -> Result<Start, EpisodeError> {
    let mut rng = ChaCha8Rng::seed_from_u64(mix(seed ^ 0x4e57));
    if let Some(fp) = spec.floorplan {
        if scene::room_type_of(fp).is_none() {
            return Err(unknown_floorplan(fp));
        }
    }
    match cfg.kind {
        Kind::Pickup => choose_pickup(cfg, seed, spec, &mut rng),
        Kind::Household => choose_household(cfg, seed, spec, &mut rng),
    }
}

fn choose_pickup(
    cfg: &EnvConfig,
    seed: u64,
    spec: &ResetSpec,
    rng: &mut ChaCha8Rng,
) -> Result<Start, EpisodeError> {
    if spec.task.is_some() {
        return Err(EpisodeError::Option(
            "Pickup-v0 takes no task option (its goal is always to pick up an object); \
             allowed options: floorplan, dialog"
                .into(),
        ));
    }
    let pool = match spec.floorplan {
        Some(fp) => vec![fp],
        None => shuffled(&cfg.floorplans, rng),
    };
    for fp in pool {
        if let Some((sim, id)) = pickup_start(fp, seed, rng) {
            let goal = Goal::Pickup(sim.world().obj(id).kind);
            let (dialog, generated) = match &spec.dialog {
                Some(d) => (d.clone(), false),
                None => (statement(goal.description()), true),
            };
            return Ok(Start {
                sim,
                goal,
                dialog,
                generated,
            });
        }
    }
    Err(EpisodeError::Option(format!(
        "no pickupable object can be reached in floorplan(s) {:?} with seed {seed}",
        spec.floorplan
            .map(|f| vec![f])
            .unwrap_or_else(|| cfg.floorplans.clone())
    )))
}

fn choose_household(
    cfg: &EnvConfig,
    seed: u64,
    spec: &ResetSpec,
    rng: &mut ChaCha8Rng,
) -> Result<Start, EpisodeError> {
    let task = match &spec.task {
        Some((f, p)) => Some(Task::new(f, p).map_err(|e| EpisodeError::Task(e.to_string()))?),
        None => None,
    };
    let want_dialog = spec.dialog.is_none() && cfg.dialog;
    // A task given with its floorplan is played there even if the expert cannot
    // solve it (nothing is chosen), and so is the first drawn task when the config
    // does not ask for solvable ones: then only a dialog to write needs a solution.
    let must_solve = cfg.solvable_only && !(task.is_some() && spec.floorplan.is_some());
    let pool = match spec.floorplan {
        Some(fp) => vec![fp],
        None => shuffled(&cfg.floorplans, rng),
    };
    // The first feasible (scene, task) is the fallback when the expert solves none.
    let mut fallback: Option<(Sim, Task)> = None;
    for (n, &fp) in pool.iter().enumerate() {
        let sim = new_sim(fp, seed)?;
        let mut candidates = match &task {
            Some(t) => {
                if t.is_satisfied(sim.world()) {
                    if spec.floorplan.is_some() {
                        return Err(EpisodeError::Task(format!(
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
                        return Err(EpisodeError::Task(format!(
                            "family {:?} is not feasible in floorplan {fp} ({}) with seed \
                             {seed}: the scene lacks what it needs; omit the floorplan to \
                             draw one where it is feasible",
                            t.family(),
                            scene::room_type_of(fp).map_or("?", |r| r.name())
                        )));
                    }
                    continue;
                }
                Candidates::Given(Some(Box::new(t.clone())))
            }
            None => Candidates::Drawn {
                families: FAMILIES.to_vec(),
                left: TASKS_PER_SCENE,
            },
        };
        while let Some(t) = candidates.next(sim.world(), rng) {
            // (Drawn and given tasks are unsatisfied here.)
            if want_dialog {
                if let Some(d) = solved::dialog(&t, sim.world(), seed) {
                    return Ok(with_dialog(sim, t, Some(d), true));
                }
            } else if !must_solve || solved::solvable(&t, sim.world(), seed) {
                return Ok(with_dialog(sim, t, spec.dialog.clone(), false));
            }
            if !must_solve {
                return Ok(with_dialog(sim, t, None, false));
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
            Ok(with_dialog(sim, t, spec.dialog.clone(), false))
        }
        _ => Err(EpisodeError::Task(match task {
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

/// The tasks a scene offers a reset, drawn only as they are needed (the seeded
/// stream is the same as drawing them all at once, since nothing else draws
/// from it in between).
enum Candidates {
    /// The task the reset names.
    Given(Option<Box<Task>>),
    /// Families in a seeded random order; the first feasible ones (at most
    /// `left` more) are uniform over the feasible families.
    Drawn {
        families: Vec<&'static str>,
        left: usize,
    },
}

impl Candidates {
    fn next(&mut self, world: &crate::world::World, rng: &mut ChaCha8Rng) -> Option<Task> {
        match self {
            Candidates::Given(t) => t.take().map(|t| *t),
            Candidates::Drawn { families, left } => {
                while *left > 0 && !families.is_empty() {
                    let f = families.swap_remove(rng.random_range(0..families.len()));
                    if let Some(t) = sample_task(world, f, rng) {
                        *left -= 1;
                        return Some(t);
                    }
                }
                None
            }
        }
    }
}

/// The chosen scene and task with a dialog (the task statement when `None`).
fn with_dialog(sim: Sim, task: Task, dialog: Option<Vec<Utterance>>, generated: bool) -> Start {
    let dialog = dialog.unwrap_or_else(|| statement(task.description().to_string()));
    Start {
        sim,
        goal: Goal::Task(task),
        dialog,
        generated,
    }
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

/// The solver's recent verdicts per start, so that a start solved once (a family
/// draw's probe, a reset repeated with the same seed and task) is not solved again.
/// A start is a pure function of (floorplan, seed, task), so a verdict kept here is
/// the verdict the solver would give again: caching changes nothing but the time.
mod solved {
    use crate::benchmark::generate::plan_dialog;
    use crate::benchmark::solve::plan_task;
    use crate::dialog::Utterance;
    use crate::task::Task;
    use crate::world::World;
    use std::cell::RefCell;
    use std::collections::VecDeque;

    /// Verdicts kept (the oldest is dropped first).
    const KEPT: usize = 32;

    /// (floorplan, seed, family, params).
    type Key = (u32, u64, &'static str, Vec<String>);

    /// Whether the solver completes the task; with the dialog written from its
    /// solution once one was asked for.
    #[derive(Clone)]
    enum Verdict {
        Unsolvable,
        Solvable(Option<Vec<Utterance>>),
    }

    thread_local! {
        /// Per thread, not behind a lock: a process forked while another thread
        /// held such a lock would wait for it forever.
        static KEEP: RefCell<VecDeque<(Key, Verdict)>> = const { RefCell::new(VecDeque::new()) };
    }

    fn key(task: &Task, world: &World, seed: u64) -> Key {
        debug_assert_eq!(world.seed, seed, "the world of the start's own seed");
        (world.floorplan, seed, task.family(), task.params().to_vec())
    }

    fn recall(k: &Key) -> Option<Verdict> {
        KEEP.with_borrow(|keep| keep.iter().find(|(q, _)| q == k).map(|(_, v)| v.clone()))
    }

    fn store(k: Key, v: Verdict) {
        KEEP.with_borrow_mut(|keep| {
            keep.retain(|(q, _)| *q != k);
            if keep.len() >= KEPT {
                keep.pop_front();
            }
            keep.push_back((k, v));
        });
    }

    /// [`plan_dialog`] of `task` in `world` (the world of its floorplan and `seed`).
    pub(super) fn dialog(task: &Task, world: &World, seed: u64) -> Option<Vec<Utterance>> {
        let k = key(task, world, seed);
        match recall(&k) {
            Some(Verdict::Unsolvable) => return None,
            Some(Verdict::Solvable(Some(d))) => return Some(d),
            _ => {}
        }
        let d = plan_dialog(task, world, seed);
        store(
            k,
            match &d {
                Some(d) => Verdict::Solvable(Some(d.clone())),
                None => Verdict::Unsolvable,
            },
        );
        d
    }

    /// Whether [`plan_task`] completes `task` in `world` (of its floorplan and `seed`).
    pub(super) fn solvable(task: &Task, world: &World, seed: u64) -> bool {
        let k = key(task, world, seed);
        if let Some(v) = recall(&k) {
            return matches!(v, Verdict::Solvable(_));
        }
        let ok = plan_task(task, world).is_some();
        store(
            k,
            if ok {
                Verdict::Solvable(None)
            } else {
                Verdict::Unsolvable
            },
        );
        ok
    }
}
