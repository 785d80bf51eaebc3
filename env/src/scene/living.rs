//! Living-room floorplans: a sofa against a wall with a coffee table in front
//! of it, a TV stand with its television facing the sofa, arm chairs, side
//! tables, a floor lamp, shelves, pictures and windows, and now and then an
//! ottoman, a dining table or a dresser.

use super::layout::{round5, wall_box, Builder, Side};
use crate::catalog::ObjectType as T;
use rand::Rng;

/// Builds a living room; `None` when this attempt's layout does not fit.
pub fn build(b: &mut Builder) -> Option<()> {
    let r = b.room();
    let sofa_w = round5(b.uniform(1.7, 2.3));
    let sofa_d = round5(b.uniform(0.85, 0.95));
    let side = b.side();
    let (sofa, sofa_side) = b.on_wall(T::Sofa, &[side], sofa_w, sofa_d, 0.0, 0.85, 0.0, 30)?;
    let sofa_t = along_t(b, sofa, sofa_side);
    // the coffee table in front of the sofa
    let ct_w = round5(b.uniform(0.9, 1.2).min(sofa_w - 0.2));
    let ct_d = round5(b.uniform(0.5, 0.65));
    let gap = b.uniform(0.4, 0.55);
    let bx = wall_box(&r, sofa_side, sofa_t, ct_w, ct_d, 0.0, 0.45, sofa_d + gap);
    b.try_put(T::CoffeeTable, bx, sofa_side.yaw(), 0.0)?;
    // side tables at the sofa's ends
    let n_side = b.rng.random_range(1..=2usize);
    let mut placed = 0;
    for dir in [-1.0f32, 1.0] {
        if placed == n_side {
            break;
        }
        let w = round5(b.uniform(0.45, 0.55));
        let t = sofa_t + dir * (sofa_w / 2.0 + 0.05 + w / 2.0);
        let bx = wall_box(&r, sofa_side, t, w, 0.45, 0.0, 0.6, 0.0);
        if b.try_put(T::SideTable, bx, sofa_side.yaw(), 0.0).is_some() {
            placed += 1;
        }
    }
    if placed == 0 {
        b.on_wall(T::SideTable, &Side::ALL, 0.5, 0.45, 0.0, 0.6, 0.1, 30)?;
    }
    // the TV stand facing the sofa (or any other wall)
    let tv_w = round5(b.uniform(1.1, 1.6));
    let opp = sofa_side.opposite();
    let sides: Vec<Side> = Side::ALL.into_iter().filter(|s| *s != sofa_side).collect();
    let (stand, stand_side) = match b.on_wall(T::TVStand, &[opp], tv_w, 0.45, 0.0, 0.5, 0.1, 20) {
        Some(x) => x,
        None => b.on_wall(T::TVStand, &sides, tv_w, 0.45, 0.0, 0.5, 0.1, 30)?,
    };
    let st = along_t(b, stand, stand_side);
    let tv = wall_box(
        &r,
        stand_side,
        st,
        (tv_w - 0.2).min(1.1),
        0.08,
        0.5,
        0.6,
        0.1,
    );
    let tv_id = b.try_put(T::Television, tv, stand_side.yaw(), 0.0)?;
    b.hosts[tv_id.index()] = Some(stand);
    for _ in 0..b.rng.random_range(1..=2) {
        b.on_wall(T::ArmChair, &Side::ALL, 0.85, 0.85, 0.0, 0.85, 0.15, 20);
    }
    b.on_wall(T::FloorLamp, &Side::ALL, 0.35, 0.35, 0.0, 1.6, 0.05, 20);
    shelves(b, 1.0);
    // a picture over the sofa
    let pw = round5(b.uniform(0.7, 1.2));
    let pb = wall_box(&r, sofa_side, sofa_t, pw, 0.03, 1.25, 0.6, 0.0);
    if b.try_put(T::Painting, pb, sofa_side.yaw(), 0.0).is_none() {
        b.panel(T::Painting, pw, 1.3, 0.6, 20);
    }
    windows(b, 0.7);
    if b.chance(0.7) {
        b.on_wall(T::HousePlant, &Side::ALL, 0.35, 0.35, 0.0, 0.7, 0.05, 20);
    }
    b.on_wall(T::GarbageCan, &Side::ALL, 0.35, 0.35, 0.0, 0.5, 0.05, 30)?;
    if b.chance(0.4) {
        b.on_floor(T::Ottoman, 0.6, 0.6, 0.42, 0, 0.9, 0.5, 20);
    }
    if b.chance(0.3) {
        super::kitchen::dining(b);
    }
    if b.chance(0.3) {
        super::bedroom::dresser(b);
    }
    Some(())
}

/// The coordinate along its wall of a piece's centre.
pub fn along_t(b: &Builder, id: crate::world::ObjectId, side: Side) -> f32 {
    let p = b.world.obj(id).pos;
    if side.along_x() {
        p.x
    } else {
        p.z
    }
}

/// Wall shelves: with probability `p`, a stack of one to three on one wall.
pub fn shelves(b: &mut Builder, p: f64) {
    if !b.chance(p) {
        return;
    }
    let r = b.room();
    let w = round5(b.uniform(0.6, 1.0));
    let n = b.rng.random_range(1..=3usize);
    let y0 = b.uniform(0.9, 1.2);
    let Some((first, side)) = b.on_wall(T::Shelf, &Side::ALL, w, 0.3, y0, 0.04, 0.02, 20) else {
        return;
    };
    let t = along_t(b, first, side);
    for i in 1..n {
        let bx = wall_box(&r, side, t, w, 0.3, y0 + 0.4 * i as f32, 0.04, 0.0);
        if bx.max.y > 2.3 {
            break;
        }
        b.try_put(T::Shelf, bx, side.yaw(), 0.0);
    }
}

/// A window (with probability `p`), blinds over it half the time.
pub fn windows(b: &mut Builder, p: f64) {
    if !b.chance(p) {
        return;
    }
    let r = b.room();
    let w = round5(b.uniform(0.8, 1.4));
    if let Some((win, side)) = b.panel(T::Window, w, 1.0, 1.2, 30) {
        if b.chance(0.5) {
            let t = along_t(b, win, side);
            let bx = wall_box(&r, side, t, w, 0.03, 1.0, 1.2, 0.03);
            b.try_put(T::Blinds, bx, side.yaw(), 0.0);
        }
    }
}
