#![allow(clippy::unwrap_used, clippy::expect_used)]
//! End to end over a real pty: the synthetic operator's glove bytes from the emulator, through
//! the CyberGlove driver (host-clock timestamps), into HandyMan — recognized as when the trace
//! is fed directly.

use std::time::{Duration, Instant};

use handyman::glove::calibration::Calibration;
use handyman::glove::source::{GloveSource, SourcePoll};
use handyman::recognizer::{HandymanConfig, Pipeline};
use inputs::emulator::{EmulatorConfig, GloveEmulator, raw_from_trace};
use inputs::{CyberGlove, CyberGloveConfig};
use tasklib::gesture::Gesture;

fn recognized(p: &mut Pipeline, samples: &[handyman::glove::sample::GloveSample]) -> Vec<Gesture> {
    let mut out: Vec<Gesture> = Vec::new();
    for r in p.run(samples).unwrap() {
        if let Some(g) = r.output.gesture
            && r.rejection.is_none()
            && out.last() != Some(&g)
        {
            out.push(g);
        }
    }
    out
}

#[test]
fn synthetic_operator_through_the_serial_driver_is_recognized() {
    let g: Gesture = "3:XTP".parse().unwrap();
    let (trace, start) = handyman::operator::gesture_trace(g, 1, 11, 200.0).unwrap();
    let cal = Calibration::nominal_raw();
    let frames = raw_from_trace(&trace.samples, &cal).unwrap();
    let n = frames.len();

    let dir = tempfile::tempdir().unwrap();
    let link = dir.path().join("glove");
    let mut ecfg = EmulatorConfig::new(&link, frames);
    ecfg.period_s = 0.005;
    let _emu = GloveEmulator::start(ecfg).unwrap();
    let mut cfg = CyberGloveConfig::new(&link);
    cfg.period_s = 0.005;
    cfg.calibration = cal;
    let mut glove = CyberGlove::open(cfg).unwrap();

    let deadline = Instant::now() + Duration::from_secs(30);
    let mut got = Vec::with_capacity(n);
    while got.len() < n {
        assert!(Instant::now() < deadline, "{} of {n} samples", got.len());
        match glove.poll().unwrap() {
            SourcePoll::Sample(s) => got.push(s),
            SourcePoll::Pending => {
                if let Some(s) = glove.recv_timeout(Duration::from_millis(100)) {
                    got.push(s);
                }
            }
            SourcePoll::Finished => unreachable!("a glove never finishes"),
        }
    }
    let direct = recognized(
        &mut Pipeline::new(HandymanConfig::default(), start).unwrap(),
        &trace.samples,
    );
    let wired = recognized(
        &mut Pipeline::new(HandymanConfig::default(), start).unwrap(),
        &got,
    );
    assert!(direct.contains(&g), "direct: {direct:?}");
    assert!(
        wired.contains(&g),
        "through the wire: {wired:?} (direct: {direct:?})"
    );
    assert_eq!(wired.first(), Some(&g), "{wired:?}");
}
