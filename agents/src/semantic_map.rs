//! The allocentric semantic map (JARVIS / FILM): 240 x 240 cells of 5 cm (12 m x
//! 12 m) centred on the agent's start pose, with one layer per object class plus
//! obstacle, explored, floor, visited, collision and false-detection layers.
//!
//! Frames come in as per-pixel depth and class (from [`crate::perception`]) with the
//! agent's pose, which the agent integrates from its own successful actions
//! ([`Pose::after`]); the map never sees the world. Each sampled pixel becomes a 3D
//! point (pinhole camera at 1.5 m, FOV 90, pitch positive down), projected along
//! the height axis into the 2D layers: points near the floor are floor, points in
//! the agent's height band that belong to fixed things are obstacles, and every
//! point of a class marks that class's layer.
//!
//! Invariants: `blocked[c]` counts the obstacle and collision cells within the
//! agent radius of `c` (kept incrementally, so traversability is O(1)); `version`
//! changes exactly when some cell's traversability may have changed.

use hearth_env::catalog::{Affordances, ObjectType};

/// Default map side in cells (JARVIS: 240).
pub const MAP_SIZE: usize = 240;
/// Cell side in metres.
pub const CELL: f32 = 0.05;
/// Cells per 0.25 m motion step.
pub const STEP_CELLS: i32 = 5;
/// Camera height above the floor (metres).
pub const EYE_HEIGHT: f32 = 1.5;
/// Field of view (degrees, horizontal and vertical).
pub const FOV_DEG: f32 = 90.0;
/// Points below this height are floor.
const FLOOR_MAX: f32 = 0.08;
/// Points above this height are above the agent (no obstacle).
const AGENT_TOP: f32 = 1.8;
/// Agent radius in cells (squared, exclusive) used to dilate obstacles.
const RADIUS2: i32 = 16;
/// The thin dilation (squared cells, exclusive).
const THIN_RADIUS2: i32 = 5;
/// Depth range used for mapping (metres).
const MIN_DEPTH: f32 = 0.5;
const MAX_DEPTH: f32 = 6.0;

/// The agent's pose in the map frame: lattice offsets from the start (0.25 m
/// steps), heading in degrees relative to the start heading (0 = map +z, 90 = map
/// +x) and camera pitch in degrees (positive looks down). The core's one pose
/// type; JARVIS integrates its own actions with [`Pose::after`].
pub use hearth_env::geom::Pose;

/// (dx, dz) of a heading in lattice steps.
pub fn heading_dir(h: u16) -> (i32, i32) {
    hearth_env::geom::heading_dir(h)
}

/// Camera basis (forward, right, up) of a pose in the map frame.
pub fn basis(pose: &Pose) -> ([f32; 3], [f32; 3], [f32; 3]) {
    let (y, p) = (
        (pose.heading as f32).to_radians(),
        (pose.pitch as f32).to_radians(),
    );
    let f = [y.sin() * p.cos(), -p.sin(), y.cos() * p.cos()];
    let r = [y.cos(), 0.0, -y.sin()];
    // up = f x r
    let u = [
        f[1] * r[2] - f[2] * r[1],
        f[2] * r[0] - f[0] * r[2],
        f[0] * r[1] - f[1] * r[0],
    ];
    (f, r, u)
}

/// A picture of the map ([`SemanticMap::image`]): `width` x `height` RGB pixels, row-major.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct MapImage {
    /// Pixels per row.
    pub width: usize,
    /// Rows.
    pub height: usize,
    /// `height * width * 3` bytes.
    pub rgb: Vec<u8>,
}

/// The map. Cells are indexed `z * size + x`.
#[derive(Clone, Debug)]
pub struct SemanticMap {
    size: usize,
    obstacle: Vec<bool>,
    blocked: Vec<u16>,
    blocked_thin: Vec<u16>,
    explored: Vec<bool>,
    floor: Vec<bool>,
    visited: Vec<bool>,
    collision: Vec<bool>,
    classes: Vec<Option<Vec<u8>>>,
    false_det: Vec<Option<Vec<bool>>>,
    version: u64,
}

impl SemanticMap {
    /// An empty map of `size` x `size` cells.
    pub fn new(size: usize) -> SemanticMap {
        let n = size * size;
        SemanticMap {
            size,
            obstacle: vec![false; n],
            blocked: vec![0; n],
            blocked_thin: vec![0; n],
            explored: vec![false; n],
            floor: vec![false; n],
            visited: vec![false; n],
            collision: vec![false; n],
            classes: vec![None; ObjectType::ALL.len()],
            false_det: vec![None; ObjectType::ALL.len()],
            version: 0,
        }
    }
    /// Side in cells.
    pub fn size(&self) -> usize {
        self.size
    }
    /// Changes whenever traversability may have changed.
    pub fn version(&self) -> u64 {
        self.version
    }
    /// The cell of the start pose.
    pub fn origin(&self) -> i32 {
        (self.size / 2) as i32
    }
    /// The cell (x, z) of a pose's lattice point.
    pub fn pose_cell(&self, p: &Pose) -> (i32, i32) {
        (
            self.origin() + p.gx * STEP_CELLS,
            self.origin() + p.gz * STEP_CELLS,
        )
    }
    /// Index of cell (x, z) if inside the map.
    pub fn idx(&self, x: i32, z: i32) -> Option<usize> {
        let s = self.size as i32;
        (x >= 0 && z >= 0 && x < s && z < s).then(|| z as usize * self.size + x as usize)
    }
    /// The cell of a map-frame point (metres from the start position).
    pub fn cell_of(&self, x: f32, z: f32) -> (i32, i32) {
        (
            self.origin() + (x / CELL).round() as i32,
            self.origin() + (z / CELL).round() as i32,
        )
    }
    /// Whether an obstacle was seen in the cell.
    pub fn is_obstacle(&self, i: usize) -> bool {
        self.obstacle[i]
    }
    /// Whether the cell was observed at all.
    pub fn is_explored(&self, i: usize) -> bool {
        self.explored[i]
    }
    /// Whether floor was seen in the cell.
    pub fn is_floor(&self, i: usize) -> bool {
        self.floor[i]
    }
    /// Whether a collision was recorded in the cell.
    pub fn is_collision(&self, i: usize) -> bool {
        self.collision[i]
    }
    /// Whether the agent's centre may stand in cell `i` (unknown cells are optimistic).
    pub fn traversable(&self, i: usize) -> bool {
        self.visited[i] || self.blocked[i] == 0
    }
    /// Traversability with obstacles dilated by only 0.1 m (a fallback where the full
    /// agent radius closes a passage that quantisation made look narrower).
    pub fn traversable_thin(&self, i: usize) -> bool {
        self.visited[i] || self.blocked_thin[i] == 0
    }
    /// Traversability of cell (x, z); outside the map is not traversable.
    pub fn traversable_at(&self, x: i32, z: i32) -> bool {
        self.idx(x, z).is_some_and(|i| self.traversable(i))
    }

    fn stamp(&mut self, x: i32, z: i32) {
        for dz in -4..=4 {
            for dx in -4..=4 {
                if dx * dx + dz * dz < RADIUS2 {
                    if let Some(j) = self.idx(x + dx, z + dz) {
                        self.blocked[j] = self.blocked[j].saturating_add(1);
                        if dx * dx + dz * dz < THIN_RADIUS2 {
                            self.blocked_thin[j] = self.blocked_thin[j].saturating_add(1);
                        }
                    }
                }
            }
        }
        self.version += 1;
    }

    /// Sets an obstacle in cell (x, z).
    pub fn set_obstacle(&mut self, x: i32, z: i32) {
        if let Some(i) = self.idx(x, z) {
            if !self.obstacle[i] && !self.visited[i] {
                self.obstacle[i] = true;
                self.explored[i] = true;
                self.stamp(x, z);
            }
        }
    }

    /// Records that the agent stood at pose `p` (its lattice point and body are free).
    pub fn mark_visited(&mut self, p: &Pose) {
        let (x, z) = self.pose_cell(p);
        if let Some(i) = self.idx(x, z) {
            if !self.visited[i] {
                self.visited[i] = true;
                self.version += 1;
            }
            self.explored[i] = true;
            self.floor[i] = true;
        }
    }

    /// Records a failed move from pose `p` in lattice direction (dx, dz): the cells
    /// around the destination lattice point become collision cells.
    pub fn mark_collision(&mut self, p: &Pose, dir: (i32, i32)) {
        let (x, z) = self.pose_cell(p);
        self.mark_collision_from(x, z, dir, 1);
    }

    /// Records a failed move from cell (x, z) in lattice direction (dx, dz) as
    /// collision cells `half_width` cells either side of the destination point.
    pub fn mark_collision_from(&mut self, x: i32, z: i32, dir: (i32, i32), half_width: i32) {
        let (cx, cz) = (x + dir.0 * STEP_CELLS, z + dir.1 * STEP_CELLS);
        for d in -half_width..=half_width {
            let (tx, tz) = (cx + d * dir.1.abs(), cz + d * dir.0.abs());
            if let Some(i) = self.idx(tx, tz) {
                if !self.collision[i] {
                    self.collision[i] = true;
                    self.stamp(tx, tz);
                }
            }
        }
    }

    /// Whether class `t` was detected in cell `i` (and not marked false there).
    pub fn has_class(&self, t: ObjectType, i: usize) -> bool {
        let k = t.id() as usize;
        let on = self.classes[k].as_ref().is_some_and(|l| l[i] > 0);
        on && !self.false_det[k].as_ref().is_some_and(|l| l[i])
    }

    /// Every cell where one of `classes` was detected (not marked false).
    pub fn class_cells(&self, classes: &[ObjectType]) -> Vec<usize> {
        let mut out = Vec::new();
        for &t in classes {
            let k = t.id() as usize;
            let Some(l) = &self.classes[k] else { continue };
            let f = self.false_det[k].as_ref();
            for (i, &v) in l.iter().enumerate() {
                if v > 0 && !f.is_some_and(|f| f[i]) {
                    out.push(i);
                }
            }
        }
        out.sort_unstable();
        out.dedup();
        out
    }

    /// Records class `t` within `radius` cells of (x, z) from a told location (a
    /// TATC commander's hint), clearing earlier false marks there.
    pub fn hint_class(&mut self, t: ObjectType, x: i32, z: i32, radius: i32) {
        let n = self.size * self.size;
        let k = t.id() as usize;
        let s = self.size as i32;
        for dz in -radius..=radius {
            for dx in -radius..=radius {
                let (cx, cz) = (x + dx, z + dz);
                if dx * dx + dz * dz > radius * radius || cx < 0 || cz < 0 || cx >= s || cz >= s {
                    continue;
                }
                let i = cz as usize * self.size + cx as usize;
                self.classes[k].get_or_insert_with(|| vec![0; n])[i] = 1;
                if let Some(f) = self.false_det[k].as_mut() {
                    f[i] = false;
                }
            }
        }
        self.version += 1;
    }

    /// Marks detections of `classes` within `radius` cells of (x, z) as false.
    pub fn mark_false(&mut self, classes: &[ObjectType], x: i32, z: i32, radius: i32) {
        let n = self.size * self.size;
        for &t in classes {
            let k = t.id() as usize;
            let f = self.false_det[k].get_or_insert_with(|| vec![false; n]);
            for dz in -radius..=radius {
                for dx in -radius..=radius {
                    let (cx, cz) = (x + dx, z + dz);
                    let s = self.size as i32;
                    if dx * dx + dz * dz <= radius * radius
                        && cx >= 0
                        && cz >= 0
                        && cx < s
                        && cz < s
                    {
                        f[cz as usize * self.size + cx as usize] = true;
                    }
                }
            }
        }
    }

    /// Marks detections of `classes` in the given cells as false.
    pub fn mark_false_cells(&mut self, classes: &[ObjectType], cells: &[usize]) {
        let n = self.size * self.size;
        for &t in classes {
            let f = self.false_det[t.id() as usize].get_or_insert_with(|| vec![false; n]);
            for &i in cells {
                if i < n {
                    f[i] = true;
                }
            }
        }
    }

    /// Forgets detections of `classes` within `radius` cells of (x, z) (an object
    /// picked up there is gone); unlike false marks, new detections count again.
    pub fn clear_class(&mut self, classes: &[ObjectType], x: i32, z: i32, radius: i32) {
        for &t in classes {
            let Some(l) = self.classes[t.id() as usize].as_mut() else {
                continue;
            };
            for dz in -radius..=radius {
                for dx in -radius..=radius {
                    let (cx, cz) = (x + dx, z + dz);
                    let s = self.size as i32;
                    if cx >= 0 && cz >= 0 && cx < s && cz < s {
                        l[cz as usize * self.size + cx as usize] = 0;
                    }
                }
            }
        }
    }

    /// Projects one frame seen from pose `p` into the map, using every `stride`-th
    /// pixel in both directions. `semantic` holds `ObjectType::id() + 1` per pixel (0
    /// nothing); pixels for which `skip(i)` is true (held or excluded objects) are
    /// ignored for classes and obstacles.
    pub fn project(
        &mut self,
        p: &Pose,
        depth: &[f32],
        semantic: &[u16],
        (width, height): (usize, usize),
        stride: usize,
        skip: &dyn Fn(usize) -> bool,
    ) {
        let (f, r, u) = basis(p);
        let t = (FOV_DEG.to_radians() * 0.5).tan();
        let aspect = width as f32 / height as f32;
        let ex = p.gx as f32 * STEP_CELLS as f32 * CELL;
        let ez = p.gz as f32 * STEP_CELLS as f32 * CELL;
        let o = self.origin() as f32;
        let stride = stride.max(1);
        let n = self.size * self.size;
        for v in (stride / 2..height).step_by(stride) {
            let sy = (1.0 - 2.0 * (v as f32 + 0.5) / height as f32) * t;
            for uu in (stride / 2..width).step_by(stride) {
                let i = v * width + uu;
                let d = depth[i];
                if !(MIN_DEPTH..MAX_DEPTH).contains(&d) || skip(i) {
                    continue;
                }
                let sx = (2.0 * (uu as f32 + 0.5) / width as f32 - 1.0) * t * aspect;
                let px = ex + (f[0] + r[0] * sx + u[0] * sy) * d;
                let py = EYE_HEIGHT + (f[1] + r[1] * sx + u[1] * sy) * d;
                let pz = ez + (f[2] + r[2] * sx + u[2] * sy) * d;
                let cx = (o + px / CELL).round() as i32;
                let cz = (o + pz / CELL).round() as i32;
                let Some(c) = self.idx(cx, cz) else { continue };
                self.explored[c] = true;
                let class = semantic
                    .get(i)
                    .and_then(|&s| s.checked_sub(1))
                    .and_then(ObjectType::from_id);
                if let Some(t) = class {
                    let l = self.classes[t.id() as usize].get_or_insert_with(|| vec![0; n]);
                    l[c] = l[c].saturating_add(1);
                }
                if py < FLOOR_MAX {
                    self.floor[c] = true;
                } else if py < AGENT_TOP && !class.is_some_and(|t| t.has(Affordances::PICKUPABLE)) {
                    self.set_obstacle(cx, cz);
                }
            }
        }
    }

    /// Frontier cells: explored floor cells, traversable, next to an unexplored cell.
    pub fn frontiers(&self) -> Vec<usize> {
        let s = self.size as i32;
        let mut out = Vec::new();
        for z in 1..s - 1 {
            for x in 1..s - 1 {
                let i = (z * s + x) as usize;
                if !self.floor[i] || !self.traversable(i) {
                    continue;
                }
                let open = [(1, 0), (-1, 0), (0, 1), (0, -1)]
                    .iter()
                    .any(|(dx, dz)| !self.explored[((z + dz) * s + x + dx) as usize]);
                if open {
                    out.push(i);
                }
            }
        }
        out
    }

    /// The map as a north-up RGB picture, one pixel per cell (map +z up, +x
    /// right), cropped to what was explored with a margin: unexplored cells dark,
    /// floor light, obstacles grey, the cells the agent stood on blue, collisions
    /// red, every detected class in its catalog colour (small objects over
    /// furniture), and `pose`, when given, as a yellow square with a tick
    /// along its heading.
    pub fn image(&self, pose: Option<&Pose>) -> MapImage {
        const MARGIN: i32 = 8;
        const MIN_SIDE: i32 = 60;
        let s = self.size as i32;
        let (mut x0, mut z0, mut x1, mut z1) = (s, s, -1, -1);
        for (i, &e) in self.explored.iter().enumerate() {
            if e {
                let (x, z) = ((i % self.size) as i32, (i / self.size) as i32);
                x0 = x0.min(x);
                x1 = x1.max(x);
                z0 = z0.min(z);
                z1 = z1.max(z);
            }
        }
        if let Some((x, z)) = pose.map(|p| self.pose_cell(p)) {
            x0 = x0.min(x);
            x1 = x1.max(x);
            z0 = z0.min(z);
            z1 = z1.max(z);
        }
        if x1 < x0 {
            let o = self.origin();
            (x0, z0, x1, z1) = (o, o, o, o);
        }
        // Square, at least MIN_SIDE cells, centred on the explored box, inside the map.
        let side = ((x1 - x0).max(z1 - z0) + 1 + 2 * MARGIN).clamp(MIN_SIDE, s);
        let cx = ((x0 + x1) / 2 - side / 2).clamp(0, s - side);
        let cz = ((z0 + z1) / 2 - side / 2).clamp(0, s - side);
        let n = side as usize;
        let mut rgb = vec![0u8; n * n * 3];
        let put = |x: i32, z: i32, c: [u8; 3], rgb: &mut Vec<u8>| {
            let (u, v) = (x - cx, cz + side - 1 - z);
            if (0..side).contains(&u) && (0..side).contains(&v) {
                let k = (v as usize * n + u as usize) * 3;
                rgb[k..k + 3].copy_from_slice(&c);
            }
        };
        for z in cz..cz + side {
            for x in cx..cx + side {
                let i = (z * s + x) as usize;
                let c = if self.collision[i] {
                    [220, 60, 60]
                } else if self.visited[i] {
                    [120, 160, 230]
                } else if self.obstacle[i] {
                    [96, 96, 104]
                } else if self.floor[i] {
                    [214, 214, 206]
                } else if self.explored[i] {
                    [150, 150, 146]
                } else {
                    [28, 28, 34]
                };
                put(x, z, c, &mut rgb);
            }
        }
        let small = |t: &ObjectType| t.has(Affordances::PICKUPABLE);
        let order = ObjectType::ALL
            .iter()
            .filter(|t| !small(t))
            .chain(ObjectType::ALL.iter().filter(|t| small(t)));
        for &t in order {
            let k = t.id() as usize;
            let Some(layer) = &self.classes[k] else {
                continue;
            };
            if matches!(t, ObjectType::Floor | ObjectType::Wall) {
                continue;
            }
            for z in cz..cz + side {
                for x in cx..cx + side {
                    let i = (z * s + x) as usize;
                    if layer[i] > 0 && self.has_class(t, i) {
                        put(x, z, t.info().color, &mut rgb);
                    }
                }
            }
        }
        if let Some(p) = pose {
            let (x, z) = self.pose_cell(p);
            for dz in -2..=2 {
                for dx in -2..=2 {
                    put(x + dx, z + dz, [250, 210, 20], &mut rgb);
                }
            }
            let (hx, hz) = heading_dir(p.heading);
            for r in 3..=5 {
                put(x + hx * r, z + hz * r, [250, 210, 20], &mut rgb);
            }
        }
        MapImage {
            width: n,
            height: n,
            rgb,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use hearth_env::ActionKind;

    /// A synthetic 40 x 40 frame looking level (pitch 0) at a wall 2 m ahead whose
    /// lower half is a counter (class CounterTop) and whose floor rows are floor.
    fn synthetic(p: &Pose) -> (Vec<f32>, Vec<u16>) {
        let (w, h) = (40usize, 40usize);
        let mut depth = vec![f32::INFINITY; w * h];
        let mut sem = vec![0u16; w * h];
        let t = 1.0f32;
        for v in 0..h {
            let sy = (1.0 - 2.0 * (v as f32 + 0.5) / h as f32) * t;
            for u in 0..w {
                let i = v * w + u;
                let _ = p;
                // Level camera: a ray with vertical slope sy hits the wall plane z = 2 at
                // height 1.5 + 2 sy, the floor at distance 1.5 / -sy.
                let wall_y = EYE_HEIGHT + 2.0 * sy;
                if wall_y >= 0.0 {
                    depth[i] = 2.0;
                    if wall_y < 0.9 {
                        sem[i] = ObjectType::CounterTop.id() + 1;
                    }
                } else {
                    depth[i] = EYE_HEIGHT / -sy;
                    sem[i] = ObjectType::Floor.id() + 1;
                }
            }
        }
        (depth, sem)
    }

    #[test]
    fn a_known_depth_frame_lands_in_the_right_cells() {
        let mut m = SemanticMap::new(MAP_SIZE);
        let p = Pose::origin(0);
        let (d, s) = synthetic(&p);
        m.project(&p, &d, &s, (40, 40), 1, &|_| false);
        let o = m.origin();
        // The wall is 2 m (40 cells) ahead along +z; it spans x = -2..2 m (FOV 90).
        let wall = m.idx(o + 1, o + 40).unwrap();
        assert!(m.is_obstacle(wall));
        assert!(m.has_class(ObjectType::CounterTop, wall));
        assert!(m.is_obstacle(m.idx(o + 29, o + 40).unwrap()));
        assert!(
            !m.is_explored(m.idx(o, o + 45).unwrap()),
            "nothing behind the wall"
        );
        // Floor seen between 1.5 m (the lowest ray at 45 degrees) and the wall.
        let fl = m.idx(o + 1, o + 34).unwrap();
        assert!(m.is_floor(fl) && !m.is_obstacle(fl));
        assert!(!m.is_explored(m.idx(o, o + 20).unwrap()), "below the view");
        // Traversability: within 4 cells of the wall is blocked, 5 cells is free.
        assert!(!m.traversable_at(o, o + 37));
        assert!(m.traversable_at(o, o + 35));
        // Turned right (heading 90), the same frame lands along +x.
        let mut m2 = SemanticMap::new(MAP_SIZE);
        let q = Pose::origin(0).after(ActionKind::TurnRight);
        m2.project(&q, &d, &s, (40, 40), 1, &|_| false);
        assert!(m2.has_class(ObjectType::CounterTop, m2.idx(o + 40, o - 1).unwrap()));
        assert_eq!(m2.class_cells(&[ObjectType::Mug]), Vec::<usize>::new());
    }

    #[test]
    fn the_picture_is_north_up_and_shows_what_was_seen() {
        let mut m = SemanticMap::new(MAP_SIZE);
        let p = Pose::origin(0);
        let (d, s) = synthetic(&p);
        m.project(&p, &d, &s, (40, 40), 1, &|_| false);
        m.mark_visited(&p);
        let img = m.image(Some(&p));
        assert_eq!(img.rgb.len(), img.width * img.height * 3);
        assert!(img.width >= 60 && img.width == img.height);
        let px = |u: usize, v: usize| -> [u8; 3] {
            let k = (v * img.width + u) * 3;
            [img.rgb[k], img.rgb[k + 1], img.rgb[k + 2]]
        };
        // Find the agent's square and the counter's colour; the counter lies 2 m
        // (40 rows) above the agent: north is up.
        let yellow = [250, 210, 20];
        let counter = ObjectType::CounterTop.info().color;
        let rows = |c: [u8; 3]| -> Vec<usize> {
            (0..img.height)
                .filter(|&v| (0..img.width).any(|u| px(u, v) == c))
                .collect()
        };
        let agent_rows = rows(yellow);
        let counter_rows = rows(counter);
        assert!(!agent_rows.is_empty() && !counter_rows.is_empty());
        let agent_v = agent_rows[agent_rows.len() / 2] as i32;
        let counter_v = counter_rows[0] as i32;
        assert!(
            (agent_v - counter_v - 40).abs() <= 3,
            "counter at row {counter_v}, agent at row {agent_v}"
        );
        // An empty map still gives a picture with the agent in it.
        let empty = SemanticMap::new(MAP_SIZE).image(Some(&p));
        assert!(empty.rgb.chunks(3).any(|c| c == yellow));
        assert_eq!(empty.width, 60);
    }

    #[test]
    fn pose_integration_follows_the_simulator_motions() {
        let p = Pose::origin(30)
            .after(ActionKind::TurnRight)
            .after(ActionKind::Forward)
            .after(ActionKind::PanLeft)
            .after(ActionKind::LookDown);
        assert_eq!(
            p,
            Pose {
                gx: 1,
                gz: 1,
                heading: 90,
                pitch: 60
            }
        );
        assert_eq!(p.after(ActionKind::Pickup), p);
    }

    #[test]
    fn collisions_and_false_marks() {
        let mut m = SemanticMap::new(60);
        let p = Pose::origin(30);
        let v0 = m.version();
        m.mark_collision(&p, (0, 1));
        assert!(m.version() > v0);
        let o = m.origin();
        assert!(m.is_collision(m.idx(o, o + 5).unwrap()));
        assert!(!m.traversable_at(o, o + 5));
        m.mark_visited(&p);
        assert!(m.traversable_at(o, o));
        // A widened collision blocks the lattice points beside the destination too.
        assert!(m.traversable_at(o + 5, o + 5));
        m.mark_collision_from(o, o, (0, 1), 3);
        assert!(m.is_collision(m.idx(o + 3, o + 5).unwrap()));
        assert!(!m.traversable_at(o + 5, o + 5));
        let mut m = SemanticMap::new(60);
        let n = 60 * 60;
        m.classes[ObjectType::Mug.id() as usize] = Some(vec![0; n]);
        let c = m.idx(10, 10).unwrap();
        m.classes[ObjectType::Mug.id() as usize].as_mut().unwrap()[c] = 3;
        assert_eq!(m.class_cells(&[ObjectType::Mug]).len(), 1);
        m.mark_false(&[ObjectType::Mug], 11, 10, 2);
        assert!(m.class_cells(&[ObjectType::Mug]).is_empty());
    }
}
