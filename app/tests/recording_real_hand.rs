//! A real hand's recording: `taskman slave --output udp-joints:… --record` with a test-side
//! UDP peer standing in for the hand's controller (it answers commands with joint states of
//! its own making). The recording holds exactly the states the hand reported — none before
//! its first, none made up while it is silent, its own again when it answers again — the
//! targets sent, and no object: its metadata says why. On the built-in hand and the Allegro.

#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use std::net::UdpSocket;

use hand_io::udp_joints::wire::{self, Frame, Kind};
use recording::{JointStateMsg, Reader, Topic};

/// The contact-sensing links the slave's udp-joints output expects in a state report.
fn contact_links(hand: &str) -> usize {
    let model = engine::builtin::load_hand(hand, &Default::default()).unwrap();
    engine::Sim::new(&model, &engine::SimConfig::default())
        .unwrap()
        .link_contacts()
        .len()
}

/// The state the peer reports in its `k`-th answer (from 1): positions its own (inside any
/// joint's limits near 0), the answer's number as every velocity, a fixed effort.
fn reported(k: u32, joints: usize) -> Vec<[f32; 3]> {
    (0..joints)
        .map(|j| [1e-3 * (j as f32 + 1.0), k as f32, 0.25])
        .collect()
}

/// The hand's controller: takes `n` commands, answering each with [`reported`] when
/// `answer` (numbering its answers from `*answers + 1`). Returns the joint count.
fn serve(sock: &UdpSocket, n: usize, answer: bool, answers: &mut u32, contacts: usize) -> usize {
    let mut buf = [0u8; 4096];
    let mut joints = 0;
    for _ in 0..n {
        let (len, from) = sock
            .recv_from(&mut buf)
            .expect("a command within the guard");
        let cmd = wire::decode(&buf[..len]).unwrap();
        assert_eq!(cmd.kind, Kind::Command);
        joints = cmd.joints.len();
        if answer {
            *answers += 1;
            let state = Frame {
                kind: Kind::State,
                seq: *answers,
                ack: cmd.seq,
                flags: 0,
                joints: reported(*answers, joints),
                contacts: vec![-1.0; contacts],
            };
            let mut out = Vec::new();
            wire::encode(&state, &mut out).unwrap();
            sock.send_to(&out, from).unwrap();
        }
    }
    joints
}

#[test]
fn a_real_hand_recording_holds_the_states_it_reported_and_no_object() {
    let dir = tempfile::tempdir().unwrap();
    for hand in common::hands() {
        let contacts = contact_links(&hand);
        let peer = UdpSocket::bind("127.0.0.1:0").unwrap();
        peer.set_read_timeout(Some(common::GUARD)).unwrap();
        let output = format!("udp-joints:{}", peer.local_addr().unwrap());
        let file = dir.path().join("real.mcap");
        let (mut slave, _) = common::slave(&[
            "--hand",
            &hand,
            "--output",
            &output,
            "--duration",
            "300",
            "--record",
            file.to_str().unwrap(),
        ]);
        // Silent, answering, silent long past the output's 50 ms timeout (60 commands are
        // 0.5 s at least, the slave catching up at most 10 cycles), answering again, and
        // silent again while the answers' recording is flushed (every 250 ms).
        let mut answers = 0;
        let joints = serve(&peer, 20, false, &mut answers, contacts);
        serve(&peer, 40, true, &mut answers, contacts);
        let first_stretch = answers;
        serve(&peer, 60, false, &mut answers, contacts);
        serve(&peer, 40, true, &mut answers, contacts);
        serve(&peer, 60, false, &mut answers, contacts);
        slave.child.kill().unwrap(); // the recording is read up to its last flush
        slave.child.wait().unwrap();

        let r = Reader::open(&file).unwrap();
        let topics: Vec<&str> = r.channels().iter().map(String::as_str).collect();
        for absent in ["/object", "/tf", "/object/scene", "/glove"] {
            assert!(!topics.contains(&absent), "{hand}: {absent} in {topics:?}");
        }
        let meta = r.metadata();
        assert!(
            meta["object"].starts_with("none: a real hand's object is not measured"),
            "{hand}: {meta:?}"
        );
        assert!(
            meta["joint_states"].contains("real hand's driver"),
            "{hand}"
        );
        assert_eq!(meta["output"], output);
        let states: Vec<(u64, JointStateMsg)> = r.decode(Topic::JointStates).unwrap();
        let targets: Vec<(u64, JointStateMsg)> = r.decode(Topic::JointTargets).unwrap();
        assert!(
            targets.len() >= 200,
            "{hand}: {} target cycles",
            targets.len()
        );
        assert_eq!(targets[0].1.name.len(), joints, "{hand}");
        // Every recorded state is one the hand sent: positions, its answer's number, effort.
        let seen: Vec<u32> = states
            .iter()
            .map(|(_, s)| {
                let k = s.velocity[0] as u32;
                assert!((1..=answers).contains(&k), "{hand}: answer {k}");
                let sent = reported(k, joints);
                assert_eq!(s.name.len(), joints, "{hand}");
                for (j, v) in sent.iter().enumerate() {
                    assert_eq!(
                        [s.position[j], s.velocity[j], s.effort[j]],
                        *v,
                        "{hand}: joint {j}"
                    );
                }
                k
            })
            .collect();
        assert_eq!(seen[0], 1, "{hand}: nothing before the hand's first report");
        assert!(seen.windows(2).all(|w| w[0] <= w[1]), "{hand}");
        for stretch in [first_stretch, answers] {
            assert!(
                seen.contains(&(stretch - 1)),
                "{hand}: the reports up to answer {stretch} were recorded"
            );
        }
        assert!(
            seen.contains(&(first_stretch + 1)),
            "{hand}: the reports resume"
        );
        // While the hand was silent past the timeout, no state was recorded: its last report
        // of the first stretch is seen for at most its freshness (50 ms: 5 cycles, and at
        // most 10 the slave runs back to back catching up), then the cycles run with targets
        // only until the hand answers again.
        let t_of = |k: u32| {
            states
                .iter()
                .find(|(_, s)| s.velocity[0] as u32 == k)
                .unwrap()
                .0
        };
        let (gap_from, gap_to) = (t_of(first_stretch), t_of(first_stretch + 1));
        let stale = seen.iter().filter(|&&k| k == first_stretch).count();
        let silent_cycles = targets
            .iter()
            .filter(|(t, _)| *t > gap_from && *t < gap_to)
            .count();
        assert!(
            stale <= 15 && silent_cycles >= 40,
            "{hand}: the last report recorded {stale} times over {silent_cycles} cycles"
        );
    }
}
