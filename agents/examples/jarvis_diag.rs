//! Diagnostic: JARVIS on generated TfD and EDH instances; SR per family and why
//! episodes failed. `cargo run --release -p hearth-agents --example jarvis_diag -- [games] [gt|lex] [pixel|flag] [family]`
//! (EXPLORER=random: the random-exploration ablation; VERBOSE=1: every episode)
use hearth_agents::eval::jarvis_run::{run_edh, run_tfd};
use hearth_agents::executor::SuccessMode;
use hearth_agents::jarvis::JarvisConfig;
use hearth_env::benchmark::generate::generate_game;
use hearth_env::expert::Mode;
use hearth_env::task::families::FAMILIES;
use std::collections::BTreeMap;
use std::time::Instant;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let games: usize = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(24);
    let gt = args.get(2).is_none_or(|s| s == "gt");
    let success = if args.get(3).is_some_and(|s| s == "flag") {
        SuccessMode::SimFlag
    } else {
        SuccessMode::Pixel
    };
    let fams: Vec<&str> = match args.get(4) {
        Some(f) => vec![FAMILIES.iter().copied().find(|x| x == f).expect("family")],
        None => FAMILIES[..11].to_vec(),
    };
    let verbose = std::env::var("VERBOSE").is_ok();
    let explorer = if std::env::var("EXPLORER").is_ok_and(|e| e == "random") {
        hearth_agents::jarvis::ExplorerKind::Random
    } else {
        hearth_agents::jarvis::ExplorerKind::Frontier
    };
    let cfg = JarvisConfig {
        success,
        explorer,
        ..JarvisConfig::default()
    };
    let fps = hearth_env::scene::floorplan_ids();
    let mut tfd: BTreeMap<&str, (u32, u32)> = BTreeMap::new();
    let mut edh: BTreeMap<&str, (u32, u32)> = BTreeMap::new();
    let mut ended: BTreeMap<String, u32> = BTreeMap::new();
    let (mut steps, mut secs) = (0u64, 0f64);
    let mut made = 0;
    let mut k = 0u64;
    while made < games && k < 2000 {
        let fam = fams[made % fams.len()];
        let fp = fps[(k as usize * 7) % fps.len()];
        k += 1;
        let Ok(g) = generate_game("d", fp, k, fam, Mode::HumanLike { seed: k }) else {
            continue;
        };
        made += 1;
        let t0 = Instant::now();
        if let Some(o) = run_tfd(&g.tfd, cfg.clone(), gt) {
            steps += o.steps as u64;
            let e = tfd.entry(fam).or_default();
            e.1 += 1;
            if o.success {
                e.0 += 1;
            } else {
                *ended.entry(format!("tfd {}", o.ended)).or_default() += 1;
            }
            if verbose || !o.success {
                println!(
                    "TFD {fam} fp{fp} k{k} ok={} steps={} fails={} prog={}/{} ended={} gaveup={:?}",
                    o.success,
                    o.steps,
                    o.failures,
                    o.progress,
                    o.plan.len(),
                    o.ended,
                    o.given_up
                );
                if verbose {
                    println!(
                        "   plan {:?}",
                        o.plan
                            .iter()
                            .map(|s| format!("{:?}:{:?}", s.verb, s.class))
                            .collect::<Vec<_>>()
                    );
                }
            }
        }
        for inst in &g.edh {
            if let Some(o) = run_edh(inst, &g.game, cfg.clone(), gt) {
                steps += o.steps as u64;
                let e = edh.entry(fam).or_default();
                e.1 += 1;
                if o.success {
                    e.0 += 1;
                } else {
                    *ended.entry(format!("edh {}", o.ended)).or_default() += 1;
                }
                if verbose && !o.success {
                    println!("  EDH {} ok={} steps={} fails={} prog={}/{} ended={} gaveup={:?} plan={:?}", inst.id, o.success, o.steps, o.failures, o.progress, o.plan.len(), o.ended, o.given_up, o.plan.iter().map(|s| format!("{:?}:{:?}", s.verb, s.class)).collect::<Vec<_>>());
                }
            }
        }
        secs += t0.elapsed().as_secs_f64();
    }
    let sum =
        |m: &BTreeMap<&str, (u32, u32)>| m.values().fold((0, 0), |a, b| (a.0 + b.0, a.1 + b.1));
    println!("family                      TfD SR        EDH SR");
    for f in &fams {
        let t = tfd.get(f).copied().unwrap_or_default();
        let e = edh.get(f).copied().unwrap_or_default();
        println!("{f:26} {:3}/{:3}      {:3}/{:3}", t.0, t.1, e.0, e.1);
    }
    let (t, e) = (sum(&tfd), sum(&edh));
    println!(
        "TOTAL TfD {}/{} = {:.1}%   EDH {}/{} = {:.1}%",
        t.0,
        t.1,
        100.0 * t.0 as f64 / t.1.max(1) as f64,
        e.0,
        e.1,
        100.0 * e.0 as f64 / e.1.max(1) as f64
    );
    println!("failures by end: {ended:?}");
    println!(
        "agent steps {steps}, {:.2} ms/step (incl. sim + render)",
        1000.0 * secs / steps.max(1) as f64
    );
}
