//! Bedroom floorplans: a bed with its head against a wall and side tables
//! beside it (one with a desk lamp), a desk with a chair facing it, a dresser
//! of drawers, shelves, a laundry hamper, a garbage can, sometimes a safe, and
//! mirrors, pictures, windows and blinds on the walls. Every bedroom has
//! drawers (in the dresser, or under the desk top).

use super::layout::{boxed, round5, wall_box, Builder, Side};
use super::living::{along_t, shelves, windows};
use crate::catalog::ObjectType as T;
use crate::world::ObjectId;

/// Builds a bedroom; `None` when this attempt's layout does not fit.
pub fn build(b: &mut Builder) -> Option<()> {
    let r = b.room();
    let bed_w = round5(b.uniform(1.2, 1.8));
    let bed_l = round5(b.uniform(1.9, 2.1));
    let side = b.side();
    let (bed, bed_side) = b.on_wall(
        T::Bed,
        &[side, side.opposite()],
        bed_w,
        bed_l,
        0.0,
        0.55,
        0.6,
        30,
    )?;
    let bt = along_t(b, bed, bed_side);
    let mut lamp_table = None;
    for dir in [-1.0f32, 1.0] {
        let w = round5(b.uniform(0.4, 0.5));
        let t = bt + dir * (bed_w / 2.0 + 0.05 + w / 2.0);
        let bx = wall_box(&r, bed_side, t, w, 0.4, 0.0, 0.55, 0.0);
        if (lamp_table.is_none() || b.chance(0.6)) && b.is_free(&bx, 0.0) {
            let id = b.put(T::SideTable, bx, bed_side.yaw(), true, None);
            lamp_table.get_or_insert(id);
        }
    }
    let desk = desk(b);
    if let Some(t) = lamp_table.or(desk) {
        let tb = b.world.obj(t).aabb();
        let c = tb.center();
        let lb = boxed(
            c.x - 0.09,
            c.z - 0.09,
            c.x + 0.09,
            c.z + 0.09,
            tb.max.y,
            0.45,
        );
        if b.is_free(&lb, 0.0) {
            let lamp = b.put(T::DeskLamp, lb, b.world.obj(t).yaw, true, None);
            b.hosts[lamp.index()] = Some(t);
        }
    }
    let has_dresser = b.chance(0.8) && dresser(b).is_some();
    if !has_dresser {
        let d = desk?;
        desk_drawer(b, d)?;
    } else if let Some(d) = desk {
        if b.chance(0.4) {
            desk_drawer(b, d);
        }
    }
    shelves(b, 0.6);
    if b.chance(0.7) {
        b.on_wall(T::LaundryHamper, &Side::ALL, 0.45, 0.4, 0.0, 0.6, 0.05, 20);
    }
    b.on_wall(T::GarbageCan, &Side::ALL, 0.35, 0.35, 0.0, 0.5, 0.05, 30)?;
    if b.chance(0.35) {
        b.on_wall(T::Safe, &Side::ALL, 0.45, 0.45, 0.0, 0.45, 0.05, 20);
    }
    if b.chance(0.5) {
        b.panel(T::Mirror, 0.6, 1.1, 0.8, 20);
    }
    if b.chance(0.6) {
        let w = round5(b.uniform(0.6, 1.0));
        b.panel(T::Painting, w, 1.3, 0.6, 20);
    }
    windows(b, 0.7);
    if b.chance(0.3) {
        b.on_wall(T::HousePlant, &Side::ALL, 0.35, 0.35, 0.0, 0.7, 0.05, 20);
    }
    Some(())
}

/// A desk against a wall with a chair in front of it facing it.
fn desk(b: &mut Builder) -> Option<ObjectId> {
    let r = b.room();
    let w = round5(b.uniform(1.0, 1.4));
    let d = round5(b.uniform(0.6, 0.7));
    let (desk, side) = b.on_wall(T::Desk, &Side::ALL, w, d, 0.0, 0.75, 0.1, 30)?;
    let t = along_t(b, desk, side);
    let bx = wall_box(&r, side, t, 0.45, 0.45, 0.0, 0.9, d + 0.05);
    b.try_put(T::Chair, bx, side.opposite().yaw(), 0.0);
    Some(desk)
}

/// A drawer hanging under one end of the desk top (its front 1 cm proud).
fn desk_drawer(b: &mut Builder, desk: ObjectId) -> Option<ObjectId> {
    let r = b.room();
    let o = b.world.obj(desk).clone();
    let side = side_of(o.yaw);
    let (len, depth) = if o.yaw.is_multiple_of(2) {
        (o.size.x, o.size.z)
    } else {
        (o.size.z, o.size.x)
    };
    let t = if side.along_x() { o.pos.x } else { o.pos.z };
    let dir = if b.chance(0.5) { -1.0 } else { 1.0 };
    let tt = t + dir * (len / 2.0 - 0.25);
    let top = o.pos.y + o.size.y - 0.04;
    let bx = wall_box(&r, side, tt, 0.4, depth - 0.04, top - 0.15, 0.15, 0.05);
    let id = b.put(T::Drawer, bx, o.yaw, true, Some(desk));
    Some(id)
}

/// The wall a piece of this yaw stands against.
pub fn side_of(yaw: u8) -> Side {
    match yaw % 4 {
        0 => Side::North,
        1 => Side::East,
        2 => Side::South,
        _ => Side::West,
    }
}

/// A dresser: a top over two columns (one when narrow) of three drawers.
pub fn dresser(b: &mut Builder) -> Option<ObjectId> {
    let r = b.room();
    let w = round5(b.uniform(0.9, 1.4));
    let h = round5(b.uniform(0.8, 0.9));
    let d = 0.5;
    for _ in 0..30 {
        let side = b.side();
        let len = b.wall_len(side);
        if len < w + 0.1 {
            continue;
        }
        let t = b.uniform(w / 2.0, len - w / 2.0);
        let body = wall_box(&r, side, t, w, d, 0.0, h, 0.0);
        if !b.is_free(&body, 0.1) {
            continue;
        }
        let top = wall_box(&r, side, t, w, d, h - 0.04, 0.04, 0.0);
        let dresser = b.put(T::Dresser, top, side.yaw(), true, None);
        let cols = if w >= 1.1 { 2 } else { 1 };
        let cw = w / cols as f32;
        let rh = (h - 0.05) / 3.0;
        for c in 0..cols {
            let ct = t - w / 2.0 + cw * (c as f32 + 0.5);
            for row in 0..3 {
                let y0 = row as f32 * rh;
                let bx = wall_box(&r, side, ct, cw - 0.01, d - 0.02, y0, rh - 0.01, 0.0);
                b.put(T::Drawer, bx, side.yaw(), true, None);
            }
        }
        if b.chance(0.4) {
            let mb = wall_box(&r, side, t, 0.6, 0.02, h + 0.3, 0.8, 0.0);
            b.try_put(T::Mirror, mb, side.yaw(), 0.0);
        }
        return Some(dresser);
    }
    None
}
