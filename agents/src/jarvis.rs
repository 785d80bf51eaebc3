//! The JARVIS loop (Algorithm 1): plan subgoals from the dialog once per episode
//! (language planner, then task-level common sense), then each step perceive, update
//! the map and let the action-level executor pick the action for the current subgoal,
//! advancing when it reports the subgoal done or given up. Stop when the plan is done.
//!
//! Ablations are [`JarvisConfig`] switches: the planner (lexicon, learned or
//! ground-truth subgoals), success detection (pixel change or the simulator's flag), the explorer
//! (frontier or random), task-level common sense on or off.

use crate::commonsense;
use crate::executor::{
    Decision, Executor, ExecutorConfig, SuccessMode, LEARNED_DEPTH_REACH, REACH,
};
use crate::explore::goal_transformer::{GoalModel, GoalTransformer};
use crate::explore::{Explorer, Frontier, RandomGoal};
use crate::perception::learned::{Learn, Learned, PerceptionModel};
use crate::perception::track::Tracker;
use crate::perception::{Oracle, Perception};
use crate::planner::learned::LearnedPlanner;
use crate::planner::{Lexicon, Planner};
use crate::{Observation, Policy};
use hearth_env::catalog::ObjectType;
use hearth_env::dialog::Utterance;
use hearth_env::subgoal::{extract, ActionRecord, Subgoal, Verb};
use hearth_env::{Action, ActionKind};
use std::sync::Arc;

/// Which planner JARVIS uses.
#[derive(Clone, Debug)]
pub enum PlannerKind {
    /// The lexicon-and-recipe planner.
    Lexicon,
    /// These subgoals (the ground-truth ablation).
    GroundTruth(Vec<Subgoal>),
    /// A trained sequence-to-sequence planner (shared by the evaluator's workers).
    Learned(Arc<LearnedPlanner>),
}

impl PartialEq for PlannerKind {
    fn eq(&self, other: &Self) -> bool {
        match (self, other) {
            (PlannerKind::Lexicon, PlannerKind::Lexicon) => true,
            (PlannerKind::GroundTruth(a), PlannerKind::GroundTruth(b)) => a == b,
            (PlannerKind::Learned(a), PlannerKind::Learned(b)) => Arc::ptr_eq(a, b),
            _ => false,
        }
    }
}

impl PlannerKind {
    /// Future subgoals from the dialog and the subgoals already done.
    pub fn plan(&self, dialog: &[Utterance], done: &[Subgoal]) -> Vec<Subgoal> {
        match self {
            PlannerKind::Lexicon => Lexicon.plan(dialog, done),
            PlannerKind::GroundTruth(g) => g.clone(),
            PlannerKind::Learned(p) => p.plan(dialog, done),
        }
    }
}

/// Which perception JARVIS uses.
#[derive(Clone, Debug, Default)]
pub enum PerceptionKind {
    /// Ground-truth depth and segmentation.
    #[default]
    Oracle,
    /// A trained network for both or either (shared by the evaluator's workers).
    Learned(Arc<PerceptionModel>, Learn),
}

impl PartialEq for PerceptionKind {
    fn eq(&self, other: &Self) -> bool {
        match (self, other) {
            (PerceptionKind::Oracle, PerceptionKind::Oracle) => true,
            (PerceptionKind::Learned(a, x), PerceptionKind::Learned(b, y)) => {
                Arc::ptr_eq(a, b) && x == y
            }
            _ => false,
        }
    }
}

impl PerceptionKind {
    /// A fresh perception of this kind.
    pub fn make(&self) -> Box<dyn Perception> {
        match self {
            PerceptionKind::Oracle => Box::new(Oracle),
            PerceptionKind::Learned(m, l) => Box::new(Learned::new(m.clone(), *l)),
        }
    }
}

/// Which explorer JARVIS uses.
#[derive(Clone, Debug)]
pub enum ExplorerKind {
    /// Frontier-based (default).
    Frontier,
    /// Random goals (the "no Goal Transformer" ablation).
    Random,
    /// The learned Goal Transformer (shared by the evaluator's workers).
    GoalTransformer(Arc<GoalModel>),
}

impl PartialEq for ExplorerKind {
    fn eq(&self, other: &Self) -> bool {
        match (self, other) {
            (ExplorerKind::Frontier, ExplorerKind::Frontier) => true,
            (ExplorerKind::Random, ExplorerKind::Random) => true,
            (ExplorerKind::GoalTransformer(a), ExplorerKind::GoalTransformer(b)) => {
                Arc::ptr_eq(a, b)
            }
            _ => false,
        }
    }
}

/// JARVIS settings.
#[derive(Clone, Debug)]
pub struct JarvisConfig {
    /// The planner.
    pub planner: PlannerKind,
    /// Success detection.
    pub success: SuccessMode,
    /// The explorer.
    pub explorer: ExplorerKind,
    /// Task-level common sense (Algorithm 2) on the plan.
    pub commonsense: bool,
    /// Perception.
    pub perception: PerceptionKind,
    /// Seed of the random choices.
    pub seed: u64,
}

impl Default for JarvisConfig {
    fn default() -> Self {
        JarvisConfig {
            planner: PlannerKind::Lexicon,
            success: SuccessMode::Pixel,
            explorer: ExplorerKind::Frontier,
            commonsense: true,
            perception: PerceptionKind::Oracle,
            seed: 0,
        }
    }
}

/// Washing or filling happens in the sink: a (ToggleOn, Faucet) planned while the
/// hand holds something first puts it into the sink (a rule beyond Algorithm 2, for
/// plans cut mid-task such as EDH segments that start at "rinse it").
pub fn wash_in_sink(plan: &[Subgoal], held: Option<ObjectType>) -> Vec<Subgoal> {
    let mut out = Vec::with_capacity(plan.len() + 1);
    let mut held = held;
    for &g in plan {
        match g.verb {
            Verb::Pickup => held = Some(g.class),
            Verb::Place => held = None,
            Verb::ToggleOn if g.class == ObjectType::Faucet && held.is_some() => {
                out.push(Subgoal {
                    verb: Verb::Place,
                    class: ObjectType::Sink,
                });
                held = None;
            }
            _ => {}
        }
        out.push(g);
    }
    out
}

/// The JARVIS agent.
pub struct Jarvis {
    cfg: JarvisConfig,
    perception: Box<dyn Perception>,
    tracker: Tracker,
    plan: Vec<Subgoal>,
    at: usize,
    exec: Executor,
    given_up: Vec<Subgoal>,
    started: bool,
    refilled: bool,
    /// Water vessels given up for another one (see [`Jarvis::swap_vessel`]).
    swapped: Vec<ObjectType>,
    /// A correction heard before the last action's outcome was known.
    correction: Option<(ObjectType, bool)>,
    /// Whether a commander tells each step as it goes (TATC): the dishes are
    /// then washed only when it says so, as for the rest of a task under way.
    told: bool,
}

impl Jarvis {
    /// A JARVIS agent with its configured perception; call [`Jarvis::reset`] before acting.
    pub fn new(cfg: JarvisConfig) -> Jarvis {
        let exec = Jarvis::executor(&cfg, 30, None);
        Jarvis {
            perception: cfg.perception.make(),
            cfg,
            tracker: Tracker::new(),
            plan: vec![],
            at: 0,
            exec,
            given_up: vec![],
            started: false,
            refilled: false,
            swapped: vec![],
            correction: None,
            told: false,
        }
    }

    /// Sets whether a commander tells each step as it goes (TATC); call before
    /// [`Jarvis::reset`].
    pub fn set_told(&mut self, told: bool) {
        self.told = told;
    }

    /// The planner's subgoals for the dialog, less those `done`.
    fn plan_of(&self, dialog: &[Utterance], done: &[Subgoal]) -> Vec<Subgoal> {
        match &self.cfg.planner {
            PlannerKind::Lexicon => {
                Lexicon.plan_washing(dialog, done, done.is_empty() && !self.told)
            }
            p => p.plan(dialog, done),
        }
    }

    /// Replaces the perception model.
    pub fn with_perception(mut self, p: Box<dyn Perception>) -> Jarvis {
        self.perception = p;
        self
    }

    fn executor(cfg: &JarvisConfig, pitch: i16, held: Option<ObjectType>) -> Executor {
        let explorer: Box<dyn Explorer> = match &cfg.explorer {
            ExplorerKind::Frontier => Box::new(Frontier::default()),
            ExplorerKind::Random => Box::new(RandomGoal::new(cfg.seed ^ 0x5eed)),
            ExplorerKind::GoalTransformer(m) => Box::new(GoalTransformer::new(m.clone())),
        };
        let learned_depth = matches!(
            cfg.perception,
            PerceptionKind::Learned(_, Learn::Both | Learn::Depth)
        );
        let ecfg = ExecutorConfig {
            success: cfg.success,
            seed: cfg.seed,
            reach: if learned_depth {
                LEARNED_DEPTH_REACH
            } else {
                REACH
            },
            ..ExecutorConfig::default()
        };
        Executor::new(ecfg, explorer, pitch, held)
    }

    /// Starts an episode: the dialog so far and the follower's past actions (empty
    /// for TfD). Pitch and hand are integrated from the history (sessions start
    /// pitched 30 degrees down with an empty hand).
    pub fn reset(&mut self, dialog: &[Utterance], history: &[ActionRecord]) {
        let mut pitch = 30i16;
        let mut held = None;
        for a in history.iter().filter(|a| a.success) {
            match a.kind {
                ActionKind::LookUp => pitch -= 30,
                ActionKind::LookDown => pitch += 30,
                ActionKind::Pickup => held = a.target,
                ActionKind::Place => held = None,
                _ => {}
            }
        }
        self.tracker = Tracker::new();
        let hist = extract(history);
        let raw = self.plan_of(dialog, &hist);
        self.plan = if self.cfg.commonsense {
            wash_in_sink(&commonsense::repair(&raw, held), held)
        } else {
            raw
        };
        self.at = 0;
        self.exec = Jarvis::executor(&self.cfg, pitch, held);
        self.given_up.clear();
        self.started = false;
        self.refilled = false;
        self.swapped.clear();
        self.correction = None;
    }

    /// Plans again from a longer dialog (TATC: the commander said something new),
    /// keeping the map, pose and hand; `done` are the subgoals already achieved
    /// (dropped from the new plan by the planner).
    pub fn replan(&mut self, dialog: &[Utterance], done: &[Subgoal]) {
        let held = self.exec.held();
        let raw = self.plan_of(dialog, done);
        self.plan = if self.cfg.commonsense {
            commonsense::repair(&raw, held)
        } else {
            raw
        };
        self.at = 0;
        self.given_up.clear();
        self.refilled = false;
        self.swapped.clear();
        if self.started {
            self.exec.begin();
        }
    }

    /// Records a told location: an object of class `t` about `ahead` metres in
    /// front and `left` metres to the left of the current pose (TATC commander
    /// hints). Navigation then heads there as if it had been seen.
    pub fn hint(&mut self, t: ObjectType, ahead: f32, left: f32) {
        let pose = self.exec.pose();
        let (fx, fz) = crate::semantic_map::heading_dir(pose.heading);
        let (fx, fz) = (fx as f32, fz as f32);
        let (dx, dz) = (ahead * fx - left * fz, ahead * fz + left * fx);
        let map = self.exec.map_mut();
        let (px, pz) = map.pose_cell(&pose);
        let cell = crate::semantic_map::CELL;
        let (x, z) = (
            px + (dx / cell).round() as i32,
            pz + (dz / cell).round() as i32,
        );
        map.hint_class(t.task_class(), x, z, 3);
    }

    /// The map cell `ahead` metres in front and `left` metres to the left of the
    /// current pose.
    fn cell_at(&self, ahead: f32, left: f32) -> (i32, i32) {
        let pose = self.exec.pose();
        let (fx, fz) = crate::semantic_map::heading_dir(pose.heading);
        let (fx, fz) = (fx as f32, fz as f32);
        let (dx, dz) = (ahead * fx - left * fz, ahead * fz + left * fx);
        let (px, pz) = self.exec.map().pose_cell(&pose);
        let cell = crate::semantic_map::CELL;
        (
            px + (dx / cell).round() as i32,
            pz + (dz / cell).round() as i32,
        )
    }

    /// Told where the object of class `t` is (TATC): `ahead`/`left` metres from
    /// here. It is marked in the map and its instance nearest that point is the one
    /// chosen for the next subgoal on that class.
    pub fn tell_location(&mut self, t: ObjectType, ahead: f32, left: f32) {
        let (x, z) = self.cell_at(ahead, left);
        self.exec.map_mut().hint_class(t.task_class(), x, z, 2);
        self.exec.tell_cell(t, (x, z));
    }

    /// Told that the object of class `t` is inside a container `ahead`/`left`
    /// metres from here: the container is marked in the map, and the object of
    /// class `t` chosen next is the one nearest that point.
    pub fn tell_location_inside(&mut self, t: ObjectType, c: ObjectType, ahead: f32, left: f32) {
        let (x, z) = self.cell_at(ahead, left);
        self.exec.map_mut().hint_class(c.task_class(), x, z, 2);
        self.exec.tell_cell(c, (x, z));
        self.exec.tell_cell(t, (x, z));
    }

    /// Told which instance (seen now) is the object of class `t`.
    pub fn tell_instance(&mut self, t: ObjectType, inst: u32) {
        self.exec.tell_instance(t, inst);
    }

    /// Told that the object of class `t` is near landmark `near`: it is marked in
    /// the map at the landmark's known cells (nothing when the landmark is unknown).
    pub fn tell_near(&mut self, t: ObjectType, near: ObjectType) {
        let cells = self.exec.map().class_cells(&[near.task_class()]);
        let s = self.exec.map().size() as i32;
        let map = self.exec.map_mut();
        for i in cells.iter().step_by(4) {
            let (x, z) = (*i as i32 % s, *i as i32 / s);
            map.hint_class(t.task_class(), x, z, 1);
        }
    }

    /// Told the object is inside closed container `c` (TATC): the next subgoal on
    /// class `t` opens it first.
    pub fn tell_inside(&mut self, t: ObjectType, c: ObjectType) {
        let open = Subgoal {
            verb: Verb::Open,
            class: c,
        };
        let t = t.task_class();
        let next = (self.at..self.plan.len())
            .find(|&k| self.plan[k].verb != Verb::Navigate && self.plan[k].class.task_class() == t);
        if let Some(k) = next {
            // Unless it is about to open it already.
            if k == self.at || self.plan[k - 1] != open {
                self.plan.insert(k, open);
                if k == self.at && self.started {
                    self.exec.begin();
                }
            }
        }
    }

    /// An instruction (TATC): the step's subgoals replace the plan from the current
    /// subgoal on; when the old plan had them, what followed them is kept. Returns
    /// whether the plan changed (an instruction for what it is doing already
    /// changes nothing).
    pub fn instruct(&mut self, steps: &[Subgoal]) -> bool {
        let held = self.exec.held();
        let mut steps = steps.to_vec();
        // Already holding the step's object: no pickup.
        if let (Some(first), Some(h)) = (steps.first(), held) {
            if first.verb == Verb::Pickup && first.class.task_class() == h.task_class() {
                steps.remove(0);
            }
        }
        let steps = if self.cfg.commonsense {
            wash_in_sink(&commonsense::repair(&steps, held), held)
        } else {
            steps
        };
        if steps.is_empty() {
            return false;
        }
        let at = self.at.min(self.plan.len());
        let rest: Vec<Subgoal> = self.plan[at..]
            .iter()
            .filter(|g| g.verb != Verb::Navigate)
            .copied()
            .collect();
        // Already doing it (about to start, or in the middle of it).
        if (0..steps.len()).any(|k| !rest.is_empty() && rest.starts_with(&steps[k..])) {
            return false;
        }
        let last = steps[steps.len() - 1];
        let tail = rest
            .iter()
            .position(|g| *g == last)
            .map(|k| rest[k + 1..].to_vec())
            .unwrap_or_default();
        let same_current = rest.first() == steps.first();
        self.plan.truncate(at);
        self.plan.extend(steps);
        self.plan.extend(tail);
        self.at = at;
        if !same_current && self.started {
            self.exec.begin();
        }
        true
    }

    /// A correction of the last pickup (TATC): the held object is never chosen
    /// again (with `not_a`, it is a false detection of that class); it is put
    /// down and an object of class `t` picked up instead.
    pub fn correct(&mut self, t: ObjectType, not_a: bool) {
        if self.exec.pending().is_some() {
            // The pickup being corrected has not been seen to succeed yet: the
            // correction waits for the next frame, when the hand is known.
            self.correction = Some((t, not_a));
            return;
        }
        self.exec.reject_held(not_a.then_some(t.task_class()));
        let at = self.at.min(self.plan.len());
        // The pickup being corrected (the current subgoal, just done) is replaced;
        // when it was meant for another kind of object, the placement that
        // followed it goes too.
        let mut end = at;
        let mut other_kind = false;
        if let Some(g) = self.plan.get(at).filter(|g| g.verb == Verb::Pickup) {
            end = at + 1;
            if g.class.task_class() != t.task_class() {
                other_kind = true;
                while self.plan.get(end).is_some_and(|n| n.verb == Verb::Navigate) {
                    end += 1;
                }
                if self.plan.get(end).is_some_and(|n| n.verb == Verb::Place) {
                    end += 1;
                }
            }
        }
        let mut fix = Vec::new();
        if self.exec.held().is_some() {
            fix.push(Subgoal {
                verb: Verb::Place,
                class: ObjectType::CounterTop,
            });
        }
        // Unless the plan picks one up next anyway.
        let next_is_same = self
            .plan
            .get(end)
            .is_some_and(|g| g.verb == Verb::Pickup && g.class == t);
        if !next_is_same {
            fix.push(Subgoal {
                verb: Verb::Pickup,
                class: t,
            });
        }
        if other_kind {
            // What to do with it is the commander's step, not the old plan's:
            // once it is in hand the follower asks.
            self.plan.truncate(at);
            self.plan.extend(fix);
        } else {
            self.plan.splice(at..end, fix);
        }
        if self.started {
            self.exec.begin();
        }
    }

    /// A step it did is told again: the next pickup looks for another object
    /// than the one it just processed.
    pub fn try_another(&mut self) {
        self.exec.forget_last_place();
    }

    /// Steps spent exploring for the current subgoal's object, with its class.
    pub fn lost(&self) -> Option<(ObjectType, u32)> {
        let g = self.plan.get(self.at)?;
        Some((g.class, self.exec.exploring_steps()))
    }

    /// The current plan.
    pub fn plan(&self) -> &[Subgoal] {
        &self.plan
    }
    /// Index of the current subgoal.
    pub fn progress(&self) -> usize {
        self.at
    }
    /// Subgoals given up so far.
    pub fn given_up(&self) -> &[Subgoal] {
        &self.given_up
    }
    /// The executor (map, pose, statistics).
    pub fn executor_state(&self) -> &Executor {
        &self.exec
    }

    fn skip_navigation(&mut self) {
        while self.at + 1 < self.plan.len()
            && self.plan[self.at].verb == Verb::Navigate
            && self.plan[self.at + 1].verb != Verb::Navigate
        {
            self.at += 1;
        }
    }

    /// When the pickup of the water vessel of a plant's watering (`g`) is given
    /// up, as a person who finds no cup would take any other container that
    /// holds water: the rest of the plan uses the next vessel type, one already
    /// in the map first, each type tried once. Whether it did.
    fn swap_vessel(&mut self, g: Subgoal) -> bool {
        use crate::planner::recipes::WATER_VESSELS as VESSELS;
        use ObjectType as O;
        if self.swap_boil(g) {
            return true;
        }
        let rest = &self.plan[self.at..];
        let waters = rest
            .iter()
            .any(|s| s.verb == Verb::Pour && s.class == O::HousePlant);
        if g.verb != Verb::Pickup || !VESSELS.contains(&g.class) || !waters {
            return false;
        }
        self.swapped.push(g.class);
        let left: Vec<ObjectType> = VESSELS
            .into_iter()
            .filter(|v| !self.swapped.contains(v))
            .collect();
        let map = self.exec.map();
        let Some(next) = left
            .iter()
            .find(|v| !map.class_cells(&[**v]).is_empty())
            .or(left.first())
            .copied()
        else {
            return false;
        };
        for s in &mut self.plan[self.at..] {
            if s.class == g.class {
                s.class = next;
            }
        }
        true
    }

    /// When the pot (bowl) of a boiling is given up, boils in a bowl in the
    /// microwave (a pot on the stove) instead, once: a home may have no pot to
    /// be found, or no bowl. Whether it did.
    fn swap_boil(&mut self, g: Subgoal) -> bool {
        use ObjectType as O;
        let micro = match g.class {
            O::Pot => true,
            O::Bowl => false,
            _ => return false,
        };
        if g.verb != Verb::Pickup || self.swapped.iter().any(|c| matches!(c, O::Pot | O::Bowl)) {
            return false;
        }
        // The boiling block from here: the food put into the vessel, and the
        // switch that ends it.
        let rest = &self.plan[self.at..];
        let placed = rest
            .iter()
            .position(|s| s.verb == Verb::Place && s.class == g.class);
        let food = placed
            .filter(|&i| i > 0)
            .map(|i| rest[i - 1])
            .filter(|s| s.verb == Verb::Pickup && s.class != g.class)
            .map(|s| s.class);
        let end_class = if micro { O::StoveBurner } else { O::Microwave };
        let end = rest.iter().position(|s| {
            s.class == end_class && matches!(s.verb, Verb::ToggleOn | Verb::ToggleOff)
        });
        let (Some(x), Some(mut end)) = (food, end) else {
            return false;
        };
        if !micro && rest.get(end + 1).is_some_and(|s| s.verb == Verb::ToggleOff) {
            end += 1;
        }
        self.swapped.push(g.class);
        let route = crate::planner::recipes::boil(x, micro);
        let at = self.at;
        self.plan.splice(at..at + end + 1, route);
        true
    }

    /// One step: the action and its image point.
    pub fn act(&mut self, obs: &Observation<'_>) -> (ActionKind, f32, f32) {
        let mut p = self.perception.perceive(obs);
        if self.perception.instances_persist() {
            self.exec.observe(obs, &p);
        } else {
            // Regions become objects once the pose of this frame is known.
            self.exec.settle(obs);
            let ids = self.tracker.relabel(
                &p.instance,
                &p.semantic,
                &p.depth,
                (obs.width, obs.height),
                &self.exec.pose(),
            );
            p.instance = std::borrow::Cow::Owned(ids);
            self.exec.project(obs, &p);
        }
        if !self.started {
            self.started = true;
            self.exec.begin();
        }
        if let Some((t, not_a)) = self.correction.take() {
            self.correct(t, not_a);
        }
        for _ in 0..self.plan.len() + 2 {
            self.skip_navigation();
            let Some(g) = self.plan.get(self.at).copied() else {
                return (ActionKind::Stop, 0.5, 0.5);
            };
            self.exec.set_upcoming(&self.plan[self.at..]);
            match self.exec.step(&g, obs, &p) {
                Decision::Act(k, [x, y]) => return (k, x, y),
                Decision::Done => {
                    self.exec.forget_told(g.class);
                    self.at += 1;
                    self.exec.begin();
                }
                Decision::GiveUp => {
                    self.given_up.push(g);
                    if self.swap_vessel(g) {
                        self.exec.begin();
                        continue;
                    }
                    self.at += 1;
                    // A pour that failed with something in hand: fill it at the sink once.
                    if g.verb == Verb::Pour && g.class != ObjectType::Sink && !self.refilled {
                        if let Some(h) = self.exec.held() {
                            self.refilled = true;
                            let fill = [
                                Subgoal {
                                    verb: Verb::Place,
                                    class: ObjectType::Sink,
                                },
                                Subgoal {
                                    verb: Verb::ToggleOn,
                                    class: ObjectType::Faucet,
                                },
                                Subgoal {
                                    verb: Verb::ToggleOff,
                                    class: ObjectType::Faucet,
                                },
                                Subgoal {
                                    verb: Verb::Pickup,
                                    class: h.task_class(),
                                },
                                g,
                            ];
                            let at = self.at;
                            self.plan.splice(at..at, fill);
                        }
                    }
                    // A pickup given up makes the place that follows it pointless.
                    if g.verb == Verb::Pickup {
                        while self
                            .plan
                            .get(self.at)
                            .is_some_and(|n| n.verb == Verb::Navigate)
                        {
                            self.at += 1;
                        }
                        if self
                            .plan
                            .get(self.at)
                            .is_some_and(|n| n.verb == Verb::Place)
                            && self.exec.held().is_none()
                        {
                            self.at += 1;
                        }
                    }
                    self.exec.begin();
                }
            }
        }
        (ActionKind::Stop, 0.5, 0.5)
    }
}

impl Policy for Jarvis {
    fn act(&mut self, obs: &Observation<'_>) -> Action {
        let (k, x, y) = Jarvis::act(self, obs);
        Action::at(k, x, y)
    }
    fn reset(&mut self) {
        self.plan.clear();
        self.at = 0;
        self.exec = Jarvis::executor(&self.cfg, 30, None);
        self.tracker = Tracker::new();
        self.started = false;
        self.swapped.clear();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sg(verb: Verb, class: ObjectType) -> Subgoal {
        Subgoal { verb, class }
    }

    #[test]
    fn a_watering_vessel_not_found_is_swapped_for_another() {
        use ObjectType as O;
        let water = vec![
            sg(Verb::Pickup, O::Cup),
            sg(Verb::Place, O::Sink),
            sg(Verb::ToggleOn, O::Faucet),
            sg(Verb::ToggleOff, O::Faucet),
            sg(Verb::Pickup, O::Cup),
            sg(Verb::Pour, O::HousePlant),
        ];
        let mut j = Jarvis::new(JarvisConfig {
            planner: PlannerKind::GroundTruth(water.clone()),
            ..JarvisConfig::default()
        });
        j.reset(&[], &[]);
        assert_eq!(j.plan(), water.as_slice());
        // Nothing in the map yet: the first vessel not tried, every use of the cup.
        assert!(j.swap_vessel(water[0]));
        let uses = |j: &Jarvis, t| j.plan().iter().filter(|s| s.class == t).count();
        assert_eq!((uses(&j, O::Cup), uses(&j, O::Mug)), (0, 2));
        assert!(j.swap_vessel(sg(Verb::Pickup, O::Mug)));
        assert_eq!(uses(&j, O::Bowl), 2);
        // Each type once, then nothing is left.
        for _ in 0..5 {
            let next = j.plan()[0];
            assert!(j.swap_vessel(next));
        }
        let last = j.plan()[0];
        assert!(!j.swap_vessel(last));
        // Only the vessel of a watering: not a coffee mug, not a place.
        let coffee = vec![sg(Verb::Pickup, O::Mug), sg(Verb::Place, O::CoffeeMachine)];
        let mut k = Jarvis::new(JarvisConfig {
            planner: PlannerKind::GroundTruth(coffee.clone()),
            ..JarvisConfig::default()
        });
        k.reset(&[], &[]);
        assert!(!k.swap_vessel(coffee[0]));
        assert!(!j.swap_vessel(sg(Verb::Place, O::Sink)));
    }

    #[test]
    fn a_pot_not_found_for_boiling_becomes_a_bowl_in_the_microwave() {
        use crate::planner::recipes::boil;
        use ObjectType as O;
        let mut plan = vec![sg(Verb::Open, O::Fridge)];
        plan.extend(boil(O::Potato, false));
        let mut j = Jarvis::new(JarvisConfig {
            planner: PlannerKind::GroundTruth(plan.clone()),
            ..JarvisConfig::default()
        });
        j.reset(&[], &[]);
        assert_eq!(j.plan(), plan.as_slice());
        j.at = 1;
        assert!(j.swap_vessel(sg(Verb::Pickup, O::Pot)));
        let mut want = vec![sg(Verb::Open, O::Fridge)];
        want.extend(boil(O::Potato, true));
        assert_eq!(j.plan(), want.as_slice());
        // Once: the bowl given up too ends the boiling.
        assert!(!j.swap_vessel(sg(Verb::Pickup, O::Bowl)));
        // A pot that is not a boiling's vessel is not swapped this way.
        let water = vec![
            sg(Verb::Pickup, O::Pot),
            sg(Verb::Place, O::Sink),
            sg(Verb::Pour, O::HousePlant),
        ];
        let mut k = Jarvis::new(JarvisConfig {
            planner: PlannerKind::GroundTruth(water.clone()),
            ..JarvisConfig::default()
        });
        k.reset(&[], &[]);
        assert!(!k.swap_boil(water[0]));
    }

    #[test]
    fn a_follower_told_each_step_washes_only_when_told() {
        use hearth_env::dialog::Speaker;
        let say = |text: &str| Utterance {
            speaker: Speaker::Commander,
            text: text.into(),
            at: 0,
        };
        let faucet = |j: &Jarvis| {
            j.plan()
                .iter()
                .filter(|s| s.verb == Verb::ToggleOn && s.class == ObjectType::Faucet)
                .count()
        };
        let coffee = [say("please make me a coffee")];
        let mut j = Jarvis::new(JarvisConfig::default());
        j.reset(&coffee, &[]);
        assert_eq!(faucet(&j), 1, "a whole task washes the mug");
        let mut told = Jarvis::new(JarvisConfig::default());
        told.set_told(true);
        told.reset(&coffee, &[]);
        assert_eq!(faucet(&told), 0);
        told.reset(
            &[say("please make me a coffee"), say("rinse the mug first")],
            &[],
        );
        assert_eq!(faucet(&told), 1);
    }

    #[test]
    fn washing_a_held_object_puts_it_into_the_sink_first() {
        let p = [sg(Verb::ToggleOn, ObjectType::Faucet)];
        assert_eq!(
            wash_in_sink(&p, Some(ObjectType::Mug)),
            vec![sg(Verb::Place, ObjectType::Sink), p[0]]
        );
        assert_eq!(wash_in_sink(&p, None), p.to_vec());
        let q = [
            sg(Verb::Pickup, ObjectType::Pot),
            sg(Verb::Place, ObjectType::Sink),
            p[0],
        ];
        assert_eq!(wash_in_sink(&q, None), q.to_vec());
    }

    #[test]
    fn jarvis_stops_when_the_plan_is_empty_and_integrates_history() {
        let mut j = Jarvis::new(JarvisConfig {
            planner: PlannerKind::GroundTruth(vec![]),
            ..JarvisConfig::default()
        });
        let hist = [
            ActionRecord {
                kind: ActionKind::LookDown,
                success: true,
                target: None,
            },
            ActionRecord {
                kind: ActionKind::Pickup,
                success: true,
                target: Some(ObjectType::Mug),
            },
        ];
        j.reset(&[], &hist);
        assert_eq!(j.executor_state().pose().pitch, 60);
        assert_eq!(j.executor_state().held(), Some(ObjectType::Mug));
        let obs = Observation::rgb_only(&[], 0, 0);
        assert_eq!(j.act(&obs).0, ActionKind::Stop);
    }
}
