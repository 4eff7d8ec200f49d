//! The slave's side of the link, once: command datagrams into the sans-IO slave link
//! (freshness, authentication, the fail-safe hold) and its state machine, whose task the
//! workcell executes every control cycle. `taskman slave` runs it over UDP in real time, the
//! in-process endpoint ([`crate::master_side::InProcess`]) in simulated time.

use tasklib::adapter::{CycleReport, TaskInput};
use tasklib::link::{Datagram, Receipt, SlaveLink, SlaveLinkConfig};
use tasklib::state::SlaveState;
use workcell::{Control, Workcell};

use crate::recorder::Recorder;

/// Most slave states remembered in [`SlaveSide::states`].
const MAX_STATES: usize = 10_000;

/// Slave link + workcell.
#[derive(Debug)]
pub struct SlaveSide {
    link: SlaveLink,
    cell: Workcell,
    states: Vec<String>,
    recorder: Option<Recorder>,
}

impl SlaveSide {
    /// The slave side of `cell` with a link configured by `config`.
    /// The link takes the frames of the control the workcell executes (joint frames for
    /// [`Control::Joint`], task commands otherwise) and drops the others as wrong_control.
    pub fn new(cell: Workcell, config: SlaveLinkConfig) -> Self {
        let link = SlaveLink::new(SlaveLinkConfig {
            joint: cell.control() == Control::Joint,
            ..config
        });
        let states = vec![link.state().label()];
        Self {
            link,
            cell,
            states,
            recorder: None,
        }
    }

    /// Records every datagram in and out, the slave's states and each control cycle's joints,
    /// object and adapter phase from now on into `recorder` (`None`: stop recording).
    pub fn set_recorder(&mut self, recorder: Option<Recorder>) {
        self.recorder = recorder;
    }

    /// The recorder, if recording.
    pub const fn recorder(&self) -> Option<&Recorder> {
        self.recorder.as_ref()
    }

    /// Takes in one datagram at `now` (the link's clock, s); returns what happened and what to
    /// answer the sender with (an ack, or a handshake's challenge).
    pub fn receive(&mut self, bytes: &[u8], now: f64) -> Receipt {
        let receipt = self.link.receive(bytes, now);
        self.note_state();
        self.follow_link_control();
        if let Some(r) = &self.recorder {
            r.wire(now, bytes);
            if let Some(reply) = &receipt.reply {
                r.wire(now, reply);
            }
        }
        receipt
    }

    fn note_state(&mut self) {
        let label = self.link.state().label();
        if self.states.last() != Some(&label) && self.states.len() < MAX_STATES {
            self.states.push(label);
        }
    }

    /// The ack (or heartbeat) datagram at `now`; `None` before any session.
    pub fn ack(&self, now: f64) -> Option<Datagram> {
        let ack = self.link.ack(now);
        if let (Some(r), Some(a)) = (&self.recorder, &ack) {
            r.wire(now, a);
        }
        ack
    }

    /// The link's own deadline work at `now`: the fail-safe hold, a waiting command whose
    /// turn came (see [`SlaveLink::poll`]). Returns whether the link holds.
    pub fn poll(&mut self, now: f64) -> bool {
        let hold = self.link.poll(now);
        self.note_state();
        self.follow_link_control();
        hold
    }

    /// A control request the link took (a master's switch, [`SlaveLink::joint`]) switches the
    /// workcell too, behind its ramp.
    fn follow_link_control(&mut self) {
        let want = if self.link.joint() {
            Control::Joint
        } else {
            Control::Task
        };
        if self.cell.control() != want {
            self.cell.set_control(want);
        }
    }

    /// One control cycle at `now` (the link's clock): the fail-safe hold engages if nothing
    /// fresh arrived in time (a non-finite `now` engages it at once), then the workcell
    /// executes the slave's task — in joint space the last joint frame's glove angles (the
    /// flat open hand before the first; a hold keeps the last). An adapter error is returned
    /// (the workcell keeps it too).
    pub fn control(&mut self, now: f64) -> workcell::Result<CycleReport> {
        self.poll(now);
        let report = if self.link.joint() {
            let angles = self.link.angles().copied().unwrap_or_default();
            self.cell.joint_cycle(&angles)
        } else {
            self.cell.cycle(&TaskInput::from_slave(self.link.slave()))
        };
        if let Some(r) = &self.recorder {
            r.slave_cycle(
                if now.is_finite() {
                    now
                } else {
                    self.cell.time()
                },
                self,
            );
            r.tick();
        }
        report
    }

    /// Switches what the slave executes at run time: the link then takes the frames of
    /// `control` only, and the workcell ramps the hand from one path to the other
    /// ([`Workcell::set_control`]). A master's control request over the link does the same.
    pub fn set_control(&mut self, control: Control) {
        self.link.set_joint(control == Control::Joint);
        self.cell.set_control(control);
    }

    /// The slave link.
    pub const fn link(&self) -> &SlaveLink {
        &self.link
    }

    /// The slave's state.
    pub const fn state(&self) -> SlaveState {
        self.link.state()
    }

    /// The workcell.
    pub const fn cell(&self) -> &Workcell {
        &self.cell
    }

    /// The workcell, mutably (re-place the object, reset).
    pub fn cell_mut(&mut self) -> &mut Workcell {
        &mut self.cell
    }

    /// The slave states entered so far, in order (at most 10 000).
    pub fn states(&self) -> &[String] {
        &self.states
    }
}
