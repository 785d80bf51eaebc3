//! [`Ahead`]: the next plain starts of one env built on a background thread
//! while the caller plays the current episode.
//!
//! A single env knows the seed of its next plain reset before the reset is
//! asked for (the next draw of its seed stream), and a start is a pure function
//! of (config, seed, options). [`Ahead::prepare`] names those seeds; one worker
//! thread builds them in order; [`Ahead::take`] hands a reset the start built
//! for its seed: built on the caller when the worker has not begun it, waited
//! for while the worker builds it; while it would wait, the caller builds a
//! later prepared start the worker has not begun, so both threads keep working.
//! A seed that was not prepared gets nothing, and the caller builds its start.
//!
//! Invariants: a start taken from here is the start `Episode::new(cfg, seed,
//! ResetSpec::default())` makes (the same function run elsewhere); each start is
//! built at most once and taken at most once; a start that panics while built
//! ahead is reported as not prepared, so the caller's own build raises the panic
//! where the caller handles it. After a fork the child does not use the parent's
//! worker (it has none); it starts its own.

use super::{EnvConfig, Episode, EpisodeError, ResetSpec};
use std::collections::VecDeque;
use std::panic::{self, AssertUnwindSafe};
use std::sync::mpsc;
use std::sync::{Arc, Condvar, Mutex};

/// Where one prepared start is.
enum State {
    /// Waiting for a thread.
    Queued,
    /// Being built.
    Building,
    /// Built.
    Done(Box<Result<Episode, EpisodeError>>),
    /// Its build panicked, or nobody wants it any more.
    Dropped,
}

/// One prepared start, shared with the worker.
struct Cell {
    state: Mutex<State>,
    ready: Condvar,
}

impl Cell {
    fn lock(&self) -> std::sync::MutexGuard<'_, State> {
        self.state.lock().unwrap_or_else(|e| e.into_inner())
    }

    /// Gives up a start nobody has begun (one being built is left to finish).
    fn give_up(&self) {
        let mut s = self.lock();
        if matches!(*s, State::Queued) {
            *s = State::Dropped;
        }
    }

    /// Claims a queued start for the calling thread.
    fn claim(&self) -> bool {
        let mut s = self.lock();
        if matches!(*s, State::Queued) {
            *s = State::Building;
            return true;
        }
        false
    }

    /// Builds the claimed start and publishes it.
    fn build(&self, cfg: &EnvConfig, seed: u64) {
        let r = panic::catch_unwind(AssertUnwindSafe(|| {
            Episode::new(cfg.clone(), seed, ResetSpec::default())
        }));
        let mut s = self.lock();
        *s = match r {
            Ok(r) => State::Done(Box::new(r)),
            Err(_) => State::Dropped,
        };
        self.ready.notify_all();
    }
}

/// The background thread and the process that started it.
struct Worker {
    jobs: mpsc::Sender<(u64, Arc<Cell>)>,
    pid: u32,
}

/// Starts of one env built ahead (see the module docs).
pub struct Ahead {
    cfg: EnvConfig,
    worker: Option<Worker>,
    /// Prepared seeds in the order they were named.
    pending: VecDeque<(u64, Arc<Cell>)>,
}

impl std::fmt::Debug for Ahead {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Ahead")
            .field("prepared", &self.prepared())
            .finish()
    }
}

impl Ahead {
    /// Nothing prepared; the worker starts with the first [`Ahead::prepare`].
    pub fn new(cfg: EnvConfig) -> Ahead {
        Ahead {
            cfg,
            worker: None,
            pending: VecDeque::new(),
        }
    }

    /// The seeds prepared and not yet taken, in order.
    pub fn prepared(&self) -> Vec<u64> {
        self.pending.iter().map(|(s, _)| *s).collect()
    }

    /// The prepared seeds whose starts are built and waiting to be taken.
    pub fn built(&self) -> Vec<u64> {
        self.pending
            .iter()
            .filter(|(_, c)| matches!(*c.lock(), State::Done(_)))
            .map(|(s, _)| *s)
            .collect()
    }

    /// In a forked child, lets go of the parent's worker and cells without
    /// touching them (the thread does not exist here, and the channel and cells
    /// may have been copied mid-use); whether it did.
    fn leave_forked(&mut self) -> bool {
        if self
            .worker
            .as_ref()
            .is_none_or(|w| w.pid == std::process::id())
        {
            return false;
        }
        std::mem::forget(self.worker.take());
        std::mem::forget(std::mem::take(&mut self.pending));
        true
    }

    /// The worker of this process, started if need be.
    fn worker(&mut self) -> &Worker {
        let pid = std::process::id();
        self.leave_forked();
        self.worker.get_or_insert_with(|| {
            let (tx, rx) = mpsc::channel::<(u64, Arc<Cell>)>();
            let cfg = self.cfg.clone();
            let spawned = std::thread::Builder::new()
                .name("hearth-ahead".into())
                .spawn(move || {
                    while let Ok((seed, cell)) = rx.recv() {
                        if cell.claim() {
                            cell.build(&cfg, seed);
                        }
                    }
                });
            // Without a thread the jobs stay queued, and the caller builds them.
            drop(spawned);
            Worker { jobs: tx, pid }
        })
    }

    /// Names the seeds of the next plain resets, soonest first: starts already
    /// prepared for these seeds are kept, the others given up, the new ones queued.
    pub fn prepare(&mut self, seeds: &[u64]) {
        let old = std::mem::take(&mut self.pending);
        let mut keep: Vec<(u64, Arc<Cell>)> = Vec::new();
        for (s, cell) in old {
            if seeds.contains(&s) && !keep.iter().any(|(k, _)| *k == s) {
                keep.push((s, cell));
            } else {
                cell.give_up();
            }
        }
        for &s in seeds {
            if self.pending.iter().any(|(k, _)| *k == s) {
                continue;
            }
            let cell = match keep.iter().position(|(k, _)| *k == s) {
                Some(i) => keep.swap_remove(i).1,
                None => {
                    let cell = Arc::new(Cell {
                        state: Mutex::new(State::Queued),
                        ready: Condvar::new(),
                    });
                    // A send fails only when the worker is gone; the caller builds.
                    let _ = self.worker().jobs.send((s, cell.clone()));
                    cell
                }
            };
            self.pending.push_back((s, cell));
        }
    }

    /// The start prepared for `seed`: built here when nobody has begun it, waited
    /// for while the worker builds it (the caller building a later queued start
    /// meanwhile); `None` when `seed` was not prepared or its build panicked. The
    /// starts prepared before `seed` are given up.
    pub fn take(&mut self, seed: u64) -> Option<Result<Episode, EpisodeError>> {
        if self.leave_forked() {
            return None;
        }
        let at = self.pending.iter().position(|(s, _)| *s == seed)?;
        for (_, cell) in self.pending.drain(..at) {
            cell.give_up();
        }
        let (_, cell) = self.pending.pop_front()?;
        if cell.claim() {
            cell.build(&self.cfg, seed);
        } else if matches!(*cell.lock(), State::Building) {
            self.build_one_queued();
        }
        let mut st = cell.lock();
        while matches!(*st, State::Building) {
            st = cell.ready.wait(st).unwrap_or_else(|e| e.into_inner());
        }
        match std::mem::replace(&mut *st, State::Dropped) {
            State::Done(r) => Some(*r),
            _ => None,
        }
    }

    /// Builds the first prepared start nobody has begun, on the calling thread.
    fn build_one_queued(&mut self) {
        let cfg = &self.cfg;
        if let Some((s, cell)) = self.pending.iter().find(|(_, c)| c.claim()) {
            cell.build(cfg, *s);
        }
    }
}

impl Drop for Ahead {
    fn drop(&mut self) {
        // Dropping the sender ends the worker once its current build is done;
        // the queued starts are given up so that it skips them.
        if !self.leave_forked() {
            for (_, cell) in &self.pending {
                cell.give_up();
            }
        }
    }
}
