//! The slave's end of the link: datagrams in, freshness, fail-safe hold, acks out.

use serde::{Deserialize, Serialize};

use super::datagram::{self, AckDatagram, CommandDatagram, Datagram, DropReason};
use super::key::LinkKey;
use super::stats::DropCounts;
use crate::slave::{Slave, SlaveRejection, SlaveTransition};
use crate::state::SlaveState;

/// Default time without a fresh datagram after which the slave holds (100 ms).
pub const HOLD_AFTER: f64 = 0.100;

/// What a [`SlaveLink`] needs to know.
#[derive(Debug, Clone)]
pub struct SlaveLinkConfig {
    /// The pairing key; `None` for an unkeyed (CRC-only) link.
    pub key: Option<LinkKey>,
    /// Seconds without a fresh datagram before the fail-safe hold ([`HOLD_AFTER`]).
    pub hold_after: f64,
}

impl Default for SlaveLinkConfig {
    fn default() -> Self {
        Self {
            key: None,
            hold_after: HOLD_AFTER,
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
}

/// What happened to one received datagram.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SlaveEvent {
    /// Fresh and applied by the state machine.
    Applied {
        /// The (extended) sequence number.
        seq: u64,
        /// The command applied.
        command: crate::wire::TaskCommand,
        /// The state change.
        transition: SlaveTransition,
    },
    /// Fresh, but the state machine refused the transition (counted there).
    Refused {
        /// The (extended) sequence number.
        seq: u64,
        /// Why.
        rejection: SlaveRejection,
    },
    /// Fresh, but the slave is in hold and the datagram does not carry RESUME: not applied.
    Held {
        /// The (extended) sequence number.
        seq: u64,
    },
    /// Dropped (counted): malformed, unauthenticated, duplicate or stale.
    Dropped(DropReason),
}

/// The outcome of [`SlaveLink::receive`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Receipt {
    /// What happened.
    pub event: SlaveEvent,
    /// Whether to answer with an ack ([`SlaveLink::ack`]): for every intact, authentic
    /// datagram, fresh or not (a stale one's ack lets a restarted master resynchronize).
    pub reply: bool,
}

/// The slave link's counters.
#[derive(Debug, Clone, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct SlaveCounters {
    /// Datagrams received.
    pub received: u64,
    /// Fresh datagrams (intact, authentic, newer than any before).
    pub accepted: u64,
    /// Commands the state machine applied.
    pub applied: u64,
    /// Commands the state machine refused.
    pub refused: u64,
    /// Fresh commands not applied because of the hold.
    pub held: u64,
    /// Times the hold engaged.
    pub holds: u64,
    /// Times a RESUME command released the hold.
    pub resumes: u64,
    /// Dropped datagrams by reason.
    pub dropped: DropCounts,
}

/// The slave's sans-IO link endpoint, wrapping a [`Slave`].
///
/// Call [`SlaveLink::receive`] with every datagram and the slave's clock `now` (seconds,
/// finite and non-decreasing; the caller's clock — there is none inside), send
/// [`SlaveLink::ack`] when the receipt says so, and call [`SlaveLink::poll`] at least every
/// few milliseconds so that the hold engages on time when nothing arrives.
///
/// Freshness: a datagram is applied only if its sequence number is greater than every one
/// accepted before, so nothing is ever applied out of order. Unkeyed datagrams carry 16 bits
/// of it; they are extended to the value nearest the last accepted one.
///
/// Fail-safe hold: after [`SlaveLinkConfig::hold_after`] without a fresh datagram (once a
/// first one arrived), the slave keeps its state and targets and applies nothing until a
/// fresh command carrying RESUME arrives — the master sets it only after it has seen an ack
/// with HOLD, so the command was built from the held state. Nothing releases by itself: a
/// release is the master's explicit standby command.
#[derive(Debug, Clone)]
pub struct SlaveLink {
    slave: Slave,
    key: Option<LinkKey>,
    hold_after: f64,
    last_seq: u64,
    last_heard: Option<f64>,
    hold: bool,
    counters: SlaveCounters,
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
            key: config.key,
            hold_after: config.hold_after,
            last_seq: 0,
            last_heard: None,
            hold: false,
            counters: SlaveCounters::default(),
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

    /// The highest (extended) sequence number accepted; 0 before any.
    pub const fn last_seq(&self) -> u64 {
        self.last_seq
    }

    /// When the last fresh datagram arrived (the caller's clock), if any did.
    pub const fn last_heard(&self) -> Option<f64> {
        self.last_heard
    }

    /// The counters.
    pub const fn counters(&self) -> &SlaveCounters {
        &self.counters
    }

    /// Engages the hold when nothing fresh arrived for the hold time; returns [`Self::hold`].
    /// A non-finite `now` engages it too (fail-safe).
    pub fn poll(&mut self, now: f64) -> bool {
        // Compared in whole microseconds, so that 100 ms of simulated 10 ms steps is 100 ms.
        if let Some(t) = self.last_heard
            && !self.hold
            && (!now.is_finite()
                || time_us(now).saturating_sub(time_us(t)) >= time_us(self.hold_after))
        {
            self.hold = true;
            self.counters.holds = self.counters.holds.saturating_add(1);
        }
        self.hold
    }

    fn extend(&self, d: &CommandDatagram) -> u64 {
        if self.key.is_some() {
            return u64::from(d.seq);
        }
        let low = u64::from(d.seq & 0xFFFF);
        let base = (self.last_seq & !0xFFFF) | low;
        let dist = |c: u64| c.abs_diff(self.last_seq);
        let mut best = base;
        for c in [base.checked_sub(0x1_0000), Some(base + 0x1_0000)]
            .into_iter()
            .flatten()
        {
            // On a tie (exactly half the space away) the lower, i.e. stale, reading wins.
            if dist(c) < dist(best) || (dist(c) == dist(best) && c < best) {
                best = c;
            }
        }
        best
    }

    /// Handles one received datagram at time `now` (see the type's doc).
    pub fn receive(&mut self, bytes: &[u8], now: f64) -> Receipt {
        self.counters.received = self.counters.received.saturating_add(1);
        self.poll(now);
        let drop = |this: &mut Self, reason: DropReason, reply: bool| {
            this.counters.dropped.record(reason);
            Receipt {
                event: SlaveEvent::Dropped(reason),
                reply,
            }
        };
        let d = match datagram::decode_command(bytes, self.key.as_ref()) {
            Ok(d) => d,
            Err(reason) => return drop(self, reason, false),
        };
        let seq = self.extend(&d);
        if seq == self.last_seq {
            return drop(self, DropReason::Duplicate, true);
        }
        if seq < self.last_seq {
            return drop(self, DropReason::Stale, true);
        }
        self.last_seq = seq;
        self.last_heard = Some(now);
        self.counters.accepted = self.counters.accepted.saturating_add(1);
        if self.hold {
            if !d.resume {
                self.counters.held = self.counters.held.saturating_add(1);
                return Receipt {
                    event: SlaveEvent::Held { seq },
                    reply: true,
                };
            }
            self.hold = false;
            self.counters.resumes = self.counters.resumes.saturating_add(1);
        }
        let event = match self.slave.receive(d.command) {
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
        };
        Receipt { event, reply: true }
    }

    /// The ack to send at time `now`: state, hold, last sequence and the slave's clock.
    /// Also usable as a heartbeat at any time.
    pub fn ack(&self, now: f64) -> Datagram {
        let ack = AckDatagram {
            state: self.slave.ack(),
            hold: self.hold,
            last_seq: self.last_seq as u32,
            slave_time_us: time_us(now),
        };
        datagram::encode_ack(&ack, self.key.as_ref())
    }
}

/// Seconds → whole microseconds, saturating (negative and NaN → 0).
pub(crate) fn time_us(t: f64) -> u64 {
    (t * 1e6).round() as u64
}

#[cfg(test)]
#[path = "slave_link_tests.rs"]
mod tests;
