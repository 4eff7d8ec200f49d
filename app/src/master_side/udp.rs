//! A slave process behind a carrier (`docs/protocol.md`): the master's end of the link as a
//! small non-blocking endpoint that a loop calls once per cycle — `taskman master`, or the
//! trainer driving `taskman slave` beside a real hand while its own simulation mirrors the
//! commands. The datagrams travel over UDP ([`RemoteSlave::connect`]) or any other
//! [`Carrier`] ([`RemoteSlave::over`]: the lab's Zenoh network); the bytes are the same.
//!
//! [`RemoteSlave::send`] wraps the cycle's command in a datagram and sends it;
//! [`RemoteSlave::acks`] takes in whatever acks arrived. Nothing blocks; times are the
//! caller's clock in seconds.

use std::net::SocketAddr;
use std::time::Instant;

use tasklib::link::{
    AckDatagram, LinkKey, MasterEvent, MasterLink, MasterLinkConfig, MasterLinkStats,
};
use tasklib::master::Master;
use tasklib::wire::TaskCommand;

use super::SlaveEndpoint;
use crate::carrier::{Carrier, UdpCarrier};
use crate::error::{Error, Result};
use crate::recorder::Recorder;

/// The master's end of the link to one remote slave.
#[derive(Debug)]
pub struct RemoteSlave {
    carrier: Box<dyn Carrier>,
    link: MasterLink,
    bytes_sent: u64,
    send_errors: u64,
    buf: Vec<u8>,
    recorder: Option<Recorder>,
}

/// The master's end over UDP (the name before the carrier was generalised).
pub type UdpSlave = RemoteSlave;

impl RemoteSlave {
    /// A non-blocking UDP socket aimed at `remote`; `key` pairs the link (`None`:
    /// `--insecure`).
    pub fn connect(remote: SocketAddr, key: Option<LinkKey>) -> Result<Self> {
        let carrier = UdpCarrier::connect(remote)
            .map_err(|e| Error::Invalid(format!("link to {remote}: {e}")))?;
        Ok(Self::over(Box::new(carrier), key))
    }

    /// The link over `carrier`; `key` pairs it (`None`: `--insecure`).
    pub fn over(carrier: Box<dyn Carrier>, key: Option<LinkKey>) -> Self {
        Self {
            carrier,
            link: MasterLink::new(MasterLinkConfig {
                key,
                ..MasterLinkConfig::default()
            }),
            bytes_sent: 0,
            send_errors: 0,
            buf: vec![0; 2048],
            recorder: None,
        }
    }

    /// Records every datagram sent and received from now on into `recorder`.
    pub fn set_recorder(&mut self, recorder: Option<Recorder>) {
        self.recorder = recorder;
    }

    /// The sequence number the next command gets.
    pub const fn next_seq(&self) -> u32 {
        self.link.next_seq()
    }

    /// Whether a session with the slave runs (a challenge answered the hello).
    pub const fn in_session(&self) -> bool {
        self.link.in_session()
    }

    /// Sends that failed (the slave not listening yet, no route, the cell taken over).
    pub const fn send_errors(&self) -> u64 {
        self.send_errors
    }

    /// Waits until a datagram from the slave is there or `deadline` passed (no spinning).
    pub fn wait(&mut self, deadline: Instant) -> std::io::Result<bool> {
        self.carrier.wait(deadline)
    }

    /// Publishes the master's JSON status to the lab (nothing over UDP).
    pub fn publish_status(&self, json: &[u8]) {
        self.carrier.publish_status(json);
    }

    /// The carrier (whether the slave is there, a take-over).
    pub fn carrier(&mut self) -> &mut dyn Carrier {
        self.carrier.as_mut()
    }
}

/// The state a challenge reports, as the ack the master side hands to its master.
pub(super) const fn session_ack(state: tasklib::state::SlaveState, hold: bool) -> AckDatagram {
    AckDatagram {
        state,
        hold,
        last_seq: 0,
        slave_time_us: 0,
    }
}

impl RemoteSlave {
    /// Sends one datagram; returns the bytes sent (0: failed, counted).
    fn transmit(&mut self, d: &[u8]) -> usize {
        match self.carrier.send(d, None) {
            Ok(n) => {
                self.bytes_sent += n as u64;
                n
            }
            Err(_) => {
                self.send_errors += 1;
                0
            }
        }
    }
}

impl SlaveEndpoint for RemoteSlave {
    fn send_joint(&mut self, angles: &[f32; tasklib::link::JOINT_ANGLES], now: f64) -> usize {
        let out = self.link.joint(angles, now);
        if let Some(r) = &self.recorder {
            out.iter().for_each(|d| r.wire(now, d));
        }
        out.iter().map(|d| self.transmit(d)).sum()
    }

    fn send_control(&mut self, control: workcell::Control, now: f64) -> usize {
        let out = self.link.control(control == workcell::Control::Joint, now);
        if let Some(r) = &self.recorder {
            out.iter().for_each(|d| r.wire(now, d));
        }
        out.iter().map(|d| self.transmit(d)).sum()
    }

    fn slave_control(&self) -> Option<workcell::Control> {
        super::control::from_joint(self.link.slave_control())
    }

    fn send(&mut self, command: TaskCommand, now: f64) -> usize {
        let out = self.link.command(command, now);
        if let Some(r) = &self.recorder {
            out.iter().for_each(|d| r.wire(now, d));
        }
        out.iter().map(|d| self.transmit(d)).sum()
    }

    fn acks(&mut self, now: f64, out: &mut Vec<AckDatagram>) {
        // A bound on the datagrams taken per call, so a flood cannot keep the loop here.
        for _ in 0..1024 {
            let n = match self.carrier.recv(&mut self.buf, None) {
                Ok(Some((n, _))) => n,
                Ok(None) => break,
                // An ICMP error from an earlier send (nobody listening): nothing arrived.
                Err(_) => continue,
            };
            if let Some(r) = &self.recorder {
                r.wire(now, &self.buf[..n]);
            }
            match self.link.receive(&self.buf[..n], now) {
                Ok(MasterEvent::Ack(ack)) => out.push(ack),
                // A session began: the slave's state reaches the master as an ack's would.
                Ok(MasterEvent::Session { state, hold }) => out.push(session_ack(state, hold)),
                // The slave's control: kept by the link (`slave_control`).
                Ok(MasterEvent::Control { .. }) | Err(_) => {}
            }
        }
    }

    fn stats(&self, master: &Master) -> MasterLinkStats {
        self.link.stats(master)
    }

    fn bytes_sent(&self) -> u64 {
        self.bytes_sent
    }

    fn describe(&self) -> String {
        self.carrier.describe()
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use std::net::UdpSocket;
    use std::time::Duration;

    use tasklib::gesture::{FingerMode, Formation, Gesture};
    use tasklib::link::{SlaveLink, SlaveLinkConfig};
    use tasklib::state::SlaveState;

    use super::*;

    #[test]
    fn a_remote_slave_follows_and_acks() {
        let slave_socket = UdpSocket::bind("127.0.0.1:0").unwrap();
        slave_socket
            .set_read_timeout(Some(Duration::from_secs(5)))
            .unwrap();
        let mut slave = SlaveLink::new(SlaveLinkConfig::default());
        let mut remote = UdpSlave::connect(slave_socket.local_addr().unwrap(), None).unwrap();
        let wait = |remote: &mut UdpSlave| {
            // The reply is on loopback: wait for it with the socket's own readiness.
            assert!(
                remote
                    .wait(std::time::Instant::now() + Duration::from_secs(5))
                    .unwrap()
            );
        };
        let mut master = Master::new();
        master.apply(Gesture::Formation(Formation::Three)).unwrap();
        master
            .apply(Gesture::Grasp(FingerMode::Three.grasp()))
            .unwrap();
        let mut buf = [0u8; 64];
        // The first cycle opens the session: a hello, its challenge, then the command.
        assert_eq!(remote.send(master.command(0.0), 0.0), 25);
        let (n, from) = slave_socket.recv_from(&mut buf).unwrap();
        let r = slave.receive(&buf[..n], 0.0);
        slave_socket.send_to(&r.reply.unwrap(), from).unwrap();
        wait(&mut remote);
        let mut acks = Vec::new();
        remote.acks(0.001, &mut acks);
        assert_eq!(acks.len(), 1, "the challenge tells the slave's state");
        assert!(remote.in_session());
        master.on_ack(acks[0].state);
        for i in 1..=5 {
            let t = f64::from(i) * 0.04;
            assert_eq!(remote.send(master.command(0.0), t), 16);
            let (n, from) = slave_socket.recv_from(&mut buf).unwrap();
            let r = slave.receive(&buf[..n], t);
            assert!(r.fresh());
            slave_socket.send_to(&r.reply.unwrap(), from).unwrap();
            wait(&mut remote);
            let mut acks = Vec::new();
            remote.acks(t + 0.001, &mut acks);
            assert_eq!(acks.len(), 1);
            master.on_ack(acks[0].state);
        }
        assert_eq!(slave.state(), SlaveState::Grasp(FingerMode::Three));
        let s = remote.stats(&master);
        assert!(s.sync.is_in_sync(), "{s:?}");
        assert_eq!((s.sent, s.acks, s.confirmed, s.sessions), (5, 5, 5, 1));
        assert_eq!(remote.bytes_sent(), 25 + 5 * 16);
    }
}
