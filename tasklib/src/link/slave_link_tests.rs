#![allow(clippy::unwrap_used, clippy::expect_used)]

use super::*;
use crate::gesture::{Dof, FingerMode, Manipulation};
use crate::link::datagram::{decode_ack, encode_command};
use crate::wire::TaskCommand;

fn key() -> LinkKey {
    LinkKey::from_bytes(&[3; 32]).unwrap()
}

fn grasp5() -> TaskCommand {
    TaskCommand::new(SlaveState::Grasp(FingerMode::Five))
}

fn ztp(dx: f32) -> TaskCommand {
    TaskCommand {
        state: SlaveState::Manipulate {
            mode: FingerMode::Five,
            manip: "ZTP".parse::<Manipulation>().unwrap(),
        },
        dx,
    }
}

fn dgram(seq: u32, command: TaskCommand, resume: bool, key: Option<&LinkKey>) -> Datagram {
    encode_command(
        &CommandDatagram {
            seq,
            resume,
            command,
        },
        key,
    )
}

#[test]
fn applies_only_fresh_datagrams_in_order() {
    let mut s = SlaveLink::new(SlaveLinkConfig::default());
    assert!(!s.poll(10.0), "no hold before the first contact");
    let r = s.receive(&dgram(1, grasp5(), false, None), 0.0);
    assert!(matches!(r.event, SlaveEvent::Applied { seq: 1, .. }) && r.reply);
    s.receive(&dgram(3, ztp(3.0), false, None), 0.01);
    let r = s.receive(&dgram(2, ztp(2.0), false, None), 0.02);
    assert_eq!(r.event, SlaveEvent::Dropped(DropReason::Stale));
    assert!(r.reply, "stale but intact: answered, for resync");
    let r = s.receive(&dgram(3, ztp(3.0), false, None), 0.03);
    assert_eq!(r.event, SlaveEvent::Dropped(DropReason::Duplicate));
    let r = s.receive(&[0xA0, 1, 2], 0.03);
    assert_eq!(r.event, SlaveEvent::Dropped(DropReason::Truncated));
    assert!(!r.reply);
    assert_eq!(s.target(Dof::ZT), 3.0);
    let r = s.receive(
        &dgram(
            4,
            TaskCommand::new(SlaveState::Pistol(crate::state::TriggerState::Released)),
            false,
            None,
        ),
        0.04,
    );
    assert!(matches!(r.event, SlaveEvent::Refused { seq: 4, .. }));
    let c = s.counters();
    assert_eq!((c.received, c.accepted, c.applied, c.refused), (6, 3, 2, 1));
    assert_eq!(c.dropped.get(DropReason::Stale), 1);
    assert_eq!(c.dropped.get(DropReason::Duplicate), 1);
    assert_eq!(c.dropped.total(), 3);
    let ack = decode_ack(&s.ack(0.05), None).unwrap();
    assert_eq!(
        ack.state,
        SlaveState::Manipulate {
            mode: FingerMode::Five,
            manip: "ZTP".parse().unwrap()
        }
    );
    assert_eq!(
        (ack.last_seq, ack.slave_time_us, ack.hold),
        (4, 50_000, false)
    );
}

impl SlaveLink {
    fn target(&self, dof: Dof) -> f32 {
        self.slave().target(dof)
    }
}

#[test]
fn hold_engages_after_100_ms_and_resumes_only_on_resume() {
    let mut s = SlaveLink::new(SlaveLinkConfig::default());
    s.receive(&dgram(1, grasp5(), false, None), 0.0);
    s.receive(&dgram(2, ztp(5.0), false, None), 0.040);
    assert!(!s.poll(0.1399), "99.9 ms of silence: no hold yet");
    assert!(s.poll(0.140), "100 ms: hold");
    assert_eq!(s.counters().holds, 1);
    assert!(decode_ack(&s.ack(0.14), None).unwrap().hold);
    // Late commands without RESUME, even a release, change nothing.
    let r = s.receive(&dgram(3, ztp(9.0), false, None), 0.2);
    assert_eq!(r.event, SlaveEvent::Held { seq: 3 });
    let r = s.receive(
        &dgram(4, TaskCommand::new(SlaveState::Standby), false, None),
        0.21,
    );
    assert_eq!(r.event, SlaveEvent::Held { seq: 4 });
    assert!(s.hold());
    assert_eq!(s.target(Dof::ZT), 5.0, "the pose is kept");
    assert_eq!(s.state(), ztp(5.0).state, "the grasp is kept");
    // A stale RESUME does not resume either.
    let r = s.receive(&dgram(2, ztp(7.0), true, None), 0.22);
    assert_eq!(r.event, SlaveEvent::Dropped(DropReason::Stale));
    assert!(s.hold());
    let r = s.receive(&dgram(5, ztp(6.0), true, None), 0.23);
    assert!(
        matches!(r.event, SlaveEvent::Applied { seq: 5, .. }),
        "{r:?}"
    );
    assert!(!s.hold());
    assert_eq!(s.target(Dof::ZT), 6.0);
    let c = s.counters();
    assert_eq!((c.held, c.resumes, c.holds), (2, 1, 1));
    // Releasing is an explicit command.
    s.receive(
        &dgram(6, TaskCommand::new(SlaveState::Standby), false, None),
        0.24,
    );
    assert_eq!(s.targets(), [0.0; 6]);
    assert!(!s.poll(0.3));
    assert!(s.poll(f64::NAN), "a broken clock holds");
}

#[test]
fn sixteen_bit_sequence_extends_across_the_wrap() {
    let mut s = SlaveLink::new(SlaveLinkConfig::default());
    let mut t = 0.0;
    for seq in [65_534_u32, 65_535, 65_536, 65_537] {
        t += 0.01;
        let r = s.receive(&dgram(seq, grasp5(), false, None), t);
        assert!(
            matches!(r.event, SlaveEvent::Applied { .. }),
            "{seq}: {r:?}"
        );
    }
    assert_eq!(s.last_seq(), 65_537);
    let r = s.receive(&dgram(65_535, grasp5(), false, None), t);
    assert_eq!(
        r.event,
        SlaveEvent::Dropped(DropReason::Stale),
        "65535 is before 65537"
    );
    assert_eq!(decode_ack(&s.ack(t), None).unwrap().last_seq, 65_537);
}

#[test]
fn keyed_link_rejects_foreign_and_replayed_datagrams() {
    let k = key();
    let mut s = SlaveLink::new(SlaveLinkConfig::keyed(k.clone()));
    let first = dgram(1, grasp5(), false, Some(&k));
    s.receive(&first, 0.0);
    s.receive(&dgram(2, ztp(1.0), false, Some(&k)), 0.01);
    let wrong = LinkKey::from_bytes(&[4; 32]).unwrap();
    for (i, seq) in (3..10).enumerate() {
        let r = s.receive(
            &dgram(
                seq,
                TaskCommand::new(SlaveState::Standby),
                false,
                Some(&wrong),
            ),
            0.02 + i as f64 * 0.001,
        );
        assert_eq!(r.event, SlaveEvent::Dropped(DropReason::BadTag));
        assert!(!r.reply, "nothing is answered to a stranger");
    }
    let r = s.receive(
        &dgram(3, TaskCommand::new(SlaveState::Standby), false, None),
        0.03,
    );
    assert_eq!(r.event, SlaveEvent::Dropped(DropReason::MissingTag));
    let r = s.receive(&first, 0.04);
    assert_eq!(r.event, SlaveEvent::Dropped(DropReason::Stale), "a replay");
    assert_eq!(s.target(Dof::ZT), 1.0);
    let c = s.counters();
    assert_eq!(c.dropped.get(DropReason::BadTag), 7);
    assert_eq!(c.applied, 2);
    let a = s.ack(0.05);
    assert_eq!(a.len(), crate::link::ACK_AUTH_LEN);
    assert!(decode_ack(&a, Some(&k)).is_ok());
    assert_eq!(
        decode_ack(&a, Some(&wrong)).unwrap_err(),
        DropReason::BadTag
    );
    // Foreign datagrams keep nothing alive: the hold still engages.
    assert!(s.poll(0.2));
}

proptest::proptest! {
    #[test]
    fn arbitrary_datagrams_never_panic_nor_move_unless_applied(
        input in proptest::collection::vec(
            (proptest::collection::vec(proptest::prelude::any::<u8>(), 0..24), 0u32..40, 0u8..4),
            1..60,
        ),
    ) {
        let mut s = SlaveLink::new(SlaveLinkConfig::default());
        let mut t = 0.0;
        let mut last = 0;
        for (bytes, seq, kind) in input {
            t += 0.02;
            let d = match kind {
                0 => bytes,
                1 => dgram(seq, grasp5(), false, None).to_vec(),
                2 => dgram(seq, ztp(f32::from(bytes.first().copied().unwrap_or(0))), seq % 3 == 0, None).to_vec(),
                _ => dgram(seq, TaskCommand::new(SlaveState::Standby), false, None).to_vec(),
            };
            let before = (s.state(), s.targets());
            let r = s.receive(&d, t);
            match r.event {
                SlaveEvent::Applied { seq, .. } => {
                    proptest::prop_assert!(seq > last);
                    last = seq;
                }
                SlaveEvent::Held { seq } | SlaveEvent::Refused { seq, .. } => {
                    proptest::prop_assert!(seq > last);
                    last = seq;
                    proptest::prop_assert_eq!(before, (s.state(), s.targets()));
                }
                SlaveEvent::Dropped(_) => {
                    proptest::prop_assert_eq!(before, (s.state(), s.targets()));
                }
            }
            s.poll(t + 0.01);
        }
    }
}
