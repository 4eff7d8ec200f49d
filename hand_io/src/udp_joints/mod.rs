//! The `udp-joints` output: per-joint impedance targets over UDP, state back.
//!
//! Every [`EndEffector::command`] first takes in whatever state datagrams arrived (the
//! socket never blocks), then sends one command datagram ([`wire`]) with the targets. If no
//! valid state arrived for [`UdpJointsConfig::timeout`] (also counted from the first command
//! when none ever arrived), the connection is **lost**: `command` returns an error naming the
//! silence, the datagram sent repeats the last targets flagged HOLD (the hand keeps its
//! pose), and [`UdpJoints::health`] reports it, until state flows again.
//!
//! Targets outside a joint's limits, or non-finite values, are refused (nothing is sent);
//! wrap the output in [`tasklib::effector::LimitedEffector`] to clamp instead.

pub mod wire;

use std::net::{SocketAddr, UdpSocket};
use std::time::{Duration, Instant};

use tasklib::effector::{EndEffector, JointCommand, JointInfo, JointState, LinkContact};

use crate::OutputHealth;
use crate::error::{Error, Result};
use wire::{FLAG_FAULT, FLAG_HOLD, Frame, Kind};

/// Settings of a [`UdpJoints`] output.
#[derive(Debug, Clone)]
pub struct UdpJointsConfig {
    /// Where the hand's controller listens.
    pub remote: SocketAddr,
    /// Silence after which the connection counts as lost (default 50 ms).
    pub timeout: Duration,
    /// The hand's contact-sensing links, in the order its state datagrams report them
    /// (empty: the hand reports none, and adapters detect contact from lag and torque).
    pub contact_links: Vec<String>,
}

impl UdpJointsConfig {
    /// The default timeout to `remote`.
    pub const fn new(remote: SocketAddr) -> Self {
        Self {
            remote,
            timeout: Duration::from_millis(50),
            contact_links: Vec::new(),
        }
    }
}

/// A hand behind the `udp-joints` stream.
#[derive(Debug)]
pub struct UdpJoints {
    socket: UdpSocket,
    config: UdpJointsConfig,
    joints: Vec<JointInfo>,
    state: Vec<JointState>,
    contacts: Vec<LinkContact>,
    last_sent: Option<Vec<[f32; 3]>>,
    seq: u32,
    last_state_seq: Option<u32>,
    last_heard: Option<Instant>,
    first_sent: Option<Instant>,
    start: Instant,
    lost: bool,
    fault: bool,
    health: OutputHealth,
    buf: Vec<u8>,
}

impl UdpJoints {
    /// Binds a local socket and aims it at `config.remote`; `joints` are the hand's
    /// commanded joints in command order (the hand must report the same count).
    pub fn connect(config: UdpJointsConfig, joints: Vec<JointInfo>) -> Result<Self> {
        if joints.is_empty() || joints.len() > wire::MAX_JOINTS {
            return Err(Error::TooMany {
                driver: "udp-joints",
                what: "joints",
                got: joints.len(),
                min: 1,
                max: wire::MAX_JOINTS,
            });
        }
        let local: SocketAddr = if config.remote.is_ipv4() {
            ([0, 0, 0, 0], 0).into()
        } else {
            (std::net::Ipv6Addr::UNSPECIFIED, 0).into()
        };
        let io = |what: &str| {
            let what = format!("udp-joints {what} {}", config.remote);
            move |source| Error::Io { what, source }
        };
        let socket = UdpSocket::bind(local).map_err(io("binding a socket for"))?;
        socket.connect(config.remote).map_err(io("connecting to"))?;
        socket.set_nonblocking(true).map_err(io("configuring"))?;
        let state = joints
            .iter()
            .map(|j| JointState {
                position: if j.lower <= 0.0 && 0.0 <= j.upper {
                    0.0
                } else {
                    j.lower
                },
                ..JointState::default()
            })
            .collect();
        let contacts = config
            .contact_links
            .iter()
            .map(|l| LinkContact {
                link: l.clone(),
                in_contact: false,
                normal_force: 0.0,
            })
            .collect();
        Ok(Self {
            socket,
            config,
            joints,
            state,
            contacts,
            last_sent: None,
            seq: 0,
            last_state_seq: None,
            last_heard: None,
            first_sent: None,
            start: Instant::now(),
            lost: false,
            fault: false,
            health: OutputHealth::default(),
            buf: vec![0; wire::MAX_DATAGRAM + 1],
        })
    }

    /// Connection health and counters.
    pub fn health(&self) -> OutputHealth {
        let mut h = self.health.clone();
        h.connected = self.last_heard.is_some() && !self.lost && !self.fault;
        h
    }

    /// Whether the hand reported a fault in its last state.
    pub const fn fault(&self) -> bool {
        self.fault
    }

    /// Takes in every state datagram waiting on the socket.
    pub fn poll(&mut self) {
        loop {
            let n = match self.socket.recv(&mut self.buf) {
                Ok(n) => n,
                Err(e) if e.kind() == std::io::ErrorKind::WouldBlock => break,
                // A refused port (ICMP) or other error: nothing arrived.
                Err(e) => {
                    self.health.last_error = Some(format!("receive: {e}"));
                    break;
                }
            };
            match wire::decode(&self.buf[..n]) {
                Ok(f)
                    if f.kind == Kind::State
                        && f.joints.len() == self.joints.len()
                        && f.contacts.len() == self.contacts.len() =>
                {
                    let fresh = self.last_state_seq.is_none_or(|s| f.seq > s);
                    if !fresh {
                        self.health.dropped += 1;
                        continue;
                    }
                    self.last_state_seq = Some(f.seq);
                    for (s, v) in self.state.iter_mut().zip(&f.joints) {
                        *s = JointState {
                            position: v[0],
                            velocity: v[1],
                            effort: v[2],
                        };
                    }
                    for (c, &v) in self.contacts.iter_mut().zip(&f.contacts) {
                        c.in_contact = v >= 0.0;
                        c.normal_force = v.max(0.0);
                    }
                    self.fault = f.flags & FLAG_FAULT != 0;
                    self.last_heard = Some(Instant::now());
                    self.health.received += 1;
                }
                Ok(f) => {
                    self.health.dropped += 1;
                    self.health.last_error = Some(format!(
                        "{} with {} joints and {} contact links (expected a state report, {} and {})",
                        f.kind,
                        f.joints.len(),
                        f.contacts.len(),
                        self.joints.len(),
                        self.contacts.len()
                    ));
                }
                Err(e) => {
                    self.health.dropped += 1;
                    self.health.last_error = Some(e.to_string());
                }
            }
        }
    }

    /// Whether the stream is silent past the timeout (updates the loss counter).
    fn check_lost(&mut self, now: Instant) -> Option<Error> {
        let since = self.last_heard.or(self.first_sent)?;
        let silent = now.duration_since(since);
        if silent <= self.config.timeout {
            self.lost = false;
            return None;
        }
        if !self.lost {
            self.lost = true;
            self.health.losses += 1;
        }
        Some(Error::Lost {
            peer: format!("udp-joints {}", self.config.remote),
            silent_ms: silent.as_millis() as u64,
            limit_ms: self.config.timeout.as_millis() as u64,
        })
    }

    fn send(&mut self, joints: Vec<[f32; 3]>, flags: u8) -> Result<()> {
        self.seq = self.seq.wrapping_add(1);
        let frame = Frame {
            kind: Kind::Command,
            seq: self.seq,
            ack: 0,
            flags,
            joints,
            contacts: Vec::new(),
        };
        let mut out = Vec::with_capacity(wire::datagram_len(frame.joints.len(), 0));
        wire::encode(&frame, &mut out)?;
        self.first_sent.get_or_insert_with(Instant::now);
        self.health.sent += 1;
        match self.socket.send(&out) {
            Ok(_) => {}
            // Nobody listening yet (ICMP refused): the silence is reported as a loss.
            Err(e) => self.health.last_error = Some(format!("send: {e}")),
        }
        if flags & FLAG_HOLD == 0 {
            self.last_sent = Some(frame.joints);
        }
        Ok(())
    }

    /// Checks one command against the joint's limits.
    fn check(&self, i: usize, c: &JointCommand) -> Result<()> {
        let j = &self.joints[i];
        let bad = |what: &str| {
            Err(Error::TargetRefused {
                driver: "udp-joints",
                joint: j.name.clone(),
                reason: format!(
                    "{what} (position {}, stiffness {}, damping {}; limits {}..{})",
                    c.position, c.stiffness, c.damping, j.lower, j.upper
                ),
            })
        };
        if !(c.position.is_finite() && c.stiffness.is_finite() && c.damping.is_finite()) {
            return bad("has a non-finite value");
        }
        if c.stiffness < 0.0 || c.damping < 0.0 {
            return bad("has a negative gain");
        }
        if j.lower.is_finite() && j.upper.is_finite() && !(j.lower..=j.upper).contains(&c.position)
        {
            return bad("target outside its limits");
        }
        Ok(())
    }
}

impl EndEffector for UdpJoints {
    fn joints(&self) -> &[JointInfo] {
        &self.joints
    }

    fn command(&mut self, commands: &[JointCommand]) -> tasklib::Result<()> {
        if commands.len() != self.joints.len() {
            return Err(Error::CountMismatch {
                driver: "udp-joints",
                what: "commands",
                got: commands.len(),
                joints: self.joints.len(),
            }
            .into());
        }
        for (i, c) in commands.iter().enumerate() {
            self.check(i, c)?;
        }
        self.poll();
        if let Some(lost) = self.check_lost(Instant::now()) {
            // Keep the hand where it was told last; the new targets are not sent.
            if let Some(last) = self.last_sent.clone() {
                self.send(last, FLAG_HOLD)?;
            } else {
                self.send(
                    commands
                        .iter()
                        .map(|c| [c.position, c.stiffness, c.damping])
                        .collect(),
                    FLAG_HOLD,
                )?;
            }
            self.health.last_error = Some(lost.to_string());
            return Err(lost.into());
        }
        self.send(
            commands
                .iter()
                .map(|c| [c.position, c.stiffness, c.damping])
                .collect(),
            0,
        )?;
        if self.fault {
            return Err(Error::HandFault {
                driver: "udp-joints",
            }
            .into());
        }
        Ok(())
    }

    fn read_state(&self, out: &mut [JointState]) -> tasklib::Result<()> {
        if out.len() != self.state.len() {
            return Err(Error::CountMismatch {
                driver: "udp-joints",
                what: "state slots",
                got: out.len(),
                joints: self.state.len(),
            }
            .into());
        }
        out.copy_from_slice(&self.state);
        Ok(())
    }

    fn contacts(&self) -> Vec<LinkContact> {
        // While the stream is lost, report no contact rather than stale contact.
        if self.lost {
            return Vec::new();
        }
        self.contacts.clone()
    }

    fn time(&self) -> f64 {
        self.start.elapsed().as_secs_f64()
    }

    fn health(&self) -> OutputHealth {
        UdpJoints::health(self)
    }
}
