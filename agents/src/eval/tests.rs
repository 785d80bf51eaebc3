use super::*;
use hearth_env::benchmark::generate::{generate_slot, GeneratedGame, Split, SplitConfig};
use hearth_env::benchmark::tatc::TatcInstance;

fn games() -> Vec<GeneratedGame> {
    games_for(&["Coffee", "Water Plant", "N Slices Of X In Y"])
}

/// The EDH, TfD and TATC instances of one valid_unseen game per family.
pub(crate) fn instances_for(families: &[&str]) -> Vec<Instance> {
    instances(&games_for(families))
}

fn games_for(families: &[&str]) -> Vec<GeneratedGame> {
    families
        .iter()
        .flat_map(|fam| {
            let cfg = SplitConfig {
                families: Some(vec![fam.to_string()]),
                ..SplitConfig::default()
            };
            generate_slot(Split::ValidUnseen, 0, 0, &cfg).game
        })
        .enumerate()
        .map(|(i, mut g)| {
            // Distinct game ids, as in a dataset.
            let id = format!("g{i}");
            g.game.id = id.clone();
            for e in &mut g.edh {
                e.id = e.id.replacen(&e.game, &id, 1);
                e.game = id.clone();
            }
            g.tfd.game = id.clone();
            g.tfd.id = format!("{id}.tfd");
            g
        })
        .collect()
}

fn instances(gs: &[GeneratedGame]) -> Vec<Instance> {
    let mut out = Vec::new();
    for g in gs {
        for e in &g.edh {
            out.push(Instance::Edh(Box::new(e.clone()), Box::new(g.game.clone())));
        }
        out.push(Instance::Tfd(Box::new(g.tfd.clone())));
        out.push(Instance::Tatc(Box::new(TatcInstance::from_tfd(&g.tfd))));
    }
    out
}

#[test]
fn the_expert_finishes_half_done_plates() {
    // EDH segments of the plated families start with plates half filled in
    // the reference's order; the expert still completes every one.
    let gs = games_for(&["Sandwich", "Salad", "Breakfast"]);
    let inst: Vec<Instance> = instances(&gs)
        .into_iter()
        .filter(|i| matches!(i, Instance::Edh(..)))
        .collect();
    assert!(inst.len() >= 6, "{} EDH instances", inst.len());
    let recs = evaluate_many(&inst, 2, |_| ExpertAgent::new());
    for r in &recs {
        assert!(r.success, "{}: {r:?}", r.id);
        assert_eq!(r.end, End::Stop);
    }
}

#[test]
fn the_expert_solves_every_instance_and_stops() {
    let gs = games();
    assert_eq!(gs.len(), 3);
    let inst = instances(&gs);
    let recs = evaluate_many(&inst, 2, |_| ExpertAgent::new());
    assert_eq!(recs.len(), inst.len());
    for (r, i) in recs.iter().zip(&inst) {
        assert_eq!(r.id, i.id());
        assert!(r.success, "{}: {r:?}", r.id);
        if r.benchmark == "tatc" {
            assert_eq!(r.commander.as_deref(), Some("full"));
            assert!(r.utterances >= 1);
        } else {
            assert_eq!((r.commander.as_deref(), r.utterances), (None, 0));
        }
        assert_eq!(r.end, End::Stop);
        assert_eq!(r.gc, 1.0);
        assert!(r.path_len >= 1 && r.weight > 0.0 && r.weight <= 1.0);
        assert_eq!(
            r.steps, r.path_len,
            "every action counts, the final Stop too"
        );
    }
    // The shortest-path expert needs fewer actions than the human-like
    // reference on some TfD instance (its weight is still 1: L < L*).
    assert!(recs
        .iter()
        .any(|r| r.benchmark == "tfd" && r.path_len < r.ref_len && r.weight == 1.0));
}

#[test]
fn random_actions_fail_and_end_at_a_limit() {
    let inst = instances(&games());
    let recs = evaluate_many(&inst, 1, |k| RandomAgent::new(k as u64));
    for r in &recs {
        assert!(matches!(r.end, End::MaxFailures | End::MaxSteps), "{r:?}");
        assert_eq!(r.failures, r.failures_by_reason.values().sum::<u32>());
        if r.end == End::MaxFailures {
            assert_eq!(r.failures, 30);
        }
    }
    let solved = recs.iter().filter(|r| r.success).count();
    assert!(
        solved * 10 < recs.len(),
        "random solved {solved} of {}",
        recs.len()
    );
}

#[test]
fn records_do_not_depend_on_workers_and_crashes_are_failures() {
    let inst = instances(&games());
    let strip = |mut rs: Vec<EvalRecord>| {
        rs.iter_mut().for_each(|r| r.wall_ms = 0);
        rs
    };
    let a = strip(evaluate_many(&inst, 1, |k| RandomAgent::new(k as u64)));
    let b = strip(evaluate_many(&inst, 3, |k| RandomAgent::new(k as u64)));
    assert_eq!(a, b);

    struct Panics;
    impl EvalAgent for Panics {
        fn name(&self) -> String {
            "panics".into()
        }
        fn wants_frames(&self) -> bool {
            true
        }
        fn start(&mut self, _: &EpisodeStart<'_>) {}
        fn wants_semantic(&self) -> bool {
            true
        }
        fn act(&mut self, view: &View<'_>) -> Action {
            let f = view.frame.expect("a frame");
            assert_eq!(f.width, FRAME_SIZE);
            assert_eq!(
                view.semantic.map(|s| s.len()),
                Some(FRAME_SIZE * FRAME_SIZE)
            );
            panic!("agent bug")
        }
    }
    let r = evaluate(&inst[0], &mut Panics);
    assert_eq!(r.end, End::Crashed);
    assert!(!r.success && r.error.as_deref() == Some("panic: agent bug"));
    assert!(r.result().crashed && r.result().gc() == 0.0);
    // A broken instance crashes too, and says why.
    let Instance::Tfd(t) = &inst[inst.len() - 2] else {
        panic!("tfd expected")
    };
    let mut bad = (**t).clone();
    bad.task.family = "Fly".into();
    let r = evaluate(&Instance::Tfd(Box::new(bad)), &mut ExpertAgent::new());
    assert_eq!(r.end, End::Crashed);
    assert!(r.error.unwrap().contains("Fly"));
}
