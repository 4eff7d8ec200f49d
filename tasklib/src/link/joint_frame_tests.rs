//! The joint frame's codec: layout and size, quantisation, and every mutant rejected.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use super::*;
use proptest::prelude::*;

fn key() -> LinkKey {
    LinkKey::from_bytes(&[7; 32]).unwrap()
}

fn frame(seq: u32) -> JointDatagram {
    JointDatagram {
        seq,
        resume: false,
        angles: std::array::from_fn(|i| i as f32 * 0.1 - 0.5),
    }
}

#[test]
fn layout_size_and_quantisation() {
    let k = key();
    let f = frame(0x0102_0304);
    let d = encode_joint(&f, &k);
    assert_eq!((d.len(), JOINT_LEN, MAX_DATAGRAM), (57, 57, 57));
    assert_eq!(d[0], 0xCA, "class 0xC, version 1, keyed, master → slave");
    assert_eq!(&d[1..5], &[0x04, 0x03, 0x02, 0x01]);
    assert_eq!(&d[5..7], &(-5000i16).to_le_bytes(), "-0.5 rad in 1e-4 rad");
    assert_eq!(&d[49..], &k.tag(&d[..49]));
    assert_eq!(classify(&d, false, true).unwrap(), Kind::Joint);
    let back = decode_joint(&d, &k).unwrap();
    assert_eq!(back.seq, f.seq);
    for (a, b) in back.angles.iter().zip(&f.angles) {
        assert!((a - b).abs() <= JOINT_QUANTUM / 2.0 + 1e-6);
    }
    assert_eq!(encode_joint(&back, &k).as_bytes(), d.as_bytes());
    let resumed = encode_joint(&JointDatagram { resume: true, ..f }, &k);
    assert_eq!(resumed[0], 0xCE);
    assert!(decode_joint(&resumed, &k).unwrap().resume);
    assert_eq!(quantise_angle(f32::NAN), 0);
    assert_eq!(quantise_angle(9.0), i16::MAX, "saturated");
    assert_eq!(quantise_angle(-9.0), -i16::MAX, "i16::MIN is never sent");
    let open = LinkKey::insecure();
    let d = encode_joint(&f, &open);
    assert_eq!(d[0], 0xC8);
    assert_eq!(decode_joint(&d, &open).unwrap().seq, f.seq);
}

#[test]
fn wrong_kinds_and_meaningless_contents_are_rejected_with_a_reason() {
    let k = key();
    let d = encode_joint(&frame(5), &k);
    let mut b = d.to_vec();
    b[0] |= BIT_UP;
    assert_eq!(
        classify(&b, true, true).unwrap_err(),
        DropReason::WrongDirection,
        "no slave sends joint frames"
    );
    assert_eq!(
        decode_command(&d, &k).unwrap_err(),
        DropReason::WrongDirection,
        "a joint frame is not a command"
    );
    let cmd = encode_command(
        &CommandDatagram {
            seq: 1,
            resume: false,
            command: crate::wire::TaskCommand {
                state: SlaveState::Standby,
                dx: 0.0,
            },
        },
        &k,
    );
    assert_eq!(
        decode_joint(&cmd, &k).unwrap_err(),
        DropReason::WrongDirection
    );
    let mut b = d.to_vec();
    b[7] = 0x00;
    b[8] = 0x80;
    let n = b.len() - TAG_LEN;
    let tag = k.tag(&b[..n]);
    b[n..].copy_from_slice(&tag);
    assert_eq!(decode_joint(&b, &k).unwrap_err(), DropReason::BadAngle);
    assert_eq!(
        decode_joint(&d[..56], &k).unwrap_err(),
        DropReason::Truncated
    );
    let mut long = d.to_vec();
    long.push(0);
    assert_eq!(decode_joint(&long, &k).unwrap_err(), DropReason::Oversize);
    let other = LinkKey::from_bytes(&[8; 32]).unwrap();
    assert_eq!(decode_joint(&d, &other).unwrap_err(), DropReason::BadTag);
    assert_eq!(
        decode_joint(&d, &LinkKey::insecure()).unwrap_err(),
        DropReason::Keyed
    );
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    #[test]
    fn joint_frames_mutated_never_pass(
        seq in any::<u32>(), resume in any::<bool>(),
        raw in proptest::collection::vec(-i16::MAX..=i16::MAX, JOINT_ANGLES),
        flip in 0usize..JOINT_LEN, bit in 0u8..8, cut in 0usize..JOINT_LEN,
    ) {
        let k = key();
        let mut angles = [0.0; JOINT_ANGLES];
        for (a, &q) in angles.iter_mut().zip(&raw) {
            *a = f32::from(q) * JOINT_QUANTUM;
        }
        let f = JointDatagram { seq, resume, angles };
        for key in [&k, &LinkKey::insecure()] {
            let bytes = encode_joint(&f, key);
            let back = decode_joint(&bytes, key).unwrap();
            prop_assert_eq!(back.seq, seq);
            let re = encode_joint(&back, key);
            prop_assert_eq!(re.as_bytes(), bytes.as_bytes());
            let mut m = bytes.to_vec();
            m[flip] ^= 1 << bit;
            // A flipped bit is caught by the tag, or is a header error.
            prop_assert!(decode_joint(&m, key).is_err());
            prop_assert!(decode_joint(&bytes[..cut], key).is_err());
        }
    }

    #[test]
    fn the_joint_decoder_never_panics(bytes in proptest::collection::vec(any::<u8>(), 0..70)) {
        let k = key();
        for key in [&k, &LinkKey::insecure()] {
            if let Ok(f) = decode_joint(&bytes, key) {
                let re = encode_joint(&f, key);
                prop_assert_eq!(re.as_bytes(), &bytes[..]);
            }
        }
    }
}
