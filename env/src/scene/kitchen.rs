//! Kitchen floorplans: counter runs in an L or a U along the walls, with a
//! sink (basin and linked faucet), a four-burner stove with linked knobs, a
//! fridge at a free end, cabinets and drawers under the counters, sometimes
//! wall cabinets above, appliances on the counters, a dining table and the
//! usual odds and ends.
//!
//! Counter tops are slabs whose top is at [`COUNTER_HEIGHT`]; the space below
//! is filled with cabinets and drawers (so their insides are not hidden inside
//! a solid counter box). The sink is a lower slab carrying the basin on top.

use super::layout::{boxed, round5, wall_box, Builder, Side};
use crate::catalog::ObjectType as T;
use crate::world::ObjectId;
use rand::Rng;

/// Height of counter tops (metres).
pub const COUNTER_HEIGHT: f32 = 0.9;
/// Depth of counter tops (metres).
pub const COUNTER_DEPTH: f32 = 0.6;
const SLAB: f32 = 0.05;
const BELOW_DEPTH: f32 = 0.55;

/// A module that is not a plain counter.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Special {
    Sink(f32),
    Stove(f32),
    Fridge(f32),
}

impl Special {
    fn width(self) -> f32 {
        match self {
            Special::Sink(w) | Special::Stove(w) | Special::Fridge(w) => w,
        }
    }
}

/// Builds a kitchen; `None` when this attempt's layout does not fit.
pub fn build(b: &mut Builder) -> Option<()> {
    let main = b.side();
    let [a0, a1] = main.adjacent();
    let u_shape = b.chance(0.35) && b.wall_len(main) >= 3.0;
    let sink_w = round5(b.uniform(0.8, 1.0));
    let stove_w = round5(b.uniform(0.75, 0.9));
    let fridge_w = round5(b.uniform(0.8, 0.9));
    let mut counters: Vec<ObjectId> = Vec::new();
    let mut stove_counter = None;
    let mut run = |b: &mut Builder,
                   side: Side,
                   anchor: f32,
                   rev: bool,
                   max: f32,
                   exact: bool,
                   corners,
                   specials: &[Special]| {
        lay_run(
            b,
            side,
            anchor,
            rev,
            max,
            exact,
            corners,
            specials,
            &mut counters,
            &mut stove_counter,
        )
    };
    if u_shape {
        let len = b.wall_len(main);
        run(
            b,
            main,
            0.0,
            false,
            len,
            true,
            (true, true),
            &[Special::Sink(sink_w)],
        )?;
        let (stove_side, fridge_side) = if b.chance(0.5) { (a0, a1) } else { (a1, a0) };
        for (side, special) in [
            (stove_side, Special::Stove(stove_w)),
            (fridge_side, Special::Fridge(fridge_w)),
        ] {
            let alen = b.wall_len(side);
            let anchor = if main.at_start() {
                COUNTER_DEPTH
            } else {
                alen - COUNTER_DEPTH
            };
            run(
                b,
                side,
                anchor,
                !main.at_start(),
                (alen - COUNTER_DEPTH - 1.0).min(3.2),
                false,
                (false, false),
                &[special],
            )?;
        }
    } else {
        let len = b.wall_len(main);
        let side = if b.chance(0.5) { a0 } else { a1 };
        let corner_at_start = side == a0;
        let fridge_on_main = b.chance(0.4);
        let mut main_specials = vec![Special::Sink(sink_w)];
        if fridge_on_main {
            main_specials.push(Special::Fridge(fridge_w));
        }
        let anchor = if corner_at_start { 0.0 } else { len };
        run(
            b,
            main,
            anchor,
            !corner_at_start,
            len,
            false,
            (true, false),
            &main_specials,
        )?;
        let alen = b.wall_len(side);
        let mut side_specials = vec![Special::Stove(stove_w)];
        if !fridge_on_main {
            side_specials.push(Special::Fridge(fridge_w));
        }
        let anchor = if main.at_start() {
            COUNTER_DEPTH
        } else {
            alen - COUNTER_DEPTH
        };
        run(
            b,
            side,
            anchor,
            !main.at_start(),
            alen - COUNTER_DEPTH,
            false,
            (false, false),
            &side_specials,
        )?;
    }
    // Appliances stand at the back of plain counters.
    for (kind, w, d, h) in [
        (T::Microwave, 0.5, 0.38, 0.3),
        (T::CoffeeMachine, 0.25, 0.28, 0.38),
        (T::Toaster, 0.28, 0.18, 0.2),
    ] {
        on_counter(b, &counters, kind, w, d, h)?;
    }
    dining(b);
    b.on_wall(T::GarbageCan, &Side::ALL, 0.35, 0.35, 0.0, 0.5, 0.05, 40)?;
    if b.chance(0.5) {
        b.on_wall(T::HousePlant, &Side::ALL, 0.35, 0.35, 0.0, 0.7, 0.05, 20);
    }
    if b.chance(0.4) {
        let w = round5(b.uniform(0.6, 1.0));
        let y = b.uniform(1.2, 1.5);
        b.on_wall(T::Shelf, &Side::ALL, w, 0.3, y, 0.04, 0.02, 20);
    }
    if b.chance(0.6) {
        let w = round5(b.uniform(0.8, 1.4));
        b.panel(T::Window, w, 1.0, 1.2, 30);
    }
    Some(())
}

/// Lays counters and specials along `side`, starting at `anchor` and walking
/// towards larger t (or smaller when `rev`) for a length of at most `max`
/// (exactly `max` when `exact`); `corners` says whether the first and the last
/// end meet another counter run and need a corner counter.
#[allow(clippy::too_many_arguments)]
fn lay_run(
    b: &mut Builder,
    side: Side,
    anchor: f32,
    rev: bool,
    max: f32,
    exact: bool,
    corners: (bool, bool),
    specials: &[Special],
    counters: &mut Vec<ObjectId>,
    stove: &mut Option<ObjectId>,
) -> Option<()> {
    let n = specials.len();
    let ends_with_fridge = matches!(specials.last(), Some(Special::Fridge(_)));
    // gap i lies before special i; gap n after the last one.
    let (c_first, c_last) = corners;
    let mut mins = vec![0.45f32; n + 1];
    if c_first {
        mins[0] = COUNTER_DEPTH + 0.3;
    } else if n > 0 && b.chance(0.3) {
        mins[0] = 0.0;
    }
    mins[n] = if ends_with_fridge {
        0.0
    } else if c_last {
        COUNTER_DEPTH + 0.3
    } else {
        0.45
    };
    let used: f32 = specials.iter().map(|s| s.width()).sum::<f32>() + mins.iter().sum::<f32>();
    if used > max + 1e-4 {
        return None;
    }
    let len = if exact {
        max
    } else {
        round5(b.uniform(used, max)).clamp(used, max)
    };
    let spare = len - used;
    let (ta, tb) = if rev {
        (anchor - len, anchor)
    } else {
        (anchor, anchor + len)
    };
    let weights: Vec<f32> = (0..=n)
        .map(|i| {
            if i == n && ends_with_fridge {
                0.0
            } else {
                b.uniform(0.2, 1.0)
            }
        })
        .collect();
    let wsum: f32 = weights.iter().sum();
    let gaps: Vec<f32> = (0..=n)
        .map(|i| mins[i] + spare * weights[i] / wsum)
        .collect();
    // Walk from the first end.
    let mut pieces: Vec<(f32, Option<Special>)> = Vec::new();
    for i in 0..=n {
        if gaps[i] > 0.01 {
            pieces.push((gaps[i], None));
        }
        if i < n {
            pieces.push((specials[i].width(), Some(specials[i])));
        }
    }
    let mut t = if rev { tb } else { ta };
    for (w, sp) in pieces {
        let (lo, hi) = if rev { (t - w, t) } else { (t, t + w) };
        t = if rev { t - w } else { t + w };
        match sp {
            None => {
                // split long stretches into segments of about a metre
                let k = ((hi - lo) / 1.2).ceil().max(1.0) as usize;
                for j in 0..k {
                    let s0 = lo + (hi - lo) * j as f32 / k as f32;
                    let s1 = lo + (hi - lo) * (j + 1) as f32 / k as f32;
                    counters.push(counter(b, side, s0, s1)?);
                }
            }
            Some(Special::Sink(_)) => sink(b, side, lo, hi)?,
            Some(Special::Stove(_)) => *stove = Some(stove_module(b, side, lo, hi)?),
            Some(Special::Fridge(_)) => {
                let bx = wall_box(
                    &b.room(),
                    side,
                    (lo + hi) / 2.0,
                    hi - lo - 0.02,
                    0.75,
                    0.0,
                    1.8,
                    0.0,
                );
                b.try_put(T::Fridge, bx, side.yaw(), 0.0)?;
            }
        }
    }
    Some(())
}

/// A counter top over cabinets and drawers, with wall cabinets above sometimes.
fn counter(b: &mut Builder, side: Side, lo: f32, hi: f32) -> Option<ObjectId> {
    let r = b.room();
    let mid = (lo + hi) / 2.0;
    let top = wall_box(
        &r,
        side,
        mid,
        hi - lo,
        COUNTER_DEPTH,
        COUNTER_HEIGHT - SLAB,
        SLAB,
        0.0,
    );
    let id = b.try_put(T::CounterTop, top, side.yaw(), 0.0)?;
    below(b, side, lo, hi, COUNTER_HEIGHT - SLAB - 0.01, true)?;
    if b.chance(0.55) {
        let k = ((hi - lo) / 0.6).round().max(1.0) as usize;
        for j in 0..k {
            let s0 = lo + (hi - lo) * j as f32 / k as f32;
            let s1 = lo + (hi - lo) * (j + 1) as f32 / k as f32;
            let bx = wall_box(
                &r,
                side,
                (s0 + s1) / 2.0,
                s1 - s0 - 0.01,
                0.35,
                1.45,
                0.7,
                0.0,
            );
            b.try_put(T::Cabinet, bx, side.yaw(), 0.0);
        }
    }
    Some(id)
}

/// Cabinets and drawers filling the space under a counter between `lo` and `hi`.
fn below(b: &mut Builder, side: Side, lo: f32, hi: f32, top: f32, drawers: bool) -> Option<()> {
    let r = b.room();
    let k = ((hi - lo) / 0.5).round().max(1.0) as usize;
    for j in 0..k {
        let s0 = lo + (hi - lo) * j as f32 / k as f32;
        let s1 = lo + (hi - lo) * (j + 1) as f32 / k as f32;
        let (mid, w) = ((s0 + s1) / 2.0, s1 - s0 - 0.01);
        let style = if drawers { b.rng.random_range(0..3) } else { 0 };
        let mut put = |kind: T, y0: f32, y1: f32| {
            let bx = wall_box(&r, side, mid, w, BELOW_DEPTH, y0, y1 - y0, 0.0);
            b.try_put(kind, bx, side.yaw(), 0.0)
        };
        match style {
            0 => {
                put(T::Cabinet, 0.0, top)?;
            }
            1 => {
                put(T::Drawer, top - 0.16, top)?;
                put(T::Cabinet, 0.0, top - 0.17)?;
            }
            _ => {
                let h = (top - 0.02) / 3.0;
                for i in 0..3 {
                    let y0 = i as f32 * (h + 0.01);
                    put(T::Drawer, y0, y0 + h)?;
                }
            }
        }
    }
    Some(())
}

/// A sink: a cabinet below, a slab, the basin on it and the faucet behind.
pub fn sink(b: &mut Builder, side: Side, lo: f32, hi: f32) -> Option<()> {
    let r = b.room();
    let mid = (lo + hi) / 2.0;
    let w = hi - lo;
    let deck = COUNTER_HEIGHT - 0.15;
    below(b, side, lo, hi, deck - SLAB - 0.01, false)?;
    let slab = wall_box(&r, side, mid, w, COUNTER_DEPTH, deck - SLAB, SLAB, 0.0);
    let sink = b.try_put(T::Sink, slab, side.yaw(), 0.0)?;
    let bw = round5((w - 0.25).min(0.6));
    let basin_box = wall_box(&r, side, mid, bw, 0.4, deck, 0.15, 0.15);
    let basin = b.try_put(T::SinkBasin, basin_box, side.yaw(), 0.0)?;
    b.hosts[basin.index()] = Some(sink);
    let faucet_box = wall_box(&r, side, mid, 0.08, 0.1, deck, 0.25, 0.03);
    let faucet = b.try_put(T::Faucet, faucet_box, side.yaw(), 0.0)?;
    b.world.obj_mut(faucet).link = Some(basin);
    Some(())
}

/// A stove: a counter with four burners on top, four knobs on its front, a cabinet below.
fn stove_module(b: &mut Builder, side: Side, lo: f32, hi: f32) -> Option<ObjectId> {
    let r = b.room();
    let mid = (lo + hi) / 2.0;
    let top = wall_box(
        &r,
        side,
        mid,
        hi - lo,
        COUNTER_DEPTH,
        COUNTER_HEIGHT - SLAB,
        SLAB,
        0.0,
    );
    let counter = b.try_put(T::CounterTop, top, side.yaw(), 0.0)?;
    below(b, side, lo, hi, COUNTER_HEIGHT - SLAB - 0.01, false)?;
    // Burner order: back-left, back-right, front-left, front-right (in t).
    let mut burners = Vec::new();
    for (dt, off) in [(-0.17, 0.05), (0.17, 0.05), (-0.17, 0.33), (0.17, 0.33)] {
        let bx = wall_box(&r, side, mid + dt, 0.22, 0.22, COUNTER_HEIGHT, 0.02, off);
        let burner = b.try_put(T::StoveBurner, bx, side.yaw(), 0.0)?;
        b.hosts[burner.index()] = Some(counter);
        burners.push(burner);
    }
    for (i, dt) in [-0.225f32, -0.075, 0.075, 0.225].into_iter().enumerate() {
        let bx = wall_box(
            &r,
            side,
            mid + dt,
            0.05,
            0.03,
            COUNTER_HEIGHT - 0.05,
            0.05,
            COUNTER_DEPTH,
        );
        let knob = b.try_put(T::StoveKnob, bx, side.yaw(), 0.0)?;
        b.hosts[knob.index()] = Some(counter);
        b.world.obj_mut(knob).link = Some(burners[[2, 0, 1, 3][i]]);
    }
    Some(counter)
}

/// Puts an appliance at the back of a random counter top.
fn on_counter(
    b: &mut Builder,
    counters: &[ObjectId],
    kind: T,
    w: f32,
    d: f32,
    h: f32,
) -> Option<ObjectId> {
    if counters.is_empty() {
        return None;
    }
    for _ in 0..30 {
        let c = counters[b.rng.random_range(0..counters.len())];
        let o = b.world.obj(c).clone();
        let bb = o.aabb();
        let (along_x, len) = if o.yaw.is_multiple_of(2) {
            (true, o.size.x)
        } else {
            (false, o.size.z)
        };
        if len < w + 0.04 {
            continue;
        }
        let lo = if along_x { bb.min.x } else { bb.min.z };
        let t = b.uniform(lo + w / 2.0 + 0.02, lo + len - w / 2.0 - 0.02);
        let side = match o.yaw {
            0 => Side::North,
            1 => Side::East,
            2 => Side::South,
            _ => Side::West,
        };
        let bx = wall_box(&b.room(), side, t, w, d, bb.max.y, h, 0.03);
        if let Some(id) = b.try_put(kind, bx, o.yaw, 0.0) {
            b.hosts[id.index()] = Some(c);
            return Some(id);
        }
    }
    None
}

/// A dining table with chairs or stools, when there is floor for it.
pub fn dining(b: &mut Builder) -> Option<()> {
    let long = round5(b.uniform(1.0, 1.6));
    let short = round5(b.uniform(0.7, 0.95));
    let along_x = b.chance(0.5);
    let (sx, sz) = if along_x {
        (long, short)
    } else {
        (short, long)
    };
    let yaw = if along_x { 0 } else { 1 };
    let table = b.on_floor(T::DiningTable, sx, sz, 0.76, yaw, 0.9, 0.7, 30)?;
    if b.chance(0.75) {
        let seat = if b.chance(0.7) { T::Chair } else { T::Stool };
        let (cw, ch) = if seat == T::Chair {
            (0.45, 0.9)
        } else {
            (0.4, 0.65)
        };
        let tb = b.world.obj(table).aabb();
        let c = tb.center();
        let n = b.rng.random_range(1..=4usize);
        let spots: [(f32, f32, f32, f32); 4] = if along_x {
            [
                (-0.3, -1.0, 0.0, 1.0),
                (0.3, 1.0, 0.0, -1.0),
                (0.3, -1.0, 0.0, 1.0),
                (-0.3, 1.0, 0.0, -1.0),
            ]
        } else {
            [
                (-1.0, -0.3, 1.0, 0.0),
                (1.0, 0.3, -1.0, 0.0),
                (-1.0, 0.3, 1.0, 0.0),
                (1.0, -0.3, -1.0, 0.0),
            ]
        };
        for &(ox, oz, fx, fz) in spots.iter().take(n) {
            // a seat beside the table, facing it
            let (px, pz) = if along_x {
                (
                    c.x + ox * long * 0.8,
                    c.z + oz * (short / 2.0 + 0.05 + cw / 2.0),
                )
            } else {
                (
                    c.x + ox * (short / 2.0 + 0.05 + cw / 2.0),
                    c.z + oz * long * 0.8,
                )
            };
            let bx = boxed(
                px - cw / 2.0,
                pz - cw / 2.0,
                px + cw / 2.0,
                pz + cw / 2.0,
                0.0,
                ch,
            );
            b.try_put(seat, bx, super::layout::yaw_facing(fx, fz), 0.05);
        }
    }
    Some(())
}
