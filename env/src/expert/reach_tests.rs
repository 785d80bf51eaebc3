//! Reachability tests: the expert against a brute-force pose search, across
//! every room type, and the pickup census of the scenes.
//!
//! Not every generated placement can be reached by the follower (eye at 1.5 m,
//! reach 1.5 m to the hit point, no crouching), so some goals fail with
//! [`Reason::Unreachable`]; `unreachable_means_no_pose_shows_the_object` checks
//! against a brute-force search that those really have no pose. The causes seen
//! (see `pickup_census`): objects at the back of low drawers and cabinets and of
//! the fridge's bottom shelf (beyond reach, or, for drawers, drawn slid out while
//! their contents stay hidden in the carcass under the counter top); on top of
//! wall cabinets and high shelves (a top face above the eye is never visible);
//! behind appliances in counter corners; in the middle of beds and sofas.

use super::*;
use crate::catalog::ObjectType;
use crate::world::World;

/// Whether any reachable pose and pitch shows `id` with enough usable pixels
/// (brute force over every pose whose body is within reach of the object's box).
fn oracle_sees(sim: &Sim, id: ObjectId) -> bool {
    let b = sim.world().obj(id).aabb();
    let s = nav::search(sim, &Default::default());
    s.order.iter().any(|q| {
        let body = crate::world::body_at(q.gx, q.gz);
        let near = body.max(b.min).min(b.max);
        near.distance(body) <= view::REACH_MARGIN
            && view::PITCHES.iter().any(|p| {
                let w = view::world_at(sim, *q, *p);
                view::usable_pixels(&w, &w.agent, id).len() >= goto::MIN_PIXELS
            })
    })
}

/// Tries to pick up every pickupable object of a scene (opening its containers);
/// returns (successes, unreachable objects with their sim after the openings,
/// other failures).
type Census = (usize, Vec<(ObjectId, Sim)>, Vec<(ObjectId, Reason)>);

fn pickup_everything(fp: u32) -> Census {
    let base = Sim::new(fp, 0).unwrap();
    let w = base.world().clone();
    let (mut ok, mut unreachable, mut other) = (0, Vec::new(), Vec::new());
    for o in w
        .live()
        .filter(|o| o.kind.has(crate::catalog::Affordances::PICKUPABLE))
    {
        let mut sim = base.clone();
        let mut steps = plan_pick_and_place(&w, o.id, o.parent.unwrap());
        steps.pop();
        match Expert::new(Mode::Shortest).run(&mut sim, &steps) {
            Ok(_) => {
                assert_eq!(sim.world().agent.held, Some(o.id));
                ok += 1;
            }
            Err(ExpertError {
                reason: Reason::Unreachable,
                ..
            }) => unreachable.push((o.id, sim)),
            Err(e) => other.push((o.id, e.reason)),
        }
    }
    (ok, unreachable, other)
}

#[test]
fn unreachable_means_no_pose_shows_the_object() {
    for fp in [1, 2, 201, 301, 401] {
        let (ok, unreachable, other) = pickup_everything(fp);
        assert!(ok >= 10, "floorplan {fp}: {ok}");
        assert_eq!(other, vec![], "floorplan {fp}");
        for (id, sim) in &unreachable {
            assert!(
                !oracle_sees(sim, *id),
                "floorplan {fp}: {id:?} is reachable"
            );
        }
    }
}

/// Pickup census over all 120 floorplans (seed 0), by container: a diagnostic of
/// the scenes (run with `--ignored --nocapture`); about 15 s.
/// Most small objects of every home can be picked up by a real action sequence
/// (the scene generator places things within reach; see the drawer, fridge and
/// cabinet interiors in `World::support_box`). The census prints per-receptacle
/// counts with `--nocapture`.
#[test]
fn pickup_census() {
    let mut stats: std::collections::BTreeMap<String, (u32, u32)> = Default::default();
    for fp in crate::scene::floorplan_ids() {
        let w = Sim::new(fp, 0).unwrap().world().clone();
        let (_, unreachable, other) = pickup_everything(fp);
        for (id, r) in other {
            eprintln!("floorplan {fp}: {:?} {:?}: {r}", id, w.obj(id).kind);
        }
        for o in w
            .live()
            .filter(|o| o.kind.has(crate::catalog::Affordances::PICKUPABLE))
        {
            let p = w.obj(o.parent.unwrap());
            let low = p.kind == ObjectType::Cabinet && p.aabb().max.y < 1.0;
            let key = format!("{:?}{}", p.kind, if low { " (low)" } else { "" });
            let e = stats.entry(key).or_default();
            if unreachable.iter().any(|(id, _)| *id == o.id) {
                e.1 += 1;
            } else {
                e.0 += 1;
            }
        }
    }
    for (k, (ok, un)) in &stats {
        eprintln!("{k:>18}: picked up {ok:4}, unreachable {un:4}");
    }
    let ok: u32 = stats.values().map(|v| v.0).sum();
    let all: u32 = stats.values().map(|v| v.0 + v.1).sum();
    eprintln!("picked up {ok} of {all} small objects");
    assert!(
        ok * 100 >= all * 93,
        "only {ok} of {all} small objects can be picked up"
    );
}

#[test]
fn pickup_poses_avoid_lift_collisions() {
    // Kitchen 27: a pot in a low cabinet under a counter with a paper towel roll
    // standing where the nearest poses would lift the pot into it.
    let mut sim = Sim::new(27, 0).unwrap();
    let pot = sim.world().find(ObjectType::Pot).unwrap();
    let cab = sim.world().obj(pot).parent.unwrap();
    let mut steps = plan_pick_and_place(sim.world(), pot, cab);
    assert_eq!(steps.pop(), Some(Step::Place(cab)));
    let r = Expert::new(Mode::Shortest).run(&mut sim, &steps).unwrap();
    assert_eq!(sim.world().agent.held, Some(pot));
    assert!(r.iter().all(|s| s.success), "no failed Pickup");
}

/// A seeded pick-and-place goal in any room: a pickupable object and the farthest
/// fixed top-surface receptacle whose support box it fits (with room to spare).
fn room_goal(w: &World, seed: u64) -> Option<(ObjectId, ObjectId)> {
    use crate::catalog::{Affordances, Surface};
    let objs: Vec<&crate::world::Object> = w
        .live()
        .filter(|o| o.kind.has(Affordances::PICKUPABLE))
        .collect();
    let obj = objs[(seed as usize * 7 + 3) % objs.len()];
    let (s, c) = (obj.size, obj.center());
    let rec = w
        .live()
        .filter(|r| {
            let sb = r.support_box();
            let (dx, dz) = (sb.max.x - sb.min.x, sb.max.z - sb.min.z);
            r.is_fixed()
                && r.kind.info().surface == Surface::Top
                && Some(r.id) != obj.parent
                && dx.min(dz) > s.x.max(s.z) + 0.2
                && dx.max(dz) > 0.5
        })
        .max_by(|x, y| {
            let (dx, dy) = (x.center().distance_xz(c), y.center().distance_xz(c));
            dx.total_cmp(&dy).then(y.id.cmp(&x.id))
        })?;
    Some((obj.id, rec.id))
}

#[test]
fn pick_and_place_in_every_room_type() {
    let (mut ok, mut unreachable, mut full, mut n) = (0, 0, 0, 0);
    let (mut short, mut human) = (0, 0);
    for fp in crate::scene::floorplan_ids() {
        for seed in 0..=2u64 {
            let base = Sim::new(fp, seed).unwrap();
            let Some((obj, rec)) = room_goal(base.world(), seed) else {
                continue;
            };
            n += 1;
            let steps = plan_pick_and_place(base.world(), obj, rec);
            let mut sim = base.clone();
            match Expert::new(Mode::HumanLike { seed }).run(&mut sim, &steps) {
                Ok(r) => {
                    assert_eq!(sim.world().obj(obj).parent, Some(rec));
                    ok += 1;
                    human += r.len();
                    let mut s = base.clone();
                    short += Expert::new(Mode::Shortest)
                        .run(&mut s, &steps)
                        .unwrap()
                        .len();
                    assert_eq!(s.world().obj(obj).parent, Some(rec));
                }
                Err(e) if e.reason == Reason::Unreachable => unreachable += 1,
                Err(e) if e.reason == Reason::Failed(Failure::ReceptacleFull) => full += 1,
                Err(e) => panic!("floorplan {fp} seed {seed}: {e}"),
            }
        }
    }
    let (ms, mh) = (short as f64 / ok as f64, human as f64 / ok as f64);
    eprintln!(
        "rooms: {ok}/{n} done, {unreachable} unreachable objects, {full} full receptacles; \
         mean length shortest {ms:.1}, human-like {mh:.1}"
    );
    assert!(ok * 10 >= n * 8, "{ok}/{n}");
    assert!(mh > 2.0 * ms);
}
