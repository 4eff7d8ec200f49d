//! # handyman — HandyMan, the operator's side of TaskMan
//!
//! Glove samples, file formats, calibration and live sources ([`glove`]); the rate-based
//! recognizer of the paper's task gestures with its paper-faithful and robust classifiers, and
//! the [`recognizer::Pipeline`] that feeds the master TaskMan state machine ([`recognizer`]);
//! the operator's reference poses ([`poses`]); the synthetic operator ([`operator`]); and the
//! training mode's scoring ([`training`]).
//!
//! Data flow: `GloveSource` → [`recognizer::Recognizer`] → `tasklib::master::Master`.
//! The TaskMan side (gestures, state machines, wire, link, effector and adapter traits) is
//! the `tasklib` crate; nothing here touches physics or a window.

pub mod error;
pub mod file;
pub mod glove;
pub mod operator;
pub mod poses;
pub mod recognizer;
pub mod training;

pub use error::{Error, Result};
pub use glove::sample::{GloveSample, PaperSensor, SENSORS, Sensor};
pub use recognizer::{CycleReport, HandymanConfig, Pipeline, Recognizer};
