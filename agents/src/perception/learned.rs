//! Learned perception: one network that reads the RGB frame and predicts, per
//! pixel, the semantic class (every catalog type + background) and the depth as
//! one of [`DEPTH_BINS`] bins over 0-[`MAX_DEPTH`] m. It is trained by
//! `python -m hearth.train.perception` on frames of train-split floorplans and
//! run here through ONNX Runtime.
//!
//! **Input.** The frame shrunk to `size` x `size` by area averaging
//! ([`shrink_rgb`]; training shrinks its frames with the same function), as
//! floats in 0-1, channels first: `rgb` [1, 3, S, S].
//!
//! **Output.** `seg_logits` [1, C, S, S] (classes `ObjectType::id() + 1`, 0
//! background) and `depth_logits` [1, 50, S, S], decoded here: the arg-max class
//! ([`argmax_channels`]) and the expected depth over the bin centres
//! ([`expected_depth`]), both brought back to the frame's size by
//! nearest-neighbour sampling ([`upsample_nearest`]).
//!
//! **Instances.** A network gives classes, not objects: each 4-connected region
//! of one class ([`components`]) is one object in its frame, and the agent keeps
//! their ids steady from frame to frame by where they are in the room (see
//! [`super::track`]).
//!
//! **Files.** A perception model is a directory: `manifest.json` (`kind`
//! "perception", `size`, `classes`, `depth_bins`, `max_depth`, `dataset_sha256`,
//! and the training record) and `model.onnx`.

use super::{Percept, Perception};
use crate::onnx::{read_manifest, session, tensor_f32};
use crate::Observation;
use serde::Deserialize;
use std::borrow::Cow;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

/// Depth bins of the depth head.
pub const DEPTH_BINS: usize = 50;
/// Depth covered by the bins (metres); farther reads as the last bin.
pub const MAX_DEPTH: f32 = 5.0;

/// The bin of a depth (metres): `floor(d / 0.1)`, the last bin for anything at or
/// beyond [`MAX_DEPTH`] (or no hit at all).
pub fn depth_bin(d: f32) -> u8 {
    let w = MAX_DEPTH / DEPTH_BINS as f32;
    if !d.is_finite() || d >= MAX_DEPTH {
        (DEPTH_BINS - 1) as u8
    } else {
        ((d.max(0.0) / w) as usize).min(DEPTH_BINS - 1) as u8
    }
}

/// Source spans of `n` output cells over `m` input cells: per output cell the
/// input cells it covers with their weights (summing to 1).
fn spans(m: usize, n: usize) -> Vec<Vec<(usize, f32)>> {
    let scale = m as f64 / n as f64;
    (0..n)
        .map(|o| {
            let (a, b) = (o as f64 * scale, (o + 1) as f64 * scale);
            let mut out = Vec::new();
            let mut i = a.floor() as usize;
            while (i as f64) < b && i < m {
                let lo = a.max(i as f64);
                let hi = b.min(i as f64 + 1.0);
                if hi > lo {
                    out.push((i, ((hi - lo) / scale) as f32));
                }
                i += 1;
            }
            out
        })
        .collect()
}

/// An RGB image (`w` x `h`, 3 bytes per pixel) shrunk to `s` x `s` by area
/// averaging (each output pixel is the mean of the input area it covers), rounded.
///
/// # Panics
/// If `rgb` is not `w * h * 3` bytes.
pub fn shrink_rgb(rgb: &[u8], w: usize, h: usize, s: usize) -> Vec<u8> {
    assert_eq!(
        rgb.len(),
        w * h * 3,
        "rgb is {} bytes, not {w}x{h}x3",
        rgb.len()
    );
    let (cols, rows) = (spans(w, s), spans(h, s));
    // Columns first: h rows of s pixels.
    let mut tmp = vec![0f32; h * s * 3];
    for (src, dst) in rgb.chunks_exact(w * 3).zip(tmp.chunks_exact_mut(s * 3)) {
        for (span, out) in cols.iter().zip(dst.chunks_exact_mut(3)) {
            let mut acc = [0f32; 3];
            for &(i, wt) in span {
                let px = &src[i * 3..i * 3 + 3];
                acc[0] += px[0] as f32 * wt;
                acc[1] += px[1] as f32 * wt;
                acc[2] += px[2] as f32 * wt;
            }
            out.copy_from_slice(&acc);
        }
    }
    let mut out = vec![0u8; s * s * 3];
    let mut acc = vec![0f32; s * 3];
    for (span, dst) in rows.iter().zip(out.chunks_exact_mut(s * 3)) {
        acc.iter_mut().for_each(|a| *a = 0.0);
        for &(j, wt) in span {
            for (a, &v) in acc.iter_mut().zip(&tmp[j * s * 3..(j + 1) * s * 3]) {
                *a += v * wt;
            }
        }
        for (d, &a) in dst.iter_mut().zip(&acc) {
            *d = a.round().clamp(0.0, 255.0) as u8;
        }
    }
    out
}

/// The pixel of a `w` x `h` image under the centre of each cell of an `s` x `t`
/// grid (nearest-neighbour resampling, either way).
pub fn resample_nearest<T: Copy>(img: &[T], w: usize, h: usize, s: usize, t: usize) -> Vec<T> {
    assert_eq!(
        img.len(),
        w * h,
        "image is {} pixels, not {w}x{h}",
        img.len()
    );
    let xs: Vec<usize> = (0..s).map(|x| ((2 * x + 1) * w) / (2 * s)).collect();
    let mut out = Vec::with_capacity(s * t);
    for y in 0..t {
        let row = ((2 * y + 1) * h) / (2 * t) * w;
        out.extend(xs.iter().map(|&x| img[row + x]));
    }
    out
}

/// A square `s` x `s` prediction brought to `w` x `h`.
pub fn upsample_nearest<T: Copy>(img: &[T], s: usize, w: usize, h: usize) -> Vec<T> {
    resample_nearest(img, s, s, w, h)
}

/// 4-connected regions of equal nonzero class: an id per pixel (1, 2, ... in scan
/// order), 0 where the class is 0.
pub fn components(classes: &[u16], w: usize, h: usize) -> Vec<u32> {
    assert_eq!(classes.len(), w * h);
    let mut ids = vec![0u32; w * h];
    let mut next = 0u32;
    let mut stack = Vec::new();
    for start in 0..w * h {
        if classes[start] == 0 || ids[start] != 0 {
            continue;
        }
        next += 1;
        let c = classes[start];
        ids[start] = next;
        stack.push(start);
        while let Some(i) = stack.pop() {
            let (x, y) = (i % w, i / w);
            let mut visit = |j: usize| {
                if ids[j] == 0 && classes[j] == c {
                    ids[j] = next;
                    stack.push(j);
                }
            };
            if x > 0 {
                visit(i - 1);
            }
            if x + 1 < w {
                visit(i + 1);
            }
            if y > 0 {
                visit(i - w);
            }
            if y + 1 < h {
                visit(i + w);
            }
        }
    }
    ids
}

/// The arg-max channel of each of `n` pixels of channels-first logits [C, n].
pub fn argmax_channels(logits: &[f32], n: usize) -> Vec<u16> {
    let mut best = logits[..n].to_vec();
    let mut arg = vec![0u16; n];
    for (c, plane) in logits.chunks_exact(n).enumerate().skip(1) {
        for ((b, a), &v) in best.iter_mut().zip(arg.iter_mut()).zip(plane) {
            if v > *b {
                *b = v;
                *a = c as u16;
            }
        }
    }
    arg
}

/// The expected depth (metres) of each of `n` pixels under the softmax of its
/// channels-first bin logits [B, n], over the bin centres.
pub fn expected_depth(logits: &[f32], n: usize) -> Vec<f32> {
    let w = MAX_DEPTH / DEPTH_BINS as f32;
    let mut max = logits[..n].to_vec();
    for plane in logits.chunks_exact(n).skip(1) {
        for (m, &v) in max.iter_mut().zip(plane) {
            *m = m.max(v);
        }
    }
    let (mut z, mut e) = (vec![0f32; n], vec![0f32; n]);
    for (b, plane) in logits.chunks_exact(n).enumerate() {
        let centre = (b as f32 + 0.5) * w;
        for (((z, e), &v), &m) in z.iter_mut().zip(e.iter_mut()).zip(plane).zip(&max) {
            // Bins this far below the best weigh under 1e-8 of it: left out.
            let d = v - m;
            if d > -18.0 {
                let p = d.exp();
                *z += p;
                *e += p * centre;
            }
        }
    }
    e.iter().zip(&z).map(|(e, z)| e / z).collect()
}

/// What `manifest.json` says (other fields are kept by the Python side).
#[derive(Clone, Debug, Deserialize)]
pub struct Manifest {
    /// "perception".
    pub kind: String,
    /// Input side in pixels.
    pub size: usize,
    /// Classes predicted (catalog types + background).
    pub classes: usize,
    /// Depth bins.
    pub depth_bins: usize,
    /// Depth range of the bins (metres).
    pub max_depth: f32,
    /// The dataset it was trained on.
    pub dataset_sha256: String,
}

/// A trained perception network: its manifest and a pool of sessions (one per
/// worker thread that uses it at once).
pub struct PerceptionModel {
    /// Where it was loaded from.
    pub dir: PathBuf,
    /// Its manifest.
    pub manifest: Manifest,
    pool: Mutex<Vec<ort::session::Session>>,
}

impl std::fmt::Debug for PerceptionModel {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "PerceptionModel({})", self.dir.display())
    }
}

/// One frame's prediction at the model's size.
#[derive(Clone, Debug, PartialEq)]
pub struct Prediction {
    /// Side in pixels.
    pub size: usize,
    /// Class per pixel (`ObjectType::id() + 1`, 0 background).
    pub classes: Vec<u16>,
    /// Depth per pixel (metres).
    pub depth: Vec<f32>,
}

impl PerceptionModel {
    /// Loads a perception directory; with `dataset_sha256`, refuses a model
    /// trained on another dataset.
    pub fn load(dir: &Path, dataset_sha256: Option<&str>) -> Result<Arc<PerceptionModel>, String> {
        let manifest: Manifest = read_manifest(dir, "perception", "perception", dataset_sha256)?;
        let want_classes = hearth_env::catalog::ObjectType::ALL.len() + 1;
        if manifest.classes != want_classes
            || manifest.depth_bins != DEPTH_BINS
            || manifest.max_depth != MAX_DEPTH
            || manifest.size == 0
        {
            return Err(format!(
                "{}: a perception model predicts {want_classes} classes and {DEPTH_BINS} depth \
                 bins over {MAX_DEPTH} m, this one {} classes and {} bins over {} m at {} px",
                dir.display(),
                manifest.classes,
                manifest.depth_bins,
                manifest.max_depth,
                manifest.size
            ));
        }
        let first = session(&dir.join("model.onnx"))?;
        Ok(Arc::new(PerceptionModel {
            dir: dir.to_path_buf(),
            manifest,
            pool: Mutex::new(vec![first]),
        }))
    }

    /// The network's prediction on an RGB frame of any size.
    pub fn predict(&self, rgb: &[u8], w: usize, h: usize) -> Result<Prediction, String> {
        if rgb.len() != w * h * 3 {
            return Err(format!("rgb is {} bytes, not {w}x{h}x3", rgb.len()));
        }
        let s = self.manifest.size;
        let small = shrink_rgb(rgb, w, h, s);
        let mut x = vec![0f32; 3 * s * s];
        for (i, px) in small.chunks_exact(3).enumerate() {
            for c in 0..3 {
                x[c * s * s + i] = px[c] as f32 / 255.0;
            }
        }
        let taken = self.pool.lock().unwrap_or_else(|e| e.into_inner()).pop();
        let mut sess = match taken {
            Some(sess) => sess,
            None => session(&self.dir.join("model.onnx"))?,
        };
        let result = (|| {
            let out = sess
                .run(ort::inputs!["rgb" => tensor_f32(vec![1, 3, s, s], x)?])
                .map_err(|e| format!("perception: {e}"))?;
            let slice = |name: &str| -> Result<&[f32], String> {
                out.get(name)
                    .ok_or_else(|| format!("the model has no output {name:?}"))?
                    .try_extract_tensor::<f32>()
                    .map(|(_, d)| d)
                    .map_err(|e| format!("output {name:?}: {e}"))
            };
            let (seg, dep) = (slice("seg_logits")?, slice("depth_logits")?);
            let n = s * s;
            if seg.len() != self.manifest.classes * n || dep.len() != DEPTH_BINS * n {
                return Err(format!(
                    "perception outputs are not [1, {}, {s}, {s}] and [1, {DEPTH_BINS}, {s}, {s}]",
                    self.manifest.classes
                ));
            }
            Ok(Prediction {
                size: s,
                classes: argmax_channels(seg, n),
                depth: expected_depth(dep, n),
            })
        })();
        self.pool
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .push(sess);
        result
    }
}

/// Which parts of the percept the network gives (the rest is ground truth): the
/// rows of the paper's perception table.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Learn {
    /// Learned segmentation and learned depth.
    Both,
    /// Learned segmentation, ground-truth depth.
    Segmentation,
    /// Ground-truth segmentation (and instances), learned depth.
    Depth,
}

/// Perception from a trained network.
#[derive(Clone, Debug)]
pub struct Learned {
    model: Arc<PerceptionModel>,
    learn: Learn,
}

impl Learned {
    /// A percept maker from `model`, learning what `learn` says.
    pub fn new(model: Arc<PerceptionModel>, learn: Learn) -> Learned {
        Learned { model, learn }
    }
}

impl Perception for Learned {
    fn perceive<'a>(&mut self, obs: &Observation<'a>) -> Percept<'a> {
        let (w, h) = (obs.width, obs.height);
        let n = w * h;
        let gt = super::Oracle.perceive(obs);
        let Ok(pred) = self.model.predict(obs.rgb, w, h) else {
            // A frame the model cannot read (no RGB) sees nothing.
            return Percept {
                depth: Cow::Owned(vec![f32::INFINITY; n]),
                semantic: Cow::Owned(vec![0; n]),
                instance: Cow::Owned(vec![0; n]),
            };
        };
        let s = pred.size;
        let depth = match self.learn {
            Learn::Segmentation => gt.depth,
            _ => Cow::Owned(upsample_nearest(&pred.depth, s, w, h)),
        };
        match self.learn {
            Learn::Depth => Percept {
                depth,
                semantic: gt.semantic,
                instance: gt.instance,
            },
            _ => {
                // Regions at the network's size: nearest-neighbour upsampling keeps
                // them (each cell becomes a block), at a fraction of the work.
                let semantic = upsample_nearest(&pred.classes, s, w, h);
                let instance = upsample_nearest(&components(&pred.classes, s, s), s, w, h);
                Percept {
                    depth,
                    semantic: Cow::Owned(semantic),
                    instance: Cow::Owned(instance),
                }
            }
        }
    }

    fn instances_persist(&self) -> bool {
        self.learn == Learn::Depth
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shrinking_averages_areas_and_keeps_flat_images_flat() {
        let rgb: Vec<u8> = (0..4 * 4)
            .flat_map(|i| [(i % 4 * 60) as u8, 7, 200])
            .collect();
        let s = shrink_rgb(&rgb, 4, 4, 2);
        // Columns 0,1 average to 30, columns 2,3 to 150.
        assert_eq!(s, vec![30, 7, 200, 150, 7, 200, 30, 7, 200, 150, 7, 200]);
        let flat = vec![9u8; 300 * 300 * 3];
        assert!(shrink_rgb(&flat, 300, 300, 96).iter().all(|&v| v == 9));
        // A fractional ratio weights the partly covered pixels.
        let row = [0u8, 0, 0, 90, 90, 90, 180, 180, 180];
        assert_eq!(shrink_rgb(&row, 3, 1, 2)[0], 30);
    }

    #[test]
    fn nearest_resampling_takes_cell_centres() {
        let img: Vec<u16> = (0..16).collect();
        assert_eq!(resample_nearest(&img, 4, 4, 2, 2), vec![5, 7, 13, 15]);
        let up = upsample_nearest(&[1u16, 2, 3, 4], 2, 4, 4);
        assert_eq!(up, vec![1, 1, 2, 2, 1, 1, 2, 2, 3, 3, 4, 4, 3, 3, 4, 4]);
    }

    #[test]
    fn regions_survive_upsampling() {
        let c: Vec<u16> = (0..64)
            .map(|i| [0u16, 3, 3, 5][(i * 7 + i / 8) % 4])
            .collect();
        let up = upsample_nearest(&c, 8, 30, 30);
        let a = upsample_nearest(&components(&c, 8, 8), 8, 30, 30);
        let b = components(&up, 30, 30);
        // The same partition (ids may differ by order): pixels share an id in one iff in the other.
        let mut map = std::collections::BTreeMap::new();
        for (x, y) in a.iter().zip(&b) {
            assert_eq!(*map.entry(*x).or_insert(*y), *y);
        }
        assert_eq!(
            map.len(),
            b.iter().collect::<std::collections::BTreeSet<_>>().len()
        );
    }

    #[test]
    fn components_split_regions_of_one_class() {
        #[rustfmt::skip]
        let c = [
            1, 1, 0, 1,
            0, 1, 0, 1,
            2, 0, 0, 1,
        ];
        let ids = components(&c, 4, 3);
        assert_eq!(ids, vec![1, 1, 0, 2, 0, 1, 0, 2, 3, 0, 0, 2]);
    }

    #[test]
    fn decoding_takes_the_best_class_and_the_expected_depth() {
        // Two pixels, three channels.
        let logits = [0.0, 5.0, 3.0, 1.0, 1.0, 9.0];
        assert_eq!(argmax_channels(&logits, 2), vec![1, 2]);
        let mut bins = vec![-50.0f32; DEPTH_BINS * 2];
        bins[3 * 2] = 10.0; // pixel 0 sure of bin 3
        bins[10 * 2 + 1] = 10.0; // pixel 1 split between bins 10 and 12
        bins[12 * 2 + 1] = 10.0;
        let d = expected_depth(&bins, 2);
        assert!(
            (d[0] - 0.35).abs() < 1e-4 && (d[1] - 1.15).abs() < 1e-4,
            "{d:?}"
        );
    }

    #[test]
    fn bins_cover_zero_to_five_metres() {
        assert_eq!(depth_bin(0.0), 0);
        assert_eq!(depth_bin(0.15), 1);
        assert_eq!(depth_bin(4.99), 49);
        assert_eq!(depth_bin(7.0), 49);
        assert_eq!(depth_bin(f32::INFINITY), 49);
    }

    #[test]
    fn a_missing_model_directory_is_a_clear_error() {
        let e = PerceptionModel::load(Path::new("/nonexistent/perception"), None).unwrap_err();
        assert!(e.contains("no perception manifest"), "{e}");
    }
}
