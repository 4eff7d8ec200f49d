#![allow(clippy::unwrap_used, clippy::expect_used)] // test code: a panic is a failure report
//! `taskman master --input cyberglove:PTY`: the synthetic operator's glove bytes from the
//! `inputs` crate's CyberGlove emulator on a pseudo-terminal, through the serial driver, into
//! the master process, over UDP to the slave process, which grasps; its recording keeps the
//! glove's raw bytes.

mod common;

use common::Proc;
use handyman::glove::calibration::Calibration;
use inputs::emulator::{EmulatorConfig, GloveEmulator, raw_from_trace};
use recording::{GloveMsg, Reader, Topic};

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

/// `--record` with a CyberGlove: every glove message keeps the bytes the emulator sent (in the
/// order it sent them) as `raw`, and `calibrated` is the calibration applied to them.
#[test]
fn a_cyberglove_recording_keeps_the_bytes_the_glove_sent_beside_their_calibration() {
    let script = "FORM3,GRASP3,3:YTP*0.5,FORM3";
    let trace = taskman::cli::session::session_trace(script, 5, 100.0).unwrap();
    let cal = Calibration::nominal_raw();
    let frames = raw_from_trace(&trace.samples, &cal).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let link = dir.path().join("glove");
    let _emu = GloveEmulator::start(EmulatorConfig::new(&link, frames.clone())).unwrap();
    let rec = dir.path().join("glove.mcap");

    let (slave, addr) = common::slave(&["--idle-exit", "1.0", "--duration", "60"]);
    let input = format!("cyberglove:{}", link.display());
    let mut master = Proc::spawn(&[
        "master",
        "--connect",
        &addr,
        "--input",
        &input,
        "--duration",
        "3",
        "--record",
        rec.to_str().unwrap(),
        "--json-status",
    ]);
    master.event("done");
    master.wait_ok();
    slave.event("exit");

    let glove = Reader::open(&rec)
        .unwrap()
        .decode::<GloveMsg>(Topic::Glove)
        .unwrap();
    assert!(glove.len() >= 100, "{} glove messages", glove.len());
    // The emulator sends `frames` in a loop; the recorded raws follow them in that order (a
    // record the driver dropped is skipped, never reordered or invented).
    let mut next = None::<usize>;
    let mut distinct = std::collections::HashSet::new();
    for (i, (_, g)) in glove.iter().enumerate() {
        let raw = g
            .raw
            .as_ref()
            .unwrap_or_else(|| panic!("message {i} has no raw"));
        let bytes: Vec<u8> = raw.iter().map(|&v| v as u8).collect();
        assert!(
            raw.iter().zip(&bytes).all(|(&v, &b)| v == f32::from(b)),
            "{raw:?}"
        );
        let at = match next {
            None => frames.iter().position(|f| f[..] == bytes[..]),
            Some(j) => (0..frames.len())
                .map(|k| (j + k) % frames.len())
                .find(|&k| frames[k][..] == bytes[..]),
        };
        let at =
            at.unwrap_or_else(|| panic!("message {i}: raw {bytes:?} is not the next frame sent"));
        next = Some(at);
        distinct.insert(at);
        let want = cal.apply_bytes(g.t, &bytes).unwrap();
        assert_eq!(g.calibrated, want.values.to_vec(), "message {i}");
    }
    println!(
        "{} glove messages, each with raw = a frame the emulator sent ({} distinct of {})",
        glove.len(),
        distinct.len(),
        frames.len()
    );
    assert!(
        distinct.len() >= 50,
        "only {} distinct frames",
        distinct.len()
    );
}
