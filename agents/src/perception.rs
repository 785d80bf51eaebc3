//! Perception: a frame in, per-pixel semantic class, depth and instance out.
//!
//! [`Oracle`] passes the environment's ground-truth depth and segmentation through
//! (JARVIS's "ground-truth perception" setting); [`learned::Learned`] runs a trained
//! network, for both or either of the two. Classes are `ObjectType::id() + 1`, 0
//! where nothing; instances are opaque ids, 0 where nothing or unknown.

pub mod learned;
pub mod track;

use crate::Observation;
use std::borrow::Cow;

/// What perception gives the map and the executor for one frame.
#[derive(Clone, Debug)]
pub struct Percept<'a> {
    /// Planar depth in metres per pixel.
    pub depth: Cow<'a, [f32]>,
    /// Class per pixel (`ObjectType::id() + 1`, 0 none).
    pub semantic: Cow<'a, [u16]>,
    /// Instance per pixel (0 none or unknown).
    pub instance: Cow<'a, [u32]>,
}

/// A perception model.
pub trait Perception {
    /// Segments and measures one observation.
    fn perceive<'a>(&mut self, obs: &Observation<'a>) -> Percept<'a>;

    /// Whether an instance id names the same object in every frame (ground-truth
    /// instances); when not, the agent tracks regions itself ([`track::Tracker`]).
    fn instances_persist(&self) -> bool {
        true
    }
}

/// Ground-truth perception: the observation's own depth and segmentation images.
/// Missing images (empty slices) become "nothing" (infinite depth, class 0).
#[derive(Clone, Copy, Debug, Default)]
pub struct Oracle;

impl Perception for Oracle {
    fn perceive<'a>(&mut self, obs: &Observation<'a>) -> Percept<'a> {
        let n = obs.width * obs.height;
        let depth = if obs.depth.len() == n {
            Cow::Borrowed(obs.depth)
        } else {
            Cow::Owned(vec![f32::INFINITY; n])
        };
        let semantic = if obs.semantic.len() == n {
            Cow::Borrowed(obs.semantic)
        } else {
            Cow::Owned(vec![0; n])
        };
        let instance = if obs.instance.len() == n {
            Cow::Borrowed(obs.instance)
        } else {
            Cow::Owned(vec![0; n])
        };
        Percept {
            depth,
            semantic,
            instance,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn oracle_passes_ground_truth_through_and_fills_missing_images() {
        let depth = [1.0f32, 2.0];
        let sem = [0u16, 5];
        let obs = Observation {
            rgb: &[0; 6],
            depth: &depth,
            semantic: &sem,
            instance: &[],
            width: 2,
            height: 1,
            last_success: None,
        };
        let p = Oracle.perceive(&obs);
        assert_eq!(&*p.depth, &[1.0, 2.0]);
        assert_eq!(&*p.semantic, &[0, 5]);
        assert_eq!(&*p.instance, &[0, 0]);
    }
}
