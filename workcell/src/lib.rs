//! # workcell — the slave side, once
//!
//! A [`Workcell`] is everything beside the hand: the hand itself (the engine's simulation, or a
//! real hand's driver from `hand_io`) behind the limit wrapper, its adapter (the DLR/HIT Hand II
//! adapter for the built-in model, the generic one for any URDF — [`hand::adapter_for`]), the
//! object ([`ObjectKind`]) at the adapter's grasp site, resting on a tray that drops away while
//! the hand holds it and brings it back after a release ([`support`]), a floor, the gravity
//! policy, one control period ([`CONTROL_PERIOD`]) and the object tracker that measures held /
//! dropped / in reach from the simulation ([`tracker`]).
//!
//! The trainer, `taskman scenario`, `slave`, `demo`, `bench sim` and the end-to-end tests all
//! run the slave side through it; the slave state machine in front of it is the caller's
//! (in-process, or behind the UDP link).
//!
//! ```no_run
//! use tasklib::adapter::TaskInput;
//! let mut cell = workcell::Workcell::new(workcell::WorkcellConfig::default())?;
//! let report = cell.cycle(&TaskInput::STANDBY)?;
//! assert!(cell.object().is_some_and(|o| o.on_support));
//! # let _ = report;
//! # Ok::<(), workcell::Error>(())
//! ```

pub mod bench;
pub mod cell;
pub mod control;
pub mod error;
pub mod hand;
pub mod object;
mod recovery;
pub mod scene;
pub mod support;
pub mod tracker;

pub use cell::{CONTROL_PERIOD, Gravity, Measurement, Unmeasured, Workcell, WorkcellConfig};
pub use control::Control;
pub use error::{Error, Result};
pub use object::ObjectKind;
pub use scene::GRAVITY;
pub use tracker::ObjectStatus;
