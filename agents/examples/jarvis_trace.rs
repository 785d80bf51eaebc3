//! Per-step trace of JARVIS on one generated TfD instance:
//! `cargo run --release -p hearth-agents --example jarvis_trace -- <family> <floorplan> <seed> [gt|lex]`
use hearth_agents::eval::jarvis_run;
use hearth_agents::jarvis::{Jarvis, JarvisConfig, PlannerKind};
use hearth_env::benchmark::generate::generate_game;
use hearth_env::episode::{Episode, Instance};
use hearth_env::expert::Mode;

fn main() {
    let a: Vec<String> = std::env::args().collect();
    let fam = a[1].as_str();
    let fp: u32 = a[2].parse().unwrap();
    let k: u64 = a[3].parse().unwrap();
    let g = generate_game("d", fp, k, fam, Mode::HumanLike { seed: k }).expect("game");
    let mut cfg = JarvisConfig::default();
    if a.get(4).is_none_or(|s| s == "gt") {
        cfg.planner = PlannerKind::GroundTruth(g.tfd.future_subgoals.clone());
    }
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
