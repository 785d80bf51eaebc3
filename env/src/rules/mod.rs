//! The state-change rules (docs/teach-rules.md section 2), one file per mechanic.
//!
//! Action effects (slice, pour, open/close, toggle) live in their mechanic's file
//! and are called by [`interact`](crate::interact); each checks every
//! precondition before it changes anything, so a failure leaves the world as it
//! was. The passive rules run as an ordered pipeline after every successful
//! action, see [`run`]:
//!
//! 1. [`sink`]: a running faucet cleans and fills what is in its basin;
//! 2. [`coffee`]: a running coffee machine fills an empty cup with coffee;
//! 3. [`cook`]: lit burners (directly or through a pan or pot) and running
//!    microwaves cook cookables;
//! 4. [`toast`]: a running toaster cooks bread slices;
//! 5. [`boil`]: what became cooked in this action inside a container holding
//!    liquid is boiled.
//!
//! Sink runs first so that water from a faucet is there before anything reads
//! it; boil runs after cook so a boiling reads "cooked, then boiled" in the
//! events. Every pass walks objects in id order (deterministic), changes a flag
//! only when it differs (idempotent: a second `run` changes nothing) and reports
//! an [`Event`] only for a real change.

pub mod boil;
pub mod coffee;
pub mod cook;
pub mod open;
pub mod pour;
pub mod sink;
pub mod slice;
pub mod toast;
pub mod toggle;

use crate::world::{Liquid, ObjectId, World};
use serde::{Deserialize, Serialize};

/// A state change, reported in `StepResult::events`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Event {
    /// An object was picked up.
    PickedUp(ObjectId),
    /// An object was placed on or in a receptacle.
    Placed(ObjectId, ObjectId),
    /// An object was opened (true) or closed (false).
    Opened(ObjectId, bool),
    /// An object was switched on (true) or off (false).
    Toggled(ObjectId, bool),
    /// A source was sliced; the slices are the ids from `.1` to `.2` inclusive.
    Sliced(ObjectId, ObjectId, ObjectId),
    /// An object became clean.
    Cleaned(ObjectId),
    /// An object was filled with a liquid.
    Filled(ObjectId, Liquid),
    /// An object was emptied.
    Emptied(ObjectId),
    /// An object became cooked.
    Cooked(ObjectId),
    /// An object became boiled.
    Boiled(ObjectId),
    /// A house plant was watered.
    Watered(ObjectId),
}

/// Runs every passive rule, in order, after an action.
pub fn run(world: &mut World, events: &mut Vec<Event>) {
    sink::run(world, events);
    coffee::run(world, events);
    cook::run(world, events);
    toast::run(world, events);
    boil::run(world, events);
}

/// Hand-built worlds for the rule and interaction tests.
#[cfg(test)]
pub(crate) mod testutil {
    use crate::catalog::ObjectType;
    use crate::geom::Vec3;
    use crate::world::RoomType;
    use crate::world::{ObjectId, World};

    /// An empty 4 x 4 m kitchen; the agent stands at (2.0, 1.0) looking along +z.
    pub fn kitchen() -> World {
        let mut w = World::empty(RoomType::Kitchen, 4.0, 4.0);
        w.agent.gx = 8;
        w.agent.gz = 4;
        w.agent.pitch = 30;
        w
    }

    /// Adds an object of its catalog size with its bottom-centre at `pos`.
    pub fn put(
        w: &mut World,
        kind: ObjectType,
        pos: [f32; 3],
        parent: Option<ObjectId>,
    ) -> ObjectId {
        let s = kind.info().size;
        w.add(
            kind,
            Vec3::new(pos[0], pos[1], pos[2]),
            0,
            Vec3::new(s[0], s[1], s[2]),
            parent,
        )
    }

    /// Adds `kind` resting on the top (or floor) of `parent`'s support box, at its centre.
    pub fn put_in(w: &mut World, kind: ObjectType, parent: ObjectId) -> ObjectId {
        let sb = w.obj(parent).support_box();
        let c = sb.center();
        put(w, kind, [c.x, sb.min.y, c.z], Some(parent))
    }

    /// A counter top in front of the agent: x 1.5..2.5, z 1.9..2.5, top at 0.9 m.
    pub fn counter(w: &mut World) -> ObjectId {
        put(w, ObjectType::CounterTop, [2.0, 0.0, 2.2], None)
    }
}

#[cfg(test)]
mod tests {
    use super::testutil::*;
    use super::*;
    use crate::catalog::ObjectType;

    #[test]
    fn run_is_idempotent_and_quiet_when_nothing_changes() {
        let mut w = kitchen();
        let c = counter(&mut w);
        let basin = put_in(&mut w, ObjectType::SinkBasin, c);
        let f = put(&mut w, ObjectType::Faucet, [2.0, 0.9, 2.45], None);
        w.obj_mut(f).state.on = true;
        let plate = put_in(&mut w, ObjectType::Plate, basin);
        w.obj_mut(plate).state.dirty = true;
        let mut ev = Vec::new();
        run(&mut w, &mut ev);
        assert_eq!(ev, vec![Event::Cleaned(plate)]);
        let bytes = w.to_bytes();
        let mut ev2 = Vec::new();
        run(&mut w, &mut ev2);
        assert!(ev2.is_empty(), "{ev2:?}");
        assert_eq!(w.to_bytes(), bytes);
    }

    /// A stocked kitchen for random play: two counters, a sink with its faucet, a
    /// stove (burner, knob, pan), a microwave, a toaster, a coffee machine, a fridge
    /// and small objects on the counters.
    fn stocked() -> World {
        use ObjectType::*;
        let mut w = kitchen();
        let a = counter(&mut w);
        let b = put(&mut w, CounterTop, [3.0, 0.0, 2.2], None);
        let basin = put(&mut w, SinkBasin, [3.2, 0.75, 2.2], Some(b));
        let f = put(&mut w, Faucet, [3.2, 0.9, 2.47], None);
        w.obj_mut(f).link = Some(basin);
        let burner = put(&mut w, StoveBurner, [2.6, 0.9, 2.35], Some(b));
        let knob = put(&mut w, StoveKnob, [2.6, 0.8, 1.88], None);
        w.obj_mut(knob).link = Some(burner);
        put(&mut w, Pan, [2.6, 0.92, 2.35], Some(burner));
        put(&mut w, Microwave, [1.75, 0.9, 2.3], Some(a));
        put(&mut w, Toaster, [2.3, 0.9, 2.4], Some(a));
        put(&mut w, CoffeeMachine, [1.65, 0.9, 1.98], Some(a));
        put(&mut w, Fridge, [0.5, 0.0, 2.3], None);
        for (k, x, z) in [
            (Bread, 2.0, 2.0),
            (Knife, 2.2, 2.0),
            (Mug, 2.4, 2.0),
            (Potato, 2.05, 2.15),
            (Egg, 2.3, 2.15),
            (Plate, 2.95, 2.0),
            (Pot, 2.75, 2.05),
            (Apple, 2.3, 1.96),
        ] {
            let parent = if x < 2.5 { a } else { b };
            let id = put(&mut w, k, [x, 0.9, z], Some(parent));
            if k == Mug {
                w.obj_mut(id).state.liquid = Some(crate::world::Liquid::Water);
            }
        }
        w
    }

    /// `Sim::affords`, restated for worlds without a `Sim`.
    fn affords(w: &World, kind: crate::action::ActionKind, id: ObjectId) -> bool {
        use crate::action::ActionKind as A;
        use crate::catalog::Affordances as F;
        let o = w.obj(id);
        let (t, s) = (o.kind, o.state);
        match kind {
            A::Pickup => t.has(F::PICKUPABLE) && w.agent.held != Some(id),
            A::Place => t.has(F::RECEPTACLE),
            A::Open => t.has(F::OPENABLE) && !s.open,
            A::Close => t.has(F::OPENABLE) && s.open,
            A::ToggleOn => t.has(F::TOGGLEABLE) && !s.on,
            A::ToggleOff => t.has(F::TOGGLEABLE) && s.on,
            A::Slice => t.has(F::SLICEABLE),
            A::Pour => (t.has(F::FILLABLE) && s.liquid.is_none()) || t.drains(),
            _ => false,
        }
    }

    #[test]
    fn random_play_keeps_invariants_and_failures_change_nothing() {
        use crate::action::ActionKind;
        use crate::physics::Physics;
        use rand::{Rng, SeedableRng};
        use rand_chacha::ChaCha8Rng;
        // The eight interactions: ids 9..=16 of the stable action encoding.
        let kinds: Vec<ActionKind> = ActionKind::ALL
            .iter()
            .copied()
            .filter(|k| k.is_interaction())
            .collect();
        let start = stocked();
        assert_eq!(start.check_invariants(), Ok(()));
        let mut successes = [0u32; 8];
        for seed in 0..40 {
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            let mut w = start.clone();
            let mut p = Physics::new(&w);
            for _ in 0..150 {
                let k = rng.random_range(0..kinds.len());
                // Mostly targets that `Sim` would resolve (live, with the affordance),
                // sometimes any object, to reach the type failures too.
                let cands: Vec<ObjectId> = w
                    .live()
                    .filter(|o| rng.random_range(0..4) == 0 || affords(&w, kinds[k], o.id))
                    .map(|o| o.id)
                    .collect();
                if cands.is_empty() {
                    continue;
                }
                let t = cands[rng.random_range(0..cands.len())];
                let hit = w.obj(t).center();
                let before = w.to_bytes();
                let mut ev = Vec::new();
                match crate::interact::apply(&mut w, &p, kinds[k], t, hit, &mut ev) {
                    Err(f) => {
                        assert!(w.to_bytes() == before, "{f:?} on {t:?} changed the world");
                        assert!(ev.is_empty());
                    }
                    Ok(()) => {
                        successes[k] += 1;
                        run(&mut w, &mut ev);
                        p.sync(&w);
                        let after = w.to_bytes();
                        let mut again = Vec::new();
                        run(&mut w, &mut again);
                        assert!(again.is_empty() && w.to_bytes() == after, "not idempotent");
                        if let Err(e) = w.check_invariants() {
                            panic!("seed {seed}: {:?} on {t:?}: {e}", kinds[k]);
                        }
                    }
                }
            }
        }
        // Every interaction succeeded somewhere, so the play reached real states.
        assert!(successes.iter().all(|n| *n > 0), "{successes:?}");
    }

    #[test]
    fn empty_world_runs() {
        let mut w = kitchen();
        let mut ev = Vec::new();
        run(&mut w, &mut ev);
        assert!(ev.is_empty());
    }
}
