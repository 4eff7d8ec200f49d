//! Where the master's commands go: a slave in this process or behind a network link.

use tasklib::link::{AckDatagram, JOINT_ANGLES, MasterLinkStats};
use tasklib::master::Master;
use tasklib::wire::TaskCommand;

/// A slave the master side talks to. Times are the master's clock in seconds.
pub trait SlaveEndpoint {
    /// Sends this cycle's command at `now`; returns the payload bytes sent (0 when sending
    /// failed — nobody listening yet, no route — which the endpoint counts).
    fn send(&mut self, command: TaskCommand, now: f64) -> usize;

    /// Sends this cycle's joint frame at `now` (joint space): the calibrated glove `angles`
    /// (rad, CyberGlove order); returns the payload bytes sent.
    fn send_joint(&mut self, angles: &[f32; JOINT_ANGLES], now: f64) -> usize;

    /// Sends this cycle a control request at `now` in the command's place: asks the slave to
    /// execute `control`; returns the payload bytes sent. The slave's control ack is taken in
    /// by [`Self::acks`] and shown by [`Self::slave_control`].
    fn send_control(&mut self, control: workcell::Control, now: f64) -> usize;

    /// The control the slave last reported in a control ack, if it reported one.
    fn slave_control(&self) -> Option<workcell::Control>;

    /// Appends the fresh acknowledgements that arrived by `now` (stale, duplicate and
    /// corrupt ones are dropped and counted in [`Self::stats`]).
    fn acks(&mut self, now: f64, out: &mut Vec<AckDatagram>);

    /// The link's health, with `master`'s view of the slave's sync.
    fn stats(&self, master: &Master) -> MasterLinkStats;

    /// Payload bytes sent so far.
    fn bytes_sent(&self) -> u64;

    /// Where the slave is, in a few words (`in this process`, `udp 10.0.0.2:7700`).
    fn describe(&self) -> String;
}
