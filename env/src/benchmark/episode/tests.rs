use super::*;
use crate::benchmark::generate::{generate_game, GeneratedGame};
use crate::expert::Mode;

fn game() -> GeneratedGame {
    // A kitchen coffee game with several EDH instances.
    (0..20)
        .find_map(|seed| {
            generate_game("g", 2, seed, "Coffee", Mode::Shortest)
                .ok()
                .filter(|g| g.edh.len() >= 2)
        })
        .expect("a coffee game with two EDH segments")
}

fn replay_into(ep: &mut Episode, g: &Game, from: usize, to: usize) {
    for a in &g.actions[from..to] {
        ep.step(Sim::decode_action(a.action as i64, a.x, a.y).unwrap());
    }
}

#[test]
fn the_reference_segment_solves_its_edh_instance_and_scores_one() {
    let g = game();
    for inst in &g.edh {
        let (mut ep, history) = Episode::edh(inst, &g.game).unwrap();
        assert_eq!(history.len(), inst.start as usize);
        assert_eq!((ep.sim().steps(), ep.sim().failures()), (0, 0));
        assert!(!ep.success(), "{} solved before it starts", inst.id);
        let (sat, total) = ep.conditions();
        assert!(sat < total, "{}: {sat} of {total}", inst.id);
        assert_eq!((sat, total), inst.expected_init);
        replay_into(&mut ep, &g.game, inst.start as usize, inst.end as usize);
        assert!(ep.success(), "{}", inst.id);
        let r = ep.result();
        assert_eq!((r.final_sat, r.final_total), (total, total));
        assert_eq!(r.path_len, inst.ref_len());
        assert_eq!((r.gc(), r.weight()), (1.0, 1.0));
        assert!(r.succeeded());
    }
}

#[test]
fn doing_nothing_fails_and_a_detour_lowers_the_weight() {
    let g = game();
    let inst = &g.edh[0];
    let (mut ep, _) = Episode::edh(inst, &g.game).unwrap();
    ep.step(Action::motion(ActionKind::Stop));
    let r = ep.result();
    assert!(ep.done() && !r.succeeded());
    assert_eq!((r.gc(), r.path_len), (0.0, 0));
    // Turning around twice, then the reference: success at a lower weight.
    let (mut ep, _) = Episode::edh(inst, &g.game).unwrap();
    for _ in 0..4 {
        ep.step(Action::motion(ActionKind::TurnLeft));
    }
    replay_into(&mut ep, &g.game, inst.start as usize, inst.end as usize);
    let r = ep.result();
    assert!(r.succeeded());
    let l = inst.ref_len();
    assert_eq!(r.path_len, l + 4);
    assert_eq!(r.weight(), l as f64 / (l + 4) as f64);
}

#[test]
fn tfd_and_tatc_episodes_count_the_task_goal_conditions() {
    let g = game();
    let tatc = TatcInstance::from_tfd(&g.tfd);
    for mut ep in [Episode::tfd(&g.tfd).unwrap(), Episode::tatc(&tatc).unwrap()] {
        assert_eq!(ep.initial_conditions(), g.tfd.init_gc);
        assert!(!ep.success());
        replay_into(&mut ep, &g.game, 0, g.game.actions.len());
        assert!(ep.success());
        let r = ep.result();
        assert_eq!((r.final_sat, r.final_total), g.tfd.final_gc);
        assert_eq!(r.path_len, g.tfd.ref_len);
        assert!(r.succeeded() && r.gc() == 1.0);
    }
}

#[test]
fn a_mismatched_or_damaged_history_is_refused() {
    let g = game();
    let mut other = g.game.clone();
    other.id = "other".into();
    assert!(matches!(
        Episode::edh(&g.edh[1], &other),
        Err(EpisodeError::WrongGame { .. })
    ));
    let mut bad = g.game.clone();
    let i = (0..g.edh[1].start as usize)
        .find(|&i| bad.actions[i].success)
        .unwrap();
    bad.actions[i].success = false;
    let err = Episode::edh(&g.edh[1], &bad).unwrap_err();
    assert!(matches!(err, EpisodeError::History(..)), "{err}");
    let mut spec = g.tfd.clone();
    spec.task.family = "Fly".into();
    assert!(matches!(Episode::tfd(&spec), Err(EpisodeError::Task(..))));
}
