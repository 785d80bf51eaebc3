//! Language planners: dialog (and, for EDH, the subgoals already done) in, future
//! subgoals out.
//!
//! [`Lexicon`] is the rule-based planner: it finds the TEACh task family and its
//! arguments in the commander's words with a fuzzy lexicon (typos, synonyms, case
//! and indirect phrasing tolerated, see [`lexicon`]), expands them with a
//! per-family recipe ([`recipes`]), and drops the prefix the history shows done.
//! With a history (EDH) it stops after the last step the latest instruction
//! asks for (a message can ask for several: [`lexicon::instructions`]), and
//! passes over the steps of that instruction the history shows just done.
//! [`GroundTruth`] returns given subgoals (the "ground-truth subgoals" ablation).
//! [`learned::LearnedPlanner`] is a trained sequence-to-sequence network run
//! through ONNX Runtime.

pub mod arguments;
pub mod learned;
pub mod lexicon;
pub mod recipes;
pub mod vocab;

use hearth_env::catalog::ObjectType;
use hearth_env::dialog::{Speaker, Utterance};
use hearth_env::subgoal::{Subgoal, Verb};
use lexicon::{instructions, Task};

/// A language planner.
pub trait Planner {
    /// Future subgoals from the dialog so far and the subgoals already done.
    fn plan(&self, dialog: &[Utterance], history: &[Subgoal]) -> Vec<Subgoal>;
}

/// Returns the subgoals it was given, whatever the dialog.
#[derive(Clone, Debug, Default)]
pub struct GroundTruth(pub Vec<Subgoal>);

impl Planner for GroundTruth {
    fn plan(&self, _dialog: &[Utterance], _history: &[Subgoal]) -> Vec<Subgoal> {
        self.0.clone()
    }
}

/// The lexicon-and-recipe planner.
#[derive(Clone, Debug, Default)]
pub struct Lexicon;

impl Lexicon {
    /// The task the dialog describes, if any.
    pub fn task(&self, dialog: &[Utterance]) -> Option<Task> {
        lexicon::detect(dialog)
    }
}

/// Drops from `plan` the prefix that `history` shows done: each history interaction
/// is matched with the next equal interaction of the plan (within a short window).
pub fn drop_done(plan: &[Subgoal], history: &[Subgoal]) -> Vec<Subgoal> {
    let mut at = 0;
    for h in history.iter().filter(|h| h.verb != Verb::Navigate) {
        let window = plan.len().min(at + 6);
        if let Some(k) = (at..window).find(|&k| plan[k] == *h) {
            at = k + 1;
        }
    }
    plan[at.min(plan.len())..].to_vec()
}

impl Lexicon {
    /// The plan of a known task: its recipe, less what the history shows done,
    /// and for EDH cut after the step the latest instruction asks for.
    pub fn plan_task(
        &self,
        task: &Task,
        dialog: &[Utterance],
        history: &[Subgoal],
    ) -> Vec<Subgoal> {
        self.plan_task_washing(task, dialog, history, history.is_empty())
    }

    /// [`Lexicon::plan_task`], washing the dishes the task wants clean always
    /// or only when the commander speaks of it ([`recipes::expand_washing`]).
    pub fn plan_task_washing(
        &self,
        task: &Task,
        dialog: &[Utterance],
        history: &[Subgoal],
        wash_always: bool,
    ) -> Vec<Subgoal> {
        let full = recipes::expand_washing(task, dialog, wash_always);
        let rest = drop_done(&full, history);
        if history.is_empty() {
            return rest;
        }
        edh_segment(rest, dialog, history)
    }
}

/// Whether a subgoal's class is `c` or a slice of it (a "bread slice" step
/// reads as Bread).
fn is_class(g: &Subgoal, c: Option<ObjectType>) -> bool {
    c.is_none_or(|c| g.class == c || g.class.slice_source() == Some(c))
}

/// The part of `rest` (the recipe less what is done) that the latest
/// commander instruction asks for: through its last step ("grab the knife and
/// slice the bread": through the slicing), passing over the steps the history
/// just did; all of `rest` when it asks for nothing left.
fn edh_segment(rest: Vec<Subgoal>, dialog: &[Utterance], history: &[Subgoal]) -> Vec<Subgoal> {
    let steps = dialog
        .iter()
        .rev()
        .filter(|u| u.speaker == Speaker::Commander)
        .map(|u| instructions(&u.text))
        .find(|s| !s.is_empty())
        .unwrap_or_default();
    let done: Vec<&Subgoal> = history
        .iter()
        .filter(|h| h.verb != Verb::Navigate)
        .collect();
    // Steps the history's last interactions already did ("open the cabinet
    // and grab the plate" with the cabinet open) are passed over.
    let tail = &done[done.len().saturating_sub(steps.len() + 1)..];
    let mut at = 0;
    let mut skip = 0;
    for &(v, c) in &steps {
        match (at..tail.len()).find(|&k| tail[k].verb == v && is_class(tail[k], c)) {
            Some(k) => {
                at = k + 1;
                skip += 1;
            }
            None => break,
        }
    }
    let steps = &steps[skip..];
    let Some(&(verb, class)) = steps.first() else {
        // All done: the follower goes on with the task.
        return rest;
    };
    match (reach(&rest, steps), class) {
        (Some(end), _) => rest[..=end].to_vec(),
        // An instruction the recipe does not foresee (open this drawer):
        // the segment is that step.
        (None, Some(c)) => vec![Subgoal { verb, class: c }],
        (None, None) => rest,
    }
}

/// Where in `rest` the last of `steps` is done: the first step is looked for
/// from the start (its class, else its verb alone), each later one after the
/// one before; `None` when the first is not there.
fn reach(rest: &[Subgoal], steps: &[(Verb, Option<ObjectType>)]) -> Option<usize> {
    let find = |from: usize, verb: Verb, class: Option<ObjectType>| {
        let tail = &rest[from.min(rest.len())..];
        tail.iter()
            .position(|g| g.verb == verb && is_class(g, class))
            .or_else(|| tail.iter().position(|g| g.verb == verb))
            .map(|k| from + k)
    };
    let (&(verb, class), later) = steps.split_first()?;
    let mut end = find(0, verb, class)?;
    for &(v, c) in later {
        if let Some(j) = find(end + 1, v, c) {
            end = j;
        }
    }
    Some(end)
}

impl Lexicon {
    /// [`Planner::plan`], washing always or only when told (see
    /// [`Lexicon::plan_task_washing`]).
    pub fn plan_washing(
        &self,
        dialog: &[Utterance],
        history: &[Subgoal],
        wash_always: bool,
    ) -> Vec<Subgoal> {
        match self.task(dialog) {
            Some(task) => self.plan_task_washing(&task, dialog, history, wash_always),
            None => vec![],
        }
    }
}

impl Planner for Lexicon {
    /// A whole task (no history) washes its dishes always, the rest of one under
    /// way only when the commander says so.
    fn plan(&self, dialog: &[Utterance], history: &[Subgoal]) -> Vec<Subgoal> {
        self.plan_washing(dialog, history, history.is_empty())
    }
}

/// A commander utterance at step 0 (for the planner's tests).
#[cfg(test)]
pub(crate) fn say(text: &str) -> Utterance {
    Utterance {
        speaker: Speaker::Commander,
        text: text.to_string(),
        at: 0,
    }
}

#[cfg(test)]
mod tests {
    use super::recipes::sg;
    use super::*;
    use hearth_env::catalog::ObjectType as T;

    #[test]
    fn history_prefix_is_dropped() {
        let plan = [
            sg(Verb::Pickup, T::Mug),
            sg(Verb::Place, T::CoffeeMachine),
            sg(Verb::ToggleOn, T::CoffeeMachine),
        ];
        let hist = [sg(Verb::Navigate, T::Mug), sg(Verb::Pickup, T::Mug)];
        assert_eq!(drop_done(&plan, &hist), plan[1..].to_vec());
        assert_eq!(drop_done(&plan, &[]), plan.to_vec());
    }

    #[test]
    fn coffee_dialog_plans_coffee_and_edh_stops_at_the_instruction() {
        let d = [say("hi! so, can you make me a coffe?"), say("grab the mug")];
        let p = Lexicon.plan(&d, &[]);
        assert_eq!(p.first(), Some(&sg(Verb::Pickup, T::Mug)));
        assert!(p.contains(&sg(Verb::ToggleOn, T::CoffeeMachine)));
        let d2 = [
            say("make coffee in a clean mug."),
            say("now put that on the coffee machine."),
        ];
        let p = Lexicon.plan(&d2, &[sg(Verb::Pickup, T::Mug)]);
        assert_eq!(p, vec![sg(Verb::Place, T::CoffeeMachine)]);
        assert!(GroundTruth(vec![]).plan(&d2, &[]).is_empty());
        let d3 = [
            say("make coffee in a clean mug."),
            say("you need to open the cabinet."),
        ];
        let p = Lexicon.plan(&d3, &[sg(Verb::Navigate, T::Cabinet)]);
        assert_eq!(p, vec![sg(Verb::Open, T::Cabinet)]);
    }

    #[test]
    fn edh_stops_after_the_last_step_of_a_message() {
        let d = [
            say("i'd like a plate of toast"),
            say("slice the bread, then put the knife down on the counter"),
        ];
        let p = Lexicon.plan(&d, &[sg(Verb::Navigate, T::Knife)]);
        assert_eq!(
            p,
            vec![
                sg(Verb::Pickup, T::Knife),
                sg(Verb::Slice, T::Bread),
                sg(Verb::Place, T::CounterTop),
            ]
        );
    }

    #[test]
    fn edh_passes_over_the_steps_the_history_just_did() {
        let d = [
            say("make coffee in a clean mug."),
            say("open the cabinet and you'll need the mug."),
        ];
        // The cabinet is open: the segment is the mug.
        let h = [sg(Verb::Navigate, T::Cabinet), sg(Verb::Open, T::Cabinet)];
        assert_eq!(Lexicon.plan(&d, &h), vec![sg(Verb::Pickup, T::Mug)]);
        // Not open yet: the opening, a step the recipe does not hold.
        let p = Lexicon.plan(&d, &[sg(Verb::Navigate, T::Cabinet)]);
        assert_eq!(p, vec![sg(Verb::Open, T::Cabinet)]);
        // Both done: the follower goes on with the rest of the task.
        let h = [sg(Verb::Open, T::Cabinet), sg(Verb::Pickup, T::Mug)];
        let p = Lexicon.plan(&d, &h);
        assert_eq!(p.first(), Some(&sg(Verb::Place, T::CoffeeMachine)));
        assert!(p.contains(&sg(Verb::ToggleOn, T::CoffeeMachine)));
    }

    #[test]
    fn a_slice_step_reads_the_slice_of_its_food() {
        let d = [
            say("make a plate of toast."),
            say("now grab the slice of bread."),
        ];
        let h = [
            sg(Verb::Pickup, T::Knife),
            sg(Verb::Slice, T::Bread),
            sg(Verb::Place, T::CounterTop),
        ];
        assert_eq!(
            Lexicon.plan(&d, &h).first(),
            Some(&sg(Verb::Pickup, T::BreadSliced))
        );
    }
}
