//! `hearth.agents.Jarvis` from Python: JARVIS acting on any hearth environment's
//! observations (`act(obs, info) -> action`). It reads the dialog (and, in EDH,
//! the history) from `info`, and the frames from `obs` (oracle perception: the
//! env's depth and semantic images), exactly what a TEACh agent may see.

use crate::errors::{self, Kind};
use crate::explorer::GoalTransformerCore;
use crate::perception::PerceptionCore;
use crate::planner::PlannerCore;
use hearth_agents::commander::{Hint, Message, MessageKind};
use hearth_agents::eval::{EvalAgent, JarvisAgent};
use hearth_agents::executor::SuccessMode;
use hearth_agents::jarvis::{ExplorerKind, JarvisConfig, PerceptionKind, PlannerKind};
use hearth_env::catalog::ObjectType;
use hearth_env::dialog::Speaker;
use hearth_env::render::Frame;
use hearth_env::subgoal::ActionRecord;
use hearth_env::ActionKind;
use numpy::{PyReadonlyArray2, PyReadonlyArray3, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

/// Depth at or beyond this is "nothing" (the envs clamp infinity to 20 m).
const FAR: f32 = 19.99;

/// `JarvisCore.inspect()`: the subgoal and the map picture.
type Inspected<'py> = (Option<String>, Option<Bound<'py, numpy::PyArray3<u8>>>);

/// JARVIS for Python envs: the evaluator's own JARVIS agent, fed from arrays.
#[pyclass(name = "JarvisCore", module = "hearth._core", unsendable)]
pub struct JarvisCore {
    cfg: JarvisConfig,
    agent: Option<JarvisAgent>,
}

pub(crate) fn object_type(name: &str, what: &str) -> PyResult<ObjectType> {
    ObjectType::ALL
        .iter()
        .copied()
        .find(|o| o.name() == name)
        .ok_or_else(|| {
            errors::err(
                Kind::InvalidOption,
                format!("unknown object type {name:?} in {what}: see hearth.object_types()"),
            )
        })
}

pub(crate) fn speaker(s: &str) -> PyResult<Speaker> {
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

    /// Forgets the episode (the next `act` starts a new one from its `info`);
    /// `seed` replaces the seed of its random choices.
    #[pyo3(signature = (seed = None))]
    fn reset(&mut self, seed: Option<u64>) {
        if let Some(s) = seed {
            self.cfg.seed = s;
        }
        self.agent = None;
    }

    /// Whether an episode is under way.
    #[getter]
    fn started(&self) -> bool {
        self.agent.is_some()
    }

    /// Starts an episode: `dialog` = [(speaker, text)], `history` = [(action id,
    /// success, target type or None)], `planner` a learned planner (default: the
    /// lexicon), `perception` a learned perception model (default: the oracle)
    /// with `perception_mode` "both", "segmentation" or "depth" (what it gives).
    /// `goal_transformer` a learned explorer (default: the configured one).
    /// With `listen` it is a TATC follower: it reads each commander message as it
    /// arrives and asks (Text actions) instead of stopping.
    #[pyo3(signature = (dialog, history, planner = None, perception = None, perception_mode = "both", goal_transformer = None, listen = false))]
    #[allow(clippy::too_many_arguments)]
    fn start(
        &mut self,
        dialog: Vec<(String, String)>,
        history: Vec<(u8, bool, Option<String>)>,
        planner: Option<PyRef<'_, PlannerCore>>,
        perception: Option<PyRef<'_, PerceptionCore>>,
        perception_mode: &str,
        goal_transformer: Option<PyRef<'_, GoalTransformerCore>>,
        listen: bool,
    ) -> PyResult<()> {
        let dialog = crate::planner::utterances(dialog)?;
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
        let mut cfg = self.cfg.clone();
        if let Some(p) = planner {
            cfg.planner = PlannerKind::Learned(p.0.clone());
        }
        if let Some(p) = perception {
            cfg.perception = PerceptionKind::Learned(
                p.0.clone(),
                crate::perception::perception_learn(perception_mode)?,
            );
        }
        if let Some(g) = goal_transformer {
            cfg.explorer = ExplorerKind::GoalTransformer(g.0.clone());
        }
        let mut j = JarvisAgent::with_config(cfg, "jarvis".into());
        errors::guard("Jarvis.reset", || j.begin(&dialog, &history, &[]))?;
        if listen {
            j.listen();
        }
        self.agent = Some(j);
        Ok(())
    }

    /// TATC: the commander said `text`, with an optional location hint
    /// `(requested type, object type, metres ahead, metres left)` and the
    /// object's pixels `[(x, y)]` in [0, 1] in the current view (full information).
    #[pyo3(signature = (text, hint = None, hotspots = None))]
    fn hear(
        &mut self,
        text: String,
        hint: Option<(String, String, f32, f32)>,
        hotspots: Option<Vec<(f32, f32)>>,
    ) -> PyResult<()> {
        let agent = self
            .agent
            .as_mut()
            .ok_or_else(|| errors::err(Kind::EpisodeFinished, "call start() before hear()"))?;
        let hint = match hint {
            Some((req, obj, ahead, left)) => Some(Hint {
                requested: object_type(&req, "the hint")?,
                object_type: object_type(&obj, "the hint")?,
                ahead,
                left,
                hotspots: hotspots
                    .unwrap_or_default()
                    .into_iter()
                    .map(|(x, y)| [x, y])
                    .collect(),
            }),
            None => None,
        };
        errors::guard("Jarvis.hear", || {
            agent.hear(&Message {
                text,
                hint,
                kind: MessageKind::Step,
            })
        })
    }

    /// TATC: what it said with its last Text action (id 17), taken once; None otherwise.
    fn utterance(&mut self) -> Option<String> {
        self.agent.as_mut().and_then(|a| a.take_utterance())
    }

    /// TATC: how often a commander message changed its plan this episode.
    #[getter]
    fn plan_changes(&self) -> u32 {
        self.agent.as_ref().map_or(0, |a| a.plan_change_count())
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
        let frame = Frame {
            width: w,
            height: h,
            rgb: rgb.as_array().iter().copied().collect(),
            depth: depth
                .as_array()
                .iter()
                .map(|&d| if d >= FAR { f32::INFINITY } else { d })
                .collect(),
            instance: instance
                .as_array()
                .iter()
                .map(|&c| u32::try_from(c).unwrap_or(0))
                .collect(),
        };
        let sem: Vec<u16> = semantic
            .as_array()
            .iter()
            .map(|&c| u16::try_from(c).unwrap_or(0))
            .collect();
        let a = errors::guard("Jarvis.act", || {
            agent.act_on(&frame, Some(&sem), last_success)
        })?;
        let (k, x, y) = (a.kind, a.point[0], a.point[1]);
        Ok((k.id(), x, y))
    }

    /// The current plan as (verb, class) pairs.
    fn plan<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        let out = PyList::empty(py);
        if let Some(a) = &self.agent {
            for g in a.jarvis().plan() {
                out.append((format!("{:?}", g.verb), g.class.name()))?;
            }
        }
        Ok(out)
    }

    /// What it shows a person watching: `(subgoal, map)`, the subgoal it works on
    /// ("Pickup Mug") and its semantic map as an HxWx3 uint8 picture (see
    /// `hearth.video`); both None before an episode.
    fn inspect<'py>(&self, py: Python<'py>) -> PyResult<Inspected<'py>> {
        use hearth_agents::eval::EvalAgent;
        let Some(a) = &self.agent else {
            return Ok((None, None));
        };
        let seen = a.inspect();
        let map = match seen.map {
            Some(img) => {
                let arr =
                    numpy::ndarray::Array3::from_shape_vec((img.height, img.width, 3), img.rgb)
                        .map_err(|_| errors::err(Kind::Internal, "agent map has a bad buffer"))?;
                Some(numpy::PyArray3::from_owned_array(py, arr))
            }
            None => None,
        };
        Ok((seen.subgoal, map))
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
