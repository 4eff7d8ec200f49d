//! The control switch's datagrams: a master's **control request** (switch what the slave
//! executes: task space or joint space) and the slave's **control ack** (the control it
//! executes now). Layouts in [`super::datagram`]; both ride the running session: the request
//! in the command's sequence space under the command key, the ack under the ack key, so a
//! request is taken only if authentic and fresh, like a command ([`super::SlaveLink`]).

use super::datagram::{self, Datagram, DropReason, Kind};
use super::key::LinkKey;

/// A master → slave control request.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ControlDatagram {
    /// Sequence number within the session (shared with commands and joint frames).
    pub seq: u32,
    /// The RESUME flag, as on a command (a switch in hold needs it).
    pub resume: bool,
    /// The control asked for: joint space (`true`) or task space.
    pub joint: bool,
}

/// A slave → master control ack: the control the slave executes now.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ControlAckDatagram {
    /// Whether the slave executes joint space (else task space).
    pub joint: bool,
    /// Whether the slave is in its fail-safe hold.
    pub hold: bool,
    /// The highest sequence number the slave accepted in this session.
    pub last_seq: u32,
    /// The slave's clock when it sent the ack, in microseconds.
    pub slave_time_us: u64,
}

const fn control_byte(joint: bool) -> u8 {
    if joint { 1 } else { 0 }
}

fn control_of(byte: u8) -> Result<bool, DropReason> {
    match byte {
        0 => Ok(false),
        1 => Ok(true),
        _ => Err(DropReason::BadControl),
    }
}

/// Encodes a control request, tagged with the session's command key.
pub fn encode_control(d: &ControlDatagram, key: &LinkKey) -> Datagram {
    let mut out = Datagram::new();
    out.push(&[datagram::header(
        Kind::Control,
        !key.is_insecure(),
        d.resume,
    )]);
    out.push(&d.seq.to_le_bytes());
    out.push(&[control_byte(d.joint)]);
    datagram::seal(out, key)
}

/// Decodes a control request with the session's command key, or says why it is dropped.
pub fn decode_control(bytes: &[u8], key: &LinkKey) -> Result<ControlDatagram, DropReason> {
    let (body, resume) = datagram::open(bytes, Kind::Control, key)?;
    let &[a, b, c, d, control] = body else {
        return Err(DropReason::Truncated);
    };
    Ok(ControlDatagram {
        seq: u32::from_le_bytes([a, b, c, d]),
        resume,
        joint: control_of(control)?,
    })
}

/// Encodes a control ack, tagged with the session's ack key.
pub fn encode_control_ack(a: &ControlAckDatagram, key: &LinkKey) -> Datagram {
    let mut out = Datagram::new();
    out.push(&[
        datagram::header(Kind::ControlAck, !key.is_insecure(), a.hold),
        control_byte(a.joint),
    ]);
    out.push(&a.last_seq.to_le_bytes());
    out.push(&a.slave_time_us.to_le_bytes());
    datagram::seal(out, key)
}

/// Decodes a control ack with the session's ack key, or says why it is dropped.
pub fn decode_control_ack(bytes: &[u8], key: &LinkKey) -> Result<ControlAckDatagram, DropReason> {
    let (body, hold) = datagram::open(bytes, Kind::ControlAck, key)?;
    let &[control, s0, s1, s2, s3, t0, t1, t2, t3, t4, t5, t6, t7] = body else {
        return Err(DropReason::Truncated);
    };
    Ok(ControlAckDatagram {
        joint: control_of(control)?,
        hold,
        last_seq: u32::from_le_bytes([s0, s1, s2, s3]),
        slave_time_us: u64::from_le_bytes([t0, t1, t2, t3, t4, t5, t6, t7]),
    })
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]

    use super::*;
    use crate::link::datagram::{CONTROL_ACK_LEN, CONTROL_LEN, classify};

    fn key() -> LinkKey {
        LinkKey::from_bytes(&[7; 32]).unwrap()
    }

    #[test]
    fn a_control_request_and_its_ack_round_trip_and_refuse_what_is_wrong() {
        let k = key();
        let req = ControlDatagram {
            seq: 0x0102_0304,
            resume: false,
            joint: true,
        };
        let d = encode_control(&req, &k);
        assert_eq!((d.len(), CONTROL_LEN), (14, 14));
        assert_eq!(&d[..6], &[0xDA, 0x04, 0x03, 0x02, 0x01, 0x01]);
        assert_eq!(decode_control(&d, &k).unwrap(), req);
        assert_eq!(classify(&d, false, true).unwrap(), Kind::Control);
        let ack = ControlAckDatagram {
            joint: false,
            hold: true,
            last_seq: 9,
            slave_time_us: 1_000,
        };
        let a = encode_control_ack(&ack, &k);
        assert_eq!((a.len(), a[0], a[1]), (CONTROL_ACK_LEN, 0xDF, 0));
        assert_eq!(decode_control_ack(&a, &k).unwrap(), ack);
        // Another key, a flipped bit, the wrong direction, a control byte of no control.
        let other = LinkKey::from_bytes(&[8; 32]).unwrap();
        assert_eq!(decode_control(&d, &other), Err(DropReason::BadTag));
        let mut b = d.to_vec();
        b[5] ^= 0x02;
        assert_eq!(decode_control(&b, &k), Err(DropReason::BadTag));
        assert_eq!(
            decode_control(&a, &k).unwrap_err(),
            DropReason::WrongDirection
        );
        let mut b = d.to_vec();
        b[5] = 2;
        let tag = k.tag(&b[..6]);
        b[6..].copy_from_slice(&tag);
        assert_eq!(decode_control(&b, &k), Err(DropReason::BadControl));
        assert_eq!(decode_control(&d[..13], &k), Err(DropReason::Truncated));
        let open = LinkKey::insecure();
        let d = encode_control(&req, &open);
        assert_eq!(d[0], 0xD8, "--insecure: the keyed bit is clear");
        assert_eq!(decode_control(&d, &open).unwrap(), req);
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(2000))]

        #[test]
        fn decoders_never_panic_and_accepted_reencodes(
            bytes in proptest::collection::vec(proptest::prelude::any::<u8>(), 0..30)
        ) {
            for key in [&key(), &LinkKey::insecure()] {
                if let Ok(d) = decode_control(&bytes, key) {
                    let re = encode_control(&d, key);
                    proptest::prop_assert_eq!(re.as_bytes(), &bytes[..]);
                }
                if let Ok(a) = decode_control_ack(&bytes, key) {
                    let re = encode_control_ack(&a, key);
                    proptest::prop_assert_eq!(re.as_bytes(), &bytes[..]);
                }
            }
        }
    }
}
