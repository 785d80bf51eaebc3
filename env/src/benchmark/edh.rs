//! EDH and TfD instances cut from game records (TEACH_FACTS section 6).
//!
//! EDH (Execution from Dialog History): a segment of a game that starts right
//! after a dialog act and ends at a later one. Segments between consecutive
//! dialog acts that contain no successful object interaction are merged with the
//! next one; a segment is kept only if a task-relevant object changed state in it.
//! Each instance carries the dialog and action history, history and future
//! subgoals, the state changes that judge success and the goal-condition counts
//! at its start and end. TfD (Trajectory from Dialog) is the whole game.
//!
//! EDH success is judged by object type, not identity (TEACh): for every
//! [`Expectation`], the number of live objects of its class with its property at
//! the end of the prediction must reach the reference's count.

use super::game::{Game, ReplayError, TaskSpec, Utterance};
use crate::catalog::ObjectType;
use crate::subgoal::{extract, ActionRecord, Subgoal};
use crate::task::{Task, TaskDef};
use crate::world::{Liquid, World};
use serde::{Deserialize, Serialize};
use std::collections::BTreeSet;

/// A property whose count over a class is compared at the end of an EDH segment.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
pub enum Property {
    /// The object exists (slices appear when their source is sliced).
    Exists,
    /// Not dirty.
    Clean,
    /// Holds this liquid.
    Filled(Liquid),
    /// Cooked.
    Cooked,
    /// Boiled.
    Boiled,
    /// Rests directly on or in an object of this class.
    On(ObjectType),
    /// Open.
    Open,
    /// Switched on.
    SwitchedOn,
}

impl Property {
    fn holds(self, w: &World, o: &crate::world::Object) -> bool {
        let s = &o.state;
        match self {
            Property::Exists => true,
            Property::Clean => o.kind.has(crate::catalog::Affordances::DIRTYABLE) && !s.dirty,
            Property::Filled(l) => s.liquid == Some(l),
            Property::Cooked => s.cooked,
            Property::Boiled => s.boiled,
            Property::On(c) => o.parent.is_some_and(|p| w.obj(p).kind.task_class() == c),
            Property::Open => s.open,
            Property::SwitchedOn => s.on,
        }
    }
}

/// "At least `count` live objects of `class` have `property`."
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Expectation {
    /// The class (task class: SinkBasin reads as Sink).
    pub class: ObjectType,
    /// The property.
    pub property: Property,
    /// How many had it when the segment started.
    pub start: u32,
    /// How many had it at the end of the reference segment (more than `start`).
    pub count: u32,
}

/// Number of live objects of `class` with `property` in `w`.
pub fn count(w: &World, class: ObjectType, property: Property) -> u32 {
    w.live()
        .filter(|o| o.kind.task_class() == class && property.holds(w, o))
        .count() as u32
}

/// EDH goal conditions (satisfied, total) in `w`: an expectation "count of C
/// with P rises from s to c" is c - s conditions, min(now - s, c - s) of them
/// satisfied.
pub fn conditions(w: &World, expected: &[Expectation]) -> (u32, u32) {
    expected.iter().fold((0, 0), |(sat, tot), e| {
        let need = e.count.saturating_sub(e.start);
        let got = count(w, e.class, e.property)
            .saturating_sub(e.start)
            .min(need);
        (sat + got, tot + need)
    })
}

/// Whether every expectation is met in `w` (an instance with none is trivially met).
pub fn judge(w: &World, expected: &[Expectation]) -> bool {
    expected
        .iter()
        .all(|e| count(w, e.class, e.property) >= e.count)
}

/// One EDH instance.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct EdhInstance {
    /// `<game id>.edh<k>`.
    pub id: String,
    /// The game it was cut from.
    pub game: String,
    /// Floorplan id.
    pub floorplan: u32,
    /// Scene seed.
    pub seed: u64,
    /// The game's task.
    pub task: TaskSpec,
    /// First action of the segment (the history is `actions[..start]`).
    pub start: u32,
    /// One past the last action of the reference segment.
    pub end: u32,
    /// Dialog said before `start` (the history the agent reads).
    pub dialog_history: Vec<Utterance>,
    /// Subgoals of the history actions.
    pub history_subgoals: Vec<Subgoal>,
    /// Subgoals of the reference segment.
    pub future_subgoals: Vec<Subgoal>,
    /// The state changes that judge success.
    pub expected: Vec<Expectation>,
    /// Goal conditions (satisfied, total) at `start`.
    pub init_gc: (u32, u32),
    /// Goal conditions (satisfied, total) at `end` of the reference.
    pub final_gc: (u32, u32),
}

impl EdhInstance {
    /// The reference length L* (actions in the segment).
    pub fn ref_len(&self) -> u32 {
        self.end - self.start
    }
}

/// The TfD instance of a game: the whole dialog, the initial state, no actions.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TfdInstance {
    /// `<game id>.tfd`.
    pub id: String,
    /// The game.
    pub game: String,
    /// Floorplan id.
    pub floorplan: u32,
    /// Scene seed.
    pub seed: u64,
    /// The task (success = all its goal conditions).
    pub task: TaskSpec,
    /// The whole dialog.
    pub dialog: Vec<Utterance>,
    /// Subgoals of the whole reference trajectory.
    pub future_subgoals: Vec<Subgoal>,
    /// Reference length L*.
    pub ref_len: u32,
    /// Goal conditions at the start and at the end of the reference.
    pub init_gc: (u32, u32),
    /// Goal conditions at the end of the reference.
    pub final_gc: (u32, u32),
}

/// Every type a task talks about, plus the sources of the slices it needs.
pub fn relevant_types(def: &TaskDef) -> BTreeSet<ObjectType> {
    let mut out = BTreeSet::new();
    for c in &def.components {
        for t in c.class.types() {
            out.insert(t.task_class());
            for s in ObjectType::ALL {
                if s.info().slices_into.is_some_and(|(p, _)| p == t) {
                    out.insert(*s);
                }
            }
        }
    }
    for s in &def.subtasks {
        out.extend(relevant_types(&s.def));
    }
    out
}

fn properties(w: &World) -> Vec<Property> {
    let mut ps = vec![
        Property::Exists,
        Property::Clean,
        Property::Cooked,
        Property::Boiled,
        Property::Open,
        Property::SwitchedOn,
    ];
    ps.extend([Liquid::Water, Liquid::Coffee, Liquid::Wine].map(Property::Filled));
    let receptacles: BTreeSet<ObjectType> = w
        .live()
        .filter(|o| o.kind.has(crate::catalog::Affordances::RECEPTACLE))
        .map(|o| o.kind.task_class())
        .collect();
    ps.extend(receptacles.into_iter().map(Property::On));
    ps
}

/// The expectations of a reference segment from world `a` to world `b`.
pub fn expectations(a: &World, b: &World, relevant: &BTreeSet<ObjectType>) -> Vec<Expectation> {
    let mut out = Vec::new();
    let props = properties(b);
    for &class in relevant {
        for &p in &props {
            let (s, e) = (count(a, class, p), count(b, class, p));
            if e > s {
                out.push(Expectation {
                    class,
                    property: p,
                    start: s,
                    count: e,
                });
            }
        }
    }
    out
}

/// Cuts a game into its EDH instances and its TfD instance (replaying it once).
pub fn cut(game: &Game, task: &Task) -> Result<(Vec<EdhInstance>, TfdInstance), ReplayError> {
    let mut sim = crate::Sim::new(game.floorplan, game.seed)
        .map_err(|e| ReplayError::Sim(game.id.clone(), e))?;
    let n = game.actions.len();
    let mut worlds: Vec<Option<World>> = vec![None; n + 1];
    let mut bounds: BTreeSet<usize> = game.dialog.iter().map(|u| (u.at as usize).min(n)).collect();
    bounds.insert(n);
    let mut records = Vec::with_capacity(n);
    for (i, slot) in worlds.iter_mut().enumerate() {
        if bounds.contains(&i) || i == 0 {
            *slot = Some(sim.world().clone());
        }
        if i == n {
            break;
        }
        let a = &game.actions[i];
        let action = crate::Sim::decode_action(a.action as i64, a.x, a.y).map_err(|error| {
            ReplayError::BadAction {
                id: game.id.clone(),
                index: i,
                error,
            }
        })?;
        let target = a.target.map(|t| sim.world().obj(t).kind);
        let r = sim.step(action);
        if (r.success, r.failure, r.target) != (a.success, a.failure, a.target) {
            return Err(ReplayError::Diverged {
                id: game.id.clone(),
                index: i,
                action: action.kind.name(),
                got: format!("{:?}", (r.success, r.failure, r.target)),
                recorded: format!("{:?}", (a.success, a.failure, a.target)),
            });
        }
        records.push(ActionRecord {
            kind: action.kind,
            success: r.success,
            target,
        });
    }
    let world_at = |i: usize| {
        worlds[i]
            .as_ref()
            .expect("snapshots are taken at every boundary")
    };
    let relevant = relevant_types(task.def());
    let bounds: Vec<usize> = bounds.into_iter().collect();
    let mut edh = Vec::new();
    let mut k = 0;
    while k + 1 < bounds.len() {
        let start = bounds[k];
        // Extend to the next boundary until the segment holds a successful interaction.
        let mut j = k + 1;
        while j + 1 < bounds.len()
            && !records[start..bounds[j]]
                .iter()
                .any(|r| r.success && r.kind.is_interaction())
        {
            j += 1;
        }
        let end = bounds[j];
        let seg = &records[start..end];
        if seg.iter().any(|r| r.success && r.kind.is_interaction()) {
            let (a, b) = (world_at(start), world_at(end));
            let expected = expectations(a, b, &relevant);
            if !expected.is_empty() {
                edh.push(EdhInstance {
                    id: format!("{}.edh{}", game.id, edh.len()),
                    game: game.id.clone(),
                    floorplan: game.floorplan,
                    seed: game.seed,
                    task: game.task.clone(),
                    start: start as u32,
                    end: end as u32,
                    dialog_history: game
                        .dialog
                        .iter()
                        .filter(|u| (u.at as usize) <= start)
                        .cloned()
                        .collect(),
                    history_subgoals: extract(&records[..start]),
                    future_subgoals: extract(seg),
                    expected,
                    init_gc: task.goal_conditions(a),
                    final_gc: task.goal_conditions(b),
                });
            }
        }
        k = j;
    }
    let tfd = TfdInstance {
        id: format!("{}.tfd", game.id),
        game: game.id.clone(),
        floorplan: game.floorplan,
        seed: game.seed,
        task: game.task.clone(),
        dialog: game.dialog.clone(),
        future_subgoals: extract(&records),
        ref_len: n as u32,
        init_gc: task.goal_conditions(world_at(0)),
        final_gc: task.goal_conditions(world_at(n)),
    };
    Ok((edh, tfd))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::benchmark::game::{Recorder, Speaker};
    use crate::expert::{plan_coffee, plan_slice, Expert, Mode, Step};
    use crate::{ObjectType, Sim};

    /// Plays `steps` with the expert, one dialog act before each step.
    fn play(id: &str, floorplan: u32, seed: u64, task: &Task, steps: &[Step]) -> (Game, Sim) {
        let spec = TaskSpec {
            family: task.family().to_string(),
            params: task.params().to_vec(),
        };
        let mut rec = Recorder::new(id, floorplan, seed, spec);
        let mut sim = Sim::new(floorplan, seed).unwrap();
        let mut expert = Expert::new(Mode::Shortest);
        rec.say(Speaker::Follower, "hi, what should I do?");
        rec.say(Speaker::Commander, task.description());
        for (i, s) in steps.iter().enumerate() {
            for r in expert.run(&mut sim, std::slice::from_ref(s)).unwrap() {
                rec.push(&r);
            }
            if i % 2 == 1 {
                rec.say(Speaker::Commander, format!("good, now step {}", i + 2));
            }
        }
        (rec.finish(&sim), sim)
    }

    fn replay_to(game: &Game, n: u32) -> Sim {
        let mut sim = Sim::new(game.floorplan, game.seed).unwrap();
        for a in &game.actions[..n as usize] {
            sim.step(Sim::decode_action(a.action as i64, a.x, a.y).unwrap());
        }
        sim
    }

    #[test]
    fn coffee_game_cuts_into_judgeable_edh_instances_and_a_tfd() {
        let task = Task::new("Coffee", &[]).unwrap();
        let sim = Sim::new(1, 0).unwrap();
        let mug = sim.world().find(ObjectType::Mug).unwrap();
        let steps = plan_coffee(sim.world(), mug).expect("kitchen 1 can make coffee");
        let (game, end) = play("k1", 1, 0, &task, &steps);
        assert!(task.is_satisfied(end.world()), "the expert made the coffee");
        game.replay().unwrap();
        let (edh, tfd) = cut(&game, &task).unwrap();
        assert!(!edh.is_empty());
        assert_eq!(tfd.ref_len as usize, game.actions.len());
        assert_eq!(
            tfd.final_gc.0, tfd.final_gc.1,
            "the reference completes the task"
        );
        assert!(tfd.init_gc.0 < tfd.init_gc.1);
        assert!(tfd.future_subgoals.len() >= steps.len());
        let mut last_end = 0;
        for e in &edh {
            assert!(e.start < e.end && e.start >= last_end, "{e:?}");
            last_end = e.end;
            assert!(!e.expected.is_empty());
            // The reference's own actions meet the expectations; the start state does not.
            let start = replay_to(&game, e.start);
            assert!(
                !judge(start.world(), &e.expected),
                "{}: already met at the start",
                e.id
            );
            let stop = replay_to(&game, e.end);
            assert!(
                judge(stop.world(), &e.expected),
                "{}: not met by the reference",
                e.id
            );
            assert_eq!(task.goal_conditions(stop.world()), e.final_gc);
            assert!(e.dialog_history.iter().all(|u| u.at <= e.start));
            assert!(!e.future_subgoals.is_empty());
        }
        // Cutting is deterministic.
        assert_eq!(cut(&game, &task).unwrap().0, edh);
    }

    #[test]
    fn slicing_is_judged_by_type_not_identity() {
        let task = Task::new(
            "N Slices Of X In Y",
            &["1", "Tomato", "on", "Plate"].map(String::from),
        )
        .unwrap();
        let sim = Sim::new(2, 1).unwrap();
        let tomato = sim.world().find(ObjectType::Tomato).unwrap();
        let steps = plan_slice(sim.world(), tomato).expect("kitchen 2 has a knife");
        let (game, end) = play("k2", 2, 1, &task, &steps);
        assert!(end.world().find(ObjectType::TomatoSliced).is_some());
        let (edh, _) = cut(&game, &task).unwrap();
        let slicing = edh
            .iter()
            .find(|e| {
                e.expected
                    .iter()
                    .any(|x| x.class == ObjectType::TomatoSliced && x.property == Property::Exists)
            })
            .expect("a segment that slices the tomato");
        let x = slicing
            .expected
            .iter()
            .find(|x| x.class == ObjectType::TomatoSliced)
            .unwrap();
        assert_eq!((x.start, x.count), (0, 7), "a tomato gives 7 slices");
        // Any 7 tomato slices count, whoever made them.
        let mut w = replay_to(&game, slicing.start).world().clone();
        assert!(!judge(&w, std::slice::from_ref(x)));
        let p = w.find(ObjectType::CounterTop).unwrap();
        for _ in 0..7 {
            let pos = w.obj(p).support_box().center();
            w.add(
                ObjectType::TomatoSliced,
                pos,
                0,
                crate::geom::Vec3::new(0.07, 0.015, 0.07),
                Some(p),
            );
        }
        assert!(judge(&w, std::slice::from_ref(x)));
    }
}
