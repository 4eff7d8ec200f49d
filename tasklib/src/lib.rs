//! # tasklib — TaskMan
//!
//! The paper's task layer, with no physics, glove or GUI in it: the 43 task gestures
//! ([`gesture`]) and task states ([`state`]), the single-channel wire codec ([`wire`]), the
//! symbiotic master and slave TaskMan state machines ([`master`], [`slave`]), the sans-IO
//! master ⇄ slave datagram link ([`link`]), the end-effector trait adapters drive
//! ([`effector`]) and the adapter trait hands implement ([`adapter`]).
//!
//! Data flow: HandyMan (the `handyman` crate) → [`master::Master`] → [`wire`] / [`link`] →
//! [`slave::Slave`] → [`adapter::Adapter`] → [`effector::EndEffector`].

pub mod adapter;
pub mod effector;
pub mod error;
pub mod file;
pub mod gesture;
pub mod link;
pub mod master;
pub mod reject;
pub mod slave;
pub mod state;
pub mod wire;

pub use error::{Error, ParseError, Result};
pub use gesture::{
    Axis, Direction, Dof, FingerMode, Formation, Gesture, GraspKind, Manipulation, Motion, Trigger,
};
