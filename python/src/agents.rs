//! `hearth.agents.Jarvis` from Python: JARVIS acting on any hearth environment's
//! observations (`act(obs, info) -> action`). It reads the dialog (and, in EDH,
//! the history) from `info`, and the frames from `obs` (oracle perception: the
//! env's depth and semantic images), exactly what a TEACh agent may see.

use crate::errors::{self, Kind};
use hearth_agents::executor::SuccessMode;
use hearth_agents::jarvis::{ExplorerKind, Jarvis, JarvisConfig};
use hearth_agents::Observation;
use hearth_env::catalog::ObjectType;
use hearth_env::dialog::{Speaker, Utterance};
use hearth_env::subgoal::ActionRecord;
use hearth_env::ActionKind;
use numpy::{PyReadonlyArray2, PyReadonlyArray3, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

/// Depth at or beyond this is "nothing" (the envs clamp infinity to 20 m).
const FAR: f32 = 19.99;

/// JARVIS for Python envs.
#[pyclass(name = "JarvisCore", module = "hearth._core", unsendable)]
pub struct JarvisCore {
    cfg: JarvisConfig,
    agent: Option<Jarvis>,
}

fn speaker(s: &str) -> PyResult<Speaker> {
    Speaker::from_name(s).ok_or_else(|| {
        errors::err(
            Kind::InvalidOption,
            format!("unknown speaker {s:?} in info['dialog']: 'Commander' or 'Follower'"),
        )
    })
}

#[pymethods]
impl JarvisCore {
    /// `JarvisCore(explorer="frontier"|"random", commonsense=True, success="pixel"|"sim_flag", seed=0)`.
    #[new]
    #[pyo3(signature = (explorer = "frontier", commonsense = true, success = "pixel", seed = 0))]
    fn new(explorer: &str, commonsense: bool, success: &str, seed: u64) -> PyResult<Self> {
        let explorer = match explorer {
            "frontier" => ExplorerKind::Frontier,
            "random" => ExplorerKind::Random,
            o => {
                return Err(errors::err(
                    Kind::InvalidOption,
                    format!("unknown explorer {o:?}: 'frontier' or 'random'"),
                ))
            }
        };
        let success = match success {
            "pixel" => SuccessMode::Pixel,
            "sim_flag" => SuccessMode::SimFlag,
            o => {
                return Err(errors::err(
                    Kind::InvalidOption,
                    format!("unknown success detection {o:?}: 'pixel' or 'sim_flag'"),
                ))
            }
        };
        Ok(JarvisCore {
            cfg: JarvisConfig {
                explorer,
                commonsense,
                success,
                seed,
                ..JarvisConfig::default()
            },
            agent: None,
        })
    }

    /// Forgets the episode (the next `act` starts a new one from its `info`).
    fn reset(&mut self) {
        self.agent = None;
    }

    /// Whether an episode is under way.
    #[getter]
    fn started(&self) -> bool {
        self.agent.is_some()
    }

    /// Starts an episode: `dialog` = [(speaker, text)], `history` = [(action id,
    /// success, target type or None)].
    fn start(
        &mut self,
        dialog: Vec<(String, String)>,
        history: Vec<(u8, bool, Option<String>)>,
    ) -> PyResult<()> {
        let dialog = dialog
            .into_iter()
            .map(|(s, text)| {
                Ok(Utterance {
                    speaker: speaker(&s)?,
                    text,
                    at: 0,
                })
            })
            .collect::<PyResult<Vec<_>>>()?;
        let history = history
            .into_iter()
            .map(|(a, success, t)| {
                let kind = ActionKind::from_id(a).ok_or_else(|| {
                    errors::err(
                        Kind::InvalidAction,
                        format!("unknown history action id {a}"),
                    )
                })?;
                let target =
                    t.and_then(|n| ObjectType::ALL.iter().copied().find(|o| o.name() == n));
                Ok(ActionRecord {
                    kind,
                    success,
                    target,
                })
            })
            .collect::<PyResult<Vec<_>>>()?;
        let mut j = Jarvis::new(self.cfg.clone());
        errors::guard("Jarvis.reset", || j.reset(&dialog, &history))?;
        self.agent = Some(j);
        Ok(())
    }

    /// One step from the env's arrays: returns (action id, x, y).
    #[pyo3(signature = (rgb, depth, semantic, instance, last_success = None))]
    fn act(
        &mut self,
        rgb: PyReadonlyArray3<'_, u8>,
        depth: PyReadonlyArray2<'_, f32>,
        semantic: PyReadonlyArray2<'_, i32>,
        instance: PyReadonlyArray2<'_, i32>,
        last_success: Option<bool>,
    ) -> PyResult<(u8, f32, f32)> {
        let agent = self
            .agent
            .as_mut()
            .ok_or_else(|| errors::err(Kind::EpisodeFinished, "call start() before act()"))?;
        let shape = rgb.shape().to_vec();
        let (h, w) = (shape[0], shape[1]);
        if depth.shape() != [h, w]
            || semantic.shape() != [h, w]
            || instance.shape() != [h, w]
            || shape[2] != 3
        {
            return Err(errors::err(
                Kind::InvalidOption,
                format!(
                    "rgb {:?}, depth {:?}, semantic {:?} and instance {:?} must be HxWx3, HxW, \
                     HxW and HxW",
                    shape,
                    depth.shape(),
                    semantic.shape(),
                    instance.shape()
                ),
            ));
        }
        let rgb: Vec<u8> = rgb.as_array().iter().copied().collect();
        let depth: Vec<f32> = depth
            .as_array()
            .iter()
            .map(|&d| if d >= FAR { f32::INFINITY } else { d })
            .collect();
        let sem: Vec<u16> = semantic
            .as_array()
            .iter()
            .map(|&c| u16::try_from(c).unwrap_or(0))
            .collect();
        let inst: Vec<u32> = instance
            .as_array()
            .iter()
            .map(|&c| u32::try_from(c).unwrap_or(0))
            .collect();
        let obs = Observation {
            rgb: &rgb,
            depth: &depth,
            semantic: &sem,
            instance: &inst,
            width: w,
            height: h,
            last_success,
        };
        let (k, x, y) = errors::guard("Jarvis.act", || agent.act(&obs))?;
        Ok((k.id(), x, y))
    }

    /// The current plan as (verb, class) pairs.
    fn plan<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        let out = PyList::empty(py);
        if let Some(a) = &self.agent {
            for g in a.plan() {
                out.append((format!("{:?}", g.verb), g.class.name()))?;
            }
        }
        Ok(out)
    }

    /// Settings, for `repr`.
    fn config<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        d.set_item("explorer", format!("{:?}", self.cfg.explorer))?;
        d.set_item("commonsense", self.cfg.commonsense)?;
        d.set_item("success", format!("{:?}", self.cfg.success))?;
        d.set_item("seed", self.cfg.seed)?;
        Ok(d)
    }
}
