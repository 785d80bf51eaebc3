//! How often the lexicon reads a TfD dialog's task exactly (family and
//! parameters, as [`Task::is`](hearth_agents::planner::lexicon::Task::is)
//! compares them).
//! `cargo run --release -p hearth-agents --example tfd_tasks -- FILE` (FILE a
//! `tfd.jsonl`); `SHOW=1` prints each miss with the dialog's first messages.

use hearth_agents::planner::Lexicon;
use hearth_env::benchmark::edh::TfdInstance;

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
            .is_some_and(|t| t.is(&i.task.family, &i.task.params));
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
