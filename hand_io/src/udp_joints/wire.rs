//! The `udp-joints` datagram layout: encoder and a decoder that rejects with a reason.
//!
//! ```text
//! offset size  field (little-endian)
//!  0     2     magic "TJ" (0x54 0x4A)
//!  2     1     version (1)
//!  3     1     kind: 1 command (slave → hand), 2 state (hand → slave)
//!  4     4     seq u32: the sender's counter, +1 per datagram
//!  8     4     ack u32: command 0; state: the last command seq the hand applied
//! 12     1     n: joint count (1..=64)
//! 13     1     flags: command bit 0 HOLD (keep the last targets), bit 1 RELAX (zero
//!              stiffness: torque off); state bit 0 FAULT (the hand refuses commands)
//! 14     1     c: contact-sensing link count (0..=64; 0 in commands)
//! 15     1     reserved (0)
//! 16     12·n  per joint, three f32: command: position target, stiffness, damping;
//!              state: position, velocity, effort
//! …      4·c   per contact-sensing link (an order both sides know from the hand model), f32:
//!              the normal force (N, ≥ 0) when in contact, −1 when not
//! …      4     CRC-32 (IEEE 802.3, as zlib) of every byte before it
//! ```
//!
//! A datagram is 20 + 12·n + 4·c bytes (a 15-joint command: 200; its state with 20 sensing
//! links: 280). Anything accepted re-encodes to the same bytes.

use crate::error::{Error, Result};

/// The magic bytes.
pub const MAGIC: [u8; 2] = *b"TJ";
/// The layout version.
pub const VERSION: u8 = 1;
/// Header length.
pub const HEADER_LEN: usize = 16;
/// Bytes per joint.
pub const JOINT_LEN: usize = 12;
/// CRC trailer length.
pub const CRC_LEN: usize = 4;
/// Most joints in one datagram.
pub const MAX_JOINTS: usize = 64;
/// Most contact-sensing links in one datagram.
pub const MAX_CONTACTS: usize = 64;
/// The longest datagram; a receive buffer should be larger so oversize ones show as such.
pub const MAX_DATAGRAM: usize = datagram_len(MAX_JOINTS, MAX_CONTACTS);
/// The contact value of a link not in contact.
pub const NO_CONTACT: f32 = -1.0;

/// Command flag: the slave lost its own input; keep the last targets.
pub const FLAG_HOLD: u8 = 0b01;
/// Command flag: relax (zero stiffness, torque off).
pub const FLAG_RELAX: u8 = 0b10;
/// State flag: the hand is in a fault and refuses commands.
pub const FLAG_FAULT: u8 = 0b01;

/// Which direction a datagram goes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// Slave → hand: targets.
    Command = 1,
    /// Hand → slave: measured state.
    State = 2,
}

impl std::fmt::Display for Kind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Self::Command => "a command",
            Self::State => "a state report",
        })
    }
}

/// One decoded datagram: header fields and one triple per joint.
#[derive(Debug, Clone, PartialEq)]
pub struct Frame {
    /// Direction.
    pub kind: Kind,
    /// Sender's sequence number.
    pub seq: u32,
    /// State: the last command seq applied; command: 0.
    pub ack: u32,
    /// Flags (see the `FLAG_*` constants).
    pub flags: u8,
    /// Command: (position, stiffness, damping); state: (position, velocity, effort).
    pub joints: Vec<[f32; 3]>,
    /// State: per contact-sensing link, the normal force in contact or [`NO_CONTACT`].
    pub contacts: Vec<f32>,
}

/// Length of a datagram with `n` joints and `c` contact links.
pub const fn datagram_len(n: usize, c: usize) -> usize {
    HEADER_LEN + JOINT_LEN * n + 4 * c + CRC_LEN
}

/// CRC-32/ISO-HDLC (reflected poly 0xEDB88320, init and final xor 0xFFFFFFFF).
pub fn crc32(data: &[u8]) -> u32 {
    let mut crc = 0xFFFF_FFFFu32;
    for &b in data {
        crc ^= u32::from(b);
        for _ in 0..8 {
            crc = if crc & 1 != 0 {
                (crc >> 1) ^ 0xEDB8_8320
            } else {
                crc >> 1
            };
        }
    }
    !crc
}

/// Encodes `frame` into `out` (cleared first). Errors on 0 or more than [`MAX_JOINTS`]
/// joints.
pub fn encode(frame: &Frame, out: &mut Vec<u8>) -> Result<()> {
    let n = frame.joints.len();
    if n == 0 || n > MAX_JOINTS {
        return Err(Error::TooMany {
            driver: "udp-joints",
            what: "joints",
            got: n,
            min: 1,
            max: MAX_JOINTS,
        });
    }
    let c = frame.contacts.len();
    if c > MAX_CONTACTS {
        return Err(Error::TooMany {
            driver: "udp-joints",
            what: "contact links",
            got: c,
            min: 0,
            max: MAX_CONTACTS,
        });
    }
    out.clear();
    out.extend_from_slice(&MAGIC);
    out.push(VERSION);
    out.push(frame.kind as u8);
    out.extend_from_slice(&frame.seq.to_le_bytes());
    out.extend_from_slice(&frame.ack.to_le_bytes());
    out.push(n as u8);
    out.push(frame.flags);
    out.extend_from_slice(&[c as u8, 0]);
    for j in &frame.joints {
        for v in j {
            out.extend_from_slice(&v.to_le_bytes());
        }
    }
    for v in &frame.contacts {
        out.extend_from_slice(&v.to_le_bytes());
    }
    let crc = crc32(out);
    out.extend_from_slice(&crc.to_le_bytes());
    Ok(())
}

fn malformed(reason: impl Into<String>) -> Error {
    Error::Malformed {
        what: "udp-joints datagram",
        reason: reason.into(),
    }
}

fn u32_at(b: &[u8], at: usize) -> u32 {
    let mut a = [0; 4];
    a.copy_from_slice(&b[at..at + 4]);
    u32::from_le_bytes(a)
}

/// Decodes one datagram; the error names the field at fault. Values must be finite, and a
/// command's stiffness and damping non-negative.
pub fn decode(bytes: &[u8]) -> Result<Frame> {
    if bytes.len() < datagram_len(1, 0) {
        return Err(malformed(format!(
            "length {} < {}",
            bytes.len(),
            datagram_len(1, 0)
        )));
    }
    if bytes[..2] != MAGIC {
        return Err(malformed("magic is not \"TJ\""));
    }
    if bytes[2] != VERSION {
        return Err(malformed(format!(
            "version {} (expected {VERSION})",
            bytes[2]
        )));
    }
    let kind = match bytes[3] {
        1 => Kind::Command,
        2 => Kind::State,
        k => return Err(malformed(format!("kind {k} (expected 1 or 2)"))),
    };
    let n = usize::from(bytes[12]);
    if n == 0 || n > MAX_JOINTS {
        return Err(malformed(format!("joint count {n} (1..={MAX_JOINTS})")));
    }
    let c = usize::from(bytes[14]);
    if c > MAX_CONTACTS {
        return Err(malformed(format!("contact count {c} (0..={MAX_CONTACTS})")));
    }
    if bytes.len() != datagram_len(n, c) {
        return Err(malformed(format!(
            "length {} for {n} joints and {c} contact links (expected {})",
            bytes.len(),
            datagram_len(n, c)
        )));
    }
    let body = bytes.len() - CRC_LEN;
    if crc32(&bytes[..body]) != u32_at(bytes, body) {
        return Err(malformed("CRC-32 mismatch"));
    }
    if bytes[15] != 0 {
        return Err(malformed("reserved byte 15 not 0"));
    }
    let mut joints = Vec::with_capacity(n);
    for i in 0..n {
        let at = HEADER_LEN + i * JOINT_LEN;
        let v: [f32; 3] = std::array::from_fn(|k| f32::from_bits(u32_at(bytes, at + 4 * k)));
        if let Some(k) = v.iter().position(|x| !x.is_finite()) {
            return Err(malformed(format!("joint {i} value {k} is not finite")));
        }
        if kind == Kind::Command && (v[1] < 0.0 || v[2] < 0.0) {
            return Err(malformed(format!(
                "joint {i}: negative stiffness or damping"
            )));
        }
        joints.push(v);
    }
    let mut contacts = Vec::with_capacity(c);
    for i in 0..c {
        let v = f32::from_bits(u32_at(bytes, HEADER_LEN + n * JOINT_LEN + 4 * i));
        if !(v.is_finite() && (v >= 0.0 || v == NO_CONTACT)) {
            return Err(malformed(format!(
                "contact {i}: {v} is neither a force >= 0 nor -1"
            )));
        }
        contacts.push(v);
    }
    Ok(Frame {
        kind,
        seq: u32_at(bytes, 4),
        ack: u32_at(bytes, 8),
        flags: bytes[13],
        joints,
        contacts,
    })
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn frame(n: usize) -> Frame {
        Frame {
            kind: Kind::Command,
            seq: 7,
            ack: 0,
            flags: FLAG_HOLD,
            joints: (0..n).map(|i| [i as f32 * 0.1, 5.0, 0.1]).collect(),
            contacts: Vec::new(),
        }
    }

    #[test]
    fn round_trip_and_size() {
        assert_eq!(crc32(b"123456789"), 0xCBF4_3926);
        let mut out = Vec::new();
        encode(&frame(15), &mut out).unwrap();
        assert_eq!(out.len(), 200);
        assert_eq!(decode(&out).unwrap(), frame(15));
        let mut bad = out.clone();
        bad[20] ^= 0x40;
        assert!(decode(&bad).unwrap_err().to_string().contains("CRC"));
        assert!(decode(&out[..out.len() - 1]).is_err());
        assert!(encode(&frame(0), &mut out).is_err());
        let mut st = frame(15);
        st.kind = Kind::State;
        st.contacts = vec![NO_CONTACT, 0.0, 2.5];
        encode(&st, &mut out).unwrap();
        assert_eq!(out.len(), 212);
        assert_eq!(decode(&out).unwrap(), st);
        st.contacts[0] = -0.5;
        encode(&st, &mut out).unwrap();
        assert!(decode(&out).unwrap_err().to_string().contains("contact 0"));
        assert!(encode(&frame(65), &mut out).is_err());
    }

    #[test]
    fn non_finite_and_negative_gains_are_named() {
        let mut out = Vec::new();
        let mut f = frame(2);
        f.joints[1][1] = -1.0;
        encode(&f, &mut out).unwrap();
        let e = decode(&out).unwrap_err().to_string();
        assert!(e.contains("joint 1") && e.contains("stiffness"), "{e}");
        f.joints[1] = [f32::NAN, 1.0, 1.0];
        encode(&f, &mut out).unwrap();
        assert!(decode(&out).unwrap_err().to_string().contains("not finite"));
    }

    proptest! {
        #[test]
        fn random_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..900)) {
            if let Ok(f) = decode(&bytes) {
                let mut out = Vec::new();
                encode(&f, &mut out).unwrap();
                prop_assert_eq!(out, bytes);
            }
        }
    }
}
