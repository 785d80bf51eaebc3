//! Per-step trace of JARVIS as the TATC follower on one instance of a generated split:
//! `cargo run --release -p hearth-agents --example tatc_trace -- <tatc.jsonl> <instance id> [full|no_segmentation|no_location]`
use hearth_agents::eval::{EpisodeStart, EvalAgent, EvalRun, InfoLevel, JarvisAgent, View};
use hearth_env::benchmark::tatc::TatcInstance;
use hearth_env::episode::Instance;
use hearth_env::render;
use hearth_env::ActionKind;

fn main() {
    let a: Vec<String> = std::env::args().collect();
    let text = std::fs::read_to_string(&a[1]).expect("the tatc.jsonl file");
    let inst: TatcInstance = text
        .lines()
        .filter_map(|l| serde_json::from_str::<TatcInstance>(l).ok())
        .find(|i| i.id == a[2])
        .expect("the instance");
    let level = InfoLevel::from_name(a.get(3).map_or("full", String::as_str)).expect("a level");
    let inst = Instance::Tatc(Box::new(inst));
    let mut run = EvalRun::start(&inst, "jarvis".into(), 300, true, level).expect("a start");
    let mut agent = JarvisAgent::new(None, 0).unwrap();
    agent.start(&EpisodeStart {
        benchmark: inst.benchmark(),
        dialog: &[],
        history: &[],
        history_records: &[],
        history_subgoals: &[],
        future_subgoals: &[],
        episode: &run.ep,
    });
    while !run.is_over() {
        if let Some(m) = run.commander_turn() {
            println!("  C: {}", m.text);
            agent.hear(&m);
            println!(
                "     plan {:?} at {}",
                agent
                    .jarvis()
                    .plan()
                    .iter()
                    .map(|s| format!("{:?}:{:?}", s.verb, s.class))
                    .collect::<Vec<_>>(),
                agent.jarvis().progress()
            );
        }
        let frame = run.ep.frame();
        let sem = frame
            .as_ref()
            .map(|f| render::semantic_image(run.ep.world(), &f.instance));
        let action = agent.act(&View {
            frame: frame.as_deref(),
            semantic: sem.as_deref(),
            last: run.last.as_ref(),
        });
        run.step(action).unwrap();
        if action.kind == ActionKind::Text {
            if let Some(t) = agent.utterance() {
                println!("  F: {t}");
                run.follower_says(&t);
            }
        }
        let r = run.last.as_ref().unwrap();
        let j = agent.jarvis();
        let sg = j
            .plan()
            .get(j.progress())
            .map(|s| format!("{:?}:{:?}", s.verb, s.class));
        let sim = run.ep.sim();
        println!(
            "{:4} {:?} ok={} {:?} tgt={:?} | sg#{} {:?} held={:?} | {}",
            sim.steps(),
            r.action.kind,
            r.success,
            r.failure,
            r.target.map(|t| sim.world().obj(t).kind),
            j.progress(),
            sg,
            j.executor_state().held(),
            j.executor_state().debug
        );
    }
    if let Some(task) = run.ep.goal().task() {
        let p = hearth_env::benchmark::oracle::progress_check(run.ep.sim(), task);
        for s in p.subgoals.iter().flat_map(|s| &s.steps) {
            let o = s.object_id.map(|o| {
                let ob = run.ep.world().obj(o);
                (o, ob.kind, ob.parent.map(|q| run.ep.world().obj(q).kind))
            });
            println!("  step {} done={} {:?}", s.description, s.done, o);
        }
    }
    let rec = run.record();
    println!("success={} gc={} steps={}", rec.success, rec.gc, rec.steps);
}
