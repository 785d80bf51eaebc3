//! `hearth._core.EnvConfig`: the core's `EnvConfig` (one settings object of an
//! environment, validated by the core). Frozen; pickles by value.

use crate::convert::type_name;
use crate::errors::{config_error, err, Kind};
use crate::obs;
use hearth_env::episode::{EnvConfig, Kind as EnvKind, ObsKeys};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};

/// An environment's settings: kind, resolution, observations, step limit,
/// floorplan pool, flat-action target slots, dialog generation and whether drawn
/// tasks must be solvable.
#[pyclass(frozen, eq, name = "EnvConfig", module = "hearth._core")]
#[derive(Clone, PartialEq)]
pub struct PyEnvConfig {
    pub(crate) inner: EnvConfig,
}

/// The constructor's arguments, in order (`__reduce__` passes them positionally).
const ARGS: [&str; 9] = [
    "kind",
    "width",
    "height",
    "observations",
    "max_steps",
    "floorplans",
    "target_slots",
    "generate_dialog",
    "solvable_only",
];

#[pymethods]
impl PyEnvConfig {
    /// `EnvConfig(kind="household", width=None, ...)`: `None` takes the kind's default.
    #[new]
    #[pyo3(signature = (kind = "household", width = None, height = None, observations = None,
        max_steps = None, floorplans = None, target_slots = None, generate_dialog = None,
        solvable_only = None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        kind: &str,
        width: Option<i64>,
        height: Option<i64>,
        observations: Option<Vec<String>>,
        max_steps: Option<i64>,
        floorplans: Option<Vec<i64>>,
        target_slots: Option<i64>,
        generate_dialog: Option<bool>,
        solvable_only: Option<bool>,
    ) -> PyResult<Self> {
        let mut c = EnvConfig::of_kind(EnvKind::from_name(kind).map_err(config_error)?);
        let (w, h) = (
            width.unwrap_or(c.width as i64),
            height.unwrap_or(c.height as i64),
        );
        c = c.with_resolution(w, h).map_err(config_error)?;
        if let Some(o) = observations {
            c.obs = ObsKeys::from_names(&o).map_err(config_error)?;
        }
        if let Some(m) = max_steps {
            c = c.with_max_steps(m).map_err(config_error)?;
        }
        if let Some(f) = floorplans {
            c = c.with_floorplans(Some(&f)).map_err(config_error)?;
        }
        if let Some(k) = target_slots {
            c = c.with_slots(k).map_err(config_error)?;
        }
        if let Some(d) = generate_dialog {
            c.dialog = d;
        }
        if let Some(s) = solvable_only {
            c.solvable_only = s;
        }
        Ok(PyEnvConfig { inner: c })
    }

    /// A copy with some settings changed (the constructor's keyword arguments but
    /// `kind`, checked as the constructor checks them).
    #[pyo3(signature = (**changes))]
    fn replace<'py>(
        slf: &Bound<'py, Self>,
        changes: Option<&Bound<'py, PyDict>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let (cls, args) = Self::__reduce__(slf)?;
        let kwargs = PyDict::new(slf.py());
        for (k, v) in ARGS.iter().zip(args.iter()) {
            kwargs.set_item(k, v)?;
        }
        if let Some(c) = changes {
            if c.contains("kind")? {
                return Err(err(
                    Kind::InvalidOption,
                    "replace() keeps the kind; make a new EnvConfig for another kind",
                ));
            }
            kwargs.update(c.as_mapping())?;
        }
        cls.call((), Some(&kwargs))
    }

    /// "household" or "pickup".
    #[getter]
    fn kind(&self) -> &'static str {
        self.inner.kind.name()
    }
    /// Observation width.
    #[getter]
    fn width(&self) -> usize {
        self.inner.width
    }
    /// Observation height.
    #[getter]
    fn height(&self) -> usize {
        self.inner.height
    }
    /// Observation names.
    #[getter]
    fn observations(&self) -> Vec<&'static str> {
        self.inner.obs.names()
    }
    /// The step limit.
    #[getter]
    fn max_steps(&self) -> u32 {
        self.inner.max_steps
    }
    /// The floorplan pool.
    #[getter]
    fn floorplans(&self) -> Vec<u32> {
        self.inner.floorplans.clone()
    }
    /// Flat-action target slots.
    #[getter]
    fn target_slots(&self) -> usize {
        self.inner.slots
    }
    /// Whether Household resets generate the dialog.
    #[getter]
    fn generate_dialog(&self) -> bool {
        self.inner.dialog
    }
    /// Whether Household resets that draw their task hand out only tasks the
    /// expert solves.
    #[getter]
    fn solvable_only(&self) -> bool {
        self.inner.solvable_only
    }
    /// Number of flat actions (17 + 8 * target_slots).
    #[getter]
    fn flat_n(&self) -> usize {
        self.inner.flat_actions()
    }
    /// `{key: (shape, dtype, low, high)}` of one observation.
    fn layout<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        obs::layout(py, &self.inner)
    }

    fn __reduce__<'py>(
        slf: &Bound<'py, Self>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
        let c = &slf.get().inner;
        let args = (
            c.kind.name(),
            c.width,
            c.height,
            c.obs.names(),
            c.max_steps,
            c.floorplans.clone(),
            c.slots,
            c.dialog,
            c.solvable_only,
        )
            .into_pyobject(slf.py())?;
        Ok((slf.get_type().into_any(), args))
    }

    fn __repr__(&self) -> String {
        let c = &self.inner;
        let names: Vec<String> = c.obs.names().iter().map(|n| format!("'{n}'")).collect();
        let pool = if c.floorplans == hearth_env::scene::floorplan_ids() {
            "None".to_string()
        } else {
            format!("{:?}", c.floorplans)
        };
        format!(
            "EnvConfig(kind='{}', width={}, height={}, observations=[{}], max_steps={}, \
             floorplans={pool}, target_slots={}, generate_dialog={}, solvable_only={})",
            c.kind.name(),
            c.width,
            c.height,
            names.join(", "),
            c.max_steps,
            c.slots,
            if c.dialog { "True" } else { "False" },
            if c.solvable_only { "True" } else { "False" }
        )
    }
}

/// The config of an `EnvConfig` argument (anything else is refused by name).
pub fn config_arg(obj: &Bound<'_, PyAny>) -> PyResult<EnvConfig> {
    obj.cast::<PyEnvConfig>()
        .map(|c| c.get().inner.clone())
        .map_err(|_| {
            err(
                Kind::InvalidOption,
                format!("expected a hearth.EnvConfig, got {}", type_name(obj)),
            )
        })
}
