//! The link's datagrams: layout, encoding and the decoder that rejects with a reason.
//!
//! ```text
//! header byte (both directions)
//!  bit  7 6 5 4 | 3       | 2    | 1    | 0
//!       magic   | version | flag | auth | direction
//!  magic      1010 (0xA_)
//!  version    0 (1 is rejected)
//!  flag       command: RESUME (the master saw the slave's hold and resumes it)
//!             ack:     HOLD (the slave is in its fail-safe hold)
//!  auth       0: CRC-16 trailer, 16-bit sequence (commands)  1: HMAC tag, 32-bit sequence
//!  direction  0: command (master → slave)  1: ack (slave → master)
//!
//! command, no key (8 bytes)   hdr | seq u16 LE | task byte | dx i16 LE | CRC-16 LE
//! command, keyed (16 bytes)   hdr | seq u32 LE | task byte | dx i16 LE | tag (8)
//! ack, no key (16 bytes)      hdr | state byte | last seq u32 LE | slave time µs u64 LE | CRC-16 LE
//! ack, keyed (22 bytes)       hdr | state byte | last seq u32 LE | slave time µs u64 LE | tag (8)
//! ```
//!
//! The CRC is CRC-16/CCITT-FALSE (poly 0x1021, init 0xFFFF) over every byte before it; the
//! tag is HMAC-SHA256 over every byte before it, truncated to its first 8 bytes
//! ([`LinkKey`]). Anything accepted re-encodes to the same bytes.

use std::fmt;
use std::ops::Deref;

use serde::{Deserialize, Serialize};

use super::key::{LinkKey, TAG_LEN};
use crate::state::SlaveState;
use crate::wire::{self, FRAME_LEN, TaskCommand};

/// The magic value in the header's high nibble.
pub const MAGIC: u8 = 0xA;
/// The link layout version (header bit 3).
pub const LINK_VERSION: u8 = 0;

const BIT_VERSION: u8 = 0b1000;
const BIT_FLAG: u8 = 0b0100;
const BIT_AUTH: u8 = 0b0010;
const BIT_ACK: u8 = 0b0001;

/// Length of the CRC-16 trailer of unkeyed datagrams.
pub const CRC_LEN: usize = 2;
/// An unkeyed command: header, 16-bit sequence, task frame, CRC-16.
pub const COMMAND_LEN: usize = 1 + 2 + FRAME_LEN + CRC_LEN;
/// A keyed command: header, 32-bit sequence, task frame, tag.
pub const COMMAND_AUTH_LEN: usize = 1 + 4 + FRAME_LEN + TAG_LEN;
/// An unkeyed ack: header, state byte, last sequence, slave time, CRC-16.
pub const ACK_LEN: usize = 1 + 1 + 4 + 8 + CRC_LEN;
/// A keyed ack: header, state byte, last sequence, slave time, tag.
pub const ACK_AUTH_LEN: usize = 1 + 1 + 4 + 8 + TAG_LEN;
/// The longest datagram of the link; a receive buffer should be larger, so that oversize
/// datagrams are seen as such.
pub const MAX_DATAGRAM: usize = ACK_AUTH_LEN;

/// Why a datagram was dropped. Every reason is counted ([`super::DropCounts`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum DropReason {
    /// Shorter than its header says (or empty).
    Truncated,
    /// Longer than its header says.
    Oversize,
    /// The header's magic nibble is not `0xA`.
    BadMagic,
    /// The header's version bit is not [`LINK_VERSION`].
    BadVersion,
    /// An ack where a command was expected, or the other way round.
    WrongDirection,
    /// No tag, but a key is configured.
    MissingTag,
    /// A tag, but no key is configured.
    UnexpectedTag,
    /// The CRC-16 of an unkeyed datagram does not match (corruption).
    BadCrc,
    /// The HMAC tag does not verify (corruption, a wrong key or a forgery).
    BadTag,
    /// The task or state byte is not a task ([`wire::decode_byte`]).
    BadTaskByte,
    /// The displacement is `i16::MIN`, which is never sent.
    BadDisplacement,
    /// The same sequence number as the last one accepted (a duplicate).
    Duplicate,
    /// An older sequence number than the last one accepted (reordered or replayed).
    Stale,
}

impl DropReason {
    /// Number of reasons.
    pub const COUNT: usize = 13;
    /// All reasons, in declaration order ([`DropReason::index`]).
    pub const ALL: [DropReason; Self::COUNT] = [
        DropReason::Truncated,
        DropReason::Oversize,
        DropReason::BadMagic,
        DropReason::BadVersion,
        DropReason::WrongDirection,
        DropReason::MissingTag,
        DropReason::UnexpectedTag,
        DropReason::BadCrc,
        DropReason::BadTag,
        DropReason::BadTaskByte,
        DropReason::BadDisplacement,
        DropReason::Duplicate,
        DropReason::Stale,
    ];

    /// Position in [`DropReason::ALL`].
    pub const fn index(self) -> usize {
        self as usize
    }

    /// A short snake_case name (for status lines and JSON).
    pub const fn name(self) -> &'static str {
        match self {
            DropReason::Truncated => "truncated",
            DropReason::Oversize => "oversize",
            DropReason::BadMagic => "bad_magic",
            DropReason::BadVersion => "bad_version",
            DropReason::WrongDirection => "wrong_direction",
            DropReason::MissingTag => "missing_tag",
            DropReason::UnexpectedTag => "unexpected_tag",
            DropReason::BadCrc => "bad_crc",
            DropReason::BadTag => "bad_tag",
            DropReason::BadTaskByte => "bad_task_byte",
            DropReason::BadDisplacement => "bad_displacement",
            DropReason::Duplicate => "duplicate",
            DropReason::Stale => "stale",
        }
    }
}

impl fmt::Display for DropReason {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl std::error::Error for DropReason {}

/// Encoded datagram bytes (at most [`MAX_DATAGRAM`]), without allocation.
#[derive(Clone, Copy, PartialEq, Eq)]
pub struct Datagram {
    buf: [u8; MAX_DATAGRAM],
    len: usize,
}

impl Datagram {
    fn new() -> Self {
        Self {
            buf: [0; MAX_DATAGRAM],
            len: 0,
        }
    }

    fn push(&mut self, bytes: &[u8]) {
        let end = (self.len + bytes.len()).min(MAX_DATAGRAM);
        let n = end - self.len;
        self.buf[self.len..end].copy_from_slice(&bytes[..n]);
        self.len = end;
    }

    /// The bytes to send.
    pub fn as_bytes(&self) -> &[u8] {
        &self.buf[..self.len]
    }
}

impl Deref for Datagram {
    type Target = [u8];
    fn deref(&self) -> &[u8] {
        self.as_bytes()
    }
}

impl AsRef<[u8]> for Datagram {
    fn as_ref(&self) -> &[u8] {
        self.as_bytes()
    }
}

impl fmt::Debug for Datagram {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "Datagram[")?;
        for (i, b) in self.as_bytes().iter().enumerate() {
            let sep = if i == 0 { "" } else { " " };
            write!(f, "{sep}{b:02X}")?;
        }
        write!(f, "]")
    }
}

/// A master → slave command as carried by one datagram.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CommandDatagram {
    /// Sequence number. Unkeyed datagrams carry only its low 16 bits (and decode to them);
    /// the slave extends them to the full number ([`super::SlaveLink`]).
    pub seq: u32,
    /// The RESUME flag: the master saw the slave's hold and resumes it.
    pub resume: bool,
    /// The task frame: task byte and displacement.
    pub command: TaskCommand,
}

/// A slave → master acknowledgement and heartbeat.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct AckDatagram {
    /// The slave's state (the sync acknowledgement).
    pub state: SlaveState,
    /// Whether the slave is in its fail-safe hold.
    pub hold: bool,
    /// The highest sequence number the slave accepted (0 before any).
    pub last_seq: u32,
    /// The slave's clock when it sent the ack, in microseconds (RTT and clock offset).
    pub slave_time_us: u64,
}

/// CRC-16/CCITT-FALSE (poly 0x1021, init 0xFFFF, no reflection, no final xor).
pub fn crc16(data: &[u8]) -> u16 {
    let mut crc: u16 = 0xFFFF;
    for &b in data {
        crc ^= u16::from(b) << 8;
        for _ in 0..8 {
            crc = if crc & 0x8000 != 0 {
                (crc << 1) ^ 0x1021
            } else {
                crc << 1
            };
        }
    }
    crc
}

const fn header(ack: bool, auth: bool, flag: bool) -> u8 {
    let mut h = (MAGIC << 4) | (LINK_VERSION << 3);
    if flag {
        h |= BIT_FLAG;
    }
    if auth {
        h |= BIT_AUTH;
    }
    if ack {
        h |= BIT_ACK;
    }
    h
}

fn seal(mut d: Datagram, key: Option<&LinkKey>) -> Datagram {
    match key {
        Some(k) => {
            let tag = k.tag(d.as_bytes());
            d.push(&tag);
        }
        None => {
            let crc = crc16(d.as_bytes());
            d.push(&crc.to_le_bytes());
        }
    }
    d
}

/// Encodes a command; with a key it is tagged and carries the full 32-bit sequence,
/// without one it carries the sequence's low 16 bits and a CRC-16.
pub fn encode_command(cmd: &CommandDatagram, key: Option<&LinkKey>) -> Datagram {
    let mut d = Datagram::new();
    d.push(&[header(false, key.is_some(), cmd.resume)]);
    match key {
        Some(_) => d.push(&cmd.seq.to_le_bytes()),
        None => d.push(&(cmd.seq as u16).to_le_bytes()),
    }
    d.push(&cmd.command.encode());
    seal(d, key)
}

/// Encodes an ack (tagged with a key, CRC-16 without).
pub fn encode_ack(ack: &AckDatagram, key: Option<&LinkKey>) -> Datagram {
    let mut d = Datagram::new();
    d.push(&[
        header(true, key.is_some(), ack.hold),
        wire::encode_state(ack.state),
    ]);
    d.push(&ack.last_seq.to_le_bytes());
    d.push(&ack.slave_time_us.to_le_bytes());
    seal(d, key)
}

/// Checks header, length and integrity; returns the body (between header and trailer) and
/// the header's flag bit.
fn open<'a>(
    bytes: &'a [u8],
    key: Option<&LinkKey>,
    ack: bool,
    lens: (usize, usize),
) -> Result<(&'a [u8], bool), DropReason> {
    let &h = bytes.first().ok_or(DropReason::Truncated)?;
    if h >> 4 != MAGIC {
        return Err(DropReason::BadMagic);
    }
    if (h & BIT_VERSION) >> 3 != LINK_VERSION {
        return Err(DropReason::BadVersion);
    }
    if (h & BIT_ACK != 0) != ack {
        return Err(DropReason::WrongDirection);
    }
    let auth = h & BIT_AUTH != 0;
    match (auth, key.is_some()) {
        (false, true) => return Err(DropReason::MissingTag),
        (true, false) => return Err(DropReason::UnexpectedTag),
        _ => {}
    }
    let want = if auth { lens.1 } else { lens.0 };
    if bytes.len() < want {
        return Err(DropReason::Truncated);
    }
    if bytes.len() > want {
        return Err(DropReason::Oversize);
    }
    let trailer = if auth { TAG_LEN } else { CRC_LEN };
    let (signed, tail) = bytes.split_at(want - trailer);
    match key {
        Some(k) => {
            if !k.verify(signed, tail) {
                return Err(DropReason::BadTag);
            }
        }
        None => {
            let crc = u16::from_le_bytes([tail[0], tail[1]]);
            if crc16(signed) != crc {
                return Err(DropReason::BadCrc);
            }
        }
    }
    Ok((&signed[1..], h & BIT_FLAG != 0))
}

/// Decodes a command datagram, or says why it is dropped. Freshness (duplicates, stale
/// sequence numbers) is the receiver's to judge ([`super::SlaveLink`]).
pub fn decode_command(bytes: &[u8], key: Option<&LinkKey>) -> Result<CommandDatagram, DropReason> {
    let (body, resume) = open(bytes, key, false, (COMMAND_LEN, COMMAND_AUTH_LEN))?;
    let (seq, frame) = match *body {
        [a, b, ref frame @ ..] if key.is_none() => (u32::from(u16::from_le_bytes([a, b])), frame),
        [a, b, c, d, ref frame @ ..] => (u32::from_le_bytes([a, b, c, d]), frame),
        _ => return Err(DropReason::Truncated),
    };
    let &[task, lo, hi] = frame else {
        return Err(DropReason::Truncated);
    };
    if i16::from_le_bytes([lo, hi]) == i16::MIN {
        return Err(DropReason::BadDisplacement);
    }
    let command =
        TaskCommand::decode_frame(&[task, lo, hi]).map_err(|_| DropReason::BadTaskByte)?;
    Ok(CommandDatagram {
        seq,
        resume,
        command,
    })
}

/// Decodes an ack datagram, or says why it is dropped.
pub fn decode_ack(bytes: &[u8], key: Option<&LinkKey>) -> Result<AckDatagram, DropReason> {
    let (body, hold) = open(bytes, key, true, (ACK_LEN, ACK_AUTH_LEN))?;
    let &[state, s0, s1, s2, s3, t0, t1, t2, t3, t4, t5, t6, t7] = body else {
        return Err(DropReason::Truncated);
    };
    let state = wire::decode_byte(state).map_err(|_| DropReason::BadTaskByte)?;
    Ok(AckDatagram {
        state,
        hold,
        last_seq: u32::from_le_bytes([s0, s1, s2, s3]),
        slave_time_us: u64::from_le_bytes([t0, t1, t2, t3, t4, t5, t6, t7]),
    })
}

#[cfg(test)]
#[path = "datagram_tests.rs"]
mod tests;
