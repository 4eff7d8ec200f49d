//! Gamepad input: the pure pad → glove mapping ([`mapping`]) and, with the `gamepad` cargo
//! feature, a gilrs-backed [`tasklib::glove::source::GloveSource`] (`device`).

pub mod mapping;

pub use mapping::{Buttons, GamepadMapper, MapperConfig, PadPose, PadState};
