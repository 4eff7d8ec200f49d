#![allow(clippy::unwrap_used, clippy::expect_used)] // test code: a panic is a failure report
//! `taskman master --control joint` and `taskman slave --control joint` as separate processes
//! on loopback UDP: the glove's joint angles cross the link in joint frames and the slave's
//! hand closes on the box, holds it and opens; a slave of the other control drops every joint
//! frame as `wrong_control` and the master reports that no slave answered.

mod common;

use common::Proc;
use handyman::glove::csv::write_csv;
use handyman::poses::{grasp_pose, open_hand};
use handyman::{GloveSample, Sensor};
use tasklib::gesture::GraspKind;

/// Open 0.5 s, close over 0.3 s into a squeeze, hold 2.5 s, open over 0.5 s, open 0.5 s.
fn trace() -> Vec<GloveSample> {
    let open = open_hand();
    let mut closed = grasp_pose(GraspKind::Five);
    for s in [
        Sensor::ThumbMcp,
        Sensor::ThumbIp,
        Sensor::IndexMcp,
        Sensor::IndexPip,
        Sensor::MiddleMcp,
        Sensor::MiddlePip,
    ] {
        closed[s.index()] += 0.45;
    }
    let blend = |a: &[f32; 22], b: &[f32; 22], k: f32| -> [f32; 22] {
        std::array::from_fn(|i| a[i] + (b[i] - a[i]) * k)
    };
    let mut poses = vec![open; 50];
    poses.extend((0..=30).map(|i| blend(&open, &closed, i as f32 / 30.0)));
    poses.extend(std::iter::repeat_n(closed, 250));
    poses.extend((0..=50).map(|i| blend(&closed, &open, i as f32 / 50.0)));
    poses.extend(std::iter::repeat_n(open, 50));
    poses
        .into_iter()
        .enumerate()
        .map(|(i, values)| GloveSample {
            t: i as f64 * 0.01,
            values,
        })
        .collect()
}

#[test]
fn joint_frames_drive_a_joint_space_slave_and_a_task_slave_refuses_them() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("squeeze.csv");
    write_csv(&path, &trace(), None).unwrap();
    let input = path.to_str().unwrap();
    let recorded = dir.path().join("joint.mcap");
    let (slave, addr) = common::slave(&[
        "--control",
        "joint",
        "--idle-exit",
        "1.0",
        "--duration",
        "60",
    ]);
    let mut master = Proc::spawn(&[
        "master",
        "--connect",
        &addr,
        "--input",
        input,
        "--control",
        "joint",
        "--json-status",
        "--record",
        recorded.to_str().unwrap(),
    ]);
    let done = master.until(|v| v["event"] == "done");
    master.wait_ok();
    let done = done.last().unwrap();
    let lines = slave.until(|v| v["event"] == "exit");
    let exit = lines.last().unwrap();
    println!("master: {done}\nslave: {exit}");
    assert_eq!(exit["control"], "joint");
    assert_eq!(exit["phase"], "joint-space", "{exit}");
    assert_eq!(exit["rejected"], serde_json::json!({}), "{exit}");
    assert!(exit["applied"].as_u64().unwrap() > 100, "{exit}");
    assert_eq!(done["sync"], true, "{done}");
    let held = lines
        .iter()
        .filter(|v| v["object"]["held"] == true && v["object"]["on_support"] == false)
        .count();
    assert!(
        held >= 1,
        "a status line in the hold saw the box held: {lines:?}"
    );
    assert_eq!(
        exit["object"]["held"], false,
        "the opened glove let go: {exit}"
    );
    // The master's recording keeps the glove it sent in joint frames, sample for sample.
    let r = recording::Reader::open(&recorded).unwrap();
    let glove: Vec<(u64, recording::GloveMsg)> = r.decode(recording::Topic::Glove).unwrap();
    let sent = trace();
    assert_eq!(glove.len(), sent.len(), "every sample of the trace");
    for ((_, m), s) in glove.iter().zip(&sent) {
        assert!((m.t - s.t).abs() < 1e-9);
        assert_eq!(m.calibrated, s.values.to_vec());
    }
    assert!(
        r.count(recording::Topic::Wire) > 100,
        "and the joint frames"
    );

    // A task-space slave drops joint frames, counted; the master gets no ack.
    let (slave, addr) = common::slave(&["--duration", "4"]);
    let mut master = Proc::spawn_capturing(&[
        "master",
        "--connect",
        &addr,
        "--input",
        input,
        "--control",
        "joint",
        "--duration",
        "1.5",
        "--json-status",
    ]);
    let (status, stderr) = master.wait_stderr();
    assert!(!status.success(), "{stderr}");
    let exit = slave.event("exit");
    println!("task slave: {exit}\nmaster: {stderr}");
    assert!(
        exit["rejected"]["wrong_control"].as_u64().unwrap() > 10,
        "{exit}"
    );
    assert_eq!(exit["applied"], 0, "{exit}");
}
