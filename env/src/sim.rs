//! The episode orchestrator: one stateful [`Sim`] that owns a [`World`] and its
//! [`Physics`], steps actions, renders observations, counts steps and failures
//! (TEACh's 1000-step and 30-failure limits), and snapshots/restores.
//!
//! Step pipeline (top to bottom, as in Craftax):
//! 1. refuse if the episode is over;
//! 2. motions: check the nav grid / held-object collision, move;
//! 3. interactions: hand preconditions, target resolution at the image point
//!    (instance pixel, then the hotspot window), reach, then `interact::apply`;
//! 4. the passive rules pipeline (`rules::run`);
//! 5. physics sync; counters.

use crate::action::{Action, ActionKind, Failure};
use crate::catalog::Affordances;
use crate::geom::{Aabb, Vec3};
use crate::physics::{NavGrid, Physics};
use crate::render::{self, Camera, Frame};
use crate::rules::{self, Event};
use crate::scene::{self, SceneError};
use crate::world::{ObjectId, World, REACH};
use serde::{Deserialize, Serialize};
use std::sync::Arc;

/// TEACh's limit on predicted actions per episode.
pub const MAX_STEPS: u32 = 1000;
/// TEACh's limit on failed actions per episode.
pub const MAX_FAILURES: u32 = 30;
/// Resolution at which image points are resolved to objects (independent of the
/// observation resolution, so a point means the same thing at any render size).
pub const TARGET_RES: usize = 300;
/// Half-width of the hotspot search window in `TARGET_RES` pixels (about 1.1 % of
/// the frame width, TEACh's 10 px at 900 px).
pub const HOTSPOT_HALF: usize = 3;

/// Errors of the simulator API (bad input, not gameplay failures).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SimError {
    /// The scene could not be built.
    #[error(transparent)]
    Scene(#[from] SceneError),
    /// An action id outside 0..=17.
    #[error("unknown action id {0}: valid ids are 0-16 (the 17 follower actions) and 17 (Text)")]
    UnknownAction(i64),
    /// A point coordinate outside [0, 1] or not a number.
    #[error("invalid point ({0}, {1}): both coordinates must be finite numbers in [0, 1]")]
    InvalidPoint(f32, f32),
    /// A resolution of zero or beyond 4096.
    #[error("invalid resolution {0}x{1}: width and height must be in 1..=4096")]
    InvalidResolution(usize, usize),
}

/// What one step did.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct StepResult {
    /// The action taken.
    pub action: Action,
    /// Whether it succeeded.
    pub success: bool,
    /// Why it failed, if it did.
    pub failure: Option<Failure>,
    /// The object it acted on, if any.
    pub target: Option<ObjectId>,
    /// State changes it caused (including those of the rules pipeline).
    pub events: Vec<Event>,
    /// Whether the episode is over after this step.
    pub done: bool,
}

/// A saved episode state; restoring it continues exactly where it was.
#[derive(Clone, Debug, PartialEq)]
pub struct Snapshot {
    world: World,
    steps: u32,
    failures: u32,
    done: bool,
}

/// One episode in one home.
#[derive(Clone, Debug)]
pub struct Sim {
    world: World,
    physics: Physics,
    nav: Arc<NavGrid>,
    steps: u32,
    failures: u32,
    done: bool,
}

/// Resolution of an image point to an object.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Resolved {
    /// The object that has the needed affordance, if any.
    pub target: Option<ObjectId>,
    /// The object under the point itself (any affordance).
    pub under_point: Option<ObjectId>,
    /// The world point of the chosen pixel (on the target, or under the point).
    pub hit: Option<Vec3>,
}

impl Sim {
    /// A new episode in floorplan `floorplan` with objects placed from `seed`.
    pub fn new(floorplan: u32, seed: u64) -> Result<Sim, SimError> {
        Ok(Sim::from_world(scene::generate(floorplan, seed)?))
    }

    /// An episode starting from an arbitrary world (tests, restored games).
    pub fn from_world(world: World) -> Sim {
        let physics = Physics::new(&world);
        let nav = Arc::new(physics.nav_grid(&world));
        Sim {
            world,
            physics,
            nav,
            steps: 0,
            failures: 0,
            done: false,
        }
    }

    /// The current state.
    pub fn world(&self) -> &World {
        &self.world
    }
    /// The physics mirror (queries only).
    pub fn physics(&self) -> &Physics {
        &self.physics
    }
    /// The navigation grid of this home.
    pub fn nav(&self) -> &NavGrid {
        &self.nav
    }
    /// Steps taken so far.
    pub fn steps(&self) -> u32 {
        self.steps
    }
    /// Failed actions so far.
    pub fn failures(&self) -> u32 {
        self.failures
    }
    /// Whether the episode is over (Stop, or a limit).
    pub fn done(&self) -> bool {
        self.done
    }

    /// Mutates the world directly (tests and scenario setup). Physics is re-synced.
    pub fn edit(&mut self, f: impl FnOnce(&mut World)) {
        f(&mut self.world);
        self.physics.sync(&self.world);
    }

    /// Saves the episode state.
    pub fn snapshot(&self) -> Snapshot {
        Snapshot {
            world: self.world.clone(),
            steps: self.steps,
            failures: self.failures,
            done: self.done,
        }
    }
    /// Restores a saved state of the same home.
    pub fn restore(&mut self, s: &Snapshot) {
        self.world = s.world.clone();
        self.steps = s.steps;
        self.failures = s.failures;
        self.done = s.done;
        self.physics = Physics::new(&self.world);
        if self.nav.nx == 0 {
            self.nav = Arc::new(self.physics.nav_grid(&self.world));
        }
    }

    /// Validates and decodes a raw action (id + point) from an API boundary.
    pub fn decode_action(id: i64, x: f32, y: f32) -> Result<Action, SimError> {
        let kind = u8::try_from(id)
            .ok()
            .and_then(ActionKind::from_id)
            .ok_or(SimError::UnknownAction(id))?;
        if !(x.is_finite() && y.is_finite() && (0.0..=1.0).contains(&x) && (0.0..=1.0).contains(&y))
        {
            return Err(SimError::InvalidPoint(x, y));
        }
        Ok(Action {
            kind,
            point: [x, y],
        })
    }

    /// The egocentric camera at a resolution.
    pub fn camera(&self, width: usize, height: usize) -> Camera {
        Camera::egocentric(&self.world.agent, width, height)
    }

    /// Renders the egocentric view.
    pub fn render(&self, width: usize, height: usize) -> Result<Frame, SimError> {
        if width == 0 || height == 0 || width > 4096 || height > 4096 {
            return Err(SimError::InvalidResolution(width, height));
        }
        Ok(render::render(&self.world, &self.camera(width, height)))
    }

    /// Takes one action.
    pub fn step(&mut self, action: Action) -> StepResult {
        let mut events = Vec::new();
        let (outcome, target) = if self.done {
            (Err(Failure::EpisodeOver), None)
        } else {
            self.steps += 1;
            self.dispatch(action, &mut events)
        };
        if !self.done {
            if outcome.is_err() {
                self.failures += 1;
            }
            if action.kind == ActionKind::Stop
                || self.steps >= MAX_STEPS
                || self.failures >= MAX_FAILURES
            {
                self.done = true;
            }
        }
        StepResult {
            action,
            success: outcome.is_ok(),
            failure: outcome.err(),
            target,
            events,
            done: self.done,
        }
    }

    fn dispatch(
        &mut self,
        action: Action,
        events: &mut Vec<Event>,
    ) -> (Result<(), Failure>, Option<ObjectId>) {
        use ActionKind::*;
        match action.kind {
            Stop | Text => (Ok(()), None),
            Forward | Backward | PanLeft | PanRight => (self.do_move(action.kind), None),
            TurnLeft | TurnRight => (self.do_turn(action.kind == TurnRight), None),
            LookUp | LookDown => (self.do_look(action.kind == LookDown), None),
            kind => {
                let r = self.interact(kind, action.point, events);
                if r.0.is_ok() {
                    rules::run(&mut self.world, events);
                    self.physics.sync(&self.world);
                }
                r
            }
        }
    }

    fn do_move(&mut self, kind: ActionKind) -> Result<(), Failure> {
        let (fx, fz) = crate::geom::heading_dir(self.world.agent.heading);
        let (dx, dz) = match kind {
            ActionKind::Forward => (fx, fz),
            ActionKind::Backward => (-fx, -fz),
            ActionKind::PanLeft => (-fz, fx),
            _ => (fz, -fx),
        };
        let a = self.world.agent;
        let (nx, nz) = (a.gx + dx, a.gz + dz);
        if !self.nav.is_free(nx, nz) {
            return Err(Failure::BlockedMove);
        }
        let mut moved = a;
        moved.gx = nx;
        moved.gz = nz;
        if self.held_collides(&moved) {
            return Err(Failure::BlockedMove);
        }
        self.set_agent(moved);
        Ok(())
    }

    fn do_turn(&mut self, right: bool) -> Result<(), Failure> {
        let mut a = self.world.agent;
        a.heading = if right {
            (a.heading + 90) % 360
        } else {
            (a.heading + 270) % 360
        };
        if self.held_collides(&a) {
            return Err(Failure::RotationCollision);
        }
        self.set_agent(a);
        Ok(())
    }

    fn do_look(&mut self, down: bool) -> Result<(), Failure> {
        let mut a = self.world.agent;
        a.pitch += if down { 30 } else { -30 };
        if !(-30..=60).contains(&a.pitch) {
            return Err(Failure::PitchLimit);
        }
        self.world.agent = a;
        Ok(())
    }

    /// The box a held object would occupy with the agent at pose `a`.
    pub fn held_box(&self, a: &crate::world::Agent) -> Option<Aabb> {
        let h = a.held?;
        let o = self.world.obj(h);
        let c = a.carry_point();
        let (sx, sz) = if a.heading % 180 == self.world.agent.heading % 180 {
            (o.size.x, o.size.z)
        } else {
            (o.size.z, o.size.x)
        };
        Some(Aabb {
            min: Vec3::new(c.x - sx * 0.5, c.y, c.z - sz * 0.5),
            max: Vec3::new(c.x + sx * 0.5, c.y + o.size.y, c.z + sz * 0.5),
        })
    }

    fn held_collides(&self, a: &crate::world::Agent) -> bool {
        match (a.held, self.held_box(a)) {
            (Some(h), Some(b)) => self.physics.box_collides(&self.world, &b, &[h]),
            _ => false,
        }
    }

    /// Moves the agent, carrying the held object (and its contents) along.
    fn set_agent(&mut self, a: crate::world::Agent) {
        if let (Some(h), Some(b)) = (a.held, self.held_box(&a)) {
            let o = self.world.obj(h);
            let swap = a.heading % 180 != self.world.agent.heading % 180;
            let new_pos = Vec3::new(b.center().x, b.min.y, b.center().z);
            let delta = new_pos - o.pos;
            self.world.translate(h, delta);
            if swap {
                let o = self.world.obj_mut(h);
                o.size = Vec3::new(o.size.z, o.size.y, o.size.x);
                o.yaw = (o.yaw + 1) % 4;
            }
        }
        self.world.agent = a;
    }

    /// Resolves an image point to an object for interaction `kind` (TEACH_FACTS 1,
    /// "How a point becomes a target object").
    pub fn resolve(&self, kind: ActionKind, point: [f32; 2]) -> Resolved {
        let cam = self.camera(TARGET_RES, TARGET_RES);
        let px = ((point[0] * TARGET_RES as f32) as usize).min(TARGET_RES - 1);
        let py = ((point[1] * TARGET_RES as f32) as usize).min(TARGET_RES - 1);
        let x0 = px.saturating_sub(HOTSPOT_HALF);
        let y0 = py.saturating_sub(HOTSPOT_HALF);
        let x1 = (px + HOTSPOT_HALF + 1).min(TARGET_RES);
        let y1 = (py + HOTSPOT_HALF + 1).min(TARGET_RES);
        let win = render::render_region(&self.world, &cam, x0, y0, x1, y1);
        let at = |x: usize, y: usize| {
            (
                win.instance[(y - y0) * win.width + (x - x0)],
                win.depth[(y - y0) * win.width + (x - x0)],
            )
        };
        let world_point = |x: usize, y: usize, d: f32| {
            let (o, dir) = cam.ray(
                (x as f32 + 0.5) / TARGET_RES as f32,
                (y as f32 + 0.5) / TARGET_RES as f32,
            );
            let (fwd, _, _) = cam.basis();
            o + dir * (d / dir.dot(fwd))
        };
        let (center_inst, center_depth) = at(px, py);
        let under_point = ObjectId::from_instance(center_inst);
        let under_hit = under_point.map(|_| world_point(px, py, center_depth));
        if let Some(id) = under_point {
            if self.affords(kind, id) {
                return Resolved {
                    target: Some(id),
                    under_point,
                    hit: under_hit,
                };
            }
        }
        // Hotspot window: the afforded object with the largest share of its visible pixels
        // inside the window. Visible pixel counts need the full frame, so count them only for
        // the few candidates.
        let mut cands: Vec<(ObjectId, u32)> = Vec::new();
        for y in y0..y1 {
            for x in x0..x1 {
                if let Some(id) = ObjectId::from_instance(at(x, y).0) {
                    if self.affords(kind, id) {
                        match cands.iter_mut().find(|c| c.0 == id) {
                            Some(c) => c.1 += 1,
                            None => cands.push((id, 1)),
                        }
                    }
                }
            }
        }
        if cands.is_empty() {
            return Resolved {
                target: None,
                under_point,
                hit: under_hit,
            };
        }
        let best = if cands.len() == 1 {
            cands[0].0
        } else {
            let full = render::render(&self.world, &cam);
            let mut best = (cands[0].0, -1.0f32);
            for (id, inside) in &cands {
                let total = full
                    .instance
                    .iter()
                    .filter(|v| **v == id.instance())
                    .count()
                    .max(1);
                let share = *inside as f32 / total as f32;
                if share > best.1 {
                    best = (*id, share);
                }
            }
            best.0
        };
        // The target's pixel nearest the point gives the hit point.
        let mut hit = None;
        let mut bd = usize::MAX;
        for y in y0..y1 {
            for x in x0..x1 {
                let (inst, d) = at(x, y);
                if inst == best.instance() {
                    let dd = x.abs_diff(px).pow(2) + y.abs_diff(py).pow(2);
                    if dd < bd {
                        bd = dd;
                        hit = Some(world_point(x, y, d));
                    }
                }
            }
        }
        Resolved {
            target: Some(best),
            under_point,
            hit,
        }
    }

    /// Whether `id` has the affordance interaction `kind` needs in its current state.
    pub fn affords(&self, kind: ActionKind, id: ObjectId) -> bool {
        let o = self.world.obj(id);
        let t = o.kind;
        let s = o.state;
        match kind {
            ActionKind::Pickup => {
                t.has(Affordances::PICKUPABLE) && self.world.agent.held != Some(id)
            }
            ActionKind::Place => t.has(Affordances::RECEPTACLE),
            ActionKind::Open => t.has(Affordances::OPENABLE) && !s.open,
            ActionKind::Close => t.has(Affordances::OPENABLE) && s.open,
            ActionKind::ToggleOn => t.has(Affordances::TOGGLEABLE) && !s.on,
            ActionKind::ToggleOff => t.has(Affordances::TOGGLEABLE) && s.on,
            ActionKind::Slice => t.has(Affordances::SLICEABLE),
            ActionKind::Pour => {
                (t.has(Affordances::FILLABLE) && s.liquid.is_none()) || t.is_basin()
            }
            _ => false,
        }
    }

    fn interact(
        &mut self,
        kind: ActionKind,
        point: [f32; 2],
        events: &mut Vec<Event>,
    ) -> (Result<(), Failure>, Option<ObjectId>) {
        let r = self.resolve(kind, point);
        let Some(target) = r.target else {
            return (
                Err(self.no_target_failure(kind, r.under_point)),
                r.under_point,
            );
        };
        let hit = r.hit.unwrap_or_else(|| self.world.obj(target).center());
        (self.interact_with(kind, target, hit, events), Some(target))
    }

    /// Applies an interaction to an already resolved target (reach and every
    /// precondition are still checked). Used by point resolution and by tests.
    pub fn interact_with(
        &mut self,
        kind: ActionKind,
        target: ObjectId,
        hit: Vec3,
        events: &mut Vec<Event>,
    ) -> Result<(), Failure> {
        if self.world.is_hidden(target) {
            return Err(Failure::TargetHidden);
        }
        if self.world.agent.eye().distance(hit) > REACH {
            return Err(Failure::TooFar);
        }
        crate::interact::apply(&mut self.world, &self.physics, kind, target, hit, events)
    }

    fn no_target_failure(&self, kind: ActionKind, under: Option<ObjectId>) -> Failure {
        let Some(id) = under else {
            return Failure::NoTarget;
        };
        let o = self.world.obj(id);
        let t = o.kind;
        match kind {
            ActionKind::Pickup => Failure::NotPickupable,
            ActionKind::Place => Failure::InvalidPlacePosition,
            ActionKind::Open if t.has(Affordances::OPENABLE) => Failure::AlreadyOpen,
            ActionKind::Close if t.has(Affordances::OPENABLE) => Failure::AlreadyClosed,
            ActionKind::Open | ActionKind::Close => Failure::NotOpenable,
            ActionKind::ToggleOn if t.has(Affordances::TOGGLEABLE) => Failure::AlreadyOn,
            ActionKind::ToggleOff if t.has(Affordances::TOGGLEABLE) => Failure::AlreadyOff,
            ActionKind::ToggleOn | ActionKind::ToggleOff => Failure::NotToggleable,
            ActionKind::Slice => Failure::NotSliceable,
            ActionKind::Pour => Failure::InvalidPourTarget,
            _ => Failure::NoTarget,
        }
    }
}
