//! Planner quality on its own: predicted future subgoals against an instance's
//! ground truth, as exact match and edit-distance accuracy, per family.
//!
//! Both sequences are compared twice: in full, and with Navigate subgoals
//! removed (planners that leave navigation to the executor are not penalised
//! for it there). Edit-distance accuracy is `1 - d / max(|pred|, |truth|)` with
//! `d` the Levenshtein distance over subgoals (1 when both are empty).

use hearth_env::subgoal::{Subgoal, Verb};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// Levenshtein distance between two subgoal sequences.
pub fn edit_distance(a: &[Subgoal], b: &[Subgoal]) -> usize {
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    let mut cur = vec![0; b.len() + 1];
    for (i, x) in a.iter().enumerate() {
        cur[0] = i + 1;
        for (j, y) in b.iter().enumerate() {
            let sub = prev[j] + usize::from(x != y);
            cur[j + 1] = sub.min(prev[j + 1] + 1).min(cur[j] + 1);
        }
        std::mem::swap(&mut prev, &mut cur);
    }
    prev[b.len()]
}

/// `1 - d / max(|a|, |b|)`, 1 when both are empty.
pub fn edit_accuracy(pred: &[Subgoal], truth: &[Subgoal]) -> f64 {
    let m = pred.len().max(truth.len());
    if m == 0 {
        1.0
    } else {
        1.0 - edit_distance(pred, truth) as f64 / m as f64
    }
}

fn interactions(s: &[Subgoal]) -> Vec<Subgoal> {
    s.iter()
        .copied()
        .filter(|g| g.verb != Verb::Navigate)
        .collect()
}

/// Accumulated planner scores.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct PlanScore {
    /// Instances.
    pub n: usize,
    /// Exact matches (full sequences).
    pub exact: usize,
    /// Sum of edit accuracies (full sequences).
    pub edit_sum: f64,
    /// Exact matches without Navigate.
    pub exact_interactions: usize,
    /// Sum of edit accuracies without Navigate.
    pub edit_sum_interactions: f64,
}

impl PlanScore {
    /// Adds one prediction.
    pub fn add(&mut self, pred: &[Subgoal], truth: &[Subgoal]) {
        let (pi, ti) = (interactions(pred), interactions(truth));
        self.n += 1;
        self.exact += usize::from(pred == truth);
        self.edit_sum += edit_accuracy(pred, truth);
        self.exact_interactions += usize::from(pi == ti);
        self.edit_sum_interactions += edit_accuracy(&pi, &ti);
    }
    /// Exact-match accuracy.
    pub fn exact_rate(&self) -> f64 {
        self.exact as f64 / self.n.max(1) as f64
    }
    /// Mean edit-distance accuracy.
    pub fn edit_rate(&self) -> f64 {
        self.edit_sum / self.n.max(1) as f64
    }
    /// Exact-match accuracy without Navigate.
    pub fn exact_rate_interactions(&self) -> f64 {
        self.exact_interactions as f64 / self.n.max(1) as f64
    }
    /// Mean edit-distance accuracy without Navigate.
    pub fn edit_rate_interactions(&self) -> f64 {
        self.edit_sum_interactions / self.n.max(1) as f64
    }
}

/// Scores per family and overall (key "all").
pub fn score_by_family<'a>(
    items: impl IntoIterator<Item = (&'a str, Vec<Subgoal>, &'a [Subgoal])>,
) -> BTreeMap<String, PlanScore> {
    let mut out: BTreeMap<String, PlanScore> = BTreeMap::new();
    for (family, pred, truth) in items {
        out.entry(family.to_string()).or_default().add(&pred, truth);
        out.entry("all".to_string()).or_default().add(&pred, truth);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use hearth_env::catalog::ObjectType as T;

    fn g(verb: Verb, class: T) -> Subgoal {
        Subgoal { verb, class }
    }

    #[test]
    fn edit_distance_matches_hand_counted_cases() {
        let a = [
            g(Verb::Navigate, T::Mug),
            g(Verb::Pickup, T::Mug),
            g(Verb::Place, T::Sink),
        ];
        let b = [g(Verb::Pickup, T::Mug), g(Verb::Place, T::CounterTop)];
        assert_eq!(edit_distance(&a, &a), 0);
        assert_eq!(edit_distance(&a, &b), 2); // delete Navigate, substitute Sink
        assert_eq!(edit_distance(&a, &[]), 3);
        assert_eq!(edit_distance(&[], &b), 2);
        assert_eq!(edit_accuracy(&a, &b), 1.0 - 2.0 / 3.0);
        assert_eq!(edit_accuracy(&[], &[]), 1.0);
    }

    #[test]
    fn scores_count_exact_matches_with_and_without_navigation() {
        let truth = vec![g(Verb::Navigate, T::Mug), g(Verb::Pickup, T::Mug)];
        let no_nav = vec![g(Verb::Pickup, T::Mug)];
        let s = score_by_family([
            ("Coffee", truth.clone(), truth.as_slice()),
            ("Coffee", no_nav.clone(), truth.as_slice()),
            ("Water Plant", vec![], truth.as_slice()),
        ]);
        let c = &s["Coffee"];
        assert_eq!((c.n, c.exact, c.exact_interactions), (2, 1, 2));
        assert_eq!(c.edit_rate(), (1.0 + 0.5) / 2.0);
        assert_eq!(c.edit_rate_interactions(), 1.0);
        let all = &s["all"];
        assert_eq!((all.n, all.exact), (3, 1));
        assert_eq!(all.exact_rate(), 1.0 / 3.0);
        assert_eq!(s["Water Plant"].edit_rate(), 0.0);
    }
}
