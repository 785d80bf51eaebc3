//! `hearth._core.Sim`: one episode in one home, and its `Snapshot`.
//!
//! Invariants: arguments are validated here (raising the `HearthError` tree)
//! before the core sees them; every call into the core runs under
//! [`errors::guard`], so a panic becomes `InternalError`, after which a `Sim`
//! that was mid-step refuses further steps (its state may be half-updated).
//! Stepping and rendering release the GIL. Arrays returned are freshly
//! allocated per call and owned by NumPy.

use crate::convert::{self, type_name};
use crate::errors::{self, err, guard, sim_error, Kind};
use hearth_env::scene::SceneError;
use hearth_env::sim::{Snapshot, MAX_FAILURES, MAX_STEPS};
use hearth_env::{Action, Sim};
use numpy::ndarray::{Array2, Array3};
use numpy::{PyArray2, PyArray3};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyBytes, PyDict, PyFloat};

/// Largest render side, as enforced by the core.
const MAX_RES: i64 = 4096;

/// An integer argument (Python int or anything with `__index__`, not bool or float).
pub(crate) fn int_arg(
    obj: &Bound<'_, PyAny>,
    kind: Kind,
    what: &str,
    allowed: &str,
) -> PyResult<i64> {
    let wrong = || {
        err(
            kind,
            format!(
                "{what} must be an integer ({allowed}), got {}",
                type_name(obj)
            ),
        )
    };
    if obj.is_instance_of::<PyBool>() || obj.is_instance_of::<PyFloat>() {
        return Err(wrong());
    }
    obj.extract::<i64>().map_err(|_| wrong())
}

/// A point coordinate (int or float); its range is checked by the core.
pub(crate) fn coord_arg(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<f32> {
    if obj.is_instance_of::<PyBool>() {
        return Err(err(
            Kind::InvalidPoint,
            format!("point {what} must be a number in [0, 1], got bool"),
        ));
    }
    obj.extract::<f64>().map(|v| v as f32).map_err(|_| {
        err(
            Kind::InvalidPoint,
            format!(
                "point {what} must be a number in [0, 1], got {}",
                type_name(obj)
            ),
        )
    })
}

fn decode(
    action: &Bound<'_, PyAny>,
    x: &Bound<'_, PyAny>,
    y: &Bound<'_, PyAny>,
) -> PyResult<Action> {
    let id = int_arg(
        action,
        Kind::InvalidAction,
        "action",
        "an action id in 0..=17; see hearth.action_names()",
    )?;
    let (x, y) = (coord_arg(x, "x")?, coord_arg(y, "y")?);
    Sim::decode_action(id, x, y).map_err(sim_error)
}

fn resolution(width: &Bound<'_, PyAny>, height: &Bound<'_, PyAny>) -> PyResult<(usize, usize)> {
    let allowed = "in 1..=4096";
    let w = int_arg(width, Kind::InvalidResolution, "width", allowed)?;
    let h = int_arg(height, Kind::InvalidResolution, "height", allowed)?;
    if !(1..=MAX_RES).contains(&w) || !(1..=MAX_RES).contains(&h) {
        return Err(err(
            Kind::InvalidResolution,
            format!("invalid resolution {w}x{h}: width and height must be in 1..=4096"),
        ));
    }
    Ok((w as usize, h as usize))
}

/// The message of an unknown floorplan id (also for ids that do not fit a u32).
fn unknown_floorplan(id: i64) -> PyErr {
    let text = SceneError::UnknownFloorplan(0).to_string();
    let allowed = text.split_once(": ").map(|(_, a)| a).unwrap_or(&text);
    err(
        Kind::UnknownFloorplan,
        format!("unknown floorplan {id}: {allowed}"),
    )
}

/// A saved episode state, from `Sim.snapshot()`; restore it with `Sim.restore()`.
#[pyclass(frozen, name = "Snapshot", module = "hearth._core")]
pub struct PySnapshot {
    inner: Snapshot,
    floorplan: u32,
    seed: u64,
    steps: u32,
}

#[pymethods]
impl PySnapshot {
    /// The floorplan of the home it was taken in.
    #[getter]
    fn floorplan(&self) -> u32 {
        self.floorplan
    }
    /// The episode seed of the home it was taken in.
    #[getter]
    fn seed(&self) -> u64 {
        self.seed
    }
    /// Steps taken when it was taken.
    #[getter]
    fn steps(&self) -> u32 {
        self.steps
    }
    fn __repr__(&self) -> String {
        format!(
            "Snapshot(floorplan={}, seed={}, steps={})",
            self.floorplan, self.seed, self.steps
        )
    }
}

/// One episode in one home: `Sim(floorplan, seed)`.
#[pyclass(name = "Sim", module = "hearth._core")]
pub struct PySim {
    inner: Sim,
    /// Set when a step panicked: the world may be half-updated.
    broken: Option<String>,
}

impl PySim {
    /// The simulator, unless an internal error made it unusable.
    pub(crate) fn sim(&self) -> PyResult<&Sim> {
        self.check_usable()?;
        Ok(&self.inner)
    }

    fn check_usable(&self) -> PyResult<()> {
        match &self.broken {
            Some(why) => Err(err(
                Kind::Internal,
                format!("this Sim is unusable after an internal error ({why}); create a new one"),
            )),
            None => Ok(()),
        }
    }
}

#[pymethods]
impl PySim {
    /// Builds the episode world of `floorplan` with objects placed from `seed`.
    #[new]
    fn new(
        py: Python<'_>,
        floorplan: &Bound<'_, PyAny>,
        seed: &Bound<'_, PyAny>,
    ) -> PyResult<Self> {
        let allowed = "1-30, 201-230, 301-330 or 401-430";
        let fp = int_arg(floorplan, Kind::UnknownFloorplan, "floorplan", allowed)?;
        let fp = u32::try_from(fp).map_err(|_| unknown_floorplan(fp))?;
        let seed = seed.extract::<u64>().map_err(|_| {
            err(
                Kind::InvalidSeed,
                "seed must be an integer in 0..2**64 (a non-negative int)",
            )
        })?;
        let sim = py
            .detach(|| guard("scene generation", || Sim::new(fp, seed)))?
            .map_err(sim_error)?;
        Ok(PySim {
            inner: sim,
            broken: None,
        })
    }

    /// Validates an action without a scene: returns `(action_id, x, y)` or raises
    /// `InvalidActionError` / `InvalidPointError`.
    #[staticmethod]
    #[pyo3(signature = (action, x = None, y = None))]
    fn decode_action(
        py: Python<'_>,
        action: &Bound<'_, PyAny>,
        x: Option<&Bound<'_, PyAny>>,
        y: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<(u8, f32, f32)> {
        let half = PyFloat::new(py, 0.5).into_any();
        let a = decode(action, x.unwrap_or(&half), y.unwrap_or(&half))?;
        Ok((a.kind.id(), a.point[0], a.point[1]))
    }

    /// Takes one action (an id in 0..=17) at image point (x, y) and returns what it did.
    #[pyo3(signature = (action, x = None, y = None))]
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        action: &Bound<'py, PyAny>,
        x: Option<&Bound<'py, PyAny>>,
        y: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let half = PyFloat::new(py, 0.5).into_any();
        let a = decode(action, x.unwrap_or(&half), y.unwrap_or(&half))?;
        self.check_usable()?;
        if self.inner.done() {
            return Err(err(
                Kind::EpisodeFinished,
                format!(
                    "the episode is over after {} steps and {} failures (Stop, {MAX_STEPS} steps \
                     or {MAX_FAILURES} failures); create a new Sim or restore a snapshot",
                    self.inner.steps(),
                    self.inner.failures()
                ),
            ));
        }
        let sim = &mut self.inner;
        let r = py.detach(|| guard("step", || sim.step(a)));
        match r {
            Ok(r) => convert::step_result(py, &r),
            Err(e) => {
                self.broken = Some(format!("a panic during step {}", self.inner.steps()));
                Err(e)
            }
        }
    }

    /// Renders the egocentric view (default 300 x 300; `height` defaults to `width`):
    /// a dict of fresh arrays `rgb` (HxWx3 uint8),
    /// `depth` (HxW float32 metres, inf where nothing) and `instance` (HxW uint32,
    /// object id + 1, 0 where nothing).
    #[pyo3(signature = (width = None, height = None))]
    fn render<'py>(
        &self,
        py: Python<'py>,
        width: Option<&Bound<'py, PyAny>>,
        height: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let default = (hearth_env::render::DEFAULT_RES as i64)
            .into_pyobject(py)?
            .into_any();
        let width = width.unwrap_or(&default);
        // A single size means a square image.
        let (w, h) = resolution(width, height.unwrap_or(width))?;
        self.check_usable()?;
        let sim = &self.inner;
        let frame = py
            .detach(|| guard("render", || sim.render(w, h)))?
            .map_err(sim_error)?;
        let bad = |what: &str| {
            err(
                Kind::Internal,
                format!("renderer returned a bad {what} buffer"),
            )
        };
        let rgb = Array3::from_shape_vec((h, w, 3), frame.rgb).map_err(|_| bad("rgb"))?;
        let depth = Array2::from_shape_vec((h, w), frame.depth).map_err(|_| bad("depth"))?;
        let inst = Array2::from_shape_vec((h, w), frame.instance).map_err(|_| bad("instance"))?;
        let d = PyDict::new(py);
        d.set_item("rgb", PyArray3::from_owned_array(py, rgb))?;
        d.set_item("depth", PyArray2::from_owned_array(py, depth))?;
        d.set_item("instance", PyArray2::from_owned_array(py, inst))?;
        Ok(d)
    }

    /// A north-up map of the room (HxWx3 uint8) at `px_per_metre` pixels per metre.
    #[pyo3(signature = (px_per_metre = 40.0))]
    fn top_down<'py>(
        &self,
        py: Python<'py>,
        px_per_metre: f64,
    ) -> PyResult<Bound<'py, PyArray3<u8>>> {
        self.check_usable()?;
        let room = self.inner.world().room;
        let side = f64::from(room.width.max(room.depth)) * px_per_metre;
        if !px_per_metre.is_finite() || px_per_metre <= 0.0 || side > MAX_RES as f64 {
            return Err(err(
                Kind::InvalidResolution,
                format!(
                    "invalid px_per_metre {px_per_metre}: must be positive and keep the map \
                     within 4096 px (this room is {:.2} x {:.2} m)",
                    room.width, room.depth
                ),
            ));
        }
        let world = self.inner.world();
        let (w, h, rgb) = py.detach(|| {
            guard("top_down", || {
                hearth_env::render::top_down(world, px_per_metre as f32)
            })
        })?;
        let img = Array3::from_shape_vec((h, w, 3), rgb)
            .map_err(|_| err(Kind::Internal, "top-down renderer returned a bad buffer"))?;
        Ok(PyArray3::from_owned_array(py, img))
    }

    /// Objects in the egocentric view at the targeting resolution, as `(id, pixels)` pairs
    /// in id order.
    fn visible_objects(&self, py: Python<'_>) -> PyResult<Vec<(u32, u32)>> {
        self.check_usable()?;
        let sim = &self.inner;
        let v = py.detach(|| guard("visible_objects", || sim.visible_objects()))?;
        Ok(v.into_iter().map(|(id, n)| (id.0, n)).collect())
    }

    /// The symbolic state: agent, room and every object with its properties.
    fn state<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let s = &self.inner;
        convert::state(py, s.world(), s.steps(), s.failures(), s.done())
    }

    /// Stable bytes of the whole world state (equal bytes = equal states).
    fn state_bytes<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyBytes>> {
        let bytes = guard("state_bytes", || self.inner.world().to_bytes())?;
        Ok(PyBytes::new(py, &bytes))
    }

    /// Saves the episode state (world and counters).
    fn snapshot(&self) -> PyResult<PySnapshot> {
        self.check_usable()?;
        let w = self.inner.world();
        Ok(PySnapshot {
            inner: self.inner.snapshot(),
            floorplan: w.floorplan,
            seed: w.seed,
            steps: self.inner.steps(),
        })
    }

    /// Restores a snapshot. One taken in another home (floorplan or seed) turns this Sim
    /// into that episode: `floorplan`, `seed` and the counters all come from the snapshot.
    fn restore(&mut self, py: Python<'_>, snapshot: &Bound<'_, PyAny>) -> PyResult<()> {
        let snap = snapshot.cast::<PySnapshot>().map_err(|_| {
            err(
                Kind::InvalidSnapshot,
                "restore() takes a Snapshot returned by Sim.snapshot()",
            )
        })?;
        let snap = snap.get();
        let sim = &mut self.inner;
        py.detach(|| guard("restore", || sim.restore(&snap.inner)))?;
        self.broken = None;
        Ok(())
    }

    /// Steps taken so far.
    #[getter]
    fn steps(&self) -> u32 {
        self.inner.steps()
    }
    /// Failed actions so far.
    #[getter]
    fn failures(&self) -> u32 {
        self.inner.failures()
    }
    /// Whether the episode is over (Stop, 1000 steps or 30 failures).
    #[getter]
    fn done(&self) -> bool {
        self.inner.done()
    }
    /// The floorplan id.
    #[getter]
    fn floorplan(&self) -> u32 {
        self.inner.world().floorplan
    }
    /// The episode seed.
    #[getter]
    fn seed(&self) -> u64 {
        self.inner.world().seed
    }

    fn __repr__(&self) -> String {
        let w = self.inner.world();
        format!(
            "Sim(floorplan={}, seed={}, steps={}, failures={}, done={})",
            w.floorplan,
            w.seed,
            self.inner.steps(),
            self.inner.failures(),
            self.inner.done()
        )
    }
}

/// Registers the classes.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PySim>()?;
    m.add_class::<PySnapshot>()?;
    errors::register(m)
}
