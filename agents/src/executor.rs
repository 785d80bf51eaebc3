//! Action-level common sense (JARVIS Algorithm 3): turns the current subgoal and
//! the latest percept into one follower action.
//!
//! Each step: (1) [`Executor::observe`] decides whether the previous action
//! succeeded (pixel change or the simulator's flag), integrates the pose, the held
//! object and the map, and records collisions; (2) [`Executor::step`] acts: if the
//! target is visible and within reach it interacts, clicking on the target's own
//! pixels; if it is in the map it takes the next Fast Marching step towards the
//! nearest free lattice cell near it, and once there faces it, tries the camera
//! pitches and makes small moves around the destination, marking the detection
//! false after repeated failed look-arounds; if it is not in the map the
//! [`Explorer`] picks where to go, and after a while the closed containers where
//! homes keep such objects ([`crate::commonsense::kept_in`]: cutlery in drawers,
//! dishes in cabinets, food in the fridge) are opened one by one, each once; when
//! nothing is left to explore, any other container. A move that failed is never
//! repeated, at once or later from the same cell: another clear step down the
//! distance field, or a random non-colliding move, is taken instead.
//!
//! Invariant: the executor only reads the observation and its own map; it never
//! sees object positions.

use crate::explore::Explorer;
use crate::fmm::DistanceField;
use crate::perception::Percept;
use crate::semantic_map::{Pose, SemanticMap, STEP_CELLS};
use crate::success;
use crate::Observation;
use hearth_env::catalog::ObjectType as T;
use hearth_env::subgoal::{Subgoal, Verb};
use hearth_env::ActionKind;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::collections::BTreeSet;

mod nav;
mod target;
pub use target::{target_classes, Candidate, Want};

/// How the executor decides whether its previous action succeeded.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SuccessMode {
    /// From the pixel change between frames (TEACh agents get no success flag).
    /// Toggles rarely change the image, so a toggle of a visible, reachable target
    /// counts as done once tried; Open/Close count as done after two unchanged tries;
    /// a look up/down succeeds exactly when the tracked pitch stays in range; other
    /// motions succeed when the frame changed at all (a failed one leaves it identical).
    Pixel,
    /// The simulator's last-action flag (`Observation::last_success`).
    SimFlag,
}

/// Executor settings.
#[derive(Clone, Copy, Debug)]
pub struct ExecutorConfig {
    /// Success detection.
    pub success: SuccessMode,
    /// Map side in cells.
    pub map_size: usize,
    /// Pixel stride when projecting frames into the map.
    pub stride: usize,
    /// Steps after which a subgoal is given up.
    pub subgoal_budget: u32,
    /// Seed of the random moves.
    pub seed: u64,
    /// Planned interaction reach (metres): clicks farther than this by the
    /// percept's depth are approached first. Below the simulator's 1.5 m by a
    /// margin for depth errors.
    pub reach: f32,
}

impl Default for ExecutorConfig {
    fn default() -> Self {
        ExecutorConfig {
            success: SuccessMode::Pixel,
            map_size: crate::semantic_map::MAP_SIZE,
            stride: 3,
            subgoal_budget: 250,
            seed: 0,
            reach: REACH,
        }
    }
}

/// What the executor decided for the current subgoal.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Decision {
    /// Take this action at this image point.
    Act(ActionKind, [f32; 2]),
    /// The subgoal is done; go on with the next.
    Done,
    /// The subgoal could not be done; go on with the next.
    GiveUp,
}

/// Openable containers searched when a target is nowhere in sight.
const CONTAINERS: [T; 5] = [T::Fridge, T::Cabinet, T::Drawer, T::Microwave, T::Safe];
/// Receptacles whose contents are picked up again after processing.
const PROCESSING: [T; 9] = [
    T::Sink,
    T::SinkBasin,
    T::Microwave,
    T::Toaster,
    T::CoffeeMachine,
    T::StoveBurner,
    T::Pot,
    T::Pan,
    T::CounterTop,
];
/// Steps spent exploring for an object before the containers where it is
/// usually kept are opened.
const SEARCH_AFTER: u32 = 30;
/// Map cells (5 cm) around the point where a container was opened that count as
/// that container.
const SEARCHED_RADIUS: i32 = 8;
/// A placement: (placed instance, its class, receptacle class, receptacle instance, map cell).
type Placed = (u32, Option<T>, T, u32, (i32, i32));

/// Interaction reach used for planning with true depth (the simulator allows 1.5 m).
pub const REACH: f32 = 1.45;
/// Interaction reach used for planning with learned depth: its errors on small
/// objects (often a third of the distance) must not put a click beyond 1.5 m. On
/// the first 40 EDH valid_unseen instances with learned depth, 1.0 m gave 30 "too
/// far" failures where 1.45 m gave 143.
pub const LEARNED_DEPTH_REACH: f32 = 1.0;

#[derive(Clone, Debug, Default)]
struct SubState {
    steps: u32,
    radius: i32,
    tries: u32,
    failed: BTreeSet<u32>,
    looks: BTreeSet<i16>,
    small_moves: u32,
    false_marks: u32,
    explore_legs: u32,
    searching: Option<T>,
    focus: Option<(i32, i32)>,
    explore_goal: Option<usize>,
    looked_here: bool,
    explore_steps: u32,
    /// Motions the explorer chose directly (the Goal Transformer) for this subgoal.
    chosen_moves: u32,
    /// Steps decided by exploring (nothing of the class in the map).
    lost_steps: u32,
    visits: std::collections::BTreeMap<(i32, i32), u32>,
}

#[derive(Clone, Copy, Debug)]
struct Pending {
    kind: ActionKind,
    #[allow(dead_code)]
    point: [f32; 2],
    instance: u32,
    class: Option<T>,
    hit_cell: Option<(i32, i32)>,
}

/// The action-level executor (map, pose, hand and per-subgoal state).
pub struct Executor {
    cfg: ExecutorConfig,
    map: SemanticMap,
    pose: Pose,
    held: Option<T>,
    held_inst: u32,
    explorer: Box<dyn Explorer>,
    rng: ChaCha8Rng,
    prev_rgb: Vec<u8>,
    pending: Option<Pending>,
    last_failed: Option<ActionKind>,
    completed: bool,
    failed_out: bool,
    thin: bool,
    sub: SubState,
    field: Option<((u64, usize, i32, u8), DistanceField)>,
    done_instances: BTreeSet<u32>,
    opened: BTreeSet<u32>,
    /// Map cells of the containers opened (looked into) so far.
    searched: Vec<(i32, i32)>,
    /// Moves that failed: (map cell, lattice direction), never tried again.
    failed_moves: BTreeSet<(i32, i32, i32, i32)>,
    /// (placed instance, its class, receptacle class, receptacle instance, map cell).
    last_place: Option<Placed>,
    /// Where each class's last placed instance went: class -> (instance, map cell).
    placed_objects: std::collections::BTreeMap<T, (u32, (i32, i32))>,
    scan_left: u32,
    /// The plan from the current subgoal on (what a learned explorer reads).
    upcoming: Vec<Subgoal>,
    /// Instances the agent was told are wrong (never chosen again).
    rejected: BTreeSet<u32>,
    /// Where the held object was picked up (its map cell).
    held_cell: Option<(i32, i32)>,
    /// Told: this instance (seen at the told pixels) is the object of its class.
    told_instance: Option<(T, u32)>,
    /// Told: the object of each class is at this map cell.
    told_cells: std::collections::BTreeMap<T, (i32, i32)>,
    /// What the last decision was based on (for traces).
    pub debug: String,
    /// The last observed outcome (for traces).
    pub observed: String,
    /// Counters for diagnostics: (interactions tried, interactions succeeded, moves failed).
    pub stats: (u32, u32, u32),
}

impl Executor {
    /// A fresh executor: start pose at `pitch`, holding `held`.
    pub fn new(
        cfg: ExecutorConfig,
        explorer: Box<dyn Explorer>,
        pitch: i16,
        held: Option<T>,
    ) -> Executor {
        let mut map = SemanticMap::new(cfg.map_size);
        let pose = Pose::origin(pitch);
        map.mark_visited(&pose);
        Executor {
            cfg,
            map,
            pose,
            held,
            held_inst: 0,
            explorer,
            rng: ChaCha8Rng::seed_from_u64(cfg.seed),
            prev_rgb: Vec::new(),
            pending: None,
            last_failed: None,
            completed: false,
            failed_out: false,
            thin: false,
            sub: SubState::default(),
            field: None,
            done_instances: BTreeSet::new(),
            opened: BTreeSet::new(),
            searched: Vec::new(),
            failed_moves: BTreeSet::new(),
            last_place: None,
            placed_objects: std::collections::BTreeMap::new(),
            scan_left: 4,
            upcoming: Vec::new(),
            rejected: BTreeSet::new(),
            held_cell: None,
            told_instance: None,
            told_cells: Default::default(),
            debug: String::new(),
            observed: String::new(),
            stats: (0, 0, 0),
        }
    }

    /// The semantic map, to record what the agent was told (TATC hints).
    pub fn map_mut(&mut self) -> &mut SemanticMap {
        &mut self.map
    }
    /// The semantic map.
    pub fn map(&self) -> &SemanticMap {
        &self.map
    }
    /// The integrated pose.
    pub fn pose(&self) -> Pose {
        self.pose
    }
    /// The class believed held.
    pub fn held(&self) -> Option<T> {
        self.held
    }

    /// The held instance (0: none, or not known).
    pub fn held_instance(&self) -> u32 {
        self.held_inst
    }

    /// Told that the held object is wrong: never choose it again; with `not_a`,
    /// it is not of that class at all (its detections there become false).
    pub fn reject_held(&mut self, not_a: Option<T>) {
        if self.held_inst != 0 {
            self.rejected.insert(self.held_inst);
        }
        if let (Some(c), Some((x, z))) = (not_a, self.held_cell) {
            self.map.mark_false(&[c], x, z, 1);
        }
    }

    /// Told that instance `inst` is the object of class `class` wanted now.
    pub fn tell_instance(&mut self, class: T, inst: u32) {
        if inst != 0 && !self.rejected.contains(&inst) {
            self.told_instance = Some((class.task_class(), inst));
        }
    }

    /// Told that the object of class `class` wanted now is at map cell `cell`.
    pub fn tell_cell(&mut self, class: T, cell: (i32, i32)) {
        self.told_cells.insert(class.task_class(), cell);
    }

    /// The interaction taken whose outcome is not known yet (it is learnt from
    /// the next frame).
    pub fn pending(&self) -> Option<ActionKind> {
        self.pending.map(|p| p.kind).filter(|k| k.is_interaction())
    }

    /// Forgets where it last put something, so that the next pickup does not
    /// go back for the object it just processed (a step told again is about
    /// another object).
    pub fn forget_last_place(&mut self) {
        self.last_place = None;
    }

    /// Forgets what it was told about `class` (its subgoal is done).
    pub fn forget_told(&mut self, class: T) {
        let c = class.task_class();
        if self.told_instance.is_some_and(|(t, _)| t == c) {
            self.told_instance = None;
        }
        self.told_cells.remove(&c);
    }

    /// Steps spent exploring for the current subgoal's object (nothing of its
    /// class in the map), 0 while it knows where to go.
    pub fn exploring_steps(&self) -> u32 {
        self.sub.lost_steps
    }

    /// Starts a new subgoal (forgets the per-subgoal state).
    pub fn begin(&mut self) {
        self.sub = SubState::default();
        self.completed = false;
        self.failed_out = false;
        self.thin = false;
        self.field = None;
    }

    /// Processes the outcome of the previous action and projects the new frame.
    /// Returns whether the previous action succeeded (None before the first action).
    pub fn observe(&mut self, obs: &Observation<'_>, p: &Percept<'_>) -> Option<bool> {
        let outcome = self.settle(obs);
        self.project(obs, p);
        outcome
    }

    /// The plan from the current subgoal on, for an explorer that reads it.
    pub fn set_upcoming(&mut self, upcoming: &[Subgoal]) {
        self.upcoming.clear();
        self.upcoming.extend_from_slice(upcoming);
    }

    /// The first half of [`Executor::observe`]: the previous action's outcome (and
    /// with it the pose of this frame). Returns whether it succeeded.
    pub fn settle(&mut self, obs: &Observation<'_>) -> Option<bool> {
        let mut outcome = None;
        let prev = self.pending.map(|pd| pd.kind);
        self.explorer.observe(obs.rgb, obs.width, obs.height, prev);
        if let Some(pd) = self.pending.take() {
            let (w, h) = (obs.width, obs.height);
            let ok = match self.cfg.success {
                SuccessMode::SimFlag => obs.last_success.unwrap_or(true),
                SuccessMode::Pixel => match pd.kind {
                    ActionKind::ToggleOn | ActionKind::ToggleOff => true,
                    // Looking at a blank wall or ceiling changes few pixels; a pitch
                    // change inside the camera's range always succeeds.
                    ActionKind::LookUp | ActionKind::LookDown => {
                        (-30..=60).contains(&self.pose.after(pd.kind).pitch)
                    }
                    k if k.is_motion() => success::any_change(&self.prev_rgb, obs.rgb),
                    k => success::succeeded(k, &self.prev_rgb, obs.rgb, w, h),
                },
            };
            outcome = Some(ok);
            self.observed = format!("{:?} ok={ok}", pd.kind);
            self.apply_outcome(pd, ok);
        }
        self.prev_rgb.clear();
        self.prev_rgb.extend_from_slice(obs.rgb);
        outcome
    }

    /// The second half of [`Executor::observe`]: projects the frame into the map.
    pub fn project(&mut self, obs: &Observation<'_>, p: &Percept<'_>) {
        let held_inst = self.held_inst;
        let inst = &p.instance;
        let depth = &p.depth;
        let skip = |i: usize| {
            (held_inst != 0 && inst[i] == held_inst) || (self.held.is_some() && depth[i] < 0.6)
        };
        let mut map = std::mem::replace(&mut self.map, SemanticMap::new(0));
        map.project(
            &self.pose,
            &p.depth,
            &p.semantic,
            (obs.width, obs.height),
            self.cfg.stride,
            &skip,
        );
        map.mark_visited(&self.pose);
        self.map = map;
    }

    fn apply_outcome(&mut self, pd: Pending, ok: bool) {
        let k = pd.kind;
        if k.is_motion() {
            if ok {
                self.pose = self.pose.after(k);
                self.last_failed = None;
            } else {
                self.stats.2 += 1;
                self.last_failed = Some(k);
                if let Some(dir) = self.move_dir(k) {
                    self.map.mark_collision(&self.pose, dir);
                    let (x, z) = self.map.pose_cell(&self.pose);
                    self.failed_moves.insert((x, z, dir.0, dir.1));
                }
            }
            return;
        }
        if !k.is_interaction() {
            return;
        }
        self.stats.0 += 1;
        if !ok {
            self.last_failed = Some(k);
            self.sub.tries += 1;
            let give_up_instance = self.sub.tries >= 2;
            let assume_done = matches!(k, ActionKind::Open | ActionKind::Close)
                && self.sub.tries >= 2
                && self.sub.searching.is_none();
            if k == ActionKind::Pour && give_up_instance {
                // Pouring fails only for an empty hand or container: give the step up
                // (the loop refills and retries).
                self.failed_out = true;
            } else if matches!(k, ActionKind::Open)
                && self.sub.searching.is_some()
                && give_up_instance
            {
                self.opened.insert(pd.instance);
                self.searched.extend(pd.hit_cell);
                self.sub.searching = None;
                self.sub.tries = 0;
            } else if assume_done {
                self.completed = true;
            } else if give_up_instance && pd.instance != 0 {
                self.sub.failed.insert(pd.instance);
                self.sub.tries = 0;
            }
            return;
        }
        self.stats.1 += 1;
        self.last_failed = None;
        self.sub.tries = 0;
        match k {
            ActionKind::Pickup => {
                self.held = pd.class;
                self.held_inst = pd.instance;
                self.held_cell = pd.hit_cell;
                if let (Some((x, z)), Some(c)) = (pd.hit_cell, pd.class) {
                    self.map.clear_class(&[c], x, z, 4);
                }
            }
            ActionKind::Place => {
                if self.held_inst != 0 {
                    self.done_instances.insert(self.held_inst);
                }
                if let (Some(c), Some(cell)) = (pd.class, pd.hit_cell) {
                    self.last_place = Some((self.held_inst, self.held, c, pd.instance, cell));
                    if let (Some(h), true) = (self.held, self.held_inst != 0) {
                        self.placed_objects
                            .insert(h.task_class(), (self.held_inst, cell));
                    }
                }
                self.held = None;
                self.held_inst = 0;
                self.held_cell = None;
            }
            ActionKind::Open => {
                self.opened.insert(pd.instance);
                self.searched.extend(pd.hit_cell);
            }
            ActionKind::Close => {
                self.opened.remove(&pd.instance);
            }
            _ => {}
        }
        if self.sub.searching.is_some() {
            // A container was opened while searching: look for the target again,
            // into it first.
            self.sub.searching = None;
            self.sub.explore_legs = 0;
            self.sub.looked_here = false;
        } else {
            self.completed = true;
        }
    }

    fn move_dir(&self, k: ActionKind) -> Option<(i32, i32)> {
        matches!(
            k,
            ActionKind::Forward | ActionKind::Backward | ActionKind::PanLeft | ActionKind::PanRight
        )
        .then(|| hearth_env::geom::grid_delta(self.pose.heading, k))
    }

    fn act(&mut self, kind: ActionKind, point: [f32; 2], c: Option<&Candidate>) -> Decision {
        self.pending = Some(Pending {
            kind,
            point,
            instance: c.map_or(0, |c| c.instance),
            class: c.map(|c| c.class),
            hit_cell: c.map(|c| c.cell),
        });
        Decision::Act(kind, point)
    }

    fn motion(&mut self, kind: ActionKind) -> Decision {
        // Algorithm 3, step 4: never repeat a failed move.
        if self.last_failed == Some(kind) && kind.is_motion() {
            let k = self.random_move();
            return self.act(k, [0.5, 0.5], None);
        }
        self.act(kind, [0.5, 0.5], None)
    }

    fn random_move(&mut self) -> ActionKind {
        let (x, z) = self.map.pose_cell(&self.pose);
        let mut options = vec![];
        for k in [
            ActionKind::Forward,
            ActionKind::Backward,
            ActionKind::PanLeft,
            ActionKind::PanRight,
        ] {
            if Some(k) == self.last_failed {
                continue;
            }
            let Some((dx, dz)) = self.move_dir(k) else {
                continue;
            };
            if self.failed_moves.contains(&(x, z, dx, dz)) {
                continue;
            }
            let clear = (1..=STEP_CELLS).all(|s| self.map.traversable_at(x + dx * s, z + dz * s));
            if clear {
                options.push(k);
            }
        }
        if options.is_empty() {
            return if self.rng.random_bool(0.5) {
                ActionKind::TurnLeft
            } else {
                ActionKind::TurnRight
            };
        }
        options[self.rng.random_range(0..options.len())]
    }

    /// Decides the next action for subgoal `g`, given the percept of the current frame.
    pub fn step(&mut self, g: &Subgoal, obs: &Observation<'_>, p: &Percept<'_>) -> Decision {
        if self.completed {
            return Decision::Done;
        }
        if self.failed_out {
            return Decision::GiveUp;
        }
        if self.scan_left > 0 {
            self.scan_left -= 1;
            return self.motion(ActionKind::TurnLeft);
        }
        self.sub.steps += 1;
        if self.sub.steps > self.cfg.subgoal_budget {
            return Decision::GiveUp;
        }
        if self.sub.radius == 0 {
            self.sub.radius = 12;
        }
        let (verb, classes) = match self.sub.searching {
            Some(c) => (Verb::Open, vec![c]),
            None => (g.verb, target_classes(g.verb, g.class)),
        };
        let kind = match verb {
            Verb::Navigate => None,
            Verb::Pickup => Some(ActionKind::Pickup),
            Verb::Place => Some(ActionKind::Place),
            Verb::Open => Some(ActionKind::Open),
            Verb::Close => Some(ActionKind::Close),
            Verb::ToggleOn => Some(ActionKind::ToggleOn),
            Verb::ToggleOff => Some(ActionKind::ToggleOff),
            Verb::Slice => Some(ActionKind::Slice),
            Verb::Pour => Some(ActionKind::Pour),
        };
        // 1. Visible and within reach: interact.
        let (exclude, prefer, strict) = self.instance_rules(verb, &classes);
        let strict = strict.filter(|_| self.sub.steps < 80);
        let told = |c: T| classes.iter().any(|k| k.task_class() == c);
        let favour = self
            .told_instance
            .filter(|&(c, _)| told(c) && self.sub.searching.is_none())
            .map(|(_, i)| i);
        // Told where it is (for a while: the telling may be off).
        let near = classes
            .iter()
            .find_map(|c| self.told_cells.get(&c.task_class()).copied())
            .filter(|_| self.sub.searching.is_none() && self.sub.steps < 80);
        // Told where it is: head there first.
        if let (Some(cell), None, None) = (near, self.sub.focus, strict) {
            self.sub.focus = Some(cell);
        }
        let told_any = favour.is_some() || near.is_some();
        let want = target::Want {
            classes: &classes,
            exclude: &exclude,
            prefer,
            only: strict.is_some() && !told_any,
            reach: self.cfg.reach,
            favour,
            near,
        };
        let cand = target::pick(obs, p, &self.pose, &self.map, &want);
        if let (Some(cell), None) = (strict, self.sub.focus) {
            self.sub.focus = Some(cell);
        }
        if let (Some(kind), Some(c)) = (kind, cand.as_ref()) {
            if c.distance <= self.cfg.reach {
                let point = c.point;
                return self.act(kind, point, Some(c));
            }
        }
        if kind.is_none() && cand.as_ref().is_some_and(|c| c.distance <= self.cfg.reach) {
            return Decision::Done;
        }
        // 2. In the map: go there (to the instance in sight, if one is).
        if let Some(c) = cand.as_ref() {
            self.sub.focus = Some(c.cell);
        }
        self.debug = format!(
            "cand={:?} focus={:?} r={} agent={:?}",
            cand.as_ref()
                .map(|c| (c.instance, c.distance, c.cell, c.pixels)),
            self.sub.focus,
            self.sub.radius,
            self.map.pose_cell(&self.pose)
        );
        let here = (self.pose.gx, self.pose.gz);
        let n = self.sub.visits.entry(here).or_default();
        *n += 1;
        if *n > 4 {
            // Going in circles: forget the focus and this spot's detections, and
            // widen the collisions of moves that failed near here (what stopped
            // them is wider than the cells marked, and the path kept leading back).
            self.sub.visits.clear();
            let (x, z) = self.map.pose_cell(&self.pose);
            let near: Vec<(i32, i32, i32, i32)> = self
                .failed_moves
                .iter()
                .copied()
                .filter(|&(fx, fz, _, _)| (fx - x).pow(2) + (fz - z).pow(2) <= 100)
                .collect();
            for (fx, fz, dx, dz) in near {
                self.map.mark_collision_from(fx, fz, (dx, dz), 3);
            }
            self.field = None;
            if let Some((fx, fz)) = self.sub.focus.take() {
                self.sub.failed.extend(cand.as_ref().map(|c| c.instance));
                self.map.mark_false(&classes, fx, fz, 3);
            }
            let k = self.random_move();
            return self.motion(k);
        }
        let mut cells = self.map.class_cells(&classes);
        if self.sub.searching.is_some() {
            cells = self.unsearched(cells);
            if cells.is_empty() {
                // Every container of the class in the map was looked into.
                self.sub.searching = None;
                self.field = None;
                return self.motion(ActionKind::TurnLeft);
            }
        }
        if let Some((fx, fz)) = self.sub.focus {
            let s = self.map.size() as i32;
            let near: Vec<usize> = cells
                .iter()
                .copied()
                .filter(|&i| {
                    let (x, z) = (i as i32 % s, i as i32 / s);
                    (x - fx).pow(2) + (z - fz).pow(2) <= 16
                })
                .collect();
            cells = if near.is_empty() {
                self.map.idx(fx, fz).into_iter().collect()
            } else {
                near
            };
        }
        if !cells.is_empty() {
            if let Some(d) = self.approach(verb, &classes, &cells, cand.is_some()) {
                return d;
            }
        }
        // 3. Not in the map (or given up there): look up and down here first (into a
        // container just opened), then explore, then search containers.
        if self.sub.explore_legs == 0 && self.sub.explore_goal.is_none() && !self.sub.looked_here {
            self.sub.looks.insert(self.pose.pitch);
            for pitch in [60i16, 0] {
                if !self.sub.looks.contains(&pitch) {
                    let k = if pitch > self.pose.pitch {
                        ActionKind::LookDown
                    } else {
                        ActionKind::LookUp
                    };
                    return self.motion(k);
                }
            }
            self.sub.looked_here = true;
            self.sub.looks.clear();
        }
        // Lost for a while: open the containers where such objects are kept,
        // before exploring the rest of the home.
        if self.sub.searching.is_none() && verb != Verb::Open && self.sub.lost_steps >= SEARCH_AFTER
        {
            if let Some(c) = self.kept_container(&classes) {
                self.sub.searching = Some(c);
                self.sub.radius = 12;
                self.sub.explore_goal = None;
                self.field = None;
                return self.motion(ActionKind::TurnLeft);
            }
        }
        self.explore(verb)
    }

    /// `cells` less those of containers already opened.
    pub(super) fn unsearched(&self, mut cells: Vec<usize>) -> Vec<usize> {
        let s = self.map.size();
        cells.retain(|&i| {
            let (x, z) = ((i % s) as i32, (i / s) as i32);
            self.searched
                .iter()
                .all(|&(sx, sz)| (sx - x).pow(2) + (sz - z).pow(2) > SEARCHED_RADIUS.pow(2))
        });
        cells
    }

    /// The most likely kind of container for `classes` with one in the map not
    /// opened yet.
    fn kept_container(&self, classes: &[T]) -> Option<T> {
        let kept = classes
            .iter()
            .map(|&c| crate::commonsense::kept_in(c))
            .find(|k| !k.is_empty())?;
        kept.iter()
            .copied()
            .find(|&k| !self.unsearched(self.map.class_cells(&[k])).is_empty())
    }

    /// Instances to avoid and the one to prefer for an interaction.
    /// Instances to avoid, the one to prefer, and whether only the preferred one will
    /// do (the object just processed, the dish being filled), with where it was left.
    fn instance_rules(
        &self,
        verb: Verb,
        classes: &[T],
    ) -> (BTreeSet<u32>, Option<u32>, Option<(i32, i32)>) {
        let mut ex = self.sub.failed.clone();
        ex.extend(self.rejected.iter().copied());
        if self.held_inst != 0 {
            ex.insert(self.held_inst);
        }
        let mut prefer = None;
        let mut strict = None;
        let told = self
            .told_instance
            .filter(|(t, _)| classes.iter().any(|c| c.task_class() == *t))
            .map(|(_, i)| i);
        match verb {
            // A knife is a tool: used again and again.
            Verb::Pickup if classes.iter().any(|c| c.is_knife()) => {}
            Verb::Pickup => {
                // Objects already delivered are not picked up again, unless the
                // agent was told this is the one.
                for i in &self.done_instances {
                    if Some(*i) != told {
                        ex.insert(*i);
                    }
                }
                let again = self.last_place.filter(|(i, c, rc, _, _)| {
                    PROCESSING.contains(rc) && *i != 0 && c.is_some_and(|c| classes.contains(&c))
                });
                if let Some((i, _, rc, _, cell)) = again {
                    ex.remove(&i);
                    prefer = Some(i);
                    if rc != T::CounterTop {
                        strict = Some(cell);
                    }
                }
            }
            Verb::Place => {
                // Into a container we carried somewhere before (the bowl in the microwave).
                let carried = classes
                    .iter()
                    .find_map(|c| self.placed_objects.get(&c.task_class()).copied());
                if let Some((i, cell)) = carried {
                    prefer = Some(i);
                    strict = Some(cell);
                } else if let Some((_, _, c, r, cell)) = self
                    .last_place
                    .filter(|(_, _, c, r, _)| classes.contains(c) && *r != 0)
                {
                    prefer = Some(r);
                    if !c.info().fixed {
                        strict = Some(cell);
                    }
                }
            }
            // What it opened is open (a searched container, or one told about).
            Verb::Open => {
                ex.extend(self.opened.iter().copied());
            }
            _ => {}
        }
        (ex, prefer, strict)
    }
}

/// The heading (0, 90, 180, 270) closest to the direction (dx, dz).
pub fn bearing_heading(dx: i32, dz: i32) -> u16 {
    if dz.abs() >= dx.abs() {
        if dz >= 0 {
            0
        } else {
            180
        }
    } else if dx > 0 {
        90
    } else {
        270
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bearings_pick_the_closest_heading() {
        assert_eq!(bearing_heading(0, 5), 0);
        assert_eq!(bearing_heading(5, 1), 90);
        assert_eq!(bearing_heading(-1, -5), 180);
        assert_eq!(bearing_heading(-5, 2), 270);
    }
}
