//! Glove inputs behind [`handyman::glove::source::GloveSource`]:
//!
//! - [`cyberglove`]: the CyberGlove serial driver (poll/stream, 18/22 sensors, timestamp and
//!   status bytes, error replies, resynchronisation, reconnect after unplug, calibration);
//! - [`protocol`]: the glove's serial protocol, sans-IO (decoder, encoder, commands);
//! - [`emulator`]: a glove on a pseudo-terminal that speaks the protocol, for tests and
//!   `taskman glove-emulator`;
//! - [`gamepad`]: the gamepad → glove-sensor mapping (pure) and, with the `gamepad` feature,
//!   a gilrs-backed source.

pub mod cyberglove;
pub mod emulator;
pub mod error;
pub mod gamepad;
pub mod protocol;

pub use cyberglove::{CyberGlove, CyberGloveConfig, GloveLink, GloveMode, GloveStatus};
pub use emulator::{EmulatorConfig, EmulatorStats, GloveEmulator};
pub use error::{Error, Result};
