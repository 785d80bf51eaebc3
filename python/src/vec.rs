//! `hearth._core.VecCore`: N episodes stepped together, a wrapper of the core's
//! `episode::Batch` (the native vector env of `hearth.envs.vector`).
//!
//! Invariants: every call runs with the GIL released under [`guard`]; the first
//! error (in env order) is raised after all workers finish; after a panic the
//! batch refuses further calls (episodes may be half-updated); arrays are fresh
//! per call.

use crate::config::config_arg;
use crate::env::{info, spec};
use crate::errors::{episode_error, err, guard, Kind};
use crate::obs;
use hearth_env::episode::{Batch, EnvConfig, Job, Numbers, ResetSpec};
use hearth_env::Sim;
use numpy::ndarray::Array1;
use numpy::{Element, PyArray1, PyArray2, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// N episodes stepped together.
#[pyclass(name = "VecCore", module = "hearth._core")]
pub struct VecCore {
    cfg: EnvConfig,
    batch: Batch,
    /// Set when a call panicked: episodes may be half-updated.
    broken: bool,
}

/// The numeric info columns of the envs' numbers, in the vector env's `INFO_KEYS`
/// order; with `masks` each key is followed by its Gymnasium presence mask `_key`
/// (every env reports every key, so each mask is all true, a fresh array each).
fn numeric_info<'py>(
    py: Python<'py>,
    nums: &[Numbers],
    masks: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let n = nums.len();
    let put = |(key, mask): (&str, &str), col: Bound<'py, PyAny>| -> PyResult<()> {
        d.set_item(key, col)?;
        if masks {
            d.set_item(mask, column(py, vec![true; n]))?;
        }
        Ok(())
    };
    let ints = |f: &dyn Fn(&Numbers) -> i64| {
        column(py, nums.iter().map(f).collect::<Vec<i64>>()).into_any()
    };
    put(
        ("floorplan", "_floorplan"),
        ints(&|k| i64::from(k.floorplan)),
    )?;
    put(
        ("seed", "_seed"),
        column(py, nums.iter().map(|k| k.seed).collect()).into_any(),
    )?;
    put(("steps", "_steps"), ints(&|k| i64::from(k.steps)))?;
    put(("failures", "_failures"), ints(&|k| i64::from(k.failures)))?;
    put(
        ("goal_satisfied", "_goal_satisfied"),
        ints(&|k| i64::from(k.goal.0)),
    )?;
    put(
        ("goal_total", "_goal_total"),
        ints(&|k| i64::from(k.goal.1)),
    )?;
    let progress = nums.iter().map(|k| k.progress).collect();
    put(("progress", "_progress"), column(py, progress).into_any())?;
    let success = nums.iter().map(|k| k.success).collect();
    put(("success", "_success"), column(py, success).into_any())?;
    put(("action", "_action"), ints(&|k| k.action))?;
    let ok = nums.iter().map(|k| k.action_success).collect();
    put(
        ("action_success", "_action_success"),
        column(py, ok).into_any(),
    )?;
    Ok(d)
}

fn column<'py, T: Element>(py: Python<'py>, v: Vec<T>) -> Bound<'py, PyArray1<T>> {
    PyArray1::from_owned_array(py, Array1::from_vec(v))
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
        let batch = &mut self.batch;
        let res = match py.detach(|| guard("vector step", || batch.run(&jobs, &spec))) {
            Ok(r) => r,
            Err(e) => {
                self.broken = true;
                return Err(e);
            }
        };
        let n = res.len();
        let mut obs = Vec::with_capacity(n);
        let mut nums = Vec::with_capacity(n);
        let mut last = Vec::with_capacity(n);
        let (mut rew, mut term, mut trunc) = (vec![0f64; n], vec![false; n], vec![false; n]);
        let mut first_err = None;
        for (i, r) in res.into_iter().enumerate() {
            match r {
                Some(Ok(o)) => {
                    (rew[i], term[i], trunc[i]) = (o.reward, o.terminated, o.truncated);
                    obs.push(o.obs);
                    nums.push(o.numbers);
                    last.push(o.last);
                }
                other => {
                    if let Some(Err(e)) = other {
                        first_err.get_or_insert((i, e));
                    }
                    let (o, k) = self
                        .batch
                        .with(i, |ep| (ep.observe(), Numbers::of(ep)))
                        .ok_or_else(|| err(Kind::Internal, "batch lost an env"))?;
                    obs.push(o);
                    nums.push(k);
                    last.push(None);
                }
            }
        }
        if let Some((i, e)) = first_err {
            let e = episode_error(e);
            let msg = format!("env {i}: {}", e.value(py));
            return Err(PyErr::from_type(e.get_type(py), msg));
        }
        let d = PyDict::new(py);
        if last.iter().any(Option::is_some) {
            // Same-step autoresets: the ended episodes' rows (other rows repeat the
            // current ones and are not read).
            let (mut fo, mut fi) = (Vec::with_capacity(n), Vec::with_capacity(n));
            let mut ended = vec![false; n];
            for (i, l) in last.into_iter().enumerate() {
                match l {
                    Some((o, k)) => {
                        ended[i] = true;
                        fo.push(o);
                        fi.push(k);
                    }
                    None => {
                        fo.push(obs[i].clone());
                        fi.push(nums[i].clone());
                    }
                }
            }
            d.set_item("final_obs", obs::batch(py, &self.cfg, &fo)?)?;
            d.set_item("final_info", numeric_info(py, &fi, false)?)?;
            d.set_item("final", column(py, ended))?;
        }
        d.set_item("obs", obs::batch(py, &self.cfg, &obs)?)?;
        d.set_item("reward", column(py, rew))?;
        d.set_item("terminated", column(py, term))?;
        d.set_item("truncated", column(py, trunc))?;
        d.set_item("info", numeric_info(py, &nums, true)?)?;
        Ok(d)
    }

    fn check_len(&self, n: usize, what: &str) -> PyResult<()> {
        if n != self.batch.len() {
            return Err(err(
                Kind::InvalidAction,
                format!(
                    "{what} has {n} entries; this vector env has {} envs",
                    self.batch.len()
                ),
            ));
        }
        Ok(())
    }

    /// The same-step autoreset seeds, checked.
    fn autoreset(&self, seeds: Option<Vec<u64>>) -> PyResult<Option<Vec<u64>>> {
        if let Some(s) = &seeds {
            self.check_len(s.len(), "autoreset_seeds")?;
        }
        Ok(seeds)
    }

    /// Reset jobs where `mask` is set, `other(i)` elsewhere.
    fn jobs(
        &self,
        seeds: &[u64],
        mask: &[bool],
        mut other: impl FnMut(usize) -> PyResult<Option<Job>>,
    ) -> PyResult<Vec<Option<Job>>> {
        self.check_len(seeds.len(), "reset_seeds")?;
        self.check_len(mask.len(), "reset_mask")?;
        (0..self.batch.len())
            .map(|i| match mask[i] {
                true => Ok(Some(Job::Reset(seeds[i]))),
                false => other(i),
            })
            .collect()
    }
}

#[pymethods]
impl VecCore {
    /// `VecCore(num_envs, config, threads=0)`: `num_envs` episodes of `config`
    /// stepped on `threads` workers (0: one per core).
    #[new]
    #[pyo3(signature = (num_envs, config, threads = 0))]
    fn new(
        py: Python<'_>,
        num_envs: i64,
        config: &Bound<'_, PyAny>,
        threads: usize,
    ) -> PyResult<Self> {
        let num_envs = usize::try_from(num_envs)
            .ok()
            .filter(|n| *n > 0)
            .ok_or_else(|| err(Kind::InvalidOption, "num_envs must be at least 1"))?;
        let cfg = config_arg(config)?;
        let c = cfg.clone();
        let batch = py
            .detach(|| guard("vector init", || Batch::new(c, num_envs, threads)))?
            .map_err(episode_error)?;
        Ok(VecCore {
            cfg,
            batch,
            broken: false,
        })
    }

    /// Number of envs.
    #[getter]
    fn num_envs(&self) -> usize {
        self.batch.len()
    }
    /// Worker threads.
    #[getter]
    fn threads(&self) -> usize {
        self.batch.threads()
    }

    /// Names the seed of each env's next plain reset (`None`: not known), so that
    /// idle workers build those starts ahead (the episodes are the same).
    fn prepare(&self, seeds: Vec<Option<u64>>) -> PyResult<()> {
        self.check_len(seeds.len(), "seeds")?;
        self.batch.prepare(&seeds);
        Ok(())
    }
    /// Starts built ahead and not yet used.
    #[getter]
    fn prepared(&self) -> usize {
        self.batch.prepared()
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
        let jobs = self.jobs(&seeds, &mask, |_| Ok(None))?;
        self.finish(py, jobs, spec)
    }

    /// Steps every env: `actions` (N,) ids in 0..=16, `points` (N, 2) in [0, 1];
    /// envs with `reset_mask[i]` are reset with `reset_seeds[i]` instead. With
    /// `autoreset_seeds`, an env whose episode ends is started again with its seed
    /// on its worker in the same call (same-step autoreset): the output then has
    /// `final` (bool, N), `final_obs` and `final_info` (the ended episodes' rows).
    #[pyo3(signature = (actions, points, reset_seeds, reset_mask, autoreset_seeds = None))]
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        actions: PyReadonlyArray1<'py, i64>,
        points: PyReadonlyArray2<'py, f32>,
        reset_seeds: Vec<u64>,
        reset_mask: Vec<bool>,
        autoreset_seeds: Option<Vec<u64>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let again = self.autoreset(autoreset_seeds)?;
        let (acts, pts) = (actions.as_array(), points.as_array());
        self.check_len(acts.len(), "actions")?;
        let n = self.batch.len();
        if pts.shape() != [n, 2] {
            return Err(err(
                Kind::InvalidPoint,
                format!("points must have shape ({n}, 2), got {:?}", pts.shape()),
            ));
        }
        let jobs = self.jobs(&reset_seeds, &reset_mask, |i| {
            let id = acts[i];
            if !(0..=16).contains(&id) {
                return Err(err(
                    Kind::InvalidAction,
                    format!(
                        "env {i}: unknown action id {id}: valid ids are 0-16 (the 17 follower \
                         actions)"
                    ),
                ));
            }
            let a = Sim::decode_action(id, pts[[i, 0]], pts[[i, 1]])
                .map_err(|e| err(Kind::InvalidPoint, format!("env {i}: {e}")))?;
            Ok(Some(match again.as_ref() {
                Some(seeds) => Job::StepReset(a, seeds[i]),
                None => Job::Step(a),
            }))
        })?;
        self.finish(py, jobs, ResetSpec::default())
    }

    /// Steps every env with flat actions (N,) (see `hearth.wrappers.FlatActions`);
    /// envs with `reset_mask[i]` are reset instead; `autoreset_seeds` as in `step`.
    #[pyo3(signature = (actions, reset_seeds, reset_mask, autoreset_seeds = None))]
    fn step_flat<'py>(
        &mut self,
        py: Python<'py>,
        actions: PyReadonlyArray1<'py, i64>,
        reset_seeds: Vec<u64>,
        reset_mask: Vec<bool>,
        autoreset_seeds: Option<Vec<u64>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let again = self.autoreset(autoreset_seeds)?;
        let acts = actions.as_array();
        self.check_len(acts.len(), "actions")?;
        let n = self.cfg.flat_actions();
        let jobs = self.jobs(&reset_seeds, &reset_mask, |i| {
            if !(0..n as i64).contains(&acts[i]) {
                return Err(err(
                    Kind::InvalidAction,
                    format!("env {i}: unknown flat action {}: valid are 0..{n}", acts[i]),
                ));
            }
            Ok(Some(match again.as_ref() {
                Some(seeds) => Job::FlatReset(acts[i], seeds[i]),
                None => Job::Flat(acts[i]),
            }))
        })?;
        self.finish(py, jobs, ResetSpec::default())
    }

    /// The flat action masks, (N, flat_n) bool.
    fn action_masks<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<bool>>> {
        let rows: Vec<Vec<bool>> = self.batch.map(|e| e.flat_mask());
        PyArray2::from_vec2(py, &rows).map_err(|e| err(Kind::Internal, e.to_string()))
    }

    /// The full info dict of env `i` (task, dialog, last action, ...).
    fn env_info<'py>(&self, py: Python<'py>, i: usize) -> PyResult<Bound<'py, PyDict>> {
        let n = self.batch.len();
        self.batch.with(i, |ep| info(py, ep)).ok_or_else(|| {
            err(
                Kind::InvalidOption,
                format!("env index {i} out of range 0..{n}"),
            )
        })?
    }
}
