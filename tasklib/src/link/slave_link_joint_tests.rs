//! A slave link in joint space: joint frames under the session's freshness, rate and hold
//! rules; frames of the other control dropped and counted as `WrongControl`.

use super::*;
use crate::link::datagram::{JointDatagram, decode_ack, encode_joint};

fn joint_frame(seq: u32, angle: f32, resume: bool, keys: &SessionKeys) -> Datagram {
    encode_joint(
        &JointDatagram {
            seq,
            resume,
            angles: [angle; JOINT_ANGLES],
        },
        &keys.command,
    )
}

fn joint_slave() -> SlaveLink {
    SlaveLink::new(SlaveLinkConfig {
        joint: true,
        ..config(Some(key()))
    })
}

#[test]
fn a_joint_slave_applies_fresh_frames_and_acks_them() {
    let mut s = joint_slave();
    assert!(s.joint() && s.angles().is_none());
    let keys = handshake(&mut s, &key(), 1, 0.0);
    let r = s.receive(&joint_frame(1, 0.25, false, &keys), 0.0);
    assert_eq!(r.event, SlaveEvent::JointApplied { seq: 1 });
    assert!(r.fresh());
    let ack = decode_ack(&r.reply.unwrap(), &keys.ack).unwrap();
    assert_eq!(ack.last_seq, 1);
    assert!((s.angles().unwrap()[4] - 0.25).abs() < 1e-4);
    assert_eq!(
        s.state(),
        SlaveState::Standby,
        "the task state machine is untouched"
    );
    // Freshness: a duplicate and an older frame are dropped.
    let r = s.receive(&joint_frame(1, 0.5, false, &keys), 0.03);
    assert_eq!(r.event, SlaveEvent::Dropped(DropReason::Duplicate));
    let r = s.receive(&joint_frame(3, 0.5, false, &keys), 0.03);
    assert_eq!(r.event, SlaveEvent::JointApplied { seq: 3 });
    let r = s.receive(&joint_frame(2, 0.9, false, &keys), 0.06);
    assert_eq!(r.event, SlaveEvent::Dropped(DropReason::Stale));
    // Rate: a frame sooner than the interval waits, a newer one replaces it.
    let r = s.receive(&joint_frame(4, 0.6, false, &keys), 0.035);
    assert_eq!(r.event, SlaveEvent::Deferred { seq: 4 });
    s.receive(&joint_frame(5, 0.7, false, &keys), 0.04);
    assert!((s.angles().unwrap()[0] - 0.5).abs() < 1e-4);
    s.poll(0.051);
    assert!(
        (s.angles().unwrap()[0] - 0.7).abs() < 1e-4,
        "the newest waited"
    );
    assert_eq!(s.counters().coalesced, 1);
}

#[test]
fn a_joint_slave_holds_its_angles_without_fresh_frames_until_resumed() {
    let mut s = joint_slave();
    let keys = handshake(&mut s, &key(), 2, 0.0);
    s.receive(&joint_frame(1, 0.3, false, &keys), 0.0);
    assert!(s.poll(0.2), "100 ms without a frame: the hold");
    let r = s.receive(&joint_frame(2, 0.9, false, &keys), 0.21);
    assert_eq!(r.event, SlaveEvent::Held { seq: 2 });
    assert!(
        (s.angles().unwrap()[0] - 0.3).abs() < 1e-4,
        "the hold keeps the angles"
    );
    let r = s.receive(&joint_frame(3, 0.9, true, &keys), 0.25);
    assert_eq!(r.event, SlaveEvent::JointApplied { seq: 3 });
    assert!(!s.hold());
}

#[test]
fn frames_of_the_other_control_are_dropped_and_counted() {
    let mut s = joint_slave();
    let keys = handshake(&mut s, &key(), 3, 0.0);
    let r = s.receive(&dgram(1, grasp5(), false, &keys), 0.0);
    assert_eq!(r.event, SlaveEvent::Dropped(DropReason::WrongControl));
    assert!(r.reply.is_none() && !r.fresh());
    assert_eq!(s.counters().dropped.get(DropReason::WrongControl), 1);
    assert_eq!(s.state(), SlaveState::Standby);
    let mut task = SlaveLink::new(config(Some(key())));
    let keys = handshake(&mut task, &key(), 4, 0.0);
    let r = task.receive(&joint_frame(1, 0.3, false, &keys), 0.0);
    assert_eq!(r.event, SlaveEvent::Dropped(DropReason::WrongControl));
    assert_eq!(task.counters().dropped.get(DropReason::WrongControl), 1);
    assert!(task.angles().is_none());
    // Forged frames are a bad tag whatever the control.
    let other = session::derive(&key(), &[9; NONCE_LEN], &[9; NONCE_LEN]).unwrap();
    let r = s.receive(&joint_frame(7, 0.3, false, &other), 0.01);
    assert_eq!(r.event, SlaveEvent::Dropped(DropReason::BadTag));
}
