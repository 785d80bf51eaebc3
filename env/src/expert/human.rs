//! Human-like perturbations, all drawn from the expert's seeded generator:
//! - [`wander`]: before navigating, a few random allowed motions (looking around,
//!   heading off the wrong way) that the shortest path then has to undo;
//! - [`fidget`]: on the way, an occasional detour (a random walk off the path,
//!   then a new path), a turn there and back, or a bump into a blocked cell (a
//!   failed move);
//! - [`pause`]: on arrival, a glance up and back down (or down and back up);
//! - [`wrong_click`]: before an interaction, an occasional click beside the
//!   target that `Sim::resolve` says hits nothing interactable (a failed action).
//!
//! Invariant: no perturbation changes the world's objects. Motions move only the
//! agent (and what it holds), failed actions change nothing, and failures are
//! injected only while the episode's failure count is below [`FAILURE_CAP`], so a
//! plan never comes near TEACh's 30-failure limit through perturbations.

use super::nav::{allowed, grid_pose, MOTIONS};
use super::view::Pixel;
use super::{step, Expert, Reason};
use crate::action::{Action, ActionKind};
use crate::sim::{Sim, StepResult, TARGET_RES};
use rand::Rng;

/// Perturbations inject failures only while fewer than this many actions failed.
pub const FAILURE_CAP: u32 = 10;
/// Probability of wandering before a navigation.
const P_WANDER: f64 = 0.9;
/// Wander length range.
const WANDER_LEN: std::ops::RangeInclusive<usize> = 3..=12;
/// Probability of a detour (a short random walk, then a new path) before a path motion.
const P_DETOUR: f64 = 0.04;
/// Probability of a turn there and back before a path motion.
const P_FIDGET: f64 = 0.12;
/// Probability of bumping into a blocked cell ahead before a path motion.
const P_BUMP: f64 = 0.04;
/// Probability of a glance on arrival.
const P_PAUSE: f64 = 0.6;
/// Probability of a wrong click before an interaction.
const P_WRONG: f64 = 0.2;

/// Maybe a few random allowed motions (before a navigation).
pub fn wander(e: &mut Expert, sim: &mut Sim, log: &mut Vec<StepResult>) -> Result<(), Reason> {
    if !e.rng.random_bool(P_WANDER) {
        return Ok(());
    }
    walk(e, sim, log)
}

/// A few random allowed motions, roughly in one direction.
fn walk(e: &mut Expert, sim: &mut Sim, log: &mut Vec<StepResult>) -> Result<(), Reason> {
    let n = e.rng.random_range(WANDER_LEN);
    // Keep walking roughly one way: prefer repeating the last motion.
    let mut last: Option<ActionKind> = None;
    for _ in 0..n {
        let from = grid_pose(&sim.world().agent);
        let options: Vec<ActionKind> = MOTIONS
            .iter()
            .copied()
            .filter(|m| allowed(sim, from, *m))
            .collect();
        if options.is_empty() {
            break;
        }
        let m = match last {
            Some(l) if options.contains(&l) && e.rng.random_bool(0.6) => l,
            _ => options[e.rng.random_range(0..options.len())],
        };
        last = Some(m);
        step(sim, Action::motion(m), log)?;
    }
    Ok(())
}

/// Maybe a turn there and back, or a bump into a blocked cell, before motion
/// `next`; or, if `may_detour`, a detour off the path, after which the caller
/// must replan (returns `true`).
pub fn fidget(
    e: &mut Expert,
    sim: &mut Sim,
    next: ActionKind,
    may_detour: bool,
    log: &mut Vec<StepResult>,
) -> Result<bool, Reason> {
    if e.rng.random_bool(P_DETOUR) && may_detour {
        walk(e, sim, log)?;
        return Ok(true);
    }
    let from = grid_pose(&sim.world().agent);
    if e.rng.random_bool(P_FIDGET) {
        let (there, back) = if e.rng.random_bool(0.5) {
            (ActionKind::TurnLeft, ActionKind::TurnRight)
        } else {
            (ActionKind::TurnRight, ActionKind::TurnLeft)
        };
        if allowed(sim, from, there) {
            step(sim, Action::motion(there), log)?;
            step(sim, Action::motion(back), log)?;
        }
    }
    if e.rng.random_bool(P_BUMP) && sim.failures() < FAILURE_CAP {
        let ahead = from.after(ActionKind::Forward);
        if next != ActionKind::Forward && !sim.nav().is_free(ahead.gx, ahead.gz) {
            step(sim, Action::motion(ActionKind::Forward), log)?;
        }
    }
    Ok(false)
}

/// Maybe a glance up and back (down and back at the upper limit).
pub fn pause(e: &mut Expert, sim: &mut Sim, log: &mut Vec<StepResult>) -> Result<(), Reason> {
    if !e.rng.random_bool(P_PAUSE) {
        return Ok(());
    }
    let (a, b) = if sim.world().agent.pitch > -30 {
        (ActionKind::LookUp, ActionKind::LookDown)
    } else {
        (ActionKind::LookDown, ActionKind::LookUp)
    };
    step(sim, Action::motion(a), log)?;
    step(sim, Action::motion(b), log)?;
    Ok(())
}

/// Maybe a click beside the target that resolves to nothing (a harmless failure).
pub fn wrong_click(
    e: &mut Expert,
    sim: &mut Sim,
    kind: ActionKind,
    pixels: &[Pixel],
    log: &mut Vec<StepResult>,
) -> Result<(), Reason> {
    if pixels.is_empty() || sim.failures() >= FAILURE_CAP || !e.rng.random_bool(P_WRONG) {
        return Ok(());
    }
    let p = pixels[e.rng.random_range(0..pixels.len())];
    for _ in 0..12 {
        let dx = e.rng.random_range(-40i32..=40);
        let dy = e.rng.random_range(-40i32..=40);
        let x = (p.x as i32 + dx).clamp(0, TARGET_RES as i32 - 1);
        let y = (p.y as i32 + dy).clamp(0, TARGET_RES as i32 - 1);
        let r = TARGET_RES as f32;
        let point = [(x as f32 + 0.5) / r, (y as f32 + 0.5) / r];
        if sim.resolve(kind, point).target.is_none() {
            step(sim, Action::at(kind, point[0], point[1]), log)?;
            return Ok(());
        }
    }
    Ok(())
}
