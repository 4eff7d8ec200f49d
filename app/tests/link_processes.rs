#![allow(clippy::unwrap_used, clippy::expect_used)] // test code: a panic is a failure report
//! `taskman master` and `taskman slave` (and `taskman hand-emulator`) as separate processes
//! on loopback UDP. Readiness comes from each process's first stdout line (`listening`, with
//! the port it got); the only timeouts are failure guards.

mod common;

use common::Proc;
use serde_json::Value;
use taskman::cli::session::{self, ACCEPTANCE_SCRIPT};
use taskman::master_side::InProcess;
use workcell::{Workcell, WorkcellConfig};

const SEED: u64 = 3;

fn floats(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

const DOF: [&str; 6] = ["XR", "XT", "YR", "YT", "ZR", "ZT"];

#[test]
fn master_and_slave_processes_complete_a_session_like_the_in_process_run() {
    let (slave, addr) =
        common::slave(&["--output", "sim", "--idle-exit", "1.0", "--duration", "300"]);
    let mut master = Proc::spawn(&[
        "master",
        "--connect",
        &addr,
        "--input",
        &format!("synthetic:{SEED}"),
        "--script",
        ACCEPTANCE_SCRIPT,
        "--json-status",
    ]);
    let master_lines = master.until(|v| v["event"] == "done");
    master.wait_ok();
    let done = master_lines.last().unwrap();
    let lines = slave.until(|v| v["event"] == "exit");
    let exit = lines.last().unwrap();
    println!("master: {done}\nslave: {exit}");

    // The in-process run of the same operator and script (simulated time, the same link
    // datagrams passed in memory).
    let trace = session::session_trace(ACCEPTANCE_SCRIPT, SEED, 100.0).unwrap();
    let mut side = InProcess::new(Workcell::new(WorkcellConfig::default()).unwrap());
    let reference = session::run_in_process(&trace, &mut side).unwrap();
    println!("in-process: {}", serde_json::to_string(&reference).unwrap());

    // The link: in sync, nothing lost or rejected on loopback, every command applied.
    assert_eq!(done["sync"], true, "{done}");
    assert_eq!(done["slave"], "in sync", "{done}");
    // Every datagram the slave got was the one hello or a command, and each command applied.
    let (sent, hellos) = (
        done["link"]["sent"].as_u64().unwrap(),
        done["link"]["hellos"].as_u64().unwrap(),
    );
    assert_eq!(
        sent + hellos,
        exit["received"].as_u64().unwrap(),
        "{done} {exit}"
    );
    assert_eq!(exit["applied"].as_u64().unwrap(), sent, "{exit}");
    assert_eq!(
        (done["link"]["sessions"].as_u64(), exit["keyed"].as_bool()),
        (Some(1), Some(true))
    );
    assert_eq!(exit["rejected"], serde_json::json!({}), "{exit}");
    assert!(done["rtt_p50_ms"].as_f64().unwrap() < 50.0, "{done}");
    // The slave went through exactly the in-process run's states, ending released.
    let states = common::states(exit);
    assert_eq!(states, reference.states, "slave states vs in-process");
    assert_eq!(states.last(), Some(&"STANDBY"));
    assert!(states.contains(&"GRASP3"), "{states:?}");
    // The object moved along every commanded DoF in the commanded direction, as in the
    // in-process run, and was not dropped.
    let object = &exit["object"];
    let reference_object = reference.object.unwrap();
    assert_eq!(object["drops"], 0, "{object}");
    assert_eq!(reference_object.drops, 0, "{reference_object:?}");
    let (pos, neg) = (
        floats(&object["peak_positive"]),
        floats(&object["peak_negative"]),
    );
    for code in ACCEPTANCE_SCRIPT.split(',').filter(|c| c.starts_with("3:")) {
        let dof = &code[2..4];
        let positive = code[4..].starts_with('P');
        let i = DOF.iter().position(|d| *d == dof).unwrap();
        let (p, r) = if positive {
            (pos[i], f64::from(reference_object.peak_positive[i]))
        } else {
            (-neg[i], -f64::from(reference_object.peak_negative[i]))
        };
        println!("{code}: along the command: in-process {r:.2}, two processes {p:.2}");
        assert!(
            r >= 2.0,
            "{code}: in-process moved only {r:.2} along the command"
        );
        assert!(
            p >= 2.0,
            "{code}: two processes moved only {p:.2} along the command"
        );
        assert!(
            p >= 0.3 * r && p <= 3.0 * r,
            "{code}: two processes {p:.2} vs in-process {r:.2}"
        );
    }
}

#[test]
#[ignore = "survey printout of the in-process reference"]
fn survey_in_process() {
    let script = std::env::var("SCRIPT").unwrap_or_else(|_| ACCEPTANCE_SCRIPT.into());
    for seed in [1u64, 2, 3, 4, 5, 6] {
        let mut side = InProcess::new(Workcell::new(WorkcellConfig::default()).unwrap());
        let trace = session::session_trace(&script, seed, 100.0).unwrap();
        let run = session::run_in_process(&trace, &mut side).unwrap();
        let o = run.object.unwrap();
        println!(
            "SURVEY seed {seed}: drops {} re-placed {} + {:?} - {:?} states {}",
            o.drops,
            o.replaced,
            o.peak_positive,
            o.peak_negative,
            run.states.join(" ")
        );
    }
}
