//! Task-level common sense (JARVIS Algorithm 2): repairs a planned subgoal
//! sequence assuming ideal execution, tracking what the hand holds.
//!
//! Rules, exactly the paper's, applied left to right:
//! - Pickup of a non-movable class is removed;
//! - Pickup while holding something first inserts (Place, CounterTop);
//! - Place onto a non-receptacle is removed;
//! - Slice of a non-sliceable class is removed;
//! - Slice without a knife in hand inserts (Pickup, Knife), preceded by
//!   (Place, CounterTop) if the hand holds something else;
//! - Open/Close of a non-openable and ToggleOn/Off of a non-toggleable class are removed.
//!
//! Navigate subgoals pass through unchanged.

use hearth_env::catalog::{Affordances, ObjectType};
use hearth_env::subgoal::{Subgoal, Verb};

fn sg(verb: Verb, class: ObjectType) -> Subgoal {
    Subgoal { verb, class }
}

/// Repairs `plan` given the class held at its start.
pub fn repair(plan: &[Subgoal], held: Option<ObjectType>) -> Vec<Subgoal> {
    let mut out = Vec::with_capacity(plan.len() + 4);
    let mut held = held;
    for &g in plan {
        let c = g.class;
        match g.verb {
            Verb::Pickup => {
                if !c.has(Affordances::PICKUPABLE) {
                    continue;
                }
                if held.is_some() {
                    out.push(sg(Verb::Place, ObjectType::CounterTop));
                }
                out.push(g);
                held = Some(c);
            }
            Verb::Place => {
                if !c.has(Affordances::RECEPTACLE) {
                    continue;
                }
                out.push(g);
                held = None;
            }
            Verb::Slice => {
                if !c.has(Affordances::SLICEABLE) {
                    continue;
                }
                if !held.is_some_and(|h| h.is_knife()) {
                    if held.is_some() {
                        out.push(sg(Verb::Place, ObjectType::CounterTop));
                    }
                    out.push(sg(Verb::Pickup, ObjectType::Knife));
                    held = Some(ObjectType::Knife);
                }
                out.push(g);
            }
            Verb::Open | Verb::Close => {
                if c.has(Affordances::OPENABLE) {
                    out.push(g);
                }
            }
            Verb::ToggleOn | Verb::ToggleOff => {
                if c.has(Affordances::TOGGLEABLE) {
                    out.push(g);
                }
            }
            Verb::Navigate | Verb::Pour => out.push(g),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use ObjectType as T;
    use Verb::*;

    #[test]
    fn pickup_of_a_fixed_object_is_removed() {
        let p = [sg(Pickup, T::CounterTop), sg(Pickup, T::Mug)];
        assert_eq!(repair(&p, None), vec![sg(Pickup, T::Mug)]);
    }

    #[test]
    fn pickup_with_full_hand_places_on_the_counter_first() {
        let p = [sg(Pickup, T::Mug), sg(Pickup, T::Apple)];
        assert_eq!(
            repair(&p, None),
            vec![
                sg(Pickup, T::Mug),
                sg(Place, T::CounterTop),
                sg(Pickup, T::Apple)
            ]
        );
        assert_eq!(
            repair(&[sg(Pickup, T::Apple)], Some(T::Cup)),
            vec![sg(Place, T::CounterTop), sg(Pickup, T::Apple)]
        );
    }

    #[test]
    fn place_onto_a_non_receptacle_is_removed() {
        let p = [sg(Pickup, T::Mug), sg(Place, T::Apple), sg(Place, T::Sink)];
        assert_eq!(
            repair(&p, None),
            vec![sg(Pickup, T::Mug), sg(Place, T::Sink)]
        );
    }

    #[test]
    fn slice_of_a_non_sliceable_is_removed() {
        let p = [sg(Pickup, T::Knife), sg(Slice, T::Mug), sg(Slice, T::Bread)];
        assert_eq!(
            repair(&p, None),
            vec![sg(Pickup, T::Knife), sg(Slice, T::Bread)]
        );
    }

    #[test]
    fn slice_without_a_knife_fetches_one() {
        assert_eq!(
            repair(&[sg(Slice, T::Tomato)], None),
            vec![sg(Pickup, T::Knife), sg(Slice, T::Tomato)]
        );
        assert_eq!(
            repair(&[sg(Slice, T::Tomato)], Some(T::Plate)),
            vec![
                sg(Place, T::CounterTop),
                sg(Pickup, T::Knife),
                sg(Slice, T::Tomato)
            ]
        );
        // A butter knife in hand is a knife.
        assert_eq!(
            repair(&[sg(Slice, T::Tomato)], Some(T::ButterKnife)),
            vec![sg(Slice, T::Tomato)]
        );
    }

    #[test]
    fn open_close_toggle_need_the_affordance() {
        let p = [
            sg(Open, T::Mug),
            sg(Open, T::Fridge),
            sg(Close, T::Sink),
            sg(ToggleOn, T::Fridge),
            sg(ToggleOn, T::Faucet),
            sg(ToggleOff, T::Plate),
            sg(Navigate, T::Plate),
        ];
        assert_eq!(
            repair(&p, None),
            vec![
                sg(Open, T::Fridge),
                sg(ToggleOn, T::Faucet),
                sg(Navigate, T::Plate)
            ]
        );
    }
}
