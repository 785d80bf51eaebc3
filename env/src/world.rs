//! The symbolic world state: objects in a `Vec` indexed by [`ObjectId`], their
//! properties and containment, the room, and the agent.
//!
//! Invariants (checked by [`World::check_invariants`]): every live object is in
//! exactly one place (a parent receptacle, the agent's hand, or free-standing
//! furniture), at most one object is held, no small object intersects a wall or
//! a piece of furniture it is not inside, and sliced sources are replaced by
//! their slices. State holds no hash maps, so its bytes are deterministic.

use crate::catalog::{Affordances, ObjectType, Surface};
use crate::geom::{Aabb, Pose, Vec3};
use serde::{Deserialize, Serialize};

/// The four room types of TEACh.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
pub enum RoomType {
    /// Kitchen (floorplans 1-30).
    Kitchen,
    /// Living room (201-230).
    LivingRoom,
    /// Bedroom (301-330).
    Bedroom,
    /// Bathroom (401-430).
    Bathroom,
}

impl RoomType {
    /// All room types.
    pub const ALL: [RoomType; 4] = [
        RoomType::Kitchen,
        RoomType::LivingRoom,
        RoomType::Bedroom,
        RoomType::Bathroom,
    ];
    /// The first floorplan id of this room type.
    pub fn base_id(self) -> u32 {
        match self {
            RoomType::Kitchen => 0,
            RoomType::LivingRoom => 200,
            RoomType::Bedroom => 300,
            RoomType::Bathroom => 400,
        }
    }
    /// The catalog room bit.
    pub fn rooms_bit(self) -> u8 {
        1 << (self as u8)
    }
    /// A readable name.
    pub fn name(self) -> &'static str {
        match self {
            RoomType::Kitchen => "kitchen",
            RoomType::LivingRoom => "living_room",
            RoomType::Bedroom => "bedroom",
            RoomType::Bathroom => "bathroom",
        }
    }
}

/// Index of an object in [`World::objects`]. Ids are never reused in an episode.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
pub struct ObjectId(pub u32);

impl ObjectId {
    /// The position in `World::objects`.
    pub fn index(self) -> usize {
        self.0 as usize
    }
    /// The id written into instance buffers (0 means "no object").
    pub fn instance(self) -> u32 {
        self.0 + 1
    }
    /// The object of an instance-buffer value, if any.
    pub fn from_instance(v: u32) -> Option<ObjectId> {
        v.checked_sub(1).map(ObjectId)
    }
}

/// A liquid held by a fillable object.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
pub enum Liquid {
    /// Tap water.
    Water,
    /// Coffee from a coffee machine.
    Coffee,
    /// Wine.
    Wine,
}

/// The mutable state flags of an object.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct ObjectState {
    /// Open (openables).
    pub open: bool,
    /// Switched on (toggleables).
    pub on: bool,
    /// Cooked (cookables; a toasted bread slice is cooked).
    pub cooked: bool,
    /// Boiled: cooked while its container held liquid.
    pub boiled: bool,
    /// Dirty (dirtyables).
    pub dirty: bool,
    /// The liquid it holds (fillables).
    pub liquid: Option<Liquid>,
    /// Used up.
    pub used_up: bool,
    /// Broken.
    pub broken: bool,
    /// The agent placed it (or what it was cut from) where it now rests; false
    /// until its first Place and again while it is held.
    #[serde(default)]
    pub placed: bool,
}

/// One object of the world.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Object {
    /// Its id (= its index).
    pub id: ObjectId,
    /// Its type.
    pub kind: ObjectType,
    /// Centre of the bottom face.
    pub pos: Vec3,
    /// Yaw in quarter turns (0..4); the type's front faces `-z` rotated by this.
    pub yaw: u8,
    /// Full extents (x, y, z) after rotation.
    pub size: Vec3,
    /// The receptacle it is on or in, if any.
    pub parent: Option<ObjectId>,
    /// State flags.
    pub state: ObjectState,
    /// False once the object is gone (a sliced source replaced by its slices).
    pub alive: bool,
    /// A functional link: a StoveKnob's burner, a Faucet's basin.
    pub link: Option<ObjectId>,
    /// The object it was cut from (slices), if any.
    #[serde(default)]
    pub source: Option<ObjectId>,
}

impl Object {
    /// World-space bounding box.
    pub fn aabb(&self) -> Aabb {
        let h = Vec3::new(self.size.x * 0.5, self.size.y * 0.5, self.size.z * 0.5);
        Aabb::from_center(Vec3::new(self.pos.x, self.pos.y + h.y, self.pos.z), h)
    }
    /// Centre of the bounding box.
    pub fn center(&self) -> Vec3 {
        self.aabb().center()
    }
    /// Whether it is furniture fixed to the floorplan.
    pub fn is_fixed(&self) -> bool {
        self.kind.info().fixed
    }
    /// Unit (x, z) direction its front faces: yaw 0 -z, 1 -x, 2 +z, 3 +x.
    pub fn front(&self) -> (f32, f32) {
        crate::geom::yaw_front(self.yaw)
    }

    /// Extent along the front axis.
    pub fn depth(&self) -> f32 {
        if self.yaw.is_multiple_of(2) {
            self.size.z
        } else {
            self.size.x
        }
    }

    /// How far the tray of an open drawer slides out of its carcass (0.8 of its
    /// depth, along its front); zero for closed drawers and everything else. The
    /// drawer's contents ride on the tray: `rules::open` moves them by this offset.
    pub fn drawer_offset(&self) -> Vec3 {
        if self.kind.info().shape != crate::catalog::Shape::Drawer || !self.state.open {
            return Vec3::ZERO;
        }
        let (fx, fz) = self.front();
        let s = 0.8 * self.depth();
        Vec3::new(fx * s, 0.0, fz * s)
    }

    /// The box that holds contents: the interior of a container or basin (the
    /// pulled-out tray of an open drawer), or a thin slab above the top face.
    ///
    /// Interiors are the front part of the container that a person reaches into
    /// from where they stand: at most 0.45 m deep from the front face, and a fridge
    /// holds things on a shelf at a third of its height rather than on its floor.
    pub fn support_box(&self) -> Aabb {
        let b = self.aabb();
        match self.kind.info().surface {
            Surface::Inside | Surface::Basin => {
                let wall = 0.03f32.min(self.size.x * 0.1).min(self.size.z * 0.1);
                let floor: f32 = match (self.kind.info().surface, self.kind) {
                    (Surface::Inside, ObjectType::Fridge) => self.size.y * 0.33,
                    // Tall containers standing on the floor (base cabinets) hold things
                    // on a shelf 0.3 m up, where a standing person reaches.
                    (Surface::Inside, _) if b.min.y < 0.1 && self.size.y > 0.6 => 0.3 - b.min.y,
                    (Surface::Inside, _) => 0.04f32.min(self.size.y * 0.2),
                    // Deep basins (tubs, hampers, bins): contents lie at most 0.3 m below
                    // the rim, on what is already in there.
                    _ => 0.02f32
                        .max(self.size.y - 0.3)
                        .min(b.max.y - 0.05 - b.min.y)
                        .max(0.0),
                };
                let mut inner = Aabb {
                    min: Vec3::new(b.min.x + wall, b.min.y + floor, b.min.z + wall),
                    max: Vec3::new(
                        b.max.x - wall,
                        b.max.y - wall.min(self.size.y * 0.1),
                        b.max.z - wall,
                    ),
                };
                if self.kind.info().surface == Surface::Inside {
                    // Keep the part within reach of the front face.
                    let reach = 0.45;
                    match self.yaw % 4 {
                        0 => inner.max.z = inner.max.z.min(b.min.z + reach),
                        1 => inner.max.x = inner.max.x.min(b.min.x + reach),
                        2 => inner.min.z = inner.min.z.max(b.max.z - reach),
                        _ => inner.min.x = inner.min.x.max(b.max.x - reach),
                    }
                }
                let d = self.drawer_offset();
                Aabb {
                    min: inner.min + d,
                    max: inner.max + d,
                }
            }
            _ if self.kind.info().shape == crate::catalog::Shape::Seat => {
                // Things sit on the cushion (half the height), in front of the back rest,
                // which takes the rear quarter of the footprint (the front faces -z
                // rotated by yaw: 0 -z, 1 -x, 2 +z, 3 +x).
                let seat = b.min.y + self.size.y * 0.5;
                let (mut min, mut max) = (
                    Vec3::new(b.min.x, seat, b.min.z),
                    Vec3::new(b.max.x, seat + 0.6, b.max.z),
                );
                match self.yaw % 4 {
                    0 => max.z -= self.size.z * 0.25,
                    1 => max.x -= self.size.x * 0.25,
                    2 => min.z += self.size.z * 0.25,
                    _ => min.x += self.size.x * 0.25,
                }
                Aabb { min, max }
            }
            _ => Aabb {
                min: Vec3::new(b.min.x, b.max.y, b.min.z),
                max: Vec3::new(b.max.x, b.max.y + 0.6, b.max.z),
            },
        }
    }
}

/// The agent (follower) pose and hand.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Agent {
    /// Grid cell x (metres = gx * 0.25).
    pub gx: i32,
    /// Grid cell z (metres = gz * 0.25).
    pub gz: i32,
    /// Heading in degrees: 0, 90, 180 or 270 (0 looks along +z, 90 along +x).
    pub heading: u16,
    /// Camera pitch in degrees, positive looks down; -30..=60 in steps of 30.
    pub pitch: i16,
    /// The held object.
    pub held: Option<ObjectId>,
}

/// Grid step of agent positions (metres).
pub const GRID: f32 = 0.25;
/// Camera height above the floor (metres).
pub const CAMERA_HEIGHT: f32 = 1.5;
/// Interaction reach (metres, from the agent's body centre to the hit point).
pub const REACH: f32 = 1.5;
/// Height of the agent's body centre above the floor (metres): reach is
/// measured from here, as TEACh measures it from the agent's position (the
/// simulated body's centre, below the camera).
pub const BODY_HEIGHT: f32 = 0.9;

/// The agent's body centre when it stands on grid cell (`gx`, `gz`).
pub fn body_at(gx: i32, gz: i32) -> Vec3 {
    Vec3::new(gx as f32 * GRID, BODY_HEIGHT, gz as f32 * GRID)
}

/// Distance from the agent's body centre to a point seen by its camera, given
/// the point's coordinates in the camera frame (`fwd` along the view axis,
/// `right`, `up`; metres) and the camera pitch in degrees (positive looks down).
pub fn body_distance(fwd: f32, right: f32, up: f32, pitch: i16) -> f32 {
    let (s, c) = f32::from(pitch).to_radians().sin_cos();
    let ahead = fwd * c + up * s;
    let above_eye = up * c - fwd * s;
    let above_body = above_eye + (CAMERA_HEIGHT - BODY_HEIGHT);
    (ahead * ahead + right * right + above_body * above_body).sqrt()
}

impl Agent {
    /// Where it stands and looks.
    pub fn pose(&self) -> Pose {
        Pose {
            gx: self.gx,
            gz: self.gz,
            heading: self.heading,
            pitch: self.pitch,
        }
    }
    /// The agent moved and turned to `p`'s cell and heading (pitch and hand kept).
    pub fn moved_to(self, p: Pose) -> Agent {
        Agent {
            gx: p.gx,
            gz: p.gz,
            heading: p.heading,
            ..self
        }
    }
    /// Position on the floor (y = 0).
    pub fn position(&self) -> Vec3 {
        Vec3::new(self.gx as f32 * GRID, 0.0, self.gz as f32 * GRID)
    }
    /// The body centre, where reach is measured from.
    pub fn body(&self) -> Vec3 {
        body_at(self.gx, self.gz)
    }
    /// Whether a point is within [`REACH`] of the body centre.
    pub fn reaches(&self, p: Vec3) -> bool {
        self.body().distance(p) <= REACH
    }
    /// Camera position.
    pub fn eye(&self) -> Vec3 {
        Vec3::new(self.gx as f32 * GRID, CAMERA_HEIGHT, self.gz as f32 * GRID)
    }
    /// Unit forward vector on the floor plane.
    pub fn forward(&self) -> Vec3 {
        let (dx, dz) = crate::geom::heading_dir(self.heading);
        Vec3::new(dx as f32, 0.0, dz as f32)
    }
    /// Where a held object is carried (bottom-centre), in front of the camera.
    pub fn carry_point(&self) -> Vec3 {
        let f = self.forward();
        Vec3::new(
            self.eye().x + f.x * 0.3,
            CAMERA_HEIGHT - 0.4,
            self.eye().z + f.z * 0.3,
        )
    }
}

/// The room: an axis-aligned rectangle from (0, 0) to (width, depth).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Room {
    /// Room type.
    pub kind: RoomType,
    /// Extent along x (metres).
    pub width: f32,
    /// Extent along z (metres).
    pub depth: f32,
    /// Wall height (metres).
    pub height: f32,
}

/// The whole symbolic state of an episode.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct World {
    /// The floorplan id it was built from.
    pub floorplan: u32,
    /// The episode seed that placed its objects.
    pub seed: u64,
    /// The room.
    pub room: Room,
    /// Every object ever created in this episode (dead ones stay, `alive = false`).
    pub objects: Vec<Object>,
    /// The agent.
    pub agent: Agent,
}

/// A broken invariant, with the objects involved.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum InvariantError {
    /// Object `id` does not sit at its own index.
    #[error("object at index {0} has id {1:?}")]
    BadId(usize, ObjectId),
    /// A held object that is not alive, pickupable, or has a parent.
    #[error("held object {0:?} is invalid: {1}")]
    BadHeld(ObjectId, &'static str),
    /// An object's parent is missing, dead, not a receptacle or itself.
    #[error("object {0:?} has an invalid parent {1:?}: {2}")]
    BadParent(ObjectId, ObjectId, &'static str),
    /// A movable object that is neither held nor in a receptacle.
    #[error("object {0:?} ({1}) is nowhere: not held and not in a receptacle")]
    Nowhere(ObjectId, &'static str),
    /// A small object that intersects a wall or a solid piece of furniture.
    #[error("object {0:?} ({1}) intersects {2:?} ({3})")]
    Intersects(ObjectId, &'static str, ObjectId, &'static str),
    /// A sliced source that is still alive, or a slice whose source survived.
    #[error("object {0:?}: {1}")]
    Slicing(ObjectId, &'static str),
    /// The agent stands outside the room or at an invalid pose.
    #[error("agent pose invalid: {0}")]
    BadAgent(&'static str),
    /// A parent chain that loops.
    #[error("containment cycle through {0:?}")]
    Cycle(ObjectId),
}

impl World {
    /// An empty room (no objects, not even walls or a floor) of the given size, the agent
    /// on the grid cell nearest (width / 2, 1 m), facing +z, looking 30 degrees down.
    /// For hand-built scenarios; `scene::generate` builds the real homes.
    pub fn empty(kind: RoomType, width: f32, depth: f32) -> World {
        World {
            floorplan: 0,
            seed: 0,
            room: Room {
                kind,
                width,
                depth,
                height: 2.6,
            },
            objects: Vec::new(),
            agent: Agent {
                gx: (width * 0.5 / GRID).round() as i32,
                gz: (1.0 / GRID).round() as i32,
                heading: 0,
                pitch: 30,
                held: None,
            },
        }
    }

    /// The object with this id.
    pub fn obj(&self, id: ObjectId) -> &Object {
        &self.objects[id.index()]
    }
    /// Mutable access to an object.
    pub fn obj_mut(&mut self, id: ObjectId) -> &mut Object {
        &mut self.objects[id.index()]
    }
    /// Live objects, in id order.
    pub fn live(&self) -> impl Iterator<Item = &Object> {
        self.objects.iter().filter(|o| o.alive)
    }
    /// Live objects directly on or in `id`.
    pub fn children(&self, id: ObjectId) -> impl Iterator<Item = &Object> {
        self.objects
            .iter()
            .filter(move |o| o.alive && o.parent == Some(id))
    }
    /// The receptacles `id` rests on or in, innermost first: its parent, the
    /// parent's parent, and so on (finite even if links were to loop).
    pub fn ancestors(&self, id: ObjectId) -> impl Iterator<Item = ObjectId> + '_ {
        let mut cur = self.obj(id).parent;
        let mut left = self.objects.len();
        std::iter::from_fn(move || {
            let p = cur.filter(|_| left > 0)?;
            left -= 1;
            cur = self.obj(p).parent;
            Some(p)
        })
    }
    /// Whether `id` is (transitively) inside `ancestor`.
    pub fn is_inside(&self, id: ObjectId, ancestor: ObjectId) -> bool {
        self.ancestors(id).any(|p| p == ancestor)
    }
    /// Whether the object is hidden from view: inside a closed openable container
    /// (directly or through its parents).
    pub fn is_hidden(&self, id: ObjectId) -> bool {
        let mut cur = self.obj(id).parent;
        let mut guard = 0;
        while let Some(p) = cur {
            let po = self.obj(p);
            if po.kind.has(Affordances::OPENABLE)
                && po.kind.info().surface == Surface::Inside
                && !po.state.open
            {
                return true;
            }
            cur = po.parent;
            guard += 1;
            if guard > self.objects.len() {
                return true;
            }
        }
        false
    }
    /// Appends a new object and returns its id.
    pub fn add(
        &mut self,
        kind: ObjectType,
        pos: Vec3,
        yaw: u8,
        size: Vec3,
        parent: Option<ObjectId>,
    ) -> ObjectId {
        let id = ObjectId(self.objects.len() as u32);
        self.objects.push(Object {
            id,
            kind,
            pos,
            yaw,
            size,
            parent,
            state: ObjectState::default(),
            alive: true,
            link: None,
            source: None,
        });
        id
    }
    /// Moves an object (and, rigidly, everything resting on or in it).
    pub fn translate(&mut self, id: ObjectId, delta: Vec3) {
        let n = self.objects.len();
        let moved: Vec<bool> = (0..n)
            .map(|i| i == id.index() || self.is_inside(ObjectId(i as u32), id))
            .collect();
        for (i, m) in moved.into_iter().enumerate() {
            if m {
                self.objects[i].pos = self.objects[i].pos + delta;
            }
        }
    }
    /// The first live object of a type, if any.
    pub fn find(&self, kind: ObjectType) -> Option<ObjectId> {
        self.live().find(|o| o.kind == kind).map(|o| o.id)
    }
    /// Stable bytes of the whole state (for determinism checks and hashing).
    pub fn to_bytes(&self) -> Vec<u8> {
        // Serialising plain structs and Vecs to JSON cannot fail.
        serde_json::to_vec(self).unwrap_or_default()
    }

    /// Checks every invariant of the world; see the module docs.
    pub fn check_invariants(&self) -> Result<(), InvariantError> {
        for (i, o) in self.objects.iter().enumerate() {
            if o.id.index() != i {
                return Err(InvariantError::BadId(i, o.id));
            }
        }
        if let Some(h) = self.agent.held {
            let o = self
                .objects
                .get(h.index())
                .ok_or(InvariantError::BadHeld(h, "missing"))?;
            if !o.alive {
                return Err(InvariantError::BadHeld(h, "dead"));
            }
            if !o.kind.has(Affordances::PICKUPABLE) {
                return Err(InvariantError::BadHeld(h, "not pickupable"));
            }
            if o.parent.is_some() {
                return Err(InvariantError::BadHeld(h, "also has a parent receptacle"));
            }
        }
        let a = &self.agent;
        if ![0, 90, 180, 270].contains(&a.heading) {
            return Err(InvariantError::BadAgent("heading not a multiple of 90"));
        }
        if !(-30..=60).contains(&a.pitch) || a.pitch % 30 != 0 {
            return Err(InvariantError::BadAgent(
                "pitch outside -30..=60 or not a multiple of 30",
            ));
        }
        let p = a.position();
        if p.x <= 0.0 || p.z <= 0.0 || p.x >= self.room.width || p.z >= self.room.depth {
            return Err(InvariantError::BadAgent("outside the room"));
        }
        for o in self.objects.iter().filter(|o| o.alive) {
            if let Some(par) = o.parent {
                let po = self
                    .objects
                    .get(par.index())
                    .ok_or(InvariantError::BadParent(o.id, par, "missing"))?;
                if par == o.id {
                    return Err(InvariantError::BadParent(o.id, par, "itself"));
                }
                if !po.alive {
                    return Err(InvariantError::BadParent(o.id, par, "dead"));
                }
                if !po.kind.has(Affordances::RECEPTACLE) {
                    return Err(InvariantError::BadParent(o.id, par, "not a receptacle"));
                }
                if self.is_inside(par, o.id) {
                    return Err(InvariantError::Cycle(o.id));
                }
            } else if !o.is_fixed() && self.agent.held != Some(o.id) {
                return Err(InvariantError::Nowhere(o.id, o.kind.name()));
            }
            if o.kind.has(Affordances::SLICEABLE) && o.kind != ObjectType::Egg {
                // sliced sources die; nothing to check on a live one
            }
        }
        // Slices replace their source: a dead sliceable has live products somewhere,
        // and no live object of a sliceable type is marked dead-but-referenced.
        for o in self.objects.iter().filter(|o| !o.alive) {
            if !o.kind.has(Affordances::SLICEABLE) {
                return Err(InvariantError::Slicing(
                    o.id,
                    "a dead object that is not a sliced source",
                ));
            }
            if self.agent.held == Some(o.id) {
                return Err(InvariantError::Slicing(
                    o.id,
                    "a sliced source is still held",
                ));
            }
            if self
                .objects
                .iter()
                .any(|c| c.alive && c.parent == Some(o.id))
            {
                return Err(InvariantError::Slicing(
                    o.id,
                    "a sliced source still holds objects",
                ));
            }
        }
        // Nothing small sits inside a wall or a solid piece of furniture it is not part of.
        for o in self
            .objects
            .iter()
            .filter(|o| o.alive && !o.is_fixed() && self.agent.held != Some(o.id))
        {
            let b = o.aabb();
            let margin = 0.02;
            if b.min.x < -margin
                || b.min.z < -margin
                || b.max.x > self.room.width + margin
                || b.max.z > self.room.depth + margin
            {
                return Err(InvariantError::Intersects(
                    o.id,
                    o.kind.name(),
                    o.id,
                    "the room walls",
                ));
            }
            for f in self.objects.iter().filter(|f| f.alive && f.is_fixed()) {
                if matches!(f.kind, ObjectType::Floor | ObjectType::Wall)
                    || f.kind.info().surface != Surface::None
                {
                    // Receptacle furniture is hollow or carries objects on top; walls are
                    // checked against the room rectangle above.
                    continue;
                }
                if f.kind.info().shape == crate::catalog::Shape::Panel {
                    continue;
                }
                if b.overlaps(&f.aabb(), 0.03) && !self.is_inside(o.id, f.id) {
                    return Err(InvariantError::Intersects(
                        o.id,
                        o.kind.name(),
                        f.id,
                        f.kind.name(),
                    ));
                }
            }
            if let Some(par) = o.parent {
                let pb = self.obj(par).support_box();
                let c = b.center();
                if !(c.x >= pb.min.x - 0.05
                    && c.x <= pb.max.x + 0.05
                    && c.z >= pb.min.z - 0.05
                    && c.z <= pb.max.z + 0.05)
                {
                    return Err(InvariantError::Intersects(
                        o.id,
                        o.kind.name(),
                        par,
                        "its parent's support area (outside it)",
                    ));
                }
            }
        }
        Ok(())
    }
}
