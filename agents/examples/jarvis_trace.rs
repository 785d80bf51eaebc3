//! Per-step trace of JARVIS on one generated TfD instance:
//! `cargo run --release -p hearth-agents --example jarvis_trace -- <family> <floorplan> <seed> [gt|lex]`
//! or `... -- <id>.tfd [gt|lex]` with TFD=<split>/tfd.jsonl (a dataset instance),
//! or `... -- human-<k> [gt|lex]` (a hand-written dialog that is not held out)
//! (WHERE=<type>: first print where the objects of that type are)
use hearth_agents::eval::jarvis_run;
use hearth_agents::jarvis::{Jarvis, JarvisConfig, PlannerKind};
use hearth_env::benchmark::edh::TfdInstance;
use hearth_env::benchmark::generate::generate_game;
use hearth_env::catalog::ObjectType;
use hearth_env::episode::{Episode, Instance};

struct Game {
    tfd: TfdInstance,
}
use hearth_env::expert::Mode;

fn main() {
    let a: Vec<String> = std::env::args().collect();
    // A dataset instance by id (`valid_unseen-00011.tfd`, read from the file
    // TFD names), or a generated game.
    let (tfd, planner_arg): (TfdInstance, Option<&String>) = if let Some(k) = a[1]
        .strip_prefix("human-")
        .and_then(|k| k.parse::<usize>().ok())
    {
        let ds = hearth_agents::eval::human_dialogs().expect("fixture");
        assert!(!ds[k].heldout, "held-out dialogs are kept out of tuning");
        let inst = hearth_agents::eval::human_instance(k, &ds[k]).expect("instance");
        (inst, a.get(2))
    } else if a[1].ends_with(".tfd") {
        let path = std::env::var("TFD").expect("TFD=<split>/tfd.jsonl");
        let text = std::fs::read_to_string(path).expect("tfd.jsonl");
        let inst = text
            .lines()
            .map(|l| serde_json::from_str::<TfdInstance>(l).expect("a TfD instance"))
            .find(|t| t.id == a[1])
            .expect("no such id");
        (inst, a.get(2))
    } else {
        let fp: u32 = a[2].parse().unwrap();
        let k: u64 = a[3].parse().unwrap();
        let g = generate_game("d", fp, k, &a[1], Mode::HumanLike { seed: k }).expect("game");
        (g.tfd, a.get(4))
    };
    let mut cfg = JarvisConfig::default();
    if planner_arg.is_none_or(|s| s == "gt") {
        cfg.planner = PlannerKind::GroundTruth(tfd.future_subgoals.clone());
    }
    let g = Game { tfd };
    if std::env::var("DIALOG").is_ok() {
        for u in &g.tfd.dialog {
            println!("  [{:?}] {}", u.speaker, u.text);
        }
        return;
    }
    let mut j = Jarvis::new(cfg);
    j.reset(&g.tfd.dialog, &[]);
    println!(
        "plan {:?}",
        j.plan()
            .iter()
            .map(|s| format!("{:?}:{:?}", s.verb, s.class))
            .collect::<Vec<_>>()
    );
    let tfd = Instance::Tfd(Box::new(g.tfd.clone()));
    let (mut ep, _) = Episode::of_instance(jarvis_run::config(), &tfd, false).unwrap();
    if let Some(k) = std::env::var("WHERE")
        .ok()
        .and_then(|k| ObjectType::from_name(&k))
    {
        let w = ep.sim().world();
        for o in w.objects.iter().filter(|o| o.kind == k) {
            let parent = o
                .parent
                .map(|p| (w.obj(p).kind, w.obj(p).pos, w.obj(p).state.open));
            println!(
                "where {:?} {:?} at {:?} dirty={} in {parent:?}",
                o.kind, o.id, o.pos, o.state.dirty
            );
        }
    }
    let mut last = None;
    while let Some(r) = jarvis_run::step(&mut ep, &mut j, last) {
        last = Some(r.success);
        let sim = ep.sim();
        let [x, y] = r.action.point;
        let sg = j
            .plan()
            .get(j.progress())
            .map(|s| format!("{:?}:{:?}", s.verb, s.class));
        let ag = sim.world().agent;
        println!("{:4} {:?} ({x:.2},{y:.2}) ok={} {:?} tgt={:?} | sg#{} {:?} pose={:?} real=({},{},{},{})", sim.steps(), r.action.kind, r.success, r.failure, r.target.map(|t| sim.world().obj(t).kind), j.progress(), sg, j.executor_state().pose(), ag.gx, ag.gz, ag.heading, ag.pitch);
        println!(
            "      {} [{}]",
            j.executor_state().debug,
            j.executor_state().observed
        );
    }
    let sim = ep.sim();
    let task = hearth_env::task::Task::new(&g.tfd.task.family, &g.tfd.task.params).unwrap();
    println!(
        "satisfied={} gc={:?} task={:?}",
        task.is_satisfied(sim.world()),
        task.goal_conditions(sim.world()),
        g.tfd.task
    );
}
