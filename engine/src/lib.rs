//! # engine — simulated hands
//!
//! URDF and mesh loading ([`urdf`], [`model`], [`builtin`]), kinematics ([`kinematics`]), the
//! Rapier simulation of hands and objects ([`Sim`]), joint impedance control ([`control`]) and
//! contact sensing; implements [`tasklib::effector::EndEffector`] for the simulated hand. It
//! never depends on a renderer: the app draws through [`debug_draw::DebugDraw`].
//!
//! ```no_run
//! let model = engine::builtin::dlr_hit_hand()?;
//! let mut sim = engine::Sim::new(&model, &engine::SimConfig::default())?;
//! sim.step(0.001);
//! # Ok::<(), engine::Error>(())
//! ```

pub mod builtin;
pub mod control;
pub mod debug_draw;
mod effector;
pub mod error;
pub mod hand;
pub mod kinematics;
pub mod model;
pub mod objects;
pub mod report;
pub mod scenes;
mod sensing;
pub mod sim;
pub mod taskspace;
pub mod urdf;
mod world;

pub use control::Impedance;
pub use error::{Error, Result};
pub use hand::HandOptions;
pub use model::HandModel;
pub use objects::{ObjectId, ObjectShape, ObjectSpec, PistolSpec, PuckSpec, TableSpec};
pub use rapier3d::math::{Pose, Rotation, Vec3};
pub use sim::{RunControl, Sim, SimConfig, Snapshot};
