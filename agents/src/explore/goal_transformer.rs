//! The Goal Transformer: a learned exploration policy that picks JARVIS's next
//! motion when the subgoal's target is not in the map, from the subgoals ahead,
//! the recent frames and the recent actions (trained by
//! `python -m hearth.train.goal_transformer` to imitate the expert's motions on
//! the train split's games).
//!
//! **Inputs.** The last [`Manifest::history`] frames, each shrunk to `size` px
//! (as perception shrinks them) and encoded by a frozen image encoder
//! (`encoder.onnx`: `rgb` [1, 3, S, S] floats 0-1 -> `feature` [1, F]; the
//! perception network's downsampling half, copied into the folder); the action
//! that led to each frame (`ActionKind::id()`, [`NO_ACTION`] for none); and the
//! first [`Manifest::subgoals`] interaction subgoals ahead as (verb index,
//! `ObjectType::id()`), padded with [`PAD_VERB`] / [`PAD_CLASS`]. Frames are
//! encoded only when the explorer is asked for a motion, and each frame once.
//!
//! **Output.** `model.onnx` (`features` [1, K, F], `actions` [1, K] int64,
//! `valid` [1, K] (1 for a real frame, 0 for left padding), `subgoals` [1, G, 2]
//! int64 -> `logits` [1, 6]) scores [`MOTIONS`]; the best one is taken (the
//! executor replaces a move that just failed by a random free one, as
//! Algorithm 3 says).

use super::Explorer;
use crate::onnx::{output, read_manifest, session, tensor_f32, tensor_i64};
use crate::perception::learned::shrink_rgb;
use crate::semantic_map::{Pose, SemanticMap};
use hearth_env::catalog::ObjectType;
use hearth_env::subgoal::{Subgoal, Verb};
use hearth_env::ActionKind;
use serde::Deserialize;
use std::collections::VecDeque;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

/// The motions it chooses among, in output order.
pub const MOTIONS: [ActionKind; 6] = [
    ActionKind::Forward,
    ActionKind::Backward,
    ActionKind::TurnLeft,
    ActionKind::TurnRight,
    ActionKind::PanLeft,
    ActionKind::PanRight,
];
/// The action id of "no action" (before an episode's first frame, and padding).
pub const NO_ACTION: i64 = 18;
/// The verb index of padding.
pub const PAD_VERB: i64 = 9;
/// The class id of padding.
pub const PAD_CLASS: i64 = ObjectType::ALL.len() as i64;

/// A verb's index (Navigate 0 .. Pour 8).
pub fn verb_index(v: Verb) -> i64 {
    match v {
        Verb::Navigate => 0,
        Verb::Pickup => 1,
        Verb::Place => 2,
        Verb::Open => 3,
        Verb::Close => 4,
        Verb::ToggleOn => 5,
        Verb::ToggleOff => 6,
        Verb::Slice => 7,
        Verb::Pour => 8,
    }
}

/// The (verb, class) tokens of the first `n` interaction subgoals of `upcoming`
/// (Navigate left out), padded to `n`.
pub fn subgoal_tokens(upcoming: &[Subgoal], n: usize) -> Vec<[i64; 2]> {
    let mut out: Vec<[i64; 2]> = upcoming
        .iter()
        .filter(|g| g.verb != Verb::Navigate)
        .take(n)
        .map(|g| [verb_index(g.verb), g.class.id() as i64])
        .collect();
    out.resize(n, [PAD_VERB, PAD_CLASS]);
    out
}

/// What `manifest.json` says (other fields are kept by the Python side).
#[derive(Clone, Debug, Deserialize)]
pub struct Manifest {
    /// "goal_transformer".
    pub kind: String,
    /// Frame side the encoder reads.
    pub size: usize,
    /// Frames of history (K).
    pub history: usize,
    /// Interaction subgoals ahead (G).
    pub subgoals: usize,
    /// Feature size (F).
    pub feature_dim: usize,
    /// The dataset it was trained on.
    pub dataset_sha256: String,
}

/// A trained Goal Transformer: its manifest and a pool of session pairs (encoder,
/// model), one per worker thread using it at once.
pub struct GoalModel {
    /// Where it was loaded from.
    pub dir: PathBuf,
    /// Its manifest.
    pub manifest: Manifest,
    pool: Mutex<Vec<(ort::session::Session, ort::session::Session)>>,
}

impl std::fmt::Debug for GoalModel {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "GoalModel({})", self.dir.display())
    }
}

impl GoalModel {
    /// Loads a Goal Transformer directory; with `dataset_sha256`, refuses a model
    /// trained on another dataset.
    pub fn load(dir: &Path, dataset_sha256: Option<&str>) -> Result<Arc<GoalModel>, String> {
        let manifest: Manifest =
            read_manifest(dir, "goal_transformer", "Goal Transformer", dataset_sha256)?;
        if manifest.size == 0 || manifest.history == 0 || manifest.feature_dim == 0 {
            return Err(format!(
                "{}: size, history and feature_dim must be positive",
                dir.display()
            ));
        }
        let pair = GoalModel::sessions(dir)?;
        Ok(Arc::new(GoalModel {
            dir: dir.to_path_buf(),
            manifest,
            pool: Mutex::new(vec![pair]),
        }))
    }

    fn sessions(dir: &Path) -> Result<(ort::session::Session, ort::session::Session), String> {
        Ok((
            session(&dir.join("encoder.onnx"))?,
            session(&dir.join("model.onnx"))?,
        ))
    }

    fn with_sessions<R>(
        &self,
        f: impl FnOnce(&mut ort::session::Session, &mut ort::session::Session) -> Result<R, String>,
    ) -> Result<R, String> {
        let taken = self.pool.lock().unwrap_or_else(|e| e.into_inner()).pop();
        let mut pair = match taken {
            Some(p) => p,
            None => GoalModel::sessions(&self.dir)?,
        };
        let r = f(&mut pair.0, &mut pair.1);
        self.pool
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .push(pair);
        r
    }

    /// The encoder's feature of a frame already shrunk to `size` (RGB bytes).
    pub fn encode(&self, small: &[u8]) -> Result<Vec<f32>, String> {
        let s = self.manifest.size;
        if small.len() != s * s * 3 {
            return Err(format!("a frame for the encoder is {s}x{s}x3 bytes"));
        }
        let mut x = vec![0f32; 3 * s * s];
        for (i, px) in small.chunks_exact(3).enumerate() {
            for c in 0..3 {
                x[c * s * s + i] = px[c] as f32 / 255.0;
            }
        }
        self.with_sessions(|enc, _| {
            let out = enc
                .run(ort::inputs!["rgb" => tensor_f32(vec![1, 3, s, s], x)?])
                .map_err(|e| format!("goal transformer encoder: {e}"))?;
            let (_, f) = output(&out, "feature")?;
            Ok(f)
        })
    }

    /// The motion scores for a history of (feature, previous action id), oldest
    /// first, and the subgoal tokens ahead.
    pub fn scores(
        &self,
        history: &[(Vec<f32>, i64)],
        subgoals: &[[i64; 2]],
    ) -> Result<Vec<f32>, String> {
        let (k, f, g) = (
            self.manifest.history,
            self.manifest.feature_dim,
            self.manifest.subgoals,
        );
        let take = history.len().min(k);
        let pad = k - take;
        let mut feats = vec![0f32; k * f];
        let mut acts = vec![NO_ACTION; k];
        let mut valid = vec![0f32; k];
        for (j, (feat, a)) in history[history.len() - take..].iter().enumerate() {
            if feat.len() != f {
                return Err(format!("a feature has {} values, not {f}", feat.len()));
            }
            feats[(pad + j) * f..(pad + j + 1) * f].copy_from_slice(feat);
            acts[pad + j] = *a;
            valid[pad + j] = 1.0;
        }
        let mut sg: Vec<i64> = subgoals
            .iter()
            .take(g)
            .flat_map(|t| t.iter().copied())
            .collect();
        while sg.len() < 2 * g {
            sg.extend([PAD_VERB, PAD_CLASS]);
        }
        self.with_sessions(|_, model| {
            let out = model
                .run(ort::inputs![
                    "features" => tensor_f32(vec![1, k, f], feats)?,
                    "actions" => tensor_i64(vec![1, k], acts)?,
                    "valid" => tensor_f32(vec![1, k], valid)?,
                    "subgoals" => tensor_i64(vec![1, g, 2], sg)?,
                ])
                .map_err(|e| format!("goal transformer: {e}"))?;
            let (_, logits) = output(&out, "logits")?;
            Ok(logits)
        })
    }
}

/// One remembered frame (shrunk and encoded only when the explorer is asked for
/// a motion, once), and the action that led to it.
struct Seen {
    rgb: Vec<u8>,
    size: (usize, usize),
    feature: Option<Vec<f32>>,
    prev: i64,
}

/// The Goal Transformer as JARVIS's explorer.
pub struct GoalTransformer {
    model: Arc<GoalModel>,
    frames: VecDeque<Seen>,
    /// Calls that failed (exploration then goes on to JARVIS's container search).
    pub errors: u32,
}

impl GoalTransformer {
    /// An explorer with no frames seen yet.
    pub fn new(model: Arc<GoalModel>) -> GoalTransformer {
        GoalTransformer {
            model,
            frames: VecDeque::new(),
            errors: 0,
        }
    }

    fn choose(&mut self, upcoming: &[Subgoal]) -> Result<ActionKind, String> {
        for s in self.frames.iter_mut() {
            if s.feature.is_none() {
                let small = shrink_rgb(&s.rgb, s.size.0, s.size.1, self.model.manifest.size);
                s.feature = Some(self.model.encode(&small)?);
                s.rgb = Vec::new();
            }
        }
        let history: Vec<(Vec<f32>, i64)> = self
            .frames
            .iter()
            .map(|s| (s.feature.clone().unwrap_or_default(), s.prev))
            .collect();
        let tokens = subgoal_tokens(upcoming, self.model.manifest.subgoals);
        let logits = self.model.scores(&history, &tokens)?;
        let best = logits
            .iter()
            .take(MOTIONS.len())
            .enumerate()
            .max_by(|a, b| a.1.total_cmp(b.1))
            .map_or(0, |(i, _)| i);
        Ok(MOTIONS[best])
    }
}

impl Explorer for GoalTransformer {
    fn goals(&mut self, _map: &SemanticMap, _pose: &Pose) -> Vec<usize> {
        // It names motions, not goal cells.
        Vec::new()
    }

    fn observe(&mut self, rgb: &[u8], w: usize, h: usize, prev: Option<ActionKind>) {
        if rgb.len() != w * h * 3 {
            return;
        }
        self.frames.push_back(Seen {
            rgb: rgb.to_vec(),
            size: (w, h),
            feature: None,
            prev: prev.map_or(NO_ACTION, |k| k.id() as i64),
        });
        while self.frames.len() > self.model.manifest.history {
            self.frames.pop_front();
        }
    }

    fn next_motion(&mut self, upcoming: &[Subgoal]) -> Option<ActionKind> {
        if self.frames.is_empty() {
            return None;
        }
        match self.choose(upcoming) {
            Ok(k) => Some(k),
            Err(_) => {
                self.errors += 1;
                None
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn subgoal_tokens_skip_navigation_and_pad() {
        let g = |verb, class| Subgoal { verb, class };
        let up = [
            g(Verb::Navigate, ObjectType::Mug),
            g(Verb::Pickup, ObjectType::Mug),
            g(Verb::Navigate, ObjectType::Sink),
            g(Verb::Place, ObjectType::Sink),
        ];
        let t = subgoal_tokens(&up, 3);
        assert_eq!(
            t,
            vec![
                [1, ObjectType::Mug.id() as i64],
                [2, ObjectType::Sink.id() as i64],
                [PAD_VERB, PAD_CLASS]
            ]
        );
        assert_eq!(MOTIONS.len(), 6);
        assert_eq!(NO_ACTION, 18);
    }

    #[test]
    fn a_missing_model_directory_is_a_clear_error() {
        let e = GoalModel::load(Path::new("/nonexistent/gt"), None).unwrap_err();
        assert!(e.contains("no Goal Transformer manifest"), "{e}");
    }
}
