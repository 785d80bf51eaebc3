//! The learned language planner: a sequence-to-sequence network trained on the
//! train split (`python -m hearth.train.planner`), run here through ONNX Runtime.
//!
//! **Input.** The dialog as words with a speaker token before each utterance
//! (`<c>` commander, `<f>` follower), then, for EDH, `<h>` and the interaction
//! subgoals of the history (Navigate left out), each one token (`Pickup:Mug`).
//! Words are lower-case runs of letters or digits, or single other characters.
//! A planner trained with `canonical_objects` reads each object mention (the
//! lexicon's names and synonyms, typos and plurals tolerated) as its type, one
//! token (`#Mug` for "coffee cup"), so that the names people use and the
//! generator's meet in one token.
//! A word outside the vocabulary is read as the nearest vocabulary word by edit
//! distance (at most 1 for 4-5 letters, 2 from 6, ties to the more frequent
//! word), so that misspellings still carry their meaning; shorter unknown words
//! become `<unk>`. Sources longer than the model's limit keep their first
//! quarter and their end (the task is said first, the latest step last).
//!
//! **Output.** Future subgoals, one token each (`Navigate:Mug`), decoded by beam
//! search with GNMT's length penalty until `<eos>` or the output limit. Or, for
//! a planner whose manifest says `"output": "task"`, the TEACh task itself
//! (`F:Coffee`, `F:N Slices Of X In Y P:2 P:Tomato P:on P:Plate`): a learned
//! parser of the dialog whose task the lexicon planner's recipes then expand, so
//! counts and orders come out exact.
//!
//! **Files.** A planner is a directory: `manifest.json` (vocabularies, limits,
//! beam, dataset digest, training record), `encoder.onnx` (source ids [1, S] ->
//! memory [1, S, D], hidden [1, H]) and `decoder.onnx` (previous token [B],
//! hidden [B, H], memory [B, S, D] -> log-probabilities [B, V], hidden [B, H]).
//! The tokenisation here is the one training uses (through `hearth._core`), so
//! the two cannot drift apart.
//!
//! **Runtime.** ONNX Runtime is loaded at run time from its shared library
//! (see [`crate::onnx`]).

use super::lexicon::edit_distance;
use super::Planner;
use hearth_env::catalog::ObjectType as T;
use hearth_env::dialog::{Speaker, Utterance};
use hearth_env::subgoal::{Subgoal, Verb};
use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex, OnceLock};

pub use crate::onnx::set_runtime_library;
use crate::onnx::{output, read_manifest, session, tensor_f32, tensor_i64};

/// Source specials, the first ids of every source vocabulary, in this order.
pub const SOURCE_SPECIALS: [&str; 5] = ["<pad>", "<unk>", "<c>", "<f>", "<h>"];
/// Target specials, the first ids of every target vocabulary, in this order.
pub const TARGET_SPECIALS: [&str; 3] = ["<pad>", "<bos>", "<eos>"];
const UNK: i64 = 1;
const BOS: i64 = 1;
const EOS: i64 = 2;

/// The words of a text: lower-case runs of letters, runs of digits, and single
/// other non-space characters.
pub fn words(text: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut cur = String::new();
    let mut cur_alpha = false;
    for c in text.chars().flat_map(char::to_lowercase) {
        let alpha = c.is_ascii_lowercase();
        let digit = c.is_ascii_digit();
        if (alpha || digit) && (cur.is_empty() || cur_alpha == alpha) {
            cur.push(c);
            cur_alpha = alpha;
            continue;
        }
        if !cur.is_empty() {
            out.push(std::mem::take(&mut cur));
        }
        if alpha || digit {
            cur.push(c);
            cur_alpha = alpha;
        } else if !c.is_whitespace() {
            out.push(c.to_string());
        }
    }
    if !cur.is_empty() {
        out.push(cur);
    }
    out
}

/// A subgoal as one token, `Verb:Class` in TEACh's spellings.
pub fn subgoal_token(g: &Subgoal) -> String {
    let verb = serde_json::to_value(g.verb).unwrap_or_default();
    format!("{}:{}", verb.as_str().unwrap_or("?"), g.class.name())
}

/// The subgoal of a `Verb:Class` token, if it is one.
pub fn parse_subgoal_token(s: &str) -> Option<Subgoal> {
    let (v, c) = s.split_once(':')?;
    let verb: Verb = serde_json::from_value(serde_json::Value::String(v.to_string())).ok()?;
    let class = hearth_env::catalog::ObjectType::from_name(c)?;
    Some(Subgoal { verb, class })
}

/// Names people use beyond the lexicon's, read as object mentions by planners
/// that canonicalise objects.
const EXTRA_NAMES: &[(&str, T)] = &[
    ("coffee cup", T::Mug),
    ("coffee mug", T::Mug),
    ("cutting knife", T::Knife),
    ("kitchen knife", T::Knife),
    ("bread knife", T::Knife),
    ("spud", T::Potato),
    ("skillet", T::Pan),
    ("frying pan", T::Pan),
    ("frypan", T::Pan),
    ("saucepan", T::Pot),
    ("microwave oven", T::Microwave),
    ("worktop", T::CounterTop),
    ("hob", T::StoveBurner),
    ("flower", T::HousePlant),
    ("clicker", T::RemoteControl),
    ("greens", T::Lettuce),
];

/// Object phrases for canonicalisation: the lexicon's original ones (the
/// planners were trained on them, see `lexicon::trained_phrases`) and [`EXTRA_NAMES`],
/// longest first.
fn object_phrases() -> &'static [(Vec<String>, T)] {
    static PHRASES: OnceLock<Vec<(Vec<String>, T)>> = OnceLock::new();
    PHRASES.get_or_init(|| {
        let mut out: Vec<(Vec<String>, T)> = super::lexicon::trained_phrases().to_vec();
        out.extend(EXTRA_NAMES.iter().map(|(p, t)| (words(p), *t)));
        out.sort_by_key(|(w, _)| std::cmp::Reverse(w.len()));
        out
    })
}

/// Replaces each object mention (a lexicon phrase, typos and plurals tolerated,
/// longest first) by its type as one token, `#Mug`.
pub fn canonical_objects(ws: Vec<String>) -> Vec<String> {
    let mut out = Vec::with_capacity(ws.len());
    let mut i = 0;
    while i < ws.len() {
        match super::lexicon::phrase_at(&ws, i, object_phrases()) {
            Some((n, t)) => {
                out.push(format!("#{}", t.name()));
                i += n;
            }
            None => {
                out.push(ws[i].clone());
                i += 1;
            }
        }
    }
    out
}

/// The source tokens of a dialog and a history (see the module docs); with
/// `canonical`, object mentions become type tokens ([`canonical_objects`]).
pub fn source_tokens(dialog: &[Utterance], history: &[Subgoal], canonical: bool) -> Vec<String> {
    let mut out = Vec::new();
    for u in dialog {
        out.push(
            match u.speaker {
                Speaker::Commander => SOURCE_SPECIALS[2],
                Speaker::Follower => SOURCE_SPECIALS[3],
            }
            .to_string(),
        );
        let ws = words(&u.text);
        if canonical {
            out.extend(canonical_objects(ws));
        } else {
            out.extend(ws);
        }
    }
    let done: Vec<&Subgoal> = history
        .iter()
        .filter(|g| g.verb != Verb::Navigate)
        .collect();
    if !done.is_empty() {
        out.push(SOURCE_SPECIALS[4].to_string());
        out.extend(done.into_iter().map(subgoal_token));
    }
    out
}

/// A source vocabulary: the specials, then words by falling frequency.
#[derive(Clone, Debug)]
pub struct Vocab {
    words: Vec<String>,
    index: BTreeMap<String, i64>,
}

impl Vocab {
    /// A vocabulary of these words (they must start with [`SOURCE_SPECIALS`] and
    /// hold no duplicates).
    pub fn new(words: Vec<String>) -> Result<Vocab, String> {
        if words.len() < SOURCE_SPECIALS.len()
            || words.iter().zip(SOURCE_SPECIALS).any(|(w, s)| w != s)
        {
            return Err(format!(
                "a source vocabulary starts with {SOURCE_SPECIALS:?}"
            ));
        }
        let mut index = BTreeMap::new();
        for (k, w) in words.iter().enumerate() {
            if index.insert(w.clone(), k as i64).is_some() {
                return Err(format!("the source vocabulary holds {w:?} twice"));
            }
        }
        Ok(Vocab { words, index })
    }

    /// Its size.
    pub fn len(&self) -> usize {
        self.words.len()
    }

    /// Whether it has only the specials.
    pub fn is_empty(&self) -> bool {
        self.words.len() <= SOURCE_SPECIALS.len()
    }

    /// The id of a token: its own, else the nearest alphabetic word's (see the
    /// module docs), else `<unk>`.
    pub fn id(&self, token: &str) -> i64 {
        if let Some(&k) = self.index.get(token) {
            return k;
        }
        let n = token.chars().count();
        if n < 4 || !token.chars().all(|c| c.is_ascii_lowercase()) {
            return UNK;
        }
        let limit = if n <= 5 { 1 } else { 2 };
        let mut best: Option<(usize, i64)> = None;
        for (k, w) in self.words.iter().enumerate().skip(SOURCE_SPECIALS.len()) {
            let m = w.len();
            if m.abs_diff(n) > limit || m < 3 || !w.bytes().all(|b| b.is_ascii_lowercase()) {
                continue;
            }
            let d = edit_distance(token, w);
            if d <= limit && best.is_none_or(|(bd, _)| d < bd) {
                best = Some((d, k as i64));
                if d == 1 && limit == 1 {
                    break;
                }
            }
        }
        best.map_or(UNK, |(_, k)| k)
    }

    /// The source ids of a dialog and history, at most `max_len` of them.
    pub fn source_ids(
        &self,
        dialog: &[Utterance],
        history: &[Subgoal],
        max_len: usize,
        canonical: bool,
    ) -> Vec<i64> {
        let ids: Vec<i64> = source_tokens(dialog, history, canonical)
            .iter()
            .map(|t| self.id(t))
            .collect();
        truncate(ids, max_len)
    }
}

/// Keeps the first quarter and the end of a sequence longer than `max_len`.
pub fn truncate(ids: Vec<i64>, max_len: usize) -> Vec<i64> {
    if ids.len() <= max_len {
        return ids;
    }
    let head = max_len / 4;
    let tail = max_len - head;
    let mut out = ids[..head].to_vec();
    out.extend_from_slice(&ids[ids.len() - tail..]);
    out
}

/// An encoder-decoder that beam search can drive.
pub trait StepModel {
    /// Encodes source ids: (memory [S * D] with its S and D, initial hidden [H]).
    fn encode(&mut self, src: &[i64]) -> Result<(Memory, Vec<f32>), String>;
    /// One decoder step for B hypotheses: previous tokens [B] and hidden states
    /// [B * H] -> log-probabilities [B * V] and new hidden states [B * H].
    fn step(
        &mut self,
        memory: &Memory,
        prev: &[i64],
        hidden: &[f32],
    ) -> Result<(Vec<f32>, Vec<f32>), String>;
}

/// Encoder memory of one source.
#[derive(Clone, Debug)]
pub struct Memory {
    /// [S * D], row-major.
    pub data: Vec<f32>,
    /// Source length.
    pub len: usize,
    /// Width.
    pub dim: usize,
}

/// GNMT's length penalty, ((5 + n) / 6)^0.6.
fn length_penalty(n: usize) -> f64 {
    ((5.0 + n as f64) / 6.0).powf(0.6)
}

/// Beam search: the best finished output (without `<bos>`/`<eos>`) by length-
/// penalised log-probability, or the best unfinished one at `max_len` tokens.
/// Each step keeps the `beam` best continuations; an end-of-output among the
/// `beam` best candidates finishes its hypothesis; search stops when no live
/// hypothesis can still beat the best finished one.
/// Ties go to the earlier hypothesis and the lower token id, so the result is
/// deterministic.
pub fn beam_search(
    model: &mut impl StepModel,
    src: &[i64],
    beam: usize,
    max_len: usize,
) -> Result<Vec<i64>, String> {
    let beam = beam.max(1);
    let (memory, h0) = model.encode(src)?;
    let hdim = h0.len();
    struct Hyp {
        tokens: Vec<i64>,
        logp: f64,
        hidden: Vec<f32>,
    }
    let mut live = vec![Hyp {
        tokens: vec![],
        logp: 0.0,
        hidden: h0,
    }];
    let mut finished: Vec<(f64, Vec<i64>)> = Vec::new();
    for _ in 0..max_len {
        let prev: Vec<i64> = live
            .iter()
            .map(|h| h.tokens.last().copied().unwrap_or(BOS))
            .collect();
        let hidden: Vec<f32> = live.iter().flat_map(|h| h.hidden.iter().copied()).collect();
        let (logp, next) = model.step(&memory, &prev, &hidden)?;
        let v = logp.len() / live.len();
        let mut cands: Vec<(f64, usize, usize)> = Vec::with_capacity(live.len() * v);
        for (b, h) in live.iter().enumerate() {
            for t in (EOS as usize)..v {
                cands.push((h.logp + logp[b * v + t] as f64, b, t));
            }
        }
        cands.sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)).then(a.2.cmp(&b.2)));
        let mut grown = Vec::with_capacity(beam);
        for (rank, &(score, b, t)) in cands.iter().take(2 * beam).enumerate() {
            let mut tokens = live[b].tokens.clone();
            if t as i64 == EOS {
                // Only an end among the `beam` best candidates finishes a hypothesis
                // (as fairseq does): unlikely ends must not fill the finished list.
                if rank < beam {
                    finished.push((score / length_penalty(tokens.len() + 1), tokens));
                }
                continue;
            }
            tokens.push(t as i64);
            grown.push(Hyp {
                tokens,
                logp: score,
                hidden: next[b * hdim..(b + 1) * hdim].to_vec(),
            });
            if grown.len() == beam {
                break;
            }
        }
        live = grown;
        // A live hypothesis only loses log-probability as it grows, so at best it
        // ends with its log-probability over the largest penalty: stop when no live
        // hypothesis can beat the best finished one.
        let best_live = live
            .iter()
            .map(|h| h.logp)
            .fold(f64::NEG_INFINITY, f64::max);
        let best_done = finished
            .iter()
            .map(|f| f.0)
            .fold(f64::NEG_INFINITY, f64::max);
        if live.is_empty() || best_done >= best_live / length_penalty(max_len) {
            break;
        }
    }
    let best_finished = finished
        .into_iter()
        .fold(None::<(f64, Vec<i64>)>, |best, f| match best {
            Some(b) if b.0 >= f.0 => Some(b),
            _ => Some(f),
        });
    Ok(match best_finished {
        Some((_, t)) => t,
        None => live
            .into_iter()
            .next()
            .map(|h| h.tokens)
            .unwrap_or_default(),
    })
}

/// The encoder and decoder sessions of a planner.
pub struct OnnxSeq2Seq {
    encoder: ort::session::Session,
    decoder: ort::session::Session,
}

impl OnnxSeq2Seq {
    /// Loads `encoder.onnx` and `decoder.onnx` from a directory.
    pub fn load(dir: &Path) -> Result<OnnxSeq2Seq, String> {
        Ok(OnnxSeq2Seq {
            encoder: session(&dir.join("encoder.onnx"))?,
            decoder: session(&dir.join("decoder.onnx"))?,
        })
    }
}

impl StepModel for OnnxSeq2Seq {
    fn encode(&mut self, src: &[i64]) -> Result<(Memory, Vec<f32>), String> {
        let src = if src.is_empty() {
            vec![UNK]
        } else {
            src.to_vec()
        };
        let s = src.len();
        let x = tensor_i64(vec![1, s], src)?;
        let out = self
            .encoder
            .run(ort::inputs!["src" => x])
            .map_err(|e| format!("encoder: {e}"))?;
        let (shape, memory) = output(&out, "memory")?;
        let (_, hidden) = output(&out, "hidden")?;
        let dim = *shape.last().unwrap_or(&0);
        Ok((
            Memory {
                data: memory,
                len: s,
                dim,
            },
            hidden,
        ))
    }

    fn step(
        &mut self,
        memory: &Memory,
        prev: &[i64],
        hidden: &[f32],
    ) -> Result<(Vec<f32>, Vec<f32>), String> {
        let b = prev.len();
        let h = hidden.len() / b.max(1);
        let mem: Vec<f32> = (0..b).flat_map(|_| memory.data.iter().copied()).collect();
        let out = self
            .decoder
            .run(ort::inputs![
                "prev" => tensor_i64(vec![b], prev.to_vec())?,
                "hidden" => tensor_f32(vec![b, h], hidden.to_vec())?,
                "memory" => tensor_f32(vec![b, memory.len, memory.dim], mem)?,
            ])
            .map_err(|e| format!("decoder: {e}"))?;
        let (_, logp) = output(&out, "logp")?;
        let (_, next) = output(&out, "hidden_out")?;
        Ok((logp, next))
    }
}

/// What `manifest.json` says (other fields are kept by the Python side).
#[derive(Clone, Debug, Deserialize)]
pub struct Manifest {
    /// Always "planner".
    pub kind: String,
    /// The benchmark it was trained for ("edh" or "tfd").
    pub benchmark: String,
    /// Source vocabulary.
    pub source_vocab: Vec<String>,
    /// Target vocabulary.
    pub target_vocab: Vec<String>,
    /// Source length limit.
    pub max_source: usize,
    /// Output length limit (subgoals).
    pub max_output: usize,
    /// Beam width.
    pub beam: usize,
    /// The sha256 of the dataset manifest it was trained on.
    pub dataset_sha256: String,
    /// Whether object mentions are read as type tokens ([`canonical_objects`]).
    #[serde(default)]
    pub canonical_objects: bool,
    /// What the network emits: "subgoals" (one token per subgoal) or "task" (the
    /// TEACh task, `F:<family>` then `P:<parameter>` tokens, expanded by the
    /// lexicon planner's recipes).
    #[serde(default = "subgoals")]
    pub output: String,
}

fn subgoals() -> String {
    "subgoals".to_string()
}

/// The task of `F:<family>` / `P:<parameter>` tokens, if they name a TEACh task
/// (a family and parameters it accepts).
pub fn parse_task_tokens(tokens: &[&str]) -> Option<super::lexicon::Task> {
    let (first, rest) = tokens.split_first()?;
    let name = first.strip_prefix("F:")?;
    let family = hearth_env::task::FAMILIES.iter().find(|f| **f == name)?;
    let params = rest
        .iter()
        .map(|t| t.strip_prefix("P:").map(str::to_string))
        .collect::<Option<Vec<_>>>()?;
    hearth_env::task::Task::new(family, &params).ok()?;
    Some(super::lexicon::Task { family, params })
}

/// A trained planner: vocabularies, limits and its sessions (behind a lock, so
/// the evaluator's workers can share one planner).
pub struct LearnedPlanner {
    /// Where it was loaded from.
    pub dir: PathBuf,
    /// Its manifest.
    pub manifest: Manifest,
    vocab: Vocab,
    model: Mutex<OnnxSeq2Seq>,
}

impl std::fmt::Debug for LearnedPlanner {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "LearnedPlanner({})", self.dir.display())
    }
}

impl LearnedPlanner {
    /// Loads a planner directory; with `dataset_sha256`, refuses a planner
    /// trained on another dataset.
    pub fn load(dir: &Path, dataset_sha256: Option<&str>) -> Result<Arc<LearnedPlanner>, String> {
        let manifest: Manifest = read_manifest(dir, "planner", "planner", dataset_sha256)?;
        let vocab = Vocab::new(manifest.source_vocab.clone())
            .map_err(|e| format!("{}: {e}", dir.display()))?;
        if manifest.target_vocab.len() < TARGET_SPECIALS.len()
            || manifest
                .target_vocab
                .iter()
                .zip(TARGET_SPECIALS)
                .any(|(a, b)| a != b)
        {
            return Err(format!(
                "{}: a target vocabulary starts with {TARGET_SPECIALS:?}",
                dir.display()
            ));
        }
        if !["subgoals", "task"].contains(&manifest.output.as_str()) {
            return Err(format!(
                "{}: unknown planner output {:?}: subgoals or task",
                dir.display(),
                manifest.output
            ));
        }
        let model = OnnxSeq2Seq::load(dir)?;
        Ok(Arc::new(LearnedPlanner {
            dir: dir.to_path_buf(),
            manifest,
            vocab,
            model: Mutex::new(model),
        }))
    }

    /// The source ids it would read.
    pub fn source_ids(&self, dialog: &[Utterance], history: &[Subgoal]) -> Vec<i64> {
        self.vocab.source_ids(
            dialog,
            history,
            self.manifest.max_source,
            self.manifest.canonical_objects,
        )
    }

    /// The encoder's output on source ids (memory, initial hidden state).
    pub fn encode(&self, src: &[i64]) -> Result<(Memory, Vec<f32>), String> {
        let mut model = self.model.lock().unwrap_or_else(|e| e.into_inner());
        model.encode(src)
    }

    /// One decoder step (see [`StepModel::step`]).
    pub fn step(
        &self,
        memory: &Memory,
        prev: &[i64],
        hidden: &[f32],
    ) -> Result<(Vec<f32>, Vec<f32>), String> {
        let mut model = self.model.lock().unwrap_or_else(|e| e.into_inner());
        model.step(memory, prev, hidden)
    }

    /// The output tokens it decodes for a dialog and history.
    pub fn decode(&self, dialog: &[Utterance], history: &[Subgoal]) -> Result<Vec<String>, String> {
        let src = self.source_ids(dialog, history);
        let mut model = self.model.lock().unwrap_or_else(|e| e.into_inner());
        let ids = beam_search(
            &mut *model,
            &src,
            self.manifest.beam,
            self.manifest.max_output,
        )?;
        Ok(ids
            .iter()
            .filter_map(|&t| self.manifest.target_vocab.get(t as usize).cloned())
            .collect())
    }

    /// The future subgoals it predicts, or the inference error. A task-output
    /// planner's task is expanded by the lexicon planner's recipes (history
    /// dropped, EDH cut at the latest instruction); when it decodes no valid task
    /// the lexicon planner plans alone.
    pub fn try_plan(
        &self,
        dialog: &[Utterance],
        history: &[Subgoal],
    ) -> Result<Vec<Subgoal>, String> {
        // A TfD planner never saw a history: given one (a TATC follower replanning),
        // it plans the whole dialog and the subgoals done are dropped from the front.
        let whole = self.manifest.benchmark == "tfd";
        let tokens = self.decode(dialog, if whole { &[] } else { history })?;
        if self.manifest.output == "task" {
            let refs: Vec<&str> = tokens.iter().map(String::as_str).collect();
            return Ok(match parse_task_tokens(&refs) {
                Some(task) => super::Lexicon.plan_task(&task, dialog, history),
                None => super::Lexicon.plan(dialog, history),
            });
        }
        let plan: Vec<Subgoal> = tokens
            .iter()
            .filter_map(|t| parse_subgoal_token(t))
            .collect();
        Ok(if whole && !history.is_empty() {
            super::drop_done(&plan, history)
        } else {
            plan
        })
    }
}

impl Planner for LearnedPlanner {
    /// Panics on an inference error (a damaged model): the evaluator turns the
    /// panic into the instance's crashed record with this message.
    fn plan(&self, dialog: &[Utterance], history: &[Subgoal]) -> Vec<Subgoal> {
        self.try_plan(dialog, history)
            .unwrap_or_else(|e| panic!("learned planner {}: {e}", self.dir.display()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn say(s: Speaker, text: &str) -> Utterance {
        Utterance {
            speaker: s,
            text: text.to_string(),
            at: 0,
        }
    }

    #[test]
    fn words_split_letters_digits_and_marks() {
        assert_eq!(
            words("Hi! Slice 2 tomatoes, pls...ok?"),
            ["hi", "!", "slice", "2", "tomatoes", ",", "pls", ".", ".", ".", "ok", "?"]
        );
        assert_eq!(words("a1b  C"), ["a", "1", "b", "c"]);
        assert!(words("   ").is_empty());
    }

    #[test]
    fn type_tokens_keep_the_phrases_training_saw() {
        let ws = |t: &str| t.split(' ').map(str::to_string).collect::<Vec<_>>();
        // Trained names become type tokens, the typo matcher included...
        assert_eq!(
            canonical_objects(ws("put the coffee cup in the frdige")),
            ["put", "the", "#Mug", "in", "the", "#Fridge"]
        );
        // ...and the "place" near "plate" of the original matcher stays.
        assert_eq!(canonical_objects(ws("place it")), ["#Plate", "it"]);
        // Names the vocabulary added later are words here, as in training.
        assert_eq!(
            canonical_objects(ws("the nightstand")),
            ["the", "nightstand"]
        );
        assert!(crate::planner::lexicon::phrases().len() > trained_phrases_len());
    }

    fn trained_phrases_len() -> usize {
        crate::planner::lexicon::trained_phrases().len()
    }

    #[test]
    fn subgoal_tokens_round_trip() {
        for g in [
            Subgoal {
                verb: Verb::Pickup,
                class: T::Mug,
            },
            Subgoal {
                verb: Verb::ToggleOn,
                class: T::CoffeeMachine,
            },
            Subgoal {
                verb: Verb::Navigate,
                class: T::HousePlant,
            },
        ] {
            assert_eq!(parse_subgoal_token(&subgoal_token(&g)), Some(g));
        }
        assert_eq!(
            subgoal_token(&Subgoal {
                verb: Verb::Pour,
                class: T::Pot
            }),
            "Pour:Pot"
        );
        assert_eq!(parse_subgoal_token("Fly:Mug"), None);
        assert_eq!(parse_subgoal_token("<eos>"), None);
    }

    #[test]
    fn task_tokens_parse_to_a_family_and_parameters() {
        let t = parse_task_tokens(&["F:N Slices Of X In Y", "P:2", "P:Tomato", "P:on", "P:Plate"])
            .unwrap();
        assert_eq!(t.family, "N Slices Of X In Y");
        assert_eq!(t.params, ["2", "Tomato", "on", "Plate"]);
        assert_eq!(parse_task_tokens(&["F:Coffee"]).unwrap().params.len(), 0);
        assert!(parse_task_tokens(&["F:Juggling"]).is_none());
        assert!(parse_task_tokens(&["P:2"]).is_none());
        assert!(parse_task_tokens(&["F:Coffee", "Pickup:Mug"]).is_none());
        // Parameters the family does not take.
        assert!(parse_task_tokens(&["F:N Slices Of X In Y", "P:2"]).is_none());
        assert!(parse_task_tokens(&["F:Clean All X", "P:Sofa"]).is_none());
        assert!(parse_task_tokens(&[]).is_none());
    }

    #[test]
    fn sources_mark_speakers_and_history_interactions() {
        let d = [
            say(Speaker::Commander, "Make coffee"),
            say(Speaker::Follower, "ok"),
        ];
        let h = [
            Subgoal {
                verb: Verb::Navigate,
                class: T::Mug,
            },
            Subgoal {
                verb: Verb::Pickup,
                class: T::Mug,
            },
        ];
        assert_eq!(
            source_tokens(&d, &h, false),
            ["<c>", "make", "coffee", "<f>", "ok", "<h>", "Pickup:Mug"]
        );
        assert_eq!(source_tokens(&d, &h[..1], false).last().unwrap(), "ok");
    }

    #[test]
    fn object_mentions_become_type_tokens() {
        let w = |s: &str| canonical_objects(words(s));
        assert_eq!(w("grab the coffee cup"), ["grab", "the", "#Mug"]);
        assert_eq!(
            w("put 2 potatoes in the fridge"),
            ["put", "2", "#Potato", "in", "the", "#Fridge"]
        );
        // Longest phrase first; typos tolerated.
        assert_eq!(w("the coffee table"), ["the", "#CoffeeTable"]);
        assert_eq!(w("the lettice"), ["the", "#Lettuce"]);
        assert_eq!(w("hello there"), ["hello", "there"]);
    }

    #[test]
    fn unknown_words_read_as_the_nearest_frequent_word() {
        let mut w: Vec<String> = SOURCE_SPECIALS.iter().map(|s| s.to_string()).collect();
        w.extend(["potato", "tomato", "lettuce", "mug", "plate"].map(String::from));
        let v = Vocab::new(w).unwrap();
        assert_eq!(v.id("potato"), 5);
        assert_eq!(v.id("potatoe"), 5);
        assert_eq!(v.id("lettice"), 7);
        assert_eq!(v.id("plat"), 9);
        // Equally near two words: the more frequent (lower id) one.
        assert_eq!(v.id("totato"), 5);
        assert_eq!(v.id("mgu"), UNK);
        assert_eq!(v.id("zzzzzzzz"), UNK);
        assert!(Vocab::new(vec!["a".into()]).is_err());
        let mut dup: Vec<String> = SOURCE_SPECIALS.iter().map(|s| s.to_string()).collect();
        dup.extend(["x".to_string(), "x".to_string()]);
        assert!(Vocab::new(dup).unwrap_err().contains("twice"));
    }

    #[test]
    fn long_sources_keep_their_start_and_end() {
        let ids: Vec<i64> = (0..100).collect();
        let t = truncate(ids.clone(), 40);
        assert_eq!(t.len(), 40);
        assert_eq!(t[..10], ids[..10]);
        assert_eq!(t[10..], ids[70..]);
        assert_eq!(truncate(ids[..5].to_vec(), 40), ids[..5].to_vec());
    }

    /// A table model: the next token depends only on the previous one.
    struct Table(Vec<Vec<f32>>);
    impl StepModel for Table {
        fn encode(&mut self, _src: &[i64]) -> Result<(Memory, Vec<f32>), String> {
            Ok((
                Memory {
                    data: vec![0.0],
                    len: 1,
                    dim: 1,
                },
                vec![0.0],
            ))
        }
        fn step(
            &mut self,
            _m: &Memory,
            prev: &[i64],
            h: &[f32],
        ) -> Result<(Vec<f32>, Vec<f32>), String> {
            let rows: Vec<f32> = prev
                .iter()
                .flat_map(|&p| self.0[p as usize].iter().map(|p| p.ln()))
                .collect();
            Ok((rows, h.to_vec()))
        }
    }

    #[test]
    fn beam_search_finds_what_greedy_misses() {
        // Tokens 0 pad, 1 bos, 2 eos, 3 a, 4 b. Greedy takes a (0.6) and then
        // has a poor continuation; b (0.4) then eos (0.99) is far likelier.
        let t = vec![
            vec![0.01, 0.01, 0.01, 0.01, 0.96],
            vec![0.0001, 0.0001, 0.0008, 0.6, 0.399],
            vec![0.2; 5],
            vec![0.0001, 0.0001, 0.3299, 0.34, 0.33],
            vec![0.001, 0.001, 0.99, 0.004, 0.004],
        ];
        let mut m = Table(t);
        assert_eq!(beam_search(&mut m, &[5], 4, 10).unwrap(), vec![4]);
        assert_eq!(beam_search(&mut m, &[5], 1, 10).unwrap().first(), Some(&3));
        // Limits: never longer than max_len.
        assert!(beam_search(&mut m, &[5], 1, 3).unwrap().len() <= 3);
    }

    #[test]
    fn a_missing_planner_directory_is_named() {
        let e = LearnedPlanner::load(Path::new("/nonexistent/planner"), None).unwrap_err();
        assert!(e.contains("/nonexistent/planner"), "{e}");
    }
}
