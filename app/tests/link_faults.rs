#![allow(clippy::unwrap_used, clippy::expect_used)] // test code: a panic is a failure report
//! The link processes under faults and with real-hand outputs: `--output udp-joints` against
//! `taskman hand-emulator` (keyed link), the emulator going away, the master going away
//! mid-grasp (fail-safe hold, no release), and a master with the wrong key. Readiness comes
//! from the `listening` lines; timeouts are failure guards only.

mod common;

use common::Proc;
use serde_json::Value;

fn key_file(dir: &tempfile::TempDir, name: &str, byte: u8) -> String {
    let p = dir.path().join(name);
    let hex: String = (0..32).map(|i| format!("{:02x}", byte ^ i)).collect();
    std::fs::write(&p, format!("# test key\n{hex}\n")).unwrap();
    p.display().to_string()
}

const SHORT: &str = "FORM3,GRASP3,3:YTP*0.5,FORM3,STANDBY";

fn master(addr: &str, script: &str, extra: &[&str]) -> Proc {
    Proc::spawn(&master_args(addr, script, extra))
}

use common::master_args;

#[test]
fn udp_joints_output_drives_the_hand_emulator_and_reports_its_loss() {
    let dir = tempfile::tempdir().unwrap();
    let key = key_file(&dir, "pair.key", 0x5a);
    let mut emulator = Proc::spawn(&["hand-emulator", "--udp", "127.0.0.1:0", "--object", "box"]);
    let hand = emulator.listening();
    let output = format!("udp-joints:{hand}");
    let (slave, addr) = common::slave(&["--output", &output, "--key", &key, "--duration", "120"]);
    let mut m = master(&addr, SHORT, &["--key", &key]);
    let done = m.until(|v| v["event"] == "done").pop().unwrap();
    m.wait_ok();
    assert_eq!(done["sync"], true, "{done}");
    // All confirmed but perhaps the first few, sent before the hand first answered (the
    // slave takes no command while its output is not connected).
    let (sent, confirmed) = (
        done["link"]["sent"].as_u64().unwrap(),
        done["link"]["confirmed"].as_u64().unwrap(),
    );
    assert!(confirmed + 5 >= sent, "{done}");
    // The slave ran the session through the stream: grasped (contact from the state stream),
    // output healthy.
    let lines = slave.until(|v| v["state"] == "STANDBY" && v["applied"].as_u64() > Some(100));
    let phases: Vec<&str> = lines.iter().filter_map(|v| v["phase"].as_str()).collect();
    assert!(phases.contains(&"hold"), "phases {phases:?}");
    let last = lines.last().unwrap();
    assert_eq!(last["output"], "udp-joints");
    assert_eq!(last["output_health"]["connected"], true, "{last}");
    assert_eq!(last["output_health"]["losses"], 0, "{last}");
    assert_eq!(last["adapter_errors"], 0, "{last}");
    assert!(
        last["output_health"]["received"].as_u64().unwrap() > 200,
        "{last}"
    );
    // The emulated hand moved its box.
    let status = emulator.until(|v| v["event"] == "status" && v["applied"].as_u64() > Some(500));
    let first = status
        .iter()
        .find_map(|v| v["object_mm"].as_array().cloned())
        .unwrap();
    let now = status.last().unwrap()["object_mm"]
        .as_array()
        .unwrap()
        .clone();
    let moved: f64 = first
        .iter()
        .zip(&now)
        .map(|(a, b)| (a.as_f64().unwrap() - b.as_f64().unwrap()).powi(2))
        .sum::<f64>()
        .sqrt();
    assert!(moved > 1.0, "the emulated box moved {moved:.2} mm");
    assert_eq!(status.last().unwrap()["dropped"], 0);

    // Pull the hand's plug: the slave reports the loss (and keeps running, holding).
    emulator.child.kill().unwrap();
    emulator.child.wait().unwrap();
    let lost = slave
        .until(|v| v["output_health"]["connected"] == false)
        .pop()
        .unwrap();
    assert!(
        lost["output_health"]["losses"].as_u64().unwrap() >= 1,
        "{lost}"
    );
    let err = lost["output_health"]["last_error"].as_str().unwrap();
    assert!(err.contains("connection lost"), "{err}");
    assert!(lost["adapter_errors"].as_u64().unwrap() >= 1, "{lost}");
    // The link holds while the hand is gone (the master would see HOLD in the heartbeat).
    let held = slave.until(|v| v["hold"] == true).pop().unwrap();
    assert_eq!(held["output_health"]["connected"], false, "{held}");
}

#[test]
fn a_vanished_master_leaves_the_slave_holding_its_grasp() {
    let slave = Proc::spawn(&[
        "slave",
        "--listen",
        "127.0.0.1:0",
        "--json-status",
        "--idle-exit",
        "1.5",
        "--duration",
        "120",
    ]);
    let addr = slave.listening();
    // The master stops (as if unplugged) while the box is held, before any release.
    let mut m = master(
        &addr,
        "FORM3,GRASP3,3:YTP*0.5,3:ZTN*0.5,FORM3,STANDBY",
        &["--duration", "5.5"],
    );
    m.until(|v| v["event"] == "done");
    m.wait_ok();
    let exit = slave.until(|v| v["event"] == "exit").pop().unwrap();
    println!("{exit}");
    assert_eq!(exit["hold"], true, "{exit}");
    assert_eq!(exit["holds"], 1, "{exit}");
    let state = exit["state"].as_str().unwrap();
    assert!(
        state.starts_with("GRASP3") || state.starts_with("3:"),
        "{state}"
    );
    assert_eq!(exit["object"]["dropped"], false, "{exit}");
    assert_eq!(exit["in_contact"], 3, "still gripping: {exit}");
}

#[test]
fn a_master_with_the_wrong_key_moves_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let good = key_file(&dir, "good.key", 0x11);
    let bad = key_file(&dir, "bad.key", 0x22);
    let slave = Proc::spawn(&[
        "slave",
        "--listen",
        "127.0.0.1:0",
        "--json-status",
        "--key",
        &good,
        "--duration",
        "120",
    ]);
    let addr = slave.listening();
    let mut m = master(&addr, SHORT, &["--key", &bad, "--duration", "4"]);
    let done = m.until(|v| v["event"] == "done").pop().unwrap();
    // No ack ever verified: the master says so and fails.
    let status = m.child.wait().unwrap();
    assert!(!status.success(), "{status}");
    assert_eq!(done["link"]["acks"], 0, "{done}");
    assert_eq!(done["slave"], "no slave", "{done}");
    assert_eq!(done["sync"], false, "{done}");
    // Its hellos (one per 0.2 s) fail authentication; nothing else reaches the slave.
    let s = slave
        .until(|v| v["rejected"]["bad_tag"].as_u64() > Some(10))
        .pop()
        .unwrap();
    assert_eq!(s["sessions"], 0, "{s}");
    assert_eq!(s["applied"], 0, "{s}");
    assert_eq!(s["state"], "STANDBY", "{s}");
    assert_eq!(s["peer"], Value::Null, "{s}");
}

/// Whether a slave status line shows a 3-finger grasp (held still or being manipulated).
fn grasping(v: &Value) -> bool {
    v["state"]
        .as_str()
        .is_some_and(|s| s.starts_with("GRASP3") || s.starts_with("3:"))
}

/// A UDP port on loopback that nothing listens on (bound, then let go).
fn silent_addr() -> String {
    let s = std::net::UdpSocket::bind("127.0.0.1:0").unwrap();
    s.local_addr().unwrap().to_string()
}

#[test]
fn a_master_with_no_slave_says_so_and_fails() {
    let addr = silent_addr();
    let mut m = Proc::spawn_capturing(&master_args(
        &addr,
        "FORM3,GRASP3,3:XTP,FORM3,STANDBY",
        &["--duration", "2"],
    ));
    let lines = m.until(|v| v["event"] == "done");
    let (status, stderr) = m.wait_stderr();
    println!("exit {status}; {stderr}");
    assert!(!status.success(), "{status}");
    assert!(stderr.contains("no slave answered at"), "{stderr}");
    // Never "in sync": every status line says there is no slave.
    for v in &lines {
        assert_eq!(v["slave"], "no slave", "{v}");
        assert_eq!(v["sync"], false, "{v}");
    }
}

#[test]
fn a_master_whose_slave_dies_says_lost_and_fails() {
    let (mut slave, addr) = common::slave(&["--duration", "120"]);
    let mut m = Proc::spawn_capturing(&master_args(
        &addr,
        "FORM3,GRASP3,3:YTP*0.5,3:ZTN*0.5,FORM3,STANDBY",
        &["--duration", "6"],
    ));
    let answered = m.until(|v| v["slave"] == "in sync").pop().unwrap();
    assert_eq!(answered["sync"], true, "{answered}");
    slave.child.kill().unwrap();
    slave.child.wait().unwrap();
    let lost = m.until(|v| v["slave"] == "lost").pop().unwrap();
    assert_eq!(lost["sync"], false, "{lost}");
    let done = m.until(|v| v["event"] == "done").pop().unwrap();
    let (status, stderr) = m.wait_stderr();
    println!("{done}\nexit {status}; {stderr}");
    assert_eq!(done["slave"], "lost", "{done}");
    assert!(!status.success(), "{status}");
    assert!(stderr.contains("stopped answering"), "{stderr}");
}

#[test]
fn a_restarted_master_leaves_the_held_object_held_until_its_operator_releases() {
    let (slave, addr) = common::slave(&["--duration", "120"]);
    // The first master grasps and goes away mid-grasp.
    let mut first = master(&addr, "FORM3,GRASP3,3:YTP*0.5", &["--duration", "4"]);
    first.until(|v| v["event"] == "done");
    first.wait_ok();
    let held = slave
        .until(|v| grasping(v) && v["object"]["held"] == true)
        .pop()
        .unwrap();
    let applied = held["applied"].as_u64().unwrap();
    // A second master starts (its operator at rest, then not releasing): the slave keeps
    // holding — what the new master sends is no release.
    let mut second = master(&addr, "3:XTP*0.5", &["--duration", "3"]);
    second.until(|v| v["event"] == "done");
    second.wait_ok();
    let still = slave
        .until(|v| v["applied"].as_u64().is_some_and(|a| a > applied + 40))
        .pop()
        .unwrap();
    assert!(grasping(&still), "{still}");
    assert_eq!(still["object"]["held"], true, "{still}");
    assert_eq!(still["object"]["dropped"], false, "{still}");
    // A third master's operator releases explicitly: now it opens.
    let mut third = master(&addr, "FORM3,STANDBY", &["--duration", "4"]);
    third.until(|v| v["event"] == "done");
    third.wait_ok();
    let open = slave
        .until(|v| v["state"] == "STANDBY" && v["object"]["on_support"] == true)
        .pop()
        .unwrap();
    assert_eq!(open["object"]["dropped"], false, "{open}");
}
