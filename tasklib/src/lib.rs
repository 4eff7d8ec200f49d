//! # tasklib — the TaskMan/HandyMan core
//!
//! Everything that is neither physics nor GUI: the paper's 43 task gestures ([`gesture`]), the
//! single-channel wire codec ([`wire`]), the symbiotic master and slave TaskMan state machines
//! ([`master`], [`slave`]), glove samples, calibration, file formats and sources ([`glove`]),
//! the HandyMan recognizer ([`handyman`]), the sans-IO master ⇄ slave datagram link
//! ([`link`]), the synthetic operator ([`operator`]) and the
//! end-effector trait adapters drive ([`effector`]) and the adapter trait hands implement
//! ([`adapter`]).
//!
//! Data flow: `GloveSource` → [`handyman::Recognizer`] → [`master::Master`] → [`wire`] →
//! [`slave::Slave`] → [`adapter::Adapter`] → [`effector::EndEffector`].

pub mod adapter;
pub mod effector;
pub mod error;
pub mod gesture;
pub mod glove;
pub mod handyman;
pub mod link;
pub mod master;
pub mod operator;
pub mod poses;
pub mod slave;
pub mod state;
pub mod training;
pub mod wire;

pub use error::{Error, ParseError, Result};
pub use gesture::{
    Axis, Direction, Dof, FingerMode, Formation, Gesture, GraspKind, Manipulation, Motion, Trigger,
};
pub use glove::sample::{GloveSample, PaperSensor, SENSORS, Sensor};
