use hearth_agents::commander::Commander;
use hearth_agents::eval::*;
use hearth_agents::planner::{Lexicon, Planner};
use hearth_env::benchmark::episode::Episode;
use hearth_env::benchmark::game::{Speaker, Utterance};
use hearth_env::benchmark::tatc::TatcInstance;
fn main() {
    let dir = std::env::args().nth(1).unwrap();
    for l in std::fs::read_to_string(format!("{dir}/tatc.jsonl"))
        .unwrap()
        .lines()
        .take(6)
    {
        let t: TatcInstance = serde_json::from_str(l).unwrap();
        let ep = Episode::tatc(&t).unwrap();
        let mut c = Commander::new(ep.task().clone(), InfoLevel::Full);
        let m = c.act(ep.sim()).unwrap();
        let d = vec![Utterance {
            speaker: Speaker::Commander,
            text: m.text.clone(),
            at: 0,
        }];
        println!(
            "{} {:?}\n  said: {}\n  plan: {:?}",
            t.id,
            t.task,
            m.text,
            Lexicon
                .plan(&d, &[])
                .iter()
                .map(|g| format!("{:?} {:?}", g.verb, g.class))
                .collect::<Vec<_>>()
        );
    }
}
