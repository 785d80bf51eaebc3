use super::ahead::Ahead;
use super::*;
use crate::benchmark::generate::{generate_game, GeneratedGame};
use crate::benchmark::tatc::TatcInstance;
use crate::dialog::Speaker;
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

fn edh(g: &GeneratedGame, k: usize) -> Instance {
    Instance::Edh(Box::new(g.edh[k].clone()), Box::new(g.game.clone()))
}

fn recorded(g: &GeneratedGame, from: usize, to: usize) -> Vec<Action> {
    g.game.actions[from..to]
        .iter()
        .map(|a| Sim::decode_action(a.action as i64, a.x, a.y).unwrap())
        .collect()
}

fn play(ep: &mut Episode, actions: &[Action]) -> f64 {
    actions.iter().map(|a| ep.step(*a).unwrap().reward).sum()
}

fn coffee(fp: u32) -> ResetSpec {
    ResetSpec {
        floorplan: Some(fp),
        task: Some(("Coffee".into(), vec![])),
        dialog: None,
    }
}

#[test]
fn the_reference_segment_solves_its_edh_instance_with_full_progress() {
    let g = game();
    for (k, inst) in g.edh.iter().enumerate() {
        let (mut ep, history) =
            Episode::of_instance(EnvConfig::evaluation(false), &edh(&g, k), false).unwrap();
        assert_eq!(history.results.len(), inst.start as usize);
        assert!(history.frames.is_empty());
        assert_eq!((ep.sim().steps(), ep.sim().failures()), (0, 0));
        assert!(!ep.success(), "{} solved before it starts", inst.id);
        let (sat, total) = ep.initial_conditions();
        assert!(sat < total, "{}: {sat} of {total}", inst.id);
        assert_eq!((sat, total), inst.expected_init);
        let total_reward = play(
            &mut ep,
            &recorded(&g, inst.start as usize, inst.end as usize),
        );
        assert!(ep.success(), "{}", inst.id);
        assert!((total_reward - 1.0).abs() < 1e-9, "{total_reward}");
        // TEACh's evaluation ends only at Stop or a limit.
        assert!(!ep.is_over());
        let r = ep.result();
        assert_eq!((r.final_sat, r.final_total), (total, total));
        assert_eq!(r.path_len, inst.ref_len());
        assert_eq!((r.gc(), r.weight()), (1.0, 1.0));
        assert!(r.succeeded());
        assert_eq!(ep.instance(), Some((Benchmark::Edh, inst.id.as_str())));
    }
}

#[test]
fn path_length_counts_stop_and_failed_actions_but_not_text() {
    let g = game();
    let inst = &g.edh[0];
    let cfg = EnvConfig::evaluation(false);
    let (mut ep, _) = Episode::of_instance(cfg.clone(), &edh(&g, 0), false).unwrap();
    let out = ep.step(Action::motion(ActionKind::Stop)).unwrap();
    assert!(out.terminated && !out.truncated && ep.is_over());
    let r = ep.result();
    assert!(!r.succeeded());
    assert_eq!((r.gc(), r.path_len), (0.0, 1), "a Stop counts");
    assert!(matches!(
        ep.step(Action::motion(ActionKind::Forward)),
        Err(EpisodeError::Finished(_))
    ));
    assert_eq!(ep.path_len(), 1, "a refused step is no action");
    // Turning around, a Text, a failed pickup, the reference, then Stop.
    let (mut ep, _) = Episode::of_instance(cfg, &edh(&g, 0), false).unwrap();
    for _ in 0..4 {
        ep.step(Action::motion(ActionKind::TurnLeft)).unwrap();
    }
    ep.step(Action::motion(ActionKind::Text)).unwrap();
    let failed = ep.step(Action::at(ActionKind::Pickup, 0.0, 0.0)).unwrap();
    assert!(!failed.result.success);
    play(
        &mut ep,
        &recorded(&g, inst.start as usize, inst.end as usize),
    );
    ep.step(Action::motion(ActionKind::Stop)).unwrap();
    let r = ep.result();
    assert!(r.succeeded());
    let l = inst.ref_len();
    assert_eq!(r.path_len, l + 6);
    assert_eq!(ep.sim().steps(), l + 7, "the Text is a simulator step");
    assert_eq!(r.weight(), l as f64 / (l + 6) as f64);
}

#[test]
fn tfd_and_tatc_episodes_count_the_task_goal_conditions() {
    let g = game();
    let tatc = TatcInstance::from_tfd(&g.tfd);
    let insts = [
        Instance::Tfd(Box::new(g.tfd.clone())),
        Instance::Tatc(Box::new(tatc)),
    ];
    for inst in &insts {
        let (mut ep, h) = Episode::of_instance(EnvConfig::evaluation(false), inst, true).unwrap();
        assert!(h.results.is_empty() && h.frames.is_empty());
        assert_eq!(ep.initial_conditions(), g.tfd.init_gc);
        assert_eq!(ep.dialog(), inst.dialog());
        assert!(!ep.success());
        play(&mut ep, &recorded(&g, 0, g.game.actions.len()));
        assert!(ep.success());
        let r = ep.result();
        assert_eq!((r.final_sat, r.final_total), g.tfd.final_gc);
        assert_eq!((r.path_len, r.ref_len), (g.tfd.ref_len, g.tfd.ref_len));
        assert!(r.succeeded() && r.gc() == 1.0);
    }
    assert!(insts[1].dialog().is_empty());
}

#[test]
fn a_mismatched_or_damaged_history_is_refused() {
    let g = game();
    let cfg = EnvConfig::evaluation(false);
    let mut other = g.game.clone();
    other.id = "other".into();
    let wrong = Instance::Edh(Box::new(g.edh[1].clone()), Box::new(other));
    assert!(matches!(
        Episode::of_instance(cfg.clone(), &wrong, false),
        Err(EpisodeError::WrongGame { .. })
    ));
    let mut bad = g.game.clone();
    let i = (0..g.edh[1].start as usize)
        .find(|&i| bad.actions[i].success)
        .unwrap();
    bad.actions[i].success = false;
    let damaged = Instance::Edh(Box::new(g.edh[1].clone()), Box::new(bad));
    let err = Episode::of_instance(cfg.clone(), &damaged, false).unwrap_err();
    assert!(matches!(err, EpisodeError::History(..)), "{err}");
    assert!(err.to_string().contains(&format!("action {i} ")), "{err}");
    let mut spec = g.tfd.clone();
    spec.task.family = "Fly".into();
    let err = Episode::of_instance(cfg, &Instance::Tfd(Box::new(spec)), false).unwrap_err();
    assert!(matches!(err, EpisodeError::Task(..)) && err.to_string().contains("Fly"));
}

#[test]
fn edh_history_frames_are_what_the_follower_saw() {
    let g = game();
    let inst = &g.edh[1];
    let cfg = EnvConfig {
        width: 24,
        height: 16,
        ..EnvConfig::household()
    };
    let (ep, h) = Episode::of_instance(cfg, &edh(&g, 1), true).unwrap();
    assert_eq!(h.frames.len(), inst.start as usize);
    let mut sim = Sim::new(g.game.floorplan, g.game.seed).unwrap();
    for (k, a) in recorded(&g, 0, inst.start as usize).into_iter().enumerate() {
        assert_eq!(h.frames[k], sim.render(24, 16).unwrap(), "frame {k}");
        sim.step(a);
    }
    assert_eq!(sim.world().to_bytes(), ep.world().to_bytes());
    let records = h.records(ep.world());
    assert_eq!(records.len(), inst.start as usize);
    assert!(records
        .iter()
        .zip(&h.results)
        .all(|(r, s)| r.success == s.success));
    let o = ep.observe();
    assert_eq!(o.rgb, ep.sim().render(24, 16).unwrap().rgb);
}

#[test]
fn household_rewards_sum_to_progress_and_success_terminates() {
    let g = game();
    let cfg = EnvConfig {
        dialog: false,
        ..EnvConfig::household()
    };
    let spec = ResetSpec {
        floorplan: Some(g.game.floorplan),
        task: Some((g.game.task.family.clone(), g.game.task.params.clone())),
        dialog: Some(vec![Utterance {
            speaker: Speaker::Commander,
            text: "coffee please".into(),
            at: 0,
        }]),
    };
    let mut ep = Episode::new(cfg, g.game.seed, spec).unwrap();
    assert_eq!(
        ep.world().to_bytes(),
        Sim::new(g.game.floorplan, g.game.seed)
            .unwrap()
            .world()
            .to_bytes()
    );
    assert_eq!(ep.dialog()[0].text, "coffee please");
    assert!(!ep.dialog_generated());
    assert_eq!(ep.goal().family(), "Coffee");
    let mut total = 0.0;
    let mut end = None;
    for (k, a) in recorded(&g, 0, g.game.actions.len())
        .into_iter()
        .enumerate()
    {
        let out = ep.step(a).unwrap();
        total += out.reward;
        assert!((total - ep.progress()).abs() < 1e-9);
        if out.terminated {
            end = Some(k);
            break;
        }
    }
    assert_eq!(
        end,
        Some(g.game.actions.len() - 1),
        "success on the last action"
    );
    assert!(ep.success() && !ep.truncated());
    assert!((total - 1.0).abs() < 1e-9);
    assert_eq!(ep.result().path_len, g.tfd.ref_len);
}

#[test]
fn the_step_limit_truncates_and_stop_or_failures_terminate() {
    let cfg = EnvConfig {
        max_steps: 3,
        dialog: false,
        ..EnvConfig::household()
    };
    let mut ep = Episode::new(cfg.clone(), 4, coffee(1)).unwrap();
    for k in 0..3 {
        let out = ep.step(Action::motion(ActionKind::TurnLeft)).unwrap();
        assert_eq!((out.terminated, out.truncated), (false, k == 2));
    }
    assert!(ep.is_over() && ep.truncated());
    ep.reset(4, coffee(1)).unwrap();
    assert!(!ep.is_over() && ep.sim().steps() == 0 && ep.last().is_none());
    // Thirty failures terminate (looking up is refused past the pitch limit).
    let cfg = EnvConfig {
        dialog: false,
        ..EnvConfig::household()
    };
    let mut ep = Episode::new(cfg, 4, coffee(1)).unwrap();
    let mut n = 0;
    while !ep.is_over() {
        ep.step(Action::motion(ActionKind::LookUp)).unwrap();
        n += 1;
    }
    assert!(ep.terminated() && ep.sim().failures() == MAX_FAILURES);
    assert_eq!(ep.path_len(), n);
    assert!(matches!(
        ep.step(Action::motion(ActionKind::Stop)),
        Err(EpisodeError::Finished(_))
    ));
}

#[test]
fn starts_are_deterministic_and_bad_specs_name_the_problem() {
    let cfg = EnvConfig {
        dialog: false,
        floorplans: vec![1, 2, 201, 301],
        ..EnvConfig::household()
    };
    let a = Episode::new(cfg.clone(), 11, ResetSpec::default()).unwrap();
    let b = Episode::new(cfg.clone(), 11, ResetSpec::default()).unwrap();
    assert_eq!(a.world().to_bytes(), b.world().to_bytes());
    assert_eq!(a.goal(), b.goal());
    assert_eq!(a.observe(), b.observe());
    assert!(cfg.floorplans.contains(&a.world().floorplan));
    let bad = |spec: ResetSpec| Episode::new(cfg.clone(), 11, spec).unwrap_err().to_string();
    assert!(bad(ResetSpec {
        floorplan: Some(99),
        ..ResetSpec::default()
    })
    .contains("unknown floorplan 99"));
    assert!(bad(ResetSpec {
        task: Some(("Fly".into(), vec![])),
        ..ResetSpec::default()
    })
    .contains("Fly"));
    assert!(bad(ResetSpec {
        floorplan: Some(301),
        task: Some(("Coffee".into(), vec![])),
        ..ResetSpec::default()
    })
    .contains("not feasible in floorplan 301"));
    let mut pickup = EnvConfig::pickup();
    pickup.floorplans = vec![1];
    assert!(Episode::new(pickup, 0, coffee(1))
        .unwrap_err()
        .to_string()
        .contains("takes no task"));
    let bad_cfg = EnvConfig {
        width: 0,
        ..EnvConfig::household()
    };
    assert!(matches!(
        Episode::new(bad_cfg, 0, ResetSpec::default()),
        Err(EpisodeError::Config(ConfigError::Resolution(0, 300)))
    ));
}

#[test]
fn a_pickup_episode_starts_facing_its_object_and_pays_one_for_holding() {
    let mut cfg = EnvConfig::pickup();
    cfg.floorplans = vec![1, 2];
    cfg.slots = 4;
    let mut ep = Episode::new(cfg, 3, ResetSpec::default()).unwrap();
    let Goal::Pickup(kind) = ep.goal().clone() else {
        panic!("a pickup goal")
    };
    assert_eq!(ep.goal().params(), vec![kind.name().to_string()]);
    assert_eq!(ep.dialog()[0].text, format!("Pick up the {}.", kind.name()));
    assert!(ep.dialog_generated());
    assert_eq!(ep.sim().steps(), 0);
    assert_eq!(ep.initial_conditions(), (0, 1));
    // The first slot with a plausible Pickup takes it.
    let slot = ep
        .slots()
        .iter()
        .position(|s| s.mask & 1 != 0)
        .expect("a pickupable slot");
    let flat = ep.decode_flat((FLAT_FIXED + 8 * slot) as i64).unwrap();
    assert_eq!(flat.kind, ActionKind::Pickup);
    assert!(ep.flat_mask()[FLAT_FIXED + 8 * slot]);
    assert_eq!(ep.flat_mask().len(), ep.config().flat_actions());
    let out = ep.step(flat).unwrap();
    assert!(out.result.success && out.terminated && out.reward == 1.0);
    assert!(ep.success() && ep.result().succeeded());
    assert_eq!(ep.decode_flat(ep.config().flat_actions() as i64), None);
    assert_eq!(ep.decode_flat(-1), None);
}

#[test]
fn a_state_round_trip_continues_identically() {
    let g = game();
    let cfg = EnvConfig {
        obs: ObsKeys::from_names(&["rgb", "semantic", "pose"]).unwrap(),
        width: 32,
        height: 32,
        slots: 2,
        ..EnvConfig::household()
    };
    let (mut a, _) = Episode::of_instance(cfg.clone(), &edh(&g, 1), false).unwrap();
    let acts = recorded(&g, g.edh[1].start as usize, g.edh[1].end as usize);
    let half = acts.len() / 2;
    play(&mut a, &acts[..half]);
    let json = serde_json::to_string(&a.state()).unwrap();
    let mut b = Episode::from_state(cfg, serde_json::from_str(&json).unwrap()).unwrap();
    assert_eq!(b.goal(), a.goal());
    assert_eq!(b.instance(), a.instance());
    assert_eq!(b.slots(), a.slots());
    assert_eq!(b.observe(), a.observe());
    for x in &acts[half..] {
        let (ra, rb) = (a.step(*x).unwrap(), b.step(*x).unwrap());
        assert_eq!(ra.reward, rb.reward);
        assert_eq!(ra.result, rb.result);
    }
    assert_eq!(a.result(), b.result());
    assert!(b.success());
}

#[test]
fn observations_follow_the_keys_and_the_semantic_image_maps_classes() {
    let cfg = EnvConfig {
        obs: ObsKeys::from_names(&["depth", "instance", "semantic"]).unwrap(),
        width: 20,
        height: 10,
        dialog: false,
        ..EnvConfig::household()
    };
    let ep = Episode::new(cfg, 2, coffee(2)).unwrap();
    let o = ep.observe();
    assert!(o.rgb.is_empty());
    assert_eq!(
        (o.depth.len(), o.instance.len(), o.semantic.len()),
        (200, 200, 200)
    );
    assert!(o.depth.iter().all(|d| (0.0..=MAX_DEPTH).contains(d)));
    for (s, i) in o.semantic.iter().zip(&o.instance) {
        match crate::world::ObjectId::from_instance(*i as u32) {
            Some(id) => assert_eq!(*s, i32::from(ep.world().obj(id).kind.id()) + 1),
            None => assert_eq!(*s, 0),
        }
    }
    assert!(o.semantic.iter().any(|&s| s > 0));
}

#[test]
fn a_batch_equals_its_episodes_stepped_alone_whatever_the_threads() {
    let cfg = EnvConfig {
        width: 16,
        height: 16,
        dialog: false,
        floorplans: vec![1, 201],
        slots: 1,
        ..EnvConfig::household()
    };
    let run = |threads: usize| {
        let mut b = Batch::new(cfg.clone(), 3, threads).unwrap();
        let spec = ResetSpec::default();
        let mut out = Vec::new();
        let resets: Vec<_> = (0..3).map(|k| Some(Job::Reset(k))).collect();
        out.push(b.run(&resets, &spec));
        for t in 0..4 {
            let jobs: Vec<_> = (0..3)
                .map(|k| match (k + t) % 3 {
                    0 => Some(Job::Step(Action::motion(ActionKind::TurnLeft))),
                    1 => Some(Job::Flat(17)),
                    _ => None,
                })
                .collect();
            out.push(b.run(&jobs, &spec));
        }
        // A reset in the middle of a round of steps (it is taken first).
        let mixed = [
            Some(Job::Step(Action::motion(ActionKind::Forward))),
            Some(Job::Reset(9)),
            Some(Job::Flat(3)),
        ];
        out.push(b.run(&mixed, &spec));
        let obs: Vec<Vec<Option<Observation>>> = out
            .into_iter()
            .map(|r| r.into_iter().map(|o| o.map(|o| o.unwrap().obs)).collect())
            .collect();
        (obs, b.threads())
    };
    let (one, t1) = run(1);
    let (three, t3) = run(3);
    assert_eq!((t1, t3), (1, 3));
    assert_eq!(one, three);
    assert!(one[1].iter().filter(|o| o.is_none()).count() == 1);
    let alone = Episode::new(cfg.clone(), 9, ResetSpec::default()).unwrap();
    assert_eq!(one[5][1].as_ref(), Some(&alone.observe()));
    assert!(Batch::new(cfg, 0, 1).is_err());
}

#[test]
fn a_same_step_autoreset_job_steps_then_starts_again_on_its_thread() {
    let cfg = EnvConfig {
        width: 12,
        height: 12,
        dialog: false,
        floorplans: vec![1, 201],
        ..EnvConfig::household()
    };
    let stop = Action::motion(ActionKind::Stop);
    let turn = Action::motion(ActionKind::TurnLeft);
    for threads in [1, 2] {
        let mut b = Batch::new(cfg.clone(), 2, threads).unwrap();
        let spec = ResetSpec::default();
        b.run(&[Some(Job::Reset(4)), Some(Job::Reset(5))], &spec);
        let before = b.map(|e| (e.observe(), Numbers::of(e)));
        let out = b.run(
            &[Some(Job::StepReset(stop, 9)), Some(Job::StepReset(turn, 9))],
            &spec,
        );
        let (a, t) = (
            out[0].clone().unwrap().unwrap(),
            out[1].clone().unwrap().unwrap(),
        );
        // Env 0 ended with Stop: its last rows are the ended episode, its rows the new one.
        assert!(a.terminated && a.reward == 0.0);
        let (last_obs, last_num) = a.last.clone().unwrap();
        assert_eq!(last_obs, before[0].0);
        assert_eq!((last_num.steps, last_num.action), (1, 0));
        let fresh = Episode::new(cfg.clone(), 9, ResetSpec::default()).unwrap();
        assert_eq!(a.obs, fresh.observe());
        assert_eq!(a.numbers, Numbers::of(&fresh));
        assert_eq!(
            b.with(0, |e| e.world().to_bytes()),
            Some(fresh.world().to_bytes())
        );
        // Env 1 did not end: stepped only.
        assert!(!t.terminated && t.last.is_none() && t.numbers.steps == 1);
        assert_eq!(b.with(2, |e| e.sim().steps()), None);
    }
}

#[test]
fn cached_goal_conditions_equal_a_fresh_check_after_every_step() {
    // Goals are re-judged only after successful interactions; random play (half
    // of it interactions) and a whole recorded game must agree with a fresh check.
    use rand::{Rng, SeedableRng};
    let g = game();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
    for k in 0..g.edh.len() {
        let (mut ep, _) =
            Episode::of_instance(EnvConfig::evaluation(false), &edh(&g, k), false).unwrap();
        for _ in 0..150 {
            if ep.is_over() {
                break;
            }
            let id = if rng.random_bool(0.5) {
                rng.random_range(9..17)
            } else {
                rng.random_range(1..9)
            };
            let a = Sim::decode_action(id, rng.random_range(0.2..0.8), rng.random_range(0.3..0.9))
                .unwrap();
            ep.step(a).unwrap();
            let fresh = ep.goal().judge(ep.sim().world());
            assert_eq!((ep.goal_conditions(), ep.success()), fresh);
        }
    }
    let (mut ep, _) = Episode::of_instance(
        EnvConfig::evaluation(false),
        &Instance::Tfd(Box::new(g.tfd.clone())),
        false,
    )
    .unwrap();
    for a in recorded(&g, 0, g.game.actions.len()) {
        ep.step(a).unwrap();
        assert_eq!(
            (ep.goal_conditions(), ep.success()),
            ep.goal().judge(ep.sim().world())
        );
    }
    assert!(ep.success());
}

#[test]
fn a_drawn_episode_is_solvable_and_the_same_with_or_without_the_dialog() {
    use crate::benchmark::generate::{mix, play_task};
    use crate::benchmark::solve::plan_task;
    let cfg = |dialog| EnvConfig {
        width: 16,
        height: 16,
        dialog,
        ..EnvConfig::default()
    };
    let (mut same_text, mut played) = (0, 0);
    for seed in 0..24 {
        let on = Episode::new(cfg(true), seed, ResetSpec::default()).unwrap();
        let off = Episode::new(cfg(false), seed, ResetSpec::default()).unwrap();
        let Goal::Task(task) = on.goal() else {
            panic!("a household episode has a task")
        };
        assert_eq!(on.goal(), off.goal(), "seed {seed}");
        assert_eq!(on.world().floorplan, off.world().floorplan, "seed {seed}");
        assert_eq!(on.sim().world(), off.sim().world(), "seed {seed}");
        assert!(on.dialog_generated(), "seed {seed}");
        assert!(!off.dialog_generated());
        assert_eq!(off.dialog().len(), 1);
        assert_eq!(off.dialog()[0].text, task.description());
        let initial = Sim::new(on.world().floorplan, seed).unwrap();
        assert!(plan_task(task, initial.world()).is_some(), "seed {seed}");
        assert!(on.dialog().len() > 2, "seed {seed}");
        // The texts are those of the human-like game of the same task whenever
        // its commander's turns fall the same way (most seeds).
        if let Ok(g) = play_task(
            "x",
            on.world().floorplan,
            seed,
            task.clone(),
            Mode::HumanLike { seed: mix(seed) },
        ) {
            played += 1;
            let texts = |d: &[Utterance]| {
                d.iter()
                    .map(|u| (u.speaker, u.text.clone()))
                    .collect::<Vec<_>>()
            };
            same_text += usize::from(texts(on.dialog()) == texts(&g.game.dialog));
        }
    }
    assert!(played >= 20, "{played}");
    assert!(same_text * 10 >= played * 8, "{same_text} of {played}");
}

#[test]
fn starts_built_ahead_are_the_starts_a_reset_makes() {
    let cfg = EnvConfig {
        width: 12,
        height: 12,
        floorplans: vec![1, 201, 301],
        ..EnvConfig::household()
    };
    let stop = Action::motion(ActionKind::Stop);
    let turn = Action::motion(ActionKind::TurnLeft);
    let spec = ResetSpec::default();
    // Rounds of resets, steps and same-step autoresets; with `ahead`, every round
    // names each episode's next seed first. Returns the observations, numbers and
    // dialogs of every round, and how many starts were found built ahead.
    let run = |threads: usize, ahead: bool| {
        let mut b = Batch::new(cfg.clone(), 3, threads).unwrap();
        let next = |k: u64, round: u64| 100 * k + round;
        let mut out = Vec::new();
        let mut found = 0;
        for round in 0..6u64 {
            if ahead {
                b.prepare(&[Some(next(0, round)), Some(next(1, round)), None]);
                // Give the worker time to build them (the results must not depend
                // on whether it did).
                let t = std::time::Instant::now();
                while threads > 1
                    && b.prepared() < 2
                    && t.elapsed() < std::time::Duration::from_secs(5)
                {
                    std::thread::sleep(std::time::Duration::from_millis(1));
                }
                found += b.prepared();
            }
            let jobs = [
                Some(Job::Reset(next(0, round))),
                Some(Job::StepReset(
                    if round % 2 == 0 { stop } else { turn },
                    next(1, round),
                )),
                Some(Job::Reset(next(2, round))),
            ];
            for r in b.run(&jobs, &spec) {
                let o = r.expect("a job per episode").unwrap();
                out.push((o.obs, o.numbers, o.terminated));
            }
            out.extend(b.map(|e| (e.observe(), Numbers::of(e), e.dialog().len() > 1)));
        }
        (out, found)
    };
    let (alone, _) = run(1, false);
    let (one, found1) = run(1, true);
    let (two, found2) = run(2, true);
    assert_eq!(alone, one);
    assert_eq!(alone, two);
    assert_eq!(found1, 0, "one thread builds nothing ahead");
    assert_eq!(found2, 12, "two starts built ahead per round");
    // The first round's resets are the episodes made alone.
    let e = Episode::new(cfg.clone(), 0, ResetSpec::default()).unwrap();
    assert_eq!(alone[0].0, e.observe());
}

#[test]
fn without_solvable_only_the_first_drawn_task_is_played() {
    use crate::benchmark::solve::plan_task;
    let cfg = |dialog, solvable_only| EnvConfig {
        width: 16,
        height: 16,
        dialog,
        solvable_only,
        ..EnvConfig::default()
    };
    // Seeds 43 and 49 draw a task first that the expert cannot solve.
    for seed in [43, 49, 50] {
        let loose = Episode::new(cfg(false, false), seed, ResetSpec::default()).unwrap();
        let talk = Episode::new(cfg(true, false), seed, ResetSpec::default()).unwrap();
        let strict = Episode::new(cfg(false, true), seed, ResetSpec::default()).unwrap();
        assert_eq!(loose.goal(), talk.goal(), "seed {seed}");
        let Goal::Task(task) = loose.goal() else {
            panic!("a household episode has a task")
        };
        let initial = Sim::new(loose.world().floorplan, seed).unwrap();
        let solvable = plan_task(task, initial.world()).is_some();
        assert_eq!(solvable, seed == 50, "seed {seed}");
        // A dialog needs a solution: without one it is the task statement.
        assert_eq!(talk.dialog_generated(), solvable);
        assert_eq!(loose.goal() == strict.goal(), solvable, "seed {seed}");
    }
}

#[test]
fn a_single_env_takes_the_starts_built_ahead_for_its_seeds() {
    let cfg = EnvConfig {
        width: 12,
        height: 12,
        floorplans: vec![1, 201, 301],
        ..EnvConfig::household()
    };
    let made = |e: &Episode| (e.observe(), Numbers::of(e), e.dialog().to_vec());
    let alone = |seed: u64| made(&Episode::new(cfg.clone(), seed, ResetSpec::default()).unwrap());
    let wait_built = |a: &Ahead, seeds: &[u64]| {
        let t = std::time::Instant::now();
        while !seeds.iter().all(|s| a.built().contains(s))
            && t.elapsed() < std::time::Duration::from_secs(20)
        {
            std::thread::sleep(std::time::Duration::from_millis(1));
        }
        seeds.iter().all(|s| a.built().contains(s))
    };
    let mut a = Ahead::new(cfg.clone());
    assert!(a.take(7).is_none(), "nothing was prepared");
    a.prepare(&[10, 11, 12]);
    assert_eq!(a.prepared(), vec![10, 11, 12]);
    assert!(wait_built(&a, &[10, 11]), "the worker builds in order");
    let e = a.take(10).expect("built").unwrap();
    assert_eq!(made(&e), alone(10));
    // Naming other seeds gives up the starts not named again.
    a.prepare(&[12, 13]);
    assert_eq!(a.prepared(), vec![12, 13]);
    assert!(wait_built(&a, &[12, 13]));
    // Taking a later seed gives up the earlier ones.
    let e = a.take(13).expect("built").unwrap();
    assert_eq!(made(&e), alone(13));
    assert!(a.prepared().is_empty());
    // Taken at once: built by the caller when not begun, or waited for while the
    // worker builds it (the caller building the next queued start meanwhile);
    // either way what is handed out is the start a reset makes.
    for round in 0..4u64 {
        let seeds = [100 + 3 * round, 101 + 3 * round, 102 + 3 * round];
        a.prepare(&seeds);
        if round % 2 == 1 {
            std::thread::sleep(std::time::Duration::from_millis(1));
        }
        for s in seeds {
            let e = a.take(s).expect("prepared").unwrap();
            assert_eq!(made(&e), alone(s), "seed {s}");
        }
    }
    assert!(a.take(100).is_none(), "taken once");
    // Options of other kinds work the same (a Pickup start).
    let pickup = EnvConfig {
        width: 12,
        height: 12,
        ..EnvConfig::pickup()
    };
    let mut p = Ahead::new(pickup.clone());
    p.prepare(&[5]);
    let e = p.take(5).expect("prepared").unwrap();
    let want = Episode::new(pickup, 5, ResetSpec::default()).unwrap();
    assert_eq!(made(&e), made(&want));
}

#[test]
fn a_start_solved_before_is_the_start_solved_afresh() {
    // The solver's verdicts are kept per (floorplan, seed, task): a reset repeated,
    // or made after a dialog-free one, is the start the solver gives afresh.
    let cfg = EnvConfig {
        width: 12,
        height: 12,
        floorplans: vec![1, 2, 201],
        ..EnvConfig::household()
    };
    let quiet = EnvConfig {
        dialog: false,
        ..cfg.clone()
    };
    for seed in 300..306u64 {
        let q = Episode::new(quiet.clone(), seed, ResetSpec::default()).unwrap();
        let a = Episode::new(cfg.clone(), seed, ResetSpec::default()).unwrap();
        let b = Episode::new(cfg.clone(), seed, ResetSpec::default()).unwrap();
        assert_eq!(q.goal(), a.goal());
        assert_eq!(
            (a.goal(), a.dialog(), a.observe()),
            (b.goal(), b.dialog(), b.observe())
        );
        let Goal::Task(t) = a.goal() else {
            panic!("a Household goal is a task")
        };
        let initial = Sim::new(a.world().floorplan, seed).unwrap();
        let fresh = crate::benchmark::generate::plan_dialog(t, initial.world(), seed);
        assert_eq!(fresh.as_deref(), Some(a.dialog()), "seed {seed}");
    }
}

/// Random actions (ids 0..=16 and Text, points spread over the image) from a
/// small xorshift stream.
fn random_actions(seed: u64, n: usize) -> Vec<Action> {
    let mut s = seed | 1;
    let mut next = move || {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        s
    };
    (0..n)
        .map(|_| {
            let id = (next() % 18) as i64;
            let (x, y) = (
                (next() % 1000) as f32 / 999.0,
                (next() % 1000) as f32 / 999.0,
            );
            Sim::decode_action(id, x, y).unwrap()
        })
        .collect()
}

#[test]
fn a_step_that_fails_or_stops_leaves_the_world_and_its_generation_as_they_were() {
    // The frame cache relies on it: the generation changes exactly when an action
    // other than Stop and Text succeeds, and a failed action changes nothing.
    let cfg = EnvConfig {
        width: 16,
        height: 16,
        ..EnvConfig::household()
    };
    let (mut failed, mut changed) = (0, 0);
    for seed in 0..6u64 {
        let mut ep = Episode::new(cfg.clone(), seed, ResetSpec::default()).unwrap();
        for a in random_actions(seed + 1, 400) {
            if ep.is_over() {
                ep = Episode::new(cfg.clone(), seed + 100, ResetSpec::default()).unwrap();
            }
            let (before, g) = (ep.world().clone(), ep.sim().generation());
            let r = ep.step(a).unwrap().result;
            let quiet = matches!(a.kind, ActionKind::Stop | ActionKind::Text);
            if !r.success || quiet {
                assert_eq!(ep.world(), &before, "{a:?} changed the world: {r:?}");
                assert_eq!(ep.sim().generation(), g, "{a:?}");
                failed += usize::from(!r.success && a.kind.is_interaction());
            } else {
                assert_ne!(ep.sim().generation(), g, "{a:?}");
                changed += 1;
            }
        }
    }
    assert!(
        failed > 300 && changed > 300,
        "{failed} failed interactions, {changed} changes"
    );
}

#[test]
fn the_observation_and_slots_of_a_step_are_those_rendered_afresh() {
    // Frames and slots are computed once per world state; whatever the steps did,
    // what a step returns is what a fresh render and a fresh episode give.
    let cfg = EnvConfig {
        width: 40,
        height: 30,
        obs: ObsKeys::from_names(&["rgb", "depth", "instance", "semantic"]).unwrap(),
        slots: 3,
        ..EnvConfig::household()
    };
    let mut reused = 0;
    for seed in 0..3u64 {
        let mut ep = Episode::new(cfg.clone(), seed, ResetSpec::default()).unwrap();
        let mut last = ep.frame().unwrap();
        for a in random_actions(seed + 7, 150) {
            if ep.is_over() {
                break;
            }
            ep.step(a).unwrap();
            let f = ep.frame().unwrap();
            reused += usize::from(std::sync::Arc::ptr_eq(&f, &last));
            let fresh = render::render(ep.world(), &ep.sim().camera(40, 30));
            assert_eq!(*f, fresh, "seed {seed}, after {a:?}");
            let again = Episode::from_state(cfg.clone(), ep.state()).unwrap();
            assert_eq!(ep.slots(), again.slots(), "seed {seed}, after {a:?}");
            assert_eq!(ep.observe(), again.observe());
            last = f;
        }
    }
    assert!(reused > 50, "only {reused} frames reused");
}
