//! The link's datagrams: layout, encoding and the decoder that rejects with a reason.
//!
//! ```text
//! header byte (every datagram)
//!  bit  7 6 5 4 | 3       | 2    | 1     | 0
//!       class   | version | flag | keyed | direction
//!  class      1010 (0xA_) task traffic: command, ack
//!             1011 (0xB_) handshake: hello, challenge
//!             1100 (0xC_) joint traffic: joint frame (master → slave only)
//!             1101 (0xD_) control traffic: control request, control ack
//!  version    1 (0, the CRC-16 layout without sessions, is rejected)
//!  flag       command, joint frame, control request: RESUME (the master saw the slave's
//!             hold and resumes it)
//!             ack, control ack: HOLD (the slave is in its fail-safe hold)
//!             hello: 0;  challenge: HOLD
//!  keyed      1: tagged with a pairing key's session keys
//!             0: `--insecure`, tagged with the public key's (corruption check only)
//!  direction  0: master → slave (command, hello)  1: slave → master (ack, challenge)
//!
//! command   (16 bytes)  hdr | seq u32 LE | task byte | dx i16 LE | tag (8)
//! ack       (22 bytes)  hdr | state byte | last seq u32 LE | slave time µs u64 LE | tag (8)
//! hello     (25 bytes)  hdr | master nonce (16) | tag (8)
//! challenge (42 bytes)  hdr | master nonce (16) | slave nonce (16) | state byte | tag (8)
//! joint     (57 bytes)  hdr | seq u32 LE | 22 glove angles i16 LE (1e-4 rad) | tag (8)
//! control   (14 bytes)  hdr | seq u32 LE | control byte | tag (8)
//! ctl ack   (22 bytes)  hdr | control byte | last seq u32 LE | slave time µs u64 LE | tag (8)
//! ```
//!
//! A control request asks the slave to switch what it executes (control byte 0: task space,
//! 1: joint space) in the command's sequence space, tagged with the command key; the slave
//! answers it with a control ack reporting the control it executes now, tagged with the ack
//! key ([`super::control_frame`]).
//!
//! A joint frame carries the calibrated glove's 22 joint angles for a slave in joint space
//! (the paper's baseline), in the command's sequence space and tagged with its key; an angle
//! is rounded to 1e-4 rad and saturated at ±3.2767 rad, and `i16::MIN` is never sent.
//!
//! The tag is HMAC-SHA256 over every byte before it, truncated to its first 8 bytes: with the
//! session's command key on commands, its ack key on acks ([`super::session`]), and the
//! pairing key on the handshake. The challenge carries the slave's state, so that a new master
//! learns what the hand holds before its first command. Anything accepted re-encodes to the
//! same bytes.

use std::fmt;
use std::ops::Deref;

use serde::{Deserialize, Serialize};

use super::key::{LinkKey, TAG_LEN};
use super::session::{NONCE_LEN, Nonce};
use crate::state::SlaveState;
use crate::wire::{self, FRAME_LEN, TaskCommand};

/// The class nibble of task traffic (commands, acks).
pub const MAGIC: u8 = 0xA;
/// The class nibble of the handshake (hello, challenge).
pub const MAGIC_HANDSHAKE: u8 = 0xB;
/// The class nibble of joint traffic (joint frames).
pub const MAGIC_JOINT: u8 = 0xC;
/// The class nibble of control traffic (control requests and their acks).
pub const MAGIC_CONTROL: u8 = 0xD;
/// The link layout version (header bit 3).
pub const LINK_VERSION: u8 = 1;

const BIT_VERSION: u8 = 0b1000;
const BIT_FLAG: u8 = 0b0100;
const BIT_KEYED: u8 = 0b0010;
const BIT_UP: u8 = 0b0001;

/// A command: header, 32-bit sequence, task frame, tag.
pub const COMMAND_LEN: usize = 1 + 4 + FRAME_LEN + TAG_LEN;
/// An ack: header, state byte, last sequence, slave time, tag.
pub const ACK_LEN: usize = 1 + 1 + 4 + 8 + TAG_LEN;
/// A hello: header, the master's nonce, tag.
pub const HELLO_LEN: usize = 1 + NONCE_LEN + TAG_LEN;
/// A challenge: header, the master's nonce, the slave's nonce, the slave's state, tag.
pub const CHALLENGE_LEN: usize = 1 + 2 * NONCE_LEN + 1 + TAG_LEN;
/// Glove angles per joint frame (the CyberGlove's 22 sensors).
pub const JOINT_ANGLES: usize = crate::adapter::GLOVE_ANGLES;
/// A joint frame's angle unit: one count is this many radians.
pub const JOINT_QUANTUM: f32 = 1e-4;
/// A joint frame: header, 32-bit sequence, 22 angles of 2 bytes, tag.
pub const JOINT_LEN: usize = 1 + 4 + 2 * JOINT_ANGLES + TAG_LEN;
/// A control request: header, 32-bit sequence, control byte, tag.
pub const CONTROL_LEN: usize = 1 + 4 + 1 + TAG_LEN;
/// A control ack: header, control byte, last sequence, slave time, tag.
pub const CONTROL_ACK_LEN: usize = 1 + 1 + 4 + 8 + TAG_LEN;
/// The longest datagram of the link; a receive buffer should be larger, so that oversize
/// datagrams are seen as such.
pub const MAX_DATAGRAM: usize = JOINT_LEN;

/// Why a datagram was dropped. Every reason is counted ([`super::DropCounts`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum DropReason {
    /// Shorter than its header says (or empty).
    Truncated,
    /// Longer than its header says.
    Oversize,
    /// The header's class nibble is neither `0xA` nor `0xB`.
    BadMagic,
    /// The header's version bit is not [`LINK_VERSION`].
    BadVersion,
    /// A datagram only the other end sends (an ack at the slave, a command at the master).
    WrongDirection,
    /// An `--insecure` datagram at an end with a pairing key.
    Insecure,
    /// A keyed datagram at an `--insecure` end.
    Keyed,
    /// The tag does not verify (corruption, a wrong key, another session or a forgery).
    BadTag,
    /// The task or state byte is not a task ([`wire::decode_byte`]).
    BadTaskByte,
    /// The displacement is `i16::MIN`, which is never sent.
    BadDisplacement,
    /// The same sequence number as the last one accepted (a duplicate).
    Duplicate,
    /// An older sequence number than the last one accepted (reordered or replayed).
    Stale,
    /// Task traffic before any handshake (this end restarted, or a recording of another
    /// session).
    NoSession,
    /// A challenge that answers no hello this master is waiting on (a replay).
    UnknownNonce,
    /// A joint frame's angle is `i16::MIN`, which is never sent.
    BadAngle,
    /// A frame of the control the slave does not execute: a joint frame at a task-space
    /// slave, or a task command at a joint-space one.
    WrongControl,
    /// A control request's or control ack's control byte names no control.
    BadControl,
}

impl DropReason {
    /// Number of reasons.
    pub const COUNT: usize = 17;
    /// All reasons, in declaration order ([`DropReason::index`]).
    pub const ALL: [DropReason; Self::COUNT] = [
        DropReason::Truncated,
        DropReason::Oversize,
        DropReason::BadMagic,
        DropReason::BadVersion,
        DropReason::WrongDirection,
        DropReason::Insecure,
        DropReason::Keyed,
        DropReason::BadTag,
        DropReason::BadTaskByte,
        DropReason::BadDisplacement,
        DropReason::Duplicate,
        DropReason::Stale,
        DropReason::NoSession,
        DropReason::UnknownNonce,
        DropReason::BadAngle,
        DropReason::WrongControl,
        DropReason::BadControl,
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
            DropReason::Insecure => "insecure_peer",
            DropReason::Keyed => "keyed_peer",
            DropReason::BadTag => "bad_tag",
            DropReason::BadTaskByte => "bad_task_byte",
            DropReason::BadDisplacement => "bad_displacement",
            DropReason::Duplicate => "duplicate",
            DropReason::Stale => "stale",
            DropReason::NoSession => "no_session",
            DropReason::UnknownNonce => "unknown_nonce",
            DropReason::BadAngle => "bad_angle",
            DropReason::WrongControl => "wrong_control",
            DropReason::BadControl => "bad_control",
        }
    }

    /// What the reason means, as a sentence fragment (for status text).
    pub const fn describe(self) -> &'static str {
        match self {
            DropReason::Truncated => "shorter than its kind",
            DropReason::Oversize => "longer than its kind",
            DropReason::BadMagic => "not a TaskMan datagram",
            DropReason::BadVersion => "another version of the link",
            DropReason::WrongDirection => "sent in the wrong direction",
            DropReason::Insecure => "from an --insecure peer, but this end has a key",
            DropReason::Keyed => "from a keyed peer, but this end runs --insecure",
            DropReason::BadTag => "failed authentication (corrupt, another key or session)",
            DropReason::BadTaskByte => "not a task byte",
            DropReason::BadDisplacement => "an invalid displacement",
            DropReason::Duplicate => "a duplicate",
            DropReason::Stale => "older than one accepted (reordered or replayed)",
            DropReason::NoSession => "task traffic before a handshake",
            DropReason::UnknownNonce => "a challenge to no hello sent (replayed)",
            DropReason::BadAngle => "an invalid joint angle",
            DropReason::WrongControl => {
                "of the other control (joint angles in task space or a task in joint space)"
            }
            DropReason::BadControl => "not a control (task or joint space)",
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
    pub(super) fn new() -> Self {
        Self {
            buf: [0; MAX_DATAGRAM],
            len: 0,
        }
    }

    pub(super) fn push(&mut self, bytes: &[u8]) {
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
    /// Sequence number within the session (from 1).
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
    /// The highest sequence number the slave accepted in this session (0 before any).
    pub last_seq: u32,
    /// The slave's clock when it sent the ack, in microseconds (RTT and clock offset).
    pub slave_time_us: u64,
}

/// A master → slave joint frame: the glove's joint angles for a slave in joint space.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointDatagram {
    /// Sequence number within the session (shared with commands).
    pub seq: u32,
    /// The RESUME flag, as on a command.
    pub resume: bool,
    /// Calibrated glove angles (rad, CyberGlove sensor order), as quantised on the wire.
    pub angles: [f32; JOINT_ANGLES],
}

/// An angle (rad) as a joint frame carries it: counts of [`JOINT_QUANTUM`], saturated so
/// that `i16::MIN` is never sent; non-finite angles are sent as 0.
pub fn quantise_angle(rad: f32) -> i16 {
    if !rad.is_finite() {
        return 0;
    }
    (rad / JOINT_QUANTUM)
        .round()
        .clamp(-f32::from(i16::MAX), f32::from(i16::MAX)) as i16
}

/// What a datagram's header says it is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// Master → slave task command.
    Command,
    /// Slave → master acknowledgement.
    Ack,
    /// Master → slave handshake opening.
    Hello,
    /// Slave → master handshake answer.
    Challenge,
    /// Master → slave joint frame.
    Joint,
    /// Master → slave control request.
    Control,
    /// Slave → master control ack.
    ControlAck,
}

impl Kind {
    const fn len(self) -> usize {
        match self {
            Kind::Command => COMMAND_LEN,
            Kind::Ack => ACK_LEN,
            Kind::Hello => HELLO_LEN,
            Kind::Challenge => CHALLENGE_LEN,
            Kind::Joint => JOINT_LEN,
            Kind::Control => CONTROL_LEN,
            Kind::ControlAck => CONTROL_ACK_LEN,
        }
    }

    /// Whether the slave sends it.
    pub const fn from_slave(self) -> bool {
        matches!(self, Kind::Ack | Kind::Challenge | Kind::ControlAck)
    }
}

pub(super) const fn header(kind: Kind, keyed: bool, flag: bool) -> u8 {
    let class = match kind {
        Kind::Command | Kind::Ack => MAGIC,
        Kind::Hello | Kind::Challenge => MAGIC_HANDSHAKE,
        Kind::Joint => MAGIC_JOINT,
        Kind::Control | Kind::ControlAck => MAGIC_CONTROL,
    };
    let mut h = (class << 4) | (LINK_VERSION << 3);
    if flag {
        h |= BIT_FLAG;
    }
    if keyed {
        h |= BIT_KEYED;
    }
    if kind.from_slave() {
        h |= BIT_UP;
    }
    h
}

/// Checks a datagram's header and length against what an end expects — datagrams `from_slave`
/// or not, keyed or `--insecure` — and returns its kind. The tag is checked by the decoder of
/// that kind, with the key it needs.
pub fn classify(bytes: &[u8], from_slave: bool, keyed: bool) -> Result<Kind, DropReason> {
    let &h = bytes.first().ok_or(DropReason::Truncated)?;
    let class = h >> 4;
    if !matches!(class, MAGIC | MAGIC_HANDSHAKE | MAGIC_JOINT | MAGIC_CONTROL) {
        return Err(DropReason::BadMagic);
    }
    if (h & BIT_VERSION) >> 3 != LINK_VERSION {
        return Err(DropReason::BadVersion);
    }
    let up = h & BIT_UP != 0;
    if up != from_slave {
        return Err(DropReason::WrongDirection);
    }
    match (h & BIT_KEYED != 0, keyed) {
        (false, true) => return Err(DropReason::Insecure),
        (true, false) => return Err(DropReason::Keyed),
        _ => {}
    }
    let kind = match (class, up) {
        (MAGIC_JOINT, false) => Kind::Joint,
        // No slave sends joint traffic.
        (MAGIC_JOINT, true) => return Err(DropReason::WrongDirection),
        (MAGIC_CONTROL, false) => Kind::Control,
        (MAGIC_CONTROL, true) => Kind::ControlAck,
        (MAGIC, false) => Kind::Command,
        (MAGIC, true) => Kind::Ack,
        (_, false) => Kind::Hello,
        (_, true) => Kind::Challenge,
    };
    if kind == Kind::Hello && h & BIT_FLAG != 0 {
        return Err(DropReason::BadMagic);
    }
    match bytes.len().cmp(&kind.len()) {
        std::cmp::Ordering::Less => Err(DropReason::Truncated),
        std::cmp::Ordering::Greater => Err(DropReason::Oversize),
        std::cmp::Ordering::Equal => Ok(kind),
    }
}

pub(super) fn seal(mut d: Datagram, key: &LinkKey) -> Datagram {
    let tag = key.tag(d.as_bytes());
    d.push(&tag);
    d
}

/// Checks header, length and tag for a datagram of `kind`; returns the body (between header
/// and tag) and the header's flag bit.
pub(super) fn open<'a>(
    bytes: &'a [u8],
    kind: Kind,
    key: &LinkKey,
) -> Result<(&'a [u8], bool), DropReason> {
    if classify(bytes, kind.from_slave(), !key.is_insecure())? != kind {
        return Err(DropReason::WrongDirection);
    }
    let (signed, tag) = bytes.split_at(kind.len() - TAG_LEN);
    if !key.verify(signed, tag) {
        return Err(DropReason::BadTag);
    }
    Ok((&signed[1..], signed[0] & BIT_FLAG != 0))
}

/// Encodes a command, tagged with the session's command key.
pub fn encode_command(cmd: &CommandDatagram, key: &LinkKey) -> Datagram {
    let mut d = Datagram::new();
    d.push(&[header(Kind::Command, !key.is_insecure(), cmd.resume)]);
    d.push(&cmd.seq.to_le_bytes());
    d.push(&cmd.command.encode());
    seal(d, key)
}

/// Encodes an ack, tagged with the session's ack key.
pub fn encode_ack(ack: &AckDatagram, key: &LinkKey) -> Datagram {
    let mut d = Datagram::new();
    d.push(&[
        header(Kind::Ack, !key.is_insecure(), ack.hold),
        wire::encode_state(ack.state),
    ]);
    d.push(&ack.last_seq.to_le_bytes());
    d.push(&ack.slave_time_us.to_le_bytes());
    seal(d, key)
}

/// Encodes a hello carrying the master's nonce, tagged with the pairing key.
pub fn encode_hello(master: &Nonce, pairing: &LinkKey) -> Datagram {
    let mut d = Datagram::new();
    d.push(&[header(Kind::Hello, !pairing.is_insecure(), false)]);
    d.push(master);
    seal(d, pairing)
}

/// The slave's answer to a hello.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Challenge {
    /// The hello's nonce, echoed.
    pub master: Nonce,
    /// The slave's fresh nonce.
    pub slave: Nonce,
    /// The slave's state (what the hand holds).
    pub state: SlaveState,
    /// Whether the slave is in its fail-safe hold.
    pub hold: bool,
}

/// Encodes a challenge (the master's nonce echoed, the slave's, its state), tagged with the
/// pairing key.
pub fn encode_challenge(c: &Challenge, pairing: &LinkKey) -> Datagram {
    let mut d = Datagram::new();
    d.push(&[header(Kind::Challenge, !pairing.is_insecure(), c.hold)]);
    d.push(&c.master);
    d.push(&c.slave);
    d.push(&[wire::encode_state(c.state)]);
    seal(d, pairing)
}

/// Decodes a command datagram with the session's command key, or says why it is dropped.
/// Freshness (duplicates, stale sequence numbers) is the receiver's to judge
/// ([`super::SlaveLink`]).
pub fn decode_command(bytes: &[u8], key: &LinkKey) -> Result<CommandDatagram, DropReason> {
    let (body, resume) = open(bytes, Kind::Command, key)?;
    let &[a, b, c, d, task, lo, hi] = body else {
        return Err(DropReason::Truncated);
    };
    if i16::from_le_bytes([lo, hi]) == i16::MIN {
        return Err(DropReason::BadDisplacement);
    }
    let command =
        TaskCommand::decode_frame(&[task, lo, hi]).map_err(|_| DropReason::BadTaskByte)?;
    Ok(CommandDatagram {
        seq: u32::from_le_bytes([a, b, c, d]),
        resume,
        command,
    })
}

/// Encodes a joint frame, tagged with the session's command key (angles quantised by
/// [`quantise_angle`]).
pub fn encode_joint(frame: &JointDatagram, key: &LinkKey) -> Datagram {
    let mut d = Datagram::new();
    d.push(&[header(Kind::Joint, !key.is_insecure(), frame.resume)]);
    d.push(&frame.seq.to_le_bytes());
    for &a in &frame.angles {
        d.push(&quantise_angle(a).to_le_bytes());
    }
    seal(d, key)
}

/// Decodes a joint frame with the session's command key, or says why it is dropped.
pub fn decode_joint(bytes: &[u8], key: &LinkKey) -> Result<JointDatagram, DropReason> {
    let (body, resume) = open(bytes, Kind::Joint, key)?;
    let (seq, rest) = body.split_at_checked(4).ok_or(DropReason::Truncated)?;
    let seq: [u8; 4] = seq.try_into().map_err(|_| DropReason::Truncated)?;
    if rest.len() != 2 * JOINT_ANGLES {
        return Err(DropReason::Truncated);
    }
    let mut angles = [0.0; JOINT_ANGLES];
    for (a, b) in angles.iter_mut().zip(rest.chunks_exact(2)) {
        let q = i16::from_le_bytes([b[0], b[1]]);
        if q == i16::MIN {
            return Err(DropReason::BadAngle);
        }
        *a = f32::from(q) * JOINT_QUANTUM;
    }
    Ok(JointDatagram {
        seq: u32::from_le_bytes(seq),
        resume,
        angles,
    })
}

/// Decodes an ack datagram with the session's ack key, or says why it is dropped.
pub fn decode_ack(bytes: &[u8], key: &LinkKey) -> Result<AckDatagram, DropReason> {
    let (body, hold) = open(bytes, Kind::Ack, key)?;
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

/// Decodes a hello with the pairing key: the master's nonce.
pub fn decode_hello(bytes: &[u8], pairing: &LinkKey) -> Result<Nonce, DropReason> {
    let (body, _) = open(bytes, Kind::Hello, pairing)?;
    body.try_into().map_err(|_| DropReason::Truncated)
}

/// Decodes a challenge with the pairing key.
pub fn decode_challenge(bytes: &[u8], pairing: &LinkKey) -> Result<Challenge, DropReason> {
    let (body, hold) = open(bytes, Kind::Challenge, pairing)?;
    let (m, rest) = body.split_at(NONCE_LEN);
    let (s, state) = rest.split_at(NONCE_LEN);
    let (Ok(master), Ok(slave), &[state]) = (m.try_into(), s.try_into(), state) else {
        return Err(DropReason::Truncated);
    };
    let state = wire::decode_byte(state).map_err(|_| DropReason::BadTaskByte)?;
    Ok(Challenge {
        master,
        slave,
        state,
        hold,
    })
}

#[cfg(test)]
#[path = "datagram_tests.rs"]
mod tests;

#[cfg(test)]
#[path = "joint_frame_tests.rs"]
mod joint_frame_tests;
