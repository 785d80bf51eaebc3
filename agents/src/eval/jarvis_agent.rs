//! JARVIS as an [`EvalAgent`]: oracle perception (the environment's depth and
//! ground-truth semantic image), the ablation switches of the paper's Table 4,
//! and TATC listening (each commander message is added to the dialog and the
//! plan is rebuilt, keeping the map; subgoals already achieved are dropped).

use super::{EpisodeStart, EvalAgent, Message, View};
use crate::executor::SuccessMode;
use crate::jarvis::{ExplorerKind, Jarvis, JarvisConfig, PlannerKind};
use crate::Observation;
use hearth_env::catalog::ObjectType;
use hearth_env::dialog::{Speaker, Utterance};
use hearth_env::subgoal::{extract, ActionRecord};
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
        Some(JarvisAgent {
            jarvis: Jarvis::new(cfg.clone()),
            cfg,
            ground_truth,
            name,
            dialog: Vec::new(),
            records: Vec::new(),
            last_click: None,
        })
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
        let mut cfg = self.cfg.clone();
        if self.ground_truth {
            cfg.planner = PlannerKind::GroundTruth(start.future_subgoals.to_vec());
        }
        self.jarvis = Jarvis::new(cfg);
        self.dialog = start.dialog.to_vec();
        self.records = start.history_records.to_vec();
        self.last_click = None;
        self.jarvis.reset(&self.dialog, &self.records);
    }
    fn act(&mut self, view: &View<'_>) -> Action {
        if let (Some(last), Some((kind, target))) = (view.last, self.last_click.take()) {
            // TEACh followers learn whether their action went through.
            self.records.push(ActionRecord {
                kind,
                success: last.success,
                target,
            });
        }
        let Some(frame) = view.frame else {
            return Action::motion(ActionKind::Stop);
        };
        let obs = Observation {
            rgb: &frame.rgb,
            depth: &frame.depth,
            semantic: view.semantic.unwrap_or(&[]),
            instance: &frame.instance,
            width: frame.width,
            height: frame.height,
            last_success: match self.cfg.success {
                SuccessMode::SimFlag => view.last.map(|r| r.success),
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
            .then(|| view.semantic.and_then(|s| s.get(px)))
            .flatten()
            .and_then(|&c| c.checked_sub(1))
            .and_then(ObjectType::from_id);
        self.last_click = Some((kind, target));
        Action::at(kind, x, y)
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
