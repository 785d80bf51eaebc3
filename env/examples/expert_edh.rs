//! Diagnostic: the full-state expert on generated EDH instances, per family,
//! with the solver's error for every failure.
//! `cargo run --release -p hearth-env --example expert_edh -- [games] [first seed] [family]`
use hearth_env::benchmark::generate::generate_game;
use hearth_env::benchmark::solve;
use hearth_env::episode::{EnvConfig, Episode, Instance};
use hearth_env::expert::{Expert, Mode};
use hearth_env::task::families::FAMILIES;
use std::collections::BTreeMap;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let games: usize = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(60);
    let seed0: u64 = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(0);
    let fams: Vec<&str> = match args.get(3) {
        Some(f) => vec![FAMILIES.iter().copied().find(|x| x == f).expect("family")],
        None => FAMILIES.to_vec(),
    };
    let fps = hearth_env::scene::floorplan_ids();
    let mut per: BTreeMap<&str, (u32, u32)> = BTreeMap::new();
    let (mut made, mut k) = (0, seed0);
    while made < games && k < seed0 + 5000 {
        let fam = fams[made % fams.len()];
        let fp = fps[(k as usize * 7) % fps.len()];
        k += 1;
        let Ok(g) = generate_game("d", fp, k, fam, Mode::HumanLike { seed: k }) else {
            continue;
        };
        made += 1;
        for inst in &g.edh {
            let instance = Instance::Edh(Box::new(inst.clone()), Box::new(g.game.clone()));
            let (ep, _) = Episode::of_instance(EnvConfig::default(), &instance, false).expect("ep");
            let mut copy = ep.clone();
            let mut sim = ep.sim().clone();
            let mut expert = Expert::new(Mode::Shortest);
            let task = ep.goal().task().expect("task").clone();
            let r = solve::solve_edh(&task, ep.goal().expected(), &mut sim, &mut expert);
            let (steps, err) = match r {
                Ok(s) => (s, None),
                Err(e) => (Vec::new(), Some(e)),
            };
            let mut ok = false;
            for s in steps {
                if copy.step(s.action).is_err() {
                    break;
                }
                if copy.success() {
                    ok = true;
                    break;
                }
            }
            if !ok && std::env::var("SHOW").is_ok() {
                println!(
                    "   expected {:?} init judge {}",
                    inst.expected,
                    hearth_env::benchmark::edh::judge(copy.world(), &inst.expected)
                );
                for x in &inst.expected {
                    if !hearth_env::benchmark::edh::judge(copy.world(), std::slice::from_ref(x)) {
                        println!("   unmet {:?}", x);
                    }
                }
            }
            let e = per.entry(fam).or_default();
            e.1 += 1;
            if ok {
                e.0 += 1;
            } else {
                println!(
                    "FAIL {} fp{} k{} {} start {}: {}",
                    fam,
                    fp,
                    k,
                    inst.id,
                    inst.start,
                    err.map(|e| e.to_string())
                        .unwrap_or("solved the task but not the EDH changes".into())
                );
            }
        }
    }
    for (f, (s, n)) in &per {
        println!("{f:28} {s}/{n}");
    }
}
