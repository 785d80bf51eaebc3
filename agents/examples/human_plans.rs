//! The lexicon planner on the hand-written dialogs that are not held out: the
//! task it detects beside the fixture's, and its plan.
//! `cargo run --release -p hearth-agents --example human_plans [k]` (dialog
//! `k` only; `ALL=1` prints every plan, `GEN=1` also the plan of the same
//! instance's generated dialog; `DIALOGS=FILE` reads a JSON list of dialogs in
//! the fixture's format instead). Held-out dialogs are skipped: they are kept
//! out of any tuning.

use hearth_agents::eval::human_dialogs;
use hearth_agents::planner::{Lexicon, Planner};
use hearth_env::dialog::{Speaker, Utterance};

fn main() {
    let only: Option<usize> = std::env::args().nth(1).and_then(|a| a.parse().ok());
    let ds: Vec<hearth_agents::eval::HumanDialog> = match std::env::var("DIALOGS") {
        Ok(path) => serde_json::from_str(&std::fs::read_to_string(&path).expect("DIALOGS file"))
            .expect("a JSON list of dialogs"),
        Err(_) => human_dialogs().expect("fixture"),
    };
    let mut right = 0;
    let mut n = 0;
    for (k, d) in ds.iter().enumerate() {
        if d.heldout || only.is_some_and(|o| o != k) {
            continue;
        }
        let u: Vec<Utterance> = d
            .dialog
            .iter()
            .map(|(s, t)| Utterance {
                speaker: if s == "Commander" {
                    Speaker::Commander
                } else {
                    Speaker::Follower
                },
                text: t.clone(),
                at: 0,
            })
            .collect();
        let task = Lexicon.task(&u);
        let got = task
            .as_ref()
            .map(|t| format!("{} {:?}", t.family, t.params))
            .unwrap_or_else(|| "-".into());
        let ok = task.as_ref().is_some_and(|t| t.is(&d.family, &d.params));
        n += 1;
        right += usize::from(ok);
        println!(
            "{k:02} {} want {} {:?}\n   got  {got}",
            if ok { "OK " } else { "BAD" },
            d.family,
            d.params
        );
        let show = |plan: &[hearth_env::subgoal::Subgoal]| -> String {
            plan.iter()
                .map(|g| format!("{:?}:{}", g.verb, g.class.name()))
                .collect::<Vec<_>>()
                .join(" ")
        };
        if only.is_some() || !ok || std::env::var("ALL").is_ok() {
            println!("   plan {}", show(&Lexicon.plan(&u, &[])));
            if std::env::var("GEN").is_ok() {
                let inst = hearth_agents::eval::human_instance_with(k, d, true).expect("instance");
                println!("   gen  {}", show(&Lexicon.plan(&inst.dialog, &[])));
            }
        }
    }
    println!("tasks right: {right}/{n}");
}
