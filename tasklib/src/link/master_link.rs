//! The master's end of the link: one command datagram per cycle, acks in, link health.

use std::cmp::Ordering;
use std::collections::VecDeque;

use serde::{Deserialize, Serialize};

use super::datagram::{self, AckDatagram, CommandDatagram, Datagram, DropReason};
use super::key::LinkKey;
use super::stats::{DropCounts, RttStats};
use crate::master::{Master, SyncStatus};
use crate::wire::TaskCommand;

/// Send times remembered for RTT matching (a power of two dividing 2¹⁶).
const RING: usize = 256;
/// Recent (RTT, offset) samples the clock-offset estimate picks its minimum-RTT one from.
const OFFSET_WINDOW: usize = 64;

/// What a [`MasterLink`] needs to know.
#[derive(Debug, Clone)]
pub struct MasterLinkConfig {
    /// The pairing key; `None` for an unkeyed (CRC-only) link.
    pub key: Option<LinkKey>,
    /// The first sequence number sent (≥ 1). A restarted master catches up by itself from
    /// the slave's acks, so 1 is fine.
    pub first_seq: u32,
}

impl Default for MasterLinkConfig {
    fn default() -> Self {
        Self {
            key: None,
            first_seq: 1,
        }
    }
}

impl MasterLinkConfig {
    /// A keyed configuration starting at sequence 1.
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
    /// Times the sequence jumped forward to the slave's (restarted master, long outage).
    pub resyncs: u64,
    /// Ack datagrams dropped, by reason.
    pub dropped: DropCounts,
}

/// The master's sans-IO link endpoint: the datagram layer under a [`Master`] the caller
/// owns.
///
/// Per cycle: the caller's master builds the command ([`Master::command`]) and
/// [`MasterLink::command`] wraps it in the datagram to send; every received datagram goes to
/// [`MasterLink::receive_ack`], whose fresh acks the caller hands to its master
/// ([`Master::on_ack`]). Times are the master's clock in seconds, supplied by the caller.
///
/// Acks are taken in order (the slave's clock or their last sequence must advance); an
/// older one is dropped as stale. After a fresh ack with HOLD, commands carry RESUME until
/// an ack without HOLD arrives. If an ack shows the slave ahead of the master's sequence (a
/// restarted master, or an unkeyed link after an outage longer than half the 16-bit space),
/// the sequence jumps to just after the slave's, never back.
#[derive(Debug, Clone)]
pub struct MasterLink {
    key: Option<LinkKey>,
    next_seq: u32,
    exhausted: bool,
    ring: Vec<Option<(u32, f64)>>,
    best: Option<(u32, u64)>,
    resume: bool,
    slave_hold: bool,
    sent: u64,
    acks: u64,
    confirmed: u64,
    resyncs: u64,
    rtt: RttStats,
    offsets: VecDeque<(f64, f64)>,
    dropped: DropCounts,
    last_command: Option<(u32, TaskCommand)>,
}

impl MasterLink {
    /// A link endpoint.
    pub fn new(config: MasterLinkConfig) -> Self {
        Self {
            key: config.key,
            next_seq: config.first_seq.max(1),
            exhausted: false,
            ring: vec![None; RING],
            best: None,
            resume: false,
            slave_hold: false,
            sent: 0,
            acks: 0,
            confirmed: 0,
            resyncs: 0,
            rtt: RttStats::default(),
            offsets: VecDeque::with_capacity(OFFSET_WINDOW),
            dropped: DropCounts::new(),
            last_command: None,
        }
    }

    /// The sequence number the next command gets.
    pub const fn next_seq(&self) -> u32 {
        self.next_seq
    }

    /// Whether a keyed link used up its 32-bit sequence space: it then repeats the last
    /// number, which the slave drops, so the slave holds. Pair again (new key) to go on.
    pub const fn exhausted(&self) -> bool {
        self.exhausted
    }

    /// The last command sent and its sequence number.
    pub const fn last_command(&self) -> Option<(u32, TaskCommand)> {
        self.last_command
    }

    /// Whether commands currently carry RESUME.
    pub const fn resuming(&self) -> bool {
        self.resume
    }

    /// The datagram carrying this cycle's `command` (from [`Master::command`]), sent at `now`.
    pub fn command(&mut self, command: TaskCommand, now: f64) -> Datagram {
        let seq = self.next_seq;
        let d = CommandDatagram {
            seq,
            resume: self.resume,
            command,
        };
        self.ring[seq as usize % RING] = Some((seq, now));
        self.sent = self.sent.saturating_add(1);
        self.last_command = Some((seq, command));
        if self.key.is_some() {
            match seq.checked_add(1) {
                Some(n) => self.next_seq = n,
                None => self.exhausted = true,
            }
        } else {
            self.next_seq = seq.wrapping_add(1);
        }
        datagram::encode_command(&d, self.key.as_ref())
    }

    /// Whether `ack` is newer than the last fresh ack (its last sequence or the slave's
    /// clock advanced); `Err` names why not.
    fn freshness(&self, ack: &AckDatagram) -> Result<(), DropReason> {
        let Some((seq, time)) = self.best else {
            return Ok(());
        };
        let order = if self.key.is_some() {
            ack.last_seq.cmp(&seq)
        } else {
            let d = (ack.last_seq as u16).wrapping_sub(seq as u16);
            if d == 0 {
                Ordering::Equal
            } else if d < 0x8000 {
                Ordering::Greater
            } else {
                Ordering::Less
            }
        };
        // Fresh when either advanced: the slave's clock within a session, the sequence
        // across a slave restart (whose clock may start again).
        let clock = ack.slave_time_us.cmp(&time);
        match (order, clock) {
            (Ordering::Greater, _) | (_, Ordering::Greater) => Ok(()),
            (Ordering::Equal, Ordering::Equal) => Err(DropReason::Duplicate),
            _ => Err(DropReason::Stale),
        }
    }

    /// Jumps the sequence past the slave's when the ack shows the slave ahead.
    fn catch_up(&mut self, last_seq: u32) {
        if self.key.is_some() {
            if last_seq >= self.next_seq {
                match last_seq.checked_add(1) {
                    Some(n) => self.next_seq = n,
                    None => self.exhausted = true,
                }
                self.resyncs = self.resyncs.saturating_add(1);
            }
        } else {
            let last_sent = self.next_seq.wrapping_sub(1) as u16;
            let d = (last_seq as u16).wrapping_sub(last_sent);
            if d != 0 && d < 0x8000 {
                self.next_seq = self.next_seq.wrapping_add(u32::from(d));
                self.resyncs = self.resyncs.saturating_add(1);
            }
        }
    }

    /// Handles one received datagram at `now`: a fresh ack updates hold, RTT and the clock
    /// offset and is returned (its state goes to the caller's [`Master::on_ack`]); anything
    /// else is dropped and counted.
    pub fn receive_ack(&mut self, bytes: &[u8], now: f64) -> Result<AckDatagram, DropReason> {
        let res = datagram::decode_ack(bytes, self.key.as_ref())
            .and_then(|ack| self.freshness(&ack).map(|()| ack));
        let ack = match res {
            Ok(a) => a,
            Err(reason) => {
                self.dropped.record(reason);
                return Err(reason);
            }
        };
        self.best = Some((ack.last_seq, ack.slave_time_us));
        self.acks = self.acks.saturating_add(1);
        self.slave_hold = ack.hold;
        self.resume = ack.hold;
        self.catch_up(ack.last_seq);
        let keyed = self.key.is_some();
        let slot = &mut self.ring[ack.last_seq as usize % RING];
        let matches = |s: u32| {
            if keyed {
                s == ack.last_seq
            } else {
                s as u16 == ack.last_seq as u16
            }
        };
        if let Some((s, sent_at)) = *slot
            && matches(s)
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
        Ok(ack)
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
            resyncs: self.resyncs,
            dropped: self.dropped.clone(),
        }
    }
}

#[cfg(test)]
#[path = "master_link_tests.rs"]
mod tests;
