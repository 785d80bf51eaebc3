//! Symbolic goals to [`Step`]s, using the full state.
//!
//! A small `Planner` tracks what the steps change (the hand, which containers
//! were opened, which switches were flipped), so composed plans never open an
//! open container, toggle a switch into the state it is in, or pick up with a
//! full hand (a held object other than the one needed is first put on the
//! nearest counter or table). Containers of an object are opened outermost
//! first; closing them again is left out (optional in TEACh).
//!
//! Fixtures are chosen by distance (nearest to the object being worked on, ties
//! to the lower id). Helpers that need a tool or a fixture the scene lacks
//! return `None`.

use super::Step;
use crate::catalog::{Affordances, ObjectType, Surface};
use crate::geom::Vec3;
use crate::world::{ObjectId, World};
use std::collections::BTreeMap;

/// Surfaces a spare object (a knife after slicing) is put down on, in preference order.
const PUT_DOWN: [ObjectType; 6] = [
    ObjectType::CounterTop,
    ObjectType::DiningTable,
    ObjectType::SideTable,
    ObjectType::CoffeeTable,
    ObjectType::Desk,
    ObjectType::Shelf,
];

/// Plan state: the world as the steps so far would leave it (hand, opened, switched).
struct Planner<'a> {
    world: &'a World,
    held: Option<ObjectId>,
    open: BTreeMap<ObjectId, bool>,
    on: BTreeMap<ObjectId, bool>,
    steps: Vec<Step>,
}

impl<'a> Planner<'a> {
    fn new(world: &'a World) -> Planner<'a> {
        Planner {
            world,
            held: world.agent.held,
            open: BTreeMap::new(),
            on: BTreeMap::new(),
            steps: Vec::new(),
        }
    }
    fn is_open(&self, id: ObjectId) -> bool {
        *self.open.get(&id).unwrap_or(&self.world.obj(id).state.open)
    }
    fn is_on(&self, id: ObjectId) -> bool {
        *self.on.get(&id).unwrap_or(&self.world.obj(id).state.on)
    }
    /// Opens the closed containers around `id` (outermost first).
    fn reveal(&mut self, id: ObjectId) {
        let mut chain = Vec::new();
        let mut cur = self.world.obj(id).parent;
        while let Some(p) = cur {
            if chain.len() > self.world.objects.len() {
                break;
            }
            chain.push(p);
            cur = self.world.obj(p).parent;
        }
        for p in chain.into_iter().rev() {
            self.open_container(p);
        }
    }
    /// Opens `id` if it is a closed openable interior (switching it off first
    /// if it is running: a microwave cannot be opened while on).
    fn open_container(&mut self, id: ObjectId) {
        let o = self.world.obj(id);
        if o.kind.has(Affordances::OPENABLE)
            && o.kind.info().surface == Surface::Inside
            && !self.is_open(id)
        {
            if o.kind.has(Affordances::TOGGLEABLE) {
                self.toggle(id, false);
            }
            self.steps.push(Step::Open(id));
            self.open.insert(id, true);
        }
    }
    fn close(&mut self, id: ObjectId) {
        if self.is_open(id) {
            self.steps.push(Step::Close(id));
            self.open.insert(id, false);
        }
    }
    fn toggle(&mut self, id: ObjectId, on: bool) {
        if self.is_on(id) != on {
            self.steps.push(if on {
                Step::ToggleOn(id)
            } else {
                Step::ToggleOff(id)
            });
            self.on.insert(id, on);
        }
    }
    /// Makes `id` the held object (putting down anything else first).
    fn hold(&mut self, id: ObjectId) {
        if self.held == Some(id) {
            return;
        }
        if let Some(h) = self.held {
            if let Some(c) = put_down(self.world, h, self.world.agent.position()) {
                self.put_down_on(c);
            }
        }
        self.reveal(id);
        self.steps.push(Step::Pickup(id));
        self.held = Some(id);
    }
    /// Puts the held object down on surface `c` (or another of its kind, see
    /// [`Step::PutDown`]).
    fn put_down_on(&mut self, c: ObjectId) {
        self.reveal(c);
        self.steps.push(Step::PutDown(c));
        self.held = None;
    }
    /// Puts the held object on `rec` for a while: a surface to put things
    /// down on as [`Step::PutDown`], anything else as a Place.
    fn aside(&mut self, rec: ObjectId) {
        if PUT_DOWN.contains(&self.world.obj(rec).kind) {
            self.put_down_on(rec);
        } else {
            self.place(rec);
        }
    }
    /// Places the held object on or in `rec` (opening it and its containers).
    fn place(&mut self, rec: ObjectId) {
        self.reveal(rec);
        self.open_container(rec);
        self.steps.push(Step::Place(rec));
        self.held = None;
    }
    /// Moves every pickupable object on or in `rec` except `keep` to the
    /// nearest surface with room for it.
    fn clear(&mut self, rec: ObjectId, keep: ObjectId) {
        let near = self.world.obj(rec).center();
        let off: Vec<ObjectId> = self
            .world
            .children(rec)
            .filter(|o| o.id != keep && o.kind.has(Affordances::PICKUPABLE))
            .map(|o| o.id)
            .collect();
        for o in off {
            if let Some(c) = put_down(self.world, o, near) {
                self.hold(o);
                self.put_down_on(c);
            }
        }
    }
    /// Puts `id` in the nearest sink basin and runs its faucet; `id` ends held.
    fn rinse(&mut self, id: ObjectId) -> Option<()> {
        let near = self.world.obj(id).center();
        let basin = nearest(
            self.world,
            &[ObjectType::SinkBasin, ObjectType::BathtubBasin],
            near,
        )?;
        let faucet = *crate::rules::sink::faucets_of(self.world, basin).first()?;
        self.hold(id);
        self.place(basin);
        self.toggle(faucet, true);
        self.toggle(faucet, false);
        self.hold(id);
        Some(())
    }
}

/// The nearest live object of one of `kinds` to `p` (floor distance; ties to the lower id).
pub fn nearest(world: &World, kinds: &[ObjectType], p: Vec3) -> Option<ObjectId> {
    for k in kinds {
        let best = world
            .live()
            .filter(|o| o.kind == *k)
            .map(|o| (o.center().distance_xz(p), o.id))
            .min_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        if let Some((_, id)) = best {
            return Some(id);
        }
    }
    None
}

/// Where to put `obj` down near `p`: the nearest surface of the first
/// [`PUT_DOWN`] kind present whose free area (its support area less what stands
/// on it) is at least twice `obj`'s footprint, else the nearest such surface.
pub fn put_down(world: &World, obj: ObjectId, p: Vec3) -> Option<ObjectId> {
    let s = world.obj(obj).size;
    let need = 2.0 * s.x * s.z;
    let free = |id: ObjectId| {
        let b = world.obj(id).support_box();
        let used: f32 = world
            .children(id)
            .filter(|c| c.id != obj)
            .map(|c| c.size.x * c.size.z)
            .sum();
        (b.max.x - b.min.x) * (b.max.z - b.min.z) - used
    };
    for k in PUT_DOWN {
        let best = world
            .live()
            .filter(|o| o.kind == k && o.id != obj && !world.is_inside(o.id, obj))
            .map(|o| (free(o.id) < need, o.center().distance_xz(p), o.id))
            .min_by(|a, b| a.0.cmp(&b.0).then(a.1.total_cmp(&b.1)).then(a.2.cmp(&b.2)));
        if let Some((_, _, id)) = best {
            return Some(id);
        }
    }
    None
}

/// How awkward an object is to get at: 0 in the open, 1 per closed container to
/// open, 10 inside a drawer or a low cabinet (whose contents the follower often
/// cannot see or reach from its standing eye height).
pub fn access_cost(world: &World, id: ObjectId) -> u32 {
    let mut cost = 0;
    let mut cur = world.obj(id).parent;
    let mut guard = 0;
    while let Some(p) = cur {
        let o = world.obj(p);
        if o.kind.has(Affordances::OPENABLE) && o.kind.info().surface == Surface::Inside {
            cost += u32::from(!o.state.open);
            let low = o.aabb().max.y < 1.0;
            if o.kind == ObjectType::Drawer || (o.kind == ObjectType::Cabinet && low) {
                cost += 10;
            }
        }
        cur = o.parent;
        guard += 1;
        if guard > world.objects.len() {
            break;
        }
    }
    cost
}

/// Pick `object` up (opening its containers) and place it on or in `receptacle`
/// (opening the receptacle and its containers).
pub fn plan_pick_and_place(world: &World, object: ObjectId, receptacle: ObjectId) -> Vec<Step> {
    let mut p = Planner::new(world);
    p.hold(object);
    p.place(receptacle);
    p.steps
}

/// Make room on `receptacle` and put `object` on it: every object in `off` is
/// moved from the receptacle to `aside`, then `object` and the objects of
/// `back` (taken off too, to be packed again) go on the receptacle in the given
/// order. With `back` empty this only clears `off` away.
pub fn plan_repack(
    world: &World,
    object: ObjectId,
    receptacle: ObjectId,
    off: &[ObjectId],
    back: &[ObjectId],
    aside: ObjectId,
) -> Vec<Step> {
    let mut p = Planner::new(world);
    if p.held.is_some_and(|h| h != object) {
        p.aside(aside);
    }
    let holding = p.held == Some(object);
    if holding {
        p.aside(aside);
    }
    for &o in off.iter().chain(back) {
        p.hold(o);
        p.aside(aside);
    }
    let order: Vec<ObjectId> = std::iter::once(object)
        .chain(back.iter().copied())
        .collect();
    for o in order {
        p.hold(o);
        p.place(receptacle);
    }
    p.steps
}

/// Slice `target`: get a knife (a held one, else the nearest Knife or ButterKnife,
/// preferring the easiest to get at, see [`access_cost`]), slice, then put the knife on the nearest counter top
/// (or table). `None` without a knife.
pub fn plan_slice(world: &World, target: ObjectId) -> Option<Vec<Step>> {
    let mut p = Planner::new(world);
    let knives = [ObjectType::Knife, ObjectType::ButterKnife];
    let holding_knife = p.held.is_some_and(|h| knives.contains(&world.obj(h).kind));
    if !holding_knife {
        let near = world.obj(target).center();
        let knife = world
            .live()
            .filter(|o| knives.contains(&o.kind))
            .map(|o| (access_cost(world, o.id), o.center().distance_xz(near), o.id))
            .min_by(|a, b| a.0.cmp(&b.0).then(a.1.total_cmp(&b.1)).then(a.2.cmp(&b.2)))?
            .2;
        p.hold(knife);
    }
    p.reveal(target);
    p.steps.push(Step::Slice(target));
    let knife = p.held?;
    let counter = put_down(world, knife, world.obj(target).center())?;
    p.put_down_on(counter);
    Some(p.steps)
}

/// Clean `dish`: pick it up, put it in the nearest sink basin, run the basin's
/// faucet (on, then off), pick it up again. `None` without a sink and faucet.
pub fn plan_clean(world: &World, dish: ObjectId) -> Option<Vec<Step>> {
    let mut p = Planner::new(world);
    p.rinse(dish)?;
    Some(p.steps)
}

/// Fill `container` with water at the nearest sink (the same steps as cleaning).
pub fn plan_fill(world: &World, container: ObjectId) -> Option<Vec<Step>> {
    plan_clean(world, container)
}

/// Cook `obj` in the nearest microwave: open, place, close, on, off, open, pick up.
pub fn plan_cook(world: &World, obj: ObjectId) -> Option<Vec<Step>> {
    let mw = nearest(world, &[ObjectType::Microwave], world.obj(obj).center())?;
    let mut p = Planner::new(world);
    p.toggle(mw, false);
    p.hold(obj);
    p.place(mw);
    p.close(mw);
    p.toggle(mw, true);
    p.toggle(mw, false);
    p.open_container(mw);
    p.hold(obj);
    Some(p.steps)
}

/// Toast `bread_slice` in the nearest toaster: place, on, off, pick up.
pub fn plan_toast(world: &World, bread_slice: ObjectId) -> Option<Vec<Step>> {
    let t = nearest(
        world,
        &[ObjectType::Toaster],
        world.obj(bread_slice).center(),
    )?;
    let mut p = Planner::new(world);
    p.hold(bread_slice);
    p.place(t);
    p.toggle(t, true);
    p.toggle(t, false);
    p.hold(bread_slice);
    Some(p.steps)
}

/// Make coffee in `mug`: rinse it first if dirty, pour out any liquid into the
/// sink, place it in the nearest coffee machine and switch the machine on.
pub fn plan_coffee(world: &World, mug: ObjectId) -> Option<Vec<Step>> {
    let machine = nearest(world, &[ObjectType::CoffeeMachine], world.obj(mug).center())?;
    let mut p = Planner::new(world);
    let m = world.obj(mug);
    let mut liquid = m.state.liquid.is_some();
    if m.state.dirty {
        p.rinse(mug)?;
        liquid = true;
    }
    if liquid {
        let basin = nearest(world, &[ObjectType::SinkBasin], world.obj(mug).center())?;
        p.hold(mug);
        p.steps.push(Step::Pour(basin));
    }
    p.hold(mug);
    p.place(machine);
    p.toggle(machine, true);
    Some(p.steps)
}

/// Pick `id` up (opening its containers, putting down anything else held).
pub fn plan_hold(world: &World, id: ObjectId) -> Vec<Step> {
    let mut p = Planner::new(world);
    p.hold(id);
    p.steps
}

/// Water `plant`: fill `container` at the nearest sink unless it already holds
/// liquid, then pour it on the plant. `None` without a sink to fill at.
pub fn plan_water(world: &World, container: ObjectId, plant: ObjectId) -> Option<Vec<Step>> {
    let mut p = Planner::new(world);
    if world.obj(container).state.liquid.is_none() {
        p.rinse(container)?;
    }
    p.hold(container);
    p.steps.push(Step::Pour(plant));
    Some(p.steps)
}

/// Boil `obj` on the stove: fill `pot` with water at the nearest sink (unless it
/// holds liquid), put it on `burner`, put `obj` in it and light the burner.
pub fn plan_boil_stove(
    world: &World,
    obj: ObjectId,
    pot: ObjectId,
    burner: ObjectId,
) -> Option<Vec<Step>> {
    let mut p = Planner::new(world);
    if world.obj(pot).state.liquid.is_none() {
        p.rinse(pot)?;
    }
    if world.obj(pot).parent != Some(burner) || p.held == Some(pot) {
        p.hold(pot);
        p.place(burner);
    }
    p.hold(obj);
    p.place(pot);
    p.toggle(burner, true);
    Some(p.steps)
}

/// Boil `obj` in the nearest microwave: fill `bowl` with water (unless it holds
/// liquid), put the bowl in the microwave, `obj` in the bowl, close and run it.
pub fn plan_boil_microwave(world: &World, obj: ObjectId, bowl: ObjectId) -> Option<Vec<Step>> {
    let mw = nearest(world, &[ObjectType::Microwave], world.obj(obj).center())?;
    let mut p = Planner::new(world);
    p.toggle(mw, false);
    if world.obj(bowl).state.liquid.is_none() {
        p.rinse(bowl)?;
    }
    p.hold(bowl);
    p.place(mw);
    p.hold(obj);
    p.place(bowl);
    p.close(mw);
    p.toggle(mw, true);
    p.toggle(mw, false);
    Some(p.steps)
}

/// Clean (or fill) `dish` in the given sink or bathtub `basin` (see [`plan_clean`]).
/// `None` when the basin has no faucet.
pub fn plan_clean_in(world: &World, dish: ObjectId, basin: ObjectId) -> Option<Vec<Step>> {
    clean_in(world, dish, basin, false)
}

/// Rinse `dish` under `basin`'s faucet after clearing everything else out of
/// the basin (a cluttered sink may have no room for a plate).
pub fn plan_clean_cleared(world: &World, dish: ObjectId, basin: ObjectId) -> Option<Vec<Step>> {
    clean_in(world, dish, basin, true)
}

fn clean_in(world: &World, dish: ObjectId, basin: ObjectId, clear: bool) -> Option<Vec<Step>> {
    let faucet = *crate::rules::sink::faucets_of(world, basin).first()?;
    let mut p = Planner::new(world);
    if clear {
        p.clear(basin, dish);
    }
    p.hold(dish);
    p.place(basin);
    p.toggle(faucet, true);
    p.toggle(faucet, false);
    p.hold(dish);
    Some(p.steps)
}

/// Cook `obj` on the stove: put `pan` on `burner` (unless there), `obj` in the
/// pan, light the burner, switch it off again and pick `obj` up.
pub fn plan_cook_stove(world: &World, obj: ObjectId, pan: ObjectId, burner: ObjectId) -> Vec<Step> {
    let mut p = Planner::new(world);
    if world.obj(pan).parent != Some(burner) {
        p.hold(pan);
        p.place(burner);
    }
    p.hold(obj);
    p.place(pan);
    p.toggle(burner, true);
    p.toggle(burner, false);
    p.hold(obj);
    p.steps
}
