//! The varied style: each of its turns occurs, the standard style is untouched
//! by it, indirect statements still name their key objects, and the usual
//! invariants (ordered times, determinism) hold.

use super::plan::game;
use super::*;

/// The varied style with no surface noise, so its texts can be matched.
fn varied_clean() -> Style {
    Style {
        typo_rate: 0.0,
        lowercase_rate: 0.0,
        drop_punct_rate: 0.0,
        slang_rate: 0.0,
        ..Style::varied()
    }
}

/// A template's text before its first slot, lower case.
fn stem(template: &str) -> String {
    template
        .split('{')
        .next()
        .unwrap_or("")
        .trim()
        .to_lowercase()
}

fn said(d: &[Utterance], who: Speaker, table: &[&str]) -> bool {
    d.iter().any(|u| {
        u.speaker == who
            && table
                .iter()
                .map(|t| stem(t))
                .filter(|s| s.len() >= 8)
                .any(|s| u.text.to_lowercase().contains(&s))
    })
}

#[test]
fn the_standard_style_takes_none_of_the_varied_turns() {
    let s = Style::default();
    let rates = [
        s.indirect_rate,
        s.split_rate,
        s.merge_rate,
        s.slip_rate,
        s.folk_rate,
        s.hedge_rate,
        s.late_rate,
    ];
    assert!(rates.iter().all(|r| *r == 0.0), "{rates:?}");
    let v = Style::varied();
    assert!(v.indirect_rate > 0.0 && v.merge_rate > 0.0 && v.folk_rate > 0.0);
    // The standard rates are shared.
    assert_eq!((v.typo_rate, v.hint_rate), (s.typo_rate, s.hint_rate));
    // A wording with nothing varied is the plain statement, draw for draw.
    for t in all_families() {
        for k in 0..20 {
            let mut a = ChaCha8Rng::seed_from_u64(k);
            let mut b = ChaCha8Rng::seed_from_u64(k);
            let plain = statement::statement(&t, &mut a);
            let worded = statement::worded(&t, &mut b, statement::Wording::default());
            assert_eq!(plain, worded);
            assert_eq!(a.random::<u64>(), b.random::<u64>(), "same draws");
        }
    }
}

#[test]
fn indirect_statements_name_their_key_objects() {
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let wording = statement::Wording {
        indirect: true,
        folk_rate: 0.5,
    };
    for t in all_families() {
        assert!(statement::indirect_templates(t.family()).len() >= 3);
        for _ in 0..200 {
            let s = statement::worded(&t, &mut rng, wording).to_lowercase();
            assert!(!s.contains('{'), "unfilled slot: {s}");
            for mut group in key_words(&t) {
                // Folk names of the task's own types count as naming them.
                for p in t.params() {
                    if let Some(k) = T::from_name(p) {
                        group.extend(names::folk(k).iter().map(|f| f.to_string()));
                    }
                }
                assert!(
                    group.iter().any(|w| s.contains(w.as_str())),
                    "{}: {s:?} lacks {group:?}",
                    t.family()
                );
            }
        }
    }
}

#[test]
fn varied_dialogs_take_every_kind_of_turn() {
    let style = varied_clean();
    let (mut indirect, mut split, mut merged, mut slip) = (0, 0, 0, 0);
    let (mut folk, mut hedged, mut late) = (0, 0, 0);
    let games: Vec<_> = (0..60).filter_map(game).collect();
    assert!(games.len() >= 50);
    for (g, (w, t, plan)) in games.iter().enumerate() {
        let d = generate(t, w, plan, &mut ChaCha8Rng::seed_from_u64(g as u64), &style);
        check_times(&d, plan);
        let first = d.iter().find(|u| u.speaker == Speaker::Commander).unwrap();
        indirect += said(
            std::slice::from_ref(first),
            Speaker::Commander,
            statement::indirect_templates(t.family()),
        ) as usize;
        split += said(&d, Speaker::Follower, tp::DETAILS_ASK) as usize;
        merged += d.iter().any(|u| {
            u.speaker == Speaker::Commander
                && [", then ", " and then ", ". after that, ", ". next, "]
                    .iter()
                    .any(|j| u.text.to_lowercase().contains(j))
        }) as usize;
        slip += said(&d, Speaker::Commander, tp::SELF_CORRECT) as usize;
        hedged += said(&d, Speaker::Commander, tp::HEDGED_HINT) as usize;
        late += said(&d, Speaker::Commander, tp::HOLD_ON) as usize;
        let all = d
            .iter()
            .map(|u| u.text.to_lowercase())
            .collect::<Vec<_>>()
            .join(" ");
        folk += T::ALL
            .iter()
            .flat_map(|k| names::folk(*k))
            .any(|f| all.contains(f)) as usize;
    }
    let counts = [
        ("indirect", indirect),
        ("split", split),
        ("merged", merged),
        ("slip", slip),
        ("folk", folk),
        ("hedged", hedged),
        ("late", late),
    ];
    for (kind, n) in counts {
        assert!(
            n >= 2,
            "{kind}: {n} of {} dialogs ({counts:?})",
            games.len()
        );
    }
    // None of them in the standard style's dialogs of the same games.
    for (g, (w, t, plan)) in games.iter().enumerate() {
        let d = generate(
            t,
            w,
            plan,
            &mut ChaCha8Rng::seed_from_u64(g as u64),
            &Style::clean(),
        );
        assert!(!said(&d, Speaker::Follower, tp::DETAILS_ASK));
        assert!(!said(&d, Speaker::Commander, tp::HOLD_ON));
        assert!(!said(&d, Speaker::Commander, tp::SELF_CORRECT));
    }
}

#[test]
fn varied_dialogs_are_deterministic_and_differ_from_the_standard_ones() {
    let mut differ = 0;
    for g in 0..12 {
        let (w, t, plan) = game(g).unwrap();
        let run = |s: &Style| generate(&t, &w, &plan, &mut ChaCha8Rng::seed_from_u64(g), s);
        let a = run(&Style::varied());
        assert_eq!(a, run(&Style::varied()));
        check_times(&a, &plan);
        assert_eq!(
            a.last().unwrap().at,
            plan.iter().map(|s| s.at).max().unwrap()
        );
        differ += (a != run(&Style::default())) as usize;
    }
    assert!(differ >= 10, "{differ} of 12 differ");
}

#[test]
fn a_merged_instruction_is_not_given_again() {
    // With every instruction merged, no step is instructed twice in a row:
    // the step said ahead gets no message of its own.
    let style = Style {
        merge_rate: 1.0,
        instruction_rate: 1.0,
        question_rate: 0.0,
        correction_rate: 0.0,
        chatter_rate: 0.0,
        ..varied_clean()
    };
    let mut merged = 0;
    for g in 0..20 {
        let (w, t, plan) = game(g).unwrap();
        let d = generate(&t, &w, &plan, &mut ChaCha8Rng::seed_from_u64(g), &style);
        let commander: Vec<String> = d
            .iter()
            .filter(|u| u.speaker == Speaker::Commander)
            .map(|u| u.text.to_lowercase())
            .collect();
        for pair in commander.windows(2) {
            let Some((_, second)) = [
                ", then ",
                " and then ",
                ". after that, ",
                ". next, ",
                " and ",
            ]
            .iter()
            .find_map(|j| pair[0].split_once(j)) else {
                continue;
            };
            merged += 1;
            let second = second.trim_end_matches(['.', '!']);
            assert!(
                !pair[1].starts_with(second),
                "said twice: {:?} then {:?}",
                pair[0],
                pair[1]
            );
        }
    }
    assert!(merged >= 10, "{merged} merged messages");
}
