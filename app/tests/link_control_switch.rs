#![allow(clippy::unwrap_used, clippy::expect_used)]
//! The window's switch of control reaching a remote slave over real UDP loopback: the trainer
//! (the master side) drives `taskman slave` as a real process and switches task → joint →
//! task in one session; each switch is a control request the slave acknowledges, the window
//! says "switching" until the slave's ack reports the new control, and no frame of a control
//! reaches the slave before it switched. A control request under a wrong key does nothing.
//! On the built-in hand and the Allegro (the slave's hand).

mod common;

use std::time::Instant;

use tasklib::link::LinkKey;
use tasklib::link::control_frame::{ControlDatagram, encode_control};
use taskman::master_side::SlaveControl;
use taskman::trainer::{Trainer, TrainerConfig};
use workcell::Control;

/// Steps the trainer until the remote slave reports `control` (acks arrive in real time; the
/// guard only fails the test).
fn until_reported(tr: &mut Trainer, control: Control) {
    let start = Instant::now();
    while tr.remote_control() != Some(SlaveControl::Reported(control)) {
        assert!(
            start.elapsed() < common::GUARD,
            "the slave never reported {control}: {:?}",
            tr.remote_control()
        );
        tr.step(0.04).unwrap();
        std::thread::yield_now();
    }
    println!(
        "{control} reported after {:.1} ms",
        start.elapsed().as_secs_f64() * 1e3
    );
}

#[test]
fn the_window_switches_a_remote_slave_twice_and_a_forged_request_does_nothing() {
    for hand in common::hands() {
        let (slave, addr) =
            common::slave(&["--hand", &hand, "--output", "sim", "--duration", "300"]);
        let mut tr = Trainer::new(TrainerConfig::default()).unwrap();
        let key = common::config_home().join("taskman/link.key");
        tr.set_link_key(Some(LinkKey::load(key).unwrap()));
        tr.set_remote(Some(addr.parse().unwrap())).unwrap();
        assert_eq!(
            tr.remote_control(),
            Some(SlaveControl::Switching(Control::Task)),
            "{hand}: connecting asks the slave for the window's control"
        );
        until_reported(&mut tr, Control::Task);
        let mut switches = 0;
        for control in [Control::Joint, Control::Task] {
            tr.set_control(control);
            assert_eq!(
                tr.remote_control(),
                Some(SlaveControl::Switching(control)),
                "{hand}: not assumed before the slave's ack"
            );
            assert_eq!(
                tr.remote_control().unwrap().to_string(),
                format!("switching to {}…", control.label())
            );
            until_reported(&mut tr, control);
            switches += 1;
            // The slave's own status says the same; frames of the new control flow: the
            // slave acks them (it answers no frame of the other control) and applies them.
            let applied_before = slave
                .until(|v| v["event"] == "status" && v["control"] == control.to_string())
                .pop()
                .unwrap()["applied"]
                .as_u64()
                .unwrap();
            let (start, acks) = (Instant::now(), tr.link_stats().acks);
            while tr.link_stats().acks < acks + 20 {
                assert!(
                    start.elapsed() < common::GUARD,
                    "{hand}: the slave stopped acking"
                );
                tr.step(0.04).unwrap();
                std::thread::yield_now();
            }
            let s = slave
                .until(|v| {
                    v["event"] == "status" && v["applied"].as_u64().unwrap() > applied_before
                })
                .pop()
                .unwrap();
            assert_eq!(s["control"], control.to_string(), "{hand}: {s}");
            assert_eq!(s["control_switches"], switches, "{hand}: {s}");
            assert!(
                s["rejected"].get("wrong_control").is_none(),
                "{hand}: no frame of a control before the slave switched to it: {s}"
            );
        }
        // A request tagged with a key that is not the session's: dropped, nothing switched.
        let forged = encode_control(
            &ControlDatagram {
                seq: u32::MAX - 1,
                resume: true,
                joint: true,
            },
            &LinkKey::from_bytes(&[3; 32]).unwrap(),
        );
        let sock = std::net::UdpSocket::bind("127.0.0.1:0").unwrap();
        sock.send_to(&forged, &addr).unwrap();
        let s = slave
            .until(|v| v["event"] == "status" && v["rejected"].get("bad_tag").is_some())
            .pop()
            .unwrap();
        assert_eq!(s["control"], "task", "{hand}: {s}");
        assert_eq!(s["control_switches"], 2, "{hand}: {s}");
        assert_eq!(
            tr.remote_control(),
            Some(SlaveControl::Reported(Control::Task))
        );
    }
}
