//! Gamepad input: the pure pad → glove mapping ([`mapping`]) and, with the `gamepad` cargo
//! feature, a gilrs-backed [`handyman::glove::source::GloveSource`] (`device::GamepadSource`).

pub mod mapping;

pub use mapping::{Buttons, GamepadMapper, MapperConfig, PadPose, PadState};

#[cfg(feature = "gamepad")]
pub mod device;

#[cfg(feature = "gamepad")]
pub use device::GamepadSource;
