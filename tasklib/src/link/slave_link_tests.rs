#![allow(clippy::unwrap_used, clippy::expect_used)]

use super::*;
use crate::gesture::{Dof, FingerMode, Manipulation};
use crate::link::datagram::{
    COMMAND_LEN, HELLO_LEN, decode_ack, decode_challenge, encode_command, encode_hello,
};
use crate::link::session::NONCE_LEN;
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

fn config(key: Option<LinkKey>) -> SlaveLinkConfig {
    SlaveLinkConfig {
        key,
        nonces: Nonces::seeded(11),
        ..SlaveLinkConfig::default()
    }
}

/// Opens a session with `s` as a master with `pairing` would (nonce `m`); returns its keys.
fn handshake(s: &mut SlaveLink, pairing: &LinkKey, m: u8, now: f64) -> SessionKeys {
    let r = s.receive(&encode_hello(&[m; NONCE_LEN], pairing), now);
    assert_eq!(r.event, SlaveEvent::Handshake { answered: true });
    let c = decode_challenge(&r.reply.unwrap(), pairing).unwrap();
    assert_eq!(c.master, [m; NONCE_LEN]);
    assert_eq!(
        (c.state, c.hold),
        (s.state(), s.hold()),
        "the challenge tells the state"
    );
    session::derive(pairing, &c.master, &c.slave).unwrap()
}

fn dgram(seq: u32, command: TaskCommand, resume: bool, keys: &SessionKeys) -> Datagram {
    encode_command(
        &CommandDatagram {
            seq,
            resume,
            command,
        },
        &keys.command,
    )
}

impl SlaveLink {
    fn target(&self, dof: Dof) -> f32 {
        self.slave().target(dof)
    }
}

#[test]
fn applies_only_fresh_datagrams_in_order_and_answers_only_those() {
    let open = LinkKey::insecure();
    let mut s = SlaveLink::new(config(None));
    assert!(!s.poll(10.0), "no hold before the first contact");
    assert!(s.ack(0.0).is_none(), "no session: no ack to tag");
    let keys = handshake(&mut s, &open, 1, 0.0);
    assert!(!s.in_session(), "the session starts with its first command");
    let r = s.receive(&dgram(1, grasp5(), false, &keys), 0.0);
    assert!(matches!(r.event, SlaveEvent::Applied { seq: 1, .. }) && r.fresh());
    assert!(r.reply.is_some() && s.in_session());
    s.receive(&dgram(3, ztp(3.0), false, &keys), 0.03);
    let r = s.receive(&dgram(2, ztp(2.0), false, &keys), 0.06);
    assert_eq!(r.event, SlaveEvent::Dropped(DropReason::Stale));
    assert!(r.reply.is_none() && !r.fresh(), "a replay gets no ack");
    let r = s.receive(&dgram(3, ztp(3.0), false, &keys), 0.09);
    assert_eq!(r.event, SlaveEvent::Dropped(DropReason::Duplicate));
    assert!(r.reply.is_none());
    let r = s.receive(&[0xA8, 1, 2], 0.09);
    assert_eq!(r.event, SlaveEvent::Dropped(DropReason::Truncated));
    assert_eq!(s.target(Dof::ZT), 3.0);
    let r = s.receive(
        &dgram(
            4,
            TaskCommand::new(SlaveState::Pistol(crate::state::TriggerState::Released)),
            false,
            &keys,
        ),
        0.12,
    );
    assert!(matches!(r.event, SlaveEvent::Refused { seq: 4, .. }));
    let c = s.counters();
    assert_eq!((c.received, c.accepted, c.applied, c.refused), (7, 3, 2, 1));
    assert_eq!((c.hellos, c.sessions), (1, 1));
    assert_eq!(c.dropped.get(DropReason::Stale), 1);
    assert_eq!(c.dropped.get(DropReason::Duplicate), 1);
    assert_eq!(c.dropped.total(), 3);
    let ack = decode_ack(&s.ack(0.15).unwrap(), &keys.ack).unwrap();
    assert_eq!(ack.state, ztp(0.0).state);
    assert_eq!(
        (ack.last_seq, ack.slave_time_us, ack.hold),
        (4, 150_000, false)
    );
}

#[test]
fn hold_engages_by_100_ms_and_resumes_only_on_resume() {
    let k = key();
    let mut s = SlaveLink::new(config(Some(k.clone())));
    let keys = handshake(&mut s, &k, 1, 0.0);
    s.receive(&dgram(1, grasp5(), false, &keys), 0.0);
    s.receive(&dgram(2, ztp(5.0), false, &keys), 0.040);
    assert_eq!(s.next_deadline(), Some(0.040 + HOLD_AFTER - HOLD_EARLY));
    let on = 0.040 + HOLD_AFTER - HOLD_EARLY;
    assert!(!s.poll(on - 1e-4), "just before: no hold yet");
    assert!(
        s.poll(on),
        "{HOLD_EARLY} s early: hold, so that it is on by 100 ms"
    );
    assert_eq!(s.counters().holds, 1);
    assert_eq!(s.counters().hold_latency_max_us, 95_000);
    assert_eq!(s.next_deadline(), None);
    assert!(decode_ack(&s.ack(0.14).unwrap(), &keys.ack).unwrap().hold);
    // Late commands without RESUME, even a release, change nothing.
    let r = s.receive(&dgram(3, ztp(9.0), false, &keys), 0.2);
    assert_eq!(r.event, SlaveEvent::Held { seq: 3 });
    let r = s.receive(
        &dgram(4, TaskCommand::new(SlaveState::Standby), false, &keys),
        0.23,
    );
    assert_eq!(r.event, SlaveEvent::Held { seq: 4 });
    assert!(s.hold());
    assert_eq!(s.target(Dof::ZT), 5.0, "the pose is kept");
    assert_eq!(s.state(), ztp(5.0).state, "the grasp is kept");
    // A stale RESUME does not resume either.
    let r = s.receive(&dgram(2, ztp(7.0), true, &keys), 0.26);
    assert_eq!(r.event, SlaveEvent::Dropped(DropReason::Stale));
    assert!(s.hold());
    let r = s.receive(&dgram(5, ztp(6.0), true, &keys), 0.29);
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
        &dgram(6, TaskCommand::new(SlaveState::Standby), false, &keys),
        0.32,
    );
    assert_eq!(s.targets(), [0.0; 6]);
    assert!(!s.poll(0.35));
    assert!(s.poll(f64::NAN), "a broken clock holds");
}

#[test]
fn hold_times_that_disable_the_fail_safe_are_refused() {
    for ms in [0.0, 5.0, 10_001.0, 1e15, f64::NAN, f64::INFINITY] {
        let c = SlaveLinkConfig {
            hold_after: ms * 1e-3,
            ..SlaveLinkConfig::default()
        };
        let e = c.check().unwrap_err();
        assert!(e.contains("10 to 10000 ms"), "{ms}: {e}");
    }
    assert!(SlaveLinkConfig::default().check().is_ok());
}

#[test]
fn a_burst_is_applied_one_per_interval_newest_first() {
    let k = key();
    let mut s = SlaveLink::new(config(Some(k.clone())));
    let keys = handshake(&mut s, &k, 1, 0.0);
    s.receive(&dgram(1, grasp5(), false, &keys), 0.0);
    s.receive(&dgram(2, ztp(1.0), false, &keys), 0.040);
    // A stalled master's backlog: 20 commands within 2 ms.
    for i in 0..20u32 {
        let r = s.receive(
            &dgram(3 + i, ztp(2.0 + i as f32), false, &keys),
            0.050 + f64::from(i) * 1e-4,
        );
        assert_eq!(r.event, SlaveEvent::Deferred { seq: 3 + i });
        assert!(r.reply.is_some(), "a fresh command is acknowledged");
    }
    assert_eq!(s.target(Dof::ZT), 1.0, "nothing of the burst applied yet");
    assert_eq!(s.next_deadline(), Some(0.060));
    assert!(!s.poll(0.0599));
    s.poll(0.060);
    assert_eq!(s.target(Dof::ZT), 21.0, "the newest of the burst, once");
    let c = s.counters();
    assert_eq!((c.applied, c.deferred, c.coalesced), (3, 20, 19));
}

#[test]
fn a_replayed_recording_is_not_applied_by_a_restarted_slave() {
    let k = key();
    let mut first = SlaveLink::new(SlaveLinkConfig::keyed(k.clone()));
    let keys = handshake(&mut first, &k, 1, 0.0);
    let hello = encode_hello(&[1; NONCE_LEN], &k);
    let recording: Vec<Datagram> = (1..=30)
        .map(|i| {
            dgram(
                i,
                if i < 3 { grasp5() } else { ztp(i as f32) },
                false,
                &keys,
            )
        })
        .collect();
    for (i, d) in recording.iter().enumerate() {
        first.receive(d, i as f64 * 0.04);
    }
    assert_eq!(first.counters().applied, 30);
    // The same key, a new process: the recording, its hello first, changes nothing.
    let mut restarted = SlaveLink::new(SlaveLinkConfig::keyed(k.clone()));
    let r = restarted.receive(&hello, 0.0);
    assert!(r.reply.is_some(), "a replayed hello costs one challenge");
    for (i, d) in recording.iter().enumerate() {
        let r = restarted.receive(d, 0.01 + i as f64 * 0.04);
        assert_eq!(r.event, SlaveEvent::Dropped(DropReason::BadTag));
        assert!(r.reply.is_none());
    }
    let mut fresh = SlaveLink::new(SlaveLinkConfig::keyed(k));
    let r = fresh.receive(&recording[0], 0.0);
    assert_eq!(r.event, SlaveEvent::Dropped(DropReason::NoSession));
    let c = restarted.counters();
    assert_eq!((c.applied, c.accepted, c.sessions), (0, 0, 0));
    assert_eq!(restarted.state(), SlaveState::Standby);
    assert!(!restarted.poll(10.0), "nothing heard: nothing to hold");
}

#[test]
fn a_running_session_survives_replayed_hellos_and_moves_to_a_proven_one() {
    let k = key();
    let mut s = SlaveLink::new(config(Some(k.clone())));
    let a = handshake(&mut s, &k, 1, 0.0);
    s.receive(&dgram(1, grasp5(), false, &a), 0.0);
    // Someone replays an old hello: the session goes on.
    let _ = handshake(&mut s, &k, 9, 0.01);
    let r = s.receive(&dgram(2, ztp(1.0), false, &a), 0.04);
    assert!(matches!(r.event, SlaveEvent::Applied { seq: 2, .. }));
    // The master renegotiates (a lost challenge first: the repeat gets the same answer).
    let b = handshake(&mut s, &k, 2, 0.05);
    let again = handshake(&mut s, &k, 2, 0.06);
    assert_eq!(b.command.tag(b"x"), again.command.tag(b"x"));
    let r = s.receive(&dgram(1, ztp(2.0), false, &b), 0.08);
    assert!(
        matches!(r.event, SlaveEvent::Applied { seq: 1, .. }),
        "{r:?}"
    );
    assert_eq!(s.counters().sessions, 2);
    assert_eq!(decode_ack(&r.reply.unwrap(), &b.ack).unwrap().last_seq, 1);
    let r = s.receive(&dgram(3, ztp(9.0), false, &a), 0.12);
    assert_eq!(
        r.event,
        SlaveEvent::Dropped(DropReason::BadTag),
        "the old session is over"
    );
    assert_eq!(s.target(Dof::ZT), 2.0);
    let wrong = LinkKey::from_bytes(&[4; 32]).unwrap();
    let r = s.receive(&encode_hello(&[5; NONCE_LEN], &wrong), 0.13);
    assert_eq!(r.event, SlaveEvent::Dropped(DropReason::BadTag));
    assert!(r.reply.is_none(), "nothing is answered to a stranger");
    let r = s.receive(&encode_hello(&[5; NONCE_LEN], &LinkKey::insecure()), 0.13);
    assert_eq!(r.event, SlaveEvent::Dropped(DropReason::Insecure));
    // Foreign datagrams keep nothing alive: the hold still engages.
    assert!(s.poll(0.3));
}

proptest::proptest! {
    #[test]
    fn arbitrary_datagrams_never_panic_nor_move_unless_applied(
        input in proptest::collection::vec(
            (proptest::collection::vec(proptest::prelude::any::<u8>(), 0..44), 0u32..40, 0u8..5),
            1..60,
        ),
    ) {
        let open = LinkKey::insecure();
        let mut s = SlaveLink::new(config(None));
        let keys = handshake(&mut s, &open, 1, 0.0);
        let mut t = 0.0;
        let mut last = 0;
        for (bytes, seq, kind) in input {
            t += 0.02;
            let d = match kind {
                0 => bytes,
                1 => dgram(seq, grasp5(), false, &keys).to_vec(),
                2 => dgram(seq, ztp(f32::from(bytes.first().copied().unwrap_or(0))), seq % 3 == 0, &keys).to_vec(),
                3 => encode_hello(&[seq as u8; NONCE_LEN], &open).to_vec(),
                _ => dgram(seq, TaskCommand::new(SlaveState::Standby), false, &keys).to_vec(),
            };
            let before = (s.state(), s.targets());
            let r = s.receive(&d, t);
            match r.event {
                SlaveEvent::Applied { seq, .. }
                | SlaveEvent::JointApplied { seq }
                | SlaveEvent::Control { seq, .. } => {
                    proptest::prop_assert!(seq > last);
                    last = seq;
                }
                SlaveEvent::Held { seq } | SlaveEvent::Refused { seq, .. } | SlaveEvent::Deferred { seq } => {
                    proptest::prop_assert!(seq > last);
                    last = seq;
                    proptest::prop_assert_eq!(before, (s.state(), s.targets()));
                }
                SlaveEvent::Dropped(_) | SlaveEvent::Handshake { .. } => {
                    proptest::prop_assert_eq!(before, (s.state(), s.targets()));
                    proptest::prop_assert!(!r.fresh());
                }
            }
            s.poll(t + 0.01);
        }
    }
}

/// SplitMix64, for the mutants (seeded: the same million every run).
struct Mix(u64);

impl Mix {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
}

/// A million corrupted and random datagrams per mode (keyed, `--insecure`; an idle slave and
/// one in a session): none is taken in. Half are genuine commands and hellos with 1 to 8
/// flipped bits, half random bytes behind a valid header (so that they reach the tag check).
#[test]
fn no_mutant_of_a_million_is_accepted_in_any_mode() {
    const N: u64 = 1_000_000;
    for keyed in [true, false] {
        let pairing = if keyed { key() } else { LinkKey::insecure() };
        let key = keyed.then(|| pairing.clone());
        let mut idle = SlaveLink::new(config(key.clone()));
        let mut busy = SlaveLink::new(config(key));
        let keys = handshake(&mut busy, &pairing, 1, 0.0);
        busy.receive(&dgram(1, grasp5(), false, &keys), 0.0);
        let genuine = [
            dgram(2, ztp(4.0), true, &keys),
            dgram(2, TaskCommand::new(SlaveState::Standby), false, &keys),
            encode_hello(&[9; NONCE_LEN], &pairing),
        ];
        let headers = [genuine[0][0], genuine[1][0], genuine[2][0]];
        let mut rng = Mix(if keyed { 1 } else { 2 });
        let mut accepted = 0u64;
        for i in 0..N {
            let mut m = if i % 2 == 0 {
                let mut m = genuine[(i / 2 % 3) as usize].to_vec();
                for _ in 0..=(rng.next() % 8) {
                    let bit = rng.next() as usize % (m.len() * 8);
                    m[bit / 8] ^= 1 << (bit % 8);
                }
                m
            } else {
                let len = [COMMAND_LEN, HELLO_LEN][(rng.next() % 2) as usize];
                (0..len).map(|_| rng.next() as u8).collect()
            };
            if i % 2 == 1 {
                m[0] = headers[(rng.next() % 3) as usize];
            }
            if m.iter()
                .zip(genuine[(i / 2 % 3) as usize].iter())
                .all(|(a, b)| a == b)
            {
                continue; // the flips cancelled out: not a mutant
            }
            let t = 0.001;
            for s in [&mut idle, &mut busy] {
                let r = s.receive(&m, t);
                if r.fresh() || matches!(r.event, SlaveEvent::Handshake { .. }) {
                    accepted += 1;
                }
            }
        }
        let mode = if keyed { "keyed" } else { "--insecure" };
        println!(
            "{mode}: {accepted} of {} mutants taken in (2 slaves × {N})",
            2 * N
        );
        assert_eq!(accepted, 0, "{mode}");
        assert_eq!(busy.state(), SlaveState::Grasp(FingerMode::Five));
        assert_eq!((idle.counters().sessions, idle.counters().hellos), (0, 0));
    }
}

#[path = "slave_link_joint_tests.rs"]
mod joint;

#[path = "slave_link_control_tests.rs"]
mod control;
