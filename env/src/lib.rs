//! # hearth-env: the Hearth household simulator
//!
//! A deterministic, headless reimplementation of the parts of AI2-THOR that the
//! TEACh benchmark uses. The pipeline, one module per stage:
//!
//! ```text
//! floorplan id + seed -> scene::generate -> World (symbolic state)
//!                                        -> physics::Physics (rapier colliders; queries only)
//! Sim::step(action) -> target resolution (render::instance window + hotspot search)
//!                   -> interact (preconditions, then effects)  -> rules pipeline
//!                   -> physics sync -> StepResult
//! render::render(world, camera) -> RGB + depth + instance ids
//! episode::Episode = Sim + goal (task | Pickup | EDH segment) + dialog:
//!                    progress reward, end rules, path length, flat slots
//! ```
//!
//! Modules form floors (`env/tests/layers.rs` checks it): the vocabulary
//! (`geom`, `action`, `catalog`) imports nothing above it; `world` and
//! `subgoal`; `physics` and `render`; `scene` and `rules`; `interact`; `sim`
//! and `task`; `expert` and `dialog`; `benchmark`; `episode`, the one episode
//! every driver (Gymnasium envs, vector envs, evaluator, JARVIS diagnostics)
//! runs.
//!
//! Determinism: no wall-clock time, no hash-map iteration in state, randomness
//! only from seeded generators. The same floorplan, seed and actions give the
//! same [`World::to_bytes`](world::World::to_bytes) and the same frames.
#![warn(missing_docs)]

pub mod action;
pub mod benchmark;
pub mod catalog;
pub mod dialog;
pub mod episode;
pub mod expert;
pub mod geom;
pub mod interact;
pub mod physics;
pub mod render;
pub mod rules;
pub mod scene;
pub mod sim;
pub mod subgoal;
pub mod task;
pub mod world;

pub use action::{Action, ActionKind, Failure};
pub use catalog::ObjectType;
pub use dialog::{Speaker, Utterance};
pub use episode::{EnvConfig, Episode};
pub use geom::Pose;
pub use sim::{Sim, SimError, StepResult};
pub use world::{ObjectId, RoomType, World};
