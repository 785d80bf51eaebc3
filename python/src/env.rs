//! `hearth._core.EnvCore`: the Rust side of one Gymnasium environment
//! (`hearth.envs`). It owns an [`Episode`] and turns it into observation dicts,
//! info dicts, masks and pickled state; Python adds spaces and Gymnasium's API.
//!
//! Invariants: every call into the episode runs under [`guard`] (a panic is
//! `InternalError`, never an abort) with the GIL released for resets, steps and
//! renders; arrays are fresh per call; argument errors raise the `HearthError`
//! tree (see [`env_error`]).

use crate::convert;
use crate::episode::{Config, EnvError, Episode, Kind as EpKind, ResetSpec, StepOut};
use crate::errors::{err, guard, sim_error, Kind};
use crate::obs;
use crate::sim::{coord_arg, int_arg};
use hearth_env::benchmark::game::Speaker;
use hearth_env::render;
use hearth_env::sim::MAX_STEPS;
use hearth_env::{Action, Sim};
use numpy::ndarray::{Array1, Array3};
use numpy::{PyArray1, PyArray3};
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict, PyList};

/// What `step` returns: `(obs, reward, terminated, truncated, info)`.
type StepTuple<'py> = (Bound<'py, PyDict>, f64, bool, bool, Bound<'py, PyDict>);

/// Maps an episode error to the Python tree.
pub fn env_error(e: EnvError) -> PyErr {
    match e {
        EnvError::Floorplan(m) => err(Kind::UnknownFloorplan, m),
        EnvError::Task(m) => err(Kind::InvalidTask, m),
        EnvError::Option(m) => err(Kind::InvalidOption, m),
        EnvError::Action(e) => sim_error(e),
        EnvError::Finished(m) => err(Kind::EpisodeFinished, m),
    }
}

/// Builds a config from constructor arguments.
#[allow(clippy::too_many_arguments)]
pub fn config(
    kind: &str,
    width: i64,
    height: i64,
    observations: Vec<String>,
    max_steps: i64,
    floorplans: Option<Vec<i64>>,
    flat_k: i64,
    generate_dialog: bool,
) -> PyResult<Config> {
    let kind = match kind {
        "household" => EpKind::Household,
        "pickup" => EpKind::Pickup,
        k => {
            return Err(err(
                Kind::InvalidOption,
                format!("unknown env kind {k:?}: allowed are \"household\", \"pickup\""),
            ))
        }
    };
    if !(1..=4096).contains(&width) || !(1..=4096).contains(&height) {
        return Err(err(
            Kind::InvalidResolution,
            format!("invalid resolution {width}x{height}: width and height must be in 1..=4096"),
        ));
    }
    if !(1..=i64::from(MAX_STEPS)).contains(&max_steps) {
        return Err(err(
            Kind::InvalidOption,
            format!("max_steps must be in 1..={MAX_STEPS}, got {max_steps}"),
        ));
    }
    if !(0..=64).contains(&flat_k) {
        return Err(err(
            Kind::InvalidOption,
            format!("the number of target slots must be in 0..=64, got {flat_k}"),
        ));
    }
    let obs = obs::keys_of(&observations).map_err(|m| err(Kind::InvalidOption, m))?;
    let floorplans = match floorplans {
        None => hearth_env::scene::floorplan_ids(),
        Some(v) if v.is_empty() => {
            return Err(err(Kind::InvalidOption, "floorplans must not be empty"));
        }
        Some(v) => v
            .into_iter()
            .map(|f| {
                u32::try_from(f)
                    .ok()
                    .filter(|f| hearth_env::scene::room_type_of(*f).is_some())
                    .ok_or_else(|| {
                        err(
                            Kind::UnknownFloorplan,
                            format!("unknown floorplan {f}: valid ids are 1-30, 201-230, 301-330 and 401-430"),
                        )
                    })
            })
            .collect::<PyResult<Vec<u32>>>()?,
    };
    Ok(Config {
        kind,
        width: width as usize,
        height: height as usize,
        obs,
        max_steps: max_steps as u32,
        floorplans,
        flat_k: flat_k as usize,
        generate_dialog,
    })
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
    let dialog = match dialog {
        Some(d) => Some(
            d.into_iter()
                .enumerate()
                .map(|(i, (s, t))| match s.as_str() {
                    "Commander" => Ok((Speaker::Commander, t)),
                    "Follower" => Ok((Speaker::Follower, t)),
                    _ => Err(err(
                        Kind::InvalidOption,
                        format!(
                            "dialog[{i}]: unknown speaker {s:?}; speakers are \"Commander\" and \
                             \"Follower\""
                        ),
                    )),
                })
                .collect::<PyResult<Vec<_>>>()?,
        ),
        None => None,
    };
    Ok(ResetSpec {
        floorplan,
        task,
        dialog,
    })
}

fn speaker(s: Speaker) -> &'static str {
    match s {
        Speaker::Commander => "Commander",
        Speaker::Follower => "Follower",
    }
}

/// The info dict of an episode.
pub fn info<'py>(py: Python<'py>, ep: &Episode) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let w = ep.sim().world();
    d.set_item("floorplan", w.floorplan)?;
    d.set_item("seed", w.seed)?;
    d.set_item("task_family", ep.family())?;
    d.set_item("task_params", ep.params().to_vec())?;
    d.set_item("task_description", ep.description())?;
    let dialog = PyList::empty(py);
    for (s, t) in ep.dialog() {
        dialog.append(PyList::new(py, [speaker(*s), t.as_str()])?)?;
    }
    d.set_item("dialog", dialog)?;
    d.set_item("dialog_generated", ep.dialog_generated())?;
    d.set_item("steps", ep.sim().steps())?;
    d.set_item("failures", ep.sim().failures())?;
    let (sat, tot) = ep.goal_conditions();
    d.set_item("goal_satisfied", sat)?;
    d.set_item("goal_total", tot)?;
    d.set_item("progress", ep.progress())?;
    d.set_item("success", sat == tot)?;
    match ep.last() {
        Some(r) => {
            d.set_item("action", i64::from(r.action.kind.id()))?;
            d.set_item("action_success", r.success)?;
            d.set_item("failure", r.failure.map(|f| f.code()))?;
            d.set_item("failure_message", r.failure.map(|f| f.message()))?;
            d.set_item("target", r.target.map_or(-1, |t| i64::from(t.0)))?;
        }
        None => {
            // -1, not None: Gymnasium's vector envs batch ints into int arrays.
            d.set_item("action", -1)?;
            d.set_item("action_success", true)?;
            d.set_item("failure", py.None())?;
            d.set_item("failure_message", py.None())?;
            d.set_item("target", -1)?;
        }
    }
    if ep.config().flat_k > 0 {
        let vis = PyList::empty(py);
        for s in ep.slots() {
            let o = PyDict::new(py);
            o.set_item("id", s.id.0)?;
            o.set_item("type", w.obj(s.id).kind.name())?;
            o.set_item("pixels", s.pixels)?;
            o.set_item("point", [s.point[0], s.point[1]])?;
            vis.append(o)?;
        }
        d.set_item("visible", vis)?;
    }
    Ok(d)
}

/// A text description of the episode state (render mode "ansi").
pub fn describe(ep: &Episode) -> String {
    let w = ep.sim().world();
    let a = &w.agent;
    let p = a.position();
    let (sat, tot) = ep.goal_conditions();
    let mut s = format!(
        "floorplan {} ({}) seed {} | step {} failures {}\ntask: {} [{}]\ngoal conditions {sat}/{tot}\n\
         agent at ({:.2}, {:.2}) heading {} pitch {} holding {}\n",
        w.floorplan,
        w.room.kind.name(),
        w.seed,
        ep.sim().steps(),
        ep.sim().failures(),
        ep.description(),
        ep.family(),
        p.x,
        p.z,
        a.heading,
        a.pitch,
        a.held.map_or("nothing".to_string(), |h| format!("{} #{}", w.obj(h).kind.name(), h.0)),
    );
    if let Some(r) = ep.last() {
        let outcome = match r.failure {
            None => "ok".to_string(),
            Some(f) => format!("failed: {} ({})", f.code(), f.message()),
        };
        s.push_str(&format!(
            "last action: {} {outcome}\n",
            r.action.kind.name()
        ));
    }
    if let Some((sp, t)) = ep.dialog().first() {
        s.push_str(&format!(
            "dialog: {} utterances, first {}: {t}\n",
            ep.dialog().len(),
            speaker(*sp)
        ));
    }
    s
}

/// One Gymnasium environment's Rust core.
#[pyclass(name = "EnvCore", module = "hearth._core")]
pub struct EnvCore {
    cfg: Config,
    ep: Option<Episode>,
}

impl EnvCore {
    /// The running episode's simulator (for the commander's oracle calls).
    pub(crate) fn sim(&self) -> PyResult<&hearth_env::Sim> {
        Ok(self.ep()?.sim())
    }

    fn ep(&self) -> PyResult<&Episode> {
        self.ep
            .as_ref()
            .ok_or_else(|| err(Kind::EpisodeFinished, "call reset() before step()"))
    }
    fn out<'py>(&self, py: Python<'py>, o: obs::Obs, s: StepOut) -> PyResult<StepTuple<'py>> {
        let ep = self.ep()?;
        Ok((
            obs::single(py, &self.cfg, o)?,
            s.reward,
            s.terminated,
            s.truncated,
            info(py, ep)?,
        ))
    }
    fn do_step<'py>(&mut self, py: Python<'py>, a: Action) -> PyResult<StepTuple<'py>> {
        let ep = self
            .ep
            .as_mut()
            .ok_or_else(|| err(Kind::EpisodeFinished, "call reset() before step()"))?;
        let (s, o) = py
            .detach(|| guard("step", || ep.step(a).map(|s| (s, obs::observe(ep)))))?
            .map_err(env_error)?;
        self.out(py, o, s)
    }
}

#[pymethods]
impl EnvCore {
    /// `EnvCore(kind, width, height, observations, max_steps, floorplans, flat_k, generate_dialog)`.
    #[new]
    #[pyo3(signature = (kind, width = 300, height = 300, observations = vec!["rgb".to_string()],
        max_steps = 1000, floorplans = None, flat_k = 0, generate_dialog = true))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        kind: &str,
        width: i64,
        height: i64,
        observations: Vec<String>,
        max_steps: i64,
        floorplans: Option<Vec<i64>>,
        flat_k: i64,
        generate_dialog: bool,
    ) -> PyResult<Self> {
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
        Ok(EnvCore { cfg, ep: None })
    }

    /// `{key: (shape, dtype, low, high)}` of the observation.
    fn layout<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        obs::layout(py, &self.cfg)
    }

    /// Number of flat actions (17 + 8 * flat_k).
    #[getter]
    fn flat_n(&self) -> usize {
        crate::episode::FLAT_FIXED + 8 * self.cfg.flat_k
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
        let (ep, o) = py
            .detach(|| {
                guard("reset", || {
                    Episode::new(cfg, seed, spec).map(|ep| {
                        let o = obs::observe(&ep);
                        (ep, o)
                    })
                })
            })?
            .map_err(env_error)?;
        self.ep = Some(ep);
        let ep = self.ep()?;
        Ok((obs::single(py, &self.cfg, o)?, info(py, ep)?))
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
        if !(0..=16).contains(&id) {
            return Err(err(
                Kind::InvalidAction,
                format!("unknown action id {id}: valid ids are 0-16 (the 17 follower actions)"),
            ));
        }
        let a =
            Sim::decode_action(id, coord_arg(x, "x")?, coord_arg(y, "y")?).map_err(sim_error)?;
        self.do_step(py, a)
    }

    /// Takes flat action `a` (0..flat_n); see `hearth.wrappers.FlatActions`.
    fn step_flat<'py>(
        &mut self,
        py: Python<'py>,
        a: &Bound<'py, PyAny>,
    ) -> PyResult<StepTuple<'py>> {
        let n = self.flat_n();
        let id = int_arg(a, Kind::InvalidAction, "flat action", &format!("in 0..{n}"))?;
        let act = self.ep()?.decode_flat(id).ok_or_else(|| {
            err(
                Kind::InvalidAction,
                format!("unknown flat action {id}: valid are 0..{n}"),
            )
        })?;
        self.do_step(py, act)
    }

    /// The `(action id, x, y)` a flat action stands for now.
    fn decode_flat(&self, a: &Bound<'_, PyAny>) -> PyResult<(u8, f32, f32)> {
        let n = self.flat_n();
        let id = int_arg(a, Kind::InvalidAction, "flat action", &format!("in 0..{n}"))?;
        let act = self.ep()?.decode_flat(id).ok_or_else(|| {
            err(
                Kind::InvalidAction,
                format!("unknown flat action {id}: valid are 0..{n}"),
            )
        })?;
        Ok((act.kind.id(), act.point[0], act.point[1]))
    }

    /// Whether the episode has ended (terminated or truncated); false before a reset.
    #[getter]
    fn ended(&self) -> bool {
        self.ep.as_ref().is_some_and(|e| e.is_over())
    }

    /// The flat action mask (bool array of flat_n).
    fn action_mask<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<bool>>> {
        Ok(PyArray1::from_owned_array(
            py,
            Array1::from_vec(self.ep()?.flat_mask()),
        ))
    }

    /// The current observation (fresh arrays).
    fn observe<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let ep = self.ep()?;
        let o = py.detach(|| guard("observe", || obs::observe(ep)))?;
        obs::single(py, &self.cfg, o)
    }

    /// The info dict now.
    fn info<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        info(py, self.ep()?)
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
        let world = self.ep()?.sim().world();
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
        Ok(describe(self.ep()?))
    }

    /// The symbolic state (as `Sim.state()`).
    fn state<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let s = self.ep()?.sim();
        convert::state(py, s.world(), s.steps(), s.failures(), s.done())
    }

    /// Turns the episode just reset into an EDH episode: replays the history of
    /// `instance` (EDH JSON) from `game` (game JSON), then restarts the counters
    /// with the segment's expected state changes as the goal. Returns
    /// `{"actions": [[id, x, y, success, failure, target type], ...], "frames": [rgb, ...]}`.
    #[pyo3(signature = (instance, game, frames = false))]
    fn start_edh<'py>(
        &mut self,
        py: Python<'py>,
        instance: &str,
        game: &str,
        frames: bool,
    ) -> PyResult<Bound<'py, PyDict>> {
        let bad = |what: &str, e: serde_json::Error| {
            err(Kind::Dataset, format!("not an {what} record: {e}"))
        };
        let inst: hearth_env::benchmark::edh::EdhInstance =
            serde_json::from_str(instance).map_err(|e| bad("EDH", e))?;
        let game: hearth_env::benchmark::game::Game =
            serde_json::from_str(game).map_err(|e| bad("game", e))?;
        let ep = self
            .ep
            .as_mut()
            .ok_or_else(|| err(Kind::EpisodeFinished, "call reset() before start_edh()"))?;
        let (results, seen) = py
            .detach(|| guard("start_edh", || ep.start_edh(&inst, &game, frames)))?
            .map_err(env_error)?;
        let actions = PyList::empty(py);
        let world = ep.sim().world();
        for r in &results {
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
        let d = PyDict::new(py);
        d.set_item("actions", actions)?;
        let imgs = PyList::empty(py);
        for f in seen {
            let a = numpy::ndarray::Array3::from_shape_vec((f.height, f.width, 3), f.rgb)
                .map_err(|_| err(Kind::Internal, "renderer returned a bad rgb buffer"))?;
            imgs.append(numpy::PyArray3::from_owned_array(py, a))?;
        }
        d.set_item("frames", imgs)?;
        Ok(d)
    }

    /// Steps recorded actions `[(id, x, y)]` without observations (e.g. an EDH
    /// history); returns their step results.
    fn replay<'py>(
        &mut self,
        py: Python<'py>,
        actions: Vec<(i64, f32, f32)>,
    ) -> PyResult<Bound<'py, PyList>> {
        let acts = actions
            .into_iter()
            .map(|(a, x, y)| Sim::decode_action(a, x, y).map_err(sim_error))
            .collect::<PyResult<Vec<Action>>>()?;
        let ep = self
            .ep
            .as_mut()
            .ok_or_else(|| err(Kind::EpisodeFinished, "call reset() before replay()"))?;
        let rs = py
            .detach(|| guard("replay", || ep.replay(&acts)))?
            .map_err(env_error)?;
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

    /// Restores bytes from `get_state` (this core must have been reset once, or
    /// is reset on floorplan 1 first).
    fn set_state(&mut self, py: Python<'_>, state: &[u8]) -> PyResult<()> {
        let s: crate::episode::State = serde_json::from_slice(state)
            .map_err(|e| err(Kind::InvalidSnapshot, format!("not an episode state: {e}")))?;
        let cfg = self.cfg.clone();
        let ep = self.ep.take();
        let ep = py
            .detach(|| {
                guard("set_state", || {
                    let mut ep = match ep {
                        Some(ep) => ep,
                        None => Episode::new(
                            cfg,
                            0,
                            ResetSpec {
                                floorplan: Some(1),
                                task: None,
                                dialog: Some(vec![]),
                            },
                        )?,
                    };
                    ep.set_state(s).map(|_| ep)
                })
            })?
            .map_err(env_error)?;
        self.ep = Some(ep);
        Ok(())
    }
}
