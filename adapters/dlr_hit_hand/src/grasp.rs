//! The contact-aware approach of one finger (paper Sec. III-A): close at low stiffness, detect
//! contact, lower the stiffness, and hold once every assigned finger touches.
//!
//! Written once, in [`engine::taskspace::grasp`], and shared with the generic URDF adapter;
//! this hand uses it with its three commanded joints per finger (abduction, MCP, PIP), of
//! which MCP and PIP close positively ([`CLOSING`]).

pub use engine::taskspace::grasp::{FingerApproach, FingerReading, step_towards, touches};

pub use crate::config::CLOSING;
