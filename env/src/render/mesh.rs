//! Catalog shapes as faces: every object becomes a few axis-aligned boxes,
//! prisms or a low-poly ellipsoid, emitted face by face straight into the
//! rasterizer. Faces turned away from the eye are dropped before projection.
//!
//! Yaw is a quarter turn, so every box part stays axis-aligned in world space;
//! [`Local`] maps "depth from the front face" and "width from the viewer's left"
//! to world boxes for any yaw. The front direction of yaw `k` is [`front`].

use super::raster::{Mat, Target};
use super::texture::{self, UNIT};
use crate::catalog::{ObjectType, Shape};
use crate::geom::{yaw_front as front, Aabb, Vec3};
use crate::world::RoomType;
use crate::world::{Liquid, Object};

/// Direction of the light (unit, pointing towards the light).
const LIGHT: Vec3 = Vec3::new(-0.349, 0.848, -0.399);

/// How a part looks: base colour, texture, instance id.
#[derive(Clone, Copy, Debug)]
pub(super) struct Look {
    /// Linear-ish colour 0..255.
    pub rgb: [f32; 3],
    /// Texture tile.
    pub tex: u8,
    /// Instance id written by its faces.
    pub inst: u32,
    /// Unlit (screens, glowing burners, windows).
    pub emissive: bool,
    /// Texture offset in texels, so neighbours do not repeat each other.
    pub off: f32,
}

impl Look {
    /// A plain look.
    pub fn plain(rgb: [f32; 3], inst: u32) -> Look {
        Look {
            rgb,
            tex: 0,
            inst,
            emissive: false,
            off: 0.0,
        }
    }
    /// An unlit look (the ceiling, lit by the room's lamps).
    pub fn unlit(rgb: [f32; 3], inst: u32) -> Look {
        Look {
            emissive: true,
            ..Look::plain(rgb, inst)
        }
    }
    /// The same look with the colour scaled.
    fn dim(self, k: f32) -> Look {
        Look {
            rgb: [self.rgb[0] * k, self.rgb[1] * k, self.rgb[2] * k],
            ..self
        }
    }
    /// The same look, another colour and texture, unlit.
    fn glow(self, rgb: [f32; 3], tex: u8) -> Look {
        Look {
            rgb,
            tex,
            emissive: true,
            ..self
        }
    }
}

/// An object's box seen from its front.
struct Local {
    b: Aabb,
    f: (f32, f32),
}

impl Local {
    fn new(b: Aabb, yaw: u8) -> Local {
        Local { b, f: front(yaw) }
    }
    /// Extent along the front axis.
    fn depth(&self) -> f32 {
        if self.f.0 != 0.0 {
            self.b.max.x - self.b.min.x
        } else {
            self.b.max.z - self.b.min.z
        }
    }
    /// Extent across the front.
    fn width(&self) -> f32 {
        if self.f.0 != 0.0 {
            self.b.max.z - self.b.min.z
        } else {
            self.b.max.x - self.b.min.x
        }
    }
    /// The box at depth [s0, s1] behind the front face (negative = in front of it),
    /// width [q0, q1] from the viewer's left edge, height [y0, y1] (world).
    fn sub(&self, s: (f32, f32), q: (f32, f32), y: (f32, f32)) -> (Vec3, Vec3) {
        let (b, (fx, fz)) = (&self.b, self.f);
        let span = |a: f32, d: f32, r: (f32, f32)| {
            let (u, v) = (a + d * r.0, a + d * r.1);
            (u.min(v), u.max(v))
        };
        let (xr, zr) = if fx != 0.0 {
            let face = if fx < 0.0 { b.min.x } else { b.max.x };
            let left = if fx > 0.0 { b.min.z } else { b.max.z };
            (span(face, -fx, s), span(left, fx, q))
        } else {
            let face = if fz < 0.0 { b.min.z } else { b.max.z };
            let left = if fz < 0.0 { b.min.x } else { b.max.x };
            (span(left, -fz, q), span(face, -fz, s))
        };
        (Vec3::new(xr.0, y.0, zr.0), Vec3::new(xr.1, y.1, zr.1))
    }
}

/// Registers the material of a face with outward normal `n`.
fn mat(t: &mut Target, look: &Look, n: Vec3) -> u32 {
    let shade = if look.emissive {
        1.0
    } else {
        (0.74 + 0.3 * n.dot(LIGHT)).clamp(0.45, 1.0)
    };
    let s = texture::scale(look.tex);
    let (ax, ay, az) = (n.x.abs(), n.y.abs(), n.z.abs());
    let (u, v) = if ay >= ax && ay >= az {
        ([s, 0.0, 0.0], [0.0, 0.0, s])
    } else if ax >= az {
        ([0.0, 0.0, s], [0.0, s, 0.0])
    } else {
        ([s, 0.0, 0.0], [0.0, s, 0.0])
    };
    let vw = t.view;
    let coef = |a: [f32; 3], off: f32| {
        let a = Vec3::new(a[0], a[1], a[2]);
        [
            vw.eye.dot(a) + off,
            vw.fwd.dot(a),
            vw.up.dot(a),
            vw.right.dot(a),
        ]
    };
    let c = |x: f32| (x * shade).clamp(0.0, 255.0);
    let fixed = |x: f32| (c(x) * 256.0 / UNIT) as u32;
    let tile = texture::TILE * texture::TILE;
    t.push_mat(Mat {
        rgb: [fixed(look.rgb[0]), fixed(look.rgb[1]), fixed(look.rgb[2])],
        flat: [
            c(look.rgb[0]) as u8,
            c(look.rgb[1]) as u8,
            c(look.rgb[2]) as u8,
        ],
        tex: (look.tex != 0).then_some(look.tex as usize * tile),
        u: coef(u, 65536.0 + look.off),
        v: coef(v, 65536.0 + look.off * 1.7),
        instance: look.inst,
    })
}

/// An axis-aligned box from `a` (min) to `b` (max); only faces the eye sees.
pub(super) fn cuboid(t: &mut Target, look: &Look, a: Vec3, b: Vec3) {
    let e = t.view.eye;
    let v = Vec3::new;
    if e.x > b.x {
        let m = mat(t, look, v(1.0, 0.0, 0.0));
        t.poly(
            &[
                v(b.x, a.y, a.z),
                v(b.x, b.y, a.z),
                v(b.x, b.y, b.z),
                v(b.x, a.y, b.z),
            ],
            m,
        );
    } else if e.x < a.x {
        let m = mat(t, look, v(-1.0, 0.0, 0.0));
        t.poly(
            &[
                v(a.x, a.y, a.z),
                v(a.x, a.y, b.z),
                v(a.x, b.y, b.z),
                v(a.x, b.y, a.z),
            ],
            m,
        );
    }
    if e.y > b.y {
        let m = mat(t, look, v(0.0, 1.0, 0.0));
        t.poly(
            &[
                v(a.x, b.y, a.z),
                v(a.x, b.y, b.z),
                v(b.x, b.y, b.z),
                v(b.x, b.y, a.z),
            ],
            m,
        );
    } else if e.y < a.y {
        let m = mat(t, look, v(0.0, -1.0, 0.0));
        t.poly(
            &[
                v(a.x, a.y, a.z),
                v(b.x, a.y, a.z),
                v(b.x, a.y, b.z),
                v(a.x, a.y, b.z),
            ],
            m,
        );
    }
    if e.z > b.z {
        let m = mat(t, look, v(0.0, 0.0, 1.0));
        t.poly(
            &[
                v(a.x, a.y, b.z),
                v(b.x, a.y, b.z),
                v(b.x, b.y, b.z),
                v(a.x, b.y, b.z),
            ],
            m,
        );
    } else if e.z < a.z {
        let m = mat(t, look, v(0.0, 0.0, -1.0));
        t.poly(
            &[
                v(a.x, a.y, a.z),
                v(a.x, b.y, a.z),
                v(b.x, b.y, a.z),
                v(b.x, a.y, a.z),
            ],
            m,
        );
    }
}

/// A convex face whose outward side points away from `center`.
fn face_out(t: &mut Target, look: &Look, pts: &[Vec3], center: Vec3) {
    let mut n = Vec3::ZERO;
    for i in 0..pts.len() {
        let (p, q) = (pts[i], pts[(i + 1) % pts.len()]);
        n = n + Vec3::new(
            (p.y - q.y) * (p.z + q.z),
            (p.z - q.z) * (p.x + q.x),
            (p.x - q.x) * (p.y + q.y),
        );
    }
    if n.dot(pts[0] - center) < 0.0 {
        n = -n;
    }
    if n.dot(t.view.eye - pts[0]) <= 0.0 {
        return;
    }
    let m = mat(t, look, n.normalized());
    t.poly(pts, m);
}

const SEG: usize = 12;
const COS12: [f32; SEG] = [
    1.0,
    0.866_025_4,
    0.5,
    0.0,
    -0.5,
    -0.866_025_4,
    -1.0,
    -0.866_025_4,
    -0.5,
    0.0,
    0.5,
    0.866_025_4,
];

fn get(v: Vec3, i: usize) -> f32 {
    match i {
        0 => v.x,
        1 => v.y,
        _ => v.z,
    }
}

fn set(v: &mut Vec3, i: usize, x: f32) {
    match i {
        0 => v.x = x,
        1 => v.y = x,
        _ => v.z = x,
    }
}

/// An elliptic 12-sided prism filling box `b` along axis `ax` (0 x, 1 y, 2 z),
/// optionally with a liquid disc on its top (y axis only).
fn cylinder(t: &mut Target, look: &Look, b: Aabb, ax: usize, liquid: Option<Look>) {
    let (p, q) = ((ax + 1) % 3, (ax + 2) % 3);
    let c = b.center();
    let (rp, rq) = (get(b.max, p) - get(c, p), get(b.max, q) - get(c, q));
    let ring = |end: f32, k: f32| -> [Vec3; SEG] {
        let mut r = [c; SEG];
        for (i, v) in r.iter_mut().enumerate() {
            set(v, ax, end);
            set(v, p, get(c, p) + rp * k * COS12[i]);
            set(v, q, get(c, q) + rq * k * COS12[(i + 9) % SEG]);
        }
        r
    };
    let (lo, hi) = (ring(get(b.min, ax), 1.0), ring(get(b.max, ax), 1.0));
    for i in 0..SEG {
        let j = (i + 1) % SEG;
        face_out(t, look, &[lo[i], lo[j], hi[j], hi[i]], c);
    }
    let e = get(t.view.eye, ax);
    let mut axis = Vec3::ZERO;
    if e > get(b.max, ax) {
        set(&mut axis, ax, 1.0);
        let m = mat(t, look, axis);
        t.poly(&hi, m);
    } else if e < get(b.min, ax) {
        set(&mut axis, ax, -1.0);
        let m = mat(t, look, axis);
        t.poly(&lo, m);
    }
    if let Some(l) = liquid {
        let top = b.max.y + 0.003;
        if ax == 1 && t.view.eye.y > top {
            let m = mat(t, &l, Vec3::new(0.0, 1.0, 0.0));
            t.poly(&ring(top, 0.8), m);
        }
    }
}

/// A low-poly ellipsoid (8 longitudes x 4 latitude bands) filling `b`.
fn sphere(t: &mut Target, look: &Look, b: Aabb) {
    const S45: f32 = std::f32::consts::FRAC_1_SQRT_2;
    const LAT: [(f32, f32); 5] = [(-1.0, 0.0), (-S45, S45), (0.0, 1.0), (S45, S45), (1.0, 0.0)];
    const LON: [(f32, f32); 8] = [
        (1.0, 0.0),
        (S45, S45),
        (0.0, 1.0),
        (-S45, S45),
        (-1.0, 0.0),
        (-S45, -S45),
        (0.0, -1.0),
        (S45, -S45),
    ];
    let c = b.center();
    let h = b.half();
    let pt = |i: usize, k: usize| {
        let ((sy, cy), (cx, sz)) = (LAT[i], LON[k % 8]);
        Vec3::new(c.x + h.x * cy * cx, c.y + h.y * sy, c.z + h.z * cy * sz)
    };
    for i in 0..4 {
        for k in 0..8 {
            let (a, bb, cc, d) = (pt(i, k), pt(i, k + 1), pt(i + 1, k + 1), pt(i + 1, k));
            if i == 0 {
                face_out(t, look, &[a, cc, d], c);
            } else if i == 3 {
                face_out(t, look, &[a, bb, d], c);
            } else {
                face_out(t, look, &[a, bb, cc, d], c);
            }
        }
    }
}

/// An open-topped box: floor and four walls (matching `Object::support_box`).
fn basin(t: &mut Target, look: &Look, b: Aabb, wall: f32, floor: f32) {
    let (a, z) = (b.min, b.max);
    let v = Vec3::new;
    let fy = a.y + floor;
    cuboid(t, look, a, v(z.x, fy, z.z));
    cuboid(t, look, v(a.x, fy, a.z), v(a.x + wall, z.y, z.z));
    cuboid(t, look, v(z.x - wall, fy, a.z), v(z.x, z.y, z.z));
    cuboid(
        t,
        look,
        v(a.x + wall, fy, a.z),
        v(z.x - wall, z.y, a.z + wall),
    );
    cuboid(
        t,
        look,
        v(a.x + wall, fy, z.z - wall),
        v(z.x - wall, z.y, z.z),
    );
}

/// Wall thickness of containers and basins (as in `Object::support_box`).
fn wall_of(o: &Object) -> f32 {
    0.03f32.min(o.size.x * 0.1).min(o.size.z * 0.1)
}

fn sub_box(t: &mut Target, look: &Look, l: &Local, s: (f32, f32), q: (f32, f32), y: (f32, f32)) {
    let (a, b) = l.sub(s, q, y);
    cuboid(t, look, a, b);
}

/// A door or drawer front standing 6 mm proud of the box, so a closed front
/// flush with the furniture around it still wins its pixels and shows a seam.
fn front_plate(t: &mut Target, look: &Look, l: &Local, h: f32) {
    let (w, y) = (l.width(), l.b.min.y);
    let inset = 0.006f32.min(0.02 * w).min(0.02 * h);
    let q = (inset, w - inset);
    sub_box(
        t,
        &look.dim(1.04),
        l,
        (-0.006, 0.0),
        q,
        (y + inset, y + h - inset),
    );
}

/// The base look of an object, with its state tints.
pub(super) fn look_of(o: &Object, room: RoomType) -> Look {
    let info = o.kind.info();
    let (c, t) = match (o.kind, room) {
        // Kitchens and bathrooms have tiled floors; living rooms and bedrooms wood.
        (ObjectType::Floor, RoomType::Kitchen) => ([196, 190, 178], crate::catalog::Texture::Tile),
        (ObjectType::Floor, RoomType::Bathroom) => ([222, 226, 230], crate::catalog::Texture::Tile),
        _ => (info.color, info.texture),
    };
    let mut rgb = [c[0] as f32, c[1] as f32, c[2] as f32];
    let mut tex = texture::index(t);
    let mut emissive = o.kind == ObjectType::Window;
    if o.state.cooked {
        rgb = [rgb[0] * 0.72, rgb[1] * 0.55, rgb[2] * 0.4];
    }
    if o.state.broken {
        rgb = [rgb[0] * 0.5, rgb[1] * 0.5, rgb[2] * 0.5];
    }
    if o.state.dirty {
        let brown = [110.0, 80.0, 45.0];
        for (x, b) in rgb.iter_mut().zip(brown) {
            *x = *x * 0.6 + b * 0.4;
        }
        tex = texture::DIRT;
    }
    if o.kind == ObjectType::StoveBurner && o.state.on {
        rgb = [240.0, 75.0, 30.0];
        emissive = true;
    }
    let inst = o.id.instance();
    Look {
        rgb,
        tex,
        inst,
        emissive,
        off: (inst.wrapping_mul(23) % 64) as f32,
    }
}

/// The box that bounds everything drawn for `o` (doors and trays swing out).
pub(super) fn bounds(o: &Object) -> Aabb {
    let b = o.aabb();
    let l = Local::new(b, o.yaw);
    let mut r = b;
    let out = match o.kind.info().shape {
        Shape::Cabinet if o.state.open => l.width() + 0.05,
        Shape::Drawer if o.state.open => l.depth() * 0.8 + 0.05,
        _ => 0.03,
    };
    let (a, z) = l.sub((-out, 0.0), (0.0, l.width()), (b.min.y, b.max.y));
    r = r.union(&Aabb { min: a, max: z });
    if o.kind == ObjectType::Laptop {
        r.max.y += l.depth();
    }
    let g = Vec3::new(0.01, 0.01, 0.01);
    Aabb {
        min: r.min - g,
        max: r.max + g,
    }
}

/// Draws one object.
pub(super) fn draw(t: &mut Target, o: &Object, room: RoomType) {
    let look = look_of(o, room);
    let b = o.aabb();
    let (a, z) = (b.min, b.max);
    let h = z.y - a.y;
    let l = Local::new(b, o.yaw);
    let (d, w) = (l.depth(), l.width());
    let handle = Look::plain([70.0, 70.0, 75.0], look.inst);
    match o.kind.info().shape {
        Shape::Box | Shape::Slab | Shape::Panel => {
            cuboid(t, &look, a, z);
            let screen = look.glow([150.0, 190.0, 235.0], texture::SCREEN);
            if o.kind == ObjectType::Television && o.state.on {
                let y = (a.y + 0.06 * h, z.y - 0.06 * h);
                sub_box(t, &screen, &l, (-0.004, 0.0), (0.04 * w, 0.96 * w), y);
            }
            if o.kind == ObjectType::Laptop && (o.state.open || o.state.on) {
                let top = z.y + 0.7 * d;
                sub_box(t, &look, &l, (d - 0.015, d), (0.0, w), (z.y, top));
                if o.state.on {
                    let y = (z.y + 0.02, top - 0.02);
                    sub_box(
                        t,
                        &screen,
                        &l,
                        (d - 0.018, d - 0.015),
                        (0.05 * w, 0.95 * w),
                        y,
                    );
                }
            }
        }
        Shape::Cylinder => {
            let (sx, sy, sz) = (o.size.x, o.size.y, o.size.z);
            let ax = if sx > 2.0 * sy && sx > 2.0 * sz {
                0
            } else if sz > 2.0 * sy && sz > 2.0 * sx {
                2
            } else {
                1
            };
            let liquid = o.state.liquid.map(|lq| {
                let rgb = match lq {
                    Liquid::Water => [70.0, 130.0, 225.0],
                    Liquid::Coffee => [95.0, 58.0, 30.0],
                    Liquid::Wine => [120.0, 20.0, 45.0],
                };
                Look {
                    emissive: false,
                    tex: 0,
                    rgb,
                    ..look
                }
            });
            cylinder(t, &look, b, ax, liquid);
        }
        Shape::Sphere => sphere(t, &look, b),
        Shape::Table => {
            let tt = 0.05f32.min(0.15 * h);
            cuboid(t, &look, Vec3::new(a.x, z.y - tt, a.z), z);
            let leg = 0.06f32.min(0.15 * o.size.x.min(o.size.z));
            let (i, ly) = (0.02f32.min(0.05 * o.size.x.min(o.size.z)), z.y - tt);
            for (x0, z0) in [
                (a.x + i, a.z + i),
                (z.x - i - leg, a.z + i),
                (a.x + i, z.z - i - leg),
                (z.x - i - leg, z.z - i - leg),
            ] {
                cuboid(
                    t,
                    &look,
                    Vec3::new(x0, a.y, z0),
                    Vec3::new(x0 + leg, ly, z0 + leg),
                );
            }
        }
        Shape::Cabinet => {
            let wall = wall_of(o);
            let y = (a.y, z.y);
            if o.state.open {
                let floor = 0.04f32.min(0.2 * h);
                let top = wall.min(0.1 * h);
                sub_box(t, &look, &l, (d - wall, d), (0.0, w), y);
                sub_box(t, &look, &l, (0.0, d), (0.0, wall), y);
                sub_box(t, &look, &l, (0.0, d), (w - wall, w), y);
                sub_box(t, &look, &l, (0.0, d), (0.0, w), (a.y, a.y + floor));
                sub_box(t, &look, &l, (0.0, d), (0.0, w), (z.y - top, z.y));
                // A darker lining on the inner back wall reads as "inside".
                let inner = look.dim(0.7);
                let yi = (a.y + floor, z.y - top);
                sub_box(
                    t,
                    &inner,
                    &l,
                    (d - wall - 0.002, d - wall),
                    (wall, w - wall),
                    yi,
                );
                let dt = wall.max(0.015);
                sub_box(t, &look, &l, (-w, 0.0), (0.0, dt), y);
            } else {
                cuboid(t, &look, a, z);
                front_plate(t, &look, &l, h);
                let hw = 0.025f32.min(0.08 * w);
                let hy = if h > 1.0 {
                    (a.y + 0.45 * h, a.y + 0.75 * h)
                } else {
                    (a.y + 0.3 * h, a.y + 0.7 * h)
                };
                sub_box(t, &handle, &l, (-0.02, 0.0), (w - 2.0 * hw, w - hw), hy);
            }
        }
        Shape::Drawer => {
            let wall = wall_of(o);
            let floor = 0.04f32.min(0.2 * h);
            let ym = a.y + 0.5 * h;
            let hy = (ym - 0.015f32.min(0.1 * h), ym + 0.015f32.min(0.1 * h));
            if o.state.open {
                let s = 0.8 * d;
                let e = 0.004;
                let tray = (-s, d - s);
                sub_box(t, &look, &l, tray, (e, w - e), (a.y + e, a.y + floor));
                let yw = (a.y + floor, z.y - e);
                sub_box(t, &look, &l, (-s, -s + wall), (e, w - e), yw);
                sub_box(t, &look, &l, (d - s - wall, d - s), (e, w - e), yw);
                sub_box(t, &look, &l, tray, (e, wall), yw);
                sub_box(t, &look, &l, tray, (w - wall, w - e), yw);
                sub_box(t, &handle, &l, (-s - 0.02, -s), (0.4 * w, 0.6 * w), hy);
                // The emptied slot: a dark hollow.
                let hollow = look.dim(0.45);
                sub_box(t, &hollow, &l, (d - 0.002, d), (0.0, w), (a.y, z.y));
                sub_box(t, &hollow, &l, (0.0, d), (0.0, 0.002), (a.y, z.y));
                sub_box(t, &hollow, &l, (0.0, d), (w - 0.002, w), (a.y, z.y));
                sub_box(t, &hollow, &l, (0.0, d), (0.0, w), (z.y - 0.002, z.y));
                sub_box(t, &hollow, &l, (0.0, d), (0.0, w), (a.y, a.y + 0.002));
            } else {
                cuboid(t, &look, a, z);
                front_plate(t, &look, &l, h);
                sub_box(t, &handle, &l, (-0.02, 0.0), (0.4 * w, 0.6 * w), hy);
            }
        }
        Shape::Basin => {
            let floor = 0.02f32.min(0.2 * h);
            basin(t, &look, b, wall_of(o), floor);
        }
        Shape::Seat => {
            sub_box(t, &look, &l, (0.0, d), (0.0, w), (a.y, a.y + 0.5 * h));
            sub_box(t, &look, &l, (0.78 * d, d), (0.0, w), (a.y + 0.5 * h, z.y));
            if matches!(o.kind, ObjectType::Sofa | ObjectType::ArmChair) {
                let arm = 0.18f32.min(0.15 * w);
                let ya = (a.y + 0.5 * h, a.y + 0.7 * h);
                sub_box(t, &look, &l, (0.0, 0.78 * d), (0.0, arm), ya);
                sub_box(t, &look, &l, (0.0, 0.78 * d), (w - arm, w), ya);
            }
        }
    }
}
