//! Hand-made plans for dialog tests: navigate + interact steps read off a
//! task's components, and generated games (kitchens for every family, other
//! rooms for the families they support).

use super::super::*;
use crate::catalog::Affordances;
use crate::scene::{self, RoomType};
use crate::task::{sample_task_staged, Count, Prop, Target, TaskDef};

pub fn find(w: &World, t: T) -> Option<ObjectId> {
    w.live()
        .find(|o| o.kind.task_class() == t.task_class())
        .map(|o| o.id)
}

/// A hand-made plan from a task's components (navigate + interact per object).
struct Planner<'a> {
    w: &'a World,
    rng: ChaCha8Rng,
    at: u32,
    steps: Vec<PlanStep>,
}

impl Planner<'_> {
    fn act(&mut self, verb: Verb, class: T, id: Option<ObjectId>) {
        let Some(object) = id.or_else(|| find(self.w, class)) else {
            return;
        };
        if matches!(verb, Verb::Pickup | Verb::Place | Verb::Pour) {
            let at = self.at;
            self.steps.push(PlanStep {
                subgoal: Subgoal {
                    verb: Verb::Navigate,
                    class,
                },
                object,
                at,
            });
            self.at += self.rng.random_range(3..20);
        }
        let at = self.at;
        self.steps.push(PlanStep {
            subgoal: Subgoal { verb, class },
            object,
            at,
        });
        self.at += 1;
    }
    fn def(&mut self, d: &TaskDef) {
        for c in &d.components {
            let types = c.class.types();
            let t = types
                .iter()
                .copied()
                .find(|t| find(self.w, *t).is_some())
                .unwrap_or(types[0]);
            let place = d
                .relations
                .iter()
                .find(|r| r.x == c.name)
                .map(|r| match &r.y {
                    Target::Instance(n) | Target::Any(n) => {
                        let y = d.components.iter().find(|c| &c.name == n).unwrap();
                        y.class.types()[0]
                    }
                    Target::Class(cl) => cl.types()[0],
                });
            let objs: Vec<ObjectId> = match c.count {
                Count::All => self
                    .w
                    .live()
                    .filter(|o| c.class.matches(o.kind))
                    .map(|o| o.id)
                    .collect(),
                Count::A => vec![],
                Count::N(_) => vec![],
            };
            let n = match c.count {
                Count::A => 1,
                Count::N(n) => n,
                Count::All => objs.len() as u32,
            };
            if !t.has(Affordances::PICKUPABLE) {
                continue;
            }
            let source = names::slice_source(t);
            if let Some(s) = source {
                self.act(Verb::Pickup, T::Knife, None);
                self.act(Verb::Slice, s, None);
                self.act(Verb::Place, T::CounterTop, None);
            }
            for k in 0..n {
                let id = objs
                    .get(k as usize)
                    .copied()
                    .or_else(|| source.and_then(|s| find(self.w, s)));
                self.act(Verb::Pickup, t, id);
                for p in &c.props {
                    match p {
                        Prop::Clean => {
                            self.act(Verb::Place, T::Sink, None);
                            self.act(Verb::ToggleOn, T::Faucet, None);
                            self.act(Verb::ToggleOff, T::Faucet, None);
                            self.act(Verb::Pickup, t, id);
                        }
                        Prop::Cooked | Prop::Boiled => {
                            self.act(Verb::Open, T::Microwave, None);
                            self.act(Verb::Place, T::Microwave, None);
                            self.act(Verb::Close, T::Microwave, None);
                            self.act(Verb::ToggleOn, T::Microwave, None);
                            self.act(Verb::Open, T::Microwave, None);
                            self.act(Verb::Pickup, t, id);
                        }
                        Prop::FilledWith(_) => {
                            self.act(Verb::Place, T::CoffeeMachine, None);
                            self.act(Verb::ToggleOn, T::CoffeeMachine, None);
                        }
                        _ => {}
                    }
                }
                if let Some(y) = place {
                    self.act(Verb::Place, y, None);
                }
            }
        }
        if d.name == "Water Plant" {
            self.act(
                Verb::Pickup,
                T::WateringCan,
                find(self.w, T::WateringCan).or(find(self.w, T::Cup)),
            );
            self.act(Verb::Pour, T::HousePlant, None);
        }
        for s in &d.subtasks {
            for _ in 0..s.copies {
                self.def(&s.def);
            }
        }
    }
}

pub fn plan_for(t: &Task, w: &World, seed: u64) -> Vec<PlanStep> {
    let mut p = Planner {
        w,
        rng: ChaCha8Rng::seed_from_u64(seed),
        at: 0,
        steps: vec![],
    };
    p.def(t.def());
    p.steps
}

/// A generated game: world, task, plan.
pub fn game(g: u64) -> Option<(World, Task, Vec<PlanStep>)> {
    let ids = scene::floorplan_ids();
    // Half kitchens (every family), half other rooms.
    let k = (g as usize / 2) * 7;
    let fp = if g.is_multiple_of(2) {
        ids[k % 30]
    } else {
        ids[30 + k % 90]
    };
    let mut w = scene::generate(fp, g / 40).ok()?;
    let mut rng = ChaCha8Rng::seed_from_u64(g ^ 0x5eed);
    let fams: &[&str] = if scene::room_type_of(fp) == Some(RoomType::Kitchen) {
        &crate::task::families::FAMILIES
    } else {
        &[
            "Put All X On Y",
            "Put All X In One Y",
            "Clean All X",
            "Water Plant",
        ]
    };
    let start = rng.random_range(0..fams.len());
    let t = (0..fams.len())
        .find_map(|k| sample_task_staged(&mut w, fams[(start + k) % fams.len()], &mut rng))?;
    let plan = plan_for(&t, &w, g);
    Some((w, t, plan))
}
