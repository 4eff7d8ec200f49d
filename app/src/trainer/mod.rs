//! The trainer's logic, with no drawing: a guarded glove source (the synthetic operator's
//! looping demo, or a live input) → the master side (HandyMan + master) → the local slave side
//! and its workcell (optionally a remote slave too, the local hand mirroring it), and the
//! lesson in progress. [`Trainer::step`] advances it in simulated time.
//!
//! - [`logic`]: [`Trainer`] and its settings;
//! - [`source`]: the guarded source;
//! - [`input`]: the live inputs and the input guard;
//! - [`output`]: where the commands go;
//! - [`cycle_log`]: what the panels plot;
//! - [`training`]: a lesson inside the logic step;
//! - [`panel`]: pass marks from a panel of good synthetic operators;
//! - [`store`]: the SQLite training history.

pub mod cycle_log;
pub mod input;
pub mod logic;
pub mod output;
pub mod panel;
pub mod source;
pub mod store;
pub mod training;

pub use cycle_log::{CycleLog, CyclePoint, LinkStats};
pub use input::{InputGuard, InputLoss, LiveInput};
pub use logic::{Trainer, TrainerConfig};
pub use output::Output;
pub use source::GuardedSource;
pub use training::{ReferenceHand, Training};
pub use workcell::ObjectKind;

#[cfg(test)]
mod tests;
