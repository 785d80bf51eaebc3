//! EDH and TfD instances cut from game records.
//!
//! EDH (Execution from Dialog History): a segment of a game that starts right
//! after a dialog act and ends at a later one. Segments between consecutive
//! dialog acts that contain no successful object interaction are merged with the
//! next one. Each instance carries the dialog and action history, history and
//! future subgoals, the state changes that judge success and the goal-condition
//! counts at its start. TfD (Trajectory from Dialog) is the whole game.
//!
//! EDH judging is TEACh's: every object that changed in the reference segment
//! gives (its type, the property, the new value); equal triples are counted,
//! and the segment is solved when, for each triple, at least that many objects
//! of the type have that value at the end ([`Expectation`]). Each such object
//! carries 2 goal conditions (type and property; a slice that was cut carries
//! only its type), judged with the task checker's rules, so any objects of the
//! right type count, whoever changed them. Only changes that contribute to the
//! game's task are kept ([`contributes`]); a segment without one, or whose
//! expectations already hold at its start, is no instance.

use super::game::{Game, ReplayError, TaskSpec, Utterance};
use crate::catalog::ObjectType;
use crate::subgoal::{extract, ActionRecord, Subgoal};
use crate::task::check::{self, Report};
use crate::task::definition::{Cond, Definition, Determiner, Flag, ObjectsPart, Part, PartKind};
use crate::task::{Class, Task};
use crate::world::{Object, ObjectId, World};
use serde::{Deserialize, Serialize};
use serde_json::{json, Map, Value};
use std::collections::{BTreeMap, BTreeSet};

/// What changed about an object in a reference segment (records name each
/// property as TEACh's state changes do: `objectType`, `isDirty`, ...).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Change {
    /// `objectType`: the object is new, cut from another (a slice).
    Cut,
    /// `isDirty`.
    Dirty(bool),
    /// `isCooked`.
    Cooked(bool),
    /// `simbotIsBoiled`.
    Boiled(bool),
    /// `isFilledWithLiquid`.
    FilledWithLiquid(bool),
    /// `simbotIsFilledWithCoffee`.
    FilledWithCoffee(bool),
    /// `isToggled`.
    Toggled(bool),
    /// `isOpen`.
    Open(bool),
    /// `isPickedUp`.
    PickedUp(bool),
    /// `isBroken`.
    Broken(bool),
    /// `isUsedUp`.
    UsedUp(bool),
    /// `simbotLastParentReceptacle`: the type of the receptacle the agent last
    /// placed it on or in (`None`: picked up since).
    LastPlacedOn(Option<ObjectType>),
}

/// The flags whose changes are recorded, in a fixed order.
const FLAGS: [Flag; 10] = [
    Flag::Dirty,
    Flag::Cooked,
    Flag::Boiled,
    Flag::FilledWithLiquid,
    Flag::FilledWithCoffee,
    Flag::Toggled,
    Flag::Open,
    Flag::PickedUp,
    Flag::Broken,
    Flag::UsedUp,
];

impl Change {
    /// TEACh's name of the property.
    pub fn property(self) -> &'static str {
        match self {
            Change::Cut => "objectType",
            Change::LastPlacedOn(_) => "simbotLastParentReceptacle",
            c => c.flag().map_or("?", Flag::name),
        }
    }

    /// The new value of a boolean change.
    pub fn bool_value(self) -> Option<bool> {
        match self {
            Change::Dirty(v)
            | Change::Cooked(v)
            | Change::Boiled(v)
            | Change::FilledWithLiquid(v)
            | Change::FilledWithCoffee(v)
            | Change::Toggled(v)
            | Change::Open(v)
            | Change::PickedUp(v)
            | Change::Broken(v)
            | Change::UsedUp(v) => Some(v),
            Change::Cut | Change::LastPlacedOn(_) => None,
        }
    }

    /// The flag of a boolean change.
    fn flag(self) -> Option<Flag> {
        Some(match self {
            Change::Dirty(_) => Flag::Dirty,
            Change::Cooked(_) => Flag::Cooked,
            Change::Boiled(_) => Flag::Boiled,
            Change::FilledWithLiquid(_) => Flag::FilledWithLiquid,
            Change::FilledWithCoffee(_) => Flag::FilledWithCoffee,
            Change::Toggled(_) => Flag::Toggled,
            Change::Open(_) => Flag::Open,
            Change::PickedUp(_) => Flag::PickedUp,
            Change::Broken(_) => Flag::Broken,
            Change::UsedUp(_) => Flag::UsedUp,
            Change::Cut | Change::LastPlacedOn(_) => return None,
        })
    }

    fn of_flag(f: Flag, v: bool) -> Change {
        match f {
            Flag::Dirty => Change::Dirty(v),
            Flag::Cooked => Change::Cooked(v),
            Flag::Boiled => Change::Boiled(v),
            Flag::FilledWithLiquid => Change::FilledWithLiquid(v),
            Flag::FilledWithCoffee => Change::FilledWithCoffee(v),
            Flag::Toggled => Change::Toggled(v),
            Flag::Open => Change::Open(v),
            Flag::PickedUp => Change::PickedUp(v),
            Flag::Broken => Change::Broken(v),
            Flag::UsedUp => Change::UsedUp(v),
            Flag::Receptacle => Change::Cut, // never recorded: not in FLAGS
        }
    }

    /// The condition an object must meet besides its type (`None`: the type alone).
    pub fn cond(self) -> Option<Cond> {
        let is = |f, v| Some(Cond::Is(f, v));
        match self {
            Change::Cut => None,
            Change::Dirty(v) => is(Flag::Dirty, v),
            Change::Cooked(v) => is(Flag::Cooked, v),
            Change::Boiled(v) => is(Flag::Boiled, v),
            Change::FilledWithLiquid(v) => is(Flag::FilledWithLiquid, v),
            Change::FilledWithCoffee(v) => is(Flag::FilledWithCoffee, v),
            Change::Toggled(v) => is(Flag::Toggled, v),
            Change::Open(v) => is(Flag::Open, v),
            Change::PickedUp(v) => is(Flag::PickedUp, v),
            Change::Broken(v) => is(Flag::Broken, v),
            Change::UsedUp(v) => is(Flag::UsedUp, v),
            Change::LastPlacedOn(t) => Some(Cond::LastPlacedOn(t)),
        }
    }
}

/// "At least `count` live objects of `object_type` show `change` at the end."
///
/// Records hold it as `{"object_type", "property", "value", "count"}`, with
/// TEACh's property names; the value of `objectType` is the slice type, of
/// `simbotLastParentReceptacle` a receptacle type or null.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(try_from = "ExpectationRecord", into = "ExpectationRecord")]
pub struct Expectation {
    /// The object type (SinkBasin reads as Sink).
    pub object_type: ObjectType,
    /// The property and its value.
    pub change: Change,
    /// How many objects of the type changed that way in the reference.
    pub count: u32,
}

/// The record form of an [`Expectation`].
#[derive(Serialize, Deserialize)]
struct ExpectationRecord {
    object_type: ObjectType,
    property: String,
    value: serde_json::Value,
    count: u32,
}

impl From<Expectation> for ExpectationRecord {
    fn from(e: Expectation) -> Self {
        use serde_json::Value;
        let value = match e.change {
            Change::Cut => Value::from(e.object_type.name()),
            Change::LastPlacedOn(t) => t.map_or(Value::Null, |t| Value::from(t.name())),
            c => c.bool_value().map_or(Value::Null, Value::from),
        };
        ExpectationRecord {
            object_type: e.object_type,
            property: e.change.property().to_string(),
            value,
            count: e.count,
        }
    }
}

impl TryFrom<ExpectationRecord> for Expectation {
    type Error = String;
    fn try_from(r: ExpectationRecord) -> Result<Self, String> {
        let change = match r.property.as_str() {
            "objectType" => Change::Cut,
            "simbotLastParentReceptacle" => Change::LastPlacedOn(match &r.value {
                serde_json::Value::Null => None,
                serde_json::Value::String(s) => Some(
                    ObjectType::from_name(s).ok_or_else(|| format!("unknown object type {s:?}"))?,
                ),
                v => {
                    return Err(format!(
                        "simbotLastParentReceptacle: expected a type, got {v}"
                    ))
                }
            }),
            p => {
                let f = FLAGS
                    .iter()
                    .copied()
                    .find(|f| f.name() == p)
                    .ok_or_else(|| format!("unknown property {p:?}"))?;
                let v = r
                    .value
                    .as_bool()
                    .ok_or_else(|| format!("{p}: expected true or false, got {}", r.value))?;
                Change::of_flag(f, v)
            }
        };
        Ok(Expectation {
            object_type: r.object_type,
            change,
            count: r.count,
        })
    }
}

/// The checker's definition of a segment's expectations: one part per
/// expectation, asking `count` objects of its type with its property.
pub fn definition(expected: &[Expectation]) -> Definition {
    let parts = expected
        .iter()
        .map(|e| Part {
            name: format!("{} {:?}", e.object_type.name(), e.change),
            det: if e.count == 1 {
                Determiner::A
            } else {
                Determiner::N(e.count)
            },
            kind: PartKind::Objects(ObjectsPart {
                class: Class::Type(e.object_type),
                by_type: true,
                conds: e.change.cond().into_iter().collect(),
                shareable: false,
                describe_primary: e.change == Change::Cut,
                describe_conds: true,
            }),
        })
        .collect();
    Definition {
        name: "EDH".into(),
        params: vec![],
        anchor: None,
        parts,
        placements: vec![],
    }
}

/// The checker's report on `expected` in `w`.
pub fn report(w: &World, expected: &[Expectation]) -> Report {
    check::check(&definition(expected), w, 1)
}

/// EDH goal conditions (satisfied, total) in `w`.
pub fn conditions(w: &World, expected: &[Expectation]) -> (u32, u32) {
    let r = report(w, expected);
    (r.satisfied, r.total)
}

/// Whether every expectation is met in `w` (an instance with none is trivially met).
pub fn judge(w: &World, expected: &[Expectation]) -> bool {
    report(w, expected).success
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
    /// EDH goal conditions (satisfied, total) of `expected` at `start`.
    pub expected_init: (u32, u32),
    /// Task goal conditions (satisfied, total) at `start`.
    pub init_gc: (u32, u32),
    /// Task goal conditions (satisfied, total) at `end` of the reference.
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

/// A (type, property, value) the task's definition checks.
enum Fact {
    /// Objects of the class meet the condition.
    Has(Class, bool, Cond),
    /// A slice of this type exists.
    Cut(ObjectType),
    /// Objects of the head class rest on objects of the tail class.
    Placed((Class, bool), (Class, bool)),
}

/// Whether objects of type `t` are in `class` (by type, or by class membership,
/// where a slice belongs to the classes of what it was cut from).
fn type_in(class: &Class, by_type: bool, t: ObjectType) -> bool {
    if by_type {
        matches!(class, Class::Type(c) if c.task_class() == t.task_class())
    } else {
        class.matches(t.slice_source().unwrap_or(t))
    }
}

fn part_class(p: &Part) -> Option<(Class, bool)> {
    match &p.kind {
        PartKind::Objects(o) => Some((o.class.clone(), o.by_type)),
        PartKind::Task(d) => d.anchor_objects().map(|o| (o.class.clone(), o.by_type)),
    }
}

fn facts(def: &Definition, out: &mut Vec<Fact>) {
    for p in &def.parts {
        match &p.kind {
            PartKind::Objects(o) if !o.shareable => {
                if let Class::Type(t) = o.class {
                    if o.by_type && t.slice_source().is_some() {
                        out.push(Fact::Cut(t));
                    }
                }
                out.extend(
                    o.conds
                        .iter()
                        .map(|c| Fact::Has(o.class.clone(), o.by_type, *c)),
                );
            }
            PartKind::Objects(_) => {}
            PartKind::Task(d) => facts(d, out),
        }
    }
    for pl in &def.placements {
        let Some(tail) = def.part(&pl.tail).and_then(part_class) else {
            continue;
        };
        for (h, _) in &pl.heads {
            if let Some(head) = def.part(h).and_then(part_class) {
                out.push(Fact::Placed(head, tail.clone()));
            }
        }
    }
}

/// Whether a change of an object of type `t` contributes to the task of `def`:
/// the task checks that property with that value on objects of that type (a
/// slice it asks for was cut; an object it places went onto the kind of
/// receptacle it asks for).
pub fn contributes(def: &Definition, t: ObjectType, change: Change) -> bool {
    let mut fs = Vec::new();
    facts(def, &mut fs);
    fs.iter().any(|f| match (f, change) {
        (Fact::Cut(p), Change::Cut) => *p == t,
        (Fact::Placed((hc, hb), (tc, tb)), Change::LastPlacedOn(Some(r))) => {
            type_in(hc, *hb, t) && type_in(tc, *tb, r)
        }
        (Fact::Has(c, b, cond), ch) => ch.cond() == Some(*cond) && type_in(c, *b, t),
        _ => false,
    })
}

/// TEACh's "last parent receptacle" of an object, by id (see [`check::last_placed_on`]).
fn placed_on(w: &World, o: &Object) -> Option<Option<ObjectId>> {
    check::last_placed_on(w, o)
}

/// EDH expectations as TEACh's `state_changes` (`{"objects": {id: {property:
/// value}}}`), one made-up object per counted change, so that TEACh builds
/// the same check from them.
pub fn teach_state_changes(expected: &[Expectation]) -> Value {
    let mut objects = Map::new();
    let mut k = 0;
    for e in expected {
        for _ in 0..e.count {
            k += 1;
            let t = e.object_type;
            let id = match (t, t.slice_source()) {
                (ObjectType::SinkBasin, _) => format!("Sink|x{k}|0|0|SinkBasin"),
                (ObjectType::BathtubBasin, _) => format!("Bathtub|x{k}|0|0|BathtubBasin"),
                (t, Some(src)) => format!("{}|x{k}|0|0|{}_1", src.name(), t.name()),
                (t, None) => format!("{}|x{k}|0|0", t.name()),
            };
            let (prop, value) = match e.change {
                Change::Cut => ("objectType".to_string(), json!(t.name())),
                Change::LastPlacedOn(r) => (
                    "simbotLastParentReceptacle".to_string(),
                    r.map_or(Value::Null, |r| json!(format!("{}|r|0|0", r.name()))),
                ),
                c => (
                    c.property().to_string(),
                    c.bool_value().map_or(Value::Null, Value::from),
                ),
            };
            let mut m = Map::new();
            m.insert(prop, value);
            objects.insert(id, Value::Object(m));
        }
    }
    json!({ "objects": objects, "agents": {} })
}

/// Every change of a live object between world `a` (the segment's start) and
/// world `b` (its end), as (object type, change), objects in id order. A slice
/// cut during the segment is compared with what it was cut from. A property
/// that TEACh derives from another is recorded once: a boiling as boiled (not
/// also cooked), coffee as coffee (not also as a liquid).
pub fn changes(a: &World, b: &World) -> Vec<(ObjectType, Change)> {
    let mut out = Vec::new();
    for o in b.live() {
        let alive_in_a = |id: ObjectId| a.objects.get(id.index()).filter(|x| x.alive);
        let (base, cut) = match alive_in_a(o.id) {
            Some(x) => (x, false),
            None => match o.source.and_then(alive_in_a) {
                Some(x) => (x, true),
                None => continue,
            },
        };
        let mut ch = Vec::new();
        if cut {
            ch.push(Change::Cut);
        }
        for f in FLAGS {
            let v = check::flag(b, o, f);
            if check::flag(a, base, f) != v {
                ch.push(Change::of_flag(f, v));
            }
        }
        if ch.iter().any(|c| matches!(c, Change::Boiled(_))) {
            ch.retain(|c| !matches!(c, Change::Cooked(_)));
        }
        if ch.iter().any(|c| matches!(c, Change::FilledWithCoffee(_))) {
            ch.retain(|c| !matches!(c, Change::FilledWithLiquid(_)));
        }
        let now = placed_on(b, o);
        if now != placed_on(a, base) {
            if let Some(p) = now {
                ch.push(Change::LastPlacedOn(p.map(|p| b.obj(p).kind.task_class())));
            }
        }
        out.extend(ch.into_iter().map(|c| (o.kind, c)));
    }
    out
}

/// The expectations of a reference segment from world `a` to world `b`: its
/// changes that contribute to the task of `def`, counted per (type, change).
pub fn expectations(a: &World, b: &World, def: &Definition) -> Vec<Expectation> {
    let mut counts: BTreeMap<(ObjectType, Change), u32> = BTreeMap::new();
    for (t, c) in changes(a, b) {
        if contributes(def, t, c) {
            *counts.entry((t, c)).or_default() += 1;
        }
    }
    counts
        .into_iter()
        .map(|((object_type, change), count)| Expectation {
            object_type,
            change,
            count,
        })
        .collect()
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
            let expected = expectations(a, b, task.definition());
            // A segment whose expectations already hold where it starts would be
            // solved by stopping at once: no instance.
            if !expected.is_empty() && !judge(a, &expected) {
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
                    expected_init: conditions(a, &expected),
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
            assert_eq!(conditions(start.world(), &e.expected), e.expected_init);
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

    /// Asserts the checker's (success, satisfied, total) of `expected` in `w`
    /// (each value below is what TEACh's checker gives on the same objects and
    /// state changes; `HEARTH_TEACH_DUMP` as in the task tests).
    #[track_caller]
    fn expect(expected: &[Expectation], w: &World, want: (bool, u32, u32)) {
        if let Ok(path) = std::env::var("HEARTH_TEACH_DUMP") {
            use std::io::Write;
            let line = serde_json::json!({
                "case": std::panic::Location::caller().to_string(),
                "state_changes": teach_state_changes(expected),
                "objects": crate::task::export::teach_objects(w),
                "expected": [want.0, want.1, want.2],
            });
            let mut f = std::fs::OpenOptions::new()
                .create(true)
                .append(true)
                .open(path)
                .expect("dump file");
            writeln!(f, "{line}").expect("dump");
        }
        let r = report(w, expected);
        assert_eq!((r.success, r.satisfied, r.total), want, "{:#?}", r.subgoals);
    }

    fn ex(object_type: ObjectType, change: Change, count: u32) -> Expectation {
        Expectation {
            object_type,
            change,
            count,
        }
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
        let made = end
            .world()
            .live()
            .filter(|o| o.kind == ObjectType::TomatoSliced)
            .count();
        assert!(made > 1);
        let (edh, _) = cut(&game, &task).unwrap();
        let slicing = edh
            .iter()
            .find(|e| e.expected.iter().any(|x| x.change == Change::Cut))
            .expect("a segment that slices the tomato");
        let x = *slicing
            .expected
            .iter()
            .find(|x| x.change == Change::Cut)
            .unwrap();
        assert_eq!(x.object_type, ObjectType::TomatoSliced);
        assert_eq!(x.count as usize, made, "every slice cut counts");
        // Any tomato slices count, whoever made them.
        let mut w = replay_to(&game, slicing.start).world().clone();
        assert!(!judge(&w, &[x]));
        let p = w.find(ObjectType::CounterTop).unwrap();
        for _ in 0..made {
            let pos = w.obj(p).support_box().center();
            w.add(
                ObjectType::TomatoSliced,
                pos,
                0,
                crate::geom::Vec3::new(0.07, 0.015, 0.07),
                Some(p),
            );
        }
        assert!(judge(&w, &[x]));
    }

    #[test]
    fn partial_credit_counts_objects_of_the_type() {
        use crate::rules::testutil::{counter, kitchen, put_in};
        let mut w = kitchen();
        let c = counter(&mut w);
        let tomato = put_in(&mut w, ObjectType::Tomato, c);
        let cut3 = [ex(ObjectType::TomatoSliced, Change::Cut, 3)];
        // The whole tomato could still give every slice: one missing place, 0 met.
        expect(&cut3, &w, (false, 0, 3));
        put_in(&mut w, ObjectType::TomatoSliced, c);
        expect(&cut3, &w, (false, 1, 3));
        w.obj_mut(tomato).alive = false;
        put_in(&mut w, ObjectType::TomatoSliced, c);
        put_in(&mut w, ObjectType::TomatoSliced, c);
        expect(&cut3, &w, (true, 3, 3));
        // Two mugs must be clean: one is, the other meets its type only.
        let clean2 = [ex(ObjectType::Mug, Change::Dirty(false), 2)];
        let m1 = put_in(&mut w, ObjectType::Mug, c);
        let m2 = put_in(&mut w, ObjectType::Mug, c);
        w.obj_mut(m2).state.dirty = true;
        expect(&clean2, &w, (false, 3, 4));
        w.obj_mut(m2).state.dirty = false;
        expect(&clean2, &w, (true, 4, 4));
        // Both together: each expectation is checked on its own.
        let both = [cut3[0], clean2[0]];
        w.obj_mut(m1).state.dirty = true;
        expect(&both, &w, (false, 6, 7));
    }

    #[test]
    fn placements_count_only_what_the_agent_placed() {
        use crate::rules::testutil::{counter, kitchen, put_in};
        let mut w = kitchen();
        let c = counter(&mut w);
        let plate = put_in(&mut w, ObjectType::Plate, c);
        let on_counter = [ex(
            ObjectType::Plate,
            Change::LastPlacedOn(Some(ObjectType::CounterTop)),
            1,
        )];
        // A plate that was always on the counter was never placed there.
        expect(&on_counter, &w, (false, 1, 2));
        w.obj_mut(plate).state.placed = true;
        expect(&on_counter, &w, (true, 2, 2));
        // Held, it was last picked up.
        w.obj_mut(plate).parent = None;
        w.obj_mut(plate).state.placed = false;
        w.agent.held = Some(plate);
        expect(&on_counter, &w, (false, 1, 2));
    }

    #[test]
    fn changes_go_both_ways_and_only_the_tasks_are_kept() {
        use crate::rules::testutil::{counter, kitchen, put, put_in};
        let mut a = kitchen();
        let c = counter(&mut a);
        let fridge = put(&mut a, ObjectType::Fridge, [0.5, 0.0, 3.0], None);
        a.obj_mut(fridge).state.open = true;
        let basin = put_in(&mut a, ObjectType::SinkBasin, c);
        let mug = put_in(&mut a, ObjectType::Mug, c);
        a.obj_mut(mug).state.dirty = true;
        let apple = put_in(&mut a, ObjectType::Apple, c);
        let potato = put_in(&mut a, ObjectType::Potato, c);
        let mut b = a.clone();
        b.obj_mut(fridge).state.open = false;
        b.obj_mut(mug).state.dirty = false;
        b.obj_mut(mug).parent = Some(basin);
        b.obj_mut(mug).state.placed = true;
        b.obj_mut(apple).parent = None;
        b.agent.held = Some(apple);
        b.obj_mut(potato).state.cooked = true;
        b.obj_mut(potato).state.boiled = true;
        let ch = changes(&a, &b);
        assert_eq!(
            ch,
            vec![
                (ObjectType::Fridge, Change::Open(false)),
                (ObjectType::Mug, Change::Dirty(false)),
                (
                    ObjectType::Mug,
                    Change::LastPlacedOn(Some(ObjectType::Sink))
                ),
                (ObjectType::Apple, Change::PickedUp(true)),
                (ObjectType::Apple, Change::LastPlacedOn(None)),
                // Boiling is recorded as boiled, not also as cooked.
                (ObjectType::Potato, Change::Boiled(true)),
            ]
        );
        let coffee = Task::new("Coffee", &[]).unwrap();
        let kept = expectations(&a, &b, coffee.definition());
        assert_eq!(kept, vec![ex(ObjectType::Mug, Change::Dirty(false), 1)]);
        let boil = Task::new("Boil X", &["Potato".into()]).unwrap();
        let kept = expectations(&a, &b, boil.definition());
        assert_eq!(kept, vec![ex(ObjectType::Potato, Change::Boiled(true), 1)]);
        let put_all =
            Task::new("Put All X On Y", &["Mug", "in", "Sink"].map(String::from)).unwrap();
        let kept = expectations(&a, &b, put_all.definition());
        assert_eq!(
            kept,
            vec![ex(
                ObjectType::Mug,
                Change::LastPlacedOn(Some(ObjectType::Sink)),
                1
            )]
        );
    }

    #[test]
    fn expectations_serialize_with_teachs_property_names() {
        let e = ex(ObjectType::Mug, Change::FilledWithCoffee(true), 2);
        let j = serde_json::to_value(e).unwrap();
        assert_eq!(
            j,
            serde_json::json!({"object_type": "Mug", "property": "simbotIsFilledWithCoffee",
                               "value": true, "count": 2})
        );
        let back: Expectation = serde_json::from_value(j).unwrap();
        assert_eq!(back, e);
        let cut = serde_json::to_value(ex(ObjectType::AppleSliced, Change::Cut, 1)).unwrap();
        assert_eq!(
            (&cut["property"], &cut["value"]),
            (&"objectType".into(), &"AppleSliced".into())
        );
        let on = ex(
            ObjectType::Mug,
            Change::LastPlacedOn(Some(ObjectType::Sink)),
            1,
        );
        let j = serde_json::to_value(on).unwrap();
        assert_eq!(j["value"], "Sink");
        assert_eq!(serde_json::from_value::<Expectation>(j).unwrap(), on);
        let off = ex(ObjectType::Fridge, Change::Open(false), 1);
        let j = serde_json::to_value(off).unwrap();
        assert_eq!(
            (&j["property"], &j["value"]),
            (&"isOpen".into(), &false.into())
        );
        assert_eq!(serde_json::from_value::<Expectation>(j).unwrap(), off);
        let bad = serde_json::json!({"object_type": "Mug", "property": "isShiny", "value": true, "count": 1});
        let e = serde_json::from_value::<Expectation>(bad)
            .unwrap_err()
            .to_string();
        assert!(e.contains("unknown property \"isShiny\""), "{e}");
    }
}
