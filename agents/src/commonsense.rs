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

/// The closed containers where a home usually keeps objects of class `c`, most
/// likely first: cutlery in drawers, dishes and cookware in cabinets, food in the
/// fridge. Empty for what is never put away (furniture, appliances). The executor
/// opens these when the object is nowhere in sight, before it has explored the
/// whole home.
pub fn kept_in(c: ObjectType) -> &'static [ObjectType] {
    use ObjectType as T;
    const CUTLERY: &[T] = &[T::Drawer, T::Cabinet];
    const DISHES: &[T] = &[T::Cabinet, T::Drawer, T::Fridge, T::Microwave];
    const FOOD: &[T] = &[T::Fridge, T::Microwave, T::Cabinet];
    const ANY: &[T] = &[T::Cabinet, T::Drawer, T::Fridge, T::Microwave, T::Safe];
    match c.task_class() {
        T::Knife | T::ButterKnife | T::Fork | T::Spoon | T::Spatula | T::Ladle => CUTLERY,
        T::Apple | T::Tomato | T::Potato | T::Egg | T::Lettuce | T::Bread => FOOD,
        T::Plate
        | T::Bowl
        | T::Cup
        | T::Mug
        | T::Pot
        | T::Pan
        | T::Kettle
        | T::SaltShaker
        | T::PepperShaker
        | T::Bottle
        | T::WineBottle
        | T::DishSponge
        | T::AluminumFoil => DISHES,
        t if t.has(Affordances::PICKUPABLE) && !t.info().fixed => ANY,
        _ => &[],
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use ObjectType as T;
    use Verb::*;

    #[test]
    fn objects_are_looked_for_where_homes_keep_them() {
        assert_eq!(kept_in(T::Knife)[0], T::Drawer);
        assert_eq!(kept_in(T::Plate)[0], T::Cabinet);
        assert_eq!(kept_in(T::Potato)[0], T::Fridge);
        // Furniture and appliances are never put away.
        assert!(kept_in(T::CounterTop).is_empty());
        assert!(kept_in(T::Sink).is_empty());
        assert!(kept_in(T::Fridge).is_empty());
        for t in [T::Knife, T::Mug, T::Apple, T::RemoteControl] {
            assert!(kept_in(t).iter().all(|c| c.has(Affordances::OPENABLE)));
        }
    }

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
