#![allow(clippy::unwrap_used, clippy::expect_used)]
//! The trainer as master to a remote slave process (`taskman slave` on loopback, as beside a
//! real hand): its commands cross the UDP link, the master's sync follows the remote slave's
//! acks, the local hand mirrors the same commands, and the output switches back to local at
//! run time.

mod common;

use taskman::trainer::{Trainer, TrainerConfig};

/// A trainer keyed like the slaves of this test binary (their default key file, which the
/// first slave made).
fn trainer() -> Trainer {
    let mut tr = Trainer::new(TrainerConfig::default()).unwrap();
    let key = common::config_home().join("taskman/link.key");
    tr.set_link_key(Some(tasklib::link::LinkKey::load(key).unwrap()));
    tr
}

#[test]
fn the_trainer_drives_a_remote_slave_and_mirrors_it_locally() {
    let (slave, addr) =
        common::slave(&["--output", "sim", "--idle-exit", "1.0", "--duration", "120"]);
    let mut tr = trainer();
    tr.set_remote(Some(addr.parse().unwrap())).unwrap();
    let mut grasped_locally = false;
    // The demo session to past its first grasp and manipulations (simulated time).
    for _ in 0..(25.0 / 0.04) as usize {
        tr.step(0.04).unwrap();
        grasped_locally |= matches!(
            tr.slave_state(),
            tasklib::state::SlaveState::Grasp(_) | tasklib::state::SlaveState::Manipulate { .. }
        );
    }
    let stats = tr.link_stats();
    println!("link: {stats:?}");
    assert!(stats.sent > 500, "{stats:?}");
    assert!(stats.acks > 0, "the remote slave answers: {stats:?}");
    assert!(
        grasped_locally,
        "the local mirror follows the same commands"
    );
    // Back to the local hand only: the remote slave goes idle and exits.
    tr.set_remote(None).unwrap();
    assert!(tr.remote().is_none());
    tr.step(0.04).unwrap();
    let exit = slave.event("exit");
    println!("slave: {exit}");
    let states = common::states(&exit);
    assert!(states.contains(&"GRASP3"), "{states:?}");
    assert!(states.iter().any(|s| s.starts_with("3:")), "{states:?}");
}

#[test]
fn with_nothing_listening_the_trainer_says_no_slave_and_lost_when_it_dies() {
    // A port nobody listens on.
    let free = std::net::UdpSocket::bind("127.0.0.1:0").unwrap();
    let addr = free.local_addr().unwrap();
    drop(free);
    let mut tr = Trainer::new(TrainerConfig::default()).unwrap();
    tr.set_link_key(None);
    tr.set_remote(Some(addr)).unwrap();
    for _ in 0..50 {
        tr.step(0.04).unwrap();
    }
    assert_eq!(
        tr.sync(),
        tasklib::master::SyncStatus::NoSlave,
        "{}",
        tr.sync()
    );
    assert_eq!(tr.sync().to_string(), "no slave");
    // A slave that answers, then is killed: lost.
    let (mut slave, addr) = common::slave(&["--output", "sim", "--duration", "120"]);
    let key = common::config_home().join("taskman/link.key");
    tr.set_link_key(Some(tasklib::link::LinkKey::load(key).unwrap()));
    tr.set_remote(Some(addr.parse().unwrap())).unwrap();
    let mut answered = false;
    for _ in 0..2000 {
        tr.step(0.04).unwrap();
        if tr.sync().is_answering() {
            answered = true;
            break;
        }
        // Acks come back in real time; give them a moment without sleeping blind.
        std::thread::yield_now();
    }
    assert!(answered, "{}", tr.sync());
    slave.child.kill().unwrap();
    slave.child.wait().unwrap();
    for _ in 0..10 {
        tr.step(0.04).unwrap();
    }
    assert!(
        matches!(tr.sync(), tasklib::master::SyncStatus::Lost { .. }),
        "{}",
        tr.sync()
    );
}
