//! A slave in this process: the command datagrams are really encoded by the master's link end
//! and decoded by the slave's ([`crate::slave_side::SlaveSide`]), as over UDP but without a
//! socket, and the workcell beside the slave runs in simulated time ([`InProcess::advance_to`]).

use tasklib::link::{
    AckDatagram, MasterEvent, MasterLink, MasterLinkConfig, MasterLinkStats, SlaveLinkConfig,
};
use tasklib::master::Master;
use tasklib::wire::TaskCommand;
use workcell::Workcell;

use super::SlaveEndpoint;
use crate::slave_side::SlaveSide;

/// The master's link end and a slave side, in one process.
#[derive(Debug)]
pub struct InProcess {
    link: MasterLink,
    slave: SlaveSide,
    acks: Vec<AckDatagram>,
    bytes_sent: u64,
    /// The slave side's clock (s): never goes back.
    clock: f64,
}

impl InProcess {
    /// A slave driving `cell` (no pairing key: nothing leaves the process), with the default
    /// fail-safe hold.
    pub fn new(cell: Workcell) -> Self {
        let clock = cell.time();
        Self {
            link: MasterLink::new(MasterLinkConfig::default()),
            // The rate limit guards a slave against bursts from the network; this one hears
            // only this master, which sends one command per batch of samples. With the limit
            // on, a trainer's two commands a few ms apart (a cycle and a keep-alive) made its
            // runs depend on the frame rate (the waiting command applied at another poll).
            slave: SlaveSide::new(
                cell,
                SlaveLinkConfig {
                    min_interval: 0.0,
                    ..SlaveLinkConfig::default()
                },
            ),
            acks: Vec::new(),
            bytes_sent: 0,
            clock,
        }
    }

    fn tick(&mut self, t: f64) -> f64 {
        if t.is_finite() {
            self.clock = self.clock.max(t);
        }
        self.clock
    }

    /// Runs the workcell's control cycles due by `t` (its clock), at most `max_cycles`;
    /// returns how many ran. The slave's fail-safe hold watches the same clock.
    pub fn advance_to(&mut self, t: f64, max_cycles: usize) -> usize {
        let period = workcell::CONTROL_PERIOD;
        let mut n = 0;
        while n < max_cycles && self.slave.cell().time() + 0.5 * period <= t {
            let now = self.tick(self.slave.cell().time());
            // An adapter error is kept by the workcell (shown by the window and the status).
            let _ = self.slave.control(now);
            n += 1;
        }
        n
    }

    /// Records the slave side from now on into `recorder`; a master side run against this
    /// endpoint by [`crate::scenario::run_trace`] records into it too.
    pub fn set_recorder(&mut self, recorder: Option<crate::recorder::Recorder>) {
        self.slave.set_recorder(recorder);
    }

    /// The slave side.
    pub const fn slave(&self) -> &SlaveSide {
        &self.slave
    }

    /// The slave side, mutably.
    pub fn slave_mut(&mut self) -> &mut SlaveSide {
        &mut self.slave
    }

    /// The workcell.
    pub const fn cell(&self) -> &Workcell {
        self.slave.cell()
    }

    /// The workcell, mutably.
    pub fn cell_mut(&mut self) -> &mut Workcell {
        self.slave.cell_mut()
    }
}

impl InProcess {
    /// Hands this cycle's datagrams to the slave side and its replies back to the link;
    /// returns the payload bytes.
    fn deliver(&mut self, out: &tasklib::link::Outgoing, now: f64) -> usize {
        let t = self.tick(now);

        let mut bytes = 0;
        for d in out.iter() {
            bytes += d.len();
            let Some(reply) = self.slave.receive(d, t).reply else {
                continue;
            };
            match self.link.receive(&reply, now) {
                Ok(MasterEvent::Ack(a)) => self.acks.push(a),
                // The first cycle's hello opened the session: the master learns the slave's
                // state, and its next command is built from it.
                Ok(MasterEvent::Session { state, hold }) => {
                    self.acks.push(super::udp::session_ack(state, hold));
                }
                Ok(MasterEvent::Control { .. }) | Err(_) => {}
            }
        }
        self.bytes_sent += bytes as u64;
        bytes
    }
}

impl SlaveEndpoint for InProcess {
    fn send(&mut self, command: TaskCommand, now: f64) -> usize {
        let out = self.link.command(command, now);
        self.deliver(&out, now)
    }

    fn send_joint(&mut self, angles: &[f32; tasklib::link::JOINT_ANGLES], now: f64) -> usize {
        let out = self.link.joint(angles, now);
        self.deliver(&out, now)
    }

    fn send_control(&mut self, control: workcell::Control, now: f64) -> usize {
        let out = self.link.control(control == workcell::Control::Joint, now);
        self.deliver(&out, now)
    }

    fn slave_control(&self) -> Option<workcell::Control> {
        super::control::from_joint(self.link.slave_control())
    }

    fn acks(&mut self, _now: f64, out: &mut Vec<AckDatagram>) {
        out.append(&mut self.acks);
    }

    fn stats(&self, master: &Master) -> MasterLinkStats {
        self.link.stats(master)
    }

    fn bytes_sent(&self) -> u64 {
        self.bytes_sent
    }

    fn describe(&self) -> String {
        "in this process".into()
    }
}
