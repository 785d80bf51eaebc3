//! How often the lexicon reads a TfD dialog's task exactly (family and
//! parameters; "in"/"on" and a slice/its food compare equal, as do the
//! details of a breakfast item asked 0 times).
//! `cargo run --release -p hearth-agents --example tfd_tasks -- FILE` (FILE a
//! `tfd.jsonl`); `SHOW=1` prints each miss with the dialog's first messages.

use hearth_agents::planner::Lexicon;
use hearth_env::benchmark::edh::TfdInstance;

fn norm(p: &[String]) -> Vec<String> {
    let mut v: Vec<String> = p
        .iter()
        .map(|s| match s.as_str() {
            "in" => "on".to_string(),
            s => s.trim_end_matches("Sliced").to_string(),
        })
        .collect();
    if v.len() == 14 {
        for (count, details) in [(2, 3..4), (4, 5..6), (6, 7..9), (9, 10..13)] {
            if v[count] == "0" {
                for i in details {
                    v[i] = "*".into();
                }
            }
        }
    }
    v
}

fn main() {
    let Some(path) = std::env::args().nth(1) else {
        eprintln!("usage: tfd_tasks FILE (a tfd.jsonl)");
        std::process::exit(2);
    };
    let text = std::fs::read_to_string(&path).expect("a readable tfd.jsonl");
    let show = std::env::var("SHOW").is_ok();
    let (mut n, mut right) = (0, 0);
    for line in text.lines() {
        let i: TfdInstance = serde_json::from_str(line).expect("a TfD instance");
        let got = Lexicon.task(&i.dialog);
        let ok = got
            .as_ref()
            .is_some_and(|t| t.family == i.task.family && norm(&t.params) == norm(&i.task.params));
        n += 1;
        right += usize::from(ok);
        if show && !ok {
            println!(
                "{} want {} {:?}, got {:?}",
                i.id,
                i.task.family,
                i.task.params,
                got.map(|t| (t.family, t.params))
            );
            for u in i.dialog.iter().take(6) {
                println!("    {:?}: {}", u.speaker, u.text);
            }
        }
    }
    println!("tasks read exactly: {right}/{n}");
}
