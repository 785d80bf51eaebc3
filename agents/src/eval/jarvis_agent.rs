//! JARVIS as an [`EvalAgent`]: oracle perception (the environment's depth and
//! ground-truth semantic image) or a learned one, the ablation switches of the paper's Table 4,
//! and a TATC follower that listens and asks:
//!
//! - the first commander message (the task) is planned with the language
//!   planner; every later one is read with [`crate::listen`] as it arrives: a
//!   step replaces the plan from the current subgoal on (keeping what followed it
//!   in the old plan), a correction rejects the held object and picks another, a
//!   location marks the object in the map (an offset, a landmark, or a container
//!   to open first), and the pixels a full-information commander points at name
//!   the instance;
//! - when its plan is used up it asks "what should I do next?" instead of
//!   stopping (it stops when the commander says the task is done, or after
//!   [`MAX_NEXT`] questions in a row that brought nothing new, or
//!   [`MAX_NEXT_TOTAL`] in the episode); when it has
//!   explored for [`ASK_WHERE_AFTER`] steps without finding a subgoal's object it
//!   asks where it is (once per subgoal).

use super::{Benchmark, EpisodeStart, EvalAgent, Message, View};
use crate::executor::SuccessMode;
use crate::jarvis::{ExplorerKind, Jarvis, JarvisConfig, PerceptionKind, PlannerKind};
use crate::listen::{self, Correction};
use crate::Observation;
use hearth_env::catalog::ObjectType;
use hearth_env::dialog::names;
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

/// "What next?" questions in a row without a new step before the follower stops.
pub const MAX_NEXT: u32 = 5;
/// "What next?" questions in one episode before the follower stops.
pub const MAX_NEXT_TOTAL: u32 = 20;
/// Exploring steps for one subgoal's object before the follower asks where it is.
pub const ASK_WHERE_AFTER: u32 = 12;

/// The TATC side of the follower: what it was told and what it asked.
#[derive(Clone, Debug, Default)]
struct Listening {
    on: bool,
    done: bool,
    planned: bool,
    last_step: Option<String>,
    nexts: u32,
    nexts_total: u32,
    /// How often the current step was told again after the follower had done it.
    retries: u32,
    asked_where: Option<usize>,
    /// The class of the last "where is" question, until the next message answers it.
    where_pending: Option<ObjectType>,
    said: Option<String>,
    pixels: Option<(ObjectType, Vec<[f32; 2]>)>,
    mentioned: Vec<ObjectType>,
    plan_changes: u32,
}

/// JARVIS under evaluation.
pub struct JarvisAgent {
    cfg: JarvisConfig,
    ground_truth: bool,
    name: String,
    jarvis: Jarvis,
    dialog: Vec<Utterance>,
    records: Vec<ActionRecord>,
    last_click: Option<(ActionKind, Option<ObjectType>)>,
    listening: Listening,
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
            listening: Listening::default(),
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
        self.listening = Listening::default();
        self.jarvis.reset(&self.dialog, &self.records);
    }

    /// Listens as a TATC follower from now on (asks instead of stopping, reads
    /// every message as it arrives).
    pub fn listen(&mut self) {
        self.listening.on = true;
        // A commander tells each step: plan again as a follower who is told.
        self.jarvis.set_told(true);
        self.jarvis.reset(&self.dialog, &self.records);
    }

    /// What the follower said with its last Text action, if anything (taken once).
    pub fn take_utterance(&mut self) -> Option<String> {
        self.listening.said.take()
    }

    /// How often a commander message changed the plan.
    pub fn plan_change_count(&self) -> u32 {
        self.listening.plan_changes
    }

    /// Hears a commander message: the dialog grows and the plan follows it (see
    /// the module docs).
    pub fn hear_message(&mut self, message: &Message) {
        self.dialog.push(Utterance {
            speaker: Speaker::Commander,
            text: message.text.clone(),
            at: self.records.len() as u32,
        });
        let l = &mut self.listening;
        let mut heard = listen::hear(&message.text, &l.mentioned);
        // An answer to "where is the X?" that says only "it's inside the fridge":
        // "it" is the X.
        if let Some(asked) = l.where_pending.take() {
            for loc in &mut heard.locations {
                loc.object = loc.object.or(Some(asked));
            }
        }
        for (_, t) in listen::objects(&message.text) {
            if !l.mentioned.contains(&t) {
                l.mentioned.push(t);
            }
        }
        if heard.done {
            l.done = true;
            return;
        }
        if !l.planned {
            // The task statement: plan the whole task.
            l.planned = true;
            let done = extract(&self.records);
            self.jarvis.replan(&self.dialog, &done);
            if !self.jarvis.plan().is_empty() {
                self.listening.plan_changes += 1;
                return;
            }
        }
        let l = &mut self.listening;
        if let Some(c) = heard.correction {
            let (t, not_a) = match c {
                Correction::Other(t) => (t, false),
                Correction::NotA(t) => (t, true),
            };
            self.jarvis.correct(t, not_a);
            l.plan_changes += 1;
            l.nexts = 0;
        } else if !heard.steps.is_empty() {
            let used_up = self.jarvis.progress() >= self.jarvis.plan().len();
            let new = l.last_step.as_deref() != Some(heard.step_text.as_str());
            if new || used_up {
                if new {
                    l.nexts = 0;
                    l.retries = 0;
                } else {
                    l.retries += 1;
                }
                l.last_step = Some(heard.step_text.clone());
                // The same step again after it was done: the way it was done did
                // not work, so it is done another way.
                let steps = if new {
                    heard.steps.clone()
                } else {
                    listen::retry(&heard.steps, l.retries)
                };
                // Another object than the one just processed, except for coffee:
                // the mug in the machine is the one to empty and fill.
                let coffee = steps.iter().any(|g| g.class == ObjectType::CoffeeMachine);
                if !new && !coffee {
                    self.jarvis.try_another();
                }
                if self.jarvis.instruct(&steps) {
                    self.listening.plan_changes += 1;
                }
            }
        }
        for loc in &heard.locations {
            let Some(t) = loc.object else { continue };
            if let Some(c) = loc.inside {
                if let Some((ahead, left)) = loc.offset {
                    self.jarvis.tell_location_inside(t, c, ahead, left);
                }
                self.jarvis.tell_inside(t, c);
            } else if let Some((ahead, left)) = loc.offset {
                self.jarvis.tell_location(t, ahead, left);
            } else if let Some(n) = loc.near {
                self.jarvis.tell_near(t, n);
            }
        }
        if let Some(h) = &message.hint {
            if !h.hotspots.is_empty() {
                self.listening.pixels = Some((h.object_type, h.hotspots.clone()));
            }
        }
    }

    /// TATC: what to say instead of acting now, if anything.
    fn question(&mut self, stopping: bool) -> Option<String> {
        let l = &mut self.listening;
        if !l.on || l.done {
            return None;
        }
        if stopping {
            if l.nexts >= MAX_NEXT || l.nexts_total >= MAX_NEXT_TOTAL {
                return None;
            }
            l.nexts += 1;
            l.nexts_total += 1;
            return Some("I'm done with that. What should I do next?".into());
        }
        let (class, lost) = self.jarvis.lost()?;
        let at = self.jarvis.progress();
        if lost >= ASK_WHERE_AFTER && l.asked_where != Some(at) {
            l.asked_where = Some(at);
            l.where_pending = Some(class);
            return Some(format!("Where is the {}?", names::plain(class)));
        }
        None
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
        if self.listening.on {
            if self.listening.done {
                return Action::motion(ActionKind::Stop);
            }
            if let Some(q) = self.question(false) {
                return self.say(q);
            }
            if let Some((class, pixels)) = self.listening.pixels.take() {
                // The instance under the pixels the commander pointed at.
                let mut votes: std::collections::BTreeMap<u32, u32> = Default::default();
                for [x, y] in pixels {
                    let u = ((x * frame.width as f32) as usize).min(frame.width.saturating_sub(1));
                    let v =
                        ((y * frame.height as f32) as usize).min(frame.height.saturating_sub(1));
                    if let Some(&i) = frame.instance.get(v * frame.width + u) {
                        if i != 0 {
                            *votes.entry(i).or_default() += 1;
                        }
                    }
                }
                if let Some((&inst, _)) = votes.iter().max_by_key(|(_, n)| **n) {
                    self.jarvis.tell_instance(class, inst);
                }
            }
        }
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
        if kind == ActionKind::Stop {
            if let Some(q) = self.question(true) {
                return self.say(q);
            }
        }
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

    fn say(&mut self, text: String) -> Action {
        self.dialog.push(Utterance {
            speaker: Speaker::Follower,
            text: text.clone(),
            at: self.records.len() as u32,
        });
        self.listening.said = Some(text);
        self.last_click = Some((ActionKind::Text, None));
        Action::motion(ActionKind::Text)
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
        if start.benchmark == Benchmark::Tatc {
            self.listen();
        }
    }
    fn act(&mut self, view: &View<'_>) -> Action {
        let Some(frame) = view.frame else {
            self.record_last(view.last.map(|r| r.success));
            return Action::motion(ActionKind::Stop);
        };
        self.act_on(frame, view.semantic, view.last.map(|r| r.success))
    }
    fn hear(&mut self, message: &Message) {
        self.hear_message(message);
    }
    fn utterance(&mut self) -> Option<String> {
        self.take_utterance()
    }
    fn plan_changes(&self) -> u32 {
        self.plan_change_count()
    }
    fn inspect(&self) -> super::Inspect {
        let j = &self.jarvis;
        let exec = j.executor_state();
        super::Inspect {
            subgoal: j
                .plan()
                .get(j.progress())
                .map(|g| format!("{:?} {}", g.verb, g.class.name())),
            map: Some(exec.map().image(Some(&exec.pose()))),
        }
    }
}
