//! [`DummyEffector`]: a hand stand-in for unit tests of adapters and limit wrappers.
//!
//! Each joint with stiffness > 0 follows its target with a first-order lag (time constant
//! `tau`), inside its limits; with zero stiffness it stays where it is. A [`ScriptedContact`]
//! blocks one joint from moving past a position, as an object would: there the joint stops, its
//! torque estimate is the impedance law `k·(q* − q) − d·q̇` (capped at `max_effort`), and the
//! contact's link reports `normal_force = torque / lever`. Time advances only by
//! [`DummyEffector::step`]; nothing is random.

use super::{EndEffector, JointCommand, JointInfo, JointState, LinkContact};
use crate::error::{Error, Result};

/// An obstacle met by one joint moving in the positive direction.
#[derive(Debug, Clone, PartialEq)]
pub struct ScriptedContact {
    /// Index of the blocked joint (command order).
    pub joint: usize,
    /// Position at which the joint meets the obstacle (rad or m).
    pub at: f32,
    /// Link reported in contact.
    pub link: String,
    /// Lever arm from the joint to the contact (m): `normal_force = torque / lever`.
    pub lever: f32,
}

/// A deterministic first-order stand-in for a hand.
#[derive(Debug, Clone)]
pub struct DummyEffector {
    joints: Vec<JointInfo>,
    commands: Vec<JointCommand>,
    state: Vec<JointState>,
    contacts: Vec<ScriptedContact>,
    tau: f32,
    time: f64,
}

impl DummyEffector {
    /// A hand with `joints`, each at 0 (or its nearest limit), unpowered; `tau` = 20 ms.
    pub fn new(joints: Vec<JointInfo>) -> Self {
        let state: Vec<JointState> = joints
            .iter()
            .map(|j| JointState {
                position: clamp_to(j, 0.0),
                ..JointState::default()
            })
            .collect();
        let commands = state
            .iter()
            .map(|s| JointCommand {
                position: s.position,
                stiffness: 0.0,
                damping: 0.0,
            })
            .collect();
        Self {
            joints,
            commands,
            state,
            contacts: Vec::new(),
            tau: 0.02,
            time: 0.0,
        }
    }

    /// Sets the response time constant (s; values ≤ 0 make joints jump to their targets).
    pub fn with_time_constant(mut self, tau: f32) -> Self {
        self.tau = tau;
        self
    }

    /// Adds an obstacle.
    pub fn with_contact(mut self, contact: ScriptedContact) -> Self {
        self.contacts.push(contact);
        self
    }

    /// Teleports the joints (clamped to their limits; velocities zeroed).
    pub fn set_positions(&mut self, q: &[f32]) -> Result<()> {
        if q.len() != self.joints.len() {
            return Err(Error::CountMismatch {
                what: "positions",
                got: q.len(),
                joints: self.joints.len(),
            });
        }
        for ((s, j), &v) in self.state.iter_mut().zip(&self.joints).zip(q) {
            *s = JointState {
                position: clamp_to(j, v),
                ..JointState::default()
            };
        }
        Ok(())
    }

    /// The last commands received (one per joint).
    pub fn commands(&self) -> &[JointCommand] {
        &self.commands
    }

    /// Current joint states.
    pub fn states(&self) -> &[JointState] {
        &self.state
    }

    /// The obstacle blocking joint `i` at its current position, if any.
    fn blocking(&self, i: usize) -> Option<&ScriptedContact> {
        let q = self.state.get(i)?.position;
        let target = self.commands.get(i)?.position;
        self.contacts
            .iter()
            .find(|c| c.joint == i && q >= c.at - 1e-6 && target > c.at)
    }

    /// Advances time by `dt` seconds (ignored unless finite and positive).
    pub fn step(&mut self, dt: f32) {
        if !(dt.is_finite() && dt > 0.0) {
            return;
        }
        let alpha = if self.tau > 0.0 {
            1.0 - (-dt / self.tau).exp()
        } else {
            1.0
        };
        for i in 0..self.joints.len() {
            let c = self.commands[i];
            let j = &self.joints[i];
            let q = self.state[i].position;
            let mut next = if c.stiffness > 0.0 {
                clamp_to(j, q + (c.position - q) * alpha)
            } else {
                q
            };
            for o in self.contacts.iter().filter(|o| o.joint == i) {
                if q <= o.at + 1e-6 && next > o.at {
                    next = o.at;
                }
            }
            let velocity = (next - q) / dt;
            let mut effort = c.stiffness * (c.position - next) - c.damping * velocity;
            if j.max_effort > 0.0 {
                effort = effort.clamp(-j.max_effort, j.max_effort);
            }
            self.state[i] = JointState {
                position: next,
                velocity,
                effort,
            };
        }
        self.time += f64::from(dt);
    }
}

/// `v` clamped into the joint's limits (an open or inverted range leaves it unclamped).
fn clamp_to(j: &JointInfo, v: f32) -> f32 {
    if j.lower.is_finite() && j.upper.is_finite() && j.lower <= j.upper {
        v.clamp(j.lower, j.upper)
    } else {
        v
    }
}

impl EndEffector for DummyEffector {
    fn joints(&self) -> &[JointInfo] {
        &self.joints
    }

    fn command(&mut self, commands: &[JointCommand]) -> Result<()> {
        if commands.len() != self.joints.len() {
            return Err(Error::CountMismatch {
                what: "joint commands",
                got: commands.len(),
                joints: self.joints.len(),
            });
        }
        self.commands.copy_from_slice(commands);
        Ok(())
    }

    fn read_state(&self, out: &mut [JointState]) -> Result<()> {
        if out.len() != self.state.len() {
            return Err(Error::CountMismatch {
                what: "state slots",
                got: out.len(),
                joints: self.state.len(),
            });
        }
        out.copy_from_slice(&self.state);
        Ok(())
    }

    fn contacts(&self) -> Vec<LinkContact> {
        self.contacts
            .iter()
            .map(|c| {
                let touching = self.blocking(c.joint).is_some_and(|b| b == c);
                let torque = self.state.get(c.joint).map_or(0.0, |s| s.effort.max(0.0));
                LinkContact {
                    link: c.link.clone(),
                    in_contact: touching,
                    normal_force: if touching && c.lever > 0.0 {
                        torque / c.lever
                    } else {
                        0.0
                    },
                }
            })
            .collect()
    }

    fn time(&self) -> f64 {
        self.time
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn joints() -> Vec<JointInfo> {
        ["abd", "flex"]
            .iter()
            .map(|n| JointInfo {
                name: (*n).into(),
                lower: -0.5,
                upper: 1.5,
                max_effort: 0.6,
                max_velocity: 3.0,
            })
            .collect()
    }

    fn hold(position: f32) -> JointCommand {
        JointCommand {
            position,
            stiffness: 2.0,
            damping: 0.0,
        }
    }

    #[test]
    fn first_order_response_within_limits() {
        let mut e = DummyEffector::new(joints());
        e.command(&[hold(1.0), hold(3.0)]).unwrap();
        e.step(0.02); // one time constant
        let s = e.states();
        assert!(
            (s[0].position - (1.0 - (-1.0f32).exp())).abs() < 1e-5,
            "{s:?}"
        );
        for _ in 0..200 {
            e.step(0.01);
        }
        let s = e.states();
        assert!((s[0].position - 1.0).abs() < 1e-4);
        assert_eq!(s[1].position, 1.5, "held at the upper limit");
        assert!((e.time() - 2.02).abs() < 1e-6);
        let unpowered = JointCommand {
            position: 0.0,
            stiffness: 0.0,
            damping: 0.0,
        };
        e.command(&[unpowered, unpowered]).unwrap();
        e.step(0.1);
        assert!(
            (e.states()[0].position - 1.0).abs() < 1e-4,
            "no stiffness, no motion"
        );
    }

    #[test]
    fn scripted_contact_blocks_and_reports_force() {
        let contact = ScriptedContact {
            joint: 1,
            at: 0.4,
            link: "tip".into(),
            lever: 0.1,
        };
        let mut e = DummyEffector::new(joints()).with_contact(contact);
        e.command(&[hold(0.0), hold(0.6)]).unwrap();
        assert!(!e.contacts()[0].in_contact);
        for _ in 0..100 {
            e.step(0.005);
        }
        let s = e.states()[1];
        assert_eq!(s.position, 0.4);
        assert!((s.effort - 0.4).abs() < 1e-5, "k·(q*−q) = 2·0.2: {s:?}");
        let c = &e.contacts()[0];
        assert!(c.in_contact && (c.normal_force - 4.0).abs() < 1e-3, "{c:?}");
        // Pulling back leaves the obstacle.
        e.command(&[hold(0.0), hold(0.1)]).unwrap();
        e.step(0.005);
        assert!(e.states()[1].position < 0.4);
        assert!(!e.contacts()[0].in_contact);
    }

    #[test]
    fn length_mismatches_are_errors() {
        let mut e = DummyEffector::new(joints());
        assert!(e.command(&[hold(0.0)]).is_err());
        assert!(e.read_state(&mut [JointState::default(); 3]).is_err());
        assert!(e.set_positions(&[0.0]).is_err());
        e.set_positions(&[9.0, -9.0]).unwrap();
        assert_eq!(e.states()[0].position, 1.5);
        assert_eq!(e.states()[1].position, -0.5);
    }
}
