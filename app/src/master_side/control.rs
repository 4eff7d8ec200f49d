//! Switching what the slave behind an endpoint executes, over the link: the master side asks
//! ([`MasterSide::request_control`]) and, from its next cycle on, each cycle's datagram is a
//! control request instead of a command or joint frame, until the slave's control ack reports
//! the control asked for. What the window shows is what the slave reported
//! ([`SlaveControl`]), never what was asked.

use tasklib::link::{AckDatagram, JOINT_ANGLES, MasterLinkStats};
use tasklib::master::Master;
use tasklib::wire::TaskCommand;
use workcell::Control;

use super::{MasterSide, SlaveEndpoint};

/// What the master side knows of the control the slave behind an endpoint executes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SlaveControl {
    /// The slave's control ack reported it.
    Reported(Control),
    /// A switch to this control was asked for and the slave has not acknowledged it yet.
    Switching(Control),
    /// The slave has not reported its control (it executes the `--control` it was started
    /// with until a master asks otherwise).
    NotReported,
}

impl std::fmt::Display for SlaveControl {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SlaveControl::Reported(c) => write!(f, "{} (reported by the slave)", c.label()),
            SlaveControl::Switching(c) => write!(f, "switching to {}…", c.label()),
            SlaveControl::NotReported => f.write_str("not reported yet"),
        }
    }
}

/// `Some(true)` (joint space) as a [`Control`].
pub(super) const fn from_joint(joint: Option<bool>) -> Option<Control> {
    match joint {
        Some(true) => Some(Control::Joint),
        Some(false) => Some(Control::Task),
        None => None,
    }
}

impl MasterSide {
    /// Switches what the master sends to `control` ([`Self::set_control`]) and asks the slave
    /// behind the endpoint to execute it too: each cycle's datagram is a control request until
    /// the slave's control ack reports `control` ([`Self::slave_control`]).
    pub fn request_control(&mut self, control: Control) {
        self.set_control(control);
        self.switching = Some(control);
    }

    /// What the master side knows of the control of the slave behind `to`.
    pub fn slave_control(&self, to: &dyn SlaveEndpoint) -> SlaveControl {
        match (self.switching, to.slave_control()) {
            (Some(want), Some(now)) if want == now => SlaveControl::Reported(now),
            (Some(want), _) => SlaveControl::Switching(want),
            (None, Some(now)) => SlaveControl::Reported(now),
            (None, None) => SlaveControl::NotReported,
        }
    }

    /// The control still to be acknowledged by the slave behind `to`, if any (a switch whose
    /// ack came ends here).
    pub(super) fn switch_pending(&mut self, to: &dyn SlaveEndpoint) -> Option<Control> {
        let want = self.switching?;
        if to.slave_control() == Some(want) {
            self.switching = None;
            return None;
        }
        Some(want)
    }

    /// Where this cycle's frames go: `to`, or — while a switch waits for the slave's ack —
    /// `to` behind a [`Requesting`] kept in `slot`.
    pub(super) fn endpoint<'a>(
        &mut self,
        to: &'a mut dyn SlaveEndpoint,
        slot: &'a mut Option<Requesting<'a>>,
    ) -> &'a mut dyn SlaveEndpoint {
        match self.switch_pending(to) {
            Some(control) => slot.insert(Requesting { inner: to, control }),
            None => to,
        }
    }
}

/// An endpoint whose commands and joint frames go out as control requests for `control`
/// while a switch waits for the slave's ack.
pub(super) struct Requesting<'a> {
    /// The endpoint.
    pub inner: &'a mut dyn SlaveEndpoint,
    /// The control asked for.
    pub control: Control,
}

impl SlaveEndpoint for Requesting<'_> {
    fn send(&mut self, _command: TaskCommand, now: f64) -> usize {
        self.inner.send_control(self.control, now)
    }

    fn send_joint(&mut self, _angles: &[f32; JOINT_ANGLES], now: f64) -> usize {
        self.inner.send_control(self.control, now)
    }

    fn send_control(&mut self, control: Control, now: f64) -> usize {
        self.inner.send_control(control, now)
    }

    fn slave_control(&self) -> Option<Control> {
        self.inner.slave_control()
    }

    fn acks(&mut self, now: f64, out: &mut Vec<AckDatagram>) {
        self.inner.acks(now, out);
    }

    fn stats(&self, master: &Master) -> MasterLinkStats {
        self.inner.stats(master)
    }

    fn bytes_sent(&self) -> u64 {
        self.inner.bytes_sent()
    }

    fn describe(&self) -> String {
        self.inner.describe()
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use handyman::recognizer::HandymanConfig;
    use workcell::{Workcell, WorkcellConfig};

    use super::*;
    use crate::cli::session::session_trace;
    use crate::master_side::InProcess;

    #[test]
    fn a_requested_switch_is_switching_until_the_slave_acks_it_then_frames_flow() {
        let trace = session_trace("FORM3,GRASP3,FORM3,STANDBY", 1, 100.0).unwrap();
        let mut side = MasterSide::new(HandymanConfig::default()).unwrap();
        let mut slave = InProcess::new(Workcell::new(WorkcellConfig::default()).unwrap());
        assert_eq!(side.slave_control(&slave), SlaveControl::NotReported);
        let mut seen = Vec::new();
        for (i, s) in trace.samples.iter().enumerate() {
            let ask = match i {
                100 => Some(Control::Joint),
                300 => Some(Control::Task),
                _ => None,
            };
            if let Some(c) = ask {
                side.request_control(c);
                // Asked, not acknowledged: the slave's control is not assumed.
                seen.push(side.slave_control(&slave));
            }
            side.push(s, s.t, &mut slave, None).unwrap();
            slave.advance_to(s.t, usize::MAX);
            let now = side.slave_control(&slave);
            if seen.last() != Some(&now) {
                seen.push(now);
            }
        }
        assert_eq!(
            seen,
            [
                SlaveControl::NotReported,
                SlaveControl::Switching(Control::Joint),
                SlaveControl::Reported(Control::Joint),
                SlaveControl::Switching(Control::Task),
                SlaveControl::Reported(Control::Task),
            ]
        );
        let c = slave.slave().link().counters();
        assert_eq!(c.switches, 2);
        assert_eq!(
            slave.cell().control(),
            Control::Task,
            "the workcell followed"
        );
        assert!(
            c.applied > 100,
            "frames of the control in force were applied"
        );
    }
}
