//! Object interactions: the preconditions and effects of Pickup, Place, Open,
//! Close, ToggleOn, ToggleOff, Slice and Pour on a resolved target.
//!
//! `Sim` has already resolved the image point to `target` (with its affordance
//! check), and refused hidden and out-of-reach targets; [`apply`] checks the
//! rest: the hand, the target's type and state, and geometry. Pickup and Place
//! live here; the other interactions are the mechanics of
//! [`rules`](crate::rules) (`open`, `toggle`, `slice`, `pour`).
//!
//! Invariant: every precondition is checked before any effect, so a failed
//! interaction leaves the world byte-for-byte unchanged and reports no event.
//!
//! Pickup (in order):
//! - the hand is empty, else [`Failure::HandOccupied`];
//! - the type is pickupable, else [`Failure::NotPickupable`];
//! - the object's box lifted to the carry pose (bottom-centre at
//!   `Agent::carry_point`, same size) hits nothing but itself and its contents,
//!   else [`Failure::PickupCollision`].
//!
//! Effects: it leaves its receptacle, moves to the carry pose with its contents
//! (slices on a plate ride along), and is held ([`Event::PickedUp`]).
//!
//! Place (in order):
//! - something is held, else [`Failure::NothingHeld`];
//! - the target is a receptacle, and neither the held object nor one of its
//!   contents, else [`Failure::InvalidPlacePosition`];
//! - a closable interior (cabinet, fridge, drawer, microwave, safe) is open,
//!   else [`Failure::ReceptacleClosed`];
//! - the held object is no taller than the support box and its footprint fits
//!   the support box in one of the two quarter-turn orientations, else
//!   [`Failure::PlaceCollision`];
//! - `Physics::free_spot` finds room (trying the held object as it is, then
//!   turned a quarter), else [`Failure::ReceptacleFull`].
//! - A stove burner is the exception: it holds one object, centred on it
//!   whatever its footprint (pans and pots are wider than burners), and is
//!   full while it holds one.
//!
//! Effects: the held object (with its contents, turned if it only fits turned)
//! goes to the spot, its parent becomes the target, the hand empties
//! ([`Event::Placed`]). Any receptacle takes anything that has room
//! (TEACh uses no compatibility lists; docs/teach-rules.md section 1).

use crate::action::{ActionKind, Failure};
use crate::catalog::{Affordances, ObjectType, Surface};
use crate::geom::{Aabb, Vec3};
use crate::physics::Physics;
use crate::rules::{open, pour, slice, toggle, Event};
use crate::world::{Object, ObjectId, World};

/// Applies interaction `kind` to `target`, hit at world point `hit`.
pub fn apply(
    world: &mut World,
    physics: &Physics,
    kind: ActionKind,
    target: ObjectId,
    hit: Vec3,
    events: &mut Vec<Event>,
) -> Result<(), Failure> {
    match kind {
        ActionKind::Pickup => pickup(world, physics, target, events),
        ActionKind::Place => place(world, physics, target, hit, events),
        ActionKind::Open => open::set_open(world, target, true, events),
        ActionKind::Close => open::set_open(world, target, false, events),
        ActionKind::ToggleOn => toggle::set_on(world, target, true, events),
        ActionKind::ToggleOff => toggle::set_on(world, target, false, events),
        ActionKind::Slice => slice::slice(world, target, events).map(|_| ()),
        ActionKind::Pour => pour::pour(world, target, events),
        _ => Err(Failure::NoTarget),
    }
}

/// The box `id` would fill carried by the agent: bottom-centre at the carry point.
pub fn carry_box(world: &World, id: ObjectId) -> Aabb {
    let c = world.agent.carry_point();
    let s = world.obj(id).size;
    Aabb {
        min: Vec3::new(c.x - s.x * 0.5, c.y, c.z - s.z * 0.5),
        max: Vec3::new(c.x + s.x * 0.5, c.y + s.y, c.z + s.z * 0.5),
    }
}

/// Picks `target` up into the empty hand.
pub fn pickup(
    world: &mut World,
    physics: &Physics,
    target: ObjectId,
    events: &mut Vec<Event>,
) -> Result<(), Failure> {
    if world.agent.held.is_some() {
        return Err(Failure::HandOccupied);
    }
    let o = world.obj(target);
    if !o.alive || !o.kind.has(Affordances::PICKUPABLE) {
        return Err(Failure::NotPickupable);
    }
    // The receptacles it comes out of do not block it: the hand reaches in and
    // lifts it out towards the agent.
    let mut ignore = vec![target];
    let mut up = o.parent;
    while let Some(p) = up {
        ignore.push(p);
        up = world.obj(p).parent;
    }
    if physics.box_collides(world, &carry_box(world, target), &ignore) {
        return Err(Failure::PickupCollision);
    }
    let carry = world.agent.carry_point();
    world.translate(target, carry - world.obj(target).pos);
    // `pos + (carry - pos)` can miss `carry` by a rounding step; pin it exactly.
    world.obj_mut(target).pos = carry;
    world.obj_mut(target).parent = None;
    world.obj_mut(target).state.placed = false;
    world.agent.held = Some(target);
    events.push(Event::PickedUp(target));
    Ok(())
}

/// Places the held object on or in `target`, as near `hit` as there is room.
pub fn place(
    world: &mut World,
    physics: &Physics,
    target: ObjectId,
    hit: Vec3,
    events: &mut Vec<Event>,
) -> Result<(), Failure> {
    let held = world.agent.held.ok_or(Failure::NothingHeld)?;
    let t = world.obj(target);
    let info = t.kind.info();
    if !t.alive
        || !t.kind.has(Affordances::RECEPTACLE)
        || target == held
        || world.is_inside(target, held)
    {
        return Err(Failure::InvalidPlacePosition);
    }
    if info.surface == Surface::Inside && t.kind.has(Affordances::OPENABLE) && !t.state.open {
        return Err(Failure::ReceptacleClosed);
    }
    if t.kind == ObjectType::StoveBurner {
        return place_on_burner(world, target, held, events);
    }
    let sb = t.support_box();
    let (w, h, d) = (
        sb.max.x - sb.min.x,
        sb.max.y - sb.min.y,
        sb.max.z - sb.min.z,
    );
    let s = world.obj(held).size;
    let fits = s.x <= w && s.z <= d;
    let fits_turned = s.z <= w && s.x <= d;
    if s.y > h + 0.001 || !(fits || fits_turned) {
        return Err(Failure::PlaceCollision);
    }
    let mut spot = if fits {
        physics.free_spot(world, target, held, hit)
    } else {
        None
    };
    if spot.is_none() && fits_turned {
        // Try it turned a quarter; restore the saved objects exactly if that fails too,
        // so a failed Place leaves the world byte-identical.
        let saved: Vec<Object> = carried(world, held)
            .into_iter()
            .map(|i| world.obj(i).clone())
            .collect();
        turn_quarter(world, held);
        spot = physics.free_spot(world, target, held, hit);
        if spot.is_none() {
            for o in saved {
                let i = o.id;
                *world.obj_mut(i) = o;
            }
        }
    }
    let spot = spot.ok_or(Failure::ReceptacleFull)?;
    put_at(world, held, target, spot, events);
    Ok(())
}

/// Moves the held object (with its contents) to `spot` on `target` and empties the hand.
fn put_at(
    world: &mut World,
    held: ObjectId,
    target: ObjectId,
    spot: Vec3,
    events: &mut Vec<Event>,
) {
    world.translate(held, spot - world.obj(held).pos);
    world.obj_mut(held).pos = spot;
    world.obj_mut(held).parent = Some(target);
    world.obj_mut(held).state.placed = true;
    world.agent.held = None;
    events.push(Event::Placed(held, target));
}

/// A burner holds one object, centred on it whatever its footprint (a pan is
/// wider than the ring it stands on).
fn place_on_burner(
    world: &mut World,
    burner: ObjectId,
    held: ObjectId,
    events: &mut Vec<Event>,
) -> Result<(), Failure> {
    if world.children(burner).any(|c| c.id != held) {
        return Err(Failure::ReceptacleFull);
    }
    let sb = world.obj(burner).support_box();
    if world.obj(held).size.y > sb.max.y - sb.min.y + 0.001 {
        return Err(Failure::PlaceCollision);
    }
    let c = sb.center();
    put_at(world, held, burner, Vec3::new(c.x, sb.min.y, c.z), events);
    Ok(())
}

/// `id` and everything inside it, in id order.
fn carried(world: &World, id: ObjectId) -> Vec<ObjectId> {
    world
        .objects
        .iter()
        .filter(|o| o.id == id || world.is_inside(o.id, id))
        .map(|o| o.id)
        .collect()
}

/// Turns `id` and its contents a quarter turn (+z towards +x) about its bottom-centre.
fn turn_quarter(world: &mut World, id: ObjectId) {
    let c = world.obj(id).pos;
    for i in carried(world, id) {
        let o = world.obj_mut(i);
        let d = o.pos - c;
        o.pos = c + Vec3::new(d.z, d.y, -d.x);
        o.size = Vec3::new(o.size.z, o.size.y, o.size.x);
        o.yaw = (o.yaw + 1) % 4;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::catalog::ObjectType;
    use crate::rules::testutil::*;
    use crate::world::Liquid;

    /// Applies `kind` at the target's centre.
    fn act(w: &mut World, kind: ActionKind, target: ObjectId) -> (Result<(), Failure>, Vec<Event>) {
        let p = Physics::new(w);
        let hit = w.obj(target).center();
        let mut ev = Vec::new();
        let r = apply(w, &p, kind, target, hit, &mut ev);
        (r, ev)
    }

    /// Asserts that `kind` on `target` fails with `why` and changes nothing.
    fn fails(w: &mut World, kind: ActionKind, target: ObjectId, why: Failure) {
        let before = w.to_bytes();
        let (r, ev) = act(w, kind, target);
        assert_eq!(r, Err(why));
        assert!(ev.is_empty(), "{ev:?}");
        assert!(w.to_bytes() == before, "{why:?} changed the world");
    }

    /// Puts a new object of `kind` in the agent's hand, at the carry pose.
    fn hold(w: &mut World, kind: ObjectType) -> ObjectId {
        let c = w.agent.carry_point();
        let id = put(w, kind, [c.x, c.y, c.z], None);
        w.agent.held = Some(id);
        id
    }

    // ---- successes ----

    #[test]
    fn pickup_carries_the_plate_and_its_slices() {
        let mut w = kitchen();
        let c = counter(&mut w);
        let plate = put_in(&mut w, ObjectType::Plate, c);
        let a = put(
            &mut w,
            ObjectType::AppleSliced,
            [2.05, 0.92, 2.2],
            Some(plate),
        );
        let other = put(&mut w, ObjectType::Mug, [1.6, 0.9, 2.0], Some(c));
        let (r, ev) = act(&mut w, ActionKind::Pickup, plate);
        assert_eq!(r, Ok(()));
        assert_eq!(ev, vec![Event::PickedUp(plate)]);
        assert_eq!(w.agent.held, Some(plate));
        assert_eq!(w.obj(plate).parent, None);
        assert_eq!(w.obj(plate).pos, w.agent.carry_point());
        assert_eq!(w.obj(a).parent, Some(plate));
        let off = w.obj(a).pos - w.obj(plate).pos;
        assert!((off.x - 0.05).abs() < 1e-5 && (off.y - 0.02).abs() < 1e-5 && off.z.abs() < 1e-5);
        assert_eq!(w.obj(other).pos, Vec3::new(1.6, 0.9, 2.0), "others stay");
        assert_eq!(w.check_invariants(), Ok(()));
    }

    #[test]
    fn a_burner_takes_one_pan_wider_than_itself_centred() {
        let mut w = kitchen();
        let c = counter(&mut w);
        let burner = put_in(&mut w, ObjectType::StoveBurner, c);
        let pan = hold(&mut w, ObjectType::Pan);
        let sb = w.obj(burner).support_box();
        assert!(w.obj(pan).size.x > sb.max.x - sb.min.x, "the pan is wider");
        let (r, ev) = act(&mut w, ActionKind::Place, burner);
        assert_eq!(r, Ok(()));
        assert_eq!(ev, vec![Event::Placed(pan, burner)]);
        let (p, m) = (w.obj(pan).pos, sb.center());
        assert!((p.x - m.x).abs() < 1e-5 && (p.z - m.z).abs() < 1e-5 && p.y == sb.min.y);
        assert_eq!(w.obj(pan).parent, Some(burner));
        hold(&mut w, ObjectType::Pot);
        fails(&mut w, ActionKind::Place, burner, Failure::ReceptacleFull);
    }

    #[test]
    fn place_on_a_counter_then_pick_up_again() {
        let mut w = kitchen();
        let c = counter(&mut w);
        let mug = hold(&mut w, ObjectType::Mug);
        let p = Physics::new(&w);
        let mut ev = Vec::new();
        let hit = Vec3::new(1.8, 0.9, 2.0);
        apply(&mut w, &p, ActionKind::Place, c, hit, &mut ev).unwrap();
        assert_eq!(ev, vec![Event::Placed(mug, c)]);
        assert_eq!(w.agent.held, None);
        let m = w.obj(mug);
        assert_eq!(m.parent, Some(c));
        assert_eq!(m.pos.y, 0.9);
        assert!(m.pos.distance_xz(hit) < 0.05, "{:?}", m.pos);
        assert_eq!(w.check_invariants(), Ok(()));
        let (r, _) = act(&mut w, ActionKind::Pickup, mug);
        assert_eq!(r, Ok(()));
        assert_eq!(w.agent.held, Some(mug));
    }

    #[test]
    fn place_into_an_open_fridge() {
        let mut w = kitchen();
        let f = put(&mut w, ObjectType::Fridge, [2.0, 0.0, 2.3], None);
        w.obj_mut(f).state.open = true;
        let apple = hold(&mut w, ObjectType::Apple);
        let (r, ev) = act(&mut w, ActionKind::Place, f);
        assert_eq!(r, Ok(()));
        assert_eq!(ev, vec![Event::Placed(apple, f)]);
        assert_eq!(w.obj(apple).parent, Some(f));
        let sb = w.obj(f).support_box();
        assert_eq!(w.obj(apple).pos.y, sb.min.y);
    }

    #[test]
    fn place_turns_what_only_fits_turned_with_its_contents() {
        let mut w = kitchen();
        let shelf = put(&mut w, ObjectType::Shelf, [2.0, 1.0, 2.2], None);
        w.obj_mut(shelf).size = Vec3::new(0.9, 0.04, 0.3);
        let plate = hold(&mut w, ObjectType::Plate);
        w.obj_mut(plate).size = Vec3::new(0.25, 0.02, 0.40);
        let pp = w.obj(plate).pos;
        let fork = put(
            &mut w,
            ObjectType::Fork,
            [pp.x, pp.y + 0.02, pp.z + 0.1],
            Some(plate),
        );
        let (r, _) = act(&mut w, ActionKind::Place, shelf);
        assert_eq!(r, Ok(()));
        let p = w.obj(plate);
        assert_eq!((p.yaw, p.size), (1, Vec3::new(0.40, 0.02, 0.25)));
        assert_eq!(p.parent, Some(shelf));
        let f = w.obj(fork);
        assert_eq!(f.yaw, 1);
        assert_eq!(f.size, Vec3::new(0.19, 0.02, 0.03));
        let off = f.pos - p.pos;
        assert!((off.x - 0.1).abs() < 1e-5 && off.z.abs() < 1e-5, "{off:?}");
    }

    #[test]
    fn slice_bread_through_apply_and_run_the_rules() {
        let mut w = kitchen();
        let c = counter(&mut w);
        hold(&mut w, ObjectType::Knife);
        let bread = put_in(&mut w, ObjectType::Bread, c);
        let n = w.objects.len() as u32;
        let (r, ev) = act(&mut w, ActionKind::Slice, bread);
        assert_eq!(r, Ok(()));
        assert_eq!(ev, vec![Event::Sliced(bread, ObjectId(n), ObjectId(n + 5))]);
        let slices: Vec<_> = w
            .live()
            .filter(|o| o.kind == ObjectType::BreadSliced && o.parent == Some(c))
            .collect();
        assert_eq!(slices.len(), 6);
        assert_eq!(w.check_invariants(), Ok(()));
    }

    #[test]
    fn open_toggle_and_pour_dispatch() {
        let mut w = kitchen();
        let c = counter(&mut w);
        let m = put_in(&mut w, ObjectType::Microwave, c);
        assert_eq!(act(&mut w, ActionKind::Open, m).0, Ok(()));
        assert_eq!(act(&mut w, ActionKind::Close, m).0, Ok(()));
        assert_eq!(act(&mut w, ActionKind::ToggleOn, m).0, Ok(()));
        assert_eq!(act(&mut w, ActionKind::ToggleOff, m).0, Ok(()));
        let mug = hold(&mut w, ObjectType::Mug);
        w.obj_mut(mug).state.liquid = Some(Liquid::Water);
        let cup = put(&mut w, ObjectType::Cup, [1.6, 0.9, 2.0], Some(c));
        let (r, ev) = act(&mut w, ActionKind::Pour, cup);
        assert_eq!(r, Ok(()));
        assert_eq!(
            ev,
            vec![Event::Filled(cup, Liquid::Water), Event::Emptied(mug)]
        );
        assert_eq!(
            act(&mut w, ActionKind::Forward, cup).0,
            Err(Failure::NoTarget)
        );
    }

    // ---- one test per failure reason; each leaves the world byte-identical ----

    #[test]
    fn hand_occupied() {
        let mut w = kitchen();
        let c = counter(&mut w);
        hold(&mut w, ObjectType::Mug);
        let apple = put_in(&mut w, ObjectType::Apple, c);
        fails(&mut w, ActionKind::Pickup, apple, Failure::HandOccupied);
    }

    #[test]
    fn not_pickupable() {
        let mut w = kitchen();
        let c = counter(&mut w);
        fails(&mut w, ActionKind::Pickup, c, Failure::NotPickupable);
    }

    #[test]
    fn pickup_collision() {
        let mut w = kitchen();
        let c = counter(&mut w);
        let apple = put_in(&mut w, ObjectType::Apple, c);
        // A wall cabinet hanging where the hand would carry it.
        put(&mut w, ObjectType::Cabinet, [2.0, 1.0, 1.5], None);
        fails(&mut w, ActionKind::Pickup, apple, Failure::PickupCollision);
    }

    #[test]
    fn pickup_ignores_its_own_contents() {
        let mut w = kitchen();
        let c = counter(&mut w);
        let pot = put_in(&mut w, ObjectType::Pot, c);
        put_in(&mut w, ObjectType::Potato, pot);
        assert_eq!(act(&mut w, ActionKind::Pickup, pot).0, Ok(()));
    }

    #[test]
    fn nothing_held() {
        let mut w = kitchen();
        let c = counter(&mut w);
        fails(&mut w, ActionKind::Place, c, Failure::NothingHeld);
    }

    #[test]
    fn invalid_place_position() {
        let mut w = kitchen();
        let c = counter(&mut w);
        let pot = hold(&mut w, ObjectType::Pot);
        let apple = put_in(&mut w, ObjectType::Apple, c);
        fails(
            &mut w,
            ActionKind::Place,
            apple,
            Failure::InvalidPlacePosition,
        );
        fails(
            &mut w,
            ActionKind::Place,
            pot,
            Failure::InvalidPlacePosition,
        );
        let pp = w.obj(pot).pos;
        let bowl = put(&mut w, ObjectType::Bowl, [pp.x, pp.y, pp.z], Some(pot));
        fails(
            &mut w,
            ActionKind::Place,
            bowl,
            Failure::InvalidPlacePosition,
        );
    }

    #[test]
    fn receptacle_closed() {
        let mut w = kitchen();
        let f = put(&mut w, ObjectType::Fridge, [2.0, 0.0, 2.3], None);
        hold(&mut w, ObjectType::Apple);
        fails(&mut w, ActionKind::Place, f, Failure::ReceptacleClosed);
    }

    #[test]
    fn place_collision_too_tall_or_too_wide() {
        let mut w = kitchen();
        let c = counter(&mut w);
        let drawer = put(&mut w, ObjectType::Drawer, [2.0, 0.5, 2.3], None);
        w.obj_mut(drawer).state.open = true;
        let vase = hold(&mut w, ObjectType::Vase);
        fails(&mut w, ActionKind::Place, drawer, Failure::PlaceCollision);
        w.obj_mut(vase).alive = false;
        w.agent.held = None;
        let plate = put(&mut w, ObjectType::Plate, [1.7, 0.9, 2.3], Some(c));
        hold(&mut w, ObjectType::BaseballBat);
        fails(&mut w, ActionKind::Place, plate, Failure::PlaceCollision);
    }

    #[test]
    fn receptacle_full() {
        let mut w = kitchen();
        let c = counter(&mut w);
        let plate = put_in(&mut w, ObjectType::Plate, c);
        // A wall cabinet hanging low over the plate leaves no room for a bowl on it.
        put(&mut w, ObjectType::Cabinet, [2.0, 0.95, 2.2], None);
        hold(&mut w, ObjectType::Bowl);
        fails(&mut w, ActionKind::Place, plate, Failure::ReceptacleFull);
    }

    #[test]
    fn receptacle_full_after_trying_both_orientations() {
        let mut w = kitchen();
        let holder = put(&mut w, ObjectType::HandTowelHolder, [2.0, 1.0, 2.2], None);
        let pen = hold(&mut w, ObjectType::Pen);
        // The pen fits the holder only turned; with the space blocked it must stay unturned.
        let blocker = put(&mut w, ObjectType::Cabinet, [2.0, 1.051, 2.2], None);
        fails(&mut w, ActionKind::Place, holder, Failure::ReceptacleFull);
        assert_eq!(w.obj(pen).yaw, 0);
        // Without the blocker it is placed, turned.
        w.obj_mut(blocker).pos.y = 2.0;
        assert_eq!(act(&mut w, ActionKind::Place, holder).0, Ok(()));
        assert_eq!(w.obj(pen).yaw, 1);
        assert_eq!(w.obj(pen).parent, Some(holder));
    }

    #[test]
    fn not_openable() {
        let mut w = kitchen();
        let c = counter(&mut w);
        fails(&mut w, ActionKind::Open, c, Failure::NotOpenable);
        fails(&mut w, ActionKind::Close, c, Failure::NotOpenable);
    }

    #[test]
    fn already_open() {
        let mut w = kitchen();
        let cab = put(&mut w, ObjectType::Cabinet, [1.0, 0.0, 3.0], None);
        w.obj_mut(cab).state.open = true;
        fails(&mut w, ActionKind::Open, cab, Failure::AlreadyOpen);
    }

    #[test]
    fn already_closed() {
        let mut w = kitchen();
        let cab = put(&mut w, ObjectType::Cabinet, [1.0, 0.0, 3.0], None);
        fails(&mut w, ActionKind::Close, cab, Failure::AlreadyClosed);
    }

    #[test]
    fn cannot_open_while_running() {
        let mut w = kitchen();
        let c = counter(&mut w);
        let m = put_in(&mut w, ObjectType::Microwave, c);
        w.obj_mut(m).state.on = true;
        fails(&mut w, ActionKind::Open, m, Failure::CannotOpenWhileRunning);
    }

    #[test]
    fn not_toggleable() {
        let mut w = kitchen();
        let c = counter(&mut w);
        fails(&mut w, ActionKind::ToggleOn, c, Failure::NotToggleable);
        fails(&mut w, ActionKind::ToggleOff, c, Failure::NotToggleable);
    }

    #[test]
    fn already_on() {
        let mut w = kitchen();
        let f = put(&mut w, ObjectType::Faucet, [2.0, 0.9, 2.45], None);
        w.obj_mut(f).state.on = true;
        fails(&mut w, ActionKind::ToggleOn, f, Failure::AlreadyOn);
    }

    #[test]
    fn already_off() {
        let mut w = kitchen();
        let c = counter(&mut w);
        let burner = put_in(&mut w, ObjectType::StoveBurner, c);
        let knob = put(&mut w, ObjectType::StoveKnob, [2.0, 0.8, 1.88], None);
        w.obj_mut(knob).link = Some(burner);
        fails(&mut w, ActionKind::ToggleOff, knob, Failure::AlreadyOff);
    }

    #[test]
    fn knife_not_in_hand() {
        let mut w = kitchen();
        let c = counter(&mut w);
        let bread = put_in(&mut w, ObjectType::Bread, c);
        fails(&mut w, ActionKind::Slice, bread, Failure::KnifeNotInHand);
        hold(&mut w, ObjectType::Fork);
        fails(&mut w, ActionKind::Slice, bread, Failure::KnifeNotInHand);
    }

    #[test]
    fn not_sliceable() {
        let mut w = kitchen();
        let c = counter(&mut w);
        hold(&mut w, ObjectType::Knife);
        let mug = put_in(&mut w, ObjectType::Mug, c);
        fails(&mut w, ActionKind::Slice, mug, Failure::NotSliceable);
    }

    #[test]
    fn pour_not_available() {
        let mut w = kitchen();
        let c = counter(&mut w);
        let cup = put_in(&mut w, ObjectType::Cup, c);
        fails(&mut w, ActionKind::Pour, cup, Failure::PourNotAvailable);
        hold(&mut w, ObjectType::Mug);
        fails(&mut w, ActionKind::Pour, cup, Failure::PourNotAvailable);
    }

    #[test]
    fn invalid_pour_target() {
        let mut w = kitchen();
        let c = counter(&mut w);
        let mug = hold(&mut w, ObjectType::Mug);
        w.obj_mut(mug).state.liquid = Some(Liquid::Water);
        let cup = put_in(&mut w, ObjectType::Cup, c);
        w.obj_mut(cup).state.liquid = Some(Liquid::Coffee);
        fails(&mut w, ActionKind::Pour, cup, Failure::InvalidPourTarget);
        fails(&mut w, ActionKind::Pour, c, Failure::InvalidPourTarget);
    }
}
