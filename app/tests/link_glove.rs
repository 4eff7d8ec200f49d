#![allow(clippy::unwrap_used, clippy::expect_used)] // test code: a panic is a failure report
//! `taskman master --input cyberglove:PTY`: the synthetic operator's glove bytes from the
//! `inputs` crate's CyberGlove emulator on a pseudo-terminal, through the serial driver, into
//! the master process, over UDP to the slave process, which grasps.

use std::io::{BufRead, BufReader};
use std::process::{Child, Command, Stdio};
use std::sync::mpsc;
use std::time::Duration;

use inputs::emulator::{EmulatorConfig, GloveEmulator, raw_from_trace};
use serde_json::Value;
use tasklib::glove::calibration::Calibration;

fn spawn(args: &[&str]) -> (Child, mpsc::Receiver<Value>) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_taskman"))
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::inherit())
        .spawn()
        .expect("run taskman");
    let out = child.stdout.take().unwrap();
    let (tx, rx) = mpsc::channel();
    std::thread::spawn(move || {
        for line in BufReader::new(out).lines() {
            let Ok(line) = line else { break };
            let v: Value = serde_json::from_str(&line).unwrap();
            if tx.send(v).is_err() {
                break;
            }
        }
    });
    (child, rx)
}

fn until(rx: &mpsc::Receiver<Value>, event: &str) -> Value {
    loop {
        let v = rx
            .recv_timeout(Duration::from_secs(60))
            .expect("a line before the guard timeout");
        if v["event"] == event {
            return v;
        }
    }
}

#[test]
fn a_cyberglove_on_a_pty_drives_the_slave_through_the_master() {
    let script = "FORM3,GRASP3,3:YTP*0.5,FORM3,STANDBY";
    let trace = taskman::cli::rig::session_trace(script, 3, 100.0).unwrap();
    let frames = raw_from_trace(&trace.samples, &Calibration::nominal_raw()).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let link = dir.path().join("glove");
    let _emu = GloveEmulator::start(EmulatorConfig::new(&link, frames)).unwrap();

    let (mut slave, slave_lines) = spawn(&[
        "slave",
        "--listen",
        "127.0.0.1:0",
        "--json-status",
        "--idle-exit",
        "1.0",
        "--duration",
        "120",
    ]);
    let addr = until(&slave_lines, "listening")["addr"]
        .as_str()
        .unwrap()
        .to_string();
    let input = format!("cyberglove:{}", link.display());
    let (mut master, master_lines) = spawn(&[
        "master",
        "--connect",
        &addr,
        "--input",
        &input,
        "--duration",
        "7",
        "--json-status",
    ]);
    let done = until(&master_lines, "done");
    assert!(master.wait().unwrap().success());
    let exit = until(&slave_lines, "exit");
    let _ = slave.wait();
    println!("master: {done}\nslave: {exit}");
    assert!(
        done["input"].as_str().unwrap().starts_with("Connected"),
        "{done}"
    );
    let states: Vec<&str> = exit["states"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s.as_str().unwrap())
        .collect();
    assert!(states.contains(&"GRASP3"), "{states:?}");
    assert!(states.contains(&"3:YTP"), "{states:?}");
    assert_eq!(exit["rejected"], serde_json::json!({}), "{exit}");
}
