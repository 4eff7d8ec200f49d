//! The joint-space half of [`SlaveLink`]: joint frames under the session's freshness, rate
//! and hold rules, and the glove angles they carry.

use super::{Receipt, SlaveEvent, SlaveLink};
use crate::link::datagram::{self, DropReason, JOINT_ANGLES, JointDatagram};

impl SlaveLink {
    pub(super) fn joint_frame(&mut self, bytes: &[u8], now: f64) -> Receipt {
        let (d, new_session) = match self.open(bytes, datagram::decode_joint) {
            Ok(x) => x,
            Err(reason) => return self.drop(reason),
        };
        if !self.joint {
            return self.drop(DropReason::WrongControl);
        }
        if let Err(reason) = self.accept(d.seq, new_session, now) {
            return self.drop(reason);
        }
        let event = if self.due(now) && self.deferred_joint.is_none() {
            self.apply_joint(&d, now)
        } else {
            self.counters.deferred = self.counters.deferred.saturating_add(1);
            if self.deferred_joint.replace(d).is_some() {
                self.counters.coalesced = self.counters.coalesced.saturating_add(1);
            }
            SlaveEvent::Deferred { seq: d.seq }
        };
        Receipt {
            event,
            reply: self.ack(now),
        }
    }

    /// Applies a fresh joint frame (or holds it) at `now`: its angles become
    /// [`Self::angles`].
    pub(super) fn apply_joint(&mut self, d: &JointDatagram, now: f64) -> SlaveEvent {
        let seq = d.seq;
        if self.hold {
            if !d.resume {
                self.counters.held = self.counters.held.saturating_add(1);
                return SlaveEvent::Held { seq };
            }
            self.hold = false;
            self.counters.resumes = self.counters.resumes.saturating_add(1);
        }
        self.last_applied = Some(now);
        self.angles = Some(d.angles);
        self.counters.applied = self.counters.applied.saturating_add(1);
        SlaveEvent::JointApplied { seq }
    }

    /// Switches what the slave takes: joint frames (`true`) or task commands. The session,
    /// sequence and hold carry on; a frame or control request waiting for the rate limit is
    /// dropped.
    pub fn set_joint(&mut self, joint: bool) {
        self.joint = joint;
        self.deferred = None;
        self.deferred_joint = None;
        self.deferred_control = None;
    }

    /// Whether the slave executes joint space ([`super::SlaveLinkConfig::joint`]).
    pub const fn joint(&self) -> bool {
        self.joint
    }

    /// The glove angles (rad, CyberGlove order) of the last joint frame applied; a hold
    /// keeps them.
    pub const fn angles(&self) -> Option<&[f32; JOINT_ANGLES]> {
        self.angles.as_ref()
    }
}
