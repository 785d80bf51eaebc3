//! [`Batch`]: N episodes of one config stepped together on a persistent pool of
//! worker threads (the native vector envs).
//!
//! Invariants: the episodes are independent and each is stepped by exactly one
//! worker, so the results equal N single episodes stepped in turn, whatever the
//! thread count; an episode given a reset job is reset instead of stepped; a
//! panic in a worker is re-raised on the caller.

use super::{EnvConfig, Episode, EpisodeError, Observation, ResetSpec};
use crate::action::Action;
use crate::sim::SimError;

/// What one episode does in a [`Batch::run`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Job {
    /// Take an action.
    Step(Action),
    /// Take a flat action (see [`Episode::decode_flat`]).
    Flat(i64),
    /// Start again with this seed.
    Reset(u64),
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
}

impl Episode {
    /// Runs one job; `spec` is used by resets.
    pub fn run(&mut self, job: Job, spec: &ResetSpec) -> Result<Outcome, EpisodeError> {
        let (reward, terminated, truncated) = match job {
            Job::Reset(seed) => {
                self.reset(seed, spec.clone())?;
                (0.0, false, false)
            }
            Job::Step(a) => {
                let s = self.step(a)?;
                (s.reward, s.terminated, s.truncated)
            }
            Job::Flat(a) => {
                let act = self
                    .decode_flat(a)
                    .ok_or(EpisodeError::Action(SimError::UnknownAction(a)))?;
                let s = self.step(act)?;
                (s.reward, s.terminated, s.truncated)
            }
        };
        Ok(Outcome {
            obs: self.observe(),
            reward,
            terminated,
            truncated,
        })
    }
}

/// N episodes stepped together (see the module docs).
pub struct Batch {
    episodes: Vec<Episode>,
    threads: usize,
    /// The persistent workers (`None` with one thread): starting threads on every
    /// step costs more than a small step.
    pool: Option<rayon::ThreadPool>,
}

impl Batch {
    /// `n` episodes of `cfg` (placeholders in floorplan 1 with no dialog until
    /// reset) on `threads` workers (0: one per core; never more than `n`).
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
        let episodes = vec![first; n];
        let pool = if threads > 1 {
            Some(
                rayon::ThreadPoolBuilder::new()
                    .num_threads(threads)
                    .build()
                    .map_err(|e| EpisodeError::Threads(threads, e.to_string()))?,
            )
        } else {
            None
        };
        Ok(Batch {
            episodes,
            threads,
            pool,
        })
    }

    /// The episodes, in order.
    pub fn episodes(&self) -> &[Episode] {
        &self.episodes
    }

    /// Number of episodes.
    pub fn len(&self) -> usize {
        self.episodes.len()
    }

    /// Whether there are none (never, once built).
    pub fn is_empty(&self) -> bool {
        self.episodes.is_empty()
    }

    /// Worker threads.
    pub fn threads(&self) -> usize {
        self.threads
    }

    /// Runs `jobs[i]` on episode `i` (`None`: left alone), one contiguous chunk
    /// of episodes per worker; results in episode order.
    pub fn run(
        &mut self,
        jobs: &[Option<Job>],
        spec: &ResetSpec,
    ) -> Vec<Option<Result<Outcome, EpisodeError>>> {
        let n = self.episodes.len();
        let mut results: Vec<Option<Result<Outcome, EpisodeError>>> =
            (0..n).map(|_| None).collect();
        let work = |eps: &mut [Episode],
                    jobs: &[Option<Job>],
                    res: &mut [Option<Result<Outcome, EpisodeError>>]| {
            for ((ep, job), r) in eps.iter_mut().zip(jobs).zip(res.iter_mut()) {
                if let Some(job) = job {
                    *r = Some(ep.run(*job, spec));
                }
            }
        };
        let Some(pool) = self.pool.as_ref().filter(|_| n > 1) else {
            work(&mut self.episodes, jobs, &mut results);
            return results;
        };
        let chunk = n.div_ceil(pool.current_num_threads().max(1)).max(1);
        pool.scope(|s| {
            for ((e, j), r) in self
                .episodes
                .chunks_mut(chunk)
                .zip(jobs.chunks(chunk))
                .zip(results.chunks_mut(chunk))
            {
                s.spawn(move |_| work(e, j, r));
            }
        });
        results
    }
}
