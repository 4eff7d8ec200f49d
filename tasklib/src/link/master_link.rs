//! The master's end of the link: the handshake, one command datagram per cycle, acks in,
//! link health.

use std::collections::VecDeque;

use serde::{Deserialize, Serialize};

use super::datagram::{
    self, AckDatagram, CommandDatagram, Datagram, DropReason, JOINT_ANGLES, JointDatagram, Kind,
};
use super::key::LinkKey;
use super::session::{self, Nonce, Nonces, SessionKeys};
use super::stats::{DropCounts, RttStats};
use crate::master::{Master, SyncStatus};
use crate::wire::TaskCommand;

/// Send times remembered for RTT matching.
const RING: usize = 256;
/// Recent (RTT, offset) samples the clock-offset estimate picks its minimum-RTT one from.
const OFFSET_WINDOW: usize = 64;
/// A hello is repeated after this long without its challenge (s).
pub const HELLO_RETRY: f64 = 0.2;
/// A running session with no fresh ack for this long (s) is renegotiated: hellos go out
/// beside the commands, so that a restarted slave (which knows no session) is found again.
pub const REKEY_AFTER: f64 = 0.5;

/// What a [`MasterLink`] needs to know.
#[derive(Debug, Clone, Default)]
pub struct MasterLinkConfig {
    /// The pairing key; `None` for an `--insecure` link (the public key: corruption is
    /// detected, nothing is authenticated).
    pub key: Option<LinkKey>,
    /// Where this end's handshake nonces come from ([`Nonces::Os`] on a real link).
    pub nonces: Nonces,
}

impl MasterLinkConfig {
    /// A keyed configuration.
    pub fn keyed(key: LinkKey) -> Self {
        Self {
            key: Some(key),
            ..Self::default()
        }
    }
}

/// A snapshot of the master's view of the link.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MasterLinkStats {
    /// Command datagrams produced.
    pub sent: u64,
    /// Fresh acks received.
    pub acks: u64,
    /// Sent commands whose acceptance an ack confirmed first-hand (RTT samples taken).
    pub confirmed: u64,
    /// Round-trip loss: the fraction of sent commands never confirmed (in-flight included).
    pub loss: f64,
    /// Median round-trip time, seconds.
    pub rtt_p50: Option<f64>,
    /// 99th-percentile round-trip time, seconds.
    pub rtt_p99: Option<f64>,
    /// Slave clock minus master clock, seconds (from the minimum-RTT recent exchange).
    pub clock_offset: Option<f64>,
    /// Half the RTT of the exchange the offset came from: its error bound, seconds.
    pub clock_offset_error: Option<f64>,
    /// Sync with the slave's state machine, as of the last fresh ack.
    pub sync: SyncStatus,
    /// Whether the last fresh ack showed the slave in hold.
    pub slave_hold: bool,
    /// Whether a session is running (a challenge answered the master's hello).
    pub in_session: bool,
    /// Sessions begun (the first, and one per renegotiation: a restarted slave, an outage).
    pub sessions: u64,
    /// Hello datagrams sent.
    pub hellos: u64,
    /// Ack and challenge datagrams dropped, by reason.
    pub dropped: DropCounts,
}

/// What a received datagram brought.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum MasterEvent {
    /// A fresh ack: its state goes to the caller's [`Master::on_ack`].
    Ack(AckDatagram),
    /// A fresh control ack: the slave executes joint space (`joint`) or task space — also
    /// [`MasterLink::slave_control`].
    Control {
        /// Whether the slave executes joint space.
        joint: bool,
        /// Whether the slave holds.
        hold: bool,
    },
    /// A challenge answered the hello: a session began. Its state goes to the caller's
    /// [`Master::on_ack`] like an ack's, so that the first command of the session is built
    /// knowing what the hand holds (a restarted master never releases by accident).
    Session {
        /// The slave's state.
        state: crate::state::SlaveState,
        /// Whether the slave holds (the next command then carries RESUME).
        hold: bool,
    },
}

/// The datagrams of one cycle: the command (once a session runs) and a hello (before, or
/// while renegotiating). Iterate to send them.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Outgoing {
    command: Option<Datagram>,
    hello: Option<Datagram>,
}

impl Outgoing {
    /// The command datagram, if a session runs.
    pub const fn command(&self) -> Option<&Datagram> {
        self.command.as_ref()
    }

    /// The hello datagram, if one is due.
    pub const fn hello(&self) -> Option<&Datagram> {
        self.hello.as_ref()
    }

    /// The datagrams in sending order.
    pub fn iter(&self) -> impl Iterator<Item = &Datagram> {
        self.command.iter().chain(self.hello.iter())
    }

    /// Bytes in all.
    pub fn len(&self) -> usize {
        self.iter().map(|d| d.len()).sum()
    }

    /// Whether there is nothing to send this cycle.
    pub fn is_empty(&self) -> bool {
        self.command.is_none() && self.hello.is_none()
    }
}

/// The master's sans-IO link endpoint: the datagram layer under a [`Master`] the caller
/// owns.
///
/// Per cycle: the caller's master builds the command ([`Master::command`]) and
/// [`MasterLink::command`] wraps it in what to send — before a session a hello instead (the
/// command is not sent: the challenge's [`MasterEvent::Session`] tells the master the slave's
/// state first, and the next cycle's command is built from it).
/// Every received datagram goes to [`MasterLink::receive`], whose fresh acks the caller
/// hands to its master ([`Master::on_ack`]). Times are the master's clock in seconds,
/// supplied by the caller.
///
/// Acks are taken in order (the slave's clock or their last sequence must advance); an
/// older one is dropped as stale. After a fresh ack with HOLD, commands carry RESUME until
/// an ack without HOLD arrives. With no fresh ack for [`REKEY_AFTER`], hellos go out beside
/// the commands, and the next challenge starts a new session.
#[derive(Debug, Clone)]
pub struct MasterLink {
    pairing: LinkKey,
    nonces: Nonces,
    session: Option<SessionKeys>,
    /// The hello waiting for its challenge: its nonce and when it was last sent.
    hello: Option<(Nonce, f64)>,
    /// The nonces of the last session begun (a repeated challenge is a duplicate).
    last_handshake: Option<(Nonce, Nonce)>,
    next_seq: u32,
    last_fresh: f64,
    ring: Vec<Option<(u32, f64)>>,
    best: Option<(u32, u64)>,
    resume: bool,
    slave_hold: bool,
    sent: u64,
    acks: u64,
    confirmed: u64,
    sessions: u64,
    hellos: u64,
    no_nonce: u64,
    rtt: RttStats,
    offsets: VecDeque<(f64, f64)>,
    dropped: DropCounts,
    last_command: Option<(u32, TaskCommand)>,
    /// The control the slave last reported in a control ack (`true`: joint space).
    slave_joint: Option<bool>,
}

impl MasterLink {
    /// A link endpoint with no session yet.
    pub fn new(config: MasterLinkConfig) -> Self {
        Self {
            pairing: config.key.unwrap_or_else(LinkKey::insecure),
            nonces: config.nonces,
            session: None,
            hello: None,
            last_handshake: None,
            next_seq: 1,
            last_fresh: f64::NEG_INFINITY,
            ring: vec![None; RING],
            best: None,
            resume: false,
            slave_hold: false,
            sent: 0,
            acks: 0,
            confirmed: 0,
            sessions: 0,
            hellos: 0,
            no_nonce: 0,
            rtt: RttStats::default(),
            offsets: VecDeque::with_capacity(OFFSET_WINDOW),
            dropped: DropCounts::new(),
            last_command: None,
            slave_joint: None,
        }
    }

    /// The sequence number the next command gets in the running session.
    pub const fn next_seq(&self) -> u32 {
        self.next_seq
    }

    /// Whether a session runs.
    pub const fn in_session(&self) -> bool {
        self.session.is_some()
    }

    /// Hellos that could not be made: the operating system gave no random nonce.
    pub const fn nonce_failures(&self) -> u64 {
        self.no_nonce
    }

    /// The last command sent and its sequence number.
    pub const fn last_command(&self) -> Option<(u32, TaskCommand)> {
        self.last_command
    }

    /// Whether commands currently carry RESUME.
    pub const fn resuming(&self) -> bool {
        self.resume
    }

    /// A hello at `now`, if one is due (none waiting, or the last one [`HELLO_RETRY`] ago).
    fn hello_due(&mut self, now: f64) -> Option<Datagram> {
        let nonce = match self.hello {
            Some((_, at)) if now - at < HELLO_RETRY => return None,
            Some((n, _)) => n,
            None => match self.nonces.draw() {
                Ok(n) => n,
                Err(_) => {
                    self.no_nonce = self.no_nonce.saturating_add(1);
                    return None;
                }
            },
        };
        self.hello = Some((nonce, now));
        self.hellos = self.hellos.saturating_add(1);
        Some(datagram::encode_hello(&nonce, &self.pairing))
    }

    fn seal(&mut self, command: TaskCommand, now: f64) -> Option<Datagram> {
        // Only called with a session (see `command`).
        let keys = self.session.as_ref()?;
        let seq = self.next_seq;
        let d = CommandDatagram {
            seq,
            resume: self.resume,
            command,
        };
        let bytes = datagram::encode_command(&d, &keys.command);
        self.ring[seq as usize % RING] = Some((seq, now));
        self.sent = self.sent.saturating_add(1);
        self.last_command = Some((seq, command));
        match seq.checked_add(1) {
            Some(n) => self.next_seq = n,
            // The session's sequence space is used up: a new session starts.
            None => self.session = None,
        }
        Some(bytes)
    }

    /// What to send this cycle in joint space at `now`: a joint frame carrying the glove's
    /// `angles` (rad, CyberGlove order) in the command's place (same sequence, RESUME flag and
    /// key), and a hello when one is due — as [`Self::command`] does.
    pub fn joint(&mut self, angles: &[f32; JOINT_ANGLES], now: f64) -> Outgoing {
        let Some(keys) = self.session.as_ref() else {
            return Outgoing {
                command: None,
                hello: self.hello_due(now),
            };
        };
        let seq = self.next_seq;
        let frame = JointDatagram {
            seq,
            resume: self.resume,
            angles: *angles,
        };
        let bytes = datagram::encode_joint(&frame, &keys.command);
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

    /// What to send this cycle for `command` (from [`Master::command`]) at `now`: the command
    /// datagram once a session runs, and a hello when one is due (see the type's doc).
    pub fn command(&mut self, command: TaskCommand, now: f64) -> Outgoing {
        if self.session.is_none() {
            return Outgoing {
                command: None,
                hello: self.hello_due(now),
            };
        }
        let command = self.seal(command, now);
        let hello = if now - self.last_fresh >= REKEY_AFTER {
            self.hello_due(now)
        } else {
            None
        };
        Outgoing { command, hello }
    }

    /// Whether `ack` is newer than the last fresh ack (its last sequence or the slave's
    /// clock advanced); `Err` names why not.
    fn freshness(&self, ack: &AckDatagram) -> Result<(), DropReason> {
        let Some((seq, time)) = self.best else {
            return Ok(());
        };
        use std::cmp::Ordering::{Equal, Greater};
        match (ack.last_seq.cmp(&seq), ack.slave_time_us.cmp(&time)) {
            (Greater, _) | (_, Greater) => Ok(()),
            (Equal, Equal) => Err(DropReason::Duplicate),
            _ => Err(DropReason::Stale),
        }
    }

    /// Handles one received datagram at `now`: a challenge to the waiting hello begins a
    /// session; a fresh ack updates hold, RTT and the clock offset and is returned (its state
    /// goes to the caller's [`Master::on_ack`]); anything else is dropped and counted.
    pub fn receive(&mut self, bytes: &[u8], now: f64) -> Result<MasterEvent, DropReason> {
        let res = match datagram::classify(bytes, true, !self.pairing.is_insecure()) {
            Ok(Kind::Challenge) => self.challenge(bytes, now),
            Ok(Kind::Ack) => self.ack(bytes, now).map(MasterEvent::Ack),
            Ok(Kind::ControlAck) => self.control_ack(bytes, now),
            Ok(Kind::Command | Kind::Hello | Kind::Joint | Kind::Control) => {
                Err(DropReason::WrongDirection)
            }
            Err(reason) => Err(reason),
        };
        if let Err(reason) = res {
            self.dropped.record(reason);
        }
        res
    }

    fn challenge(&mut self, bytes: &[u8], now: f64) -> Result<MasterEvent, DropReason> {
        let c = datagram::decode_challenge(bytes, &self.pairing)?;
        let (m, s) = (c.master, c.slave);
        if self.last_handshake == Some((m, s)) {
            return Err(DropReason::Duplicate);
        }
        if self.hello.map(|h| h.0) != Some(m) {
            return Err(DropReason::UnknownNonce);
        }
        let keys = session::derive(&self.pairing, &m, &s).map_err(|_| DropReason::BadTag)?;
        self.session = Some(keys);
        self.slave_joint = None;
        self.hello = None;
        self.last_handshake = Some((m, s));
        self.next_seq = 1;
        self.best = None;
        self.ring.iter_mut().for_each(|r| *r = None);
        self.last_fresh = now;
        self.sessions = self.sessions.saturating_add(1);
        self.slave_hold = c.hold;
        self.resume = c.hold;
        Ok(MasterEvent::Session {
            state: c.state,
            hold: c.hold,
        })
    }

    fn ack(&mut self, bytes: &[u8], now: f64) -> Result<AckDatagram, DropReason> {
        let keys = self.session.as_ref().ok_or(DropReason::NoSession)?;
        let ack = datagram::decode_ack(bytes, &keys.ack)?;
        self.take_fresh(&ack, now)?;
        Ok(ack)
    }

    /// Takes in a fresh acknowledgement at `now` (an ack, or a control ack's fields as one):
    /// hold, RTT, the clock offset; `Err` if it is not fresh.
    fn take_fresh(&mut self, ack: &AckDatagram, now: f64) -> Result<(), DropReason> {
        self.freshness(ack)?;
        self.best = Some((ack.last_seq, ack.slave_time_us));
        self.acks = self.acks.saturating_add(1);
        self.last_fresh = now;
        self.slave_hold = ack.hold;
        self.resume = ack.hold;
        let slot = &mut self.ring[ack.last_seq as usize % RING];
        if let Some((s, sent_at)) = *slot
            && s == ack.last_seq
        {
            *slot = None;
            let rtt = now - sent_at;
            self.confirmed = self.confirmed.saturating_add(1);
            self.rtt.push(rtt);
            if rtt.is_finite() && rtt >= 0.0 {
                let offset = ack.slave_time_us as f64 * 1e-6 - (sent_at + now) / 2.0;
                if self.offsets.len() == OFFSET_WINDOW {
                    self.offsets.pop_front();
                }
                self.offsets.push_back((rtt, offset));
            }
        }
        Ok(())
    }

    /// RTT samples (seconds).
    pub const fn rtt(&self) -> &RttStats {
        &self.rtt
    }

    /// A snapshot of the link's health, with `master`'s view of the slave's sync.
    pub fn stats(&self, master: &Master) -> MasterLinkStats {
        let best = self.offsets.iter().min_by(|a, b| a.0.total_cmp(&b.0));
        MasterLinkStats {
            sent: self.sent,
            acks: self.acks,
            confirmed: self.confirmed,
            loss: if self.sent == 0 {
                0.0
            } else {
                1.0 - self.confirmed as f64 / self.sent as f64
            },
            rtt_p50: self.rtt.p50(),
            rtt_p99: self.rtt.p99(),
            clock_offset: best.map(|b| b.1),
            clock_offset_error: best.map(|b| b.0 / 2.0),
            sync: master.sync(),
            slave_hold: self.slave_hold,
            in_session: self.session.is_some(),
            sessions: self.sessions,
            hellos: self.hellos,
            dropped: self.dropped.clone(),
        }
    }
}

#[path = "master_control.rs"]
mod control;

#[cfg(test)]
#[path = "master_link_tests.rs"]
mod tests;
