//! [`Batch`]: N episodes of one config stepped together on persistent worker
//! threads (the native vector envs).
//!
//! The episodes are cut into one contiguous chunk per thread; the caller steps
//! chunk 0 itself and worker `k` owns chunk `k` for the batch's life. A round
//! posts every worker its jobs, runs chunk 0, then waits for the workers. Between
//! rounds a worker spins for [`SPIN`] before it parks (as EnvPool's workers do),
//! so the next round starts without a wake-up when steps follow each other
//! closely; a parked worker is woken through its condvar.
//!
//! Invariants: the episodes are independent and each is stepped by exactly one
//! thread, so the results equal N single episodes stepped in turn, whatever the
//! thread count; an episode given a reset job is reset on its own thread (resets
//! never wait for the caller); a panic in a worker is re-raised on the caller.

use super::{EnvConfig, Episode, EpisodeError, Observation, ResetSpec};
use crate::action::Action;
use crate::sim::SimError;
use std::any::Any;
use std::panic::{self, AssertUnwindSafe};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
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

/// Runs `jobs` on `eps` (same order).
fn work(eps: &mut [Episode], jobs: &[Option<Job>], spec: &ResetSpec) -> Results {
    eps.iter_mut()
        .zip(jobs)
        .map(|(ep, job)| job.map(|j| ep.run(j, spec)))
        .collect()
}

/// Locks a mutex whatever a panicking holder left behind (a panic is re-raised on
/// the caller and the vector env refuses further calls, so the data is not reused
/// as if whole).
fn lock<T>(m: &Mutex<T>) -> MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|e| e.into_inner())
}

/// A worker's mailbox: the round posted, its jobs, its results.
#[derive(Default)]
struct Mailbox {
    /// Jobs and reset spec of the posted round.
    jobs: Option<(Vec<Option<Job>>, ResetSpec)>,
    /// Results of the finished round, or the panic it raised.
    results: Option<Result<Results, Box<dyn Any + Send>>>,
}

/// What the caller and one worker share.
struct Slot {
    /// The worker's episodes (locked by the worker for a round, by the caller to read).
    episodes: Mutex<Vec<Episode>>,
    mail: Mutex<Mailbox>,
    /// Rounds posted and finished (the worker waits for `posted > finished`).
    posted: AtomicU64,
    finished: AtomicU64,
    /// Whether the worker is (about to be) parked on `wake`.
    parked: AtomicBool,
    wake: Condvar,
    /// Whether the caller is parked on `done`.
    waiting: AtomicBool,
    done: Condvar,
    stop: AtomicBool,
}

impl Slot {
    fn new(episodes: Vec<Episode>) -> Slot {
        Slot {
            episodes: Mutex::new(episodes),
            mail: Mutex::new(Mailbox::default()),
            posted: AtomicU64::new(0),
            finished: AtomicU64::new(0),
            parked: AtomicBool::new(false),
            wake: Condvar::new(),
            waiting: AtomicBool::new(false),
            done: Condvar::new(),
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

/// A worker's loop: wait for a round (spin, then park), run it, report.
fn worker(slot: Arc<Slot>) {
    let mut seen = 0u64;
    loop {
        // SeqCst with the caller's post and `parked` check: a post is seen or woken.
        let posted =
            || slot.posted.load(Ordering::SeqCst) > seen || slot.stop.load(Ordering::SeqCst);
        if !spin_until(posted) {
            let mut mail = lock(&slot.mail);
            slot.parked.store(true, Ordering::SeqCst);
            while !posted() {
                mail = slot.wake.wait(mail).unwrap_or_else(|e| e.into_inner());
            }
            slot.parked.store(false, Ordering::SeqCst);
        }
        if slot.stop.load(Ordering::SeqCst) {
            return;
        }
        seen = slot.posted.load(Ordering::SeqCst);
        let jobs = lock(&slot.mail).jobs.take();
        let out = panic::catch_unwind(AssertUnwindSafe(|| match &jobs {
            Some((jobs, spec)) => work(&mut lock(&slot.episodes), jobs, spec),
            None => Vec::new(),
        }));
        let mut mail = lock(&slot.mail);
        mail.results = Some(out);
        slot.finished.store(seen, Ordering::SeqCst);
        if slot.waiting.load(Ordering::SeqCst) {
            slot.done.notify_one();
        }
    }
}

/// N episodes stepped together (see the module docs).
pub struct Batch {
    /// Chunk 0 (the caller's), then one per worker, in episode order.
    slots: Vec<Arc<Slot>>,
    workers: Vec<JoinHandle<()>>,
    len: usize,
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
        let chunk = n.div_ceil(threads);
        let mut slots = Vec::new();
        let mut left = n;
        while left > 0 {
            let k = chunk.min(left);
            slots.push(Arc::new(Slot::new(vec![first.clone(); k])));
            left -= k;
        }
        let mut workers = Vec::new();
        for (k, slot) in slots.iter().enumerate().skip(1) {
            let s = Arc::clone(slot);
            let handle = std::thread::Builder::new()
                .name(format!("hearth-batch-{k}"))
                .spawn(move || worker(s))
                .map_err(|e| EpisodeError::Threads(threads, e.to_string()));
            match handle {
                Ok(h) => workers.push(h),
                Err(e) => {
                    // Stop the workers already started before failing.
                    drop(Batch {
                        slots,
                        workers,
                        len: n,
                    });
                    return Err(e);
                }
            }
        }
        Ok(Batch {
            slots,
            workers,
            len: n,
        })
    }

    /// Number of episodes.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether there are none (never, once built).
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Threads stepping the episodes (the caller's included).
    pub fn threads(&self) -> usize {
        self.slots.len()
    }

    /// `f` of every episode, in order.
    pub fn map<R>(&self, mut f: impl FnMut(&Episode) -> R) -> Vec<R> {
        let mut out = Vec::with_capacity(self.len);
        for s in &self.slots {
            out.extend(lock(&s.episodes).iter().map(&mut f));
        }
        out
    }

    /// `f` of episode `i`, `None` out of range.
    pub fn with<R>(&self, i: usize, f: impl FnOnce(&Episode) -> R) -> Option<R> {
        let mut i = i;
        for s in &self.slots {
            let eps = lock(&s.episodes);
            if i < eps.len() {
                return Some(f(&eps[i]));
            }
            i -= eps.len();
        }
        None
    }

    /// Runs `jobs[i]` on episode `i` (`None`: left alone), each chunk on its own
    /// thread; results in episode order.
    pub fn run(&mut self, jobs: &[Option<Job>], spec: &ResetSpec) -> Results {
        assert_eq!(jobs.len(), self.len, "one job slot per episode");
        let sizes: Vec<usize> = self.slots.iter().map(|s| lock(&s.episodes).len()).collect();
        let mut at = sizes[0];
        let mut posted = Vec::new();
        for (s, &k) in self.slots.iter().zip(&sizes).skip(1) {
            let mine = &jobs[at..at + k];
            at += k;
            if mine.iter().all(Option::is_none) {
                posted.push(false);
                continue;
            }
            lock(&s.mail).jobs = Some((mine.to_vec(), spec.clone()));
            s.posted.fetch_add(1, Ordering::SeqCst);
            if s.parked.load(Ordering::SeqCst) {
                // Taking the lock orders this wake-up after the worker's check.
                let _mail = lock(&s.mail);
                s.wake.notify_one();
            }
            posted.push(true);
        }
        let mut out = work(&mut lock(&self.slots[0].episodes), &jobs[..sizes[0]], spec);
        let mut panicked = None;
        for ((s, &k), was) in self.slots.iter().zip(&sizes).skip(1).zip(posted) {
            if !was {
                out.extend((0..k).map(|_| None));
                continue;
            }
            let round = s.posted.load(Ordering::Acquire);
            let ready = || s.finished.load(Ordering::SeqCst) >= round;
            if !spin_until(ready) {
                let mut mail = lock(&s.mail);
                s.waiting.store(true, Ordering::SeqCst);
                while !ready() {
                    mail = s
                        .done
                        .wait_timeout(mail, Duration::from_millis(1))
                        .unwrap_or_else(|e| e.into_inner())
                        .0;
                }
                s.waiting.store(false, Ordering::SeqCst);
            }
            match lock(&s.mail).results.take() {
                Some(Ok(r)) => out.extend(r),
                Some(Err(p)) => {
                    panicked.get_or_insert(p);
                    out.extend((0..k).map(|_| None));
                }
                None => out.extend((0..k).map(|_| None)),
            }
        }
        if let Some(p) = panicked {
            panic::resume_unwind(p);
        }
        out
    }
}

impl Drop for Batch {
    fn drop(&mut self) {
        for s in self.slots.iter().skip(1) {
            s.stop.store(true, Ordering::SeqCst);
            let _mail = lock(&s.mail);
            s.wake.notify_one();
        }
        for w in self.workers.drain(..) {
            // A worker that panicked outside a round has nothing left to report.
            let _ = w.join();
        }
    }
}
