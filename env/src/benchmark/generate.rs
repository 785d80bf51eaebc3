//! The deterministic game generator: splits of floorplans, one game from
//! (floorplan, seed, family), and whole splits of games with their EDH and TfD
//! instances.
//!
//! Splits: of each room type's 30 floorplans, the first 24 ids
//! (1-24, 201-224, 301-324, 401-424) are "seen" and serve train, valid_seen and
//! test_seen; the last 6 (25-30, 225-230, 325-330, 425-430) are "unseen" and
//! serve valid_unseen and test_unseen only. Seen splits share floorplans but
//! never scene seeds (the split is mixed into every seed).
//!
//! A game starts from exactly `Sim::new(floorplan, seed)`: tasks are sampled
//! with [`sample_task`] only (never the staged variant, which edits the world),
//! so [`Game::replay`] reproduces the generated scene. The expert executes the
//! plan of [`solve::plan_task`] one step at a time; the dialog comes from
//! [`dialog::generate`] over the executed steps; the commander makes a
//! ProgressCheck at the start, after every [`CHECK_EVERY`] interaction steps and
//! at the end. Invariant: the output depends only on the arguments (seeded
//! `ChaCha8Rng`s, ordered maps), and every slot of a split is generated
//! independently from (split, base seed, slot index).

use super::edh::{self, EdhInstance, TfdInstance};
use super::game::{CommanderCall, Game, Recorder, TaskSpec};
use super::solve::{self, target_class};
use super::tatc::TatcInstance;
use crate::dialog::{self, Style};
use crate::expert::{Expert, Mode};
use crate::scene::{self, RoomType, FLOORPLANS_PER_ROOM};
use crate::sim::Sim;
use crate::task::families::FAMILIES;
use crate::task::{sample_task, Task};
use crate::world::World;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use std::collections::BTreeMap;
use std::fmt;
use std::str::FromStr;
use std::sync::atomic::{AtomicUsize, Ordering};

/// Version of the generator's output: bumped whenever the same arguments would
/// give different games (scenes, tasks, expert, dialog, cutting), so that a
/// dataset on disk is never mixed with a build that would generate another.
pub const GENERATOR_VERSION: u32 = 3;
/// Floorplans per room type reserved for the unseen splits (the last ids).
pub const UNSEEN_PER_ROOM: u32 = 6;
/// The commander checks progress after this many interaction steps.
pub const CHECK_EVERY: usize = 3;
/// Attempts (family, seed) per split slot before the slot is given up.
pub const ATTEMPTS_PER_SLOT: u64 = 6;

/// A dataset split.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Split {
    /// Training games (seen floorplans).
    Train,
    /// Validation on seen floorplans.
    ValidSeen,
    /// Validation on unseen floorplans.
    ValidUnseen,
    /// Test on seen floorplans.
    TestSeen,
    /// Test on unseen floorplans.
    TestUnseen,
}

impl Split {
    /// All splits.
    pub const ALL: [Split; 5] = [
        Split::Train,
        Split::ValidSeen,
        Split::ValidUnseen,
        Split::TestSeen,
        Split::TestUnseen,
    ];
    /// Its name: "train", "valid_seen", "valid_unseen", "test_seen", "test_unseen".
    pub fn name(self) -> &'static str {
        match self {
            Split::Train => "train",
            Split::ValidSeen => "valid_seen",
            Split::ValidUnseen => "valid_unseen",
            Split::TestSeen => "test_seen",
            Split::TestUnseen => "test_unseen",
        }
    }
    /// Whether it draws from the unseen floorplans.
    pub fn unseen(self) -> bool {
        matches!(self, Split::ValidUnseen | Split::TestUnseen)
    }
}

impl fmt::Display for Split {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// An unknown split name.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error(
    "unknown split {0:?}: expected one of train, valid_seen, valid_unseen, test_seen, test_unseen"
)]
pub struct SplitError(pub String);

impl FromStr for Split {
    type Err = SplitError;
    fn from_str(s: &str) -> Result<Split, SplitError> {
        Split::ALL
            .into_iter()
            .find(|x| x.name() == s)
            .ok_or_else(|| SplitError(s.to_string()))
    }
}

/// The floorplans of a split, ascending (see the module docs).
pub fn split_floorplans(split: Split) -> Vec<u32> {
    let seen = FLOORPLANS_PER_ROOM - UNSEEN_PER_ROOM;
    let range = if split.unseen() {
        seen + 1..=FLOORPLANS_PER_ROOM
    } else {
        1..=seen
    };
    RoomType::ALL
        .iter()
        .flat_map(|r| range.clone().map(move |i| r.base_id() + i))
        .collect()
}

/// Why a (floorplan, seed, family) gave no game.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum Rejection {
    /// The home could not be built.
    #[error("scene: {0}")]
    Scene(String),
    /// The scene supports no unsatisfied task of the family (or it is unknown).
    #[error("no task of this family in this scene")]
    Infeasible,
    /// The solver cannot plan the task.
    #[error("the task cannot be planned")]
    Unsolvable,
    /// The expert failed or left the task unsatisfied.
    #[error("expert failed: {reason}")]
    ExpertFailed {
        /// What went wrong.
        reason: String,
    },
    /// The recorded game could not be cut into instances.
    #[error("cut: {0}")]
    Cut(String),
}

/// One generated game with its task and instances.
#[derive(Clone, Debug, PartialEq)]
pub struct GeneratedGame {
    /// The record.
    pub game: Game,
    /// The task.
    pub task: Task,
    /// Its EDH instances.
    pub edh: Vec<EdhInstance>,
    /// Its TfD instance.
    pub tfd: TfdInstance,
}

/// A 64-bit mix (splitmix64 finaliser): derived seeds from several parts.
pub fn mix(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// How a generated game's dialog is worded.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Hash)]
pub enum Dialogs {
    /// The dataset's dialogs ([`Style::default`]).
    #[default]
    Standard,
    /// With the varied turns of [`Style::varied`] as well: indirect and
    /// two-part task statements, several steps in one message, the
    /// commander's slips, TEACh players' object names, unsure hints and late
    /// answers. The same homes, tasks and actions; EDH segments, which end at
    /// dialog acts, follow the reworded turns.
    Varied,
}

impl Dialogs {
    /// Every dialog style, in order.
    pub const ALL: [Dialogs; 2] = [Dialogs::Standard, Dialogs::Varied];

    /// Its name ("standard", "varied").
    pub fn name(self) -> &'static str {
        match self {
            Dialogs::Standard => "standard",
            Dialogs::Varied => "varied",
        }
    }

    /// The generator's style.
    pub fn style(self) -> Style {
        match self {
            Dialogs::Standard => Style::default(),
            Dialogs::Varied => Style::varied(),
        }
    }
}

impl FromStr for Dialogs {
    type Err = String;
    fn from_str(s: &str) -> Result<Dialogs, String> {
        Dialogs::ALL
            .into_iter()
            .find(|d| d.name() == s)
            .ok_or_else(|| {
                format!("unknown dialog style {s:?}: expected \"standard\" or \"varied\"")
            })
    }
}

/// Generates one game of `family` in (floorplan, seed), played by an expert in
/// `mode`; its id is `id`.
pub fn generate_game(
    id: &str,
    floorplan: u32,
    seed: u64,
    family: &str,
    mode: Mode,
) -> Result<GeneratedGame, Rejection> {
    generate_game_with(id, floorplan, seed, family, mode, Dialogs::Standard)
}

/// [`generate_game`] with dialogs worded as `dialogs` says.
pub fn generate_game_with(
    id: &str,
    floorplan: u32,
    seed: u64,
    family: &str,
    mode: Mode,
    dialogs: Dialogs,
) -> Result<GeneratedGame, Rejection> {
    let world = scene::generate(floorplan, seed).map_err(|e| Rejection::Scene(e.to_string()))?;
    let mut rng = ChaCha8Rng::seed_from_u64(mix(seed ^ 0x7a5c));
    let task = sample_task(&world, family, &mut rng).ok_or(Rejection::Infeasible)?;
    play_task_with(id, floorplan, seed, task, mode, dialogs)
}

/// Plays `task` in (floorplan, seed) with an expert in `mode` and records the
/// game (dialog, commander calls, EDH and TfD instances); its id is `id`. The
/// task may be any valid task (e.g. one a user wrote); it is rejected as
/// [`Rejection::Infeasible`] when already satisfied at the start.
pub fn play_task(
    id: &str,
    floorplan: u32,
    seed: u64,
    task: Task,
    mode: Mode,
) -> Result<GeneratedGame, Rejection> {
    play_task_with(id, floorplan, seed, task, mode, Dialogs::Standard)
}

/// [`play_task`] with dialogs worded as `dialogs` says.
pub fn play_task_with(
    id: &str,
    floorplan: u32,
    seed: u64,
    task: Task,
    mode: Mode,
    dialogs: Dialogs,
) -> Result<GeneratedGame, Rejection> {
    let mut sim = Sim::new(floorplan, seed).map_err(|e| Rejection::Scene(e.to_string()))?;
    let initial = sim.world().clone();
    if task.is_satisfied(&initial) {
        return Err(Rejection::Infeasible);
    }
    let steps = solve::plan_task(&task, &initial).ok_or(Rejection::Unsolvable)?;
    let spec = TaskSpec {
        family: task.family().to_string(),
        params: task.params().to_vec(),
    };
    let mut rec = Recorder::new(id, floorplan, seed, spec);
    let mut expert = Expert::new(mode);
    let mut plan = Vec::with_capacity(steps.len());
    let mut calls = vec![CommanderCall {
        call: "ProgressCheck".into(),
        arg: None,
        at: 0,
    }];
    let (mut at, mut interactions) = (0u32, 0usize);
    for (i, &step) in steps.iter().enumerate() {
        let class = target_class(sim.world(), step);
        let results = match expert.run(&mut sim, &[step]) {
            Ok(r) => r,
            Err(e) => {
                return Err(Rejection::ExpertFailed {
                    reason: format!("step {i} ({step:?}): {}", e.reason),
                })
            }
        };
        for r in &results {
            rec.push(r);
        }
        plan.extend(solve::plan_step(&initial, class, sim.world(), step, at));
        at += results.len() as u32;
        if step.action().is_some() {
            interactions += 1;
            if interactions % CHECK_EVERY == 0 && i + 1 < steps.len() {
                calls.push(CommanderCall {
                    call: "ProgressCheck".into(),
                    arg: None,
                    at,
                });
            }
        }
    }
    if !task.is_satisfied(sim.world()) {
        let (done, total) = task.goal_conditions(sim.world());
        return Err(Rejection::ExpertFailed {
            reason: format!("task unsatisfied at the end ({done}/{total} goal conditions)"),
        });
    }
    calls.push(CommanderCall {
        call: "ProgressCheck".into(),
        arg: None,
        at,
    });
    let mut game = rec.finish(&sim);
    game.dialog = dialog::generate(
        &task,
        &initial,
        &plan,
        &mut dialog_rng(seed),
        &dialogs.style(),
    );
    game.commander = calls;
    let (edh, tfd) = edh::cut(&game, &task).map_err(|e| Rejection::Cut(e.to_string()))?;
    Ok(GeneratedGame {
        game,
        task,
        edh,
        tfd,
    })
}

/// The dialog of `task` in the world `initial` of (floorplan, `seed`), written
/// from the shortest-path expert's solution ([`solve::plan_task_traced`]): the
/// same generator, noise and random stream as [`play_task`]'s, so the texts
/// are those of a game with the same steps (the utterances' `at` count the
/// shortest run's actions). `None` when the solver cannot complete the task.
pub fn plan_dialog(task: &Task, initial: &World, seed: u64) -> Option<Vec<dialog::Utterance>> {
    let (_, plan) = solve::plan_task_traced(task, initial)?;
    Some(dialog::generate(
        task,
        initial,
        &plan,
        &mut dialog_rng(seed),
        &Style::default(),
    ))
}

/// The random stream a game's dialog is written with.
fn dialog_rng(seed: u64) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(mix(seed ^ 0xd1a1))
}

/// Options of [`generate_split_with`].
#[derive(Clone, Debug, PartialEq, Default)]
pub struct SplitConfig {
    /// Only these families (all of `FAMILIES` when `None`).
    pub families: Option<Vec<String>>,
    /// Shortest-path experts instead of human-like ones.
    pub shortest: bool,
    /// Worker threads (0: one per available core). Never changes the output.
    pub workers: usize,
    /// How the dialogs are worded.
    pub dialogs: Dialogs,
}

impl SplitConfig {
    /// The families slots cycle over, in order.
    pub fn families(&self) -> Vec<String> {
        match &self.families {
            Some(fs) => fs.clone(),
            None => FAMILIES.iter().map(|f| f.to_string()).collect(),
        }
    }
}

/// A generated split.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct SplitOutput {
    /// The games, in slot order.
    pub games: Vec<Game>,
    /// Their EDH instances.
    pub edh: Vec<EdhInstance>,
    /// Their TfD instances.
    pub tfd: Vec<TfdInstance>,
    /// Their TATC instances.
    pub tatc: Vec<TatcInstance>,
    /// Per family: (expert attempts on feasible tasks, rejected attempts).
    pub rejections: BTreeMap<String, (usize, usize)>,
}

/// One (floorplan, seed) drawn for a slot and what became of it.
#[derive(Clone, Debug, PartialEq)]
pub struct Attempt {
    /// The floorplan drawn.
    pub floorplan: u32,
    /// The scene seed drawn.
    pub seed: u64,
    /// `Ok` for the game, else why it gave none.
    pub outcome: Result<(), Rejection>,
}

impl Attempt {
    /// Whether the expert was tried (the scene supported the family).
    pub fn tried(&self) -> bool {
        !matches!(
            self.outcome,
            Err(Rejection::Infeasible) | Err(Rejection::Scene(_))
        )
    }
}

/// What one split slot gave.
#[derive(Clone, Debug, PartialEq)]
pub struct SlotOutcome {
    /// The slot's index.
    pub index: usize,
    /// The slot's family.
    pub family: String,
    /// The game, if an attempt succeeded.
    pub game: Option<GeneratedGame>,
    /// Every draw, in order (the last one gave the game, if any).
    pub attempts: Vec<Attempt>,
}

/// Floorplan draws per slot before the slot is given up.
pub const DRAWS_PER_SLOT: u64 = 64;

/// Generates slot `index` of a split. The slot's family is fixed: slots cycle
/// over `config.families()` in order, so families are balanced. Each draw takes
/// a fresh seed and a floorplan of the split (uniformly, from the seed); a draw
/// whose scene does not support the family is skipped, one that does is played by
/// the expert; the slot ends at the first game, after [`ATTEMPTS_PER_SLOT`]
/// expert attempts, or after [`DRAWS_PER_SLOT`] draws.
pub fn generate_slot(
    split: Split,
    base_seed: u64,
    index: usize,
    config: &SplitConfig,
) -> SlotOutcome {
    let fps = split_floorplans(split);
    let families = config.families();
    let family = families
        .get(index % families.len().max(1))
        .cloned()
        .unwrap_or_default();
    let id = format!("{}-{index:05}", split.name());
    let mut out = SlotOutcome {
        index,
        family: family.clone(),
        game: None,
        attempts: Vec::new(),
    };
    let mut tried = 0;
    for a in 0..DRAWS_PER_SLOT {
        if tried >= ATTEMPTS_PER_SLOT {
            break;
        }
        let seed = mix(mix(base_seed ^ ((split as u64) << 56)) ^ ((index as u64) << 8) ^ a);
        let floorplan = fps[(mix(seed ^ 0xf100) % fps.len() as u64) as usize];
        let mode = if config.shortest {
            Mode::Shortest
        } else {
            Mode::HumanLike { seed: mix(seed) }
        };
        let result = generate_game_with(&id, floorplan, seed, &family, mode, config.dialogs);
        let attempt = Attempt {
            floorplan,
            seed,
            outcome: result.as_ref().map(|_| ()).map_err(Clone::clone),
        };
        tried += attempt.tried() as u64;
        out.attempts.push(attempt);
        if let Ok(g) = result {
            out.game = Some(g);
            break;
        }
    }
    out
}

/// Generates slots `start..start + count` on `workers` threads (0: one per
/// core); the result is in slot order and does not depend on `workers`.
pub fn generate_slots(
    split: Split,
    base_seed: u64,
    start: usize,
    count: usize,
    config: &SplitConfig,
) -> Vec<SlotOutcome> {
    par_map(count, config.workers, |k| {
        generate_slot(split, base_seed, start + k, config)
    })
}

/// `f(0..n)` on `workers` threads (0: one per core); results in index order,
/// whatever the thread count. A panic in `f` is re-raised on the caller.
pub fn par_map<T: Send>(n: usize, workers: usize, f: impl Fn(usize) -> T + Sync) -> Vec<T> {
    let workers = match workers {
        0 => std::thread::available_parallelism().map_or(1, |w| w.get()),
        w => w,
    }
    .clamp(1, n.max(1));
    if workers == 1 {
        return (0..n).map(f).collect();
    }
    let next = AtomicUsize::new(0);
    let mut done: Vec<(usize, T)> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..workers)
            .map(|_| {
                scope.spawn(|| {
                    let mut mine = Vec::new();
                    loop {
                        let k = next.fetch_add(1, Ordering::Relaxed);
                        if k >= n {
                            break mine;
                        }
                        mine.push((k, f(k)));
                    }
                })
            })
            .collect();
        handles
            .into_iter()
            .flat_map(|h| h.join().unwrap_or_else(|p| std::panic::resume_unwind(p)))
            .collect()
    });
    done.sort_by_key(|(k, _)| *k);
    done.into_iter().map(|(_, s)| s).collect()
}

/// Generates `n_games` games of `split` with all families and human-like experts.
pub fn generate_split(
    split: Split,
    n_games: usize,
    base_seed: u64,
    progress: impl FnMut(usize, usize),
) -> SplitOutput {
    generate_split_with(split, n_games, base_seed, &SplitConfig::default(), progress)
}

/// Generates up to `n_games` games of `split`: slots 0, 1, ... in order until
/// `n_games` succeeded or `4 * n_games` slots were tried; `progress(done,
/// n_games)` is called as games come in. The output is the first `n_games`
/// successful slots, whatever `config.workers`.
pub fn generate_split_with(
    split: Split,
    n_games: usize,
    base_seed: u64,
    config: &SplitConfig,
    mut progress: impl FnMut(usize, usize),
) -> SplitOutput {
    let mut out = SplitOutput::default();
    let limit = n_games.saturating_mul(4);
    let chunk = 32;
    let mut start = 0;
    while out.games.len() < n_games && start < limit {
        let count = chunk.min(limit - start);
        for slot in generate_slots(split, base_seed, start, count, config) {
            if out.games.len() >= n_games {
                break;
            }
            out.absorb(slot);
            progress(out.games.len(), n_games);
        }
        start += count;
    }
    out
}

impl SplitOutput {
    /// Adds one slot's game (if any) and its attempts.
    pub fn absorb(&mut self, slot: SlotOutcome) {
        let e = self.rejections.entry(slot.family.clone()).or_insert((0, 0));
        for a in slot.attempts.iter().filter(|a| a.tried()) {
            e.0 += 1;
            e.1 += a.outcome.is_err() as usize;
        }
        if let Some(g) = slot.game {
            self.tatc.push(TatcInstance::from_tfd(&g.tfd));
            self.games.push(g.game);
            self.edh.extend(g.edh);
            self.tfd.push(g.tfd);
        }
    }
}

#[cfg(test)]
mod tests;
