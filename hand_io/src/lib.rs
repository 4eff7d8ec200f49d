//! Real hand outputs for the slave: implementations of [`tasklib::effector::EndEffector`]
//! that send the adapter's joint impedance commands to hardware and read its state back.
//!
//! - [`udp_joints`]: a documented binary stream of per-joint position target + stiffness +
//!   damping each control cycle, with a state stream back (positions, velocities, torques),
//!   the kind of interface a hand's real-time controller exposes (`docs/protocol.md`).
//! - [`dynamixel`]: Dynamixel Protocol 2.0 servos on a serial bus (through the `dynamixel2`
//!   crate) for Dynamixel-based hands such as the LEAP hand: a TOML joint ↔ servo map with
//!   ticks/rad conversion, position and current limits, torque enable/disable and read-back.
//!
//! Both report a lost connection ([`OutputHealth`], and an error from `command`) and hold
//! or stop safely; wrap them in [`tasklib::effector::LimitedEffector`] so that nothing is sent
//! outside the joints' limits (each also refuses targets outside its own limits).

pub mod dynamixel;
pub mod error;
pub mod udp_joints;

pub use dynamixel::{DynamixelConfig, DynamixelHand};
pub use error::{Error, Result};
pub use udp_joints::{UdpJoints, UdpJointsConfig};

/// How a hardware output is doing, for status lines (the end-effector trait's health).
pub use tasklib::effector::EffectorHealth as OutputHealth;
