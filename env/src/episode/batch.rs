//! [`Batch`]: N episodes of one config stepped together on persistent worker
//! threads (the native vector envs).
//!
//! A round puts the jobs on one queue; the caller and the workers it wakes take
//! episodes off it until it is empty, resets (the long jobs) first and then the
//! rest in index order, so a long reset holds up only the thread running it and
//! does not start when the other threads are about to run dry. Between rounds a worker spins for [`SPIN`] (yielding
//! after a short busy spin) before it parks, as EnvPool's workers do, so steps that
//! follow each other closely start without a wake-up; a parked worker is woken
//! through its condvar.
//!
//! Invariants: the episodes are independent and each job runs on exactly one
//! thread, so the results equal N single episodes stepped in turn, whatever the
//! thread count or which thread took which episode; resets (and same-step
//! autoresets) run inside the round like steps, never afterwards on the caller; a
//! panic in a worker is re-raised on the caller.

use super::{EnvConfig, Episode, EpisodeError, Observation, ResetSpec};
use crate::action::Action;
use crate::sim::SimError;
use std::any::Any;
use std::panic::{self, AssertUnwindSafe};
use std::sync::atomic::{AtomicBool, AtomicU64, AtomicUsize, Ordering};
use std::sync::{Arc, Condvar, Mutex, MutexGuard};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

/// How long an idle worker (and the caller waiting for one) spins before parking.
pub const SPIN: Duration = Duration::from_micros(500);

/// What one episode does in a [`Batch::run`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Job {
    /// Take an action.
    Step(Action),
    /// Take a flat action (see [`Episode::decode_flat`]).
    Flat(i64),
    /// Start again with this seed.
    Reset(u64),
    /// Take an action and, if the episode ends with it, start again with the seed
    /// (Gymnasium's same-step autoreset; the ended episode's last observation and
    /// numbers are kept in [`Outcome::last`]).
    StepReset(Action, u64),
    /// [`Job::StepReset`] with a flat action.
    FlatReset(i64, u64),
}

/// The numbers of an episode the vector envs report per step.
#[derive(Clone, Debug, PartialEq)]
pub struct Numbers {
    /// Floorplan id.
    pub floorplan: u32,
    /// Scene seed.
    pub seed: u64,
    /// Steps taken.
    pub steps: u32,
    /// Failed actions.
    pub failures: u32,
    /// Goal conditions (satisfied, total).
    pub goal: (u32, u32),
    /// Goal progress.
    pub progress: f64,
    /// Whether the goal is met.
    pub success: bool,
    /// The last action's id (-1 after a reset).
    pub action: i64,
    /// Whether the last action succeeded (true after a reset).
    pub action_success: bool,
}

impl Numbers {
    /// The numbers of `ep` now.
    pub fn of(ep: &Episode) -> Numbers {
        Numbers {
            floorplan: ep.world().floorplan,
            seed: ep.world().seed,
            steps: ep.sim().steps(),
            failures: ep.sim().failures(),
            goal: ep.goal_conditions(),
            progress: ep.progress(),
            success: ep.success(),
            action: ep.last().map_or(-1, |r| i64::from(r.action.kind.id())),
            action_success: ep.last().is_none_or(|r| r.success),
        }
    }
}

/// What one episode returned.
#[derive(Clone, Debug)]
pub struct Outcome {
    /// The observation after the job.
    pub obs: Observation,
    /// The step's reward (0 after a reset).
    pub reward: f64,
    /// Whether the episode terminated.
    pub terminated: bool,
    /// Whether it was truncated.
    pub truncated: bool,
    /// The episode's numbers after the job.
    pub numbers: Numbers,
    /// After a same-step autoreset: the ended episode's observation and numbers.
    pub last: Option<(Observation, Numbers)>,
}

impl Episode {
    /// Runs one job; `spec` is used by resets.
    pub fn run(&mut self, job: Job, spec: &ResetSpec) -> Result<Outcome, EpisodeError> {
        let flat = |ep: &Episode, a: i64| {
            ep.decode_flat(a)
                .ok_or(EpisodeError::Action(SimError::UnknownAction(a)))
        };
        let (action, again) = match job {
            Job::Reset(seed) => {
                self.reset(seed, spec.clone())?;
                return Ok(self.outcome(0.0, false, false, None));
            }
            Job::Step(a) => (a, None),
            Job::Flat(a) => (flat(self, a)?, None),
            Job::StepReset(a, seed) => (a, Some(seed)),
            Job::FlatReset(a, seed) => (flat(self, a)?, Some(seed)),
        };
        let s = self.step(action)?;
        match again {
            Some(seed) if s.terminated || s.truncated => {
                let last = (self.observe(), Numbers::of(self));
                self.reset(seed, spec.clone())?;
                Ok(self.outcome(s.reward, s.terminated, s.truncated, Some(last)))
            }
            _ => Ok(self.outcome(s.reward, s.terminated, s.truncated, None)),
        }
    }

    fn outcome(
        &self,
        reward: f64,
        terminated: bool,
        truncated: bool,
        last: Option<(Observation, Numbers)>,
    ) -> Outcome {
        Outcome {
            obs: self.observe(),
            reward,
            terminated,
            truncated,
            numbers: Numbers::of(self),
            last,
        }
    }
}

/// One result per episode of a round (`None`: no job).
type Results = Vec<Option<Result<Outcome, EpisodeError>>>;

/// Locks a mutex whatever a panicking holder left behind (a panic is re-raised on
/// the caller and the vector env refuses further calls, so the data is not reused
/// as if whole).
fn lock<T>(m: &Mutex<T>) -> MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|e| e.into_inner())
}

/// The jobs of one round.
struct Round {
    jobs: Vec<Option<Job>>,
    /// The episodes with a job, in the order they are taken: resets first (they
    /// are the long jobs, so the threads end the round together), then the rest
    /// in index order.
    order: Vec<usize>,
    spec: ResetSpec,
}

impl Round {
    fn new(jobs: &[Option<Job>], spec: &ResetSpec) -> Round {
        let resets = jobs.iter().map(|j| matches!(j, Some(Job::Reset(_))));
        let (mut first, mut rest) = (Vec::new(), Vec::new());
        for (i, (job, reset)) in jobs.iter().zip(resets).enumerate() {
            match (job, reset) {
                (None, _) => {}
                (Some(_), true) => first.push(i),
                (Some(_), false) => rest.push(i),
            }
        }
        first.extend(rest);
        Round {
            jobs: jobs.to_vec(),
            order: first,
            spec: spec.clone(),
        }
    }
}

/// What the caller and the workers share: the episodes and the round's queue.
struct Pool {
    episodes: Vec<Mutex<Episode>>,
    /// One slot per episode for the round's results.
    results: Vec<Mutex<Option<Result<Outcome, EpisodeError>>>>,
    round: Mutex<Option<Arc<Round>>>,
    /// The next episode index of the round to take.
    next: AtomicUsize,
}

impl Pool {
    /// Takes episodes of the round off the queue until it is empty.
    fn drain(&self, round: &Round) {
        loop {
            let k = self.next.fetch_add(1, Ordering::AcqRel);
            let Some(&i) = round.order.get(k) else {
                return;
            };
            if let Some(job) = round.jobs[i] {
                let r = lock(&self.episodes[i]).run(job, &round.spec);
                *lock(&self.results[i]) = Some(r);
            }
        }
    }
}

/// One worker's signals.
struct Signal {
    /// Rounds posted and finished (the worker waits for `posted > finished`).
    posted: AtomicU64,
    finished: AtomicU64,
    /// Whether the worker is (about to be) parked on `wake`.
    parked: AtomicBool,
    wake: Condvar,
    /// Whether the caller is parked on `done`.
    waiting: AtomicBool,
    done: Condvar,
    /// The panic of the worker's last round, if any.
    panic: Mutex<Option<Box<dyn Any + Send>>>,
    /// Guards the condvars' waits.
    gate: Mutex<()>,
    stop: AtomicBool,
}

impl Signal {
    fn new() -> Signal {
        Signal {
            posted: AtomicU64::new(0),
            finished: AtomicU64::new(0),
            parked: AtomicBool::new(false),
            wake: Condvar::new(),
            waiting: AtomicBool::new(false),
            done: Condvar::new(),
            panic: Mutex::new(None),
            gate: Mutex::new(()),
            stop: AtomicBool::new(false),
        }
    }
}

/// Spins up to [`SPIN`] for `ready`; false if it did not come. After a short
/// busy spin it yields between checks, so on a machine with more runnable threads
/// than cores the spinning thread does not hold a core the other side needs.
fn spin_until(ready: impl Fn() -> bool) -> bool {
    let start = Instant::now();
    let mut k = 0u32;
    loop {
        if ready() {
            return true;
        }
        k = k.wrapping_add(1);
        if k < 256 {
            std::hint::spin_loop();
            continue;
        }
        std::thread::yield_now();
        if k.is_multiple_of(16) && start.elapsed() >= SPIN {
            return ready();
        }
    }
}

/// A worker's loop: wait for a round (spin, then park), drain its queue, report.
fn worker(pool: Arc<Pool>, sig: Arc<Signal>) {
    let mut seen = 0u64;
    loop {
        // SeqCst with the caller's post and `parked` check: a post is seen or woken.
        let posted = || sig.posted.load(Ordering::SeqCst) > seen || sig.stop.load(Ordering::SeqCst);
        if !spin_until(posted) {
            let mut gate = lock(&sig.gate);
            sig.parked.store(true, Ordering::SeqCst);
            while !posted() {
                gate = sig.wake.wait(gate).unwrap_or_else(|e| e.into_inner());
            }
            sig.parked.store(false, Ordering::SeqCst);
        }
        if sig.stop.load(Ordering::SeqCst) {
            return;
        }
        seen = sig.posted.load(Ordering::SeqCst);
        let round = lock(&pool.round).clone();
        if let Some(round) = round {
            if let Err(p) = panic::catch_unwind(AssertUnwindSafe(|| pool.drain(&round))) {
                *lock(&sig.panic) = Some(p);
            }
        }
        let _gate = lock(&sig.gate);
        sig.finished.store(seen, Ordering::SeqCst);
        if sig.waiting.load(Ordering::SeqCst) {
            sig.done.notify_one();
        }
    }
}

/// N episodes stepped together (see the module docs).
pub struct Batch {
    pool: Arc<Pool>,
    signals: Vec<Arc<Signal>>,
    workers: Vec<JoinHandle<()>>,
}

impl Batch {
    /// `n` episodes of `cfg` (placeholders in floorplan 1 with no dialog until
    /// reset) on `threads` threads, the caller's included (0: one per core; never
    /// more than `n`).
    pub fn new(cfg: EnvConfig, n: usize, threads: usize) -> Result<Batch, EpisodeError> {
        if n == 0 {
            return Err(EpisodeError::Option("num_envs must be at least 1".into()));
        }
        let threads = match threads {
            0 => std::thread::available_parallelism().map_or(1, |t| t.get()),
            t => t,
        }
        .min(n);
        let placeholder = ResetSpec {
            floorplan: Some(1),
            task: None,
            dialog: Some(Vec::new()),
        };
        let first = Episode::new(cfg, 0, placeholder)?;
        let pool = Arc::new(Pool {
            episodes: (0..n).map(|_| Mutex::new(first.clone())).collect(),
            results: (0..n).map(|_| Mutex::new(None)).collect(),
            round: Mutex::new(None),
            next: AtomicUsize::new(0),
        });
        let mut batch = Batch {
            pool,
            signals: Vec::new(),
            workers: Vec::new(),
        };
        for k in 1..threads {
            let (p, sig) = (Arc::clone(&batch.pool), Arc::new(Signal::new()));
            let s = Arc::clone(&sig);
            let handle = std::thread::Builder::new()
                .name(format!("hearth-batch-{k}"))
                .spawn(move || worker(p, s))
                // Dropping `batch` stops the workers already started.
                .map_err(|e| EpisodeError::Threads(threads, e.to_string()))?;
            batch.signals.push(sig);
            batch.workers.push(handle);
        }
        Ok(batch)
    }

    /// Number of episodes.
    pub fn len(&self) -> usize {
        self.pool.episodes.len()
    }

    /// Whether there are none (never, once built).
    pub fn is_empty(&self) -> bool {
        self.pool.episodes.is_empty()
    }

    /// Threads stepping the episodes (the caller's included).
    pub fn threads(&self) -> usize {
        self.workers.len() + 1
    }

    /// `f` of every episode, in order.
    pub fn map<R>(&self, mut f: impl FnMut(&Episode) -> R) -> Vec<R> {
        self.pool.episodes.iter().map(|e| f(&lock(e))).collect()
    }

    /// `f` of episode `i`, `None` out of range.
    pub fn with<R>(&self, i: usize, f: impl FnOnce(&Episode) -> R) -> Option<R> {
        self.pool.episodes.get(i).map(|e| f(&lock(e)))
    }

    /// Runs `jobs[i]` on episode `i` (`None`: left alone): the caller and the
    /// workers take episodes off one queue until it is empty, resets first, then
    /// the others in index order (one long reset holds up only the thread
    /// running it, and never starts last); results in episode order.
    pub fn run(&mut self, jobs: &[Option<Job>], spec: &ResetSpec) -> Results {
        assert_eq!(jobs.len(), self.len(), "one job slot per episode");
        let round = Arc::new(Round::new(jobs, spec));
        *lock(&self.pool.round) = Some(Arc::clone(&round));
        self.pool.next.store(0, Ordering::SeqCst);
        let busy = jobs.iter().filter(|j| j.is_some()).count();
        // Wake no more workers than there are jobs besides the caller's first.
        let helpers = self.signals.len().min(busy.saturating_sub(1));
        for sig in &self.signals[..helpers] {
            sig.posted.fetch_add(1, Ordering::SeqCst);
            if sig.parked.load(Ordering::SeqCst) {
                // Taking the gate orders this wake-up after the worker's check.
                let _gate = lock(&sig.gate);
                sig.wake.notify_one();
            }
        }
        // A panic here waits for the workers like any round's end, so no worker is
        // still on this round when the next one starts.
        let mine = panic::catch_unwind(AssertUnwindSafe(|| self.pool.drain(&round)));
        let mut panicked = mine.err();
        for sig in &self.signals[..helpers] {
            let round = sig.posted.load(Ordering::SeqCst);
            let ready = || sig.finished.load(Ordering::SeqCst) >= round;
            if !spin_until(ready) {
                let mut gate = lock(&sig.gate);
                sig.waiting.store(true, Ordering::SeqCst);
                while !ready() {
                    gate = sig.done.wait(gate).unwrap_or_else(|e| e.into_inner());
                }
                sig.waiting.store(false, Ordering::SeqCst);
            }
            if let Some(p) = lock(&sig.panic).take() {
                panicked.get_or_insert(p);
            }
        }
        *lock(&self.pool.round) = None;
        if let Some(p) = panicked {
            panic::resume_unwind(p);
        }
        self.pool.results.iter().map(|r| lock(r).take()).collect()
    }
}

impl Drop for Batch {
    fn drop(&mut self) {
        for sig in &self.signals {
            sig.stop.store(true, Ordering::SeqCst);
            let _gate = lock(&sig.gate);
            sig.wake.notify_one();
        }
        for w in self.workers.drain(..) {
            // A worker that panicked outside a round has nothing left to report.
            let _ = w.join();
        }
    }
}
