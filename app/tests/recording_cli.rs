//! Session recordings through the real binary: `slave --record` killed with SIGKILL keeps all
//! but its last second; `master --record` finishes a readable file; `scenario --glove F
//! --record R` replays from R into the same tasks and the same recognizer output as F; a
//! file cut short or no MCAP at all gets a clear message.

#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use std::time::{SystemTime, UNIX_EPOCH};

use common::{Proc, taskman};
use recording::{Direction, Reader, StateMsg, Topic, WireFrame};

const SCRIPT: &str = "FORM3,GRASP3,3:XTP,FORM3,STANDBY";

fn unix_ns() -> u64 {
    SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .unwrap()
        .as_nanos() as u64
}

/// Standard output of a run that did not fail on its input (a scenario exits 1 when a task
/// failed, which replays must reproduce too), with its exit code.
fn stdout(out: &std::process::Output) -> String {
    assert!(
        matches!(out.status.code(), Some(0 | 1)),
        "{}\n{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    format!(
        "exit {:?}\n{}",
        out.status.code(),
        String::from_utf8_lossy(&out.stdout)
    )
}

#[test]
fn a_killed_slave_recording_keeps_everything_but_the_last_second() {
    let dir = tempfile::tempdir().unwrap();
    let slave_file = dir.path().join("slave.mcap");
    let master_file = dir.path().join("master.mcap");
    let (mut slave, addr) = common::slave(&[
        "--output",
        "sim",
        "--duration",
        "300",
        "--record",
        slave_file.to_str().unwrap(),
    ]);
    let mut args = common::master_args(&addr, SCRIPT, &["--linger", "0.5"]);
    args.extend(["--record", master_file.to_str().unwrap()]);
    let mut master = Proc::spawn(&args);
    let done = master.event("done");
    master.wait_ok();
    // The slave has taken in everything the master sent (a status line says so), and a
    // status line at least a second later shows its loop still running: the master's last
    // datagram is more than a second old when the slave is killed.
    let sent = done["link"]["sent"].as_u64().unwrap() + done["link"]["hellos"].as_u64().unwrap();
    let all_in = slave
        .until(|v| v["event"] == "status" && v["received"].as_u64() == Some(sent))
        .pop()
        .unwrap();
    let t_in = all_in["t"].as_f64().unwrap();
    slave.until(|v| v["event"] == "status" && v["t"].as_f64().unwrap() >= t_in + 1.0);
    let killed_at = unix_ns();
    slave.child.kill().unwrap(); // SIGKILL: no chance to finish the file
    slave.child.wait().unwrap();

    let r = Reader::open(&slave_file).unwrap();
    let damage = r
        .damage()
        .expect("a killed recorder leaves no summary")
        .to_string();
    assert!(
        damage.contains("slave.mcap") && damage.contains("cut short"),
        "{damage}"
    );
    let last = r.messages().iter().map(|m| m.log_time).max().unwrap();
    assert!(
        last + 1_000_000_000 >= killed_at,
        "the last message is {:.3} s before the kill",
        (killed_at - last) as f64 * 1e-9
    );
    // Every datagram the master sent arrived and was recorded, with its sequence numbers.
    let wire: Vec<(u64, WireFrame)> = r.decode(Topic::Wire).unwrap();
    let received = wire
        .iter()
        .filter(|(_, w)| w.direction == Direction::MasterToSlave)
        .count() as u64;
    assert_eq!(received, sent, "{done}");
    let states: Vec<String> = r
        .decode::<StateMsg>(Topic::SlaveState)
        .unwrap()
        .into_iter()
        .map(|(_, s)| s.state)
        .collect();
    assert!(states.iter().any(|s| s == "GRASP3"), "{states:?}");
    assert!(r.count(Topic::JointStates) > 100);

    // The master finished its file: complete, with its glove samples and cycles.
    let m = Reader::open(&master_file).unwrap();
    assert!(m.damage().is_none(), "{:?}", m.damage());
    assert!(m.count(Topic::Glove) > 100 && m.count(Topic::Cycle) > 10);
    let up = m
        .decode::<WireFrame>(Topic::Wire)
        .unwrap()
        .iter()
        .filter(|(_, w)| w.direction == Direction::SlaveToMaster)
        .count();
    assert!(up > 0, "the master recorded the acks it received");
}

#[test]
fn a_scenario_recording_replays_into_the_same_tasks_and_cycles() {
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("f.mcap");
    let r = dir.path().join("r.mcap");
    let (f_s, r_s) = (f.to_str().unwrap(), r.to_str().unwrap());
    for hand in common::hands() {
        // F: the synthetic operator's session, recorded; R: F replayed and recorded again.
        let first = stdout(&taskman(&[
            "scenario",
            "--hand",
            &hand,
            "--synthetic",
            "4",
            "--script",
            SCRIPT,
            "--record",
            f_s,
            "--json",
        ]));
        let second = stdout(&taskman(&[
            "scenario", "--hand", &hand, "--glove", f_s, "--record", r_s, "--json",
        ]));
        let third = stdout(&taskman(&[
            "scenario", "--hand", &hand, "--glove", r_s, "--json",
        ]));
        assert!(first.lines().count() >= 5, "{hand}: {first}");
        assert_eq!(first, second, "{hand}: the replay of F runs the same tasks");
        assert_eq!(second, third, "{hand}: the replay of R runs the same tasks");
        let cycles_f = stdout(&taskman(&["recognize", "--input", f_s, "--json"]));
        let cycles_r = stdout(&taskman(&["recognize", "--input", r_s, "--json"]));
        assert!(cycles_f.starts_with("exit Some(0)") && cycles_f.lines().count() > 50);
        assert_eq!(cycles_f, cycles_r, "{hand}: the same recognizer output");
        // R's glove channel is F's, sample for sample.
        let glove = |p: &std::path::Path| {
            Reader::open(p)
                .unwrap()
                .decode::<recording::GloveMsg>(Topic::Glove)
                .unwrap()
                .into_iter()
                .map(|(_, g)| g)
                .collect::<Vec<_>>()
        };
        assert_eq!(glove(&f), glove(&r), "{hand}");
    }
}

#[test]
fn a_cut_recording_warns_and_replays_its_first_part_and_a_non_mcap_file_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let rec = dir.path().join("r.mcap");
    let rec_s = rec.to_str().unwrap();
    stdout(&taskman(&[
        "scenario",
        "--synthetic",
        "2",
        "--script",
        SCRIPT,
        "--record",
        rec_s,
    ]));
    let whole = std::fs::read(&rec).unwrap();
    let cut = dir.path().join("cut.mcap");
    std::fs::write(&cut, &whole[..whole.len() / 2]).unwrap();
    let out = taskman(&["recognize", "--input", cut.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{err}");
    assert!(
        err.contains("cut.mcap") && err.contains("cut short"),
        "{err}"
    );
    assert!(String::from_utf8_lossy(&out.stdout).contains("cycles"));

    let bad = dir.path().join("bad.mcap");
    std::fs::write(&bad, "t,a\n0,1\n").unwrap();
    let out = taskman(&["recognize", "--input", bad.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success());
    assert!(
        err.contains("bad.mcap") && err.contains("not an MCAP"),
        "{err}"
    );
}
