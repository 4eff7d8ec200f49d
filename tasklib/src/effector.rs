//! The end-effector trait: what an adapter may do to a hand, simulated or real.
//!
//! Modelled on openrr's `arci` capability traits: one small trait, `Send`, no physics or
//! driver types in its signature, so the same adapter drives a Rapier hand or a real hand's
//! driver. Limit enforcement wraps any implementation ([`LimitedEffector`]); [`DummyEffector`]
//! stands in for a hand in unit tests.

use serde::{Deserialize, Serialize};

use crate::error::Result;

pub mod dummy;
pub mod limited;

pub use dummy::{DummyEffector, ScriptedContact};
pub use limited::{EffectorLimits, LimitedEffector};

/// Static description of one independently commanded joint.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct JointInfo {
    /// Joint name as in the URDF.
    pub name: String,
    /// Lower position limit (rad or m).
    pub lower: f32,
    /// Upper position limit (rad or m).
    pub upper: f32,
    /// Largest torque (N·m) or force (N) the joint may exert.
    pub max_effort: f32,
    /// Largest speed (rad/s or m/s).
    pub max_velocity: f32,
}

/// An impedance command for one joint: a position target with stiffness and damping.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct JointCommand {
    /// Target position (rad or m).
    pub position: f32,
    /// Stiffness (N·m/rad or N/m).
    pub stiffness: f32,
    /// Damping (N·m·s/rad or N·s/m).
    pub damping: f32,
}

/// Measured state of one joint.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct JointState {
    /// Position (rad or m).
    pub position: f32,
    /// Velocity (rad/s or m/s).
    pub velocity: f32,
    /// Torque/force estimate (N·m or N); positive drives the joint positively.
    pub effort: f32,
}

/// Contact readout of one link (a fingertip or phalanx).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LinkContact {
    /// Link name as in the URDF.
    pub link: String,
    /// Whether the link touches anything other than the hand.
    pub in_contact: bool,
    /// Total normal force on the link (N).
    pub normal_force: f32,
}

/// How an end effector's hardware is doing, for status lines (a simulation is always fine).
#[derive(Debug, Clone, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct EffectorHealth {
    /// Whether the hardware answers (state received within the timeout).
    pub connected: bool,
    /// Command cycles sent.
    pub sent: u64,
    /// State messages received and accepted.
    pub received: u64,
    /// State messages or packets dropped (malformed, bad checksum, wrong joint count, stale).
    pub dropped: u64,
    /// Times the connection was lost.
    pub losses: u64,
    /// The last error, if any.
    pub last_error: Option<String>,
}

impl EffectorHealth {
    /// A healthy output with no traffic (the simulation).
    pub fn ok() -> Self {
        Self {
            connected: true,
            ..Self::default()
        }
    }
}

/// A rigid pose in the hand's root frame: the task frame of a latched grasp, or a measured
/// object's pose ([`EndEffector::object_pose`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FramePose {
    /// Origin (m).
    pub origin: [f32; 3],
    /// Orientation as a unit quaternion `[x, y, z, w]`.
    pub rotation: [f32; 4],
}

/// A hand that accepts joint impedance commands and reports its state.
pub trait EndEffector: Send {
    /// The independently commanded joints (mimic followers excluded), in command order.
    fn joints(&self) -> &[JointInfo];

    /// Sets impedance commands, one per joint in [`EndEffector::joints`] order.
    fn command(&mut self, commands: &[JointCommand]) -> Result<()>;

    /// Reads joint states into `out` (one per joint, same order).
    fn read_state(&self, out: &mut [JointState]) -> Result<()>;

    /// Contact readouts of the hand's links.
    fn contacts(&self) -> Vec<LinkContact>;

    /// The effector's clock in seconds (simulated time for a simulation).
    fn time(&self) -> f64;

    /// How the hardware is doing; always fine by default (a simulation, a dummy).
    fn health(&self) -> EffectorHealth {
        EffectorHealth::ok()
    }

    /// The measured pose of the object the hand handles (hand root frame), where the effector
    /// can measure one — a simulation, or a real hand with an object tracker; `None` (the
    /// default) where it cannot. A latched grasp closes its loop on it.
    fn object_pose(&self) -> Option<FramePose> {
        None
    }
}

/// A boxed end effector is one (a real hand chosen at run time, behind the limits).
impl<E: EndEffector + ?Sized> EndEffector for Box<E> {
    fn joints(&self) -> &[JointInfo] {
        (**self).joints()
    }

    fn command(&mut self, commands: &[JointCommand]) -> Result<()> {
        (**self).command(commands)
    }

    fn read_state(&self, out: &mut [JointState]) -> Result<()> {
        (**self).read_state(out)
    }

    fn contacts(&self) -> Vec<LinkContact> {
        (**self).contacts()
    }

    fn time(&self) -> f64 {
        (**self).time()
    }

    fn health(&self) -> EffectorHealth {
        (**self).health()
    }

    fn object_pose(&self) -> Option<FramePose> {
        (**self).object_pose()
    }
}
