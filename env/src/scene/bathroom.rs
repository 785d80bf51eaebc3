//! Bathroom floorplans: a bathtub in a corner (basin, linked faucet at its
//! open end, shower head, and a curtain or a glass door), a toilet with a
//! paper hanger beside it, a pedestal or vanity sink (basin and linked faucet,
//! a cabinet below a vanity) with a mirror above, towel holders, shelves or a
//! cabinet, and a garbage can.

use super::layout::{round5, wall_box, Builder, Side};
use super::living::{along_t, shelves};
use crate::catalog::ObjectType as T;

/// Builds a bathroom; `None` when this attempt's layout does not fit.
pub fn build(b: &mut Builder) -> Option<()> {
    bathtub(b)?;
    toilet(b)?;
    sink(b)?;
    b.on_wall(T::TowelHolder, &Side::ALL, 0.6, 0.08, 1.1, 0.05, 0.05, 40)?;
    let has_shelf = b.chance(0.6);
    if has_shelf {
        shelves(b, 1.0);
    }
    if !has_shelf || b.chance(0.4) {
        if b.chance(0.5) {
            b.on_wall(T::Cabinet, &Side::ALL, 0.5, 0.4, 0.0, 0.8, 0.1, 30)?;
        } else {
            b.on_wall(T::Cabinet, &Side::ALL, 0.6, 0.3, 1.4, 0.6, 0.05, 30)?;
        }
    }
    b.on_wall(T::GarbageCan, &Side::ALL, 0.3, 0.3, 0.0, 0.4, 0.05, 30)?;
    if b.chance(0.4) {
        let w = round5(b.uniform(0.6, 1.0));
        b.panel(T::Window, w, 1.3, 0.8, 20);
    }
    if b.chance(0.3) {
        b.on_wall(T::LaundryHamper, &Side::ALL, 0.45, 0.4, 0.0, 0.6, 0.1, 20);
    }
    Some(())
}

/// A bathtub in a corner with its fittings.
fn bathtub(b: &mut Builder) -> Option<()> {
    let r = b.room();
    let side = b.side();
    let len = b.wall_len(side);
    let tl = round5(b.uniform(1.5, 1.7).min(len - 1.0));
    let td = round5(b.uniform(0.7, 0.8));
    let at_start = b.chance(0.5);
    let t = if at_start { tl / 2.0 } else { len - tl / 2.0 };
    let tub = b.try_put(
        T::Bathtub,
        wall_box(&r, side, t, tl, td, 0.0, 0.55, 0.0),
        side.yaw(),
        0.0,
    )?;
    b.reserve(wall_box(&r, side, t, tl, td, 0.0, 2.5, 0.0));
    let rim = 0.08;
    let basin_box = wall_box(&r, side, t, tl - 2.0 * rim, td - 2.0 * rim, 0.15, 0.4, rim);
    let basin = b.put(T::BathtubBasin, basin_box, side.yaw(), false, Some(tub));
    // the faucet and shower head at the open end, on the wall
    let open_t = if at_start {
        t + tl / 2.0 - 0.15
    } else {
        t - tl / 2.0 + 0.15
    };
    let faucet = b.put(
        T::Faucet,
        wall_box(&r, side, open_t, 0.08, 0.15, 0.55, 0.25, 0.0),
        side.yaw(),
        false,
        Some(tub),
    );
    b.world.obj_mut(faucet).link = Some(basin);
    b.put(
        T::ShowerHead,
        wall_box(&r, side, open_t, 0.12, 0.12, 1.9, 0.08, 0.0),
        side.yaw(),
        false,
        Some(tub),
    );
    let front = td - 0.05;
    if b.chance(0.5) {
        let bx = wall_box(&r, side, t, tl, 0.02, 0.6, 1.6, front);
        b.put(T::ShowerCurtain, bx, side.yaw(), false, Some(tub));
    } else {
        let half = tl / 2.0;
        let glass_t = if at_start {
            t - half / 2.0
        } else {
            t + half / 2.0
        };
        let door_t = if at_start {
            t + half / 2.0
        } else {
            t - half / 2.0
        };
        let gb = wall_box(&r, side, glass_t, half - 0.01, 0.03, 0.55, 1.9, front);
        b.put(T::ShowerGlass, gb, side.yaw(), false, Some(tub));
        let db = wall_box(&r, side, door_t, half - 0.01, 0.03, 0.55, 1.9, front);
        b.put(T::ShowerDoor, db, side.yaw(), false, Some(tub));
    }
    Some(())
}

/// A toilet against a wall with a paper hanger beside it.
fn toilet(b: &mut Builder) -> Option<()> {
    let r = b.room();
    let (toilet, side) = b.on_wall(T::Toilet, &Side::ALL, 0.4, 0.65, 0.0, 0.75, 0.15, 40)?;
    let t = along_t(b, toilet, side);
    for dir in [1.0f32, -1.0] {
        let bx = wall_box(&r, side, t + dir * 0.42, 0.15, 0.12, 0.65, 0.05, 0.0);
        if b.try_put(T::ToiletPaperHanger, bx, side.yaw(), 0.0)
            .is_some()
        {
            return Some(());
        }
    }
    b.on_wall(
        T::ToiletPaperHanger,
        &Side::ALL,
        0.15,
        0.12,
        0.65,
        0.05,
        0.05,
        30,
    )?;
    Some(())
}

/// A pedestal or vanity sink with basin, linked faucet and a mirror above.
fn sink(b: &mut Builder) -> Option<()> {
    let r = b.room();
    let vanity = b.chance(0.6);
    let (w, d) = if vanity {
        (round5(b.uniform(0.8, 1.2)), 0.5)
    } else {
        (0.55, 0.45)
    };
    let deck = 0.78;
    for _ in 0..40 {
        let side = b.side();
        let len = b.wall_len(side);
        if len < w + 0.1 {
            continue;
        }
        let t = b.uniform(w / 2.0, len - w / 2.0);
        let body = wall_box(&r, side, t, w, d, 0.0, deck + 0.25, 0.0);
        if !b.is_free(&body, 0.1) {
            continue;
        }
        let sink = if vanity {
            b.put(
                T::Cabinet,
                wall_box(&r, side, t, w - 0.02, d - 0.03, 0.0, deck - 0.09, 0.0),
                side.yaw(),
                true,
                None,
            );
            b.put(
                T::Sink,
                wall_box(&r, side, t, w, d, deck - 0.08, 0.08, 0.0),
                side.yaw(),
                true,
                None,
            )
        } else {
            b.put(
                T::Sink,
                wall_box(&r, side, t, w, d, 0.0, deck, 0.0),
                side.yaw(),
                true,
                None,
            )
        };
        let basin = b.put(
            T::SinkBasin,
            wall_box(&r, side, t, 0.45, 0.32, deck, 0.14, 0.11),
            side.yaw(),
            true,
            Some(sink),
        );
        let faucet = b.put(
            T::Faucet,
            wall_box(&r, side, t, 0.08, 0.09, deck, 0.22, 0.01),
            side.yaw(),
            true,
            None,
        );
        b.world.obj_mut(faucet).link = Some(basin);
        b.try_put(
            T::Mirror,
            wall_box(&r, side, t, 0.6, 0.02, 1.2, 0.8, 0.0),
            side.yaw(),
            0.0,
        );
        for dir in [1.0f32, -1.0] {
            let bx = wall_box(
                &r,
                side,
                t + dir * (w / 2.0 + 0.25),
                0.3,
                0.08,
                1.0,
                0.05,
                0.0,
            );
            if b.try_put(T::HandTowelHolder, bx, side.yaw(), 0.0).is_some() {
                return Some(());
            }
        }
        b.on_wall(
            T::HandTowelHolder,
            &Side::ALL,
            0.3,
            0.08,
            1.0,
            0.05,
            0.05,
            30,
        )?;
        return Some(());
    }
    None
}
