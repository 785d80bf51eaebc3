//! Per-step cost of JARVIS alone versus the simulator (step + 300 x 300 render +
//! semantic image), on a few generated TfD instances with the lexicon planner.
//! `cargo run --release -p hearth-agents --example jarvis_speed`
use hearth_agents::eval::jarvis_run::RES;
use hearth_agents::jarvis::{Jarvis, JarvisConfig};
use hearth_agents::Observation;
use hearth_env::benchmark::generate::generate_game;
use hearth_env::expert::Mode;
use hearth_env::render::semantic_image;
use hearth_env::Sim;
use std::time::{Duration, Instant};

fn main() {
    let (mut agent_t, mut sim_t, mut steps) = (Duration::ZERO, Duration::ZERO, 0u32);
    for (fam, fp, k) in [
        ("Coffee", 29, 2),
        ("Put All X On Y", 430, 18),
        ("Coffee", 12, 54),
        ("Plate Of Toast", 21, 21),
    ] {
        let Ok(g) = generate_game("s", fp, k, fam, Mode::HumanLike { seed: k }) else {
            continue;
        };
        let mut j = Jarvis::new(JarvisConfig::default());
        j.reset(&g.tfd.dialog, &[]);
        let mut sim = Sim::new(fp, g.tfd.seed).expect("sim");
        let mut last = None;
        while !sim.done() {
            let t0 = Instant::now();
            let f = sim.render(RES, RES).expect("render");
            let sem = semantic_image(sim.world(), &f.instance);
            let t1 = Instant::now();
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
            let t2 = Instant::now();
            let r = sim.step(hearth_env::Action::at(
                kd,
                x.clamp(0.0, 0.999),
                y.clamp(0.0, 0.999),
            ));
            last = Some(r.success);
            sim_t += (t1 - t0) + t2.elapsed();
            agent_t += t2 - t1;
            steps += 1;
        }
    }
    println!(
        "{steps} steps: agent {:.2} ms/step, simulator (step + render + semantic) {:.2} ms/step",
        agent_t.as_secs_f64() * 1000.0 / steps as f64,
        sim_t.as_secs_f64() * 1000.0 / steps as f64
    );
}
