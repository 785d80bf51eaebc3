//! The flat action view of an [`Episode`]: target slots of visible objects,
//! masks and decoding (the layout is documented in `hearth.wrappers`).
//!
//! Invariants: slots come from one render at `TARGET_RES`; only objects that
//! afford some interaction get a slot, ranked: a plausible interaction now first,
//! pickupable before fixed, then most pixels (ties: lower id); a slot's point is
//! its object's pixel nearest the object's centroid among those within reach
//! (1.5 m from the eye; any pixel if none is), so it resolves to the object; an
//! object with no pixel within reach has an empty mask.

use super::{Episode, FLAT_FIXED, INTERACTIONS};
use crate::action::{Action, ActionKind};
use crate::catalog::Affordances;
use crate::render;
use crate::sim::TARGET_RES;
use crate::world::{ObjectId, REACH};
use serde::{Deserialize, Serialize};

/// One interaction target slot of the flat action view.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Slot {
    /// The object.
    pub id: ObjectId,
    /// Its pixel nearest its centroid, as a relative image point.
    pub point: [f32; 2],
    /// Visible pixels at the targeting resolution.
    pub pixels: u32,
    /// Bit `j` set: interaction `INTERACTIONS[j]` is plausible on it now.
    pub mask: u8,
}

impl Episode {
    /// Recomputes the target slots (no-op without slots, or when the world is
    /// the one they were computed for).
    pub(super) fn refresh_slots(&mut self) {
        if self.cfg.slots == 0 {
            self.slots.clear();
            return;
        }
        let generation = self.sim.generation();
        if self.slots_of == Some(generation) {
            return;
        }
        self.slots_of = Some(generation);
        self.slots.clear();
        let cam = self.sim.camera(TARGET_RES, TARGET_RES);
        let f = render::render(self.sim.world(), &cam);
        let n = self.sim.world().objects.len();
        // Distance from the body centre (where reach is measured) to a pixel's surface
        // point; the field of view is 90 degrees, so tan(fov / 2) = 1.
        let half = TARGET_RES as f32 * 0.5;
        let pitch = self.sim.world().agent.pitch;
        let dist = |i: usize| {
            let u = ((i % TARGET_RES) as f32 + 0.5 - half) / half;
            let v = ((i / TARGET_RES) as f32 + 0.5 - half) / half;
            let d = f.depth[i];
            crate::world::body_distance(d, d * u, -d * v, pitch)
        };
        // Per object: pixel count, coordinate sums and whether a pixel is within reach.
        let mut acc = vec![(0u32, 0f64, 0f64, false); n];
        for (i, v) in f.instance.iter().enumerate() {
            if let Some(id) = ObjectId::from_instance(*v) {
                if let Some(a) = acc.get_mut(id.index()) {
                    a.0 += 1;
                    a.1 += (i % TARGET_RES) as f64;
                    a.2 += (i / TARGET_RES) as f64;
                    a.3 |= dist(i) <= REACH;
                }
            }
        }
        // Only objects some interaction can act on (no walls or floors).
        let objs = &self.sim.world().objects;
        let useful = Affordances::PICKUPABLE
            .or(Affordances::RECEPTACLE)
            .or(Affordances::OPENABLE)
            .or(Affordances::TOGGLEABLE)
            .or(Affordances::SLICEABLE)
            .or(Affordances::FILLABLE);
        let order: Vec<usize> = (0..n)
            .filter(|i| {
                acc[*i].0 > 0
                    && (objs[*i].kind.info().affordances.0 & useful.0 != 0
                        || objs[*i].kind.drains())
            })
            .collect();
        // Out of reach everywhere: nothing is plausible (every interaction needs reach).
        let masks: Vec<u8> = order
            .iter()
            .map(|i| {
                if acc[*i].3 {
                    self.plausible(ObjectId(*i as u32))
                } else {
                    0
                }
            })
            .collect();
        let mut ranked: Vec<(usize, u8)> = order.into_iter().zip(masks).collect();
        let movable = |i: usize| objs[i].kind.has(Affordances::PICKUPABLE);
        ranked.sort_by(|(a, ma), (b, mb)| {
            (*mb != 0)
                .cmp(&(*ma != 0))
                .then(movable(*b).cmp(&movable(*a)))
                .then(acc[*b].0.cmp(&acc[*a].0))
                .then(a.cmp(b))
        });
        ranked.truncate(self.cfg.slots);
        let order: Vec<usize> = ranked.iter().map(|(i, _)| *i).collect();
        // The point: the pixel nearest the centroid among those within reach (if any).
        let mut best = vec![(true, f64::MAX, 0usize); order.len()];
        for (i, v) in f.instance.iter().enumerate() {
            if let Some(id) = ObjectId::from_instance(*v) {
                if let Some(k) = order.iter().position(|o| *o == id.index()) {
                    let (c, s) = (acc[id.index()].0 as f64, &acc[id.index()]);
                    let dx = (i % TARGET_RES) as f64 - s.1 / c;
                    let dy = (i / TARGET_RES) as f64 - s.2 / c;
                    let key = (dist(i) > REACH, dx * dx + dy * dy);
                    if key < (best[k].0, best[k].1) {
                        best[k] = (key.0, key.1, i);
                    }
                }
            }
        }
        let res = TARGET_RES as f32;
        for (k, idx) in order.iter().enumerate() {
            let px = best[k].2;
            self.slots.push(Slot {
                id: ObjectId(*idx as u32),
                point: [
                    ((px % TARGET_RES) as f32 + 0.5) / res,
                    ((px / TARGET_RES) as f32 + 0.5) / res,
                ],
                pixels: acc[*idx].0,
                mask: ranked[k].1,
            });
        }
    }

    /// Interactions (bits over `INTERACTIONS`) whose affordance and hand condition hold.
    fn plausible(&self, id: ObjectId) -> u8 {
        let w = self.sim.world();
        let held = w.agent.held.map(|h| w.obj(h));
        let mut m = 0u8;
        for (j, kind) in INTERACTIONS.iter().enumerate() {
            let hand = match kind {
                ActionKind::Pickup => held.is_none(),
                ActionKind::Place => held.is_some(),
                ActionKind::Slice => held.is_some_and(|h| h.kind.is_knife()),
                ActionKind::Pour => held.is_some_and(|h| h.state.liquid.is_some()),
                _ => true,
            };
            if hand && self.sim.affords(*kind, id) {
                m |= 1 << j;
            }
        }
        m
    }

    /// The action mask of the flat view (`EnvConfig::flat_actions` entries).
    pub fn flat_mask(&self) -> Vec<bool> {
        let mut m = vec![true; FLAT_FIXED];
        for k in 0..self.cfg.slots {
            let bits = self.slots.get(k).map_or(0, |s| s.mask);
            m.extend((0..INTERACTIONS.len()).map(|j| bits & (1 << j) != 0));
        }
        m
    }

    /// Decodes a flat action into an action with its point (`None`: out of range).
    pub fn decode_flat(&self, a: i64) -> Option<Action> {
        let a = usize::try_from(a).ok()?;
        let centre = [0.5, 0.5];
        if a < 9 {
            let kind = ActionKind::from_id(a as u8)?;
            return Some(Action {
                kind,
                point: centre,
            });
        }
        if a < FLAT_FIXED {
            return Some(Action {
                kind: INTERACTIONS[a - 9],
                point: centre,
            });
        }
        if a >= self.cfg.flat_actions() {
            return None;
        }
        let (k, j) = (
            (a - FLAT_FIXED) / INTERACTIONS.len(),
            (a - FLAT_FIXED) % INTERACTIONS.len(),
        );
        // An empty slot acts at the centre (the mask marks it invalid).
        let point = self.slots.get(k).map_or(centre, |s| s.point);
        Some(Action {
            kind: INTERACTIONS[j],
            point,
        })
    }
}
