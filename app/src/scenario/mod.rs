//! Headless scenarios (`taskman scenario`): a task list drives the slave directly, or a glove
//! trace (recorded or from the synthetic operator) drives the whole chain; the hand's adapter
//! moves the simulated hand and object, and every task is measured in its task frame.
//! The conformance tests in `tests/headless/` run the same code.

pub mod rig;
pub mod run;
pub mod steps;

pub use rig::{ObjectChoice, ScenarioRig};
pub use run::{TaskResult, run_steps, run_trace};
pub use steps::{TaskStep, parse_tasks};
