#![allow(clippy::unwrap_used, clippy::expect_used)] // test code: a panic is a failure report
//! `taskman master --input cyberglove:PTY`: the synthetic operator's glove bytes from the
//! `inputs` crate's CyberGlove emulator on a pseudo-terminal, through the serial driver, into
//! the master process, over UDP to the slave process, which grasps.

mod common;

use common::Proc;
use handyman::glove::calibration::Calibration;
use inputs::emulator::{EmulatorConfig, GloveEmulator, raw_from_trace};

#[test]
fn a_cyberglove_on_a_pty_drives_the_slave_through_the_master() {
    let script = "FORM3,GRASP3,3:YTP*0.5,FORM3,STANDBY";
    let trace = taskman::cli::session::session_trace(script, 3, 100.0).unwrap();
    let frames = raw_from_trace(&trace.samples, &Calibration::nominal_raw()).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let link = dir.path().join("glove");
    let _emu = GloveEmulator::start(EmulatorConfig::new(&link, frames)).unwrap();

    let (slave, addr) = common::slave(&["--idle-exit", "1.0", "--duration", "120"]);
    let input = format!("cyberglove:{}", link.display());
    let mut master = Proc::spawn(&[
        "master",
        "--connect",
        &addr,
        "--input",
        &input,
        "--duration",
        "7",
        "--json-status",
    ]);
    let done = master.event("done");
    master.wait_ok();
    let exit = slave.event("exit");
    println!("master: {done}\nslave: {exit}");
    assert!(
        done["input"].as_str().unwrap().starts_with("connected"),
        "{done}"
    );
    let states = common::states(&exit);
    assert!(states.contains(&"GRASP3"), "{states:?}");
    assert!(states.contains(&"3:YTP"), "{states:?}");
    assert_eq!(exit["rejected"], serde_json::json!({}), "{exit}");
}
