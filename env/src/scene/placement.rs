//! Per-episode placement: which small objects a room gets, where each goes
//! (on or in a receptacle the way people keep things: food in the fridge,
//! cutlery in drawers, pans on burners, pillows on sofas), their initial
//! states, and the agent's start pose. Everything is drawn from the episode
//! seed, after the floorplan's furniture.
//!
//! A placed object's footprint lies inside its receptacle's support box (a
//! pan on a burner only needs its centre over the burner), its bottom on the
//! support box floor, and its box overlaps no furniture except its receptacle
//! (and what that is set into) and no other small object.

use super::layout::{access_distance, wall_box, Builder, Side};
use super::{Plan, RoomType};
use crate::catalog::{Affordances, ObjectType as T, Rooms, Surface};
use crate::geom::{Aabb, Vec3};
use crate::world::{Liquid, ObjectId, World};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Puts a light switch on a free stretch of wall with a free cell near it.
pub fn light_switch(b: &mut Builder, free: &[(i32, i32)]) -> bool {
    for _ in 0..60 {
        let side = Side::ALL[b.rng.random_range(0..4)];
        let len = b.wall_len(side);
        let t = b.uniform(0.2, len - 0.2);
        let bx = wall_box(&b.room(), side, t, 0.08, 0.02, 1.2, 0.12, 0.0);
        if !b.is_free(&bx, 0.03) {
            continue;
        }
        let id = b.put(T::LightSwitch, bx, side.yaw(), false, None);
        if access_distance(b.world.obj(id), free) <= 0.8 {
            b.world.obj_mut(id).state.on = true;
            return true;
        }
        b.world.objects.pop();
        b.hosts.pop();
    }
    false
}

/// Where objects of a type are kept: every receptacle type a home puts it on
/// or in, with a weight per receptacle instance. The lists follow where
/// AI2-THOR's scenes place each type, limited to Hearth's receptacles and to
/// spots it fits and an agent can reach: a bathroom's counter is the sink deck
/// (`Sink`); nothing starts in a bathtub, whose curtain or glass hides it from
/// the room; boots, which THOR keeps on the floor only, stand on a
/// chair, a shelf or a dresser; a newspaper, a box, a ball or a teddy bear
/// does not fit beside a television or a bedside lamp, nor a bath towel in a
/// cabinet. Nobody
/// keeps a pillow on a dining table or a laptop in the fridge, and no type but
/// the bath towel lives in a single place, so a task that tidies a type onto
/// one receptacle (pillows onto the bed) has something to do in most homes.
/// Small receptacles (dishes, a box) count once they are placed in the open;
/// slices are never placed.
fn receptacles(kind: T) -> &'static [(T, f32)] {
    use T::*;
    match kind {
        // ---- food ----
        Apple | Tomato => &[
            (CounterTop, 3.0),
            (DiningTable, 2.0),
            (Fridge, 4.0),
            (Microwave, 0.3),
            (SinkBasin, 0.3),
            (Bowl, 3.0),
            (Plate, 3.0),
        ],
        Potato => &[
            (CounterTop, 3.0),
            (DiningTable, 2.0),
            (Fridge, 4.0),
            (Microwave, 0.3),
            (SinkBasin, 0.3),
            (Pot, 3.0),
            (Pan, 1.5),
            (Plate, 2.0),
            (Bowl, 2.0),
        ],
        Egg => &[
            (CounterTop, 3.0),
            (DiningTable, 2.0),
            (Fridge, 4.0),
            (Microwave, 0.3),
            (SinkBasin, 0.3),
            (Bowl, 3.0),
            (Pan, 1.5),
            (Plate, 1.5),
        ],
        Lettuce => &[
            (CounterTop, 3.0),
            (DiningTable, 2.0),
            (Fridge, 4.0),
            (Bowl, 3.0),
            (Plate, 3.0),
        ],
        Bread => &[
            (CounterTop, 3.0),
            (DiningTable, 2.0),
            (Fridge, 1.0),
            (Microwave, 0.3),
        ],
        // ---- dishes and cookware ----
        Mug => &[
            (CounterTop, 3.0),
            (DiningTable, 2.0),
            (Cabinet, 2.0),
            (SinkBasin, 1.0),
            (CoffeeMachine, 1.0),
            (Microwave, 0.3),
            (Fridge, 0.3),
            (Shelf, 1.0),
            (Plate, 0.5),
        ],
        Cup => &[
            (CounterTop, 3.0),
            (DiningTable, 2.0),
            (Cabinet, 2.0),
            (SinkBasin, 1.0),
            (Fridge, 0.4),
            (Microwave, 0.3),
            (Shelf, 0.5),
        ],
        Bowl | Plate => &[
            (CounterTop, 3.0),
            (DiningTable, 2.0),
            (Cabinet, 2.0),
            (SinkBasin, 1.0),
            (Fridge, 0.4),
            (Microwave, 0.3),
            (Shelf, 0.5),
            (CoffeeTable, 0.5),
            (SideTable, 0.3),
            (TVStand, 0.3),
            (Dresser, 0.3),
        ],
        Pan | Pot => &[
            (StoveBurner, 3.0),
            (CounterTop, 2.0),
            (Cabinet, 1.5),
            (SinkBasin, 0.5),
            (DiningTable, 0.3),
            (Fridge, 0.2),
        ],
        Kettle => &[
            (StoveBurner, 3.0),
            (CounterTop, 2.0),
            (Cabinet, 1.5),
            (SinkBasin, 0.5),
            (DiningTable, 0.5),
            (Shelf, 0.3),
        ],
        Knife | Spatula | Ladle => &[
            (Drawer, 4.0),
            (CounterTop, 3.0),
            (DiningTable, 1.5),
            (SinkBasin, 0.3),
        ],
        ButterKnife | Fork | Spoon => &[
            (Drawer, 4.0),
            (CounterTop, 3.0),
            (DiningTable, 1.5),
            (SinkBasin, 0.3),
            (Plate, 1.0),
            (Pan, 0.3),
            (Pot, 0.3),
        ],
        SaltShaker | PepperShaker => &[
            (CounterTop, 3.0),
            (Cabinet, 1.5),
            (DiningTable, 1.5),
            (Drawer, 0.3),
            (Shelf, 0.5),
        ],
        DishSponge => &[
            (CounterTop, 2.0),
            (SinkBasin, 2.0),
            (Sink, 1.0),
            (Cabinet, 0.5),
            (Drawer, 0.3),
            (Plate, 0.3),
            (Bowl, 0.3),
        ],
        WineBottle | Bottle => &[
            (CounterTop, 3.0),
            (Fridge, 2.0),
            (Cabinet, 1.5),
            (DiningTable, 1.5),
            (Shelf, 0.5),
            (GarbageCan, 0.2),
        ],
        PaperTowelRoll => &[(CounterTop, 2.0), (DiningTable, 3.0), (Shelf, 1.0)],
        AluminumFoil => &[
            (CounterTop, 3.0),
            (Drawer, 1.0),
            (Cabinet, 1.0),
            (DiningTable, 1.0),
            (Shelf, 0.5),
        ],
        // ---- living room and bedroom ----
        Pillow => &[
            (Sofa, 4.0),
            (ArmChair, 3.0),
            (Bed, 4.0),
            (Dresser, 1.5),
            (Ottoman, 1.0),
            (Chair, 0.5),
        ],
        RemoteControl => &[
            (Sofa, 3.0),
            (CoffeeTable, 3.0),
            (ArmChair, 2.0),
            (TVStand, 2.0),
            (SideTable, 2.0),
            (Ottoman, 1.0),
            (DiningTable, 0.5),
            (Dresser, 0.5),
            (Shelf, 0.3),
            (Drawer, 0.5),
            (Box, 0.5),
        ],
        Newspaper => &[
            (CoffeeTable, 3.0),
            (Sofa, 2.0),
            (DiningTable, 2.0),
            (ArmChair, 1.5),
            (Ottoman, 1.0),
            (Shelf, 0.3),
            (Dresser, 0.3),
            (GarbageCan, 0.2),
        ],
        Laptop => &[
            (Desk, 3.0),
            (CoffeeTable, 2.0),
            (Sofa, 2.0),
            (Bed, 2.0),
            (DiningTable, 2.0),
            (TVStand, 1.0),
            (Dresser, 1.0),
            (SideTable, 1.0),
            (ArmChair, 1.0),
            (Ottoman, 1.0),
        ],
        Book => &[
            (Shelf, 2.0),
            (Desk, 2.0),
            (SideTable, 2.0),
            (Bed, 1.5),
            (CoffeeTable, 1.5),
            (Sofa, 1.0),
            (ArmChair, 0.5),
            (Ottoman, 0.5),
            (Dresser, 1.0),
            (DiningTable, 1.0),
            (TVStand, 1.0),
            (CounterTop, 0.5),
            (Drawer, 0.5),
            (Cabinet, 0.3),
            (Box, 0.3),
        ],
        CellPhone => &[
            (SideTable, 2.0),
            (Desk, 2.0),
            (Dresser, 2.0),
            (CoffeeTable, 2.0),
            (Bed, 1.0),
            (Sofa, 1.0),
            (ArmChair, 0.5),
            (TVStand, 1.0),
            (DiningTable, 1.0),
            (CounterTop, 1.0),
            (Shelf, 0.5),
            (Drawer, 1.0),
            (Safe, 0.5),
            (Box, 1.0),
        ],
        KeyChain | CreditCard => &[
            (SideTable, 2.0),
            (Dresser, 2.0),
            (Desk, 2.0),
            (CoffeeTable, 2.0),
            (TVStand, 1.0),
            (DiningTable, 1.0),
            (CounterTop, 1.0),
            (Sofa, 0.5),
            (Shelf, 1.0),
            (Drawer, 2.0),
            (Box, 2.0),
        ],
        Watch => &[
            (SideTable, 2.0),
            (Dresser, 2.0),
            (Desk, 2.0),
            (CoffeeTable, 1.5),
            (TVStand, 1.0),
            (DiningTable, 1.0),
            (Shelf, 1.0),
            (Drawer, 2.0),
            (Safe, 1.0),
            (Box, 2.0),
        ],
        CD => &[
            (Desk, 2.0),
            (SideTable, 2.0),
            (Dresser, 2.0),
            (Shelf, 1.0),
            (Drawer, 2.0),
            (Safe, 1.0),
            (Box, 2.0),
            (Chair, 0.3),
        ],
        Pen | Pencil => &[
            (Desk, 3.0),
            (SideTable, 2.0),
            (Dresser, 1.5),
            (CoffeeTable, 1.0),
            (DiningTable, 1.0),
            (CounterTop, 1.0),
            (Shelf, 1.0),
            (Drawer, 2.0),
            (Box, 1.0),
        ],
        AlarmClock => &[
            (SideTable, 3.0),
            (Desk, 2.0),
            (Dresser, 2.0),
            (Shelf, 1.0),
            (TVStand, 0.5),
            (CoffeeTable, 0.5),
        ],
        TissueBox => &[
            (SideTable, 2.0),
            (CoffeeTable, 2.0),
            (Dresser, 1.5),
            (Desk, 1.0),
            (TVStand, 1.0),
            (Shelf, 1.0),
            (DiningTable, 0.5),
            (Sink, 1.0),
            (Cabinet, 1.0),
        ],
        WateringCan => &[
            (SideTable, 2.0),
            (DiningTable, 2.0),
            (TVStand, 1.0),
            (CoffeeTable, 1.0),
            (Shelf, 1.0),
            (Dresser, 0.5),
        ],
        Box => &[
            (CoffeeTable, 2.0),
            (DiningTable, 1.5),
            (Desk, 1.5),
            (Dresser, 1.5),
            (SideTable, 1.0),
            (Shelf, 1.0),
            (Sofa, 0.5),
            (ArmChair, 0.5),
            (Ottoman, 0.5),
            (Chair, 0.3),
        ],
        Statue | Vase => &[
            (Shelf, 2.0),
            (SideTable, 2.0),
            (Dresser, 2.0),
            (CoffeeTable, 1.5),
            (TVStand, 1.5),
            (DiningTable, 1.5),
            (CounterTop, 1.0),
            (Desk, 1.0),
            (Cabinet, 0.5),
            (Safe, 0.3),
        ],
        TableTopDecor => &[
            (Shelf, 2.0),
            (SideTable, 2.0),
            (CoffeeTable, 1.5),
            (TVStand, 1.5),
            (DiningTable, 1.5),
            (Dresser, 1.5),
        ],
        Candle => &[
            (Shelf, 2.0),
            (SideTable, 2.0),
            (Dresser, 2.0),
            (CoffeeTable, 1.5),
            (TVStand, 1.5),
            (DiningTable, 1.5),
            (Desk, 1.0),
            (Sink, 1.0),
            (Cabinet, 1.0),
        ],
        TeddyBear => &[(Bed, 3.0), (Chair, 1.0), (Dresser, 1.0), (Desk, 0.5)],
        BasketBall => &[(Bed, 2.0), (Desk, 1.0), (Dresser, 1.0), (Chair, 1.0)],
        Dumbbell => &[
            (Bed, 1.0),
            (Desk, 1.0),
            (Dresser, 1.0),
            (Chair, 1.0),
            (Shelf, 0.5),
            (SideTable, 0.5),
        ],
        BaseballBat | TennisRacket => &[(Bed, 2.0), (Desk, 1.0), (Dresser, 1.0)],
        Boots => &[
            (Chair, 1.0),
            (Shelf, 1.0),
            (Dresser, 0.5),
            (LaundryHamper, 0.5),
        ],
        // ---- bathroom ----
        ToiletPaper => &[
            (ToiletPaperHanger, 3.0),
            (Shelf, 1.0),
            (Cabinet, 2.0),
            (Sink, 1.0),
        ],
        SoapBar => &[(Sink, 2.0), (SinkBasin, 1.0), (Shelf, 1.0), (Cabinet, 1.0)],
        SoapBottle => &[(CounterTop, 3.0), (Sink, 2.0), (Shelf, 2.0), (Cabinet, 1.5)],
        Towel => &[(TowelHolder, 1.0)],
        HandTowel => &[(HandTowelHolder, 5.0), (Cabinet, 0.5)],
        Cloth => &[
            (LaundryHamper, 3.0),
            (Cabinet, 2.0),
            (Sink, 1.0),
            (SinkBasin, 0.5),
            (Shelf, 1.0),
            (Drawer, 1.0),
            (Dresser, 1.0),
            (Desk, 0.3),
        ],
        SprayBottle => &[(Cabinet, 3.0), (Shelf, 1.5), (Sink, 1.0)],
        ScrubBrush | Plunger => &[(Cabinet, 3.0), (Shelf, 0.5)],
        _ => &[],
    }
}

/// The receptacle types objects of `kind` are placed on or in when a home is
/// populated, in table order (none for furniture and slices).
pub fn receptacles_of(kind: T) -> impl Iterator<Item = T> {
    receptacles(kind).iter().map(|(r, _)| *r)
}

/// (always, usually) staples of a room type; the rest come from the catalog.
fn staples(room: RoomType) -> (&'static [T], &'static [T]) {
    use T::*;
    match room {
        RoomType::Kitchen => (
            &[
                Plate, Bowl, Pan, Pot, Mug, Cup, Bread, Knife, Tomato, Lettuce, Potato, Apple,
            ],
            &[
                ButterKnife,
                Egg,
                Fork,
                Spoon,
                Spatula,
                DishSponge,
                SaltShaker,
                PepperShaker,
                SoapBottle,
                Kettle,
                WineBottle,
                Bottle,
                PaperTowelRoll,
            ],
        ),
        RoomType::LivingRoom => (
            &[RemoteControl, Pillow],
            &[
                Book,
                Laptop,
                CellPhone,
                KeyChain,
                CreditCard,
                Newspaper,
                Statue,
                Vase,
                Watch,
                Box,
                WateringCan,
                TissueBox,
            ],
        ),
        RoomType::Bedroom => (
            &[Pillow, Book, CellPhone],
            &[
                Laptop,
                KeyChain,
                CreditCard,
                AlarmClock,
                CD,
                Pen,
                Pencil,
                TeddyBear,
                BasketBall,
                BaseballBat,
                TennisRacket,
                Watch,
                Box,
                Statue,
                Vase,
                TissueBox,
                Cloth,
            ],
        ),
        RoomType::Bathroom => (
            &[ToiletPaper, SoapBar, SoapBottle, Towel, HandTowel],
            &[
                Cloth,
                SprayBottle,
                ScrubBrush,
                Plunger,
                Candle,
                TissueBox,
                ToiletPaper,
            ],
        ),
    }
}

/// The small object types a room of this type always or usually gets (the
/// catalog's other types of the room turn up only as extras).
pub fn staple_objects(room: RoomType) -> impl Iterator<Item = T> {
    let (always, usually) = staples(room);
    let mut v: Vec<T> = always.to_vec();
    v.extend(usually.iter().filter(|t| !always.contains(t)));
    v.into_iter()
}

/// Small object types that spawn in a room (catalog room bits; no slicing products).
fn pool(room: RoomType) -> Vec<T> {
    T::ALL
        .iter()
        .copied()
        .filter(|t| {
            let i = t.info();
            !i.fixed && i.rooms != Rooms::NONE && i.rooms.0 & room.rooms_bit() != 0
        })
        .collect()
}

/// The episode world: the plan's furniture plus small objects from `seed`.
pub fn populate(plan: &Plan, seed: u64) -> World {
    let mut w = plan.world.clone();
    w.seed = seed;
    let mut rng =
        ChaCha8Rng::seed_from_u64(seed ^ (w.floorplan as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15));
    let room = w.room.kind;
    let (always, usually) = staples(room);
    let (lo, hi) = if room == RoomType::Kitchen {
        (25, 45)
    } else {
        (10, 25)
    };
    let target = rng.random_range(lo..=hi);
    let mut wanted: Vec<(T, bool)> = always.iter().map(|t| (*t, true)).collect();
    for t in usually {
        if rng.random_bool(0.7) {
            wanted.push((*t, false));
        }
    }
    let pool = pool(room);
    // Extras from the catalog, at most two of a type in all.
    let mut guard = 0;
    while wanted.len() < target && guard < 1000 {
        guard += 1;
        let t = pool[rng.random_range(0..pool.len())];
        if wanted.iter().filter(|(k, _)| *k == t).count() < 2 {
            wanted.push((t, false));
        }
    }
    let mut recs: Vec<ObjectId> = w
        .objects
        .iter()
        .filter(|o| o.kind.has(Affordances::RECEPTACLE) && o.is_fixed())
        .map(|o| o.id)
        .collect();
    let mut placed: Vec<(ObjectId, Aabb)> = Vec::new();
    for (kind, must) in wanted {
        let tries = if must { 40 } else { 10 };
        if let Some(id) = place(&mut w, plan, &recs, &mut placed, kind, tries, &mut rng) {
            initial_state(&mut w, id, &mut rng);
            // Dishes and boxes in the open can hold later objects (an apple in a bowl).
            let parent_closed = w
                .obj(id)
                .parent
                .is_some_and(|p| w.obj(p).kind.has(Affordances::OPENABLE));
            if kind.has(Affordances::RECEPTACLE) && !parent_closed {
                recs.push(id);
            }
        }
    }
    for o in w.objects.iter_mut() {
        if matches!(o.kind, T::FloorLamp | T::DeskLamp) {
            o.state.on = rng.random_bool(0.5);
        }
    }
    if !plan.free.is_empty() {
        let (gx, gz) = plan.free[rng.random_range(0..plan.free.len())];
        w.agent.gx = gx;
        w.agent.gz = gz;
    }
    w.agent.heading = 90 * rng.random_range(0..4u16);
    w.agent.pitch = 30;
    w.agent.held = None;
    w
}

fn initial_state(w: &mut World, id: ObjectId, rng: &mut ChaCha8Rng) {
    let o = w.obj_mut(id);
    if matches!(
        o.kind,
        T::Mug | T::Cup | T::Bowl | T::Plate | T::Pan | T::Pot | T::Cloth
    ) && rng.random_bool(0.4)
    {
        o.state.dirty = true;
    }
    if matches!(o.kind, T::Mug | T::Cup | T::Pot) && rng.random_bool(0.15) {
        o.state.liquid = Some(Liquid::Water);
    }
}

/// Places one object of `kind`; returns its id, or `None` when no spot was found.
fn place(
    w: &mut World,
    plan: &Plan,
    recs: &[ObjectId],
    placed: &mut Vec<(ObjectId, Aabb)>,
    kind: T,
    tries: usize,
    rng: &mut ChaCha8Rng,
) -> Option<ObjectId> {
    let pr = receptacles(kind);
    let cands: Vec<(ObjectId, f32)> = recs
        .iter()
        .filter_map(|r| {
            let rk = w.obj(*r).kind;
            pr.iter().find(|(k, _)| *k == rk).map(|(_, wt)| (*r, *wt))
        })
        .collect();
    let total: f32 = cands.iter().map(|c| c.1).sum();
    if cands.is_empty() || total <= 0.0 {
        return None;
    }
    let base = kind.info().size;
    for _ in 0..tries {
        let mut x = rng.random_range(0.0..total);
        let mut rec = cands[cands.len() - 1].0;
        for (r, wt) in &cands {
            if x < *wt {
                rec = *r;
                break;
            }
            x -= wt;
        }
        let s = rng.random_range(0.9f32..1.1);
        let yaw0: u8 = rng.random_range(0..2);
        let sb = w.obj(rec).support_box();
        let surface = w.obj(rec).kind.info().surface;
        let centre_only = w.obj(rec).kind == T::StoveBurner;
        for yaw in [yaw0, 1 - yaw0] {
            let (sx, sy, sz) = if yaw == 0 {
                (base[0] * s, base[1] * s, base[2] * s)
            } else {
                (base[2] * s, base[1] * s, base[0] * s)
            };
            let (rx, rz) = (sb.max.x - sb.min.x, sb.max.z - sb.min.z);
            if !centre_only && (sx > rx || sz > rz) {
                continue;
            }
            if surface != Surface::Top && sy > sb.max.y - sb.min.y {
                continue;
            }
            let (cx, cz) = if centre_only {
                (sb.center().x, sb.center().z)
            } else {
                let ([xlo, xhi], [zlo, zhi]) = spawn_range(w.obj(rec), &sb, sx, sz);
                (rng.random_range(xlo..=xhi), rng.random_range(zlo..=zhi))
            };
            let pos = Vec3::new(cx, sb.min.y, cz);
            let bx = Aabb {
                min: Vec3::new(cx - sx / 2.0, pos.y, cz - sz / 2.0),
                max: Vec3::new(cx + sx / 2.0, pos.y + sy, cz + sz / 2.0),
            };
            if blocked(w, plan, rec, &bx)
                || !within_reach(&plan.free, &bx)
                || placed
                    .iter()
                    .any(|(o, p)| *o != rec && p.overlaps(&bx, -0.01))
            {
                continue;
            }
            let id = w.add(kind, pos, yaw, Vec3::new(sx, sy, sz), Some(rec));
            placed.push((id, bx));
            return Some(id);
        }
    }
    None
}

/// How far behind the front of a cabinet standing on the floor a new object
/// may start (metres): deeper in, the counter or sink over it hides the object
/// from every pose in the room.
pub(super) const LOW_CABINET_DEPTH: f32 = 0.2;

/// The ranges of centres (x, z) for an object of footprint `sx` x `sz` in
/// `rec`'s support box `sb`: anywhere it fits, but in a cabinet on the floor
/// only within [`LOW_CABINET_DEPTH`] of its front.
fn spawn_range(rec: &crate::world::Object, sb: &Aabb, sx: f32, sz: f32) -> ([f32; 2], [f32; 2]) {
    let mut x = [sb.min.x + sx / 2.0, sb.max.x - sx / 2.0];
    let mut z = [sb.min.z + sz / 2.0, sb.max.z - sz / 2.0];
    if rec.kind == T::Cabinet && sb.min.y < 0.5 {
        let d = LOW_CABINET_DEPTH;
        // The front faces -z turned by the yaw: 0 -z, 1 -x, 2 +z, 3 +x.
        match rec.yaw % 4 {
            0 => z[1] = z[1].min(z[0] + d),
            1 => x[1] = x[1].min(x[0] + d),
            2 => z[0] = z[0].max(z[1] - d),
            _ => x[0] = x[0].max(x[1] - d),
        }
    }
    (x, z)
}

/// Whether some free agent cell has its camera within reach of the box: the nearest
/// point of the box at most 1.35 m from the eye (reach is 1.5 m to the hit point; the
/// margin leaves room for where the object's visible pixels are). Occlusion is not
/// checked here.
fn within_reach(free: &[(i32, i32)], bx: &Aabb) -> bool {
    use crate::world::{CAMERA_HEIGHT, GRID};
    let dy = (CAMERA_HEIGHT - bx.max.y)
        .max(bx.min.y - CAMERA_HEIGHT)
        .max(0.0);
    free.iter().any(|&(gx, gz)| {
        let (x, z) = (gx as f32 * GRID, gz as f32 * GRID);
        let dx = (bx.min.x - x).max(x - bx.max.x).max(0.0);
        let dz = (bx.min.z - z).max(z - bx.max.z).max(0.0);
        dx * dx + dy * dy + dz * dz <= 1.35 * 1.35
    })
}

/// Whether `bx` (for an object in `rec`) overlaps furniture other than `rec` and its host.
fn blocked(w: &World, plan: &Plan, rec: ObjectId, bx: &Aabb) -> bool {
    let host = plan.hosts.get(rec.index()).copied().flatten();
    w.objects.iter().take(plan.world.objects.len()).any(|f| {
        f.id != rec
            && Some(f.id) != host
            && !matches!(f.kind, T::Floor | T::Wall)
            && f.aabb().overlaps(bx, 0.0)
    })
}
