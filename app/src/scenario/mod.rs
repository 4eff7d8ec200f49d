//! Headless scenarios (`taskman scenario`): a task list drives the slave directly
//! ([`DirectSlave`]), or a glove trace (recorded or from the synthetic operator) drives the
//! whole chain — HandyMan, master, link datagrams, slave — through the master side
//! ([`crate::master_side`]); the workcell executes the tasks and every task is measured in its
//! task frame ([`TaskResult`]). With `--control joint` the trace drives the hand in joint
//! space instead ([`joint`]). The conformance and end-to-end tests run the same code, and
//! so does the verification of what a hand declares ([`verify()`]).

pub mod direct;
pub mod joint;
pub mod measure;
pub mod run;
pub mod steps;
pub mod verify;

pub use direct::DirectSlave;
pub use joint::{JointGrasp, run_joint};
pub use measure::{TaskResult, tally};
pub use run::{run_steps, run_trace, run_trace_with_progress};
pub use steps::{TaskStep, parse_tasks};
pub use verify::{Verdict, Verification, verify};
