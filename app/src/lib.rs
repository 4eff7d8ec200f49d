//! TaskMan Studio's application library: the command line (`cli`), the master side once
//! (`master_side`: glove → HandyMan → master → a slave endpoint in this process or over UDP),
//! the slave side's link end (`slave_side`), session recordings (`recorder`), the headless
//! scenarios (`scenario`), the trainer's logic (`trainer`), the wgpu scene renderer
//! (`render`: off-screen or inside egui) and the window (`ui`). The slave side's hand, object
//! and tracker are the `workcell` crate.
//!
//! The binary `taskman` (`main.rs`) only parses arguments and calls [`cli::run`]. Keeping the
//! rest here lets `tests/headless/` drive the trainer, the renderer and the panels without a
//! window.

pub mod carrier;
pub mod cli;
pub mod error;
pub mod experiment;
pub mod master_side;
pub mod recorder;
pub mod render;
pub mod scenario;
pub mod slave_side;
pub mod trainer;
pub mod ui;

pub use error::{Error, Result};
