//! # engine — simulated hands
//!
//! URDF and mesh loading ([`urdf`], [`model`]), kinematics ([`kinematics`]), the Rapier
//! simulation of hands and objects ([`Sim`]), joint impedance control ([`control`]) and
//! contact sensing; implements [`tasklib::effector::EndEffector`] for the simulated hand.
//! It never depends on a renderer: the app draws through [`debug_draw::DebugDraw`].
//!
//! ```no_run
//! let model = engine::builtin::dlr_hit_hand()?;
//! let mut sim = engine::Sim::new(&model, &engine::SimConfig::default())?;
//! sim.step(0.001);
//! # Ok::<(), engine::Error>(())
//! ```

pub mod builtin;
pub mod error;
pub mod model;
pub mod urdf;

pub use error::{Error, Result};
pub use model::HandModel;
