//! TaskMan Studio's application library: the command line (`cli`), the trainer's logic
//! (`trainer`: operator → HandyMan → master → wire → slave → simulated hand, in simulated time),
//! the wgpu scene renderer (`render`: off-screen or inside egui), the window (`ui`) and the
//! master's end of the UDP link to a remote slave (`remote`).
//!
//! The binary `taskman` (`main.rs`) only parses arguments and calls [`cli::run`]. Keeping the
//! rest here lets `tests/headless/` drive the trainer, the renderer and the panels without a
//! window.

pub mod cli;
pub mod error;
pub mod remote;
pub mod render;
pub mod scenario;
pub mod trainer;
pub mod ui;

pub use error::{Error, Result};
