//! The control switch at the master's end of the link: control requests out (in the
//! command's place), the slave's control acks in.

use super::{MasterEvent, MasterLink, Outgoing, REKEY_AFTER, RING};
use crate::link::control_frame::{self, ControlDatagram};
use crate::link::datagram::{AckDatagram, DropReason};
use crate::state::SlaveState;

impl MasterLink {
    /// What to send this cycle to ask the slave to execute joint space (`joint`) or task
    /// space at `now`: a control request in the command's place (same sequence, RESUME flag
    /// and key), and a hello when one is due — as [`Self::command`] does. The slave answers
    /// with a control ack ([`MasterEvent::Control`], [`Self::slave_control`]); send it again
    /// each cycle until one reports the control asked for.
    pub fn control(&mut self, joint: bool, now: f64) -> Outgoing {
        let Some(keys) = self.session.as_ref() else {
            return Outgoing {
                command: None,
                hello: self.hello_due(now),
            };
        };
        let seq = self.next_seq;
        let d = ControlDatagram {
            seq,
            resume: self.resume,
            joint,
        };
        let bytes = control_frame::encode_control(&d, &keys.command);
        self.ring[seq as usize % RING] = Some((seq, now));
        self.sent = self.sent.saturating_add(1);
        match seq.checked_add(1) {
            Some(n) => self.next_seq = n,
            None => self.session = None,
        }
        let hello = if now - self.last_fresh >= REKEY_AFTER {
            self.hello_due(now)
        } else {
            None
        };
        Outgoing {
            command: Some(bytes),
            hello,
        }
    }

    /// The control the slave last reported in a control ack of the running session
    /// (`Some(true)`: joint space); `None` before any.
    pub const fn slave_control(&self) -> Option<bool> {
        self.slave_joint
    }

    pub(super) fn control_ack(
        &mut self,
        bytes: &[u8],
        now: f64,
    ) -> Result<MasterEvent, DropReason> {
        let keys = self.session.as_ref().ok_or(DropReason::NoSession)?;
        let a = control_frame::decode_control_ack(bytes, &keys.ack)?;
        // Fresh like an ack: the slave's state is not in it (the sync keeps the last ack's).
        let as_ack = AckDatagram {
            state: SlaveState::Standby,
            hold: a.hold,
            last_seq: a.last_seq,
            slave_time_us: a.slave_time_us,
        };
        self.take_fresh(&as_ack, now)?;
        self.slave_joint = Some(a.joint);
        Ok(MasterEvent::Control {
            joint: a.joint,
            hold: a.hold,
        })
    }
}
