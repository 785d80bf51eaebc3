//! Turning a task into expert steps and running them: [`solve`] completes a
//! [`Task`] in a live [`Sim`] with an [`Expert`], for all 12 TEACh families.
//!
//! The solver walks the task definition (components, relations, sub-tasks)
//! rather than hand-coding families, and works in stages: each stage plans a
//! few steps from the live world with the expert's planners
//! ([`crate::expert::plan`]), runs them, and re-reads the world. Staging is
//! what makes slicing plannable: slice products get their ids only when the
//! Slice action runs, so the stage after a slice picks the new slices by type.
//!
//! Per definition: first each component that relations target as one chosen
//! instance (the plate, the one Y) is chosen (ranked: already holding the most
//! placed objects, fewest unmet properties, easiest to get at, nearest, lower
//! id), given its properties (rinsed when dirty) and, in a Breakfast, put on
//! the serving receptacle; then every other component gets its objects
//! (slicing sources while too few slices exist), their properties (clean,
//! toasted or microwaved, boiled, coffee, watered) and their placement. Every
//! object fills one slot of the whole task (`used`), so Breakfast copies take
//! distinct objects. Boiling tries the stove (a pot of water on a burner) and
//! falls back to a bowl of water in the microwave, restoring the snapshot
//! between the two; a top-level task whose run fails retries with the next
//! instance candidate (at most [`RETRIES`] times).
//!
//! Half-done states (an EDH segment starts wherever the reference was): objects
//! already in place with their properties are kept; a plate that has no room
//! left is cleared of what the task does not need, and failing that emptied and
//! packed again from the largest object down; a serving receptacle that is full
//! gives way to another of its type; a cluttered basin is emptied before a
//! rinse. [`solve_edh`] then makes each expected state change still unmet.
//!
//! Invariant: the same world, task and expert mode give the same actions.
//!
//! Census (`tests::census_all_families`, ignored, about a minute in release:
//! kitchens 1-30 for the kitchen families, every room for Water Plant, Clean
//! All X and the Put All families, two seeds each; solved / sampled, mean
//! actions Shortest / HumanLike): Water Plant 97% 30/77, Coffee 98% 24/89,
//! Clean All X 89% 20/89, Put All X On Y 98% 20/57, Put All X In One Y 98%
//! 20/57, Boil X 85% 38/165, Plate Of Toast 97% 43/194, N Slices 93% 42/162,
//! N Cooked Slices 95% 65/322, Sandwich 95% 107/488, Salad 90% 78/344,
//! Breakfast 90% 108/477. The failures are objects no pose reaches (inside or
//! behind furniture); the generator drops them.

#[cfg(test)]
mod tests;

use crate::benchmark::edh::{self, Change, Expectation};
use crate::catalog::{Affordances, ObjectType};
use crate::dialog::PlanStep;
use crate::expert::plan::access_cost;
use crate::expert::{
    plan_boil_microwave, plan_boil_stove, plan_clean, plan_clean_cleared, plan_clean_in,
    plan_coffee, plan_cook, plan_cook_stove, plan_fill, plan_hold, plan_pick_and_place,
    plan_repack, plan_slice, plan_toast, plan_water, Expert, ExpertError, Mode, Step,
};
use crate::sim::{Sim, StepResult};
use crate::subgoal::{Subgoal, Verb};
use crate::task::check::cond_holds;
use crate::task::{Class, Component, Count, Prop, Target, Task, TaskDef};
use crate::world::{Liquid, ObjectId, World};
use std::collections::{BTreeMap, BTreeSet};

/// How many more instance candidates a failed top-level run tries.
pub const RETRIES: usize = 2;

/// Why a task could not be solved: the stage and the reason.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SolveError {
    /// No plan for a stage (a missing object, tool or fixture).
    #[error("stage {stage}: no plan: {why}")]
    NoPlan {
        /// The stage.
        stage: String,
        /// What was missing.
        why: String,
    },
    /// A planned step failed when run.
    #[error("stage {stage}: {error}")]
    Step {
        /// The stage.
        stage: String,
        /// The expert's failure.
        error: Box<ExpertError>,
    },
    /// Every stage ran but goal conditions are still unmet.
    #[error("every stage ran but only {0} of {1} goal conditions hold")]
    Unsatisfied(u32, u32),
}

/// The expert steps that complete `task` from state `world`, if it can be
/// solved: [`solve`] run with a shortest-path expert in a copy of the world,
/// returning the steps it executed. Replaying them from `world` repeats the
/// same run (slices get the same ids since the simulator is deterministic).
pub fn plan_task(task: &Task, world: &World) -> Option<Vec<Step>> {
    plan(task, world, false).map(|(steps, _)| steps)
}

/// [`plan_task`] that also returns the steps as a commander describes them: for
/// each step on an object of a task class, its subgoal, the initial-world object it
/// stands for (a slice names its source) and the action index where it starts in
/// the shortest-path run.
pub fn plan_task_traced(task: &Task, world: &World) -> Option<(Vec<Step>, Vec<PlanStep>)> {
    plan(task, world, true)
}

/// The shortest-path solution of `task` from `world`, traced when `trace`.
fn plan(task: &Task, world: &World, trace: bool) -> Option<(Vec<Step>, Vec<PlanStep>)> {
    let mut sim = Sim::from_world(world.clone());
    let mut expert = Expert::new(Mode::Shortest);
    let mut s = Solver::new(&mut sim, &mut expert);
    s.trace = trace.then(|| Trace {
        initial: world.clone(),
        plan: Vec::new(),
    });
    s.top(task).ok()?;
    let plan = s
        .trace
        .take()
        .map_or_else(Vec::new, |t| t.plan.into_iter().flatten().collect());
    Some((s.steps, plan))
}

/// Same as [`solve`] (the staged runner: plan a stage, run it, re-read the world).
pub fn plan_task_staged(
    task: &Task,
    sim: &mut Sim,
    expert: &mut Expert,
) -> Result<Vec<StepResult>, SolveError> {
    solve(task, sim, expert)
}

/// Completes `task` in `sim` with `expert`, stage by stage; returns every
/// action's result, or the stage that failed and why. On success the task is
/// satisfied in `sim.world()`.
pub fn solve(
    task: &Task,
    sim: &mut Sim,
    expert: &mut Expert,
) -> Result<Vec<StepResult>, SolveError> {
    let mut s = Solver::new(sim, expert);
    s.top(task)?;
    Ok(s.log)
}

/// Completes an EDH segment in `sim`: the task as [`solve`] does (a failure
/// there is not final), then each expected state change still unmet (a dish
/// cleaned, an object placed on a receptacle type, an appliance switched, ...)
/// on objects of its type. Returns every action's result once the
/// expectations hold, else why not.
pub fn solve_edh(
    task: &Task,
    expected: &[Expectation],
    sim: &mut Sim,
    expert: &mut Expert,
) -> Result<Vec<StepResult>, SolveError> {
    let mut s = Solver::new(sim, expert);
    let first = s.top(task).err();
    for _ in 0..2 {
        if edh::judge(s.w(), expected) {
            return Ok(s.log);
        }
        for e in expected {
            s.meet(e);
        }
    }
    if edh::judge(s.w(), expected) {
        return Ok(s.log);
    }
    let (sat, total) = edh::conditions(s.w(), expected);
    Err(first.unwrap_or(SolveError::Unsatisfied(sat, total)))
}

fn verb_of(step: Step) -> Verb {
    match step {
        Step::Goto(_) => Verb::Navigate,
        Step::Pickup(_) => Verb::Pickup,
        Step::Place(_) | Step::PutDown(_) => Verb::Place,
        Step::Open(_) => Verb::Open,
        Step::Close(_) => Verb::Close,
        Step::ToggleOn(_) => Verb::ToggleOn,
        Step::ToggleOff(_) => Verb::ToggleOff,
        Step::Slice(_) => Verb::Slice,
        Step::Pour(_) => Verb::Pour,
    }
}

/// The task class of the object a step acts on in `world`, if it exists.
pub(crate) fn target_class(world: &World, step: Step) -> Option<ObjectType> {
    world
        .objects
        .get(step.target().index())
        .map(|o| o.kind.task_class())
}

/// A step as a commander describes it, once it has run (`now`): its subgoal on
/// the target's task `class` (looked up before it ran), the initial-world object
/// it stands for and the action index `at` where it started; `None` for a step on
/// no object of a task class.
pub(crate) fn plan_step(
    initial: &World,
    class: Option<ObjectType>,
    now: &World,
    step: Step,
    at: u32,
) -> Option<PlanStep> {
    let object = initial_object(initial, now, step.target())?;
    Some(PlanStep {
        subgoal: Subgoal {
            verb: verb_of(step),
            class: class?,
        },
        object,
        at,
    })
}

/// The initial-world object a step's target stands for: itself, or for an object
/// created during the game (a slice) the nearest initial object that has since
/// died (its sliced source).
fn initial_object(initial: &World, now: &World, id: ObjectId) -> Option<ObjectId> {
    if id.index() < initial.objects.len() {
        return Some(id);
    }
    let pos = now.objects.get(id.index())?.pos;
    initial
        .live()
        .filter(|o| !now.obj(o.id).alive)
        .min_by(|a, b| a.pos.distance(pos).total_cmp(&b.pos.distance(pos)))
        .map(|o| o.id)
}

/// The staged solver's state.
struct Solver<'a> {
    sim: &'a mut Sim,
    expert: &'a mut Expert,
    log: Vec<StepResult>,
    steps: Vec<Step>,
    /// Objects already filling a slot of the task.
    used: BTreeSet<ObjectId>,
    /// Instance candidates excluded after a failed run.
    skip: BTreeSet<ObjectId>,
    /// The instances and objects chosen in the current run (initial objects only).
    chosen: Vec<ObjectId>,
    /// How many objects the initial world had (later ids are slices).
    base: usize,
    /// The commander's view of the steps run, when asked for.
    trace: Option<Trace>,
}

/// What [`plan_task_traced`] records: one entry per step in `steps` (cut back
/// with it when a stage is undone), `None` for a step on no initial object.
struct Trace {
    initial: World,
    plan: Vec<Option<PlanStep>>,
}

fn no_plan(stage: &str, why: &str) -> SolveError {
    SolveError::NoPlan {
        stage: stage.to_string(),
        why: why.to_string(),
    }
}

impl<'a> Solver<'a> {
    fn new(sim: &'a mut Sim, expert: &'a mut Expert) -> Solver<'a> {
        Solver {
            sim,
            expert,
            log: Vec::new(),
            steps: Vec::new(),
            used: BTreeSet::new(),
            skip: BTreeSet::new(),
            chosen: Vec::new(),
            base: 0,
            trace: None,
        }
    }

    /// Cuts the log, the steps and the trace back to `nlog` actions and `nsteps` steps.
    fn truncate(&mut self, nlog: usize, nsteps: usize) {
        self.log.truncate(nlog);
        self.steps.truncate(nsteps);
        if let Some(t) = &mut self.trace {
            t.plan.truncate(nsteps);
        }
    }
    fn w(&self) -> &World {
        self.sim.world()
    }

    /// Solves the whole task, retrying with other instances on failure.
    fn top(&mut self, task: &Task) -> Result<(), SolveError> {
        let snap = self.sim.snapshot();
        let (nlog, nsteps) = (self.log.len(), self.steps.len());
        self.base = self.w().objects.len();
        let mut last = None;
        for _ in 0..=RETRIES {
            self.used.clear();
            self.chosen.clear();
            let r = self.solve_def(task.def(), None).and_then(|_| {
                if task.is_satisfied(self.w()) {
                    Ok(())
                } else {
                    let (s, t) = task.goal_conditions(self.w());
                    Err(SolveError::Unsatisfied(s, t))
                }
            });
            match r {
                Ok(()) => return Ok(()),
                Err(e) => {
                    last.get_or_insert(e);
                }
            }
            if self.chosen.is_empty() || !task.def().subtasks.is_empty() {
                break;
            }
            self.skip.extend(self.chosen.iter().copied());
            self.sim.restore(&snap);
            self.truncate(nlog, nsteps);
        }
        Err(last.unwrap_or(SolveError::Unsatisfied(0, 0)))
    }

    /// Runs planned steps as stage `stage`.
    fn run(&mut self, stage: &str, steps: Option<Vec<Step>>) -> Result<(), SolveError> {
        let steps = steps.ok_or_else(|| no_plan(stage, "a needed tool or fixture is missing"))?;
        if self.trace.is_some() {
            return self.run_traced(stage, steps);
        }
        match self.expert.run(self.sim, &steps) {
            Ok(r) => {
                self.log.extend(r);
                self.steps.extend(steps);
                Ok(())
            }
            Err(e) => {
                self.log.extend(e.results.iter().cloned());
                self.steps.extend(&steps[..e.index]);
                Err(SolveError::Step {
                    stage: stage.to_string(),
                    error: Box::new(e),
                })
            }
        }
    }

    /// [`Solver::run`] one step at a time (the same actions: the expert keeps its
    /// state between calls), tracing each step.
    fn run_traced(&mut self, stage: &str, steps: Vec<Step>) -> Result<(), SolveError> {
        let mut results = Vec::new();
        for (index, &step) in steps.iter().enumerate() {
            let class = target_class(self.w(), step);
            let at = (self.log.len() + results.len()) as u32;
            match self.expert.run(self.sim, &[step]) {
                Ok(r) => results.extend(r),
                Err(e) => {
                    results.extend(e.results);
                    self.log.extend(results.iter().cloned());
                    self.steps.extend(&steps[..index]);
                    return Err(SolveError::Step {
                        stage: stage.to_string(),
                        error: Box::new(ExpertError {
                            index,
                            results,
                            ..e
                        }),
                    });
                }
            }
            let t = self.trace.as_mut().expect("tracing");
            t.plan
                .push(plan_step(&t.initial, class, self.sim.world(), step, at));
            self.steps.push(step);
        }
        self.log.extend(results);
        Ok(())
    }

    /// Tries alternative plans, restoring the state between them.
    fn run_alts(&mut self, stage: &str, alts: Vec<Option<Vec<Step>>>) -> Result<(), SolveError> {
        let snap = self.sim.snapshot();
        let (nlog, nsteps) = (self.log.len(), self.steps.len());
        let mut last = no_plan(stage, "no alternative applies");
        for alt in alts.into_iter().flatten() {
            match self.run(stage, Some(alt)) {
                Ok(()) => return Ok(()),
                Err(e) => last = e,
            }
            self.sim.restore(&snap);
            self.truncate(nlog, nsteps);
        }
        Err(last)
    }

    /// Solves one definition; roots go on `serve` when given.
    fn solve_def(
        &mut self,
        def: &TaskDef,
        serve: Option<(ObjectId, Class)>,
    ) -> Result<(), SolveError> {
        let mut inst: BTreeMap<String, ObjectId> = BTreeMap::new();
        let targeted: Vec<&str> = def
            .relations
            .iter()
            .filter_map(|r| match &r.y {
                Target::Instance(y) | Target::Any(y) => Some(y.as_str()),
                Target::Class(_) => None,
            })
            .collect();
        // Objects of the other components that a chosen instance should already hold.
        let placed: Vec<&Component> = def
            .components
            .iter()
            .filter(|c| !targeted.contains(&c.name.as_str()))
            .collect();
        for c in def
            .components
            .iter()
            .filter(|c| targeted.contains(&c.name.as_str()))
        {
            let id = self.choose_instance(c, &placed)?;
            self.used.insert(id);
            self.chosen.push(id);
            self.ensure_props(c, id)?;
            if def.root.as_deref() == Some(c.name.as_str()) {
                self.serve(id, &serve)?;
            }
            inst.insert(c.name.clone(), id);
        }
        for c in &placed {
            let rel = def.relations.iter().find(|r| r.x == c.name);
            let target = match rel {
                None => None,
                Some(r) => {
                    let t = match &r.y {
                        Target::Instance(y) | Target::Any(y) => inst.get(y).copied(),
                        Target::Class(k) => self.rank(k, &[], &[], None).first().copied(),
                    };
                    Some(t.ok_or_else(|| no_plan(&c.name, "no target"))?)
                }
            };
            let ids = self.acquire(c, target)?;
            for id in ids {
                self.ensure_props(c, id)?;
                if let Some(target) = target {
                    if self.w().obj(id).parent != Some(target) {
                        let alts = self.place_alts(id, target, &placed);
                        self.run_alts(&format!("place {}", c.name), alts)?;
                    }
                }
                if def.root.as_deref() == Some(c.name.as_str()) {
                    self.serve(id, &serve)?;
                }
            }
        }
        if !def.subtasks.is_empty() {
            let mut server = None;
            for sub in &def.subtasks {
                let s = match (&sub.serve, server) {
                    (Some(_), Some(s)) => Some(s),
                    (Some((_, k)), None) => {
                        let id = *self
                            .rank(k, &[], &[], None)
                            .first()
                            .ok_or_else(|| no_plan("serve", "no serving receptacle"))?;
                        server = Some(id);
                        Some(id)
                    }
                    (None, _) => None,
                };
                let serve = s.zip(sub.serve.as_ref().map(|(_, k)| k.clone()));
                for _ in 0..sub.copies {
                    self.solve_def(&sub.def, serve.clone())?;
                }
            }
        }
        Ok(())
    }

    /// Makes expectation `e` hold on enough objects of its type, as far as a
    /// plan exists (changes that cannot be planned, such as getting a dish
    /// dirty, are left).
    fn meet(&mut self, e: &Expectation) {
        let ty = e.object_type.task_class();
        let Some(cond) = e.change.cond() else {
            // A slice type that must exist: cut another source.
            let have = self.w().live().filter(|o| o.kind == e.object_type).count();
            if have < e.count as usize {
                if let Some(src) = e.object_type.slice_source() {
                    if let Some(&t) = self.rank(&Class::Type(src), &[], &[], None).first() {
                        let steps = plan_slice(self.w(), t);
                        let _ = self.run("meet", steps);
                    }
                }
            }
            return;
        };
        let holds = |w: &World, o: &crate::world::Object| cond_holds(w, o, cond);
        for _ in 0..e.count {
            let w = self.w();
            let of_type = |o: &&crate::world::Object| o.kind.task_class() == ty;
            let have = w.live().filter(of_type).filter(|o| holds(w, o)).count();
            if have >= e.count as usize {
                return;
            }
            // Objects of the type that lack the change, unused ones holding
            // nothing first, then nearest; the first three are tried.
            let here = w.agent.position();
            let mut cands: Vec<(bool, f32, ObjectId)> = w
                .live()
                .filter(of_type)
                .filter(|o| !holds(w, o))
                .map(|o| {
                    let busy = self.used.contains(&o.id) || w.children(o.id).next().is_some();
                    (busy, o.center().distance_xz(here), o.id)
                })
                .collect();
            cands.sort_by(|a, b| a.0.cmp(&b.0).then(a.1.total_cmp(&b.1)).then(a.2.cmp(&b.2)));
            let met = cands
                .into_iter()
                .take(3)
                .any(|(_, _, id)| self.meet_one(e.change, id));
            if !met {
                return;
            }
        }
    }

    /// Gives object `id` change `c`; whether that worked (the state is
    /// restored when it did not).
    fn meet_one(&mut self, c: Change, id: ObjectId) -> bool {
        let alts = match c {
            Change::Dirty(false) => self.clean_alts(id),
            c => vec![self.meet_plan(c, id)],
        };
        self.run_alts("meet", alts).is_ok()
    }

    /// A plan that gives `id` change `c`, if one exists.
    fn meet_plan(&self, c: Change, id: ObjectId) -> Option<Vec<Step>> {
        let w = self.w();
        match c {
            Change::Cooked(true) if w.obj(id).kind == ObjectType::BreadSliced => plan_toast(w, id),
            Change::Cooked(true) => plan_cook(w, id),
            Change::FilledWithLiquid(true) => plan_fill(w, id),
            Change::FilledWithCoffee(true) => plan_coffee(w, id),
            Change::Toggled(v) => Some(vec![if v {
                Step::ToggleOn(id)
            } else {
                Step::ToggleOff(id)
            }]),
            Change::Open(v) => Some(vec![if v { Step::Open(id) } else { Step::Close(id) }]),
            Change::PickedUp(true) => Some(plan_hold(w, id)),
            Change::LastPlacedOn(Some(r)) => {
                let near = w.obj(id).center();
                crate::expert::plan::nearest(w, &[r], near).map(|t| plan_pick_and_place(w, id, t))
            }
            _ => None,
        }
    }

    /// Puts a root object on the serving receptacle (unless on one of its class).
    fn serve(&mut self, id: ObjectId, serve: &Option<(ObjectId, Class)>) -> Result<(), SolveError> {
        let Some((s, k)) = serve else { return Ok(()) };
        let w = self.w();
        if w.obj(id).parent.is_some_and(|p| k.matches(w.obj(p).kind)) {
            return Ok(());
        }
        // Any instance of the serving class will do: the chosen one first, then
        // the others (a counter may be too cluttered to take a plate).
        let mut alts = vec![Some(plan_pick_and_place(w, id, *s))];
        for other in self
            .rank(k, &[], &[], None)
            .into_iter()
            .filter(|o| o != s)
            .take(3)
        {
            alts.push(Some(plan_pick_and_place(w, id, other)));
        }
        self.run_alts("serve", alts)
    }

    /// Ways to put `id` on `target`: directly; after moving away what no
    /// component of `placed` needs; after taking everything off and packing it
    /// again with `id` first. The last two only for a movable receptacle (a
    /// plate), whose contents go aside on what it stands on.
    fn place_alts(
        &self,
        id: ObjectId,
        target: ObjectId,
        placed: &[&Component],
    ) -> Vec<Option<Vec<Step>>> {
        let w = self.w();
        let mut alts = vec![Some(plan_pick_and_place(w, id, target))];
        let t = w.obj(target);
        let Some(aside) = t.parent.filter(|_| t.kind.has(Affordances::PICKUPABLE)) else {
            return alts;
        };
        let movable = |o: &&crate::world::Object| o.kind.has(Affordances::PICKUPABLE);
        let (keep, clutter): (Vec<ObjectId>, Vec<ObjectId>) = w
            .children(target)
            .filter(movable)
            .map(|o| o.id)
            .partition(|&o| placed.iter().any(|p| p.class.matches(w.obj(o).kind)));
        if !clutter.is_empty() {
            alts.push(Some(plan_repack(w, id, target, &clutter, &[], aside)));
        }
        if !keep.is_empty() {
            // Largest footprint first packs best.
            let mut back = keep;
            let area = |o: ObjectId| {
                let s = w.obj(o).size;
                s.x * s.z
            };
            back.sort_by(|a, b| area(*b).total_cmp(&area(*a)).then(a.cmp(b)));
            alts.push(Some(plan_repack(w, id, target, &clutter, &back, aside)));
        }
        alts
    }

    /// Live, unused objects of class `k`, best first: holding the most objects
    /// of `placed`, fewest unmet `props`, easiest to get at, nearest, lower id.
    fn rank(
        &self,
        k: &Class,
        props: &[Prop],
        placed: &[&Component],
        on: Option<ObjectId>,
    ) -> Vec<ObjectId> {
        let w = self.w();
        let here = w.agent.position();
        let mut c: Vec<(bool, i64, usize, u32, f32, ObjectId)> = w
            .live()
            .filter(|o| {
                k.matches(o.kind) && !self.used.contains(&o.id) && !self.skip.contains(&o.id)
            })
            .map(|o| {
                let held = w
                    .children(o.id)
                    .filter(|ch| placed.iter().any(|p| p.class.matches(ch.kind)))
                    .count() as i64;
                let unmet = props.iter().filter(|p| !p.holds(o)).count();
                let d = o.center().distance_xz(here);
                let done = on.is_some() && o.parent == on && unmet == 0;
                (!done, -held, unmet, access_cost(w, o.id), d, o.id)
            })
            .collect();
        c.sort_by(|a, b| {
            (a.0, a.1, a.2, a.3)
                .cmp(&(b.0, b.1, b.2, b.3))
                .then(a.4.total_cmp(&b.4))
                .then(a.5.cmp(&b.5))
        });
        c.into_iter().map(|x| x.5).collect()
    }

    fn choose_instance(
        &self,
        c: &Component,
        placed: &[&Component],
    ) -> Result<ObjectId, SolveError> {
        self.rank(&c.class, &c.props, placed, None)
            .into_iter()
            .find(|id| !self.skip.contains(id))
            .ok_or_else(|| no_plan(&c.name, "no instance of the class"))
    }

    /// The objects filling component `c`'s slots, slicing sources as needed.
    /// Objects already on `on` with their properties come first.
    fn acquire(
        &mut self,
        c: &Component,
        on: Option<ObjectId>,
    ) -> Result<Vec<ObjectId>, SolveError> {
        let n = match c.count {
            Count::A => 1,
            Count::N(n) => n as usize,
            Count::All => {
                let w = self.w();
                return Ok(w
                    .live()
                    .filter(|o| c.class.matches(o.kind))
                    .map(|o| o.id)
                    .collect());
            }
        };
        let mut guard = 0;
        loop {
            let have = self.rank(&c.class, &c.props, &[], on);
            if have.len() >= n {
                let ids: Vec<ObjectId> = have.into_iter().take(n).collect();
                self.used.extend(ids.iter().copied());
                let base = self.base;
                self.chosen
                    .extend(ids.iter().copied().filter(|i| i.index() < base));
                return Ok(ids);
            }
            guard += 1;
            let source = match &c.class {
                Class::Type(t) => t.slice_source(),
                Class::Set(..) => None,
            };
            let Some(src) = source.filter(|_| guard <= 4) else {
                return Err(no_plan(&c.name, "too few objects of the class"));
            };
            let target = *self
                .rank(&Class::Type(src), &[], &[], None)
                .first()
                .ok_or_else(|| no_plan(&c.name, "nothing to slice"))?;
            let steps = plan_slice(self.w(), target);
            self.run(&format!("slice {}", src.name()), steps)?;
        }
    }

    /// Gives `id` the properties of component `c`.
    fn ensure_props(&mut self, c: &Component, id: ObjectId) -> Result<(), SolveError> {
        for p in &c.props {
            let o = self.w().obj(id);
            if p.holds(o) {
                continue;
            }
            let w = self.w();
            let stage = format!("{:?} {}", p, c.name);
            match p {
                Prop::Clean => {
                    let alts = self.clean_alts(id);
                    self.run_alts(&stage, alts)?
                }
                Prop::Cooked if o.kind == ObjectType::BreadSliced => {
                    self.run(&stage, plan_toast(w, id))?
                }
                Prop::Cooked => {
                    let mut alts = vec![plan_cook(w, id)];
                    alts.extend(self.stove_alts(ObjectType::Pan, |pan, b| {
                        Some(plan_cook_stove(w, id, pan, b))
                    }));
                    self.run_alts(&stage, alts)?
                }
                Prop::Boiled => self.boil(id)?,
                Prop::FilledWith(Liquid::Coffee) => self.run(&stage, plan_coffee(w, id))?,
                Prop::FilledWith(_) | Prop::FilledWithLiquid => {
                    self.run(&stage, plan_fill(w, id))?
                }
                Prop::Watered => {
                    let alts = self
                        .water_containers()
                        .into_iter()
                        .take(3)
                        .map(|can| plan_water(w, can, id))
                        .collect();
                    self.run_alts(&stage, alts)?
                }
                Prop::ToggledOn | Prop::Open | Prop::Sliced => {
                    return Err(no_plan(&stage, "property not plannable"))
                }
            }
        }
        // Make sure the object is free to move on (a later Place needs it held or reachable).
        Ok(())
    }

    /// Pickupable fillable containers for watering, best first: full ones,
    /// easiest to get at, nearest, lower id.
    fn water_containers(&self) -> Vec<ObjectId> {
        let w = self.w();
        let here = w.agent.position();
        let mut c: Vec<(bool, u32, f32, ObjectId)> = w
            .live()
            .filter(|o| {
                o.kind.has(Affordances::PICKUPABLE)
                    && o.kind.has(Affordances::FILLABLE)
                    && !self.used.contains(&o.id)
            })
            .map(|o| {
                let empty = o.state.liquid.is_none();
                (
                    empty,
                    access_cost(w, o.id),
                    o.center().distance_xz(here),
                    o.id,
                )
            })
            .collect();
        c.sort_by(|a, b| {
            (a.0, a.1)
                .cmp(&(b.0, b.1))
                .then(a.2.total_cmp(&b.2))
                .then(a.3.cmp(&b.3))
        });
        c.into_iter().map(|x| x.3).collect()
    }

    /// Boils `id`: a pot of water on a burner, else a bowl of water in the microwave.
    fn boil(&mut self, id: ObjectId) -> Result<(), SolveError> {
        let w = self.w();
        let first = |k: ObjectType| self.rank(&Class::Type(k), &[], &[], None).into_iter();
        let mut alts = self.stove_alts(ObjectType::Pot, |pot, b| plan_boil_stove(w, id, pot, b));
        for bowl in first(ObjectType::Bowl).take(2) {
            alts.push(plan_boil_microwave(w, id, bowl));
        }
        self.run_alts("boil", alts)
    }

    /// Plans `f(vessel, burner)` for the first two vessels of kind `vessel`,
    /// each on the burner it sits on or else the first free burner.
    fn stove_alts(
        &self,
        vessel: ObjectType,
        f: impl Fn(ObjectId, ObjectId) -> Option<Vec<Step>>,
    ) -> Vec<Option<Vec<Step>>> {
        let w = self.w();
        let first = |k: ObjectType| self.rank(&Class::Type(k), &[], &[], None).into_iter();
        let burners: Vec<ObjectId> = first(ObjectType::StoveBurner).collect();
        let free = burners
            .iter()
            .copied()
            .find(|b| w.children(*b).next().is_none());
        first(vessel)
            .take(2)
            .filter_map(|v| {
                let on = w.obj(v).parent.filter(|p| burners.contains(p));
                on.or(free).map(|b| f(v, b))
            })
            .collect()
    }

    /// Cleaning plans: the expert's own choice of basin first, then every
    /// basin by distance, then the cluttered ones cleared out.
    fn clean_alts(&self, id: ObjectId) -> Vec<Option<Vec<Step>>> {
        let w = self.w();
        let near = w.obj(id).center();
        let mut basins: Vec<(f32, ObjectId)> = w
            .live()
            .filter(|o| matches!(o.kind, ObjectType::SinkBasin | ObjectType::BathtubBasin))
            .map(|o| (o.center().distance_xz(near), o.id))
            .collect();
        basins.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        let mut alts = vec![plan_clean(w, id)];
        alts.extend(basins.iter().map(|(_, b)| plan_clean_in(w, id, *b)));
        // Then each basin again with its clutter moved out first.
        alts.extend(
            basins
                .iter()
                .filter(|(_, b)| w.children(*b).any(|c| c.id != id))
                .map(|(_, b)| plan_clean_cleared(w, id, *b)),
        );
        alts
    }
}
