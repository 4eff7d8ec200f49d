//! Error type of the workcell.

use thiserror::Error;

/// Everything that can go wrong assembling or running the slave side.
#[derive(Debug, Error)]
pub enum Error {
    /// The hand model does not load, or the simulation cannot be built.
    #[error(transparent)]
    Engine(#[from] engine::Error),
    /// The hand's adapter cannot be built (its analysis or overrides fail).
    #[error("{hand}: {message}")]
    Adapter {
        /// The hand spec.
        hand: String,
        /// What went wrong.
        message: String,
    },
    /// The hand has no place for the chosen object.
    #[error("{hand}: the {adapter} adapter has no {what} to place {object} for")]
    NoPlacement {
        /// The hand spec.
        hand: String,
        /// The adapter's name.
        adapter: String,
        /// What is missing (`3-finger grasp`, `pistol grip`).
        what: String,
        /// The object (`a box`, `the pistol`).
        object: String,
    },
    /// A real hand's workcell has no simulated object to place.
    #[error("a real hand's workcell simulates no object ({0})")]
    NoSimulation(&'static str),
    /// A setting is out of range.
    #[error("{field}: {message}")]
    Setting {
        /// The setting.
        field: &'static str,
        /// What is wrong with it.
        message: String,
    },
    /// A cycle of one control path while the workcell executes the other (a task command in
    /// joint space, glove angles in task space).
    #[error("the workcell executes {}: a {} cycle was refused", control.label(), asked.label())]
    WrongControl {
        /// What the workcell executes.
        control: crate::control::Control,
        /// What the cycle asked for.
        asked: crate::control::Control,
    },
    /// The hand or its driver failed.
    #[error(transparent)]
    TaskMan(#[from] tasklib::Error),
}

/// Result alias of the workcell.
pub type Result<T, E = Error> = std::result::Result<T, E>;
