#![allow(clippy::unwrap_used, clippy::expect_used)]
//! The trainer as master to a remote slave process (`taskman slave` on loopback, as beside a
//! real hand): its commands cross the UDP link, the master's sync follows the remote slave's
//! acks, the local hand mirrors the same commands, and the output switches back to local at
//! run time.

mod common;

use taskman::trainer::{Trainer, TrainerConfig};

#[test]
fn the_trainer_drives_a_remote_slave_and_mirrors_it_locally() {
    let (slave, addr) =
        common::slave(&["--output", "sim", "--idle-exit", "1.0", "--duration", "120"]);
    let mut tr = Trainer::new(TrainerConfig::default()).unwrap();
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
    let stats = tr.remote().unwrap().stats();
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
