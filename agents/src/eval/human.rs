//! The hand-written, human-style dialogs of `agents/fixtures/human_dialogs.json`
//! (at least eight per family: indirect requests, typos, corrections, vague or
//! wrong location hints) and the TfD instances they make: for each dialog the
//! first unseen home (valid_unseen floorplans in order, seeds 0..) where the
//! expert can complete the dialog's task gives the instance, whose generated
//! dialog is replaced by the hand-written one. Deterministic.
//!
//! A fixed part of the dialogs (at least three per family) is marked
//! [`HumanDialog::heldout`]: those are kept out of any tuning of the language
//! side and their results are reported apart from the others.

use hearth_env::benchmark::edh::TfdInstance;
use hearth_env::benchmark::generate::{play_task, split_floorplans, Split};
use hearth_env::dialog::{Speaker, Utterance};
use hearth_env::expert::Mode;
use hearth_env::task::Task;
use serde::Deserialize;

/// The fixture file's text.
pub const HUMAN_DIALOGS_JSON: &str = include_str!("../../fixtures/human_dialogs.json");

/// Seeds tried per floorplan when looking for a home.
const SEEDS_PER_FLOORPLAN: u64 = 3;

/// One hand-written dialog and its task.
#[derive(Clone, Debug, PartialEq, Deserialize)]
pub struct HumanDialog {
    /// TEACh family.
    pub family: String,
    /// TEACh parameters.
    pub params: Vec<String>,
    /// Held out: never used to tune the language side (parsers, prompts,
    /// synonym lists) and reported separately. Fixed in the fixture; absent
    /// means `false`.
    #[serde(default)]
    pub heldout: bool,
    /// (speaker, text) turns.
    pub dialog: Vec<(String, String)>,
}

#[derive(Deserialize)]
struct File {
    dialogs: Vec<HumanDialog>,
}

/// Every dialog of the fixture.
pub fn human_dialogs() -> Result<Vec<HumanDialog>, String> {
    serde_json::from_str::<File>(HUMAN_DIALOGS_JSON)
        .map(|f| f.dialogs)
        .map_err(|e| format!("human_dialogs.json: {e}"))
}

fn utterances(d: &HumanDialog) -> Result<Vec<Utterance>, String> {
    d.dialog
        .iter()
        .map(|(s, text)| {
            let speaker = match s.as_str() {
                "Commander" => Speaker::Commander,
                "Follower" => Speaker::Follower,
                other => return Err(format!("unknown speaker {other:?}")),
            };
            Ok(Utterance {
                speaker,
                text: text.clone(),
                at: 0,
            })
        })
        .collect()
}

/// The TfD instance of dialog number `k` (see the module docs), or why there is none.
pub fn human_instance(k: usize, d: &HumanDialog) -> Result<TfdInstance, String> {
    human_instance_with(k, d, false)
}

/// [`human_instance`], or with `generated` the very same instance (home, task,
/// reference) with the generator's dialog kept: the control that separates the
/// dialog's effect from the home's.
pub fn human_instance_with(
    k: usize,
    d: &HumanDialog,
    generated: bool,
) -> Result<TfdInstance, String> {
    let task = Task::new(&d.family, &d.params).map_err(|e| e.to_string())?;
    let dialog = utterances(d)?;
    for fp in split_floorplans(Split::ValidUnseen) {
        for seed in 0..SEEDS_PER_FLOORPLAN {
            let id = format!("human-{k:02}");
            if let Ok(g) = play_task(&id, fp, seed, task.clone(), Mode::HumanLike { seed }) {
                let mut tfd = g.tfd;
                if !generated {
                    tfd.dialog = dialog;
                }
                return Ok(tfd);
            }
        }
    }
    Err(format!(
        "dialog {k} ({} {:?}): no unseen home where the expert completes it",
        d.family, d.params
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::BTreeMap;

    #[test]
    fn every_family_has_eight_valid_dialogs_in_a_feasible_home() {
        let ds = human_dialogs().unwrap();
        // family -> (dialogs, held out)
        let mut per: BTreeMap<&str, (usize, usize)> = BTreeMap::new();
        for d in &ds {
            let e = per.entry(d.family.as_str()).or_default();
            e.0 += 1;
            e.1 += usize::from(d.heldout);
        }
        assert_eq!(per.len(), 12, "{per:?}");
        assert!(per.values().all(|&(n, _)| n >= 8), "{per:?}");
        assert!(per.values().all(|&(_, h)| h >= 3), "{per:?}");
        assert!(per.values().all(|&(n, h)| h < n), "{per:?}");
        for (k, d) in ds.iter().enumerate() {
            let inst = human_instance(k, d).unwrap();
            assert_eq!(inst.task.family, d.family);
            assert_eq!(inst.task.params, d.params);
            assert_eq!(inst.dialog.len(), d.dialog.len());
            assert!(inst.dialog.iter().any(|u| u.speaker == Speaker::Commander));
        }
    }
}
