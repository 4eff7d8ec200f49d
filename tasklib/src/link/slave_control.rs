//! The control switch at the slave's end of the link: a master's control request under the
//! session's authentication, freshness, rate and hold rules, answered with a control ack.

use super::{Receipt, SlaveEvent, SlaveLink, time_us};
use crate::link::control_frame::{self, ControlAckDatagram, ControlDatagram};
use crate::link::datagram::Datagram;

impl SlaveLink {
    /// A control request: authentic and fresh (a sequence number above every one accepted,
    /// shared with commands) or dropped without an answer; then, like a command, held in the
    /// hold unless it carries RESUME, and at most one switch per
    /// [`super::SlaveLinkConfig::min_interval`] (a request too soon waits for
    /// [`Self::poll`]). Answered with a control ack of the control in force after it.
    pub(super) fn control_request(&mut self, bytes: &[u8], now: f64) -> Receipt {
        let (d, new_session) = match self.open(bytes, control_frame::decode_control) {
            Ok(x) => x,
            Err(reason) => return self.drop(reason),
        };
        if let Err(reason) = self.accept(d.seq, new_session, now) {
            return self.drop(reason);
        }
        let event = if self.due(now) && self.deferred_control.is_none() {
            self.apply_control(&d, now)
        } else {
            self.counters.deferred = self.counters.deferred.saturating_add(1);
            if self.deferred_control.replace(d).is_some() {
                self.counters.coalesced = self.counters.coalesced.saturating_add(1);
            }
            SlaveEvent::Deferred { seq: d.seq }
        };
        Receipt {
            event,
            reply: self.control_ack(now),
        }
    }

    /// Applies a fresh control request (or holds it) at `now`.
    pub(super) fn apply_control(&mut self, d: &ControlDatagram, now: f64) -> SlaveEvent {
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
        let switched = d.joint != self.joint;
        if switched {
            self.set_joint(d.joint);
            self.counters.switches = self.counters.switches.saturating_add(1);
        }
        self.counters.applied = self.counters.applied.saturating_add(1);
        SlaveEvent::Control {
            seq,
            joint: d.joint,
            switched,
        }
    }

    /// The control ack at `now`: the control the slave executes, its hold, the last sequence
    /// and its clock, tagged with the session's ack key; `None` before any session.
    pub fn control_ack(&self, now: f64) -> Option<Datagram> {
        let keys = self.session.as_ref()?;
        let ack = ControlAckDatagram {
            joint: self.joint,
            hold: self.hold,
            last_seq: self.last_seq,
            slave_time_us: time_us(now),
        };
        Some(control_frame::encode_control_ack(&ack, &keys.ack))
    }
}
