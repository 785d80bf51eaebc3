//! The lexicon planner's EDH plans against the reference future subgoals
//! (Navigate left out), exact match grouped by the kind of the history's last
//! commander message: a slip corrected at once, two steps in one message, an
//! unsure hint, or the rest.
//! `cargo run --release -p hearth-agents --example edh_plans -- FILE [KIND]`
//! (FILE an `edh.jsonl`; with KIND, each miss of that kind is printed with
//! its dialog); `-- -t TEXT...` prints the steps the lexicon reads in each text.

use hearth_agents::planner::{lexicon, Lexicon, Planner};
use hearth_env::benchmark::edh::EdhInstance;
use hearth_env::dialog::Speaker;
use hearth_env::subgoal::{Subgoal, Verb};
use std::collections::BTreeMap;

fn kind(text: &str) -> &'static str {
    let t = text.to_lowercase();
    let has = |k: &[&str]| k.iter().any(|x| t.contains(x));
    if has(&["i mean", "i meant", "oops, not", "wait, no", "sorry, "]) {
        "slip"
    } else if has(&[", then ", " and then ", ". after that", ". next, "]) {
        "merged"
    } else if has(&[
        "i think",
        "might be",
        "maybe",
        "probably",
        "not sure",
        "should be",
    ]) {
        "unsure"
    } else {
        "rest"
    }
}

fn no_nav(s: &[Subgoal]) -> Vec<String> {
    s.iter()
        .filter(|g| g.verb != Verb::Navigate)
        .map(|g| format!("{:?} {:?}", g.verb, g.class))
        .collect()
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let Some(path) = args.first() else {
        eprintln!("usage: edh_plans FILE [slip|merged|unsure|rest] | -t TEXT...");
        std::process::exit(2);
    };
    if path == "-t" {
        for t in &args[1..] {
            println!("{t:?}: {:?}", lexicon::instructions(t));
        }
        return;
    }
    let show = args.get(1).map(String::as_str);
    let text = std::fs::read_to_string(path).expect("a readable edh.jsonl");
    let mut by: BTreeMap<&str, (usize, usize)> = BTreeMap::new();
    for line in text.lines() {
        let i: EdhInstance = serde_json::from_str(line).expect("an EDH instance");
        let last = i
            .dialog_history
            .iter()
            .rev()
            .find(|u| u.speaker == Speaker::Commander)
            .map(|u| u.text.as_str())
            .unwrap_or_default();
        let k = kind(last);
        let pred = no_nav(&Lexicon.plan(&i.dialog_history, &i.history_subgoals));
        let truth = no_nav(&i.future_subgoals);
        let e = by.entry(k).or_default();
        e.0 += 1;
        e.1 += usize::from(pred == truth);
        if show == Some(k) && pred != truth {
            println!("== {} {} {:?}", i.id, i.task.family, i.task.params);
            for u in &i.dialog_history {
                println!("   {:?}: {}", u.speaker, u.text);
            }
            println!("   done:  {:?}", no_nav(&i.history_subgoals));
            println!("   pred:  {pred:?}");
            println!("   truth: {truth:?}");
        }
    }
    let (mut n, mut hit) = (0, 0);
    for (k, (a, b)) in &by {
        n += a;
        hit += b;
        println!("{k:8} {a:5} exact {:.1} %", 100.0 * *b as f64 / *a as f64);
    }
    println!(
        "all      {n:5} exact {:.1} %",
        100.0 * hit as f64 / n.max(1) as f64
    );
}
