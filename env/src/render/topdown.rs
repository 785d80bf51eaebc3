//! Images for people: an orthographic top-down map and side-by-side
//! composition.
//!
//! The map puts +z up and +x right (north up), so the agent's heading reads as a
//! compass bearing: heading 0 points up, 90 right.

use crate::catalog::ObjectType;
use crate::world::World;

struct Canvas {
    w: usize,
    h: usize,
    px: Vec<u8>,
}

impl Canvas {
    fn put(&mut self, x: i64, y: i64, c: [u8; 3]) {
        if x >= 0 && y >= 0 && (x as usize) < self.w && (y as usize) < self.h {
            let k = (y as usize * self.w + x as usize) * 3;
            self.px[k..k + 3].copy_from_slice(&c);
        }
    }
    fn rect(&mut self, x0: i64, y0: i64, x1: i64, y1: i64, fill: Option<[u8; 3]>, line: [u8; 3]) {
        for y in y0..=y1 {
            for x in x0..=x1 {
                let edge = x == x0 || x == x1 || y == y0 || y == y1;
                match (edge, fill) {
                    (true, _) => self.put(x, y, line),
                    (false, Some(f)) => self.put(x, y, f),
                    _ => {}
                }
            }
        }
    }
}

fn shade(c: [u8; 3], k: f32) -> [u8; 3] {
    [
        (c[0] as f32 * k).min(255.0) as u8,
        (c[1] as f32 * k).min(255.0) as u8,
        (c[2] as f32 * k).min(255.0) as u8,
    ]
}

/// An orthographic map of the room at `px_per_metre`: floor, walls, furniture
/// footprints (filled, outlined), small objects as small filled rectangles and
/// the agent as a red triangle along its heading. Returns (width, height, rgb).
pub fn top_down(world: &World, px_per_metre: f32) -> (usize, usize, Vec<u8>) {
    let s = px_per_metre.max(1.0);
    let (w, h) = (
        ((world.room.width * s).ceil() as usize).max(1),
        ((world.room.depth * s).ceil() as usize).max(1),
    );
    let mut c = Canvas {
        w,
        h,
        px: vec![0; w * h * 3],
    };
    let floor = ObjectType::Floor.info().color;
    for p in c.px.chunks_exact_mut(3) {
        p.copy_from_slice(&floor);
    }
    let to_px = |x: f32, z: f32| ((x * s).floor() as i64, (h as f32 - z * s).floor() as i64);
    // Furniture by height, then walls, then small objects on top.
    let mut order: Vec<&crate::world::Object> = world
        .live()
        .filter(|o| o.kind != ObjectType::Floor && !world.is_hidden(o.id))
        .collect();
    let class = |o: &crate::world::Object| match (o.kind == ObjectType::Wall, o.is_fixed()) {
        (true, _) => 1,
        (false, true) => 0,
        (false, false) => 2,
    };
    order.sort_by(|a, b| (class(a).cmp(&class(b))).then(a.aabb().max.y.total_cmp(&b.aabb().max.y)));
    for o in order {
        let b = o.aabb();
        let (x0, y1) = to_px(b.min.x, b.min.z);
        let (x1, y0) = to_px(b.max.x, b.max.z);
        let col = o.kind.info().color;
        if o.kind == ObjectType::Wall {
            c.rect(x0, y0, x1, y1, Some([70, 70, 78]), [40, 40, 46]);
        } else if o.is_fixed() {
            c.rect(x0, y0, x1, y1, Some(shade(col, 0.9)), shade(col, 0.45));
        } else {
            let (cx, cy) = ((x0 + x1) / 2, (y0 + y1) / 2);
            let r = (((x1 - x0).max(y1 - y0)) / 2).max(1);
            c.rect(cx - r, cy - r, cx + r, cy + r, Some(col), [20, 20, 20]);
        }
    }
    // The agent: a triangle with its apex along the heading.
    let a = &world.agent;
    let p = a.position();
    let (fx, fz) = crate::geom::heading_dir(a.heading);
    let (ax, ay) = ((p.x * s), (h as f32 - p.z * s));
    let r = (0.2 * s).max(4.0);
    let (dx, dy) = (fx as f32, -(fz as f32));
    let tip = (ax + dx * r, ay + dy * r);
    let l = (
        ax - dx * r * 0.6 - dy * r * 0.6,
        ay - dy * r * 0.6 + dx * r * 0.6,
    );
    let rr = (
        ax - dx * r * 0.6 + dy * r * 0.6,
        ay - dy * r * 0.6 - dx * r * 0.6,
    );
    let edge = |a: (f32, f32), b: (f32, f32), p: (f32, f32)| {
        (b.0 - a.0) * (p.1 - a.1) - (b.1 - a.1) * (p.0 - a.0)
    };
    let (minx, maxx) = (
        tip.0.min(l.0).min(rr.0) as i64,
        tip.0.max(l.0).max(rr.0) as i64 + 1,
    );
    let (miny, maxy) = (
        tip.1.min(l.1).min(rr.1) as i64,
        tip.1.max(l.1).max(rr.1) as i64 + 1,
    );
    for y in miny..=maxy {
        for x in minx..=maxx {
            let q = (x as f32 + 0.5, y as f32 + 0.5);
            let e = [edge(tip, l, q), edge(l, rr, q), edge(rr, tip, q)];
            if e.iter().all(|v| *v >= 0.0) || e.iter().all(|v| *v <= 0.0) {
                c.put(x, y, [220, 30, 30]);
            }
        }
    }
    (w, h, c.px)
}

/// Places two RGB images side by side (`(width, height, rgb)` each), with a
/// 4-pixel gap; the shorter one is padded at the bottom. Returns (width, height, rgb).
pub fn side_by_side(
    left: (usize, usize, &[u8]),
    right: (usize, usize, &[u8]),
) -> (usize, usize, Vec<u8>) {
    const GAP: usize = 4;
    const PAD: [u8; 3] = [24, 24, 28];
    let h = left.1.max(right.1);
    let w = left.0 + GAP + right.0;
    let mut out: Vec<u8> = PAD.iter().copied().cycle().take(w * h * 3).collect();
    for (img, x_off) in [(left, 0), (right, left.0 + GAP)] {
        let (iw, ih, px) = img;
        if px.len() < iw * ih * 3 {
            continue;
        }
        for y in 0..ih {
            let src = &px[y * iw * 3..(y + 1) * iw * 3];
            let d = (y * w + x_off) * 3;
            out[d..d + iw * 3].copy_from_slice(src);
        }
    }
    (w, h, out)
}
