//! Software rendering: egocentric RGB (u8), depth (f32 metres, planar) and
//! instance ids (u32, `ObjectId::instance`, 0 = nothing) in one pass, plus a
//! top-down map for people. Pure functions of the world and the camera.
//!
//! Pipeline (one call, no allocation beyond the output buffers, or none with
//! [`with_region_within`]'s kept buffer, and a reused per-thread material
//! list): cull each live, visible object's bounds against the frustum of the
//! requested pixel rectangle, emit its catalog shape as
//! front-facing faces (`mesh`), rasterize them into a `1 / z` buffer that
//! records the winning face's material (`raster`), then resolve every pixel
//! once: planar depth, instance id and, for full frames, the lit, textured
//! colour (`texture`). `render_region` runs the same pipeline on a pixel
//! rectangle and gives bit-identical depth and ids for it.
//!
//! # Conventions
//!
//! - Camera: pitch positive looks down; image x is the column (width), y the
//!   row (height), row 0 at the top; the vertical field of view is
//!   [`FOV_DEG`] and pixels are square.
//! - **Object yaw** (THE convention the scene generator follows): an object's
//!   front faces `(0, 0, -1)` turned `yaw` quarter turns clockwise seen from
//!   above (the same sense as the agent's heading): yaw 0 faces -z, 1 faces -x,
//!   2 faces +z, 3 faces +x ([`front`]). Cabinet doors are on the front and
//!   hinge on the left edge as seen by someone facing the front; drawers slide
//!   out of the front.
//! - Depth is the distance along the camera's forward axis; `f32::INFINITY`
//!   where no geometry is hit. The room's ceiling (at `room.height`) is drawn
//!   with instance 0 and a finite depth; beyond the geometry there is nothing.
//! - Hidden objects ([`World::is_hidden`]) are not drawn.

mod mesh;
mod png;
mod raster;
#[cfg(test)]
mod tests;
mod texture;
mod topdown;

pub use crate::geom::yaw_front as front;
pub use png::{decode_png, encode_png, write_png, Channels, Image, PngError};
pub use topdown::{side_by_side, top_down};

use crate::geom::Vec3;
use crate::world::{Agent, ObjectId, World};
use raster::{Mat, Target, NEAR};
use std::cell::RefCell;

/// Default egocentric resolution (TEACh models use 300 x 300).
pub const DEFAULT_RES: usize = 300;
/// Horizontal and vertical field of view (degrees).
pub const FOV_DEG: f32 = 90.0;

/// The ground-truth semantic image of an instance buffer: `ObjectType::id() + 1`
/// per pixel, 0 where nothing (the one definition observations and agents use).
pub fn semantic_image(world: &World, instance: &[u32]) -> Vec<u16> {
    instance
        .iter()
        .map(|&v| {
            ObjectId::from_instance(v)
                .and_then(|id| world.objects.get(id.index()))
                .map_or(0, |o| o.kind.id() + 1)
        })
        .collect()
}

/// A pinhole camera.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    /// Eye position.
    pub eye: Vec3,
    /// Heading in degrees (0 looks along +z, 90 along +x).
    pub yaw_deg: f32,
    /// Pitch in degrees, positive looks down.
    pub pitch_deg: f32,
    /// Vertical field of view in degrees.
    pub fov_deg: f32,
    /// Image width in pixels.
    pub width: usize,
    /// Image height in pixels.
    pub height: usize,
}

impl Camera {
    /// The agent's egocentric camera at the given resolution.
    pub fn egocentric(agent: &Agent, width: usize, height: usize) -> Camera {
        Camera {
            eye: agent.eye(),
            yaw_deg: agent.heading as f32,
            pitch_deg: agent.pitch as f32,
            fov_deg: FOV_DEG,
            width,
            height,
        }
    }
    /// Unit vectors (forward, right, up) of the camera.
    pub fn basis(&self) -> (Vec3, Vec3, Vec3) {
        let (y, p) = (self.yaw_deg.to_radians(), self.pitch_deg.to_radians());
        let fwd = Vec3::new(y.sin() * p.cos(), -p.sin(), y.cos() * p.cos());
        let right = Vec3::new(y.cos(), 0.0, -y.sin());
        let up = fwd.cross(right);
        (fwd, right, up)
    }
    /// The world-space ray (origin, unit direction) through relative image point (x, y),
    /// x = column / width, y = row / height.
    pub fn ray(&self, x: f32, y: f32) -> (Vec3, Vec3) {
        self.rays().ray(x, y)
    }
    /// The camera's constants for casting many rays ([`Rays::ray`] is [`Camera::ray`]).
    pub fn rays(&self) -> Rays {
        let (fwd, right, up) = self.basis();
        Rays {
            eye: self.eye,
            fwd,
            right,
            up,
            t: (self.fov_deg.to_radians() * 0.5).tan(),
            aspect: self.width as f32 / self.height as f32,
        }
    }
}

/// A camera's basis and field of view, computed once for casting many rays.
#[derive(Clone, Copy, Debug)]
pub struct Rays {
    /// The eye (every ray's origin).
    pub eye: Vec3,
    /// Unit forward, right and up axes ([`Camera::basis`]).
    pub fwd: Vec3,
    /// See `fwd`.
    pub right: Vec3,
    /// See `fwd`.
    pub up: Vec3,
    /// Tangent of half the vertical field of view.
    pub t: f32,
    /// Width over height.
    pub aspect: f32,
}

impl Rays {
    /// The ray (origin, unit direction) through relative image point (x, y).
    #[inline]
    pub fn ray(&self, x: f32, y: f32) -> (Vec3, Vec3) {
        let sx = (2.0 * x - 1.0) * self.t * self.aspect;
        let sy = (1.0 - 2.0 * y) * self.t;
        (
            self.eye,
            (self.fwd + self.right * sx + self.up * sy).normalized(),
        )
    }
}

/// A rendered frame. Row-major, row 0 at the top.
#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    /// Width in pixels.
    pub width: usize,
    /// Height in pixels.
    pub height: usize,
    /// RGB bytes, 3 per pixel.
    pub rgb: Vec<u8>,
    /// Planar depth in metres (distance along the view axis); `f32::INFINITY` where nothing.
    pub depth: Vec<f32>,
    /// Instance ids (`ObjectId::instance`), 0 where nothing.
    pub instance: Vec<u32>,
}

/// The camera prepared for projection: pixel (i, j) centre maps to
/// `sx = cx + x / z * f`, `sy = cy - y / z * f` in camera space.
#[derive(Clone, Copy, Debug)]
pub(crate) struct View {
    /// Eye position.
    pub eye: Vec3,
    /// Unit right axis.
    pub right: Vec3,
    /// Unit up axis.
    pub up: Vec3,
    /// Unit forward axis.
    pub fwd: Vec3,
    /// Focal length in pixels.
    pub f: f32,
    /// Image centre column.
    pub cx: f32,
    /// Image centre row.
    pub cy: f32,
}

impl View {
    fn new(c: &Camera) -> View {
        let (fwd, right, up) = c.basis();
        let t = (c.fov_deg.to_radians() * 0.5).tan();
        View {
            eye: c.eye,
            right,
            up,
            fwd,
            f: c.height as f32 * 0.5 / t,
            cx: c.width as f32 * 0.5,
            cy: c.height as f32 * 0.5,
        }
    }
    /// World point to camera space (x right, y up, z forward).
    #[inline]
    pub fn cam_of(&self, p: Vec3) -> [f32; 3] {
        let d = p - self.eye;
        [d.dot(self.right), d.dot(self.up), d.dot(self.fwd)]
    }
}

/// Half-spaces `n . p + d >= 0` bounding what a pixel rectangle can see.
struct Frustum([[f32; 4]; 5]);

impl Frustum {
    fn new(v: &View, x0: usize, y0: usize, x1: usize, y1: usize) -> Frustum {
        let (l, r) = ((x0 as f32 - v.cx) / v.f, (x1 as f32 - v.cx) / v.f);
        let (t, b) = ((v.cy - y0 as f32) / v.f, (v.cy - y1 as f32) / v.f);
        let plane = |n: Vec3, off: f32| [n.x, n.y, n.z, -n.dot(v.eye) - off];
        Frustum([
            plane(v.right - v.fwd * l, 0.0),
            plane(v.fwd * r - v.right, 0.0),
            plane(v.fwd * t - v.up, 0.0),
            plane(v.up - v.fwd * b, 0.0),
            plane(v.fwd, NEAR),
        ])
    }
    /// Whether the box may be visible (conservative).
    fn sees(&self, b: &crate::geom::Aabb) -> bool {
        let c = b.center();
        let h = b.half();
        self.0.iter().all(|p| {
            let dist = p[0] * c.x + p[1] * c.y + p[2] * c.z + p[3];
            let rad = p[0].abs() * h.x + p[1].abs() * h.y + p[2].abs() * h.z;
            dist + rad >= -1e-4
        })
    }
}

thread_local! {
    static MATS: RefCell<Vec<Mat>> = const { RefCell::new(Vec::new()) };
}

/// Colour of pixels where nothing is hit.
const VOID: [u8; 3] = [34, 36, 44];
/// Ceiling colour.
const CEILING: [f32; 3] = [200.0, 198.0, 192.0];

/// Rasterizes rectangle [x0, x1) x [y0, y1) into a frame of its size, leaving
/// out objects whose boxes lie wholly beyond planar depth `far`.
#[allow(clippy::too_many_arguments)]
fn draw(
    world: &World,
    camera: &Camera,
    x0: usize,
    y0: usize,
    x1: usize,
    y1: usize,
    rgb: bool,
    far: f32,
) -> Frame {
    let (x1, y1) = (x1.min(camera.width), y1.min(camera.height));
    let (w, h) = (x1.saturating_sub(x0), y1.saturating_sub(y0));
    let mut frame = Frame {
        width: w,
        height: h,
        rgb: Vec::new(),
        depth: vec![0.0; w * h],
        instance: vec![0; w * h],
    };
    draw_into(world, camera, (x0, y0, x1, y1), &mut frame, rgb, far);
    frame
}

/// Rasterizes rectangle `rect` (already clipped to the image) into `frame`, whose
/// buffers are the rectangle's size and zeroed, and resolves it.
fn draw_into(
    world: &World,
    camera: &Camera,
    (x0, y0, x1, y1): (usize, usize, usize, usize),
    frame: &mut Frame,
    rgb: bool,
    far: f32,
) {
    if frame.width == 0 || frame.height == 0 {
        return;
    }
    let view = View::new(camera);
    let frustum = Frustum::new(&view, x0, y0, x1, y1);
    MATS.with(|cell| {
        let mut mats = cell.borrow_mut();
        mats.clear();
        let mut t = Target {
            view,
            x0: x0 as i32,
            y0: y0 as i32,
            x1: x1 as i32,
            y1: y1 as i32,
            w: &mut frame.depth,
            id: &mut frame.instance,
            mats: &mut mats,
        };
        let beyond = |b: &crate::geom::Aabb| {
            far.is_finite() && {
                let (c, h, f) = (b.center(), b.half(), view.fwd);
                (c - view.eye).dot(f) - (f.x.abs() * h.x + f.y.abs() * h.y + f.z.abs() * h.z) > far
            }
        };
        for o in &world.objects {
            if o.alive {
                let b = mesh::bounds(o);
                if frustum.sees(&b) && !beyond(&b) && !world.is_hidden(o.id) {
                    mesh::draw(&mut t, o, world.room.kind);
                }
            }
        }
        let r = &world.room;
        let ceiling = crate::geom::Aabb {
            min: Vec3::new(0.0, r.height, 0.0),
            max: Vec3::new(r.width, r.height + 0.01, r.depth),
        };
        if frustum.sees(&ceiling) && !beyond(&ceiling) {
            mesh::cuboid(
                &mut t,
                &mesh::Look::unlit(CEILING, 0),
                ceiling.min,
                ceiling.max,
            );
        }
        resolve(frame, &mats, &view, x0, y0, rgb);
    });
}

thread_local! {
    /// The frame [`with_region_within`] renders into, kept between calls.
    static SCRATCH: RefCell<Frame> = const {
        RefCell::new(Frame {
            width: 0,
            height: 0,
            rgb: Vec::new(),
            depth: Vec::new(),
            instance: Vec::new(),
        })
    };
}

/// Calls `f` on [`render_region_within`]'s frame, rendered into a buffer this
/// thread keeps (no allocation once it is large enough). `f` must not render.
pub fn with_region_within<R>(
    world: &World,
    camera: &Camera,
    (x0, y0, x1, y1): (usize, usize, usize, usize),
    depth: f32,
    f: impl FnOnce(&Frame) -> R,
) -> R {
    let (x1, y1) = (x1.min(camera.width), y1.min(camera.height));
    let (w, h) = (x1.saturating_sub(x0), y1.saturating_sub(y0));
    SCRATCH.with(|cell| {
        let mut frame = cell.borrow_mut();
        frame.width = w;
        frame.height = h;
        frame.depth.clear();
        frame.depth.resize(w * h, 0.0);
        frame.instance.clear();
        frame.instance.resize(w * h, 0);
        draw_into(
            world,
            camera,
            (x0, y0, x1, y1),
            &mut frame,
            false,
            depth + DEPTH_MARGIN,
        );
        f(&frame)
    })
}

/// Texel index of a texture coordinate: adding 1.5 * 2^23 puts the rounded
/// integer part in the low mantissa bits (valid for |x| < 2^22; coordinates are
/// offset by 65536 texels and rooms are far smaller than 2^22 texels).
#[inline]
fn texel(x: f32) -> usize {
    ((x + 12_582_912.0).to_bits() as usize) & (texture::TILE - 1)
}

/// Turns `1 / z` and material indices into depth, instance ids and colour.
fn resolve(frame: &mut Frame, mats: &[Mat], v: &View, x0: usize, y0: usize, rgb: bool) {
    let w = frame.width;
    if !rgb {
        for (d, id) in frame.depth.iter_mut().zip(frame.instance.iter_mut()) {
            match (*id as usize).checked_sub(1).and_then(|k| mats.get(k)) {
                Some(m) => {
                    *d = 1.0 / *d;
                    *id = m.instance;
                }
                None => *d = f32::INFINITY,
            }
        }
        return;
    }
    let tiles = texture::tiles();
    frame.rgb = vec![0; w * frame.height * 3];
    let dsx = 1.0 / v.f;
    let sx0 = (x0 as f32 + 0.5 - v.cx) / v.f;
    for (j, ((ids, ds), px)) in frame
        .instance
        .chunks_exact_mut(w)
        .zip(frame.depth.chunks_exact_mut(w))
        .zip(frame.rgb.chunks_exact_mut(w * 3))
        .enumerate()
    {
        let sy = (v.cy - (y0 + j) as f32 - 0.5) / v.f;
        // Runs of pixels share a face: keep its row constants in locals.
        let mut cur = u32::MAX;
        let mut c = Run::default();
        for (i, ((m, d), out)) in ids
            .iter_mut()
            .zip(ds)
            .zip(px.chunks_exact_mut(3))
            .enumerate()
        {
            if *m != cur {
                let Some(mat) = (*m as usize).checked_sub(1).and_then(|k| mats.get(k)) else {
                    *d = f32::INFINITY;
                    out.copy_from_slice(&VOID);
                    continue;
                };
                cur = *m;
                let (a, b) = (&mat.u, &mat.v);
                c = Run {
                    inst: mat.instance,
                    flat: mat.flat,
                    base: mat.tex,
                    rgb: mat.rgb,
                    u: [a[0], a[1] + sy * a[2], a[3]],
                    v: [b[0], b[1] + sy * b[2], b[3]],
                };
            }
            *d = 1.0 / *d;
            *m = c.inst;
            let Some(base) = c.base else {
                out.copy_from_slice(&c.flat);
                continue;
            };
            let sx = sx0 + i as f32 * dsx;
            let u = c.u[0] + *d * (c.u[1] + sx * c.u[2]);
            let t = c.v[0] + *d * (c.v[1] + sx * c.v[2]);
            let k = base + texel(t) * texture::TILE + texel(u);
            let l = tiles.get(k).copied().unwrap_or(200) as u32;
            out[0] = ((c.rgb[0] * l) >> 8).min(255) as u8;
            out[1] = ((c.rgb[1] * l) >> 8).min(255) as u8;
            out[2] = ((c.rgb[2] * l) >> 8).min(255) as u8;
        }
    }
}

/// A material's constants for one row of pixels.
#[derive(Clone, Copy, Default)]
struct Run {
    inst: u32,
    flat: [u8; 3],
    base: Option<usize>,
    rgb: [u32; 3],
    u: [f32; 3],
    v: [f32; 3],
}

/// A pixel rectangle `[x0, x1) x [y0, y1)` of the camera's image that holds every
/// pixel where object `id` can be drawn: the projection of the box that bounds
/// its geometry (the box the renderer culls with), widened by a pixel for vertex
/// snapping. With [`render_region`] the pixels of `id` in this rectangle are
/// exactly its pixels in the full frame.
pub fn object_rect(world: &World, camera: &Camera, id: ObjectId) -> (usize, usize, usize, usize) {
    match world.objects.get(id.index()) {
        Some(o) => box_rect(camera, &mesh::bounds(o)),
        None => (0, 0, camera.width, camera.height),
    }
}

/// The smallest rectangle `[x0, x1) x [y0, y1)` holding every pixel whose centre
/// sees a point of box `b` in front of the near plane (widened by a pixel for
/// vertex snapping). The rasterizer clips every face at the near plane, so only
/// the part of the box in front of it can be drawn: that part is a convex solid
/// whose corners are the box's corners in front of the plane and the points where
/// the box's edges cross it, and its projection is bounded by theirs. Empty when
/// the whole box is behind the plane.
pub fn box_rect(camera: &Camera, b: &crate::geom::Aabb) -> (usize, usize, usize, usize) {
    let v = View::new(camera);
    let corners: [[f32; 3]; 8] = std::array::from_fn(|k| v.cam_of(b.corner(k)));
    let (mut lx, mut hx, mut ly, mut hy) = (f32::MAX, f32::MIN, f32::MAX, f32::MIN);
    let mut add = |c: [f32; 3]| {
        let z = c[2].max(NEAR);
        let (sx, sy) = (v.cx + c[0] / z * v.f, v.cy - c[1] / z * v.f);
        (lx, hx, ly, hy) = (lx.min(sx), hx.max(sx), ly.min(sy), hy.max(sy));
    };
    for (k, &c) in corners.iter().enumerate() {
        if c[2] < NEAR {
            continue;
        }
        add(c);
        // The box's edges from this corner that cross the plane (one axis bit flipped).
        for bit in [1, 2, 4] {
            let o = corners[k ^ bit];
            if o[2] < NEAR {
                let t = (c[2] - NEAR) / (c[2] - o[2]);
                add([c[0] + (o[0] - c[0]) * t, c[1] + (o[1] - c[1]) * t, NEAR]);
            }
        }
    }
    if lx > hx {
        return (0, 0, 0, 0);
    }
    let clamp = |x: f32, n: usize| x.clamp(0.0, n as f32) as usize;
    let (x0, x1) = (clamp(lx - 1.0, camera.width), clamp(hx + 2.0, camera.width));
    let (y0, y1) = (
        clamp(ly - 1.0, camera.height),
        clamp(hy + 2.0, camera.height),
    );
    (x0, y0, x1.max(x0), y1.max(y0))
}

/// The box that bounds object `o`'s drawn geometry (the box the renderer culls with).
pub fn mesh_bounds(o: &crate::world::Object) -> crate::geom::Aabb {
    mesh::bounds(o)
}

/// Renders the world from a camera.
pub fn render(world: &World, camera: &Camera) -> Frame {
    draw(
        world,
        camera,
        0,
        0,
        camera.width,
        camera.height,
        true,
        f32::INFINITY,
    )
}

/// Renders only the pixels of rectangle [x0, x1) x [y0, y1) of the camera's image
/// (depth and instance ids; `rgb` is left empty). The returned frame is the
/// rectangle's size (clipped to the image); pixel (i, j) of it is pixel
/// (x0 + i, y0 + j) of the full image, bit for bit.
pub fn render_region(
    world: &World,
    camera: &Camera,
    x0: usize,
    y0: usize,
    x1: usize,
    y1: usize,
) -> Frame {
    draw(world, camera, x0, y0, x1, y1, false, f32::INFINITY)
}

/// [`render_region`] for the pixels nearer than `depth` (planar, metres): every
/// pixel whose depth in the full image is at most `depth` holds the same depth
/// and instance id here, bit for bit; pixels deeper than that may differ. Objects
/// that lie wholly beyond `depth` (with a margin far above rounding) are not
/// drawn: they can neither win nor tie such a pixel, nor change which of the
/// others does.
pub fn render_region_within(
    world: &World,
    camera: &Camera,
    (x0, y0, x1, y1): (usize, usize, usize, usize),
    depth: f32,
) -> Frame {
    draw(world, camera, x0, y0, x1, y1, false, depth + DEPTH_MARGIN)
}

/// The slack of [`render_region_within`]'s depth cut (metres).
const DEPTH_MARGIN: f32 = 0.05;
