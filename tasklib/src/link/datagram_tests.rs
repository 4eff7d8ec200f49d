#![allow(clippy::unwrap_used, clippy::expect_used)]

use super::*;
use crate::gesture::{FingerMode, Manipulation};
use proptest::prelude::*;

fn key() -> LinkKey {
    LinkKey::from_bytes(&[7; 32]).unwrap()
}

fn xtp(dx: f32) -> TaskCommand {
    TaskCommand {
        state: SlaveState::Manipulate {
            mode: FingerMode::Three,
            manip: "XTP".parse::<Manipulation>().unwrap(),
        },
        dx,
    }
}

/// Re-tags `bytes` (a datagram whose body was edited) with `key`.
fn retag(bytes: &mut [u8], key: &LinkKey) {
    let n = bytes.len() - TAG_LEN;
    let tag = key.tag(&bytes[..n]);
    bytes[n..].copy_from_slice(&tag);
}

#[test]
fn layouts_and_sizes() {
    let k = key();
    let cmd = CommandDatagram {
        seq: 0x0001_0203,
        resume: true,
        command: xtp(-12.3),
    };
    let d = encode_command(&cmd, &k);
    assert_eq!(d.len(), COMMAND_LEN);
    assert_eq!(COMMAND_LEN, 16, "16 bytes of payload per cycle");
    assert_eq!(&d[..8], &[0xAE, 0x03, 0x02, 0x01, 0x00, 0x24, 0x85, 0xFF]);
    assert_eq!(&d[8..], &k.tag(&d[..8]));
    let back = decode_command(&d, &k).unwrap();
    assert_eq!(back.seq, 0x0001_0203);
    assert!(back.resume);
    assert_eq!(back.command, cmd.command.quantized());
    let open = LinkKey::insecure();
    let d = encode_command(&cmd, &open);
    assert_eq!(d[0], 0xAC, "--insecure: the keyed bit is clear");
    assert_eq!(decode_command(&d, &open).unwrap().seq, cmd.seq);
    let ack = AckDatagram {
        state: SlaveState::Grasp(FingerMode::Five),
        hold: true,
        last_seq: 9,
        slave_time_us: 1_234_567,
    };
    let a = encode_ack(&ack, &k);
    assert_eq!(a.len(), ACK_LEN);
    assert_eq!(ACK_LEN, 22);
    assert_eq!(&a[..6], &[0xAF, 0x30, 9, 0, 0, 0]);
    assert_eq!(decode_ack(&a, &k).unwrap(), ack);
    assert!(format!("{a:?}").starts_with("Datagram[AF 30"));
    let (m, s) = ([1; NONCE_LEN], [2; NONCE_LEN]);
    let h = encode_hello(&m, &k);
    assert_eq!((h.len(), h[0], h[1]), (HELLO_LEN, 0xBA, 1));
    assert_eq!(decode_hello(&h, &k).unwrap(), m);
    let ch = Challenge {
        master: m,
        slave: s,
        state: SlaveState::Grasp(FingerMode::Three),
        hold: true,
    };
    let c = encode_challenge(&ch, &k);
    assert_eq!(
        (c.len(), c[0], c[17], c[33]),
        (CHALLENGE_LEN, 0xBF, 2, 0x20)
    );
    assert_eq!(decode_challenge(&c, &k).unwrap(), ch);
    assert_eq!(
        MAX_DATAGRAM, JOINT_LEN,
        "the joint frame is the longest datagram"
    );
}

#[test]
fn every_reason_is_reported() {
    let k = key();
    let cmd = CommandDatagram {
        seq: 5,
        resume: false,
        command: xtp(1.0),
    };
    let d = encode_command(&cmd, &k);
    let dc = |b: &[u8], k: &LinkKey| decode_command(b, k).unwrap_err();
    assert_eq!(dc(&[], &k), DropReason::Truncated);
    assert_eq!(dc(&d[..15], &k), DropReason::Truncated);
    let mut long = d.to_vec();
    long.push(0);
    assert_eq!(dc(&long, &k), DropReason::Oversize);
    let mut b = d.to_vec();
    b[0] = 0x5A;
    assert_eq!(dc(&b, &k), DropReason::BadMagic);
    b[0] = 0xA2;
    assert_eq!(
        dc(&b, &k),
        DropReason::BadVersion,
        "the CRC-16 layout (version 0)"
    );
    let ack = encode_ack(
        &AckDatagram {
            state: SlaveState::Standby,
            hold: false,
            last_seq: 0,
            slave_time_us: 0,
        },
        &k,
    );
    assert_eq!(dc(&ack, &k), DropReason::WrongDirection);
    assert_eq!(decode_ack(&d, &k).unwrap_err(), DropReason::WrongDirection);
    let hello = encode_hello(&[3; NONCE_LEN], &k);
    assert_eq!(dc(&hello, &k), DropReason::WrongDirection);
    assert_eq!(
        classify(&hello, false, true).unwrap(),
        Kind::Hello,
        "a hello is classified, then decoded by its own decoder"
    );
    let open = LinkKey::insecure();
    assert_eq!(dc(&encode_command(&cmd, &open), &k), DropReason::Insecure);
    assert_eq!(dc(&d, &open), DropReason::Keyed);
    let mut b = d.to_vec();
    b[6] ^= 0x01;
    assert_eq!(dc(&b, &k), DropReason::BadTag);
    let other = LinkKey::from_bytes(&[8; 32]).unwrap();
    assert_eq!(dc(&d, &other), DropReason::BadTag);
    // Authentic but meaningless contents: a reserved task byte, the never-sent i16::MIN.
    let mut b = d.to_vec();
    b[5] = 0x00;
    retag(&mut b, &k);
    assert_eq!(dc(&b, &k), DropReason::BadTaskByte);
    let mut b = d.to_vec();
    b[6] = 0x00;
    b[7] = 0x80;
    retag(&mut b, &k);
    assert_eq!(dc(&b, &k), DropReason::BadDisplacement);
    let mut a = ack.to_vec();
    a[1] = 0x19;
    retag(&mut a, &k);
    assert_eq!(decode_ack(&a, &k).unwrap_err(), DropReason::BadTaskByte);
    let mut h = hello.to_vec();
    h[0] |= 0b0100;
    assert_eq!(
        decode_hello(&h, &k).unwrap_err(),
        DropReason::BadMagic,
        "a handshake never carries the flag bit"
    );
    for r in DropReason::ALL {
        assert_eq!(DropReason::ALL[r.index()], r);
        assert!(!r.to_string().is_empty() && !r.describe().is_empty());
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    #[test]
    fn decoders_never_panic_and_accepted_reencodes(bytes in proptest::collection::vec(any::<u8>(), 0..50)) {
        let k = key();
        for key in [&k, &LinkKey::insecure()] {
            if let Ok(d) = decode_command(&bytes, key) {
                let re = encode_command(&d, key);
                prop_assert_eq!(re.as_bytes(), &bytes[..]);
            }
            if let Ok(a) = decode_ack(&bytes, key) {
                let re = encode_ack(&a, key);
                prop_assert_eq!(re.as_bytes(), &bytes[..]);
            }
            if let Ok(n) = decode_hello(&bytes, key) {
                let re = encode_hello(&n, key);
                prop_assert_eq!(re.as_bytes(), &bytes[..]);
            }
            if let Ok(c) = decode_challenge(&bytes, key) {
                let re = encode_challenge(&c, key);
                prop_assert_eq!(re.as_bytes(), &bytes[..]);
            }
        }
    }

    #[test]
    fn valid_datagrams_mutated_never_pass(
        seq in any::<u32>(), task in 0u8..=255, raw in any::<i16>(), resume in any::<bool>(),
        flip in 0usize..16, bit in 0u8..8, cut in 0usize..17,
    ) {
        let k = key();
        let Ok(mut cmd) = TaskCommand::decode_frame(&{
            let [lo, hi] = raw.to_le_bytes();
            [task, lo, hi]
        }) else { return Ok(()) };
        cmd.dx = cmd.quantized().dx;
        let d = CommandDatagram { seq, resume, command: cmd };
        for key in [&k, &LinkKey::insecure()] {
            let bytes = encode_command(&d, key);
            let back = decode_command(&bytes, key);
            if raw != i16::MIN {
                let back = back.unwrap();
                let re = encode_command(&back, key);
                prop_assert_eq!(re.as_bytes(), bytes.as_bytes());
            }
            let mut m = bytes.to_vec();
            let i = flip % m.len();
            m[i] ^= 1 << bit;
            // A flipped bit is caught by the tag, or is a header error.
            prop_assert!(decode_command(&m, key).is_err());
            let c = cut.min(m.len());
            let _ = decode_command(&bytes[..c], key);
        }
    }
}
