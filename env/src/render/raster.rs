//! The triangle rasterizer: camera-space transform, near-plane clipping,
//! fixed-point edge functions and a z-buffer of `1 / z`.
//!
//! Invariants that make [`render_region`](super::render_region) bit-identical to
//! the same rectangle of a full [`render`](super::render):
//! - edge functions are exact 64-bit integers (8 sub-pixel bits), so stepping
//!   from any start pixel gives the same values;
//! - the interpolated `1 / z` at pixel (i, j) is `row(j) + a * i`, a function of
//!   the absolute pixel only, never of where the traversal started;
//! - geometry is emitted in the same order whatever the rectangle, and objects
//!   are only skipped when they provably cover no pixel of it.

use super::View;
use crate::geom::Vec3;

/// Near clipping plane (metres along the view axis).
pub(super) const NEAR: f32 = 0.05;
/// Sub-pixel resolution of the fixed-point vertex positions.
const SUB: f64 = 256.0;
const SUBI: i64 = 256;
/// Largest convex polygon accepted by [`Target::poly`] (after clipping +1).
pub(super) const MAX_POLY: usize = 16;
/// Fixed-point coordinates are clamped here (1M pixels, far beyond any sane image),
/// which keeps every edge-function product inside an `i64`.
const LIMIT: f64 = (1i64 << 28) as f64;

/// A surface material: what a pixel that a face wins turns into.
///
/// Texture coordinates are expressed per pixel ray: with the unnormalised ray
/// `dir = fwd + up * sy + right * sx` and planar depth `d`, the surface point is
/// `eye + dir * d`, so `u = u[0] + d * (u[1] + sy * u[2] + sx * u[3])`.
#[derive(Clone, Copy, Debug)]
pub(super) struct Mat {
    /// Shaded colour in 8.8 fixed point per texel unit (`c * shade * 256 / UNIT`).
    pub rgb: [u32; 3],
    /// The flat colour (used when `tex` is `None`).
    pub flat: [u8; 3],
    /// Start of the texture tile in the tile table, `None` for plain faces.
    pub tex: Option<usize>,
    /// Texture u coefficients (texels).
    pub u: [f32; 4],
    /// Texture v coefficients (texels).
    pub v: [f32; 4],
    /// Instance id written for this face.
    pub instance: u32,
}

/// Pixel coordinate to fixed point, rounded to the nearest step. Truncation of
/// a positive number is a floor, so offsetting by `LIMIT` rounds without a libm
/// call; the result is clamped to +-`LIMIT`.
#[inline]
fn snap(x: f64) -> i64 {
    ((x * SUB).clamp(-LIMIT, LIMIT) + LIMIT + 0.5) as i64 - LIMIT as i64
}

/// A projected vertex: fixed-point screen position and `1 / z`.
#[derive(Clone, Copy, Default)]
struct Sv {
    x: i64,
    y: i64,
    w: f64,
}

/// One polygon edge as an integer half-plane over pixel indices.
#[derive(Clone, Copy, Default)]
struct Edge {
    /// Change of the edge function per pixel column.
    s: i64,
    /// Edge function at pixel (0, 0).
    c: i64,
    /// Change per pixel row.
    cy: i64,
    /// 1 / s, for the span estimate (exactness comes from the integer fix-up).
    inv: f64,
    /// Fixed-point rows the edge spans.
    ylo: i64,
    yhi: i64,
}

/// The render target of one call: a pixel rectangle of the camera's image.
pub(super) struct Target<'a> {
    /// The camera.
    pub view: View,
    /// Scissor rectangle [x0, x1) x [y0, y1) in absolute pixels.
    pub x0: i32,
    pub y0: i32,
    pub x1: i32,
    pub y1: i32,
    /// `1 / z` per pixel of the rectangle (0 = empty), row-major, rectangle-sized.
    pub w: &'a mut [f32],
    /// Material index + 1 per pixel (0 = empty).
    pub id: &'a mut [u32],
    /// Materials referenced by `id`.
    pub mats: &'a mut Vec<Mat>,
}

impl Target<'_> {
    /// Registers a material and returns the value written into `id`.
    pub fn push_mat(&mut self, m: Mat) -> u32 {
        self.mats.push(m);
        self.mats.len() as u32
    }

    /// Draws a convex planar polygon (world space, at most [`MAX_POLY`] points)
    /// with material `mat` (a value from [`Target::push_mat`]). No face culling.
    pub fn poly(&mut self, pts: &[Vec3], mat: u32) {
        let n = pts.len().min(MAX_POLY);
        if n < 3 {
            return;
        }
        let mut cam = [[0f32; 3]; MAX_POLY];
        let mut any_in = false;
        for (c, p) in cam.iter_mut().zip(pts) {
            *c = self.view.cam_of(*p);
            any_in |= c[2] >= NEAR;
        }
        if !any_in {
            return;
        }
        // Sutherland-Hodgman against z = NEAR.
        let mut clip = [[0f32; 3]; MAX_POLY + 2];
        let mut m = 0;
        for i in 0..n {
            let p = cam[i];
            let q = cam[(i + 1) % n];
            let (pin, qin) = (p[2] >= NEAR, q[2] >= NEAR);
            if pin {
                clip[m] = p;
                m += 1;
            }
            if pin != qin {
                let t = (NEAR - p[2]) / (q[2] - p[2]);
                clip[m] = [p[0] + (q[0] - p[0]) * t, p[1] + (q[1] - p[1]) * t, NEAR];
                m += 1;
            }
        }
        if m < 3 {
            return;
        }
        let v = &self.view;
        let mut sv = [Sv::default(); MAX_POLY + 2];
        let (mut minx, mut maxx, mut miny, mut maxy) = (i64::MAX, i64::MIN, i64::MAX, i64::MIN);
        for (s, c) in sv.iter_mut().zip(&clip[..m]) {
            let iz = 1.0 / c[2] as f64;
            let sx = v.cx as f64 + c[0] as f64 * iz * v.f as f64;
            let sy = v.cy as f64 - c[1] as f64 * iz * v.f as f64;
            s.x = snap(sx);
            s.y = snap(sy);
            s.w = iz;
            minx = minx.min(s.x);
            maxx = maxx.max(s.x);
            miny = miny.min(s.y);
            maxy = maxy.max(s.y);
        }
        // Reject polygons whose bounds miss every pixel centre of the rectangle.
        let lo = |a: i32| a as i64 * SUBI + SUBI / 2;
        if maxx < lo(self.x0)
            || minx > lo(self.x1 - 1)
            || maxy < lo(self.y0)
            || miny > lo(self.y1 - 1)
        {
            return;
        }
        self.fill(&mut sv[..m], mat);
    }

    /// Scan-converts a convex polygon (either winding): per row, the exact
    /// integer span where every edge function is >= 0, then a depth test per pixel.
    fn fill(&mut self, v: &mut [Sv], mat: u32) {
        let m = v.len();
        let cross = |a: Sv, b: Sv, c: Sv| {
            (b.x - a.x) as i128 * (c.y - a.y) as i128 - (b.y - a.y) as i128 * (c.x - a.x) as i128
        };
        let mut area = 0i128;
        let mut best = (0i128, 1usize);
        for k in 1..m - 1 {
            let t = cross(v[0], v[k], v[k + 1]);
            area += t;
            if t.abs() > best.0.abs() {
                best = (t, k);
            }
        }
        if area == 0 || best.0 == 0 {
            return;
        }
        // Plane of 1/z through the widest fan triangle (any three vertices span it).
        let (p0, p1, p2) = (v[0], v[best.1], v[best.1 + 1]);
        if area < 0 {
            v.reverse();
        }
        // Rows whose centres (j * SUB + SUB / 2) lie in the bounds.
        let first = |q: i64| (q - SUBI / 2 + SUBI - 1).div_euclid(SUBI);
        let last = |q: i64| (q - SUBI / 2).div_euclid(SUBI);
        let (mut miny, mut maxy) = (i64::MAX, i64::MIN);
        for p in v.iter() {
            miny = miny.min(p.y);
            maxy = maxy.max(p.y);
        }
        let j0 = first(miny).max(self.y0 as i64);
        let j1 = last(maxy).min(self.y1 as i64 - 1);
        if j0 > j1 {
            return;
        }
        // Edge k: E(i, j) = s * i + c + cy * j >= 0 (top-left rule in the bias).
        // On a row, only the edges spanning its centre bound a convex polygon's span.
        let mut edges = [Edge::default(); MAX_POLY + 2];
        for k in 0..m {
            let (a, b) = (v[k], v[(k + 1) % m]);
            let (dx, dy) = (b.x - a.x, b.y - a.y);
            let (ea, eb) = (-dy, dx);
            let bias = if dy < 0 || (dy == 0 && dx > 0) { 0 } else { -1 };
            let s = ea * SUBI;
            edges[k] = Edge {
                s,
                c: ea * (SUBI / 2 - a.x) + eb * (SUBI / 2 - a.y) + bias,
                cy: eb * SUBI,
                inv: if s != 0 { 1.0 / s as f64 } else { 0.0 },
                ylo: a.y.min(b.y),
                yhi: a.y.max(b.y),
            };
        }
        let edges = &edges[..m];
        let (x0, y0) = (p0.x as f64 / SUB, p0.y as f64 / SUB);
        let (x1, y1) = (p1.x as f64 / SUB - x0, p1.y as f64 / SUB - y0);
        let (x2, y2) = (p2.x as f64 / SUB - x0, p2.y as f64 / SUB - y0);
        let (w1, w2) = (p1.w - p0.w, p2.w - p0.w);
        let det = x1 * y2 - x2 * y1;
        let wa = (w1 * y2 - w2 * y1) / det;
        let wb = (w2 * x1 - w1 * x2) / det;
        let wa32 = wa as f32;
        let (ci0, ci1) = (self.x0 as i64, self.x1 as i64 - 1);
        let stride = (self.x1 - self.x0) as usize;
        'rows: for j in j0..=j1 {
            let (mut lo, mut hi) = (ci0, ci1);
            let py = j * SUBI + SUBI / 2;
            // The estimates below are truncated, not rounded: the integer fix-up
            // loops make every span exact whatever the estimate.
            for e in edges {
                if py < e.ylo || py > e.yhi {
                    continue;
                }
                let (s, inv) = (e.s, e.inv);
                let c = e.c + e.cy * j;
                let f = |i: i64| s * i + c >= 0;
                if s > 0 {
                    let mut i = (-c as f64 * inv).clamp((lo - 1) as f64, (hi + 1) as f64) as i64;
                    while i <= hi && !f(i) {
                        i += 1;
                    }
                    while i > lo && f(i - 1) {
                        i -= 1;
                    }
                    lo = lo.max(i);
                } else if s < 0 {
                    let mut i = (-c as f64 * inv).clamp((lo - 1) as f64, (hi + 1) as f64) as i64;
                    while i >= lo && !f(i) {
                        i -= 1;
                    }
                    while i < hi && f(i + 1) {
                        i += 1;
                    }
                    hi = hi.min(i);
                } else if c < 0 {
                    continue 'rows;
                }
                if lo > hi {
                    continue 'rows;
                }
            }
            let wrow = (p0.w + wa * (0.5 - x0) + wb * (j as f64 + 0.5 - y0)) as f32;
            let row = (j - self.y0 as i64) as usize * stride;
            let (a, b) = ((lo - ci0) as usize, (hi - ci0) as usize + 1);
            let zrow = &mut self.w[row + a..row + b];
            let irow = &mut self.id[row + a..row + b];
            depth_test(zrow, irow, wrow, wa32, lo as f32, mat);
        }
    }
}

/// The depth test of one span: pixel `k` takes `1 / z = wrow + wa * (lo + k)` and
/// `mat` where that is nearer than what it holds. Column indices are exact
/// integers in f32 (< 2^24), so `lo + k` is the column itself and the depth stays
/// start-independent; four pixels at a time with SSE2 (every x86-64 has it), the
/// same IEEE operations in the same order as one at a time, so the same bits.
#[inline]
fn depth_test(z: &mut [f32], id: &mut [u32], wrow: f32, wa: f32, lo: f32, mat: u32) {
    let n = z.len().min(id.len());
    #[allow(unused_mut)]
    let mut done = 0;
    #[cfg(target_arch = "x86_64")]
    {
        use std::arch::x86_64::*;
        // SAFETY: SSE2 is part of the x86-64 baseline; every load and store below
        // stays inside `z[..n]` and `id[..n]` (k + 4 <= n).
        unsafe {
            let (vw, va, vm) = (
                _mm_set1_ps(wrow),
                _mm_set1_ps(wa),
                _mm_set1_epi32(mat as i32),
            );
            let mut col = _mm_add_ps(_mm_set1_ps(lo), _mm_setr_ps(0.0, 1.0, 2.0, 3.0));
            let four = _mm_set1_ps(4.0);
            while done + 4 <= n {
                let zp = z.as_mut_ptr().add(done);
                let ip = id.as_mut_ptr().add(done) as *mut __m128i;
                let w = _mm_add_ps(vw, _mm_mul_ps(va, col));
                let old = _mm_loadu_ps(zp);
                let win = _mm_cmpgt_ps(w, old);
                _mm_storeu_ps(zp, _mm_or_ps(_mm_and_ps(win, w), _mm_andnot_ps(win, old)));
                let wi = _mm_castps_si128(win);
                let oi = _mm_loadu_si128(ip);
                _mm_storeu_si128(
                    ip,
                    _mm_or_si128(_mm_and_si128(wi, vm), _mm_andnot_si128(wi, oi)),
                );
                col = _mm_add_ps(col, four);
                done += 4;
            }
        }
    }
    for k in done..n {
        let w = wrow + wa * (lo + k as f32);
        if w > z[k] {
            z[k] = w;
            id[k] = mat;
        }
    }
}
