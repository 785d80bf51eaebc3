//! Per-step trace of JARVIS on one generated TfD instance:
//! `cargo run --release -p hearth-agents --example jarvis_trace -- <family> <floorplan> <seed> [gt|lex]`
use hearth_agents::eval::jarvis_run::{semantic_image, RES};
use hearth_agents::jarvis::{Jarvis, JarvisConfig, PlannerKind};
use hearth_agents::Observation;
use hearth_env::benchmark::generate::generate_game;
use hearth_env::expert::Mode;
use hearth_env::Sim;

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
    let mut sim = Sim::new(fp, g.tfd.seed).unwrap();
    let mut last = None;
    while !sim.done() {
        let f = sim.render(RES, RES).unwrap();
        let sem = semantic_image(sim.world(), &f);
        let obs = Observation {
            rgb: &f.rgb,
            depth: &f.depth,
            semantic: &sem,
            instance: &f.instance,
            width: RES,
            height: RES,
            last_success: last,
        };
        let (kd, x, y) = j.act(&obs);
        let r = sim.step(hearth_env::Action::at(
            kd,
            x.clamp(0.0, 0.999),
            y.clamp(0.0, 0.999),
        ));
        last = Some(r.success);
        let sg = j
            .plan()
            .get(j.progress())
            .map(|s| format!("{:?}:{:?}", s.verb, s.class));
        let ag = sim.world().agent;
        println!("{:4} {:?} ({x:.2},{y:.2}) ok={} {:?} tgt={:?} | sg#{} {:?} pose={:?} real=({},{},{},{})", sim.steps(), kd, r.success, r.failure, r.target.map(|t| sim.world().obj(t).kind), j.progress(), sg, j.executor_state().pose(), ag.gx, ag.gz, ag.heading, ag.pitch);
        println!(
            "      {} [{}]",
            j.executor_state().debug,
            j.executor_state().observed
        );
    }
    let task = hearth_env::task::Task::new(&g.tfd.task.family, &g.tfd.task.params).unwrap();
    println!(
        "satisfied={} gc={:?} task={:?}",
        task.is_satisfied(sim.world()),
        task.goal_conditions(sim.world()),
        g.tfd.task
    );
}
