//! `hearth._core.EnvCore`: one Gymnasium environment's core, a wrapper of the
//! core's `Episode` (all episode logic lives there). This file turns episodes
//! into observation dicts, info dicts, masks and pickled state.
//!
//! Invariants: every call into the episode runs under [`guard`] (a panic is
//! `InternalError`, never an abort) with the GIL released for starts, steps and
//! renders; arrays are fresh per call; errors raise the `HearthError` tree.

use crate::config::{config_arg, PyEnvConfig};
use crate::convert;
use crate::errors::{episode_error, err, guard, sim_error, Kind};
use crate::eval::instance_of;
use crate::obs;
use crate::sim::{coord_arg, int_arg};
use hearth_env::dialog::{Speaker, Utterance};
use hearth_env::episode::{Ahead, EnvConfig, Episode, History, ResetSpec, State, StepOut};
use hearth_env::{render, Action, Sim};
use numpy::ndarray::{Array1, Array3};
use numpy::{PyArray1, PyArray3, PyArrayMethods};
use pyo3::intern;
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{PyBytes, PyDict, PyInt, PyList, PyString, PyType};

/// `(id, x, y)` of a Dict action of the plain shape (see `EnvCore::step_dict`), or None.
fn plain_action(py: Python<'_>, obj: &Bound<'_, PyAny>) -> PyResult<Option<(i64, f32, f32)>> {
    static INT64: PyOnceLock<Py<PyType>> = PyOnceLock::new();
    let Ok(d) = obj.cast_exact::<PyDict>() else {
        return Ok(None);
    };
    if d.len() != 2 {
        return Ok(None);
    }
    let (Some(a), Some(p)) = (
        d.get_item(intern!(py, "action"))?,
        d.get_item(intern!(py, "point"))?,
    ) else {
        return Ok(None);
    };
    let int =
        a.is_exact_instance_of::<PyInt>() || a.get_type().is(INT64.import(py, "numpy", "int64")?);
    let Some(id) = int.then(|| a.extract::<i64>().ok()).flatten() else {
        return Ok(None);
    };
    let xy = if let Ok(p) = p.cast::<PyArray1<f32>>() {
        p.try_readonly().ok().and_then(|r| match r.as_slice() {
            Ok(&[x, y]) => Some((x, y)),
            _ => None,
        })
    } else if let Ok(p) = p.cast::<PyArray1<f64>>() {
        p.try_readonly().ok().and_then(|r| match r.as_slice() {
            Ok(&[x, y]) => Some((x as f32, y as f32)),
            _ => None,
        })
    } else {
        None
    };
    Ok(xy.map(|(x, y)| (id, x, y)))
}

/// What `step` returns: `(obs, reward, terminated, truncated, info)`.
type StepTuple<'py> = (Bound<'py, PyDict>, f64, bool, bool, Bound<'py, PyDict>);

/// A dialog of `(speaker, text)` pairs (speakers checked by name).
pub fn dialog_arg(d: Vec<(String, String)>) -> PyResult<Vec<Utterance>> {
    d.into_iter()
        .enumerate()
        .map(|(i, (s, text))| {
            let speaker = Speaker::from_name(&s).ok_or_else(|| {
                err(
                    Kind::InvalidOption,
                    format!(
                        "dialog[{i}]: unknown speaker {s:?}; speakers are \"Commander\" and \
                         \"Follower\""
                    ),
                )
            })?;
            Ok(Utterance {
                speaker,
                text,
                at: 0,
            })
        })
        .collect()
}

/// Parses reset options that Python has already type-checked.
pub fn spec(
    floorplan: Option<i64>,
    task: Option<(String, Vec<String>)>,
    dialog: Option<Vec<(String, String)>>,
) -> PyResult<ResetSpec> {
    let floorplan = match floorplan {
        Some(f) => Some(u32::try_from(f).map_err(|_| {
            err(
                Kind::UnknownFloorplan,
                format!("unknown floorplan {f}: valid ids are 1-30, 201-230, 301-330 and 401-430"),
            )
        })?),
        None => None,
    };
    Ok(ResetSpec {
        floorplan,
        task,
        dialog: dialog.map(dialog_arg).transpose()?,
    })
}

/// The texts of an episode's info that stay fixed while it runs, as Python strings
/// made once per episode (strings are immutable, so every info dict may share them;
/// the lists holding them are fresh per dict).
pub struct Texts {
    family: Py<PyString>,
    params: Vec<Py<PyString>>,
    description: Py<PyString>,
    dialog: Vec<(Py<PyString>, Py<PyString>)>,
}

impl Texts {
    /// The texts of `ep`.
    pub fn of(py: Python<'_>, ep: &Episode) -> Texts {
        let s = |t: &str| PyString::new(py, t).unbind();
        let goal = ep.goal();
        Texts {
            family: s(goal.family()),
            params: goal.params().iter().map(|p| s(p)).collect(),
            description: s(&goal.description()),
            dialog: ep
                .dialog()
                .iter()
                .map(|u| (PyString::intern(py, u.speaker.name()).unbind(), s(&u.text)))
                .collect(),
        }
    }
}

/// The info dict of an episode.
pub fn info<'py>(py: Python<'py>, ep: &Episode) -> PyResult<Bound<'py, PyDict>> {
    info_with(py, ep, &Texts::of(py, ep))
}

/// The info dict of an episode whose fixed texts are `t`.
pub fn info_with<'py>(py: Python<'py>, ep: &Episode, t: &Texts) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let w = ep.world();
    d.set_item(intern!(py, "floorplan"), w.floorplan)?;
    d.set_item(intern!(py, "seed"), w.seed)?;
    d.set_item(intern!(py, "task_family"), t.family.bind(py))?;
    d.set_item(
        intern!(py, "task_params"),
        PyList::new(py, t.params.iter().map(|p| p.bind(py)))?,
    )?;
    d.set_item(intern!(py, "task_description"), t.description.bind(py))?;
    let dialog = PyList::new(
        py,
        t.dialog
            .iter()
            .map(|(s, text)| PyList::new(py, [s.bind(py), text.bind(py)]))
            .collect::<PyResult<Vec<_>>>()?,
    )?;
    d.set_item(intern!(py, "dialog"), dialog)?;
    d.set_item(intern!(py, "dialog_generated"), ep.dialog_generated())?;
    d.set_item(intern!(py, "steps"), ep.sim().steps())?;
    d.set_item(intern!(py, "failures"), ep.sim().failures())?;
    let (sat, tot) = ep.goal_conditions();
    d.set_item(intern!(py, "goal_satisfied"), sat)?;
    d.set_item(intern!(py, "goal_total"), tot)?;
    d.set_item(intern!(py, "progress"), ep.progress())?;
    d.set_item(intern!(py, "success"), ep.success())?;
    let (action, target) = (intern!(py, "action"), intern!(py, "target"));
    let (ok, failure, message) = (
        intern!(py, "action_success"),
        intern!(py, "failure"),
        intern!(py, "failure_message"),
    );
    match ep.last() {
        Some(r) => {
            d.set_item(action, i64::from(r.action.kind.id()))?;
            d.set_item(ok, r.success)?;
            d.set_item(failure, r.failure.map(|f| f.code()))?;
            d.set_item(message, r.failure.map(|f| f.message()))?;
            d.set_item(target, r.target.map_or(-1, |t| i64::from(t.0)))?;
        }
        None => {
            // -1, not None: Gymnasium's vector envs batch ints into int arrays.
            d.set_item(action, -1)?;
            d.set_item(ok, true)?;
            d.set_item(failure, py.None())?;
            d.set_item(message, py.None())?;
            d.set_item(target, -1)?;
        }
    }
    if ep.config().slots > 0 {
        let vis = PyList::empty(py);
        for s in ep.slots() {
            let o = PyDict::new(py);
            o.set_item("id", s.id.0)?;
            o.set_item("type", w.obj(s.id).kind.name())?;
            o.set_item("pixels", s.pixels)?;
            o.set_item("point", [s.point[0], s.point[1]])?;
            vis.append(o)?;
        }
        d.set_item(intern!(py, "visible"), vis)?;
    }
    Ok(d)
}

/// TEACh's metrics of an episode as it stands (the core's `InstanceResult`).
pub fn metrics<'py>(py: Python<'py>, ep: &Episode) -> PyResult<Bound<'py, PyDict>> {
    let r = ep.result();
    let d = PyDict::new(py);
    d.set_item("success", r.succeeded())?;
    d.set_item("init_satisfied", r.init_sat)?;
    d.set_item("init_total", r.init_total)?;
    d.set_item("goal_satisfied", r.final_sat)?;
    d.set_item("goal_total", r.final_total)?;
    d.set_item("gc", r.gc())?;
    d.set_item("path_len", r.path_len)?;
    d.set_item("ref_len", r.ref_len)?;
    d.set_item("weight", r.weight())?;
    Ok(d)
}

/// `{"actions": [[id, x, y, success, failure, target type], ...], "frames": [rgb, ...]}`.
pub(crate) fn history<'py>(
    py: Python<'py>,
    ep: &Episode,
    h: History,
) -> PyResult<Bound<'py, PyDict>> {
    let actions = PyList::empty(py);
    let world = ep.world();
    for r in &h.results {
        actions.append((
            r.action.kind.id(),
            r.action.point[0],
            r.action.point[1],
            r.success,
            r.failure.map(|f| f.code()),
            r.target
                .and_then(|t| world.objects.get(t.index()))
                .map(|o| o.kind.name()),
        ))?;
    }
    let imgs = PyList::empty(py);
    for f in h.frames {
        let a = Array3::from_shape_vec((f.height, f.width, 3), f.rgb)
            .map_err(|_| err(Kind::Internal, "renderer returned a bad rgb buffer"))?;
        imgs.append(PyArray3::from_owned_array(py, a))?;
    }
    let d = PyDict::new(py);
    d.set_item("actions", actions)?;
    d.set_item("frames", imgs)?;
    Ok(d)
}

/// One Gymnasium environment's core.
#[pyclass(name = "EnvCore", module = "hearth._core")]
pub struct EnvCore {
    cfg: EnvConfig,
    ep: Option<Episode>,
    /// The running episode's fixed info texts (made on the first info of an episode).
    texts: Option<Texts>,
    /// The next plain starts, built on a background thread.
    ahead: Ahead,
}

impl EnvCore {
    /// The running episode's simulator (for the commander's oracle calls).
    pub(crate) fn sim(&self) -> PyResult<&Sim> {
        Ok(self.ep()?.sim())
    }
    /// The running episode's last step result (for the commander).
    pub(crate) fn last_result(&self) -> PyResult<Option<&hearth_env::sim::StepResult>> {
        Ok(self.ep()?.last())
    }
    fn ep(&self) -> PyResult<&Episode> {
        self.ep
            .as_ref()
            .ok_or_else(|| err(Kind::EpisodeFinished, "call reset() before step()"))
    }
    fn ep_mut(&mut self) -> PyResult<&mut Episode> {
        self.ep
            .as_mut()
            .ok_or_else(|| err(Kind::EpisodeFinished, "call reset() before step()"))
    }
    /// Steps action id `id` at image point (x, y), both checked here.
    fn step_id<'py>(
        &mut self,
        py: Python<'py>,
        id: i64,
        x: f32,
        y: f32,
    ) -> PyResult<StepTuple<'py>> {
        if !(0..=16).contains(&id) {
            return Err(err(
                Kind::InvalidAction,
                format!("unknown action id {id}: valid ids are 0-16 (the 17 follower actions)"),
            ));
        }
        let a = Sim::decode_action(id, x, y).map_err(sim_error)?;
        self.do_step(py, a)
    }
    fn do_step<'py>(&mut self, py: Python<'py>, a: Action) -> PyResult<StepTuple<'py>> {
        let frame = self.cfg.obs.needs_frame();
        let ep = self.ep_mut()?;
        let mut run = || guard("step", || ep.step(a).map(|s| (s, ep.observe())));
        // A step without a frame takes microseconds, less than letting go of the
        // GIL and taking it back; one that renders lets other Python threads run.
        let (s, o): (StepOut, _) =
            if frame { py.detach(run) } else { run() }?.map_err(episode_error)?;
        Ok((
            obs::single(py, &self.cfg, o)?,
            s.reward,
            s.terminated,
            s.truncated,
            self.info_now(py)?,
        ))
    }
    /// The info dict now, the episode's fixed texts made once.
    fn info_now<'py>(&mut self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let ep = self
            .ep
            .as_ref()
            .ok_or_else(|| err(Kind::EpisodeFinished, "call reset() before step()"))?;
        let t = self.texts.get_or_insert_with(|| Texts::of(py, ep));
        info_with(py, ep, t)
    }

    /// Starts `ep`: the cached texts belong to the episode replaced.
    fn start(&mut self, ep: Episode) -> &Episode {
        self.texts = None;
        self.ep.insert(ep)
    }

    fn flat(&self, a: &Bound<'_, PyAny>) -> PyResult<Action> {
        let n = self.cfg.flat_actions();
        let id = int_arg(a, Kind::InvalidAction, "flat action", &format!("in 0..{n}"))?;
        self.ep()?.decode_flat(id).ok_or_else(|| {
            err(
                Kind::InvalidAction,
                format!("unknown flat action {id}: valid are 0..{n}"),
            )
        })
    }
}

#[pymethods]
impl EnvCore {
    /// `EnvCore(config)`: an environment with no episode yet.
    #[new]
    fn new(config: &Bound<'_, PyAny>) -> PyResult<Self> {
        let cfg = config_arg(config)?;
        Ok(EnvCore {
            ahead: Ahead::new(cfg.clone()),
            cfg,
            ep: None,
            texts: None,
        })
    }

    /// The config.
    #[getter]
    fn config(&self) -> PyEnvConfig {
        PyEnvConfig {
            inner: self.cfg.clone(),
        }
    }

    /// `{key: (shape, dtype, low, high)}` of the observation.
    fn layout<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        obs::layout(py, &self.cfg)
    }

    /// Number of flat actions (17 + 8 * target_slots).
    #[getter]
    fn flat_n(&self) -> usize {
        self.cfg.flat_actions()
    }

    /// Starts an episode from `seed` (u64) and optional floorplan, task
    /// `(family, params)` and dialog `[(speaker, text)]`; returns `(obs, info)`.
    #[pyo3(signature = (seed, floorplan = None, task = None, dialog = None))]
    fn reset<'py>(
        &mut self,
        py: Python<'py>,
        seed: u64,
        floorplan: Option<i64>,
        task: Option<(String, Vec<String>)>,
        dialog: Option<Vec<(String, String)>>,
    ) -> PyResult<(Bound<'py, PyDict>, Bound<'py, PyDict>)> {
        let spec = spec(floorplan, task, dialog)?;
        let cfg = self.cfg.clone();
        let ahead = &mut self.ahead;
        let (ep, o) = py
            .detach(|| {
                guard("reset", || {
                    let built = if spec == ResetSpec::default() {
                        ahead.take(seed)
                    } else {
                        None
                    };
                    built
                        .unwrap_or_else(|| Episode::new(cfg, seed, spec))
                        .map(|ep| {
                            let o = ep.observe();
                            (ep, o)
                        })
                })
            })?
            .map_err(episode_error)?;
        self.start(ep);
        Ok((obs::single(py, &self.cfg, o)?, self.info_now(py)?))
    }

    /// Names the seeds of the next plain resets (soonest first): a background
    /// thread builds those starts while the caller plays, and a plain reset with
    /// one of them takes it (the same episode). Starts prepared for other seeds
    /// are given up.
    fn prepare(&mut self, seeds: Vec<u64>) {
        self.ahead.prepare(&seeds);
    }

    /// The seeds prepared and not yet taken, in order.
    fn prepared(&self) -> Vec<u64> {
        self.ahead.prepared()
    }

    /// Starts the episode of a benchmark instance: `benchmark` ("edh", "tfd",
    /// "tatc"), its JSON record, for EDH its game's JSON record (the history is
    /// replayed and checked), an optional dialog replacing the instance's, and
    /// `frames` (EDH: keep the frame before each history action). Returns
    /// `(obs, info, history)`, history = `{"actions": [[id, x, y, success,
    /// failure, target type], ...], "frames": [rgb, ...]}`.
    #[pyo3(signature = (benchmark, instance, game = None, dialog = None, frames = false))]
    fn reset_instance<'py>(
        &mut self,
        py: Python<'py>,
        benchmark: &str,
        instance: &str,
        game: Option<&str>,
        dialog: Option<Vec<(String, String)>>,
        frames: bool,
    ) -> PyResult<(Bound<'py, PyDict>, Bound<'py, PyDict>, Bound<'py, PyDict>)> {
        let inst = instance_of(benchmark, instance, |_| game)?;
        let dialog = dialog.map(dialog_arg).transpose()?;
        let cfg = self.cfg.clone();
        let (ep, h, o) = py
            .detach(|| {
                guard("reset_instance", || {
                    Episode::of_instance(cfg, &inst, frames).map(|(mut ep, h)| {
                        if let Some(d) = dialog {
                            ep.set_dialog(d);
                        }
                        let o = ep.observe();
                        (ep, h, o)
                    })
                })
            })?
            .map_err(episode_error)?;
        let hist = history(py, self.start(ep), h)?;
        Ok((obs::single(py, &self.cfg, o)?, self.info_now(py)?, hist))
    }

    /// TATC: the follower says something (TEACh's Text action): a step that
    /// counts towards the step limit but not the path length; returns
    /// `(obs, reward, terminated, truncated, info)` like `step`.
    fn say<'py>(&mut self, py: Python<'py>) -> PyResult<StepTuple<'py>> {
        self.do_step(py, Action::motion(hearth_env::ActionKind::Text))
    }

    /// Takes action id `action` (0..=16) at image point (x, y); returns
    /// `(obs, reward, terminated, truncated, info)`.
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        action: &Bound<'py, PyAny>,
        x: &Bound<'py, PyAny>,
        y: &Bound<'py, PyAny>,
    ) -> PyResult<StepTuple<'py>> {
        let allowed = "an action id in 0..=16; see hearth.action_names()";
        let id = int_arg(action, Kind::InvalidAction, "action", allowed)?;
        self.step_id(py, id, coord_arg(x, "x")?, coord_arg(y, "y")?)
    }

    /// Takes a Dict action of the plain shape the action space samples: a dict of
    /// exactly `"action"` (an int or `numpy.int64`) and `"point"` (a float32 or float64
    /// array of shape (2,)). Any other shape returns None without stepping: the caller
    /// parses it (and names what is wrong) and calls `step`.
    fn step_dict<'py>(
        &mut self,
        py: Python<'py>,
        action: &Bound<'py, PyAny>,
    ) -> PyResult<Option<StepTuple<'py>>> {
        let Some((id, x, y)) = plain_action(py, action)? else {
            return Ok(None);
        };
        if self.ep()?.is_over() {
            return Err(err(
                Kind::EpisodeFinished,
                "the episode is over (terminated or truncated); call reset() before step()",
            ));
        }
        self.step_id(py, id, x, y).map(Some)
    }

    /// Takes flat action `a` (0..flat_n); see `hearth.wrappers.FlatActions`.
    fn step_flat<'py>(
        &mut self,
        py: Python<'py>,
        a: &Bound<'py, PyAny>,
    ) -> PyResult<StepTuple<'py>> {
        let act = self.flat(a)?;
        self.do_step(py, act)
    }

    /// The `(action id, x, y)` a flat action stands for now.
    fn decode_flat(&self, a: &Bound<'_, PyAny>) -> PyResult<(u8, f32, f32)> {
        let act = self.flat(a)?;
        Ok((act.kind.id(), act.point[0], act.point[1]))
    }

    /// Whether the episode has ended (terminated or truncated); false before a reset.
    #[getter]
    fn ended(&self) -> bool {
        self.ep.as_ref().is_some_and(Episode::is_over)
    }

    /// The flat action mask (bool array of flat_n).
    fn action_mask<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<bool>>> {
        let m = Array1::from_vec(self.ep()?.flat_mask());
        Ok(PyArray1::from_owned_array(py, m))
    }

    /// The current observation (fresh arrays).
    fn observe<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let ep = self.ep()?;
        let o = py.detach(|| guard("observe", || ep.observe()))?;
        obs::single(py, &self.cfg, o)
    }

    /// The info dict now.
    fn info<'py>(&mut self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        self.info_now(py)
    }

    /// TEACh's metrics of the episode as it stands: success, initial and final
    /// goal conditions, gc, path length L (every action, Stop included), the
    /// reference length L* and the path-length weight.
    fn metrics<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        metrics(py, self.ep()?)
    }

    /// The egocentric RGB view (HxWx3 uint8) at `width` x `height`.
    fn render_rgb<'py>(
        &self,
        py: Python<'py>,
        width: usize,
        height: usize,
    ) -> PyResult<Bound<'py, PyArray3<u8>>> {
        let ep = self.ep()?;
        let f = py
            .detach(|| guard("render", || ep.sim().render(width, height)))?
            .map_err(sim_error)?;
        let a = Array3::from_shape_vec((height, width, 3), f.rgb)
            .map_err(|_| err(Kind::Internal, "renderer returned a bad buffer"))?;
        Ok(PyArray3::from_owned_array(py, a))
    }

    /// A north-up map (HxWx3 uint8) at `px_per_metre`.
    fn top_down<'py>(
        &self,
        py: Python<'py>,
        px_per_metre: f32,
    ) -> PyResult<Bound<'py, PyArray3<u8>>> {
        let world = self.ep()?.world();
        if !(px_per_metre.is_finite() && px_per_metre > 0.0 && px_per_metre <= 200.0) {
            return Err(err(
                Kind::InvalidResolution,
                "px_per_metre must be in (0, 200]",
            ));
        }
        let (w, h, rgb) =
            py.detach(|| guard("top_down", || render::top_down(world, px_per_metre)))?;
        let a = Array3::from_shape_vec((h, w, 3), rgb)
            .map_err(|_| err(Kind::Internal, "top-down renderer returned a bad buffer"))?;
        Ok(PyArray3::from_owned_array(py, a))
    }

    /// A text description of the state (render mode "ansi").
    fn describe(&self) -> PyResult<String> {
        Ok(self.ep()?.describe())
    }

    /// The symbolic state (as `Sim.state()`).
    fn state<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let s = self.ep()?.sim();
        convert::state(py, s.world(), s.steps(), s.failures(), s.done())
    }

    /// Steps recorded actions `[(id, x, y)]` without observations (up to the end
    /// of the episode); returns their step results.
    fn replay<'py>(
        &mut self,
        py: Python<'py>,
        actions: Vec<(i64, f32, f32)>,
    ) -> PyResult<Bound<'py, PyList>> {
        let acts = actions
            .into_iter()
            .map(|(a, x, y)| Sim::decode_action(a, x, y).map_err(sim_error))
            .collect::<PyResult<Vec<Action>>>()?;
        let ep = self.ep_mut()?;
        let rs = py
            .detach(|| guard("replay", || ep.replay(&acts)))?
            .map_err(episode_error)?;
        let items = rs
            .iter()
            .map(|r| convert::step_result(py, r))
            .collect::<PyResult<Vec<_>>>()?;
        PyList::new(py, items)
    }

    /// The episode state as bytes (for pickling).
    fn get_state<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyBytes>> {
        let ep = self.ep()?;
        let bytes = guard("get_state", || serde_json::to_vec(&ep.state()))?
            .map_err(|e| err(Kind::Internal, format!("cannot serialise the episode: {e}")))?;
        Ok(PyBytes::new(py, &bytes))
    }

    /// Restores bytes from `get_state` (of an env with this config).
    fn set_state(&mut self, py: Python<'_>, state: &[u8]) -> PyResult<()> {
        let s: State = serde_json::from_slice(state)
            .map_err(|e| err(Kind::InvalidSnapshot, format!("not an episode state: {e}")))?;
        let cfg = self.cfg.clone();
        let ep = py
            .detach(|| guard("set_state", || Episode::from_state(cfg, s)))?
            .map_err(episode_error)?;
        self.start(ep);
        Ok(())
    }
}
