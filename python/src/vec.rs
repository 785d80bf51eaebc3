//! `hearth._core.VecCore`: N episodes stepped together across threads with the
//! GIL released (the native vector env of `hearth.envs.vector`).
//!
//! Invariants: the episodes are independent and each is stepped by exactly one
//! worker, so results equal N single episodes stepped in turn (determinism does
//! not depend on the thread count); envs marked for reset are reset with the
//! given seed instead of stepped (their action is ignored); the first error (in
//! env order) is raised after all workers finish; arrays are fresh per call.

use crate::env::{config, env_error, spec};
use crate::episode::{Config, EnvError, Episode, ResetSpec};
use crate::errors::{err, guard, Kind};
use crate::obs::{self, Obs};
use hearth_env::{Action, Sim};
use numpy::ndarray::Array1;
use numpy::{PyArray1, PyArray2, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// What each env does this call.
#[derive(Clone, Copy)]
enum Job {
    Step(Action),
    Flat(i64),
    Reset(u64),
}

/// One env's outcome.
struct Out {
    obs: Obs,
    reward: f64,
    terminated: bool,
    truncated: bool,
}

fn run_one(ep: &mut Episode, job: Job, spec: &ResetSpec) -> Result<Out, EnvError> {
    let (reward, terminated, truncated) = match job {
        Job::Reset(seed) => {
            ep.reset(seed, spec.clone())?;
            (0.0, false, false)
        }
        Job::Step(a) => {
            let s = ep.step(a)?;
            (s.reward, s.terminated, s.truncated)
        }
        Job::Flat(a) => {
            let act = ep
                .decode_flat(a)
                .ok_or(EnvError::Action(hearth_env::SimError::UnknownAction(a)))?;
            let s = ep.step(act)?;
            (s.reward, s.terminated, s.truncated)
        }
    };
    Ok(Out {
        obs: obs::observe(ep),
        reward,
        terminated,
        truncated,
    })
}

/// Runs the jobs on `pool` (one contiguous chunk of episodes per worker; a
/// persistent pool, since starting threads on every step costs more than a
/// 128 px step in some VMs). `None` runs them on the calling thread.
fn run_all(
    eps: &mut [Episode],
    jobs: &[Option<Job>],
    spec: &ResetSpec,
    pool: Option<&rayon::ThreadPool>,
) -> Vec<Option<Result<Out, EnvError>>> {
    let n = eps.len();
    let mut results: Vec<Option<Result<Out, EnvError>>> = (0..n).map(|_| None).collect();
    let work =
        |eps: &mut [Episode], jobs: &[Option<Job>], res: &mut [Option<Result<Out, EnvError>>]| {
            for ((ep, job), r) in eps.iter_mut().zip(jobs).zip(res.iter_mut()) {
                if let Some(job) = job {
                    *r = Some(run_one(ep, *job, spec));
                }
            }
        };
    let Some(pool) = pool.filter(|_| n > 1) else {
        work(eps, jobs, &mut results);
        return results;
    };
    let chunk = n.div_ceil(pool.current_num_threads().max(1)).max(1);
    // A worker panic is re-raised by `scope` and caught by the caller's guard.
    pool.scope(|s| {
        for ((e, j), r) in eps
            .chunks_mut(chunk)
            .zip(jobs.chunks(chunk))
            .zip(results.chunks_mut(chunk))
        {
            s.spawn(move |_| work(e, j, r));
        }
    });
    results
}

/// N episodes stepped together.
#[pyclass(name = "VecCore", module = "hearth._core")]
pub struct VecCore {
    cfg: Config,
    eps: Vec<Episode>,
    threads: usize,
    /// The persistent workers (`None` with one thread).
    pool: Option<rayon::ThreadPool>,
    /// Set when a call panicked: episodes may be half-updated.
    broken: bool,
}

impl VecCore {
    fn finish<'py>(
        &mut self,
        py: Python<'py>,
        jobs: Vec<Option<Job>>,
        spec: ResetSpec,
    ) -> PyResult<Bound<'py, PyDict>> {
        if self.broken {
            return Err(err(
                Kind::Internal,
                "this vector env is unusable after an internal error; create a new one",
            ));
        }
        let pool = self.pool.as_ref();
        let eps = &mut self.eps;
        let res = py.detach(|| guard("vector step", || run_all(eps, &jobs, &spec, pool)));
        let res = match res {
            Ok(r) => r,
            Err(e) => {
                self.broken = true;
                return Err(e);
            }
        };
        let n = self.eps.len();
        let mut obs = Vec::with_capacity(n);
        let (mut rew, mut term, mut trunc) = (vec![0f64; n], vec![false; n], vec![false; n]);
        let mut first_err = None;
        for (i, r) in res.into_iter().enumerate() {
            match r {
                Some(Ok(o)) => {
                    rew[i] = o.reward;
                    term[i] = o.terminated;
                    trunc[i] = o.truncated;
                    obs.push(o.obs);
                }
                Some(Err(e)) => {
                    first_err.get_or_insert((i, e));
                    obs.push(obs::observe(&self.eps[i]));
                }
                None => obs.push(obs::observe(&self.eps[i])),
            }
        }
        if let Some((i, e)) = first_err {
            let e = env_error(e);
            let msg = format!("env {i}: {}", e.value(py));
            return Err(PyErr::from_type(e.get_type(py), msg));
        }
        let d = PyDict::new(py);
        d.set_item("obs", obs::batch(py, &self.cfg, obs)?)?;
        d.set_item(
            "reward",
            PyArray1::from_owned_array(py, Array1::from_vec(rew)),
        )?;
        d.set_item(
            "terminated",
            PyArray1::from_owned_array(py, Array1::from_vec(term)),
        )?;
        d.set_item(
            "truncated",
            PyArray1::from_owned_array(py, Array1::from_vec(trunc)),
        )?;
        d.set_item("info", self.numeric_info(py)?)?;
        Ok(d)
    }

    fn numeric_info<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let n = self.eps.len();
        let mut ints: [Vec<i64>; 6] = std::array::from_fn(|_| Vec::with_capacity(n));
        let (mut seeds, mut prog) = (Vec::with_capacity(n), Vec::with_capacity(n));
        let (mut success, mut action_ok) = (Vec::with_capacity(n), Vec::with_capacity(n));
        for e in &self.eps {
            let (sat, tot) = e.goal_conditions();
            let w = e.sim().world();
            let row = [
                i64::from(w.floorplan),
                i64::from(e.sim().steps()),
                i64::from(e.sim().failures()),
                i64::from(sat),
                i64::from(tot),
                e.last().map_or(-1, |r| i64::from(r.action.kind.id())),
            ];
            for (col, v) in ints.iter_mut().zip(row) {
                col.push(v);
            }
            seeds.push(w.seed);
            prog.push(e.progress());
            success.push(sat == tot);
            action_ok.push(e.last().is_none_or(|r| r.success));
        }
        let d = PyDict::new(py);
        let names = [
            "floorplan",
            "steps",
            "failures",
            "goal_satisfied",
            "goal_total",
            "action",
        ];
        for (k, v) in names.into_iter().zip(ints) {
            d.set_item(k, PyArray1::from_owned_array(py, Array1::from_vec(v)))?;
        }
        d.set_item(
            "seed",
            PyArray1::from_owned_array(py, Array1::from_vec(seeds)),
        )?;
        d.set_item(
            "progress",
            PyArray1::from_owned_array(py, Array1::from_vec(prog)),
        )?;
        d.set_item(
            "success",
            PyArray1::from_owned_array(py, Array1::from_vec(success)),
        )?;
        let ok = Array1::from_vec(action_ok);
        d.set_item("action_success", PyArray1::from_owned_array(py, ok))?;
        Ok(d)
    }

    fn check_len(&self, n: usize, what: &str) -> PyResult<()> {
        if n != self.eps.len() {
            return Err(err(
                Kind::InvalidAction,
                format!(
                    "{what} has {n} entries; this vector env has {} envs",
                    self.eps.len()
                ),
            ));
        }
        Ok(())
    }
}

#[pymethods]
impl VecCore {
    /// `VecCore(seeds, kind, ..., threads)`: one episode per seed, reset with the
    /// same options (floorplan, task, dialog).
    #[new]
    #[pyo3(signature = (seeds, kind, width = 300, height = 300, observations = vec!["rgb".to_string()],
        max_steps = 1000, floorplans = None, flat_k = 0, generate_dialog = true, threads = 0))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        seeds: Vec<u64>,
        kind: &str,
        width: i64,
        height: i64,
        observations: Vec<String>,
        max_steps: i64,
        floorplans: Option<Vec<i64>>,
        flat_k: i64,
        generate_dialog: bool,
        threads: usize,
    ) -> PyResult<Self> {
        if seeds.is_empty() {
            return Err(err(Kind::InvalidOption, "num_envs must be at least 1"));
        }
        let cfg = config(
            kind,
            width,
            height,
            observations,
            max_steps,
            floorplans,
            flat_k,
            generate_dialog,
        )?;
        let threads = if threads == 0 {
            std::thread::available_parallelism().map_or(1, |n| n.get())
        } else {
            threads
        }
        .min(seeds.len());
        // A placeholder episode per env (floorplan 1, no dialog); `reset` replaces them.
        let placeholder = ResetSpec {
            floorplan: Some(1),
            task: None,
            dialog: Some(vec![]),
        };
        let c = cfg.clone();
        let eps = py
            .detach(|| {
                guard("vector init", || {
                    seeds
                        .iter()
                        .map(|_| Episode::new(c.clone(), 0, placeholder.clone()))
                        .collect::<Result<Vec<_>, _>>()
                })
            })?
            .map_err(env_error)?;
        let pool = if threads > 1 {
            Some(
                rayon::ThreadPoolBuilder::new()
                    .num_threads(threads)
                    .build()
                    .map_err(|e| {
                        err(
                            Kind::Internal,
                            format!("cannot start {threads} threads: {e}"),
                        )
                    })?,
            )
        } else {
            None
        };
        Ok(VecCore {
            cfg,
            eps,
            threads,
            pool,
            broken: false,
        })
    }

    /// Number of envs.
    #[getter]
    fn num_envs(&self) -> usize {
        self.eps.len()
    }
    /// Worker threads.
    #[getter]
    fn threads(&self) -> usize {
        self.threads
    }

    /// `{key: (shape, dtype, low, high)}` of one env's observation.
    fn layout<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        obs::layout(py, &self.cfg)
    }

    /// Resets the envs whose `mask` entry is true with `seeds[i]` and the options;
    /// returns `{"obs", "reward", "terminated", "truncated", "info"}` for all envs.
    #[pyo3(signature = (seeds, mask, floorplan = None, task = None, dialog = None))]
    fn reset<'py>(
        &mut self,
        py: Python<'py>,
        seeds: Vec<u64>,
        mask: Vec<bool>,
        floorplan: Option<i64>,
        task: Option<(String, Vec<String>)>,
        dialog: Option<Vec<(String, String)>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        self.check_len(seeds.len(), "seeds")?;
        self.check_len(mask.len(), "mask")?;
        let spec = spec(floorplan, task, dialog)?;
        let jobs = seeds
            .iter()
            .zip(&mask)
            .map(|(s, m)| m.then_some(Job::Reset(*s)))
            .collect();
        self.finish(py, jobs, spec)
    }

    /// Steps every env: `actions` (N,) ids in 0..=16, `points` (N, 2) in [0, 1];
    /// envs with `reset_mask[i]` are reset with `reset_seeds[i]` instead.
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        actions: PyReadonlyArray1<'py, i64>,
        points: PyReadonlyArray2<'py, f32>,
        reset_seeds: Vec<u64>,
        reset_mask: Vec<bool>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let acts = actions.as_array();
        let pts = points.as_array();
        self.check_len(acts.len(), "actions")?;
        if pts.shape() != [self.eps.len(), 2] {
            return Err(err(
                Kind::InvalidPoint,
                format!(
                    "points must have shape ({}, 2), got {:?}",
                    self.eps.len(),
                    pts.shape()
                ),
            ));
        }
        self.check_len(reset_seeds.len(), "reset_seeds")?;
        self.check_len(reset_mask.len(), "reset_mask")?;
        let mut jobs = Vec::with_capacity(acts.len());
        for i in 0..acts.len() {
            if reset_mask[i] {
                jobs.push(Some(Job::Reset(reset_seeds[i])));
                continue;
            }
            let id = acts[i];
            if !(0..=16).contains(&id) {
                return Err(err(
                    Kind::InvalidAction,
                    format!("env {i}: unknown action id {id}: valid ids are 0-16 (the 17 follower actions)"),
                ));
            }
            let a = Sim::decode_action(id, pts[[i, 0]], pts[[i, 1]])
                .map_err(|e| err(Kind::InvalidPoint, format!("env {i}: {e}")))?;
            jobs.push(Some(Job::Step(a)));
        }
        self.finish(py, jobs, ResetSpec::default())
    }

    /// Steps every env with flat actions (N,) (see `hearth.wrappers.FlatActions`);
    /// envs with `reset_mask[i]` are reset instead.
    fn step_flat<'py>(
        &mut self,
        py: Python<'py>,
        actions: PyReadonlyArray1<'py, i64>,
        reset_seeds: Vec<u64>,
        reset_mask: Vec<bool>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let acts = actions.as_array();
        self.check_len(acts.len(), "actions")?;
        self.check_len(reset_seeds.len(), "reset_seeds")?;
        self.check_len(reset_mask.len(), "reset_mask")?;
        let n = crate::episode::FLAT_FIXED + 8 * self.cfg.flat_k;
        let mut jobs = Vec::with_capacity(acts.len());
        for i in 0..acts.len() {
            if reset_mask[i] {
                jobs.push(Some(Job::Reset(reset_seeds[i])));
            } else if !(0..n as i64).contains(&acts[i]) {
                return Err(err(
                    Kind::InvalidAction,
                    format!("env {i}: unknown flat action {}: valid are 0..{n}", acts[i]),
                ));
            } else {
                jobs.push(Some(Job::Flat(acts[i])));
            }
        }
        self.finish(py, jobs, ResetSpec::default())
    }

    /// The flat action masks, (N, flat_n) bool.
    fn action_masks<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<bool>>> {
        let rows: Vec<Vec<bool>> = self.eps.iter().map(|e| e.flat_mask()).collect();
        PyArray2::from_vec2(py, &rows).map_err(|e| err(Kind::Internal, e.to_string()))
    }

    /// The full info dict of env `i` (task, dialog, last action, ...).
    fn env_info<'py>(&self, py: Python<'py>, i: usize) -> PyResult<Bound<'py, PyDict>> {
        let ep = self.eps.get(i).ok_or_else(|| {
            err(
                Kind::InvalidOption,
                format!("env index {i} out of range 0..{}", self.eps.len()),
            )
        })?;
        crate::env::info(py, ep)
    }
}
