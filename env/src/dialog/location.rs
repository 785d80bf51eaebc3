//! Location hints computed from the scene: where an object is, as its parent
//! receptacle and a landmark ("the knife is in the drawer left of the sink").
//!
//! Landmarks are the big kitchen fixtures: Sink, Fridge, the stove (all
//! StoveBurners as one cluster: the box around them, the first burner's yaw),
//! Microwave, CoffeeMachine and DiningTable. The landmark is the one nearest
//! to the object (centre distance, ties to the lower object id), never the
//! parent itself nor of the parent's class. The relation is read from in front
//! of the landmark: its front for yaw k is (0,0,-1) rotated k quarter turns
//! clockwise seen from above (0 -z, 1 -x, 2 +z, 3 +x); a viewer facing the
//! landmark looks along minus the front, and their right is (d.z, -d.x) for a
//! viewing direction d (heading 0 looks +z, turning right gives +x). Above /
//! below win when the boxes are vertically disjoint and overlap in plan;
//! left / right need a lateral offset beyond the landmark's half width;
//! otherwise it is "next to". Landmarks farther than [`MAX_LANDMARK`] are not used.

use super::names;
use crate::catalog::{ObjectType as T, Surface};
use crate::geom::{yaw_front as front, Aabb};
use crate::world::{ObjectId, World};

/// The farthest a landmark may be from the object it locates (metres).
pub const MAX_LANDMARK: f32 = 2.5;

/// Where an object is, relative to a landmark.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Relation {
    /// Left of the landmark, seen from its front.
    LeftOf,
    /// Right of it.
    RightOf,
    /// Above it.
    Above,
    /// Below it.
    Below,
    /// Near it.
    NextTo,
}

impl Relation {
    /// The phrases that say it.
    pub fn phrases(self) -> &'static [&'static str] {
        match self {
            Relation::LeftOf => &["left of", "to the left of", "on the left of"],
            Relation::RightOf => &["right of", "to the right of", "on the right of"],
            Relation::Above => &["above", "over"],
            Relation::Below => &["below", "under", "underneath"],
            Relation::NextTo => &["next to", "near", "by"],
        }
    }
}

/// A computed hint: the object's parent type and a landmark with a relation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hint {
    /// The type of the object located.
    pub object: T,
    /// The task class of its direct parent receptacle (None: on the floor).
    pub parent: Option<T>,
    /// "in" (an interior or basin) or "on" the parent.
    pub inside: bool,
    /// The landmark's type (StoveBurner for the stove) and where the object is relative to it.
    pub landmark: Option<(T, Relation)>,
}

const LANDMARKS: [T; 6] = [
    T::Sink,
    T::Fridge,
    T::StoveBurner,
    T::Microwave,
    T::CoffeeMachine,
    T::DiningTable,
];

/// One landmark box with its type and yaw.
fn landmarks(world: &World) -> Vec<(T, Aabb, u8)> {
    let mut out = vec![];
    for kind in LANDMARKS {
        let objs: Vec<_> = world
            .live()
            .filter(|o| o.kind == kind || (kind == T::Sink && o.kind == T::SinkBasin))
            .collect();
        if kind == T::StoveBurner {
            if let Some(first) = objs.first() {
                let b = objs
                    .iter()
                    .fold(first.aabb(), |acc, o| acc.union(&o.aabb()));
                out.push((kind, b, first.yaw));
            }
            continue;
        }
        for o in objs.iter().filter(|o| o.kind == kind) {
            out.push((kind, o.aabb(), o.yaw));
        }
    }
    out
}

/// Where box `b` is relative to landmark box `l` with yaw `yaw`.
pub fn relation(b: Aabb, l: Aabb, yaw: u8) -> Relation {
    let plan_overlap =
        b.min.x < l.max.x && b.max.x > l.min.x && b.min.z < l.max.z && b.max.z > l.min.z;
    if plan_overlap && b.min.y >= l.max.y - 0.02 {
        return Relation::Above;
    }
    if plan_overlap && b.max.y <= l.min.y + 0.02 {
        return Relation::Below;
    }
    let (fx, fz) = front(yaw);
    let (dx, dz) = (-fx, -fz);
    let (rx, rz) = (dz, -dx);
    let (bc, lc) = (b.center(), l.center());
    let lateral = (bc.x - lc.x) * rx + (bc.z - lc.z) * rz;
    let half = 0.5 * ((l.max.x - l.min.x) * rx.abs() + (l.max.z - l.min.z) * rz.abs());
    if lateral > half.max(0.15) {
        Relation::RightOf
    } else if lateral < -half.max(0.15) {
        Relation::LeftOf
    } else {
        Relation::NextTo
    }
}

/// Whether people say "in" (not "on") for things held by a receptacle of
/// type `t`: closed interiors, basins, and vessels (bowls, pots, pans, cups).
pub fn holds_inside(t: T) -> bool {
    matches!(t.info().surface, Surface::Inside | Surface::Basin)
        || matches!(
            t.task_class(),
            T::Sink | T::Bathtub | T::Bowl | T::Pot | T::Pan | T::Cup | T::Mug | T::Toaster
        )
}

/// The hint for object `id` in `world`.
pub fn hint(world: &World, id: ObjectId) -> Hint {
    let o = world.obj(id);
    let parent = o.parent.map(|p| world.obj(p));
    let parent_class = parent.map(|p| p.kind.task_class());
    let inside = parent.is_some_and(|p| holds_inside(p.kind));
    let b = o.aabb();
    let c = b.center();
    let mut best: Option<(f32, T, Aabb, u8)> = None;
    for (kind, l, yaw) in landmarks(world) {
        if Some(kind) == parent_class
            || (kind == T::StoveBurner && parent_class == Some(T::StoveBurner))
        {
            continue;
        }
        let lc = l.center();
        let d = ((c.x - lc.x).powi(2) + (c.z - lc.z).powi(2)).sqrt();
        if d <= MAX_LANDMARK && best.is_none_or(|(bd, ..)| d < bd) {
            best = Some((d, kind, l, yaw));
        }
    }
    Hint {
        object: o.kind,
        parent: parent_class,
        inside,
        landmark: best.map(|(_, k, l, yaw)| (k, relation(b, l, yaw))),
    }
}

/// A location phrase from a hint, e.g. "in the drawer left of the sink"; the
/// `pick` closure chooses among alternatives (index below its argument).
pub fn phrase(h: &Hint, pick: &mut dyn FnMut(usize) -> usize) -> String {
    let mut s = match h.parent {
        Some(p) => {
            let syn = names::synonyms(p);
            let name = &syn[pick(syn.len())];
            format!("{} the {name}", if h.inside { "in" } else { "on" })
        }
        None => "on the floor".to_string(),
    };
    let big_parent = matches!(
        h.parent,
        Some(T::Fridge | T::DiningTable | T::Sink | T::Microwave)
    );
    if let (Some((l, r)), false) = (h.landmark, big_parent) {
        let rp = r.phrases();
        let syn = names::synonyms(l);
        s = format!("{s} {} the {}", rp[pick(rp.len())], syn[pick(syn.len())]);
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::Vec3;

    fn bx(x0: f32, y0: f32, z0: f32, x1: f32, y1: f32, z1: f32) -> Aabb {
        Aabb {
            min: Vec3::new(x0, y0, z0),
            max: Vec3::new(x1, y1, z1),
        }
    }

    #[test]
    fn relations_follow_the_landmark_front() {
        let sink = bx(2.0, 0.0, 0.0, 2.6, 0.9, 0.6);
        // Yaw 2: the front faces +z, a viewer looks along -z; their right is -x.
        let west = bx(1.0, 0.8, 0.1, 1.4, 1.0, 0.5);
        let east = bx(3.0, 0.8, 0.1, 3.4, 1.0, 0.5);
        assert_eq!(relation(west, sink, 2), Relation::RightOf);
        assert_eq!(relation(east, sink, 2), Relation::LeftOf);
        // Yaw 0: the front faces -z, the viewer looks +z, right is +x.
        assert_eq!(relation(east, sink, 0), Relation::RightOf);
        assert_eq!(relation(west, sink, 0), Relation::LeftOf);
        let up = bx(2.1, 1.5, 0.1, 2.5, 2.2, 0.5);
        let down = bx(2.1, -0.5, 0.1, 2.5, 0.0, 0.5);
        assert_eq!(relation(up, sink, 1), Relation::Above);
        assert_eq!(relation(down, sink, 1), Relation::Below);
        // Yaw 3 (front +x): a box beyond the sink along z is lateral (right is +z).
        let north = bx(2.1, 0.8, 1.0, 2.5, 1.0, 1.4);
        assert_eq!(relation(north, sink, 3), Relation::RightOf);
        assert_eq!(relation(north, sink, 1), Relation::LeftOf);
        let front_box = bx(2.1, 0.0, 0.7, 2.5, 0.5, 0.9);
        assert_eq!(relation(front_box, sink, 2), Relation::NextTo);
    }
}
