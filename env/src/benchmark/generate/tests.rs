use super::*;
use crate::benchmark::edh::judge;
use std::collections::BTreeSet;

fn coffee() -> SplitConfig {
    SplitConfig {
        families: Some(vec!["Coffee".into()]),
        ..SplitConfig::default()
    }
}

#[test]
fn splits_are_disjoint_and_unseen_floorplans_never_in_train() {
    let train = split_floorplans(Split::Train);
    assert_eq!(train.len(), 96);
    assert_eq!(split_floorplans(Split::ValidSeen), train);
    assert_eq!(split_floorplans(Split::TestSeen), train);
    let unseen = split_floorplans(Split::ValidUnseen);
    assert_eq!(unseen, split_floorplans(Split::TestUnseen));
    assert_eq!(unseen.len(), 24);
    assert_eq!(&unseen[..6], &[25, 26, 27, 28, 29, 30]);
    assert_eq!(&unseen[18..], &[425, 426, 427, 428, 429, 430]);
    assert_eq!(&train[..2], &[1, 2]);
    assert_eq!(train[95], 424);
    let a: BTreeSet<u32> = train.iter().copied().collect();
    assert!(unseen.iter().all(|f| !a.contains(f)));
    let mut all: Vec<u32> = train.iter().chain(&unseen).copied().collect();
    all.sort_unstable();
    assert_eq!(all, scene::floorplan_ids());
}

#[test]
fn split_names_parse_and_unknown_names_list_the_allowed_ones() {
    for s in Split::ALL {
        assert_eq!(s.name().parse::<Split>(), Ok(s));
        assert_eq!(s.to_string(), s.name());
    }
    let e = "validation".parse::<Split>().unwrap_err();
    assert_eq!(e, SplitError("validation".into()));
    let msg = e.to_string();
    for s in Split::ALL {
        assert!(msg.contains(s.name()), "{msg}");
    }
    assert!("Train".parse::<Split>().is_err());
}

#[test]
fn unknown_families_and_floorplans_are_rejected() {
    assert_eq!(
        generate_game("x", 1, 0, "Fly To The Moon", Mode::Shortest).unwrap_err(),
        Rejection::Infeasible
    );
    assert!(matches!(
        generate_game("x", 31, 0, "Coffee", Mode::Shortest),
        Err(Rejection::Scene(_))
    ));
}

#[test]
fn infeasible_draws_are_skipped_and_not_counted_as_expert_attempts() {
    // Coffee needs a coffee machine: only kitchens have one. A slot's draws that
    // land in another room type are skipped before the expert plays.
    let cfg = coffee();
    let mut skipped = 0;
    for index in 0..4 {
        let slot = generate_slot(Split::ValidUnseen, 1, index, &cfg);
        assert_eq!(slot.family, "Coffee");
        let game = slot.game.as_ref().expect("a kitchen makes coffee");
        assert_eq!(
            scene::room_type_of(game.game.floorplan),
            Some(RoomType::Kitchen)
        );
        let last = slot.attempts.last().expect("attempts");
        assert_eq!(last.outcome, Ok(()));
        assert_eq!(last.floorplan, game.game.floorplan);
        for a in &slot.attempts {
            if scene::room_type_of(a.floorplan) != Some(RoomType::Kitchen) {
                assert_eq!(a.outcome, Err(Rejection::Infeasible), "slot {index}");
                assert!(!a.tried());
                skipped += 1;
            }
        }
    }
    assert!(
        skipped > 0,
        "three room types in four have no coffee machine"
    );
}

#[test]
fn slots_cycle_over_the_families_in_order() {
    let cfg = SplitConfig {
        families: Some(vec!["Coffee".into(), "Water Plant".into()]),
        ..SplitConfig::default()
    };
    let fams: Vec<String> = (0..4)
        .map(|i| generate_slot(Split::ValidSeen, 0, i, &cfg).family)
        .collect();
    assert_eq!(fams, ["Coffee", "Water Plant", "Coffee", "Water Plant"]);
    assert_eq!(SplitConfig::default().families().len(), 12);
}

#[test]
fn every_family_is_emitted_in_both_modes_and_replays_to_success() {
    for shortest in [true, false] {
        let cfg = SplitConfig {
            shortest,
            ..SplitConfig::default()
        };
        let out = generate_split_with(Split::ValidUnseen, 12, 11, &cfg, |_, _| {});
        let fams: BTreeSet<&str> = out.games.iter().map(|g| g.task.family.as_str()).collect();
        assert_eq!(fams.len(), 12, "shortest={shortest}: {fams:?}");
        assert_eq!(out.tatc.len(), 12);
        for g in &out.games {
            let (sim, _) = g.replay().unwrap();
            let task = Task::new(&g.task.family, &g.task.params).unwrap();
            assert!(task.is_satisfied(sim.world()), "{}", g.id);
        }
    }
}

#[test]
fn a_small_split_replays_exactly_and_its_edh_instances_are_sound() {
    let mut calls = vec![];
    let out = generate_split_with(Split::ValidUnseen, 12, 7, &coffee(), |d, n| {
        calls.push((d, n))
    });
    assert_eq!(out.games.len(), 12, "rejections {:?}", out.rejections);
    assert_eq!(calls.last(), Some(&(12, 12)));
    assert_eq!(out.tfd.len(), 12);
    let (tried, rejected) = out.rejections["Coffee"];
    assert_eq!(tried - rejected, 12);
    assert_eq!(out.tatc.len(), 12);
    let unseen: BTreeSet<u32> = split_floorplans(Split::ValidUnseen).into_iter().collect();
    let ids: BTreeSet<&str> = out.games.iter().map(|g| g.id.as_str()).collect();
    assert_eq!(ids.len(), 12);
    let mut rooms = BTreeSet::new();
    for g in &out.games {
        assert!(unseen.contains(&g.floorplan));
        rooms.insert(scene::room_type_of(g.floorplan));
        assert_eq!(g.task.family, "Coffee");
        let (sim, results) = g.replay().unwrap();
        let task = Task::new(&g.task.family, &g.task.params).unwrap();
        assert!(task.is_satisfied(sim.world()), "{}", g.id);
        assert!(!task.is_satisfied(Sim::new(g.floorplan, g.seed).unwrap().world()));
        assert_eq!(results.len(), g.actions.len());
        assert!(!g.dialog.is_empty());
        assert!(g.dialog.windows(2).all(|w| w[0].at <= w[1].at));
        assert!(g.dialog.iter().all(|u| u.at as usize <= g.actions.len()));
        assert!(g.commander.len() >= 2);
        assert_eq!(g.commander[0].at, 0);
        assert_eq!(g.commander.last().unwrap().at as usize, g.actions.len());
        assert!(g.commander.iter().all(|c| c.call == "ProgressCheck"));
        // Round trip through JSON.
        assert_eq!(&Game::from_json(&g.to_json()).unwrap(), g);
    }
    // Coffee needs a coffee machine: only kitchens give games, drawn among the
    // six unseen kitchens.
    assert_eq!(rooms, BTreeSet::from([Some(RoomType::Kitchen)]));
    let fps: BTreeSet<u32> = out.games.iter().map(|g| g.floorplan).collect();
    assert!(
        fps.len() >= 3 && fps.iter().all(|f| (25..=30).contains(f)),
        "{fps:?}"
    );
    assert!(!out.edh.is_empty());
    for e in &out.edh {
        let g = out.games.iter().find(|g| g.id == e.game).unwrap();
        let (_, results) = g.replay().unwrap();
        let mut sim = Sim::new(g.floorplan, g.seed).unwrap();
        for r in &results[..e.start as usize] {
            sim.step(r.action);
        }
        assert!(!e.expected.is_empty());
        assert!(
            !judge(sim.world(), &e.expected),
            "{} met at its start",
            e.id
        );
        for r in &results[e.start as usize..e.end as usize] {
            sim.step(r.action);
        }
        assert!(judge(sim.world(), &e.expected), "{} unmet at its end", e.id);
    }
}

#[test]
fn generation_is_deterministic_whatever_the_number_of_workers() {
    let with = |workers| SplitConfig {
        workers,
        ..coffee()
    };
    let a = generate_split_with(Split::TestUnseen, 3, 3, &with(1), |_, _| {});
    let b = generate_split_with(Split::TestUnseen, 3, 3, &with(3), |_, _| {});
    assert_eq!(a.games.len(), 3);
    let json = |o: &SplitOutput| o.games.iter().map(Game::to_json).collect::<Vec<_>>();
    assert_eq!(json(&a), json(&b));
    assert_eq!(a, b);
    // Slots are independent: slot 0 alone gives the split's first game.
    let slot0 = generate_slot(Split::TestUnseen, 3, 0, &coffee());
    assert_eq!(slot0.game.unwrap().game, a.games[0]);
    let slots = generate_slots(Split::TestUnseen, 3, 1, 2, &with(2));
    assert_eq!(slots.iter().map(|s| s.index).collect::<Vec<_>>(), [1, 2]);
    let c = generate_split_with(Split::TestSeen, 3, 3, &coffee(), |_, _| {});
    assert_ne!(json(&a), json(&c));
    let one = generate_game("g", 1, 5, "Coffee", Mode::HumanLike { seed: 2 });
    let two = generate_game("g", 1, 5, "Coffee", Mode::HumanLike { seed: 2 });
    assert_eq!(one, two);
}

#[test]
fn varied_dialogs_change_only_the_texts() {
    let with = |dialogs| SplitConfig {
        families: Some(vec![
            "Sandwich".into(),
            "Put All X On Y".into(),
            "Coffee".into(),
        ]),
        dialogs,
        ..SplitConfig::default()
    };
    let a = generate_slots(Split::ValidUnseen, 5, 0, 3, &with(Dialogs::Standard));
    let b = generate_slots(Split::ValidUnseen, 5, 0, 3, &with(Dialogs::Varied));
    let mut differ = 0;
    for (x, y) in a.iter().zip(&b) {
        assert_eq!(x.attempts, y.attempts);
        let (Some(x), Some(y)) = (&x.game, &y.game) else {
            panic!("slot {} gave no game", x.index)
        };
        assert_eq!(x.task, y.task);
        assert_eq!(x.game.actions, y.game.actions);
        assert_eq!(x.game.commander, y.game.commander);
        assert_eq!(x.game.final_state, y.game.final_state);
        assert_eq!(x.edh.len(), y.edh.len());
        differ += (x.game.dialog != y.game.dialog) as usize;
    }
    assert!(differ >= 2, "{differ} of 3 dialogs differ");
    assert_eq!("varied".parse::<Dialogs>(), Ok(Dialogs::Varied));
    let err = "fancy".parse::<Dialogs>().unwrap_err();
    assert!(err.contains("standard") && err.contains("varied"), "{err}");
}
