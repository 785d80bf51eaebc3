//! JARVIS as an [`EvalAgent`]: oracle perception (the environment's depth and
//! ground-truth semantic image) or a learned one, the ablation switches of the paper's Table 4,
//! and TATC listening (each commander message is added to the dialog and the
//! plan is rebuilt, keeping the map; subgoals already achieved are dropped).

use super::{EpisodeStart, EvalAgent, Message, View};
use crate::executor::SuccessMode;
use crate::jarvis::{ExplorerKind, Jarvis, JarvisConfig, PerceptionKind, PlannerKind};
use crate::Observation;
use hearth_env::catalog::ObjectType;
use hearth_env::dialog::{Speaker, Utterance};
use hearth_env::render::Frame;
use hearth_env::subgoal::{extract, ActionRecord, Subgoal};
use hearth_env::{Action, ActionKind};

/// The ablations of the paper's Table 4 that run JARVIS itself (the language
/// planner with an ideal executor is [`super::IdealExecutor`]).
pub const ABLATIONS: [&str; 4] = [
    "gt_subgoals",
    "gt_subgoals_oracle_success",
    "no_exploration",
    "no_commonsense",
];

/// JARVIS under evaluation.
pub struct JarvisAgent {
    cfg: JarvisConfig,
    ground_truth: bool,
    name: String,
    jarvis: Jarvis,
    dialog: Vec<Utterance>,
    records: Vec<ActionRecord>,
    last_click: Option<(ActionKind, Option<ObjectType>)>,
}

impl JarvisAgent {
    /// JARVIS with an ablation (`None` for the full agent), or `None` if the name
    /// is not one of [`ABLATIONS`].
    pub fn new(ablation: Option<&str>, seed: u64) -> Option<JarvisAgent> {
        let mut cfg = JarvisConfig {
            seed,
            ..JarvisConfig::default()
        };
        let mut ground_truth = false;
        match ablation {
            None => {}
            Some("gt_subgoals") => ground_truth = true,
            Some("gt_subgoals_oracle_success") => {
                ground_truth = true;
                cfg.success = SuccessMode::SimFlag;
            }
            Some("no_exploration") => cfg.explorer = ExplorerKind::Random,
            Some("no_commonsense") => cfg.commonsense = false,
            Some(_) => return None,
        }
        let name = match ablation {
            None => "jarvis".to_string(),
            Some(a) => format!("jarvis ({a})"),
        };
        let mut agent = JarvisAgent::with_config(cfg, name);
        agent.ground_truth = ground_truth;
        Some(agent)
    }

    /// JARVIS with a given configuration (its planner is the configured one).
    pub fn with_config(cfg: JarvisConfig, name: String) -> JarvisAgent {
        JarvisAgent {
            jarvis: Jarvis::new(cfg.clone()),
            cfg,
            ground_truth: false,
            name,
            dialog: Vec::new(),
            records: Vec::new(),
            last_click: None,
        }
    }

    /// The same agent with another language planner (the ground-truth ablations
    /// still read the reference's subgoals).
    pub fn with_planner(mut self, planner: PlannerKind) -> JarvisAgent {
        self.cfg.planner = planner;
        self.jarvis = Jarvis::new(self.cfg.clone());
        self
    }

    /// The same agent with another perception.
    pub fn with_perception(mut self, perception: PerceptionKind) -> JarvisAgent {
        self.cfg.perception = perception;
        self.jarvis = Jarvis::new(self.cfg.clone());
        self
    }

    /// The same agent with another explorer (`None` keeps the configured one).
    pub fn with_explorer(mut self, explorer: Option<ExplorerKind>) -> JarvisAgent {
        if let Some(e) = explorer {
            self.cfg.explorer = e;
            self.jarvis = Jarvis::new(self.cfg.clone());
        }
        self
    }

    /// The configuration.
    pub fn config(&self) -> &JarvisConfig {
        &self.cfg
    }

    /// The running JARVIS (its plan and progress).
    pub fn jarvis(&self) -> &Jarvis {
        &self.jarvis
    }

    /// Starts an episode from the dialog so far, the history as the follower saw
    /// it and (read only by the ground-truth ablations) the reference's future subgoals.
    pub fn begin(&mut self, dialog: &[Utterance], history: &[ActionRecord], future: &[Subgoal]) {
        let mut cfg = self.cfg.clone();
        if self.ground_truth {
            cfg.planner = PlannerKind::GroundTruth(future.to_vec());
        }
        self.jarvis = Jarvis::new(cfg);
        self.dialog = dialog.to_vec();
        self.records = history.to_vec();
        self.last_click = None;
        self.jarvis.reset(&self.dialog, &self.records);
    }

    /// Records the previous action with whether it went through (TEACh followers
    /// learn it); `None` at the first step.
    fn record_last(&mut self, last_success: Option<bool>) {
        if let (Some(ok), Some((kind, target))) = (last_success, self.last_click.take()) {
            self.records.push(ActionRecord {
                kind,
                success: ok,
                target,
            });
        }
    }

    /// The next action on a frame with its ground-truth semantic image, given
    /// whether the previous action went through (`None` at the first step).
    pub fn act_on(
        &mut self,
        frame: &Frame,
        semantic: Option<&[u16]>,
        last_success: Option<bool>,
    ) -> Action {
        self.record_last(last_success);
        let obs = Observation {
            rgb: &frame.rgb,
            depth: &frame.depth,
            semantic: semantic.unwrap_or(&[]),
            instance: &frame.instance,
            width: frame.width,
            height: frame.height,
            last_success: match self.cfg.success {
                SuccessMode::SimFlag => last_success,
                _ => None,
            },
        };
        let (kind, x, y) = self.jarvis.act(&obs);
        // The class under the click, from the frame it was chosen on.
        let px = ((y * frame.height as f32) as usize).min(frame.height.saturating_sub(1))
            * frame.width
            + ((x * frame.width as f32) as usize).min(frame.width.saturating_sub(1));
        let target = kind
            .is_interaction()
            .then(|| semantic.and_then(|s| s.get(px)))
            .flatten()
            .and_then(|&c| c.checked_sub(1))
            .and_then(ObjectType::from_id);
        self.last_click = Some((kind, target));
        Action::at(kind, x, y)
    }
}

impl EvalAgent for JarvisAgent {
    fn name(&self) -> String {
        self.name.clone()
    }
    fn wants_frames(&self) -> bool {
        true
    }
    fn wants_semantic(&self) -> bool {
        true
    }
    fn start(&mut self, start: &EpisodeStart<'_>) {
        self.begin(start.dialog, start.history_records, start.future_subgoals);
    }
    fn act(&mut self, view: &View<'_>) -> Action {
        let Some(frame) = view.frame else {
            self.record_last(view.last.map(|r| r.success));
            return Action::motion(ActionKind::Stop);
        };
        self.act_on(frame, view.semantic, view.last.map(|r| r.success))
    }
    fn hear(&mut self, message: &Message) {
        if let Some(h) = &message.hint {
            // Where the step's object is, when it is in plain sight (an object
            // hidden in a container is not at its container's map cells).
            if h.object_type == h.requested {
                self.jarvis.hint(h.requested, h.ahead, h.left);
            }
        }
        self.dialog.push(Utterance {
            speaker: Speaker::Commander,
            text: message.text.clone(),
            at: self.records.len() as u32,
        });
        // Replan only when the current plan is used up (or empty): a commander
        // repeating the next step must not make JARVIS start over.
        if self.jarvis.progress() >= self.jarvis.plan().len() {
            let done = extract(&self.records);
            self.jarvis.replan(&self.dialog, &done);
        }
    }
}
