//! Parameter sampling: tasks a scene supports and that are not already done.
//!
//! A family is feasible in a world when the objects it needs exist or can be
//! produced there: slices need their sliceable source and a knife; toast a
//! toaster; cooked potato slices a burner or microwave; anything that must be
//! clean, or a container that must be emptied, a faucet with its basin;
//! Coffee a mug and a coffee machine; Boil an uncooked potato, water, and a pot
//! on a burner or a pot/bowl in a microwave; Water Plant a plant and either a
//! pickupable fillable container with a faucet, or a container already holding
//! liquid. Placements must fit: the objects of a "Put All X In One Y" task
//! fit on one target instance, those of "Put All X On Y" on the target
//! instances together, and slices on their container, checked by packing them
//! one by one on a 5 cm grid around the fixtures and objects already there (a
//! lamp on a side table, a television on its stand, the basin of a sink deck),
//! as Place finds its free spots.
//!
//! "Put All X On Y" and "Put All X In One Y" are about a room's usual things:
//! X is one of the small objects its room type always or usually gets, Y one of
//! [`PUT_TARGETS`] that the room type usually has (furniture in at least half of
//! its floorplans, or a staple box) and one of the places X is kept
//! ([`scene::receptacles_of`]: pillows onto a bed or an arm chair, never into a
//! drawer). Occasional pieces (a living room's dining table, a bedroom's safe)
//! and occasional extras (boots, a dumbbell) are left out, so that every
//! combination of the vocabulary can be drawn in many homes, not two or three.
//!
//! Candidates are enumerated in a fixed order, built with [`Task::new`] (once
//! per thread: each built task is kept and shared), and
//! kept only if every shared part of the definition has its object in the
//! scene (the checker's sink, a Knife for slices, the serving spot: nothing can
//! make one) and the task is not satisfied at the start: that list is
//! [`drawable_tasks`],
//! and [`sample_task`] picks one of it uniformly with the caller's rng (the
//! only randomness), so a census of the lists over the floorplans covers
//! exactly what can be drawn.

use super::families::FAMILIES;
use super::Task;
use crate::catalog::{Affordances, ObjectType as T, Surface};
use crate::geom::{Aabb, Vec3};
use crate::scene;
use crate::world::{Liquid, Object, ObjectId, World};
use rand::Rng;
use rand_chacha::ChaCha8Rng;
use std::cell::RefCell;
use std::collections::HashMap;
use std::rc::Rc;
use std::sync::Arc;

/// Large receptacles that "Put All" tasks target.
const PUT_TARGETS: &[T] = &[
    T::ArmChair,
    T::Bathtub,
    T::Bed,
    T::Box,
    T::Cabinet,
    T::CoffeeTable,
    T::CounterTop,
    T::Desk,
    T::DiningTable,
    T::Drawer,
    T::Dresser,
    T::GarbageCan,
    T::LaundryHamper,
    T::Ottoman,
    T::Safe,
    T::Shelf,
    T::SideTable,
    T::Sink,
    T::Sofa,
    T::TVStand,
];

/// Small objects "Put All" tasks leave alone: plungers and scrub brushes stand
/// on the floor by the toilet in real bathrooms, and the floor holds nothing
/// here; they are kept in a cabinet or on a wall shelf instead, which few
/// bathrooms have together (and a plunger fits only some cabinets), so a task
/// to gather them could be drawn in a handful of homes only.
const NOT_PUT: &[T] = &[T::Plunger, T::ScrubBrush];

/// Boxes with the objects they bound.
type Boxes = Vec<(ObjectId, Aabb)>;

struct Scene<'a> {
    w: &'a World,
    /// [`standing`] per receptacle instance, listed once per scene.
    standing: RefCell<HashMap<ObjectId, Rc<Boxes>>>,
}

impl<'a> Scene<'a> {
    fn new(w: &'a World) -> Scene<'a> {
        Scene {
            w,
            standing: RefCell::default(),
        }
    }
    /// [`room_for`] with the standing boxes of each instance listed once.
    fn room_for(&self, ys: &[&Object], x: T, sizes: &[Vec3], one: bool) -> bool {
        let bin = |y: &Object| {
            let stand = self
                .standing
                .borrow_mut()
                .entry(y.id)
                .or_insert_with(|| Rc::new(standing(self.w, y)))
                .clone();
            Bin::new(self.w, y, x, &stand)
        };
        room_for(ys, sizes, one, bin)
    }
    fn of(&self, t: T) -> impl Iterator<Item = &Object> + '_ {
        self.w
            .live()
            .filter(move |o| o.kind.task_class() == t.task_class())
    }
    fn has(&self, t: T) -> bool {
        self.of(t).next().is_some()
    }
    fn faucet(&self) -> bool {
        self.w
            .live()
            .any(|o| o.kind == T::Faucet && o.link.is_some())
    }
    fn knife(&self) -> bool {
        self.w.live().any(|o| o.kind.is_knife())
    }
    /// Instances of `t` usable as a clean container (clean, or cleanable).
    fn usable(&self, t: T) -> usize {
        let f = self.faucet();
        self.of(t).filter(|o| f || !o.state.dirty).count()
    }
    fn cook_potato(&self) -> bool {
        self.has(T::StoveBurner) || self.has(T::Microwave)
    }
    fn toast(&self) -> bool {
        self.has(T::Toaster)
    }
    /// Whether these slices fit together on one usable instance of `y`.
    fn serve_on(&self, y: T, slices: &[(T, usize)]) -> bool {
        let f = self.faucet();
        let inst: Vec<&Object> = self.of(y).filter(|o| f || !o.state.dirty).collect();
        let sizes: Vec<Vec3> = slices
            .iter()
            .flat_map(|&(t, n)| {
                let [x, h, z] = t.info().size;
                std::iter::repeat_n(Vec3::new(x, h, z), n)
            })
            .collect();
        let class = slices.first().map_or(y, |(t, _)| *t);
        self.room_for(&inst, class, &sizes, true)
    }
}

/// Grid pitch of the packing check (metres), the Place action's.
const PACK_STEP: f32 = 0.05;

/// A receptacle instance with the boxes already taking room in it.
struct Bin {
    support: Aabb,
    taken: Vec<Aabb>,
}

impl Bin {
    /// `y` with the boxes `standing` in its support region ([`standing`]) except
    /// the objects of class `x` with their contents, which are the ones to be placed.
    fn new(w: &World, y: &Object, x: T, standing: &[(ObjectId, Aabb)]) -> Bin {
        // (Listed only when some box stands in the support region.)
        let moving = std::cell::OnceCell::new();
        let moving = || {
            moving.get_or_init(|| {
                w.live()
                    .filter(|o| o.kind.task_class() == x.task_class())
                    .map(|o| o.id)
                    .collect::<Vec<ObjectId>>()
            })
        };
        let taken = standing
            .iter()
            .filter(|(id, _)| !moving().iter().any(|m| m == id || w.is_inside(*id, *m)))
            .map(|(_, b)| *b)
            .collect();
        Bin {
            support: y.support_box(),
            taken,
        }
    }

    /// Puts a box of `size` (either way round) at the first free spot of a
    /// 5 cm grid over the support box; whether there was one.
    fn put(&mut self, size: Vec3) -> bool {
        let sb = self.support;
        if size.y > sb.max.y - sb.min.y + 0.001 {
            return false;
        }
        for (sx, sz) in [(size.x, size.z), (size.z, size.x)] {
            let (xlo, xhi) = (sb.min.x + sx / 2.0, sb.max.x - sx / 2.0);
            let (zlo, zhi) = (sb.min.z + sz / 2.0, sb.max.z - sz / 2.0);
            if xhi < xlo - 0.001 || zhi < zlo - 0.001 {
                continue;
            }
            let steps = |lo: f32, hi: f32| {
                let k = ((hi - lo).max(0.0) / PACK_STEP) as usize;
                (0..=k + 1).map(move |i| (lo + i as f32 * PACK_STEP).min(hi.max(lo)))
            };
            for cz in steps(zlo, zhi) {
                for cx in steps(xlo, xhi) {
                    let b = Aabb {
                        min: Vec3::new(cx - sx / 2.0, sb.min.y, cz - sz / 2.0),
                        max: Vec3::new(cx + sx / 2.0, sb.min.y + size.y, cz + sz / 2.0),
                    };
                    if !self.taken.iter().any(|t| t.overlaps(&b, 0.001)) {
                        self.taken.push(b);
                        return true;
                    }
                }
            }
        }
        false
    }
}

/// The boxes (in world order) of whatever stands in `y`'s support region except
/// `y` itself, the floor and walls, and the furniture it is part of (a box that
/// holds `y`'s).
fn standing(w: &World, y: &Object) -> Boxes {
    let support = y.support_box();
    let yb = y.aabb();
    let holds = |b: &Aabb| {
        b.min.x <= yb.min.x + 0.01
            && b.min.y <= yb.min.y + 0.01
            && b.min.z <= yb.min.z + 0.01
            && b.max.x >= yb.max.x - 0.01
            && b.max.y >= yb.max.y - 0.01
            && b.max.z >= yb.max.z - 0.01
    };
    w.live()
        .filter(|o| o.id != y.id && !matches!(o.kind, T::Floor | T::Wall))
        .map(|o| (o.id, o.aabb()))
        .filter(|(_, b)| b.overlaps(&support, 0.001) && !holds(b))
        .collect()
}

/// Whether objects of these sizes can all be placed on the instances `ys`
/// (`one`: all on a single one; `bin` gives an instance's free room), packed one
/// by one around the fixtures and objects already there, the way Place finds
/// free spots.
fn room_for(ys: &[&Object], sizes: &[Vec3], one: bool, bin: impl Fn(&Object) -> Bin) -> bool {
    if one {
        return ys.iter().any(|y| {
            let mut bin = bin(y);
            sizes.iter().all(|s| bin.put(*s))
        });
    }
    let mut bins: Vec<Bin> = ys.iter().map(|y| bin(y)).collect();
    sizes.iter().all(|s| bins.iter_mut().any(|b| b.put(*s)))
}

fn strs(v: &[&str]) -> Vec<String> {
    v.iter().map(|s| s.to_string()).collect()
}

/// Candidate parameter lists of `family` in this world, in a fixed order.
pub(super) fn candidates(w: &World, family: &str) -> Vec<Vec<String>> {
    let s = Scene::new(w);
    let fillable = [
        T::Bottle,
        T::Bowl,
        T::Cup,
        T::Kettle,
        T::Mug,
        T::Pot,
        T::WateringCan,
        T::WineBottle,
    ];
    let sliceables = [T::Apple, T::Bread, T::Lettuce, T::Potato, T::Tomato];
    let containers = [T::Plate, T::Bowl];
    let mut out = vec![];
    match family {
        "Water Plant" => {
            let water = s.faucet() && fillable.iter().any(|t| s.has(*t));
            let carried = w.live().any(|o| {
                o.kind.has(Affordances::PICKUPABLE)
                    && o.kind.has(Affordances::FILLABLE)
                    && o.state.liquid.is_some()
            });
            if s.has(T::HousePlant) && (water || carried) {
                out.push(vec![]);
            }
        }
        "Coffee" => {
            let basin = s.has(T::SinkBasin);
            let mug_ok = s.of(T::Mug).any(|m| {
                (s.faucet() || !m.state.dirty)
                    && (basin || matches!(m.state.liquid, None | Some(Liquid::Coffee)))
            });
            if mug_ok && s.has(T::CoffeeMachine) {
                out.push(vec![]);
            }
        }
        "Clean All X" if s.faucet() => {
            for t in T::ALL
                .iter()
                .filter(|t| t.has(Affordances::DIRTYABLE | Affordances::PICKUPABLE))
            {
                if s.has(*t) {
                    out.push(strs(&[t.name()]));
                }
            }
            if s.has(T::Bowl) && s.has(T::Plate) {
                out.push(strs(&["Dishware"]));
            }
        }
        "Put All X On Y" | "Put All X In One Y" => {
            let one = family == "Put All X In One Y";
            let room = w.room.kind;
            let staples: Vec<T> = scene::staple_objects(room).collect();
            let usual = |y: T| scene::usual_furniture(room).contains(&y) || staples.contains(&y);
            let kept = |x: T, y: T| scene::receptacles_of(x).any(|r| r.task_class() == y);
            for x in T::ALL
                .iter()
                .filter(|t| staples.contains(t) && !NOT_PUT.contains(t))
            {
                let n = s.of(*x).count();
                if n == 0 || n > 4 {
                    continue;
                }
                let ys = PUT_TARGETS
                    .iter()
                    .filter(|y| **y != *x && usual(**y) && kept(*x, **y) && s.has(**y));
                let sizes: Vec<Vec3> = s.of(*x).map(|o| o.size).collect();
                for y in ys {
                    let inst: Vec<&Object> = s.of(*y).collect();
                    if !s.room_for(&inst, *x, &sizes, one) {
                        continue;
                    }
                    let prep = match y.info().surface {
                        Surface::Top => "on",
                        _ => "in",
                    };
                    out.push(strs(&[x.name(), prep, y.name()]));
                }
            }
        }
        "Boil X" => {
            let vessel =
                (s.has(T::Pot) && s.cook_potato()) || (s.has(T::Bowl) && s.has(T::Microwave));
            // Only a potato that becomes cooked in the water boils.
            let raw = s.of(T::Potato).any(|o| !o.state.cooked);
            if raw && s.faucet() && vessel {
                out.push(strs(&["Potato"]));
            }
        }
        "Plate Of Toast"
            if s.has(T::Bread)
                && s.knife()
                && s.toast()
                && s.serve_on(T::Plate, &[(T::BreadSliced, 1)]) =>
        {
            out.push(vec![]);
        }
        "N Slices Of X In Y" | "N Cooked Slices Of X In Y" if s.knife() => {
            let cooked = family == "N Cooked Slices Of X In Y";
            for x in sliceables.iter().filter(|x| s.has(**x)) {
                let (product, pieces) = x.info().slices_into.unwrap_or((*x, 1));
                let can_cook = match x {
                    T::Potato => s.cook_potato(),
                    T::Bread => s.toast() || s.cook_potato(),
                    _ => false,
                };
                if cooked && !can_cook {
                    continue;
                }
                for y in containers {
                    for n in 1..=pieces.min(3) as usize {
                        if s.serve_on(y, &[(product, n)]) {
                            out.push(strs(&[&n.to_string(), x.name(), "on", y.name()]));
                        }
                    }
                }
            }
        }
        "Sandwich" => {
            let ok = [T::Bread, T::Lettuce, T::Tomato].iter().all(|t| s.has(*t));
            if ok && s.knife() && s.toast() {
                for (l, t) in [(1, 1), (1, 2), (2, 1), (2, 2)] {
                    let slices = [
                        (T::BreadSliced, 2),
                        (T::LettuceSliced, l),
                        (T::TomatoSliced, t),
                    ];
                    if s.serve_on(T::Plate, &slices) {
                        out.push(strs(&[&l.to_string(), &t.to_string()]));
                    }
                }
            }
        }
        "Salad" if s.knife() => {
            for (l, t, p) in [
                (1, 1, 0),
                (1, 1, 1),
                (2, 1, 1),
                (1, 2, 2),
                (0, 1, 2),
                (1, 0, 1),
            ] {
                let need = [(T::Lettuce, l), (T::Tomato, t), (T::Potato, p)];
                let slices = [
                    (T::LettuceSliced, l),
                    (T::TomatoSliced, t),
                    (T::PotatoSliced, p),
                ];
                if need.iter().all(|(k, n)| *n == 0 || s.has(*k))
                    && (p == 0 || s.cook_potato())
                    && s.serve_on(T::Plate, &slices)
                {
                    out.push(strs(&[&l.to_string(), &t.to_string(), &p.to_string()]));
                }
            }
        }
        "Breakfast" => out = breakfasts(w),
        _ => {}
    }
    out
}

/// Every breakfast the world supports, in a fixed order: each non-empty set
/// of the items it can make (coffee, plate of toast, potato dish, apple dish,
/// sandwich, salad), each container of the two dishes (Plate or Bowl; "Plate"
/// when the dish is not asked for), each serving receptacle present, as long as
/// the clean or cleanable plates and bowls cover the containers.
fn breakfasts(w: &World) -> Vec<Vec<String>> {
    let serve: Vec<T> = [T::DiningTable, T::CounterTop]
        .into_iter()
        .filter(|t| w.live().any(|o| o.kind == *t))
        .collect();
    if serve.is_empty() {
        return vec![];
    }
    let ok = |f: &str| !candidates(w, f).is_empty();
    let item = [
        ok("Coffee"),
        ok("Plate Of Toast"),
        candidates(w, "N Cooked Slices Of X In Y")
            .iter()
            .any(|p| p[1] == "Potato" && p[0] == "2"),
        candidates(w, "N Slices Of X In Y")
            .iter()
            .any(|p| p[1] == "Apple"),
        ok("Sandwich"),
        candidates(w, "Salad")
            .iter()
            .any(|p| p == &strs(&["1", "1", "1"])),
    ];
    let scene = Scene::new(w);
    let (plates, bowls) = (scene.usable(T::Plate), scene.usable(T::Bowl));
    let mut out = vec![];
    for set in 1u32..64 {
        let pick: Vec<u32> = (0..6).map(|i| (set >> i) & 1).collect();
        if (0..6).any(|i| pick[i] == 1 && !item[i]) {
            continue;
        }
        let dish = |i: usize| -> &'static [T] {
            if pick[i] == 1 {
                &[T::Plate, T::Bowl]
            } else {
                &[T::Plate]
            }
        };
        for &pc in dish(2) {
            for &ac in dish(3) {
                let on_plates = pick[1] + pick[4] + pick[5];
                let need = |c: T| {
                    on_plates * (c == T::Plate) as u32
                        + pick[2] * (pc == c) as u32
                        + pick[3] * (ac == c) as u32
                };
                if need(T::Plate) as usize > plates || need(T::Bowl) as usize > bowls {
                    continue;
                }
                let n = |i: usize| pick[i].to_string();
                for sv in &serve {
                    out.push(vec![
                        n(0),
                        n(1),
                        n(2),
                        pc.name().into(),
                        n(3),
                        ac.name().into(),
                        n(4),
                        "1".into(),
                        "1".into(),
                        n(5),
                        "1".into(),
                        "1".into(),
                        "1".into(),
                        sv.name().into(),
                    ]);
                }
            }
        }
    }
    out
}

/// Every task of `family` the sampler draws from in `world`, in a fixed order:
/// the candidates whose needs the world meets, built with [`Task::new`] and not
/// satisfied at the start. [`sample_task`] picks one of them uniformly, so this
/// list is exactly what can be drawn (empty for an unknown family).
pub fn drawable_tasks(world: &World, family: &str) -> Vec<Task> {
    drawable(world, family)
        .into_iter()
        .map(|t| (*t).clone())
        .collect()
}

/// [`drawable_tasks`] as the shared tasks [`built`] keeps.
fn drawable(world: &World, family: &str) -> Vec<Arc<Task>> {
    built(family, candidates(world, family))
        .into_iter()
        .filter(|t| {
            super::check::shared_parts_available(t.definition(), world) && !t.is_satisfied(world)
        })
        .collect()
}

/// The tasks of `family` with these parameter lists, in their order (a list
/// [`Task::new`] refuses is left out). A task is a pure function of its family
/// and parameters, so each one is built once per thread and shared: sampling
/// then builds nothing but the task it returns. (Per thread, not behind a lock:
/// a process forked while another thread held such a lock would wait for it
/// forever.)
fn built(family: &str, params: Vec<Vec<String>>) -> Vec<Arc<Task>> {
    type Built = HashMap<String, HashMap<Vec<String>, Arc<Task>>>;
    thread_local! {
        static BUILT: RefCell<Built> = RefCell::default();
    }
    BUILT.with(|cell| {
        let mut keep = cell.borrow_mut();
        let tasks = keep.entry(family.to_string()).or_default();
        params
            .into_iter()
            .filter_map(|p| match tasks.get(&p) {
                Some(t) => Some(t.clone()),
                None => {
                    let t = Arc::new(Task::new(family, &p).ok()?);
                    tasks.insert(p, t.clone());
                    Some(t)
                }
            })
            .collect()
    })
}

/// A random task of `family` that `world` supports and that is not satisfied
/// in it (a uniform pick from [`drawable_tasks`]), or `None` when the family is
/// infeasible there (or unknown).
pub fn sample_task(world: &World, family: &str, rng: &mut ChaCha8Rng) -> Option<Task> {
    let tasks = drawable(world, family);
    if tasks.is_empty() {
        return None;
    }
    let i = rng.random_range(0..tasks.len());
    Some((*tasks[i]).clone())
}

/// Like [`sample_task`], but first stages the initial state TEACh's game setup
/// would give the family, where the generated one leaves nothing to do: for
/// "Clean All X" it dirties one random clean dirtyable pickupable object when
/// none is dirty (bathroom cloths are generated clean); for "Water Plant"
/// without a faucet it fills an empty pickupable fillable container with water
/// (a full watering can). Other families sample unchanged. The world is changed
/// only when a task is returned.
pub fn sample_task_staged(world: &mut World, family: &str, rng: &mut ChaCha8Rng) -> Option<Task> {
    if let Some(t) = sample_task(world, family, rng) {
        return Some(t);
    }
    let mut staged = world.clone();
    let pick = |w: &World, f: &dyn Fn(&Object) -> bool| -> Vec<crate::world::ObjectId> {
        w.live()
            .filter(|o| o.kind.has(Affordances::PICKUPABLE) && f(o))
            .map(|o| o.id)
            .collect()
    };
    let ids = match family {
        "Clean All X" => pick(&staged, &|o| o.kind.has(Affordances::DIRTYABLE)),
        "Water Plant" if Scene::new(&staged).has(T::HousePlant) => pick(&staged, &|o| {
            o.kind.has(Affordances::FILLABLE) && o.state.liquid.is_none()
        }),
        _ => vec![],
    };
    if ids.is_empty() {
        return None;
    }
    let id = ids[rng.random_range(0..ids.len())];
    match family {
        "Clean All X" => staged.obj_mut(id).state.dirty = true,
        _ => staged.obj_mut(id).state.liquid = Some(Liquid::Water),
    }
    let t = sample_task(&staged, family, rng)?;
    *world = staged;
    Some(t)
}

/// The families `world` supports (in the order of [`FAMILIES`]).
pub fn families_for(world: &World) -> Vec<&'static str> {
    FAMILIES
        .iter()
        .copied()
        .filter(|f| !drawable_tasks(world, f).is_empty())
        .collect()
}
