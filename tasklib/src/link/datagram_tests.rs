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

#[test]
fn crc16_check_value() {
    assert_eq!(crc16(b"123456789"), 0x29B1);
}

#[test]
fn layouts_and_sizes() {
    let cmd = CommandDatagram {
        seq: 0x0001_0203,
        resume: false,
        command: xtp(-12.3),
    };
    let d = encode_command(&cmd, None);
    assert_eq!(d.len(), COMMAND_LEN);
    assert_eq!(COMMAND_LEN, 8, "≤ 8 bytes of payload per cycle");
    assert_eq!(&d[..6], &[0xA0, 0x03, 0x02, 0x24, 0x85, 0xFF]);
    let crc = crc16(&d[..6]).to_le_bytes();
    assert_eq!(&d[6..], &crc);
    let back = decode_command(&d, None).unwrap();
    assert_eq!(back.seq, 0x0203, "unkeyed datagrams carry the low 16 bits");
    assert_eq!(back.command, cmd.command.quantized());
    let k = key();
    let d = encode_command(
        &CommandDatagram {
            resume: true,
            ..cmd
        },
        Some(&k),
    );
    assert_eq!(d.len(), COMMAND_AUTH_LEN);
    assert_eq!(COMMAND_AUTH_LEN, 16);
    assert_eq!(&d[..8], &[0xA6, 0x03, 0x02, 0x01, 0x00, 0x24, 0x85, 0xFF]);
    let back = decode_command(&d, Some(&k)).unwrap();
    assert_eq!(back.seq, 0x0001_0203);
    assert!(back.resume);
    let ack = AckDatagram {
        state: SlaveState::Grasp(FingerMode::Five),
        hold: true,
        last_seq: 9,
        slave_time_us: 1_234_567,
    };
    let a = encode_ack(&ack, None);
    assert_eq!(a.len(), ACK_LEN);
    assert_eq!(&a[..6], &[0xA5, 0x30, 9, 0, 0, 0]);
    assert_eq!(decode_ack(&a, None).unwrap(), ack);
    let a = encode_ack(&ack, Some(&k));
    assert_eq!(a.len(), ACK_AUTH_LEN);
    assert_eq!(a[0], 0xA7);
    assert_eq!(decode_ack(&a, Some(&k)).unwrap(), ack);
    assert!(format!("{a:?}").starts_with("Datagram[A7 30"));
}

#[test]
fn every_reason_is_reported() {
    let k = key();
    let cmd = CommandDatagram {
        seq: 5,
        resume: false,
        command: xtp(1.0),
    };
    let plain = encode_command(&cmd, None);
    let keyed = encode_command(&cmd, Some(&k));
    let dc = |b: &[u8], k: Option<&LinkKey>| decode_command(b, k).unwrap_err();
    assert_eq!(dc(&[], None), DropReason::Truncated);
    assert_eq!(dc(&plain[..7], None), DropReason::Truncated);
    assert_eq!(dc(&keyed[..15], Some(&k)), DropReason::Truncated);
    let mut long = plain.to_vec();
    long.push(0);
    assert_eq!(dc(&long, None), DropReason::Oversize);
    let mut b = plain.to_vec();
    b[0] = 0x50;
    assert_eq!(dc(&b, None), DropReason::BadMagic);
    b[0] = 0xA8;
    assert_eq!(dc(&b, None), DropReason::BadVersion);
    let ack = encode_ack(
        &AckDatagram {
            state: SlaveState::Standby,
            hold: false,
            last_seq: 0,
            slave_time_us: 0,
        },
        None,
    );
    assert_eq!(dc(&ack, None), DropReason::WrongDirection);
    assert_eq!(
        decode_ack(&plain, None).unwrap_err(),
        DropReason::WrongDirection
    );
    assert_eq!(dc(&plain, Some(&k)), DropReason::MissingTag);
    assert_eq!(dc(&keyed, None), DropReason::UnexpectedTag);
    let mut b = plain.to_vec();
    b[4] ^= 0x10;
    assert_eq!(dc(&b, None), DropReason::BadCrc);
    let mut b = keyed.to_vec();
    b[6] ^= 0x01;
    assert_eq!(dc(&b, Some(&k)), DropReason::BadTag);
    let other = LinkKey::from_bytes(&[8; 32]).unwrap();
    assert_eq!(dc(&keyed, Some(&other)), DropReason::BadTag);
    // Intact but meaningless contents: a reserved task byte, the never-sent i16::MIN.
    let mut b = plain.to_vec();
    b[3] = 0x00;
    let crc = crc16(&b[..6]).to_le_bytes();
    b[6..].copy_from_slice(&crc);
    assert_eq!(dc(&b, None), DropReason::BadTaskByte);
    let mut b = plain.to_vec();
    b[4] = 0x00;
    b[5] = 0x80;
    let crc = crc16(&b[..6]).to_le_bytes();
    b[6..].copy_from_slice(&crc);
    assert_eq!(dc(&b, None), DropReason::BadDisplacement);
    let mut a = ack.to_vec();
    a[1] = 0x19;
    let crc = crc16(&a[..14]).to_le_bytes();
    a[14..].copy_from_slice(&crc);
    assert_eq!(decode_ack(&a, None).unwrap_err(), DropReason::BadTaskByte);
    for r in DropReason::ALL {
        assert_eq!(DropReason::ALL[r.index()], r);
        assert!(!r.to_string().is_empty());
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    #[test]
    fn decoders_never_panic_and_accepted_reencodes(bytes in proptest::collection::vec(any::<u8>(), 0..40)) {
        let k = key();
        for key in [None, Some(&k)] {
            if let Ok(d) = decode_command(&bytes, key) {
                let re = encode_command(&d, key);
                prop_assert_eq!(re.as_bytes(), &bytes[..]);
            }
            if let Ok(a) = decode_ack(&bytes, key) {
                let re = encode_ack(&a, key);
                prop_assert_eq!(re.as_bytes(), &bytes[..]);
            }
        }
    }

    #[test]
    fn valid_datagrams_mutated_never_panic(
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
        for key in [None, Some(&k)] {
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
            // A single flipped bit is always caught (CRC-16 or tag), or is a header error.
            prop_assert!(decode_command(&m, key).is_err());
            let c = cut.min(m.len());
            let _ = decode_command(&bytes[..c], key);
        }
    }
}
