//! A remote slave for the app: the master's end of the UDP link (`docs/protocol.md`) as a
//! small non-blocking object that a logic step calls once per cycle, so the trainer (or any
//! other loop that owns a [`Master`]) can drive a slave process on another machine —
//! `taskman slave` beside a real hand — while its own simulation mirrors the same commands.
//!
//! [`RemoteSlave::send`] builds and sends the cycle's command datagram from the caller's
//! master; [`RemoteSlave::poll`] takes in whatever acks arrived and feeds the slave's
//! acknowledged state back to that master (sync). Nothing blocks; times are the caller's
//! clock in seconds. `taskman master` runs on it.

use std::net::{SocketAddr, UdpSocket};

use tasklib::link::{LinkKey, MasterLink, MasterLinkConfig, MasterLinkStats};
use tasklib::master::Master;

use crate::error::{Error, Result};

/// The master's end of the link to one remote slave.
#[derive(Debug)]
pub struct RemoteSlave {
    socket: UdpSocket,
    link: MasterLink,
    remote: SocketAddr,
    bytes_sent: u64,
    send_errors: u64,
    buf: Vec<u8>,
}

fn io(remote: SocketAddr, what: &str, e: &std::io::Error) -> Error {
    Error::Invalid(format!("link to {remote}: {what}: {e}"))
}

impl RemoteSlave {
    /// A non-blocking socket aimed at `remote`; `key` pairs the link (HMAC tags).
    pub fn connect(remote: SocketAddr, key: Option<LinkKey>) -> Result<Self> {
        let local: SocketAddr = if remote.is_ipv4() {
            ([0, 0, 0, 0], 0).into()
        } else {
            (std::net::Ipv6Addr::UNSPECIFIED, 0).into()
        };
        let socket = UdpSocket::bind(local).map_err(|e| io(remote, "binding", &e))?;
        socket
            .connect(remote)
            .map_err(|e| io(remote, "connecting", &e))?;
        socket
            .set_nonblocking(true)
            .map_err(|e| io(remote, "configuring", &e))?;
        Ok(Self {
            socket,
            link: MasterLink::new(MasterLinkConfig {
                key,
                ..MasterLinkConfig::default()
            }),
            remote,
            bytes_sent: 0,
            send_errors: 0,
            buf: vec![0; 2048],
        })
    }

    /// Sends this cycle's command, built from `master` with displacement `dx` at `now`.
    /// `master` is updated as building a command updates it (the held Δx per DoF). Returns
    /// the datagram's length; a failed send (nobody listening yet) is counted, not an error.
    pub fn send(&mut self, master: &mut Master, dx: f32, now: f64) -> usize {
        *self.link.master_mut() = master.clone();
        let d = self.link.command(dx, now);
        *master = self.link.master().clone();
        match self.socket.send(&d) {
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

    /// Takes in every ack waiting on the socket at `now`; each fresh one's slave state goes
    /// to `master` (its sync). Returns how many were fresh.
    pub fn poll(&mut self, master: &mut Master, now: f64) -> usize {
        let mut fresh = 0;
        loop {
            let n = match self.socket.recv(&mut self.buf) {
                Ok(n) => n,
                Err(e) if e.kind() == std::io::ErrorKind::WouldBlock => break,
                // An ICMP error from an earlier send: nothing arrived.
                Err(_) => continue,
            };
            if let Ok(ack) = self.link.receive_ack(&self.buf[..n], now) {
                master.on_ack(ack.state);
                fresh += 1;
            }
        }
        fresh
    }

    /// Link health: sync, RTT, loss, clock offset, the slave's hold, drops.
    pub fn stats(&self) -> MasterLinkStats {
        self.link.stats()
    }

    /// The slave's address.
    pub const fn remote(&self) -> SocketAddr {
        self.remote
    }

    /// UDP payload bytes sent so far.
    pub const fn bytes_sent(&self) -> u64 {
        self.bytes_sent
    }

    /// Sends that failed (the slave not listening yet, no route).
    pub const fn send_errors(&self) -> u64 {
        self.send_errors
    }

    /// The socket, to wait on it (`poll(2)`) between cycles.
    pub const fn socket(&self) -> &UdpSocket {
        &self.socket
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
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
        let mut remote = RemoteSlave::connect(slave_socket.local_addr().unwrap(), None).unwrap();
        let mut master = Master::new();
        master.apply(Gesture::Formation(Formation::Three)).unwrap();
        master
            .apply(Gesture::Grasp(FingerMode::Three.grasp()))
            .unwrap();
        let mut buf = [0u8; 64];
        for i in 0..5 {
            let t = f64::from(i) * 0.04;
            assert_eq!(remote.send(&mut master, 0.0, t), 8);
            let (n, from) = slave_socket.recv_from(&mut buf).unwrap();
            let r = slave.receive(&buf[..n], t);
            assert!(r.reply);
            slave_socket.send_to(&slave.ack(t), from).unwrap();
            // The ack is on loopback: wait for it with the socket's own readiness.
            let mut fds = [rustix::event::PollFd::new(
                remote.socket(),
                rustix::event::PollFlags::IN,
            )];
            rustix::event::poll(&mut fds, None).unwrap();
            assert_eq!(remote.poll(&mut master, t + 0.001), 1);
        }
        assert_eq!(slave.state(), SlaveState::Grasp(FingerMode::Three));
        let s = remote.stats();
        assert!(s.sync.is_in_sync(), "{s:?}");
        assert_eq!((s.sent, s.acks, s.confirmed), (5, 5, 5));
        assert_eq!(remote.bytes_sent(), 40);
    }
}
