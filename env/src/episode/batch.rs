//! [`Batch`]: N episodes of one config stepped together on persistent worker
//! threads (the native vector envs).
//!
//! A round puts the jobs on its own queue; the caller and the workers it wakes
//! take episodes off it until it is empty, resets (the long jobs) first and then
//! the rest in index order, so a long reset holds up only the thread running it
//! and does not start when the other threads are about to run dry. The call
//! returns when the round's last job is done.
//!
//! Between rounds an idle worker builds starts ahead: [`Batch::prepare`] names
//! the seed of each episode's next plain reset (the vector env knows it: it is
//! the next draw of the env's seed stream), a worker builds that start
//! (`Episode::new`, a pure function of config, seed and options) while the
//! caller is away, and the reset then takes it instead of building it in the
//! round. A worker with nothing to do spins for [`SPIN`] (yielding after a short
//! busy spin) before it parks, as EnvPool's workers do, so steps that follow
//! each other closely start without a wake-up; a parked worker is woken through
//! its condvar.
//!
//! Invariants: the episodes are independent, each job runs on exactly one
//! thread and a start built ahead is the start the reset would build, so the
//! results equal N single episodes stepped in turn, whatever the thread count,
//! which thread took which episode or whether a start was built ahead; resets
//! (and same-step autoresets) run inside the round like steps, never afterwards
//! on the caller; a panic in a job is re-raised on the caller.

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
        self.run_prepared(job, spec, &mut None)
    }

    /// [`Episode::run`], where a reset takes `prepared` (the start it would make,
    /// built beforehand) when there is one; it is left there when unused.
    fn run_prepared(
        &mut self,
        job: Job,
        spec: &ResetSpec,
        prepared: &mut Option<Box<Episode>>,
    ) -> Result<Outcome, EpisodeError> {
        let flat = |ep: &Episode, a: i64| {
            ep.decode_flat(a)
                .ok_or(EpisodeError::Action(SimError::UnknownAction(a)))
        };
        let (action, again) = match job {
            Job::Reset(seed) => {
                self.start(seed, spec, prepared)?;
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
                self.start(seed, spec, prepared)?;
                Ok(self.outcome(s.reward, s.terminated, s.truncated, Some(last)))
            }
            _ => Ok(self.outcome(s.reward, s.terminated, s.truncated, None)),
        }
    }

    /// Starts again with `seed` and `spec`, from `prepared` when there is one.
    fn start(
        &mut self,
        seed: u64,
        spec: &ResetSpec,
        prepared: &mut Option<Box<Episode>>,
    ) -> Result<(), EpisodeError> {
        match prepared.take() {
            Some(p) => *self = *p,
            None => self.reset(seed, spec.clone())?,
        }
        Ok(())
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

/// Waits on `c` whatever a panicking holder left behind.
fn wait<'a, T>(c: &Condvar, g: MutexGuard<'a, T>) -> MutexGuard<'a, T> {
    c.wait(g).unwrap_or_else(|e| e.into_inner())
}

/// The jobs of one round and its own queue and counters (a worker that joins a
/// round late finds its queue empty, whatever round runs by then).
struct Round {
    jobs: Vec<Option<Job>>,
    /// The episodes with a job, in the order they are taken: resets first (they
    /// are the long jobs, so the threads end the round together), then the rest
    /// in index order.
    order: Vec<usize>,
    spec: ResetSpec,
    /// The next position of `order` to take.
    next: AtomicUsize,
    /// Jobs finished.
    done: AtomicUsize,
    /// The first panic of a job, re-raised on the caller.
    panic: Mutex<Option<Box<dyn Any + Send>>>,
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
            next: AtomicUsize::new(0),
            done: AtomicUsize::new(0),
            panic: Mutex::new(None),
        }
    }

    fn finished(&self) -> bool {
        self.done.load(Ordering::SeqCst) >= self.order.len()
    }
}

/// An episode's next start, built ahead by an idle worker: the seed its next
/// plain reset will use (`want`), whether a thread holds it (a worker building
/// it, or a round's job that may reset with it), and the start once built (its
/// seed is `want`).
#[derive(Default)]
struct Ahead {
    want: Option<u64>,
    busy: bool,
    ready: Option<Box<Episode>>,
}

impl Ahead {
    /// Whether it waits for a worker to build it.
    fn pending(&self) -> bool {
        self.want.is_some() && !self.busy && self.ready.is_none()
    }
}

/// An episode's [`Ahead`] and the signal that a thread let go of it.
#[derive(Default)]
struct Slot {
    ahead: Mutex<Ahead>,
    freed: Condvar,
}

/// What the caller and the workers share: the episodes, their next starts and
/// the round.
struct Pool {
    cfg: EnvConfig,
    episodes: Vec<Mutex<Episode>>,
    slots: Vec<Slot>,
    /// How many slots are pending (kept exact under their locks).
    pending: AtomicUsize,
    /// One slot per episode for the round's results.
    results: Vec<Mutex<Option<Result<Outcome, EpisodeError>>>>,
    round: Mutex<Option<Arc<Round>>>,
    /// Rounds posted so far.
    posted: AtomicU64,
    /// Whether the caller is parked on `done`, waiting for a round's last job.
    waiting: AtomicBool,
    done: Condvar,
    /// Guards the parks on `done`.
    gate: Mutex<()>,
}

impl Pool {
    /// Counts a slot's change from pending `was` to pending `now`.
    fn count(&self, was: bool, now: bool) {
        match (was, now) {
            (false, true) => {
                self.pending.fetch_add(1, Ordering::SeqCst);
            }
            (true, false) => {
                self.pending.fetch_sub(1, Ordering::SeqCst);
            }
            _ => {}
        }
    }

    /// Changes episode `i`'s slot with `f`, keeping the pending count.
    fn update<R>(&self, i: usize, f: impl FnOnce(&mut Ahead) -> R) -> R {
        let mut a = lock(&self.slots[i].ahead);
        let was = a.pending();
        let r = f(&mut a);
        self.count(was, a.pending());
        r
    }

    /// Takes jobs of `round` off its queue until it is empty. A job whose start a
    /// worker is still building waits until the queue is empty (other jobs first).
    fn drain(&self, round: &Round) {
        let mut later = Vec::new();
        loop {
            let k = round.next.fetch_add(1, Ordering::SeqCst);
            let Some(&i) = round.order.get(k) else {
                break;
            };
            match round.jobs[i] {
                Some(job) if self.being_built(i, job, round) => later.push((i, job)),
                job => self.finish(i, job, round),
            }
        }
        for (i, job) in later {
            self.finish(i, Some(job), round);
        }
    }

    /// Runs a job of `round` (catching its panic) and counts it done; the last
    /// job wakes the caller if it sleeps (the gate orders this after its check).
    fn finish(&self, i: usize, job: Option<Job>, round: &Round) {
        if let Some(job) = job {
            let ran = panic::catch_unwind(AssertUnwindSafe(|| self.run_job(i, job, round)));
            if let Err(p) = ran {
                lock(&round.panic).get_or_insert(p);
            }
        }
        if round.done.fetch_add(1, Ordering::SeqCst) + 1 == round.order.len()
            && self.waiting.load(Ordering::SeqCst)
        {
            let _gate = lock(&self.gate);
            self.done.notify_all();
        }
    }

    /// The seed a job may start episode `i` again with, when a start built ahead
    /// can serve it (plain resets only).
    fn restart_seed(job: Job, round: &Round) -> Option<u64> {
        match job {
            Job::Reset(s) | Job::StepReset(_, s) | Job::FlatReset(_, s) => Some(s),
            Job::Step(_) | Job::Flat(_) => None,
        }
        .filter(|_| round.spec == ResetSpec::default())
    }

    /// Whether a worker is building the start `job` may use.
    fn being_built(&self, i: usize, job: Job, round: &Round) -> bool {
        Self::restart_seed(job, round).is_some_and(|s| {
            let a = lock(&self.slots[i].ahead);
            a.busy && a.want == Some(s)
        })
    }

    /// Runs episode `i`'s job, with its start built ahead when it may reset.
    fn run_job(&self, i: usize, job: Job, round: &Round) {
        let seed = Self::restart_seed(job, round);
        let (held, mut prepared) = match seed {
            Some(s) => self.hold(i, s),
            None => (false, None),
        };
        let r = lock(&self.episodes[i]).run_prepared(job, &round.spec, &mut prepared);
        if held {
            let restarted =
                matches!(job, Job::Reset(_)) || r.as_ref().is_ok_and(|o| o.last.is_some());
            self.update(i, |a| {
                a.busy = false;
                if restarted {
                    (a.want, a.ready) = (None, None);
                } else {
                    a.ready = prepared;
                }
            });
            self.slots[i].freed.notify_all();
        }
        *lock(&self.results[i]) = Some(r);
    }

    /// For a job that may start episode `i` again with `seed`: when that start is
    /// wanted, holds the slot (waiting while a worker builds it) and takes the
    /// start if built. Returns whether it holds the slot, and the start.
    fn hold(&self, i: usize, seed: u64) -> (bool, Option<Box<Episode>>) {
        let slot = &self.slots[i];
        let mut a = lock(&slot.ahead);
        while a.busy && a.want == Some(seed) {
            a = wait(&slot.freed, a);
        }
        if a.want != Some(seed) {
            return (false, None);
        }
        let was = a.pending();
        a.busy = true;
        let ready = a.ready.take();
        self.count(was, a.pending());
        (true, ready)
    }

    /// Sets the seeds of the episodes' next plain starts (`None`: not known); a
    /// start built for another seed is dropped.
    fn want(&self, seeds: &[Option<u64>]) {
        for (i, &seed) in seeds.iter().enumerate() {
            self.update(i, |a| {
                if a.want != seed {
                    (a.want, a.ready) = (seed, None);
                }
            });
        }
    }

    /// Builds one pending start, if any; returns whether it did.
    fn build_ahead(&self) -> bool {
        let claimed = (0..self.slots.len()).find_map(|i| {
            self.update(i, |a| {
                a.pending().then(|| {
                    a.busy = true;
                    a.want
                })
            })
            .flatten()
            .map(|seed| (i, seed))
        });
        let Some((i, seed)) = claimed else {
            return false;
        };
        // A start that fails (or panics) is left to the reset, which reports it.
        let built = panic::catch_unwind(AssertUnwindSafe(|| {
            Episode::new(self.cfg.clone(), seed, ResetSpec::default()).ok()
        }))
        .ok()
        .flatten();
        self.update(i, |a| {
            a.busy = false;
            if a.want == Some(seed) {
                match built {
                    Some(ep) => a.ready = Some(Box::new(ep)),
                    // Neither built nor pending: no worker tries it again.
                    None => a.want = None,
                }
            }
        });
        self.slots[i].freed.notify_all();
        true
    }
}

/// One worker's parking place.
struct Signal {
    /// Whether the worker is (about to be) parked on `wake`.
    parked: AtomicBool,
    wake: Condvar,
    /// Guards the parks on `wake`.
    gate: Mutex<()>,
    stop: AtomicBool,
}

impl Signal {
    fn new() -> Signal {
        Signal {
            parked: AtomicBool::new(false),
            wake: Condvar::new(),
            gate: Mutex::new(()),
            stop: AtomicBool::new(false),
        }
    }

    /// Wakes the worker if it is parked (taking the gate orders this after its check).
    fn wake(&self) {
        if self.parked.load(Ordering::SeqCst) {
            let _gate = lock(&self.gate);
            self.wake.notify_one();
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

/// A worker's loop: wait for a round or a start to build (spin, then park), take
/// the round's jobs, or build one start.
fn worker(pool: Arc<Pool>, sig: Arc<Signal>) {
    let mut seen = 0u64;
    loop {
        // SeqCst with the caller's post and `parked` check: a post is seen or woken.
        let posted = || pool.posted.load(Ordering::SeqCst) > seen;
        let work = || {
            posted() || pool.pending.load(Ordering::SeqCst) > 0 || sig.stop.load(Ordering::SeqCst)
        };
        if !spin_until(work) {
            let mut gate = lock(&sig.gate);
            sig.parked.store(true, Ordering::SeqCst);
            while !work() {
                gate = wait(&sig.wake, gate);
            }
            sig.parked.store(false, Ordering::SeqCst);
        }
        if sig.stop.load(Ordering::SeqCst) {
            return;
        }
        if posted() {
            seen = pool.posted.load(Ordering::SeqCst);
            let round = lock(&pool.round).clone();
            if let Some(round) = round {
                pool.drain(&round);
            }
        } else if !pool.build_ahead() {
            std::thread::yield_now();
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
        let first = Episode::new(cfg.clone(), 0, placeholder)?;
        let pool = Arc::new(Pool {
            cfg,
            episodes: (0..n).map(|_| Mutex::new(first.clone())).collect(),
            slots: (0..n).map(|_| Slot::default()).collect(),
            pending: AtomicUsize::new(0),
            results: (0..n).map(|_| Mutex::new(None)).collect(),
            round: Mutex::new(None),
            posted: AtomicU64::new(0),
            waiting: AtomicBool::new(false),
            done: Condvar::new(),
            gate: Mutex::new(()),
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

    /// Tells the workers the seeds of the episodes' next plain starts (`None`:
    /// not known), so that between rounds they build them ahead; a plain reset
    /// with that seed then takes the built start (the very episode it would
    /// make). With one thread nothing is built ahead.
    pub fn prepare(&self, seeds: &[Option<u64>]) {
        assert_eq!(seeds.len(), self.len(), "one seed slot per episode");
        if self.signals.is_empty() {
            return;
        }
        self.pool.want(seeds);
        if self.pool.pending.load(Ordering::SeqCst) > 0 {
            for sig in &self.signals {
                sig.wake();
            }
        }
    }

    /// Starts built ahead and not yet used.
    pub fn prepared(&self) -> usize {
        self.pool
            .slots
            .iter()
            .filter(|s| lock(&s.ahead).ready.is_some())
            .count()
    }

    /// Runs `jobs[i]` on episode `i` (`None`: left alone): the caller and the
    /// workers take episodes off one queue until it is empty, resets first, then
    /// the others in index order (one long reset holds up only the thread
    /// running it, and never starts last); results in episode order. The call
    /// returns when every job is done; a worker still building a start ahead
    /// joins late or not at all.
    pub fn run(&mut self, jobs: &[Option<Job>], spec: &ResetSpec) -> Results {
        assert_eq!(jobs.len(), self.len(), "one job slot per episode");
        let round = Arc::new(Round::new(jobs, spec));
        *lock(&self.pool.round) = Some(Arc::clone(&round));
        self.pool.posted.fetch_add(1, Ordering::SeqCst);
        // Wake no more workers than there are jobs besides the caller's first.
        let helpers = self.signals.len().min(round.order.len().saturating_sub(1));
        for sig in &self.signals[..helpers] {
            sig.wake();
        }
        self.pool.drain(&round);
        if !spin_until(|| round.finished()) {
            let mut gate = lock(&self.pool.gate);
            self.pool.waiting.store(true, Ordering::SeqCst);
            while !round.finished() {
                gate = wait(&self.pool.done, gate);
            }
            self.pool.waiting.store(false, Ordering::SeqCst);
        }
        *lock(&self.pool.round) = None;
        if let Some(p) = lock(&round.panic).take() {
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
