//! What the workcell knows of the hand's joints for any hand, simulated or real: what it
//! commanded ([`Workcell::joint_commands`]) and what the hand measured
//! ([`Workcell::measured_joints`]) — or why there is no measurement.

use tasklib::effector::{EndEffector, JointCommand, JointInfo, JointState};

use super::{Hand, Workcell};

/// Why a hand's joint state is not known this cycle.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Unmeasured {
    /// The hand has not reported a state yet (a real hand before its first state datagram
    /// or read-back).
    NotYet,
    /// The hand's state stream is silent or failing: the last state is stale, not measured.
    Lost {
        /// What the driver last reported, if anything.
        error: Option<String>,
    },
    /// The driver reported a state buffer that does not fit its joints.
    Failed(String),
}

impl std::fmt::Display for Unmeasured {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Unmeasured::NotYet => f.write_str("the hand has not reported its joint state yet"),
            Unmeasured::Lost { error: None } => {
                f.write_str("the hand's joint state stream is lost (its last state is stale)")
            }
            Unmeasured::Lost { error: Some(e) } => write!(
                f,
                "the hand's joint state stream is lost (its last state is stale): {e}"
            ),
            Unmeasured::Failed(e) => write!(f, "the hand's joint state could not be read: {e}"),
        }
    }
}

/// Who measures a workcell's joints and object (for a recording's metadata and status lines).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Measurement {
    /// The engine's simulation measures the joints and the object.
    Simulated,
    /// A real hand's driver reports its joints; nothing measures the object.
    RealHand,
}

impl Measurement {
    /// Where the joint states come from, as a sentence.
    pub const fn joints(self) -> &'static str {
        match self {
            Measurement::Simulated => "measured in the simulation every control cycle",
            Measurement::RealHand => {
                "measured by the real hand's driver (the positions, velocities and torques it \
                 reports); a cycle without a fresh state from the hand records none"
            }
        }
    }

    /// Where the object's pose comes from, as a sentence.
    pub const fn object(self) -> &'static str {
        match self {
            Measurement::Simulated => "simulated: pose, held/dropped and contacts measured",
            Measurement::RealHand => {
                "none: a real hand's object is not measured (no tracker), so no object pose or \
                 state is recorded"
            }
        }
    }
}

impl Workcell {
    /// Who measures this workcell's joints and object.
    pub const fn measurement(&self) -> Measurement {
        match &self.hand {
            Hand::Sim { .. } => Measurement::Simulated,
            Hand::Real(_) => Measurement::RealHand,
        }
    }

    /// The hand's independently commanded joints, in command order.
    pub fn joint_info(&self) -> &[JointInfo] {
        match &self.hand {
            Hand::Sim { hand, .. } => hand.inner().dof_info(),
            Hand::Real(h) => h.inner().joints(),
        }
    }

    /// The joint commands in force, one per [`Self::joint_info`] joint: the simulation's
    /// impedance targets, or what a real hand last took (empty before its first command).
    pub fn joint_commands(&self) -> Vec<JointCommand> {
        match &self.hand {
            Hand::Sim { hand, .. } => {
                let sim = hand.inner();
                (0..sim.dof_info().len())
                    .map(|i| {
                        sim.impedance(i).map_or(
                            JointCommand {
                                position: 0.0,
                                stiffness: 0.0,
                                damping: 0.0,
                            },
                            |c| JointCommand {
                                position: c.target,
                                stiffness: c.stiffness,
                                damping: c.damping,
                            },
                        )
                    })
                    .collect()
            }
            Hand::Real(_) => self.ramp.sent().to_vec(),
        }
    }

    /// The hand's measured joint state, one per [`Self::joint_info`] joint: the simulation's,
    /// or what a real hand's driver last received while its state stream is fresh (its
    /// health says connected); otherwise why there is none — never a made-up state.
    pub fn measured_joints(&self) -> Result<Vec<JointState>, Unmeasured> {
        match &self.hand {
            Hand::Sim { hand, .. } => Ok(hand.inner().joint_states()),
            Hand::Real(h) => {
                let health = h.health();
                if !health.connected {
                    return Err(if health.received == 0 {
                        Unmeasured::NotYet
                    } else {
                        Unmeasured::Lost {
                            error: health.last_error,
                        }
                    });
                }
                let mut out = vec![JointState::default(); h.inner().joints().len()];
                h.inner()
                    .read_state(&mut out)
                    .map_err(|e| Unmeasured::Failed(e.to_string()))?;
                Ok(out)
            }
        }
    }
}
