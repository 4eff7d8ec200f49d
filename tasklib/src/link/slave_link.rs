//! The slave's end of the link: handshakes, datagrams in, freshness, the fail-safe hold, the
//! rate limit, acks out.

use serde::{Deserialize, Serialize};

use super::control_frame::ControlDatagram;
use super::datagram::{
    self, AckDatagram, Challenge, CommandDatagram, Datagram, DropReason, JOINT_ANGLES,
    JointDatagram, Kind,
};
use super::key::LinkKey;
use super::session::{self, Nonce, Nonces, SessionKeys};
use super::stats::DropCounts;
use crate::slave::{Slave, SlaveRejection, SlaveTransition};
use crate::state::SlaveState;

/// Default time without a fresh datagram after which the slave holds (100 ms).
pub const HOLD_AFTER: f64 = 0.100;
/// The hold engages this much before its deadline, so that a loop waking up late (a busy
/// machine: up to 2.3 ms was measured with two compilers running) still engages it within
/// [`SlaveLinkConfig::hold_after`] of the last fresh command (5 ms).
pub const HOLD_EARLY: f64 = 0.005;
/// The shortest and longest accepted hold times, seconds (10 ms to 10 s): a longer one would
/// all but disable the fail-safe.
pub const HOLD_RANGE: (f64, f64) = (0.010, 10.0);
/// Default shortest time between two applied commands (20 ms, half the 40 ms cycle): a burst
/// of fresh commands is applied one per interval, the newest first in line.
pub const MIN_APPLY_INTERVAL: f64 = 0.020;

/// What a [`SlaveLink`] needs to know.
#[derive(Debug, Clone)]
pub struct SlaveLinkConfig {
    /// The pairing key; `None` for an `--insecure` link (the public key: corruption is
    /// detected, nothing is authenticated).
    pub key: Option<LinkKey>,
    /// Seconds without a fresh datagram before the fail-safe hold ([`HOLD_AFTER`], within
    /// [`HOLD_RANGE`]).
    pub hold_after: f64,
    /// Shortest time between two applied commands ([`MIN_APPLY_INTERVAL`]).
    pub min_interval: f64,
    /// Where this end's handshake nonces come from ([`Nonces::Os`] on a real link).
    pub nonces: Nonces,
    /// The slave executes joint space: it takes joint frames and drops task commands as
    /// [`DropReason::WrongControl`] (else the other way round).
    pub joint: bool,
}

impl Default for SlaveLinkConfig {
    fn default() -> Self {
        Self {
            key: None,
            hold_after: HOLD_AFTER,
            min_interval: MIN_APPLY_INTERVAL,
            nonces: Nonces::Os,
            joint: false,
        }
    }
}

impl SlaveLinkConfig {
    /// A keyed configuration with the default hold time.
    pub fn keyed(key: LinkKey) -> Self {
        Self {
            key: Some(key),
            ..Self::default()
        }
    }

    /// Checks the hold time: within [`HOLD_RANGE`] (a sentence naming the value if not).
    pub fn check(&self) -> Result<(), String> {
        let (lo, hi) = HOLD_RANGE;
        if !(self.hold_after.is_finite() && (lo..=hi).contains(&self.hold_after)) {
            return Err(format!(
                "a hold time of {} ms: it must be {} to {} ms, so that the fail-safe hold stays on",
                self.hold_after * 1e3,
                lo * 1e3,
                hi * 1e3
            ));
        }
        if !(self.min_interval.is_finite()
            && (0.0..=self.hold_after / 2.0).contains(&self.min_interval))
        {
            return Err(format!(
                "a command interval of {} ms: it must be 0 to half the hold time",
                self.min_interval * 1e3
            ));
        }
        Ok(())
    }
}

/// What happened to one received datagram.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SlaveEvent {
    /// Fresh and applied by the state machine.
    Applied {
        /// The sequence number in its session.
        seq: u32,
        /// The command applied.
        command: crate::wire::TaskCommand,
        /// The state change.
        transition: SlaveTransition,
    },
    /// A fresh joint frame, applied: its angles are [`SlaveLink::angles`].
    JointApplied {
        /// The sequence number in its session.
        seq: u32,
    },
    /// A fresh control request, applied: the slave executes `joint` space (or task space)
    /// from now on — [`SlaveLink::joint`].
    Control {
        /// The sequence number in its session.
        seq: u32,
        /// The control asked for and now in force: joint space (`true`) or task space.
        joint: bool,
        /// Whether it changed the control (else it was in force already).
        switched: bool,
    },
    /// Fresh, but the state machine refused the transition (counted there).
    Refused {
        /// The sequence number in its session.
        seq: u32,
        /// Why.
        rejection: SlaveRejection,
    },
    /// Fresh, but the slave is in hold and the datagram does not carry RESUME: not applied.
    Held {
        /// The sequence number in its session.
        seq: u32,
    },
    /// Fresh, but it came sooner than [`SlaveLinkConfig::min_interval`] after the last applied
    /// command: it is applied at the next [`SlaveLink::poll`] once the interval passed, unless
    /// a newer one replaces it.
    Deferred {
        /// The sequence number in its session.
        seq: u32,
    },
    /// A hello from the master: answered with a challenge (the reply) when `answered`, not
    /// when no nonce could be drawn. Nothing is applied.
    Handshake {
        /// Whether a challenge was made.
        answered: bool,
    },
    /// Dropped (counted): malformed, unauthenticated, of another session, duplicate or stale.
    Dropped(DropReason),
}

/// The outcome of [`SlaveLink::receive`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Receipt {
    /// What happened.
    pub event: SlaveEvent,
    /// The datagram to answer the sender with: the ack of a fresh command of the running
    /// session, or the challenge to a hello. Duplicates, stale and replayed datagrams get none.
    pub reply: Option<Datagram>,
}

impl Receipt {
    /// Whether the datagram was a fresh command of the running session, so its sender is the
    /// master (where heartbeats go). A hello is not: anyone may replay one.
    pub const fn fresh(&self) -> bool {
        matches!(
            self.event,
            SlaveEvent::Applied { .. }
                | SlaveEvent::JointApplied { .. }
                | SlaveEvent::Control { .. }
                | SlaveEvent::Refused { .. }
                | SlaveEvent::Held { .. }
                | SlaveEvent::Deferred { .. }
        )
    }
}

/// The slave link's counters.
#[derive(Debug, Clone, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct SlaveCounters {
    /// Datagrams received.
    pub received: u64,
    /// Fresh commands (intact, authentic, of the running session, newer than any before).
    pub accepted: u64,
    /// Commands the state machine applied.
    pub applied: u64,
    /// Commands the state machine refused.
    pub refused: u64,
    /// Fresh commands not applied because of the hold.
    pub held: u64,
    /// Fresh commands that came too soon after the last applied one and waited.
    pub deferred: u64,
    /// Waiting commands replaced by a newer one before their turn (never applied).
    pub coalesced: u64,
    /// Times the hold engaged.
    pub holds: u64,
    /// Times a RESUME command released the hold.
    pub resumes: u64,
    /// Control requests that switched what the slave executes.
    #[serde(default)]
    pub switches: u64,
    /// Hellos answered with a challenge.
    pub hellos: u64,
    /// Hellos not answered: the operating system gave no random nonce.
    pub handshake_failures: u64,
    /// Sessions begun (a command proved a challenge's keys).
    pub sessions: u64,
    /// The longest time from the last fresh command to the hold engaging, µs.
    pub hold_latency_max_us: u64,
    /// Dropped datagrams by reason.
    pub dropped: DropCounts,
}

/// The slave's sans-IO link endpoint, wrapping a [`Slave`].
///
/// Call [`SlaveLink::receive`] with every datagram and the slave's clock `now` (seconds,
/// finite and non-decreasing; the caller's clock — there is none inside), send the receipt's
/// reply to the sender, and call [`SlaveLink::poll`] by [`SlaveLink::next_deadline`] (and at
/// least every few milliseconds) so that the hold engages on time when nothing arrives.
///
/// Sessions: a hello tagged with the pairing key is answered with a challenge carrying a fresh
/// nonce and the slave's state; the keys derived from both nonces become the session's when a command tagged with
/// them arrives. Until then the running session goes on, so a replayed hello changes nothing,
/// and datagrams of any earlier session fail authentication.
///
/// Freshness: a command is applied only if its sequence number is greater than every one
/// accepted in the session, so nothing is ever applied out of order, and at most one per
/// [`SlaveLinkConfig::min_interval`] (the newest waiting one next).
///
/// Fail-safe hold: [`HOLD_EARLY`] before [`SlaveLinkConfig::hold_after`] without a fresh
/// command (once a first one arrived), the slave keeps its state and targets and applies
/// nothing until a fresh command carrying RESUME arrives — the master sets it only after it
/// has seen an ack with HOLD, so the command was built from the held state. Nothing releases
/// by itself: a release is the master's explicit standby command.
#[derive(Debug, Clone)]
pub struct SlaveLink {
    slave: Slave,
    pairing: LinkKey,
    nonces: Nonces,
    session: Option<SessionKeys>,
    /// The answered hello's nonce, the challenge's nonce and the keys they open.
    pending: Option<(Nonce, Nonce, SessionKeys)>,
    hold_after: f64,
    min_interval: f64,
    last_seq: u32,
    last_heard: Option<f64>,
    last_applied: Option<f64>,
    deferred: Option<CommandDatagram>,
    hold: bool,
    counters: SlaveCounters,
    /// Whether the slave executes joint space (see [`SlaveLinkConfig::joint`]).
    joint: bool,
    /// The glove angles of the last joint frame applied.
    angles: Option<[f32; JOINT_ANGLES]>,
    /// A fresh joint frame waiting for the rate limit.
    deferred_joint: Option<JointDatagram>,
    /// A fresh control request waiting for the rate limit.
    deferred_control: Option<ControlDatagram>,
}

impl SlaveLink {
    /// A link endpoint around a fresh slave (standby).
    pub fn new(config: SlaveLinkConfig) -> Self {
        Self::with_slave(Slave::new(), config)
    }

    /// A link endpoint around `slave`.
    pub fn with_slave(slave: Slave, config: SlaveLinkConfig) -> Self {
        Self {
            slave,
            pairing: config.key.unwrap_or_else(LinkKey::insecure),
            nonces: config.nonces,
            session: None,
            pending: None,
            hold_after: config.hold_after,
            min_interval: config.min_interval,
            last_seq: 0,
            last_heard: None,
            last_applied: None,
            deferred: None,
            hold: false,
            counters: SlaveCounters::default(),
            joint: config.joint,
            angles: None,
            deferred_joint: None,
            deferred_control: None,
        }
    }

    /// The wrapped state machine.
    pub const fn slave(&self) -> &Slave {
        &self.slave
    }

    /// The slave's state.
    pub const fn state(&self) -> SlaveState {
        self.slave.state()
    }

    /// The slave's displacement targets (see [`Slave::targets`]).
    pub const fn targets(&self) -> [f32; 6] {
        self.slave.targets()
    }

    /// Whether the fail-safe hold is engaged.
    pub const fn hold(&self) -> bool {
        self.hold
    }

    /// Whether a session is running (a command proved a handshake).
    pub const fn in_session(&self) -> bool {
        self.session.is_some()
    }

    /// Whether this end runs `--insecure` (no pairing key).
    pub const fn insecure(&self) -> bool {
        self.pairing.is_insecure()
    }

    /// The highest sequence number accepted in the running session; 0 before any.
    pub const fn last_seq(&self) -> u32 {
        self.last_seq
    }

    /// When the last fresh command arrived (the caller's clock), if any did.
    pub const fn last_heard(&self) -> Option<f64> {
        self.last_heard
    }

    /// The counters.
    pub const fn counters(&self) -> &SlaveCounters {
        &self.counters
    }

    /// When [`Self::poll`] has something to do next: engage the hold, or apply the waiting
    /// command. `None` when nothing is due.
    pub fn next_deadline(&self) -> Option<f64> {
        let hold = match (self.hold, self.last_heard) {
            (false, Some(t)) => Some(t + self.hold_after - HOLD_EARLY),
            _ => None,
        };
        let waiting = self.deferred.is_some()
            || self.deferred_joint.is_some()
            || self.deferred_control.is_some();
        let deferred = waiting.then(|| self.last_applied.map_or(0.0, |t| t + self.min_interval));
        match (hold, deferred) {
            (Some(a), Some(b)) => Some(a.min(b)),
            (a, b) => a.or(b),
        }
    }

    /// Engages the hold when nothing fresh arrived for the hold time, and applies a waiting
    /// command whose turn came; returns [`Self::hold`]. A non-finite `now` engages the hold
    /// at once (fail-safe).
    pub fn poll(&mut self, now: f64) -> bool {
        // Compared in whole microseconds, so that 100 ms of simulated 10 ms steps is 100 ms.
        if let Some(t) = self.last_heard
            && !self.hold
        {
            let waited = time_us(now).saturating_sub(time_us(t));
            if !now.is_finite() || waited >= time_us(self.hold_after - HOLD_EARLY) {
                self.hold = true;
                self.counters.holds = self.counters.holds.saturating_add(1);
                if now.is_finite() {
                    let max = &mut self.counters.hold_latency_max_us;
                    *max = (*max).max(waited);
                }
            }
        }
        if self.deferred.is_some()
            && self.due(now)
            && let Some(d) = self.deferred.take()
        {
            self.apply(&d, now);
        }
        if self.deferred_joint.is_some()
            && self.due(now)
            && let Some(d) = self.deferred_joint.take()
        {
            self.apply_joint(&d, now);
        }
        if self.deferred_control.is_some()
            && self.due(now)
            && let Some(d) = self.deferred_control.take()
        {
            self.apply_control(&d, now);
        }
        self.hold
    }

    /// Whether the rate limit lets a command be applied at `now`.
    fn due(&self, now: f64) -> bool {
        self.last_applied.is_none_or(|t| {
            now.is_finite() && time_us(now).saturating_sub(time_us(t)) >= time_us(self.min_interval)
        })
    }

    fn drop(&mut self, reason: DropReason) -> Receipt {
        self.counters.dropped.record(reason);
        Receipt {
            event: SlaveEvent::Dropped(reason),
            reply: None,
        }
    }

    /// Handles one received datagram at time `now` (see the type's doc).
    pub fn receive(&mut self, bytes: &[u8], now: f64) -> Receipt {
        self.counters.received = self.counters.received.saturating_add(1);
        self.poll(now);
        match datagram::classify(bytes, false, !self.pairing.is_insecure()) {
            Ok(Kind::Hello) => self.hello(bytes),
            Ok(Kind::Command) => self.command(bytes, now),
            Ok(Kind::Joint) => self.joint_frame(bytes, now),
            Ok(Kind::Control) => self.control_request(bytes, now),
            Ok(Kind::Ack | Kind::Challenge | Kind::ControlAck) => {
                self.drop(DropReason::WrongDirection)
            }
            Err(reason) => self.drop(reason),
        }
    }

    fn hello(&mut self, bytes: &[u8]) -> Receipt {
        let master = match datagram::decode_hello(bytes, &self.pairing) {
            Ok(n) => n,
            Err(reason) => return self.drop(reason),
        };
        // A repeated hello (its challenge was lost) gets the same challenge again.
        if let Some((m, s, _)) = self.pending
            && m == master
        {
            self.counters.hellos = self.counters.hellos.saturating_add(1);
            return Receipt {
                event: SlaveEvent::Handshake { answered: true },
                reply: Some(self.challenge(m, s)),
            };
        }
        let keys = self
            .nonces
            .draw()
            .and_then(|slave| session::derive(&self.pairing, &master, &slave).map(|k| (k, slave)));
        let Ok((keys, slave)) = keys else {
            self.counters.handshake_failures = self.counters.handshake_failures.saturating_add(1);
            return Receipt {
                event: SlaveEvent::Handshake { answered: false },
                reply: None,
            };
        };
        self.pending = Some((master, slave, keys));
        self.counters.hellos = self.counters.hellos.saturating_add(1);
        Receipt {
            event: SlaveEvent::Handshake { answered: true },
            reply: Some(self.challenge(master, slave)),
        }
    }

    /// The challenge to the hello `master`: the slave's nonce, state and hold.
    fn challenge(&self, master: Nonce, slave: Nonce) -> Datagram {
        let c = Challenge {
            master,
            slave,
            state: self.slave.ack(),
            hold: self.hold,
        };
        datagram::encode_challenge(&c, &self.pairing)
    }

    /// Opens a command with the running session's keys, else with the pending session's
    /// (which it then proves); the error prefers a reason other than a bad tag (a datagram
    /// authentic under one of the keys, but malformed).
    fn open<T>(
        &self,
        bytes: &[u8],
        decode: fn(&[u8], &LinkKey) -> Result<T, DropReason>,
    ) -> Result<(T, bool), DropReason> {
        let current = self.session.as_ref().map(|k| decode(bytes, &k.command));
        if let Some(Ok(d)) = current {
            return Ok((d, false));
        }
        let pending = self
            .pending
            .as_ref()
            .map(|(_, _, k)| decode(bytes, &k.command));
        match (current, pending) {
            (_, Some(Ok(d))) => Ok((d, true)),
            (None, None) => Err(DropReason::NoSession),
            (Some(Err(DropReason::BadTag)), Some(Err(b))) => Err(b),
            (Some(Err(e)), _) | (None, Some(Err(e))) => Err(e),
            (Some(Ok(_)), _) => Err(DropReason::BadTag),
        }
    }

    /// Takes an authentic frame `seq` (of a `new_session` or not) as fresh at `now`, or says
    /// why not (a duplicate or stale sequence number).
    fn accept(&mut self, seq: u32, new_session: bool, now: f64) -> Result<(), DropReason> {
        if new_session {
            self.session = self.pending.take().map(|(_, _, k)| k);
            self.last_seq = 0;
            self.deferred = None;
            self.deferred_joint = None;
            self.deferred_control = None;
            self.counters.sessions = self.counters.sessions.saturating_add(1);
        }
        if seq == self.last_seq {
            return Err(DropReason::Duplicate);
        }
        if seq < self.last_seq {
            return Err(DropReason::Stale);
        }
        self.last_seq = seq;
        self.last_heard = Some(now);
        self.counters.accepted = self.counters.accepted.saturating_add(1);
        Ok(())
    }

    fn command(&mut self, bytes: &[u8], now: f64) -> Receipt {
        let (d, new_session) = match self.open(bytes, datagram::decode_command) {
            Ok(x) => x,
            Err(reason) => return self.drop(reason),
        };
        if self.joint {
            return self.drop(DropReason::WrongControl);
        }
        if let Err(reason) = self.accept(d.seq, new_session, now) {
            return self.drop(reason);
        }
        let event = if self.due(now) && self.deferred.is_none() {
            self.apply(&d, now)
        } else {
            self.counters.deferred = self.counters.deferred.saturating_add(1);
            if self.deferred.replace(d).is_some() {
                self.counters.coalesced = self.counters.coalesced.saturating_add(1);
            }
            SlaveEvent::Deferred { seq: d.seq }
        };
        Receipt {
            event,
            reply: self.ack(now),
        }
    }

    /// Applies a fresh command (or holds it) at `now`.
    fn apply(&mut self, d: &CommandDatagram, now: f64) -> SlaveEvent {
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
        match self.slave.receive(d.command) {
            Ok(transition) => {
                self.counters.applied = self.counters.applied.saturating_add(1);
                SlaveEvent::Applied {
                    seq,
                    command: d.command,
                    transition,
                }
            }
            Err(rejection) => {
                self.counters.refused = self.counters.refused.saturating_add(1);
                SlaveEvent::Refused { seq, rejection }
            }
        }
    }

    /// The ack to send at time `now`: state, hold, last sequence and the slave's clock,
    /// tagged with the session's ack key. Also a heartbeat at any time; `None` before any
    /// session (there is no key to tag it with).
    pub fn ack(&self, now: f64) -> Option<Datagram> {
        let keys = self.session.as_ref()?;
        let ack = AckDatagram {
            state: self.slave.ack(),
            hold: self.hold,
            last_seq: self.last_seq,
            slave_time_us: time_us(now),
        };
        Some(datagram::encode_ack(&ack, &keys.ack))
    }
}

/// Seconds → whole microseconds, saturating (negative and NaN → 0).
pub(crate) fn time_us(t: f64) -> u64 {
    (t * 1e6).round() as u64
}

#[path = "slave_joint.rs"]
mod joint;

#[path = "slave_control.rs"]
mod control;

#[cfg(test)]
#[path = "slave_link_tests.rs"]
mod tests;
