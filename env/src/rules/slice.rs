//! Slice: a held knife cuts a sliceable object into its slices.
//!
//! **What it does.** Replaces a sliceable source by the products its catalog
//! entry names (`TypeInfo::slices_into`): Bread gives 6 BreadSliced, Apple 4,
//! Lettuce and Tomato 7, Potato 5, and an Egg gives one EggCracked.
//!
//! **Preconditions** (checked in this order, before any change):
//! - the agent holds a `Knife` or `ButterKnife`, else [`Failure::KnifeNotInHand`];
//! - the target is alive and sliceable, else [`Failure::NotSliceable`].
//!
//! **Effects.** The source dies (`alive = false`, `parent = None`; its id is
//! never reused) and the products are appended with `World::add`, so their ids
//! are consecutive: [`Event::Sliced`]`(source, first, last)`. They lie in a row
//! along the source's longer horizontal axis, spread evenly over its extent
//! (thick slices of a small source overlap, as the pieces of a cut fruit do),
//! bottoms at the source's bottom, sizes from the catalog turned by the
//! source's yaw, each with the source's parent. A cooked (or boiled) potato
//! gives cooked (boiled) slices. Nothing ever rests on a sliceable (it is not a
//! receptacle), so no other object moves.

use super::Event;
use crate::action::Failure;
use crate::catalog::{Affordances, ObjectType};
use crate::geom::Vec3;
use crate::world::{ObjectId, World};

/// Checks whether `target` can be sliced now.
pub fn check(world: &World, target: ObjectId) -> Result<(), Failure> {
    let knife = world
        .agent
        .held
        .is_some_and(|h| world.obj(h).kind.is_knife());
    if !knife {
        return Err(Failure::KnifeNotInHand);
    }
    let o = world.obj(target);
    if !o.alive || !o.kind.has(Affordances::SLICEABLE) || o.kind.info().slices_into.is_none() {
        return Err(Failure::NotSliceable);
    }
    Ok(())
}

/// The catalog size of `kind` turned by `yaw` quarter turns.
pub fn catalog_size(kind: ObjectType, yaw: u8) -> Vec3 {
    let s = kind.info().size;
    if yaw % 2 == 1 {
        Vec3::new(s[2], s[1], s[0])
    } else {
        Vec3::new(s[0], s[1], s[2])
    }
}

/// Slices `target`, after [`check`]; returns the first and last product ids.
pub fn slice(
    world: &mut World,
    target: ObjectId,
    events: &mut Vec<Event>,
) -> Result<(ObjectId, ObjectId), Failure> {
    check(world, target)?;
    let src = world.obj(target).clone();
    let Some((product, n)) = src.kind.info().slices_into else {
        return Err(Failure::NotSliceable); // excluded by `check`
    };
    let n = n.max(1);
    let size = catalog_size(product, src.yaw);
    let along_z = src.size.z >= src.size.x;
    let len = if along_z { src.size.z } else { src.size.x };
    let carry_cooking = product.has(Affordances::COOKABLE);
    let src_obj = world.obj_mut(target);
    src_obj.alive = false;
    src_obj.parent = None;
    let mut ids = Vec::with_capacity(n as usize);
    // Slices lie in a row inside the source's extent along its long axis, and never
    // stick out of the receptacle they rest on (an EggCracked is wider than the egg).
    let thick = if along_z { size.z } else { size.x };
    let span = (len - thick).max(0.0);
    let area = src.parent.map(|p| world.obj(p).support_box());
    for i in 0..n {
        let off = if n == 1 {
            0.0
        } else {
            -0.5 * span + i as f32 * span / (n - 1) as f32
        };
        let mut pos = if along_z {
            Vec3::new(src.pos.x, src.pos.y, src.pos.z + off)
        } else {
            Vec3::new(src.pos.x + off, src.pos.y, src.pos.z)
        };
        if let Some(a) = area {
            let clamp = |v: f32, lo: f32, hi: f32, half: f32| {
                if hi - lo >= 2.0 * half {
                    v.clamp(lo + half, hi - half)
                } else {
                    v
                }
            };
            pos.x = clamp(pos.x, a.min.x, a.max.x, size.x * 0.5);
            pos.z = clamp(pos.z, a.min.z, a.max.z, size.z * 0.5);
        }
        let id = world.add(product, pos, src.yaw, size, src.parent);
        let slice = world.obj_mut(id);
        slice.source = Some(target);
        slice.state.placed = src.state.placed;
        if carry_cooking {
            let s = &mut world.obj_mut(id).state;
            s.cooked = src.state.cooked;
            s.boiled = src.state.boiled;
        }
        ids.push(id);
    }
    let (first, last) = (ids[0], ids[ids.len() - 1]);
    events.push(Event::Sliced(target, first, last));
    Ok((first, last))
}

#[cfg(test)]
mod tests {
    use super::super::testutil::*;
    use super::*;

    fn with_knife(kind: ObjectType) -> (World, ObjectId) {
        let mut w = kitchen();
        let c = counter(&mut w);
        let knife = put(&mut w, kind, [2.0, 1.15, 1.45], None);
        w.agent.held = Some(knife);
        (w, c)
    }

    #[test]
    fn bread_gives_six_slices_on_the_same_parent() {
        let (mut w, c) = with_knife(ObjectType::Knife);
        let bread = put(&mut w, ObjectType::Bread, [2.0, 0.9, 2.2], Some(c));
        let n0 = w.objects.len() as u32;
        let mut ev = Vec::new();
        let (first, last) = slice(&mut w, bread, &mut ev).unwrap();
        assert_eq!((first, last), (ObjectId(n0), ObjectId(n0 + 5)));
        assert_eq!(ev, vec![Event::Sliced(bread, first, last)]);
        assert!(!w.obj(bread).alive);
        assert_eq!(w.obj(bread).parent, None);
        let slices: Vec<_> = w
            .live()
            .filter(|o| o.kind == ObjectType::BreadSliced)
            .collect();
        assert_eq!(slices.len(), 6);
        for (i, s) in slices.iter().enumerate() {
            assert_eq!(s.parent, Some(c));
            assert_eq!(s.size, Vec3::new(0.11, 0.11, 0.03));
            assert_eq!(s.pos.y, 0.9);
            assert_eq!(s.pos.x, 2.0);
            // Six 3 cm slices spread over the loaf's 28 cm: centres 5 cm apart.
            let want = 2.2 - 0.125 + i as f32 * 0.05;
            assert!((s.pos.z - want).abs() < 1e-5, "{} vs {want}", s.pos.z);
        }
        assert_eq!(w.check_invariants(), Ok(()));
    }

    #[test]
    fn egg_cracks_into_one_egg_cracked_with_a_butter_knife() {
        let (mut w, c) = with_knife(ObjectType::ButterKnife);
        let egg = put(&mut w, ObjectType::Egg, [1.8, 0.9, 2.1], Some(c));
        let mut ev = Vec::new();
        let (first, last) = slice(&mut w, egg, &mut ev).unwrap();
        assert_eq!(first, last);
        let cracked = w.obj(first);
        assert_eq!(cracked.kind, ObjectType::EggCracked);
        assert_eq!(cracked.pos, Vec3::new(1.8, 0.9, 2.1));
        assert_eq!(cracked.parent, Some(c));
        assert!(!w.obj(egg).alive);
        assert_eq!(ev, vec![Event::Sliced(egg, first, first)]);
    }

    #[test]
    fn a_turned_source_slices_along_x_and_cooked_potato_gives_cooked_slices() {
        let (mut w, c) = with_knife(ObjectType::Knife);
        let potato = put(&mut w, ObjectType::Potato, [2.0, 0.9, 2.2], Some(c));
        let p = w.obj_mut(potato);
        p.yaw = 1;
        p.size = catalog_size(ObjectType::Potato, 1);
        p.state.cooked = true;
        let mut ev = Vec::new();
        let (first, last) = slice(&mut w, potato, &mut ev).unwrap();
        assert_eq!(last.0 - first.0, 4);
        for i in first.0..=last.0 {
            let s = w.obj(ObjectId(i));
            assert!(s.state.cooked && !s.state.boiled);
            assert_eq!(s.pos.z, 2.2);
            assert_eq!(s.yaw, 1);
            assert_eq!(s.size, catalog_size(ObjectType::PotatoSliced, 1));
        }
        assert!(w.obj(first).pos.x < w.obj(last).pos.x);
    }

    #[test]
    fn check_reports_each_reason() {
        let (mut w, c) = with_knife(ObjectType::Fork);
        let apple = put(&mut w, ObjectType::Apple, [2.0, 0.9, 2.2], Some(c));
        assert_eq!(check(&w, apple), Err(Failure::KnifeNotInHand));
        w.agent.held = None;
        assert_eq!(check(&w, apple), Err(Failure::KnifeNotInHand));
        let knife = put(&mut w, ObjectType::Knife, [2.0, 1.15, 1.45], None);
        w.agent.held = Some(knife);
        assert_eq!(check(&w, c), Err(Failure::NotSliceable));
        let sliced = put(&mut w, ObjectType::AppleSliced, [2.0, 0.9, 2.0], Some(c));
        assert_eq!(check(&w, sliced), Err(Failure::NotSliceable));
        assert_eq!(check(&w, apple), Ok(()));
        w.obj_mut(apple).alive = false;
        assert_eq!(check(&w, apple), Err(Failure::NotSliceable));
    }
}
