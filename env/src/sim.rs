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
use crate::world::{ObjectId, World};
use serde::{Deserialize, Serialize};
use std::sync::atomic::{AtomicU64, Ordering};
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

/// A saved episode state; restoring it continues exactly where it was. Serde
/// round-trips it (pickling and saved games go through it).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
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
    /// The world's generation (see [`Sim::generation`]).
    generation: u64,
}

/// The source of world generations: each new or changed world takes the next
/// number, so no two different world states share one in a process.
static GENERATIONS: AtomicU64 = AtomicU64::new(1);

fn next_generation() -> u64 {
    GENERATIONS.fetch_add(1, Ordering::Relaxed)
}

/// The navigation grid depends only on a floorplan's fixed furniture, so it is
/// computed once per floorplan id and shared (deterministic: same id, same grid).
fn cached_nav(floorplan: u32, compute: impl FnOnce() -> NavGrid) -> Arc<NavGrid> {
    use std::collections::BTreeMap;
    use std::sync::{Mutex, OnceLock};
    static CACHE: OnceLock<Mutex<BTreeMap<u32, Arc<NavGrid>>>> = OnceLock::new();
    let cache = CACHE.get_or_init(|| Mutex::new(BTreeMap::new()));
    if let Some(n) = cache.lock().ok().and_then(|c| c.get(&floorplan).cloned()) {
        return n;
    }
    let nav = Arc::new(compute());
    if let Ok(mut c) = cache.lock() {
        c.insert(floorplan, nav.clone());
    }
    nav
}

/// The navigation grid of `world`: its floorplan's shared grid for a generated
/// home, computed afresh for a hand-built one (floorplan 0).
fn nav_of(physics: &Physics, world: &World) -> Arc<NavGrid> {
    if world.floorplan == 0 {
        Arc::new(physics.nav_grid(world))
    } else {
        cached_nav(world.floorplan, || physics.nav_grid(world))
    }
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
        let world = scene::generate(floorplan, seed)?;
        let physics = Physics::new(&world);
        let nav = cached_nav(floorplan, || physics.nav_grid(&world));
        Ok(Sim {
            world,
            physics,
            nav,
            steps: 0,
            failures: 0,
            done: false,
            generation: next_generation(),
        })
    }

    /// An episode starting from an arbitrary world (tests, restored games, the
    /// solver's copies). A world of a generated home (floorplan id > 0) shares its
    /// floorplan's navigation grid.
    pub fn from_world(world: World) -> Sim {
        let physics = Physics::new(&world);
        let nav = nav_of(&physics, &world);
        Sim {
            world,
            physics,
            nav,
            steps: 0,
            failures: 0,
            done: false,
            generation: next_generation(),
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
    /// The generation of the world: it changes whenever the world may have
    /// changed (a successful action other than Stop and Text, an edit, a
    /// restore), and only then, so equal generations of one `Sim` and its clones
    /// mean equal worlds. A failed action leaves the world as it was. Caches of
    /// what depends only on the world (the rendered view) key on it.
    pub fn generation(&self) -> u64 {
        self.generation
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

    /// Zeroes the step and failure counters and reopens the episode, keeping the
    /// world as it is: a curriculum start (an expert walked the agent up to an
    /// object) or an EDH episode (the history replayed) then counts its
    /// 1000-step / 30-failure limits from there.
    pub fn restart_counters(&mut self) {
        self.steps = 0;
        self.failures = 0;
        self.done = false;
    }

    /// Mutates the world directly (tests and scenario setup). Physics is re-synced.
    pub fn edit(&mut self, f: impl FnOnce(&mut World)) {
        f(&mut self.world);
        self.physics.sync(&self.world);
        self.generation = next_generation();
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
    /// An episode continuing from a saved state (its home rebuilt from the world).
    pub fn from_snapshot(s: &Snapshot) -> Sim {
        let world = s.world.clone();
        let physics = Physics::new(&world);
        let nav = nav_of(&physics, &world);
        Sim {
            world,
            physics,
            nav,
            steps: s.steps,
            failures: s.failures,
            done: s.done,
            generation: next_generation(),
        }
    }

    /// Restores a saved state (of this home or any other: the world carries its floorplan).
    pub fn restore(&mut self, s: &Snapshot) {
        let same_home =
            self.world.floorplan == s.world.floorplan && self.world.room == s.world.room;
        self.world = s.world.clone();
        self.steps = s.steps;
        self.failures = s.failures;
        self.done = s.done;
        self.generation = next_generation();
        self.physics = Physics::new(&self.world);
        if !same_home {
            self.nav = nav_of(&self.physics, &self.world);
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

    /// Objects with at least one pixel in the egocentric view at `TARGET_RES`, with
    /// their pixel counts, in id order (the "visible" flag of the symbolic view).
    pub fn visible_objects(&self) -> Vec<(ObjectId, u32)> {
        let f = render::render(&self.world, &self.camera(TARGET_RES, TARGET_RES));
        let mut counts = vec![0u32; self.world.objects.len()];
        for v in &f.instance {
            if let Some(id) = ObjectId::from_instance(*v) {
                if let Some(c) = counts.get_mut(id.index()) {
                    *c += 1;
                }
            }
        }
        counts
            .into_iter()
            .enumerate()
            .filter(|(_, c)| *c > 0)
            .map(|(i, c)| (ObjectId(i as u32), c))
            .collect()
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
        if outcome.is_ok() && !matches!(action.kind, ActionKind::Stop | ActionKind::Text) {
            self.generation = next_generation();
        }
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
        let a = self.world.agent;
        let (dx, dz) = crate::geom::grid_delta(a.heading, kind);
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
            (Some(h), Some(b)) => {
                let r = &self.world.room;
                let outside =
                    b.min.x < 0.0 || b.min.z < 0.0 || b.max.x > r.width || b.max.z > r.depth;
                outside || self.physics.box_collides(&self.world, &b, &[h])
            }
            _ => false,
        }
    }

    /// Moves the agent, carrying the held object (and its contents) along.
    fn set_agent(&mut self, a: crate::world::Agent) {
        if let (Some(h), Some(b)) = (a.held, self.held_box(&a)) {
            let turn = (a.heading + 360 - self.world.agent.heading) % 360;
            if turn != 0 {
                self.rotate_held(h, turn);
            }
            let new_pos = Vec3::new(b.center().x, b.min.y, b.center().z);
            let delta = new_pos - self.world.obj(h).pos;
            self.world.translate(h, delta);
        }
        self.world.agent = a;
    }

    /// Turns the held object and everything on or in it rigidly about the held
    /// object's vertical axis by `turn` degrees clockwise seen from above (90, 180, 270).
    fn rotate_held(&mut self, h: ObjectId, turn: u16) {
        let pivot = self.world.obj(h).pos;
        let quarters = (turn / 90) as u8;
        for i in 0..self.world.objects.len() {
            let id = ObjectId(i as u32);
            if id != h && !self.world.is_inside(id, h) {
                continue;
            }
            let o = self.world.obj_mut(id);
            let (mut dx, mut dz) = (o.pos.x - pivot.x, o.pos.z - pivot.z);
            for _ in 0..quarters {
                // Heading +90 maps +z onto +x: (x, z) -> (z, -x).
                (dx, dz) = (dz, -dx);
                o.size = Vec3::new(o.size.z, o.size.y, o.size.x);
            }
            o.pos = Vec3::new(pivot.x + dx, o.pos.y, pivot.z + dz);
            o.yaw = (o.yaw + quarters) % 4;
        }
    }

    /// Resolves an image point to an object for interaction `kind`, as TEACh
    /// does (docs/teach-rules.md section 1).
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
        // inside the window. Visible pixel counts need the whole image, so count them only for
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
            // Each candidate's pixels over the rectangle it can cover: the same
            // count as over the full frame.
            let mut best = (cands[0].0, -1.0f32);
            for (id, inside) in &cands {
                let (rx0, ry0, rx1, ry1) = render::object_rect(&self.world, &cam, *id);
                let total = render::render_region(&self.world, &cam, rx0, ry0, rx1, ry1)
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
            ActionKind::Pour => (t.has(Affordances::FILLABLE) && s.liquid.is_none()) || t.drains(),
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
        if !self.world.agent.reaches(hit) {
            return Err(Failure::TooFar);
        }
        let r = crate::interact::apply(&mut self.world, &self.physics, kind, target, hit, events);
        if r.is_ok() {
            self.generation = next_generation();
        }
        r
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

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::catalog::ObjectType;
    use crate::world::RoomType;
    use crate::world::World;

    /// A 4 m x 4 m kitchen with a floor, the agent at (2, 1) facing +z, looking straight.
    pub(crate) fn empty_room() -> World {
        let mut w = World::empty(RoomType::Kitchen, 4.0, 4.0);
        w.agent.pitch = 0;
        w.add(
            ObjectType::Floor,
            Vec3::new(2.0, -0.01, 2.0),
            0,
            Vec3::new(4.0, 0.01, 4.0),
            None,
        );
        w
    }

    /// Relative image point where world point `p` projects in camera `cam`.
    pub(crate) fn project(cam: &Camera, p: Vec3) -> [f32; 2] {
        let (f, r, u) = cam.basis();
        let d = p - cam.eye;
        let t = (cam.fov_deg.to_radians() * 0.5).tan();
        let (z, x, y) = (d.dot(f), d.dot(r), d.dot(u));
        [0.5 + 0.5 * x / (z * t), 0.5 - 0.5 * y / (z * t)]
    }

    fn counter_with_apple(dist: f32) -> (World, ObjectId, ObjectId) {
        let mut w = empty_room();
        let z = 1.0 + dist;
        let c = w.add(
            ObjectType::CounterTop,
            Vec3::new(2.0, 0.0, z + 0.3),
            0,
            Vec3::new(1.2, 0.9, 0.6),
            None,
        );
        let a = w.add(
            ObjectType::Apple,
            Vec3::new(2.0, 0.9, z + 0.1),
            0,
            Vec3::new(0.08, 0.08, 0.08),
            Some(c),
        );
        w.agent.pitch = 30;
        (w, c, a)
    }

    #[test]
    fn forward_into_a_wall_is_blocked_and_changes_nothing() {
        let mut w = empty_room();
        w.agent.gz = 15; // 3.75 m: one step from the wall at z = 4
        let mut sim = Sim::from_world(w);
        let before = sim.world().to_bytes();
        let r = sim.step(Action::motion(ActionKind::Forward));
        assert_eq!(r.failure, Some(Failure::BlockedMove));
        assert!(!r.success);
        assert_eq!(sim.world().to_bytes(), before);
        assert_eq!(sim.failures(), 1);
        let r = sim.step(Action::motion(ActionKind::Backward));
        assert!(r.success);
        assert_eq!(sim.world().agent.gz, 14);
    }

    #[test]
    fn moves_strafes_and_turns_follow_the_heading() {
        let mut sim = Sim::from_world(empty_room());
        sim.step(Action::motion(ActionKind::TurnRight));
        assert_eq!(sim.world().agent.heading, 90);
        sim.step(Action::motion(ActionKind::Forward));
        assert_eq!((sim.world().agent.gx, sim.world().agent.gz), (9, 4));
        sim.step(Action::motion(ActionKind::PanLeft));
        assert_eq!((sim.world().agent.gx, sim.world().agent.gz), (9, 5));
        sim.step(Action::motion(ActionKind::PanRight));
        sim.step(Action::motion(ActionKind::TurnLeft));
        sim.step(Action::motion(ActionKind::TurnLeft));
        assert_eq!(sim.world().agent.heading, 270);
        sim.step(Action::motion(ActionKind::Forward));
        assert_eq!((sim.world().agent.gx, sim.world().agent.gz), (8, 4));
    }

    #[test]
    fn pitch_is_limited_to_minus_30_plus_60() {
        let mut sim = Sim::from_world(empty_room());
        assert!(sim.step(Action::motion(ActionKind::LookUp)).success);
        assert_eq!(sim.world().agent.pitch, -30);
        assert_eq!(
            sim.step(Action::motion(ActionKind::LookUp)).failure,
            Some(Failure::PitchLimit)
        );
        for _ in 0..3 {
            assert!(sim.step(Action::motion(ActionKind::LookDown)).success);
        }
        assert_eq!(sim.world().agent.pitch, 60);
        assert_eq!(
            sim.step(Action::motion(ActionKind::LookDown)).failure,
            Some(Failure::PitchLimit)
        );
    }

    #[test]
    fn turning_with_a_long_held_object_near_a_wall_collides() {
        let mut w = empty_room();
        w.agent.gx = 1; // 0.25 m from the west wall, facing +z
        w.agent.gz = 8;
        let bat = w.add(
            ObjectType::BaseballBat,
            Vec3::ZERO,
            0,
            Vec3::new(0.07, 0.07, 0.85),
            None,
        );
        w.agent.held = Some(bat);
        let carry = w.agent.carry_point();
        w.obj_mut(bat).pos = carry;
        let mut sim = Sim::from_world(w);
        let before = sim.world().to_bytes();
        let r = sim.step(Action::motion(ActionKind::TurnLeft));
        assert_eq!(r.failure, Some(Failure::RotationCollision));
        assert_eq!(sim.world().to_bytes(), before);
        // Turning towards the room is fine and the bat follows.
        let r = sim.step(Action::motion(ActionKind::TurnRight));
        assert!(r.success, "{r:?}");
        let b = sim.world().obj(bat);
        assert!(b.pos.x > 0.5 && (b.size.x - 0.85).abs() < 1e-6, "{:?}", b);
    }

    #[test]
    fn stop_ends_the_episode_and_later_steps_fail() {
        let mut sim = Sim::from_world(empty_room());
        let r = sim.step(Action::motion(ActionKind::Stop));
        assert!(r.success && r.done);
        let before = sim.world().to_bytes();
        let r = sim.step(Action::motion(ActionKind::Forward));
        assert_eq!(r.failure, Some(Failure::EpisodeOver));
        assert_eq!(sim.world().to_bytes(), before);
        assert_eq!(sim.steps(), 1);
    }

    #[test]
    fn thirty_failures_or_a_thousand_steps_end_the_episode() {
        let mut sim = Sim::from_world(empty_room());
        sim.step(Action::motion(ActionKind::LookUp));
        for i in 0..MAX_FAILURES {
            let r = sim.step(Action::motion(ActionKind::LookUp));
            assert_eq!(r.done, i == MAX_FAILURES - 1);
        }
        let mut sim = Sim::from_world(empty_room());
        for i in 0..MAX_STEPS {
            let r = sim.step(Action::motion(ActionKind::TurnLeft));
            assert_eq!(r.done, i == MAX_STEPS - 1);
        }
    }

    #[test]
    fn restart_counters_reopens_the_episode_and_keeps_the_world() {
        let mut sim = Sim::from_world(empty_room());
        sim.step(Action::motion(ActionKind::LookUp));
        sim.step(Action::motion(ActionKind::LookUp));
        sim.step(Action::motion(ActionKind::Stop));
        assert!(sim.done());
        let before = sim.world().to_bytes();
        sim.restart_counters();
        assert_eq!((sim.steps(), sim.failures(), sim.done()), (0, 0, false));
        assert_eq!(sim.world().to_bytes(), before);
        assert!(sim.step(Action::motion(ActionKind::TurnLeft)).success);
    }

    #[test]
    fn decode_action_validates_ids_and_points() {
        assert!(Sim::decode_action(9, 0.5, 0.5).is_ok());
        assert_eq!(
            Sim::decode_action(18, 0.5, 0.5),
            Err(SimError::UnknownAction(18))
        );
        assert_eq!(
            Sim::decode_action(-1, 0.5, 0.5),
            Err(SimError::UnknownAction(-1))
        );
        assert!(matches!(
            Sim::decode_action(9, f32::NAN, 0.5),
            Err(SimError::InvalidPoint(..))
        ));
        assert!(matches!(
            Sim::decode_action(9, 0.5, 1.5),
            Err(SimError::InvalidPoint(..))
        ));
        let msg = SimError::UnknownAction(99).to_string();
        assert!(msg.contains("0-16"), "{msg}");
    }

    #[test]
    fn a_point_on_an_object_targets_it_and_pickup_holds_it() {
        let (w, _, apple) = counter_with_apple(0.6);
        let mut sim = Sim::from_world(w);
        let p = project(&sim.camera(300, 300), sim.world().obj(apple).center());
        let r = sim.step(Action::at(ActionKind::Pickup, p[0], p[1]));
        assert!(r.success, "{r:?}");
        assert_eq!(r.target, Some(apple));
        assert_eq!(sim.world().agent.held, Some(apple));
        assert_eq!(sim.world().obj(apple).parent, None);
        sim.world().check_invariants().unwrap();
    }

    #[test]
    fn the_hotspot_window_forgives_a_near_miss() {
        let (w, _, apple) = counter_with_apple(0.6);
        let sim = Sim::from_world(w);
        let cam = sim.camera(300, 300);
        let o = sim.world().obj(apple);
        // Just right of the apple's right edge (by about 2 px).
        let edge = Vec3::new(o.aabb().min.x - 0.012, o.center().y, o.center().z);
        let p = project(&cam, edge);
        let under = sim.resolve(ActionKind::Pickup, p);
        assert_eq!(under.target, Some(apple), "{under:?}");
        // Far from it, nothing pickupable.
        let far = sim.resolve(ActionKind::Pickup, [0.05, 0.95]);
        assert_eq!(far.target, None);
    }

    #[test]
    fn reach_is_measured_from_the_body_centre() {
        // The apple's near face is about 1.41 m ahead at counter height: within
        // 1.5 m of the body centre (0.9 m up), beyond it from the eye (1.5 m up).
        let (w, _, apple) = counter_with_apple(1.35);
        let a = w.agent;
        let near = Vec3::new(2.0, 0.96, w.obj(apple).aabb().min.z);
        assert!(a.reaches(near) && a.eye().distance(near) > crate::world::REACH);
        let mut sim = Sim::from_world(w);
        let p = project(&sim.camera(300, 300), sim.world().obj(apple).center());
        let r = sim.step(Action::at(ActionKind::Pickup, p[0], p[1]));
        assert!(r.success, "{r:?}");
        // body_distance agrees with the geometry of a camera ray.
        let cam = sim.camera(300, 300);
        let (fwd, right, up) = cam.basis();
        let (o, dir) = cam.ray(0.3, 0.8);
        let hit = o + dir * 1.2;
        let rel = hit - o;
        let d = crate::world::body_distance(
            rel.dot(fwd),
            rel.dot(right),
            rel.dot(up),
            sim.world().agent.pitch,
        );
        assert!(
            (d - sim.world().agent.body().distance(hit)).abs() < 1e-4,
            "{d}"
        );
    }

    #[test]
    fn objects_beyond_reach_are_too_far() {
        let (w, _, apple) = counter_with_apple(1.9);
        let mut sim = Sim::from_world(w);
        let p = project(&sim.camera(300, 300), sim.world().obj(apple).center());
        let before = sim.world().to_bytes();
        let r = sim.step(Action::at(ActionKind::Pickup, p[0], p[1]));
        assert_eq!(r.failure, Some(Failure::TooFar), "{r:?}");
        assert_eq!(sim.world().to_bytes(), before);
    }

    #[test]
    fn nothing_at_the_point_is_no_target_and_wrong_affordance_is_named() {
        let (w, counter, _) = counter_with_apple(0.6);
        let mut sim = Sim::from_world(w);
        sim.edit(|w| w.agent.pitch = -30);
        let r = sim.step(Action::at(ActionKind::Open, 0.5, 0.02));
        assert_eq!(r.failure, Some(Failure::NoTarget), "{r:?}");
        sim.edit(|w| w.agent.pitch = 30);
        let cam = sim.camera(300, 300);
        let c = sim.world().obj(counter).aabb();
        let p = project(&cam, Vec3::new(c.min.x + 0.1, c.max.y, c.min.z + 0.05));
        let r = sim.step(Action::at(ActionKind::Pickup, p[0], p[1]));
        assert_eq!(r.failure, Some(Failure::NotPickupable), "{r:?}");
        let r = sim.step(Action::at(ActionKind::Open, p[0], p[1]));
        assert_eq!(r.failure, Some(Failure::NotOpenable), "{r:?}");
    }

    #[test]
    fn hidden_objects_cannot_be_targeted() {
        let mut w = empty_room();
        let f = w.add(
            ObjectType::Fridge,
            Vec3::new(2.0, 0.0, 2.0),
            0,
            Vec3::new(0.8, 1.8, 0.75),
            None,
        );
        let inside = w.obj(f).support_box();
        let a = w.add(
            ObjectType::Apple,
            Vec3::new(2.0, inside.min.y, 2.0),
            0,
            Vec3::new(0.08, 0.08, 0.08),
            Some(f),
        );
        let mut sim = Sim::from_world(w);
        let before = sim.world().to_bytes();
        let hit = sim.world().obj(a).center();
        let mut ev = Vec::new();
        assert_eq!(
            sim.interact_with(ActionKind::Pickup, a, hit, &mut ev),
            Err(Failure::TargetHidden)
        );
        assert_eq!(sim.world().to_bytes(), before);
    }
}
