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
/// Fixed-point coordinates are clamped here (4M pixels, far beyond any sane image),
/// which keeps every edge-function product inside an `i64`.
const LIMIT: f64 = (1i64 << 30) as f64;

/// A surface material: what a pixel that a face wins turns into.
#[derive(Clone, Copy, Debug)]
pub(super) struct Mat {
    /// Shaded colour, already divided by the texture's unit value.
    pub rgb: [f32; 3],
    /// Texture tile index (see `texture`).
    pub tex: u8,
    /// Texture u coordinate = p . u[0..3] + u[3] (texels).
    pub u: [f32; 4],
    /// Texture v coordinate = p . v[0..3] + v[3] (texels).
    pub v: [f32; 4],
    /// Instance id written for this face.
    pub instance: u32,
}

/// A projected vertex: fixed-point screen position and `1 / z`.
#[derive(Clone, Copy, Default)]
struct Sv {
    x: i64,
    y: i64,
    w: f64,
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
            *c = self.view.to_cam(*p);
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
            s.x = (sx * SUB).round().clamp(-LIMIT, LIMIT) as i64;
            s.y = (sy * SUB).round().clamp(-LIMIT, LIMIT) as i64;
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
        for k in 1..m - 1 {
            self.tri(sv[0], sv[k], sv[k + 1], mat);
        }
    }

    /// Rasterizes one triangle (either winding).
    fn tri(&mut self, v0: Sv, mut v1: Sv, mut v2: Sv, mat: u32) {
        let mut area = (v1.x - v0.x) as i128 * (v2.y - v0.y) as i128
            - (v1.y - v0.y) as i128 * (v2.x - v0.x) as i128;
        if area == 0 {
            return;
        }
        if area < 0 {
            std::mem::swap(&mut v1, &mut v2);
            area = -area;
        }
        let _ = area;
        // Pixel range whose centres (i * SUB + SUB / 2) lie in the bounds.
        let minx = v0.x.min(v1.x).min(v2.x);
        let maxx = v0.x.max(v1.x).max(v2.x);
        let miny = v0.y.min(v1.y).min(v2.y);
        let maxy = v0.y.max(v1.y).max(v2.y);
        let first = |m: i64| (m - SUBI / 2 + SUBI - 1).div_euclid(SUBI);
        let last = |m: i64| (m - SUBI / 2).div_euclid(SUBI);
        let i0 = first(minx).max(self.x0 as i64);
        let i1 = last(maxx).min(self.x1 as i64 - 1);
        let j0 = first(miny).max(self.y0 as i64);
        let j1 = last(maxy).min(self.y1 as i64 - 1);
        if i0 > i1 || j0 > j1 {
            return;
        }
        // Edge functions E(p) = A (p.x - a.x) + B (p.y - a.y), >= 0 inside; the
        // top-left rule drops pixels exactly on right and bottom edges.
        let edge = |a: Sv, b: Sv| {
            let (dx, dy) = (b.x - a.x, b.y - a.y);
            let (ea, eb) = (-dy, dx);
            let bias = if dy < 0 || (dy == 0 && dx > 0) { 0 } else { -1 };
            let px = i0 * SUBI + SUBI / 2;
            let py = j0 * SUBI + SUBI / 2;
            let start = ea * (px - a.x) + eb * (py - a.y) + bias;
            (start, ea * SUBI, eb * SUBI)
        };
        let (mut r0, s0x, s0y) = edge(v0, v1);
        let (mut r1, s1x, s1y) = edge(v1, v2);
        let (mut r2, s2x, s2y) = edge(v2, v0);
        // Plane of 1/z over pixel coordinates, relative to v0.
        let (x0, y0) = (v0.x as f64 / SUB, v0.y as f64 / SUB);
        let (x1, y1) = (v1.x as f64 / SUB - x0, v1.y as f64 / SUB - y0);
        let (x2, y2) = (v2.x as f64 / SUB - x0, v2.y as f64 / SUB - y0);
        let (w1, w2) = (v1.w - v0.w, v2.w - v0.w);
        let det = x1 * y2 - x2 * y1;
        let wa = (w1 * y2 - w2 * y1) / det;
        let wb = (w2 * x1 - w1 * x2) / det;
        let wa32 = wa as f32;
        let stride = (self.x1 - self.x0) as usize;
        let cols = (i0 - self.x0 as i64) as usize..=(i1 - self.x0 as i64) as usize;
        for j in j0..=j1 {
            let wrow = (v0.w + wa * (0.0 - x0) + wb * (j as f64 + 0.5 - y0) + wa * 0.5) as f32;
            let row = (j - self.y0 as i64) as usize * stride;
            let zrow = &mut self.w[row..row + stride][cols.clone()];
            let irow = &mut self.id[row..row + stride][cols.clone()];
            let (mut e0, mut e1, mut e2) = (r0, r1, r2);
            let mut fi = i0 as f32;
            for (z, id) in zrow.iter_mut().zip(irow.iter_mut()) {
                if (e0 | e1 | e2) >= 0 {
                    let w = wrow + wa32 * fi;
                    if w > *z {
                        *z = w;
                        *id = mat;
                    }
                }
                e0 += s0x;
                e1 += s1x;
                e2 += s2x;
                fi += 1.0;
            }
            r0 += s0y;
            r1 += s1y;
            r2 += s2y;
        }
    }
}
