//! Layout helpers shared by the room builders: wall sides, a furniture
//! [`Builder`] that refuses overlapping pieces, and the validity checks
//! (connected navigable floor, every interactive piece reachable).
//!
//! Conventions: the room spans `[0, width] x [0, depth]`; the four `Wall`
//! objects stand just outside it so they take no floor. A piece "against a
//! wall" has its back on that wall and its front facing into the room, which
//! fixes its yaw (see the module docs of [`crate::scene`]).

use crate::catalog::{Affordances, ObjectType};
use crate::geom::{Aabb, Vec3};
use crate::physics::NavGrid;
use crate::world::RoomType;
use crate::world::{Agent, ObjectId, Room, World, GRID};
use rand::Rng;
use rand_chacha::ChaCha8Rng;

/// Wall height (metres).
pub const WALL_HEIGHT: f32 = 2.6;
/// Wall thickness (metres).
pub const WALL_THICKNESS: f32 = 0.1;

/// One of the four walls.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Side {
    /// The wall at z = 0 (pieces against it face +z).
    South,
    /// The wall at z = depth (pieces face -z).
    North,
    /// The wall at x = 0 (pieces face +x).
    West,
    /// The wall at x = width (pieces face -x).
    East,
}

impl Side {
    /// All four sides.
    pub const ALL: [Side; 4] = [Side::South, Side::North, Side::West, Side::East];

    /// The yaw of a piece standing against this wall, facing into the room.
    pub fn yaw(self) -> u8 {
        match self {
            Side::North => 0,
            Side::East => 1,
            Side::South => 2,
            Side::West => 3,
        }
    }
    /// The wall opposite.
    pub fn opposite(self) -> Side {
        match self {
            Side::South => Side::North,
            Side::North => Side::South,
            Side::West => Side::East,
            Side::East => Side::West,
        }
    }
    /// The two walls meeting this one: the one at t = 0, then the one at t = len.
    pub fn adjacent(self) -> [Side; 2] {
        match self {
            Side::South | Side::North => [Side::West, Side::East],
            Side::West | Side::East => [Side::South, Side::North],
        }
    }
    /// Whether the wall runs along x (its coordinate t is x).
    pub fn along_x(self) -> bool {
        matches!(self, Side::South | Side::North)
    }
    /// Whether this wall lies at t = 0 of the walls meeting it (South and West do).
    pub fn at_start(self) -> bool {
        matches!(self, Side::South | Side::West)
    }
}

/// The yaw of a piece whose front faces the unit direction (dx, dz).
pub fn yaw_facing(dx: f32, dz: f32) -> u8 {
    if dx.abs() > dz.abs() {
        if dx > 0.0 {
            3
        } else {
            1
        }
    } else if dz > 0.0 {
        2
    } else {
        0
    }
}

/// The box of a piece against `side`: centred at `t` along the wall, `along`
/// wide, `depth` deep with its back `off` metres from the wall, from height
/// `y0` to `y0 + h`.
#[allow(clippy::too_many_arguments)]
pub fn wall_box(
    room: &Room,
    side: Side,
    t: f32,
    along: f32,
    depth: f32,
    y0: f32,
    h: f32,
    off: f32,
) -> Aabb {
    let (w, d) = (room.width, room.depth);
    let (x0, x1, z0, z1) = match side {
        Side::South => (t - along / 2.0, t + along / 2.0, off, off + depth),
        Side::North => (t - along / 2.0, t + along / 2.0, d - off - depth, d - off),
        Side::West => (off, off + depth, t - along / 2.0, t + along / 2.0),
        Side::East => (w - off - depth, w - off, t - along / 2.0, t + along / 2.0),
    };
    Aabb {
        min: Vec3::new(x0, y0, z0),
        max: Vec3::new(x1, y0 + h, z1),
    }
}

/// A box from its footprint corners and vertical extent.
pub fn boxed(x0: f32, z0: f32, x1: f32, z1: f32, y0: f32, h: f32) -> Aabb {
    Aabb {
        min: Vec3::new(x0.min(x1), y0, z0.min(z1)),
        max: Vec3::new(x0.max(x1), y0 + h, z0.max(z1)),
    }
}

/// Builds one floorplan's furniture, refusing pieces that overlap.
pub struct Builder {
    /// The world being built (furniture only).
    pub world: World,
    /// The layout generator (seeded from the floorplan id and the attempt).
    pub rng: ChaCha8Rng,
    /// For each object, the piece it is set into (a basin's sink, a drawer's dresser).
    pub hosts: Vec<Option<ObjectId>>,
    solid: Vec<Aabb>,
}

impl Builder {
    /// An empty room with floor and walls.
    pub fn new(kind: RoomType, floorplan: u32, width: f32, depth: f32, rng: ChaCha8Rng) -> Builder {
        let room = Room {
            kind,
            width,
            depth,
            height: WALL_HEIGHT,
        };
        let world = World {
            floorplan,
            seed: 0,
            room,
            objects: Vec::new(),
            agent: Agent {
                gx: 1,
                gz: 1,
                heading: 0,
                pitch: 30,
                held: None,
            },
        };
        let mut b = Builder {
            world,
            rng,
            hosts: Vec::new(),
            solid: Vec::new(),
        };
        b.put(
            ObjectType::Floor,
            boxed(0.0, 0.0, width, depth, -0.01, 0.01),
            0,
            false,
            None,
        );
        let t = WALL_THICKNESS;
        let h = WALL_HEIGHT;
        b.put(
            ObjectType::Wall,
            boxed(-t, -t, width + t, 0.0, 0.0, h),
            2,
            false,
            None,
        );
        b.put(
            ObjectType::Wall,
            boxed(-t, depth, width + t, depth + t, 0.0, h),
            0,
            false,
            None,
        );
        b.put(
            ObjectType::Wall,
            boxed(-t, 0.0, 0.0, depth, 0.0, h),
            3,
            false,
            None,
        );
        b.put(
            ObjectType::Wall,
            boxed(width, 0.0, width + t, depth, 0.0, h),
            1,
            false,
            None,
        );
        b
    }

    /// The room.
    pub fn room(&self) -> Room {
        self.world.room
    }
    /// The length of a wall.
    pub fn wall_len(&self, side: Side) -> f32 {
        if side.along_x() {
            self.world.room.width
        } else {
            self.world.room.depth
        }
    }
    /// A uniform float in `[a, b)` (or `a` when the range is empty).
    pub fn uniform(&mut self, a: f32, b: f32) -> f32 {
        if b > a {
            self.rng.random_range(a..b)
        } else {
            a
        }
    }
    /// True with probability `p`.
    pub fn chance(&mut self, p: f64) -> bool {
        self.rng.random_bool(p.clamp(0.0, 1.0))
    }
    /// A random wall.
    pub fn side(&mut self) -> Side {
        Side::ALL[self.rng.random_range(0..4)]
    }

    /// Whether `b` lies in the room and overlaps no solid piece (with `margin`).
    pub fn is_free(&self, b: &Aabb, margin: f32) -> bool {
        let r = self.world.room;
        if b.min.x < -1e-4
            || b.min.z < -1e-4
            || b.max.x > r.width + 1e-4
            || b.max.z > r.depth + 1e-4
        {
            return false;
        }
        !self.solid.iter().any(|s| s.overlaps(b, 0.002 - margin))
    }

    /// Adds a piece occupying `b`; `solid` pieces block later ones.
    pub fn put(
        &mut self,
        kind: ObjectType,
        b: Aabb,
        yaw: u8,
        solid: bool,
        host: Option<ObjectId>,
    ) -> ObjectId {
        let size = b.max - b.min;
        let pos = Vec3::new(
            (b.min.x + b.max.x) * 0.5,
            b.min.y,
            (b.min.z + b.max.z) * 0.5,
        );
        let id = self.world.add(kind, pos, yaw, size, None);
        self.hosts.push(host);
        if solid {
            self.solid.push(b);
        }
        id
    }

    /// Keeps later pieces out of `b` (the space of a piece and its fittings).
    pub fn reserve(&mut self, b: Aabb) {
        self.solid.push(b);
    }

    /// Adds a piece at `b` if it is free; `None` otherwise.
    pub fn try_put(&mut self, kind: ObjectType, b: Aabb, yaw: u8, margin: f32) -> Option<ObjectId> {
        if self.is_free(&b, margin) {
            Some(self.put(kind, b, yaw, true, None))
        } else {
            None
        }
    }

    /// Tries random spots against the given walls for a piece `along` x `depth` x `h`
    /// at height `y0`; returns the piece and its wall.
    #[allow(clippy::too_many_arguments)]
    pub fn on_wall(
        &mut self,
        kind: ObjectType,
        sides: &[Side],
        along: f32,
        depth: f32,
        y0: f32,
        h: f32,
        margin: f32,
        tries: usize,
    ) -> Option<(ObjectId, Side)> {
        if sides.is_empty() {
            return None;
        }
        for _ in 0..tries {
            let side = sides[self.rng.random_range(0..sides.len())];
            let len = self.wall_len(side);
            if len < along {
                continue;
            }
            let t = self.uniform(along / 2.0, len - along / 2.0);
            let b = wall_box(&self.room(), side, t, along, depth, y0, h, 0.0);
            if let Some(id) = self.try_put(kind, b, side.yaw(), margin) {
                return Some((id, side));
            }
        }
        None
    }

    /// Tries random free-standing spots (footprint `sx` x `sz`, keeping `clear` metres
    /// from the walls) for a piece facing `yaw`.
    #[allow(clippy::too_many_arguments)]
    pub fn on_floor(
        &mut self,
        kind: ObjectType,
        sx: f32,
        sz: f32,
        h: f32,
        yaw: u8,
        clear: f32,
        margin: f32,
        tries: usize,
    ) -> Option<ObjectId> {
        let r = self.room();
        for _ in 0..tries {
            let cx = self.uniform(clear + sx / 2.0, r.width - clear - sx / 2.0);
            let cz = self.uniform(clear + sz / 2.0, r.depth - clear - sz / 2.0);
            let b = boxed(
                cx - sx / 2.0,
                cz - sz / 2.0,
                cx + sx / 2.0,
                cz + sz / 2.0,
                0.0,
                h,
            );
            if let Some(id) = self.try_put(kind, b, yaw, margin) {
                return Some(id);
            }
        }
        None
    }

    /// Puts a wall panel (painting, window, mirror) somewhere free on the walls.
    pub fn panel(
        &mut self,
        kind: ObjectType,
        along: f32,
        y0: f32,
        h: f32,
        tries: usize,
    ) -> Option<(ObjectId, Side)> {
        let sides = Side::ALL;
        self.on_wall(kind, &sides, along, 0.03, y0, h, 0.05, tries)
    }
}

/// The front face of a piece as a horizontal segment: two (x, z) end points.
pub fn front_face(o: &crate::world::Object) -> ([f32; 2], [f32; 2]) {
    let b = o.aabb();
    match o.yaw % 4 {
        0 => ([b.min.x, b.min.z], [b.max.x, b.min.z]),
        1 => ([b.min.x, b.min.z], [b.min.x, b.max.z]),
        2 => ([b.min.x, b.max.z], [b.max.x, b.max.z]),
        _ => ([b.max.x, b.min.z], [b.max.x, b.max.z]),
    }
}

/// Horizontal distance from point `p` to the segment `a`-`b`.
pub fn dist_to_segment(p: [f32; 2], a: [f32; 2], b: [f32; 2]) -> f32 {
    let (dx, dz) = (b[0] - a[0], b[1] - a[1]);
    let l2 = dx * dx + dz * dz;
    let t = if l2 > 0.0 {
        (((p[0] - a[0]) * dx + (p[1] - a[1]) * dz) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let (qx, qz) = (a[0] + t * dx, a[1] + t * dz);
    ((p[0] - qx).powi(2) + (p[1] - qz).powi(2)).sqrt()
}

/// Whether the agent must be able to walk up to this kind of fixture.
pub fn needs_access(kind: ObjectType) -> bool {
    let i = kind.info();
    i.fixed
        && !matches!(
            kind,
            ObjectType::Floor
                | ObjectType::Wall
                | ObjectType::ShowerHead
                | ObjectType::Blinds
                | ObjectType::LightSwitch
        )
        && (i.affordances.has(Affordances::RECEPTACLE)
            || i.affordances.has(Affordances::OPENABLE)
            || i.affordances.has(Affordances::TOGGLEABLE))
}

/// The free cells of a grid, in row-major order.
pub fn free_cells(grid: &NavGrid) -> Vec<(i32, i32)> {
    let mut v = Vec::new();
    for gz in 0..grid.nz {
        for gx in 0..grid.nx {
            if grid.is_free(gx, gz) {
                v.push((gx, gz));
            }
        }
    }
    v
}

/// Whether the free cells form one 4-connected region.
pub fn connected(grid: &NavGrid) -> bool {
    let cells = free_cells(grid);
    let Some(&start) = cells.first() else {
        return false;
    };
    let mut seen = vec![false; grid.free.len()];
    let idx = |gx: i32, gz: i32| (gz * grid.nx + gx) as usize;
    let mut stack = vec![start];
    seen[idx(start.0, start.1)] = true;
    let mut reached = 1;
    while let Some((gx, gz)) = stack.pop() {
        for (dx, dz) in [(1, 0), (-1, 0), (0, 1), (0, -1)] {
            let (nx, nz) = (gx + dx, gz + dz);
            if grid.is_free(nx, nz) && !seen[idx(nx, nz)] {
                seen[idx(nx, nz)] = true;
                reached += 1;
                stack.push((nx, nz));
            }
        }
    }
    reached == cells.len()
}

/// The distance from the nearest free cell to the front face of `o`.
pub fn access_distance(o: &crate::world::Object, cells: &[(i32, i32)]) -> f32 {
    let (a, b) = front_face(o);
    cells
        .iter()
        .map(|&(gx, gz)| dist_to_segment([gx as f32 * GRID, gz as f32 * GRID], a, b))
        .fold(f32::INFINITY, f32::min)
}

/// Why a layout was rejected, if it was.
pub fn validate(world: &World, grid: &NavGrid) -> Result<(), String> {
    let cells = free_cells(grid);
    let total = (grid.nx * grid.nz) as usize;
    if cells.len() < 20 || cells.len() * 4 < total {
        return Err(format!("only {} of {} cells free", cells.len(), total));
    }
    if !connected(grid) {
        return Err("free floor is not connected".into());
    }
    for o in world.live().filter(|o| needs_access(o.kind)) {
        let d = access_distance(o, &cells);
        if d > 1.0 {
            return Err(format!(
                "{} {:?} unreachable ({d:.2} m)",
                o.kind.name(),
                o.id
            ));
        }
    }
    Ok(())
}

/// Rounds a length to 5 cm.
pub fn round5(x: f32) -> f32 {
    (x * 20.0).round() / 20.0
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn wall_pieces_face_into_the_room() {
        let b = Builder::new(RoomType::Kitchen, 1, 4.0, 5.0, ChaCha8Rng::seed_from_u64(0));
        let r = b.room();
        let s = wall_box(&r, Side::South, 2.0, 1.0, 0.6, 0.0, 0.9, 0.0);
        assert_eq!((s.min.z, s.max.z), (0.0, 0.6));
        let e = wall_box(&r, Side::East, 2.0, 1.0, 0.6, 0.0, 0.9, 0.0);
        assert!((e.max.x - 4.0).abs() < 1e-6 && (e.min.x - 3.4).abs() < 1e-6);
        assert_eq!(Side::South.yaw(), 2);
        assert_eq!(Side::North.yaw(), 0);
        assert_eq!(Side::West.yaw(), 3);
        assert_eq!(Side::East.yaw(), 1);
        assert_eq!(yaw_facing(0.0, 1.0), 2);
        assert_eq!(yaw_facing(-1.0, 0.0), 1);
    }

    #[test]
    fn segment_distance() {
        assert!((dist_to_segment([0.0, 1.0], [-1.0, 0.0], [1.0, 0.0]) - 1.0).abs() < 1e-6);
        assert!((dist_to_segment([2.0, 0.0], [-1.0, 0.0], [1.0, 0.0]) - 1.0).abs() < 1e-6);
    }

    #[test]
    fn builder_refuses_overlaps() {
        let mut b = Builder::new(
            RoomType::Bedroom,
            301,
            4.0,
            4.0,
            ChaCha8Rng::seed_from_u64(0),
        );
        let a = boxed(1.0, 1.0, 2.0, 2.0, 0.0, 0.5);
        assert!(b.try_put(ObjectType::Ottoman, a, 0, 0.0).is_some());
        assert!(b
            .try_put(
                ObjectType::Ottoman,
                boxed(1.5, 1.5, 2.5, 2.5, 0.0, 0.5),
                0,
                0.0
            )
            .is_none());
        // touching is fine, stacking above is fine
        assert!(b
            .try_put(
                ObjectType::Ottoman,
                boxed(2.0, 1.0, 3.0, 2.0, 0.0, 0.5),
                0,
                0.0
            )
            .is_some());
        assert!(b
            .try_put(
                ObjectType::Shelf,
                boxed(1.0, 1.0, 2.0, 2.0, 1.0, 0.05),
                0,
                0.0
            )
            .is_some());
        assert!(b
            .try_put(
                ObjectType::Ottoman,
                boxed(3.5, 3.5, 4.5, 4.5, 0.0, 0.5),
                0,
                0.0
            )
            .is_none());
    }
}
