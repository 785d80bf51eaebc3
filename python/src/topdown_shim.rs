//! A stand-in for `hearth_env::render::top_down` until the renderer provides it:
//! the same signature, `(width, height, rgb)` for a north-up map of the room at
//! `px_per_metre` (x to the right, z downwards), drawn from object boxes.
//!
//! Delete this file and call `hearth_env::render::top_down` once it exists.

use hearth_env::world::World;

/// Draws the room from above: floor, furniture and objects as their boxes in
/// catalog colours (taller objects over lower ones), the agent as a dark disc
/// with a heading tick.
pub fn top_down(world: &World, px_per_metre: f32) -> (usize, usize, Vec<u8>) {
    let w = ((world.room.width * px_per_metre).ceil() as usize).max(1);
    let h = ((world.room.depth * px_per_metre).ceil() as usize).max(1);
    let mut rgb = vec![0u8; w * h * 3];
    let mut top = vec![f32::NEG_INFINITY; w * h];
    let mut put = |x: usize, y: usize, c: [u8; 3], z: f32, rgb: &mut Vec<u8>| {
        let i = y * w + x;
        if z >= top[i] {
            top[i] = z;
            rgb[i * 3..i * 3 + 3].copy_from_slice(&c);
        }
    };
    for y in 0..h {
        for x in 0..w {
            put(x, y, [200, 195, 185], -1.0, &mut rgb);
        }
    }
    let to_px = |m: f32, n: usize| ((m * px_per_metre).floor().max(0.0) as usize).min(n);
    for o in world.live() {
        if matches!(o.kind, hearth_env::ObjectType::Floor) || world.is_hidden(o.id) {
            continue;
        }
        let b = o.aabb();
        let c = o.kind.info().color;
        let (x0, x1) = (to_px(b.min.x, w), to_px(b.max.x, w));
        let (y0, y1) = (to_px(b.min.z, h), to_px(b.max.z, h));
        for y in y0..y1.max(y0 + 1).min(h) {
            for x in x0..x1.max(x0 + 1).min(w) {
                let edge = x == x0 || y == y0 || x + 1 >= x1 || y + 1 >= y1;
                let shade = if edge { c.map(|v| v / 2) } else { c };
                put(x, y, shade, b.max.y, &mut rgb);
            }
        }
    }
    let a = world.agent.position();
    let f = world.agent.forward();
    let r = 0.18 * px_per_metre;
    let (cx, cy) = (a.x * px_per_metre, a.z * px_per_metre);
    for y in 0..h {
        for x in 0..w {
            let (dx, dy) = (x as f32 + 0.5 - cx, y as f32 + 0.5 - cy);
            let along = dx * f.x + dy * f.z;
            let across = (dx * f.z - dy * f.x).abs();
            if dx * dx + dy * dy <= r * r {
                put(x, y, [40, 40, 160], f32::INFINITY, &mut rgb);
            } else if along > 0.0 && along <= 2.0 * r && across <= 0.05 * px_per_metre + 0.5 {
                put(x, y, [220, 40, 40], f32::INFINITY, &mut rgb);
            }
        }
    }
    (w, h, rgb)
}
