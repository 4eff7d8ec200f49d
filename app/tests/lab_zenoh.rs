#![cfg_attr(not(feature = "zenoh"), allow(missing_docs))]
#![cfg(feature = "zenoh")]
#![allow(clippy::unwrap_used, clippy::expect_used)] // test code: a panic is a failure report
//! `taskman master` and `taskman slave` on the lab's Zenoh network, loopback only
//! (`tcp/127.0.0.1:PORT`, multicast scouting off): one cell in peer mode, four cells through
//! a router in this process, a killed slave, the take-over rule, a wrong key. Readiness
//! comes from each process's lines; the only timeouts are failure guards.

mod common;

use std::time::{Duration, Instant};

use common::{Proc, free_port, router};
use serde_json::Value;
use taskman::cli::session;
use taskman::master_side::InProcess;
use workcell::{Workcell, WorkcellConfig};

/// `taskman slave` of `cell` on the lab network, and its `listening` line.
fn slave(lab: &str, cell: &str, zenoh: &[&str], extra: &[&str]) -> (Proc, Value) {
    let mut args = vec![
        "slave",
        "--transport",
        "zenoh",
        "--lab",
        lab,
        "--cell",
        cell,
        "--json-status",
    ];
    args.extend_from_slice(zenoh);
    args.extend_from_slice(extra);
    let p = Proc::spawn(&args);
    let l = p.next();
    assert_eq!(l["event"], "listening", "{l}");
    (p, l)
}

/// `taskman master` of `cell` performing `script` (synthetic operator, seed 3).
fn master(lab: &str, cell: &str, script: &str, zenoh: &[&str], extra: &[&str]) -> Proc {
    let mut args = vec![
        "master",
        "--transport",
        "zenoh",
        "--lab",
        lab,
        "--cell",
        cell,
        "--input",
        "synthetic:3",
        "--script",
        script,
        "--json-status",
    ];
    args.extend_from_slice(zenoh);
    args.extend_from_slice(extra);
    Proc::spawn_capturing(&args)
}

/// The slave states of the in-process run of `script` (the same operator, simulated time).
fn reference(script: &str) -> Vec<String> {
    let trace = session::session_trace(script, 3, 100.0).unwrap();
    let mut side = InProcess::new(Workcell::new(WorkcellConfig::default()).unwrap());
    session::run_in_process(&trace, &mut side).unwrap().states
}

fn assert_session(done: &Value, exit: &Value, script: &str) {
    assert_eq!(done["sync"], true, "{done}");
    assert_eq!(done["slave"], "in sync", "{done}");
    // Nothing rejected but, on a loaded machine, a fresh command that found the slave in a
    // fail-safe hold (a gap over 100 ms: counted, and the hold is the link doing its job).
    let rejected = exit["rejected"].as_object().unwrap();
    assert!(rejected.keys().all(|k| k == "held"), "{exit}");
    let held = exit["rejected"]["held"].as_u64().unwrap_or(0);
    assert_eq!(
        exit["applied"].as_u64().unwrap() + held,
        done["link"]["sent"].as_u64().unwrap(),
        "{done} {exit}"
    );
    assert_eq!(common::states(exit), reference(script), "{script}");
}

#[test]
fn a_master_and_a_slave_complete_a_session_over_zenoh_in_peer_mode() {
    let ep = format!("tcp/127.0.0.1:{}", free_port());
    let (slave, l) = slave(
        "peer1",
        "c1",
        &["--zenoh-listen", &ep],
        &["--idle-exit", "1.0", "--duration", "300"],
    );
    assert_eq!(l["addr"], "zenoh peer1/c1", "{l}");
    assert_eq!(l["cell"], "c1", "{l}");
    // The hand's joint state as ROS 2 sees it (CDR), heard beside the session.
    let watcher = lab::Lab::open(&lab::LabConfig {
        connect: vec![ep.clone()],
        ..lab::LabConfig::new("peer1")
    })
    .unwrap();
    let joints = lab::Subscription::open(&watcher, "c1/joint_states").unwrap();
    let pose = lab::Subscription::open(&watcher, "c1/object_pose").unwrap();
    let script = session::ACCEPTANCE_SCRIPT;
    let mut m = master(
        "peer1",
        "c1",
        script,
        &["--zenoh-connect", &ep],
        &["--operator", "ann"],
    );
    let done = m.event("done");
    let (status, err) = m.wait_stderr();
    assert!(status.success(), "{status}: {err}");
    let lines = slave.until(|v| v["event"] == "exit");
    let exit = lines.last().unwrap();
    assert_session(&done, exit, script);
    assert_eq!(done["slave_at"], "zenoh peer1/c1", "{done}");
    // The slave named its master while it ran, and none once it left.
    assert!(
        lines.iter().any(|v| v["operator"] == "ann"),
        "the slave names its master: {lines:?}"
    );
    assert_eq!(exit["operator"], Value::Null, "{exit}");

    let guard = Instant::now() + Duration::from_secs(5);
    let (key, cdr) = joints.recv(Some(guard)).expect("a JointState");
    assert_eq!(key, "c1/joint_states");
    check_joint_state(&cdr);
    let (_, cdr) = pose.recv(Some(guard)).expect("a PoseStamped");
    check_pose(&cdr);
}

/// `builtin_interfaces/msg/Time`.
#[derive(serde::Deserialize, Debug)]
struct Time {
    sec: i32,
    nanosec: u32,
}

/// `std_msgs/msg/Header`.
#[derive(serde::Deserialize, Debug)]
struct Header {
    stamp: Time,
    frame_id: String,
}

/// `sensor_msgs/msg/JointState`, decoded by the `cdr` crate (not ours) field by field.
fn check_joint_state(bytes: &[u8]) {
    #[derive(serde::Deserialize, Debug)]
    struct JointState {
        header: Header,
        name: Vec<String>,
        position: Vec<f64>,
        velocity: Vec<f64>,
        effort: Vec<f64>,
    }
    assert_eq!(
        &bytes[..4],
        &[0, 1, 0, 0],
        "little-endian CDR encapsulation"
    );
    let js: JointState = cdr::deserialize(bytes).unwrap();
    let model = engine::builtin::load_hand("builtin:dlr_hit_hand", &Default::default()).unwrap();
    let sim = engine::Sim::new(&model, &engine::SimConfig::default()).unwrap();
    let names: Vec<String> = sim.dof_info().iter().map(|j| j.name.clone()).collect();
    assert_eq!(js.name, names);
    assert_eq!(js.position.len(), names.len());
    assert_eq!(js.velocity.len(), names.len());
    assert_eq!(js.effort.len(), names.len());
    assert!(js.position.iter().all(|p| p.is_finite()), "{js:?}");
    assert_eq!(js.header.frame_id, "builtin:dlr_hit_hand");
    let now = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .unwrap()
        .as_secs_f64();
    let stamp = f64::from(js.header.stamp.sec) + f64::from(js.header.stamp.nanosec) * 1e-9;
    assert!(
        (now - stamp).abs() < 600.0,
        "stamped in unix time: {stamp} vs {now}"
    );
}

/// `geometry_msgs/msg/PoseStamped`, decoded by the `cdr` crate.
fn check_pose(bytes: &[u8]) {
    #[derive(serde::Deserialize, Debug)]
    struct PoseStamped {
        header: Header,
        position: [f64; 3],
        orientation: [f64; 4],
    }
    let p: PoseStamped = cdr::deserialize(bytes).unwrap();
    assert_eq!(p.header.frame_id, "builtin:dlr_hit_hand");
    assert!(
        p.header.stamp.sec > 0 && p.header.stamp.nanosec < 1_000_000_000,
        "{p:?}"
    );
    let norm: f64 = p.orientation.iter().map(|x| x * x).sum::<f64>().sqrt();
    assert!((norm - 1.0).abs() < 1e-4, "a unit quaternion: {p:?}");
    assert!(
        p.position.iter().all(|x| x.is_finite() && x.abs() < 2.0),
        "{p:?}"
    );
}

/// Four cells, each its own script: the states of one never reach another.
const SCRIPTS: [&str; 4] = [
    "FORM3,GRASP3,3:XTP*0.5,FORM3,STANDBY",
    "FORM3,GRASP3,3:YTP*0.5,FORM3,STANDBY",
    "FORM3,GRASP3,3:ZTN*0.5,FORM3,STANDBY",
    "FORM3,GRASP3,3:ZRP*0.5,FORM3,STANDBY",
];

#[test]
fn four_masters_and_four_slaves_through_a_router_each_complete_their_own_session() {
    let (_router, ep) = router("four");
    let z = ["--zenoh-mode", "client", "--zenoh-connect", ep.as_str()];
    let cells = ["c0", "c1", "c2", "c3"];
    let slaves: Vec<Proc> = cells
        .iter()
        .map(|c| slave("four", c, &z, &["--idle-exit", "1.0", "--duration", "300"]).0)
        .collect();
    let mut masters: Vec<Proc> = cells
        .iter()
        .zip(SCRIPTS)
        .map(|(c, s)| master("four", c, s, &z, &["--operator", c]))
        .collect();
    for ((m, s), script) in masters.iter_mut().zip(&slaves).zip(SCRIPTS) {
        let done = m.event("done");
        let (status, err) = m.wait_stderr();
        assert!(status.success(), "{status}: {err}");
        let exit = s.event("exit");
        assert_session(&done, &exit, script);
    }
}

#[test]
fn a_killed_slave_is_lost_to_its_master_within_100_ms_and_the_other_cell_goes_on() {
    let (_router, ep) = router("kill");
    let z = ["--zenoh-mode", "client", "--zenoh-connect", ep.as_str()];
    let (mut a, _) = slave("kill", "a", &z, &["--duration", "300"]);
    let (b, _) = slave(
        "kill",
        "b",
        &z,
        &["--idle-exit", "1.0", "--duration", "300"],
    );
    let script = SCRIPTS[0];
    let ma = master("kill", "a", "session", &z, &[]);
    let mut mb = master("kill", "b", script, &z, &[]);
    // Cell a runs: its master hears its slave in sync.
    ma.until(|v| v["event"] == "status" && v["sync"] == true);
    a.child.kill().unwrap();
    let killed = Instant::now();
    let lost = ma.event("slave_lost");
    let after = killed.elapsed();
    println!("{lost} after {after:?}");
    assert!(after < Duration::from_millis(100), "lost after {after:?}");
    let _ = a.child.wait();
    // Cell b is unaffected.
    let done = mb.event("done");
    let (status, err) = mb.wait_stderr();
    assert!(status.success(), "{status}: {err}");
    assert_session(&done, &b.event("exit"), script);
}

#[test]
fn a_cell_refuses_a_second_master_unless_it_takes_over() {
    let (_router, ep) = router("take");
    let z = ["--zenoh-mode", "client", "--zenoh-connect", ep.as_str()];
    let (s, _) = slave(
        "take",
        "c1",
        &z,
        &["--idle-exit", "1.0", "--duration", "300"],
    );
    let mut ann = master("take", "c1", "session", &z, &["--operator", "ann"]);
    ann.until(|v| v["event"] == "status" && v["sync"] == true);
    // A second master is refused, saying who commands the cell.
    let mut bob = master("take", "c1", SCRIPTS[1], &z, &["--operator", "bob"]);
    let (status, err) = bob.wait_stderr();
    assert!(!status.success());
    assert!(err.contains("already has a master (operator ann)"), "{err}");
    // One that takes over gets the cell; the master it replaced sees it and stops.
    let script = SCRIPTS[1];
    let mut cat = master(
        "take",
        "c1",
        script,
        &z,
        &["--operator", "cat", "--take-over"],
    );
    let over = ann.event("taken_over");
    assert_eq!(over["by"], "cat", "{over}");
    let (status, err) = ann.wait_stderr();
    assert!(!status.success());
    assert!(err.contains("taken over by operator cat"), "{err}");
    let done = cat.event("done");
    let (status, err) = cat.wait_stderr();
    assert!(status.success(), "{status}: {err}");
    assert_eq!(done["sync"], true, "{done}");
    let lines = s.until(|v| v["event"] == "exit");
    let exit = lines.last().unwrap();
    assert!(lines.iter().any(|v| v["operator"] == "cat"), "{lines:?}");
    assert_eq!(exit["sessions"], 2, "ann's session, then cat's: {exit}");
    let states = common::states(exit);
    assert!(
        states.contains(&"3:YTP"),
        "cat's task reached the hand: {states:?}"
    );
}

#[test]
fn a_master_with_the_wrong_key_has_no_effect_on_the_cell() {
    let (_router, ep) = router("key");
    let z = ["--zenoh-mode", "client", "--zenoh-connect", ep.as_str()];
    let dir = tempfile::tempdir().unwrap();
    let other = dir.path().join("other.key");
    let out = common::taskman(&["pair", "--out", other.to_str().unwrap()]);
    assert!(out.status.success());
    let (s, _) = slave("key", "c1", &z, &["--duration", "4"]);
    let mut m = master(
        "key",
        "c1",
        SCRIPTS[0],
        &z,
        &["--key", other.to_str().unwrap(), "--duration", "3"],
    );
    let (status, err) = m.wait_stderr();
    assert!(!status.success());
    assert!(err.contains("no slave answered"), "{err}");
    let exit = s.event("exit");
    assert_eq!(exit["applied"], 0, "{exit}");
    assert_eq!(exit["sessions"], 0, "{exit}");
    assert_eq!(common::states(&exit), vec!["STANDBY"], "{exit}");
    assert!(
        exit["received"].as_u64().unwrap() > 0,
        "the datagrams arrived: {exit}"
    );
}

#[test]
fn the_lab_lists_its_cells_as_json_lines() {
    let (_router, ep) = router("view");
    let z = ["--zenoh-mode", "client", "--zenoh-connect", ep.as_str()];
    let (_s, _) = slave("view", "west", &z, &["--duration", "300"]);
    let view = Proc::spawn(&[
        "lab",
        "--lab",
        "view",
        "--zenoh-mode",
        "client",
        "--zenoh-connect",
        &ep,
        "--json",
        "--duration",
        "60",
    ]);
    let line = view.until(|v| v["cell"] == "west" && v["state"] == "STANDBY");
    let last = line.last().unwrap();
    assert_eq!(last["hand"], "builtin:dlr_hit_hand", "{last}");
    assert_eq!(last["slave_alive"], true, "{last}");
}
