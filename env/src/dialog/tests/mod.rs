//! Dialog tests: statements name their objects, hints name the real parent,
//! timing invariants, determinism, noise control and measured diversity.

mod plan;
mod varied;

use super::*;
use crate::catalog::Affordances;
use crate::scene;
use plan::game;
use std::collections::BTreeSet;

fn task(family: &str, params: &[&str]) -> Task {
    let p: Vec<String> = params.iter().map(|s| s.to_string()).collect();
    Task::new(family, &p).unwrap()
}

fn all_families() -> Vec<Task> {
    vec![
        task("Water Plant", &[]),
        task("Coffee", &[]),
        task("Clean All X", &["Mug"]),
        task("Put All X On Y", &["RemoteControl", "on", "Sofa"]),
        task("Put All X In One Y", &["Pencil", "in", "Box"]),
        task("Boil X", &["Potato"]),
        task("Plate Of Toast", &[]),
        task("N Slices Of X In Y", &["2", "Tomato", "on", "Plate"]),
        task("N Cooked Slices Of X In Y", &["1", "Potato", "in", "Bowl"]),
        task("Sandwich", &["1", "2"]),
        task("Salad", &["1", "1", "1"]),
        task(
            "Breakfast",
            &[
                "1",
                "1",
                "0",
                "Plate",
                "0",
                "Plate",
                "0",
                "1",
                "1",
                "0",
                "1",
                "1",
                "1",
                "DiningTable",
            ],
        ),
    ]
}

/// Words (any synonym) a statement of `t` must contain, one group per key object.
fn key_words(t: &Task) -> Vec<Vec<String>> {
    let p = t.params();
    let syn = |name: &str| match T::from_name(name) {
        Some(t) => names::synonyms(t),
        None => ["table", "surface", "cup", "glass", "dish", "plate or bowl"]
            .map(String::from)
            .to_vec(),
    };
    let dish = |w: &str| vec![vec![w.to_string()]];
    match t.family() {
        "Water Plant" => dish("plant"),
        "Coffee" => dish("coffee"),
        "Plate Of Toast" => dish("toast"),
        "Sandwich" => dish("sandwich"),
        "Salad" => dish("salad"),
        "Breakfast" => vec![vec!["breakfast".into()], syn(&p[13])],
        "Clean All X" | "Boil X" => vec![syn(&p[0])],
        "Put All X On Y" | "Put All X In One Y" => vec![syn(&p[0]), syn(&p[2])],
        _ => vec![syn(&p[1]), syn(&p[3])],
    }
}

#[test]
fn every_family_statement_mentions_its_key_objects() {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    for t in all_families() {
        assert!(
            statement::templates(t.family()).len() >= 8,
            "{}",
            t.family()
        );
        for _ in 0..200 {
            let s = statement::statement(&t, &mut rng).to_lowercase();
            assert!(!s.contains('{'), "unfilled slot: {s}");
            for group in key_words(&t) {
                assert!(
                    group.iter().any(|w| s.contains(w.as_str())),
                    "{}: {s:?} lacks {group:?}",
                    t.family()
                );
            }
        }
    }
}

fn check_times(d: &[Utterance], plan: &[PlanStep]) {
    let last = plan.iter().map(|s| s.at).max().unwrap_or(0);
    for pair in d.windows(2) {
        assert!(pair[0].at <= pair[1].at, "{pair:?}");
    }
    assert!(d.iter().all(|u| u.at <= last));
}

#[test]
fn same_seed_same_dialog_and_times_are_ordered() {
    for g in 0..12 {
        let (w, t, plan) = game(g).unwrap();
        assert!(!plan.is_empty(), "{}", t.family());
        let a = generate(
            &t,
            &w,
            &plan,
            &mut ChaCha8Rng::seed_from_u64(g),
            &Style::default(),
        );
        let b = generate(
            &t,
            &w,
            &plan,
            &mut ChaCha8Rng::seed_from_u64(g),
            &Style::default(),
        );
        let c = generate(
            &t,
            &w,
            &plan,
            &mut ChaCha8Rng::seed_from_u64(g + 1000),
            &Style::default(),
        );
        assert_eq!(a, b);
        assert_ne!(a, c);
        check_times(&a, &plan);
        assert!(a.iter().any(|u| u.speaker == Speaker::Commander));
        let last = a.last().unwrap();
        assert_eq!(last.at, plan.iter().map(|s| s.at).max().unwrap());
    }
    let t = task("Coffee", &[]);
    let w = scene::generate(1, 0).unwrap();
    let d = generate(
        &t,
        &w,
        &[],
        &mut ChaCha8Rng::seed_from_u64(1),
        &Style::clean(),
    );
    assert!(d.len() >= 2 && d.iter().all(|u| u.at == 0));
    assert!(d.iter().any(|u| u.text.to_lowercase().contains("coffee")));
}

fn normalise(s: &str) -> String {
    let s = s.to_lowercase();
    let s = s.trim_end_matches(['.', '!', '?']);
    s.split(' ')
        .map(|w| {
            let (core, tail) =
                w.split_at(w.trim_end_matches(|c: char| c.is_ascii_punctuation()).len());
            let full = match core {
                "u" => "you",
                "pls" => "please",
                "ok" => "okay",
                "thx" => "thanks",
                "ur" => "your",
                "r" => "are",
                "gr8" => "great",
                c => c,
            };
            format!("{full}{tail}")
        })
        .collect::<Vec<_>>()
        .join(" ")
}

#[test]
fn noise_rates_change_only_surface_and_zero_typos_means_none() {
    let (mut words, mut changed) = (0usize, 0usize);
    for g in 0..20 {
        let (w, t, plan) = game(g).unwrap();
        let run = |s: &Style| generate(&t, &w, &plan, &mut ChaCha8Rng::seed_from_u64(g), s);
        let clean = run(&Style::clean());
        let no_typo = run(&Style {
            typo_rate: 0.0,
            ..Style::default()
        });
        let noisy = run(&Style::default());
        assert_eq!(clean.len(), noisy.len());
        for ((c, n), z) in clean.iter().zip(&noisy).zip(&no_typo) {
            assert!(c.text.ends_with(['.', '!', '?']), "{:?}", c.text);
            assert!(
                !c.text.starts_with(|ch: char| ch.is_lowercase()),
                "{:?}",
                c.text
            );
            assert_eq!((c.at, c.speaker), (n.at, n.speaker));
            assert_eq!(normalise(&c.text), normalise(&z.text), "no typos at rate 0");
            for (a, b) in normalise(&c.text)
                .split(' ')
                .zip(normalise(&n.text).split(' '))
            {
                words += 1;
                changed += usize::from(a != b);
            }
        }
    }
    let rate = changed as f64 / words as f64;
    println!("typo share of words at the default style: {rate:.3} of {words}");
    assert!((0.01..0.1).contains(&rate), "{rate}");
}

#[test]
fn hints_name_the_real_parent_and_a_landmark_nearby() {
    let mut checked = 0;
    for fp in [1, 2, 3, 4, 5, 6] {
        let w = scene::generate(fp, 3).unwrap();
        for o in w.live().filter(|o| o.kind.has(Affordances::PICKUPABLE)) {
            let h = location::hint(&w, o.id);
            let parent = o.parent.map(|p| w.obj(p).kind.task_class());
            assert_eq!(h.parent, parent);
            if let Some((l, _)) = h.landmark {
                assert_ne!(Some(l), parent);
            }
            let text = location::phrase(&h, &mut |_| 0);
            if let Some(p) = parent {
                assert!(text.contains(&names::plain(p)), "{text}");
                checked += 1;
            }
        }
    }
    assert!(checked > 30, "{checked}");
    // In the dialog: asked "where", the commander names the parent.
    let style = Style {
        question_rate: 1.0,
        ..Style::clean()
    };
    let (w, t, plan) = (0..50)
        .find_map(|g| {
            game(g).filter(|(w, _, p)| {
                p.iter()
                    .any(|s| s.subgoal.verb == Verb::Pickup && w.obj(s.object).parent.is_some())
            })
        })
        .unwrap();
    let d = generate(&t, &w, &plan, &mut ChaCha8Rng::seed_from_u64(5), &style);
    let step = plan
        .iter()
        .find(|s| s.subgoal.verb == Verb::Pickup && w.obj(s.object).parent.is_some())
        .unwrap();
    let parent = w
        .obj(step.object)
        .parent
        .map(|p| w.obj(p).kind.task_class())
        .unwrap();
    let i = d
        .iter()
        .position(|u| {
            let l = u.text.to_lowercase();
            u.speaker == Speaker::Follower
                && u.at == step.at
                && (l.contains("where") || l.contains("find"))
        })
        .unwrap();
    let answer = &d[i + 1].text.to_lowercase();
    assert!(
        names::synonyms(parent)
            .iter()
            .any(|s| answer.contains(s.as_str())),
        "{answer:?} {parent:?}"
    );
}

#[test]
fn corrections_happen_when_asked_for() {
    let style = Style {
        correction_rate: 1.0,
        ..Style::clean()
    };
    let mut n = 0;
    for g in 0..10 {
        let (w, t, plan) = game(g).unwrap();
        let d = generate(&t, &w, &plan, &mut ChaCha8Rng::seed_from_u64(g), &style);
        n += d
            .iter()
            .filter(|u| {
                u.text.contains("other")
                    || u.text.contains("I need the")
                    || u.text.contains("Not the")
            })
            .count();
        check_times(&d, &plan);
    }
    assert!(n > 5, "{n}");
}

#[test]
fn diversity_over_a_thousand_games() {
    let mut by_family: std::collections::BTreeMap<&str, (usize, BTreeSet<String>)> =
        Default::default();
    let mut dialogs = BTreeSet::new();
    let (mut games, mut utterances) = (0, 0);
    for g in 0..1000 {
        let Some((w, t, plan)) = game(g) else {
            continue;
        };
        let mut rng = ChaCha8Rng::seed_from_u64(g);
        let d = generate(&t, &w, &plan, &mut rng, &Style::default());
        check_times(&d, &plan);
        let s = statement::statement(&t, &mut ChaCha8Rng::seed_from_u64(g));
        let low = s.to_lowercase();
        for group in key_words(&t) {
            let ok = group
                .iter()
                .any(|w| low.contains(w.as_str()) || low.contains(&names::plural(w)));
            assert!(ok, "{s:?} lacks {group:?}");
        }
        let e = by_family.entry(t.family()).or_default();
        e.0 += 1;
        e.1.insert(s);
        utterances += d.len();
        dialogs.insert(
            d.iter()
                .map(|u| u.text.as_str())
                .collect::<Vec<_>>()
                .join(" | "),
        );
        games += 1;
        if g < 3 {
            println!("--- {} {:?}", t.family(), t.params());
            for u in &d {
                println!("{:4} {:?}: {}", u.at, u.speaker, u.text);
            }
        }
    }
    let unique = dialogs.len() as f64 / games as f64;
    println!(
        "{games} games, {utterances} utterances, unique dialogs {:.2}%",
        unique * 100.0
    );
    for (f, (n, s)) in &by_family {
        println!("{f:28} games {n:4}  distinct statements {:4}", s.len());
        if *n >= 30 {
            assert!(s.len() >= 8, "{f}: {}", s.len());
        }
    }
    assert!(games >= 950, "{games}");
    assert!(unique > 0.99, "{unique}");
}
#[test]
fn where_questions_only_before_the_first_pickup() {
    let w = scene::generate(1, 0).unwrap();
    let knife = plan::find(&w, T::Knife).unwrap();
    let step = |verb, at| PlanStep {
        subgoal: Subgoal {
            verb,
            class: T::Knife,
        },
        object: knife,
        at,
    };
    let plan = [
        step(Verb::Pickup, 5),
        step(Verb::Place, 9),
        step(Verb::Pickup, 14),
    ];
    let style = Style {
        question_rate: 1.0,
        chatter_rate: 0.0,
        correction_rate: 0.0,
        ..Style::clean()
    };
    let t = task("Put All X On Y", &["Knife", "on", "CounterTop"]);
    for seed in 0..20 {
        let d = generate(&t, &w, &plan, &mut ChaCha8Rng::seed_from_u64(seed), &style);
        let wheres: Vec<u32> = d
            .iter()
            .filter(|u| u.speaker == Speaker::Follower)
            .filter(|u| u.text.contains("knife") && !u.text.contains("should"))
            .map(|u| u.at)
            .collect();
        assert_eq!(wheres, vec![5], "{d:?}");
        check_times(&d, &plan);
        assert_eq!(d.last().unwrap().at, 14);
    }
}
