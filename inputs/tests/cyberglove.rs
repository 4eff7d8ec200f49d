#![allow(clippy::unwrap_used, clippy::expect_used)]
//! The CyberGlove driver against the pty glove emulator: poll and stream at 18 and 22 sensors,
//! timestamp/status bytes, garbage, error replies, unplug and replug, calibration.
//!
//! No sleeps: every wait is on a sample or a status predicate, bounded by `LIMIT`.

use std::path::PathBuf;
use std::time::Duration;

use handyman::glove::calibration::Calibration;
use handyman::glove::sample::{GloveSample, Sensor};
use handyman::glove::source::{Connection, GloveSource, SourcePoll};
use inputs::emulator::{EmulatorConfig, GloveEmulator, RawFrame, raw_from_trace, test_pattern};
use inputs::protocol::{ErrorReply, SensorCount};
use inputs::{CyberGlove, CyberGloveConfig, GloveLink, GloveMode};

/// Upper bound of every wait; tests finish far sooner.
const LIMIT: Duration = Duration::from_secs(10);

struct Rig {
    _dir: tempfile::TempDir,
    emu: GloveEmulator,
    glove: CyberGlove,
    cal: Calibration,
}

fn rig(
    sensors: SensorCount,
    mode: GloveMode,
    frames: Vec<RawFrame>,
    cal: Calibration,
    tweak: impl FnOnce(&mut CyberGloveConfig),
) -> Rig {
    let dir = tempfile::tempdir().unwrap();
    let link = dir.path().join("glove");
    let mut ecfg = EmulatorConfig::new(&link, frames);
    ecfg.sensors = sensors;
    let emu = GloveEmulator::start(ecfg).unwrap();
    let mut cfg = CyberGloveConfig::new(&link);
    cfg.sensors = sensors;
    cfg.mode = mode;
    cfg.period_s = 0.005;
    cfg.calibration = cal;
    cfg.backoff_min = Duration::from_millis(10);
    cfg.backoff_max = Duration::from_millis(100);
    // Generous, so a loaded machine never fakes a lost reply or a silent glove.
    cfg.reply_timeout = Duration::from_secs(2);
    cfg.silence_timeout = Duration::from_secs(3);
    tweak(&mut cfg);
    let glove = CyberGlove::open(cfg).unwrap();
    Rig {
        _dir: dir,
        emu,
        glove,
        cal,
    }
}

fn next(glove: &CyberGlove) -> GloveSample {
    glove
        .recv_timeout(LIMIT)
        .unwrap_or_else(|| panic!("no sample within {LIMIT:?}: {:?}", glove.status()))
}

/// What the driver must deliver for raw bytes `raw` (18 or 22).
fn expected(cal: &Calibration, raw: &[u8]) -> [f32; 22] {
    cal.apply_bytes(0.0, raw).unwrap().values
}

/// Takes `n` samples and checks them, in order, against the records the emulator sent.
fn check_against_sent(r: &Rig, n: usize) -> Vec<GloveSample> {
    let got: Vec<GloveSample> = (0..n).map(|_| next(&r.glove)).collect();
    let sent = r.emu.wait_stats(LIMIT, |s| s.sent.len() >= n).unwrap().sent;
    for (k, s) in got.iter().enumerate() {
        assert_eq!(s.values, expected(&r.cal, &sent[k]), "sample {k}");
    }
    assert!(got.windows(2).all(|w| w[1].t > w[0].t), "times increase");
    got
}

fn run_mode(sensors: SensorCount, mode: GloveMode, extras: bool) {
    let r = rig(
        sensors,
        mode,
        test_pattern(40),
        Calibration::nominal_raw(),
        |c| {
            c.timestamp = extras;
            c.status_byte = extras;
        },
    );
    let got = check_against_sent(&r, 60);
    assert_eq!(got.len(), 60);
    let st = r.emu.stats();
    let on = u8::from(extras);
    for c in [format!("D {on}"), format!("U {on}"), "t 576 1".into()] {
        assert!(st.commands.contains(&c), "{c} not in {:?}", st.commands);
    }
    assert_eq!(st.timestamp, extras);
    assert_eq!(st.streaming, mode == GloveMode::Stream);
    let status = r.glove.status();
    let want = match mode {
        GloveMode::Stream => GloveLink::Streaming,
        GloveMode::Poll => GloveLink::Connected,
    };
    assert_eq!(status.link, want);
    assert_eq!(status.errors(), 0, "{status:?}");
    assert_eq!(status.last_status_byte, extras.then_some(1));
    assert_eq!(status.last_timestamp.is_some(), extras);
    if mode == GloveMode::Poll {
        assert!(st.polls >= 60, "{}", st.polls);
    }
    assert_eq!(r.glove.health().connection, Connection::Connected);
}

#[test]
fn stream_22_sensors() {
    run_mode(SensorCount::TwentyTwo, GloveMode::Stream, false);
}

#[test]
fn stream_18_sensors_with_timestamp_and_status() {
    run_mode(SensorCount::Eighteen, GloveMode::Stream, true);
}

#[test]
fn poll_22_sensors_with_timestamp_and_status() {
    run_mode(SensorCount::TwentyTwo, GloveMode::Poll, true);
}

#[test]
fn poll_18_sensors() {
    run_mode(SensorCount::Eighteen, GloveMode::Poll, false);
}

#[test]
fn eighteen_sensor_dips_are_estimated() {
    let r = rig(
        SensorCount::Eighteen,
        GloveMode::Stream,
        test_pattern(5),
        Calibration::nominal_raw(),
        |_| {},
    );
    let s = next(&r.glove);
    let pip = s.get(Sensor::IndexPip);
    assert!((s.get(Sensor::IndexDip) - pip * 2.0 / 3.0).abs() < 1e-6);
}

#[test]
fn garbage_is_resynchronised() {
    let mut r = rig(
        SensorCount::TwentyTwo,
        GloveMode::Stream,
        test_pattern(30),
        Calibration::nominal_raw(),
        |c| c.status_byte = true,
    );
    next(&r.glove);
    r.emu.inject(b"\xffGS\x01\x02junk G").unwrap();
    r.emu.inject(b"S\x10\x20").unwrap(); // a truncated record
    // A framed record with a 0x00 sensor byte (middle MCP): rejected, and said why.
    let mut malformed = vec![b'S'];
    malformed.extend([5u8; 22]);
    malformed[1 + 7] = 0;
    malformed.extend([1, 0]);
    r.emu.inject(&malformed).unwrap();
    let st = r
        .glove
        .wait_status(LIMIT, |s| s.garbage_bytes >= 14 + 23 && s.bad_records == 1)
        .unwrap_or_else(|| panic!("garbage counted: {:?}", r.glove.status()));
    let why = st.last_error.clone().unwrap_or_default();
    assert!(why.contains("sensor byte 8 (middle_mcp)"), "{why}");
    assert_eq!(st.link, GloveLink::Streaming);
    // Every record, before and after the garbage, arrives intact and in order.
    let n = st.records as usize + 20;
    let got: Vec<GloveSample> = (0..n).map(|_| next(&r.glove)).collect();
    let sent = r.emu.wait_stats(LIMIT, |s| s.sent.len() > n).unwrap().sent;
    for (k, s) in got.iter().enumerate() {
        assert_eq!(s.values, expected(&r.cal, &sent[k + 1]), "sample {}", k + 1);
    }
    let st = r.glove.status();
    // 11 + 3 injected bytes, and the malformed record's 25 less its two 0x00 (skipped as
    // padding, not counted).
    assert_eq!(st.garbage_bytes, 14 + 23, "{st:?}");
}

#[test]
fn error_replies_are_counted_and_shown() {
    let mut r = rig(
        SensorCount::TwentyTwo,
        GloveMode::Stream,
        test_pattern(10),
        Calibration::nominal_raw(),
        |_| {},
    );
    next(&r.glove);
    r.emu.inject_error(ErrorReply::Sampling).unwrap();
    let st = r
        .glove
        .wait_status(LIMIT, |s| s.error_replies >= 1)
        .unwrap();
    assert!(
        st.last_error.as_deref().unwrap_or("").contains("e s"),
        "{st:?}"
    );
    // The glove leaves its interface unit: `e g` instead of records → disconnected, why.
    r.emu.set_glove_attached(false).unwrap();
    let st = r
        .glove
        .wait_status(
            LIMIT,
            |s| matches!(&s.link, GloveLink::Disconnected(w) if w.contains("e g")),
        )
        .unwrap();
    assert!(st.error_replies >= 2);
    assert_eq!(r.glove.health().connection, Connection::Disconnected);
    assert!(r.glove.health().detail.contains("e g"));
    // Re-attached: records flow again and the link is back.
    r.emu.set_glove_attached(true).unwrap();
    let records = st.records;
    let st = r
        .glove
        .wait_status(LIMIT, |s| {
            s.link == GloveLink::Streaming && s.records > records + 5
        })
        .unwrap();
    assert_eq!(st.garbage_bytes, 0, "{st:?}");
}

#[test]
fn poll_mode_error_reply_stands_in_for_a_record() {
    let mut r = rig(
        SensorCount::TwentyTwo,
        GloveMode::Poll,
        test_pattern(10),
        Calibration::nominal_raw(),
        |_| {},
    );
    next(&r.glove);
    r.emu.set_glove_attached(false).unwrap();
    let st = r
        .glove
        .wait_status(LIMIT, |s| s.error_replies >= 3)
        .unwrap();
    assert!(matches!(st.link, GloveLink::Disconnected(_)), "{st:?}");
    assert_eq!(
        st.poll_timeouts, 0,
        "an error reply answers the poll: {st:?}"
    );
    r.emu.set_glove_attached(true).unwrap();
    r.glove
        .wait_status(LIMIT, |s| {
            s.link == GloveLink::Connected && s.records > st.records
        })
        .unwrap();
}

fn unplug_and_replug(mode: GloveMode) {
    let mut r = rig(
        SensorCount::TwentyTwo,
        mode,
        test_pattern(50),
        Calibration::nominal_raw(),
        |_| {},
    );
    next(&r.glove);
    r.emu.unplug().unwrap();
    let st = r
        .glove
        .wait_status(LIMIT, |s| {
            matches!(&s.link, GloveLink::Disconnected(_)) && s.read_errors >= 1
        })
        .unwrap();
    let GloveLink::Disconnected(why) = &st.link else {
        unreachable!()
    };
    eprintln!("unplugged: {why}");
    assert!(
        why.contains("unplugged") || why.contains("closed") || why.contains("no data"),
        "{why}"
    );
    assert_eq!(r.glove.health().connection, Connection::Disconnected);
    // While the link is gone, re-open attempts fail and say why.
    let st = r
        .glove
        .wait_status(LIMIT, |s| s.open_failures >= 2)
        .unwrap();
    assert!(
        matches!(&st.link, GloveLink::Disconnected(w) if w.contains("cannot open")),
        "{st:?}"
    );
    let mut poll_source = || match r.glove.poll().unwrap() {
        SourcePoll::Sample(_) => true,
        SourcePoll::Pending => false,
        SourcePoll::Finished => panic!("a live glove never finishes"),
    };
    while poll_source() {} // drain what came before the unplug
    assert!(!poll_source(), "nothing arrives while unplugged");
    let sent_before = r.emu.stats().sent.len();
    r.emu.replug().unwrap();
    let st = r
        .glove
        .wait_status(LIMIT, |s| s.reconnects >= 1 && s.records > st.records)
        .unwrap();
    assert!(matches!(
        st.link,
        GloveLink::Streaming | GloveLink::Connected
    ));
    // The first sample after the replug is the first record the new pty carried.
    let s = next(&r.glove);
    let sent = r.emu.stats().sent;
    assert_eq!(s.values, expected(&r.cal, &sent[sent_before]));
    assert_eq!(r.emu.stats().plugs, 2);
}

#[test]
fn unplug_is_reported_and_replug_reconnects_streaming() {
    unplug_and_replug(GloveMode::Stream);
}

#[test]
fn unplug_is_reported_and_replug_reconnects_polling() {
    unplug_and_replug(GloveMode::Poll);
}

#[test]
fn sample_times_count_from_the_epoch() {
    let dir = tempfile::tempdir().unwrap();
    let link = dir.path().join("glove");
    let _emu = GloveEmulator::start(EmulatorConfig::new(&link, test_pattern(3))).unwrap();
    let now = std::time::Instant::now();
    let (epoch, ago) = match now.checked_sub(Duration::from_secs(100)) {
        Some(e) => (e, 100.0),
        None => (now, 0.0), // a machine up for less than 100 s
    };
    let glove = CyberGlove::open_at(CyberGloveConfig::new(&link), epoch).unwrap();
    let s = next(&glove);
    assert!(s.t >= ago && s.t < ago + LIMIT.as_secs_f64(), "{}", s.t);
}

#[test]
fn missing_port_is_disconnected_not_an_error() {
    let dir = tempfile::tempdir().unwrap();
    let mut cfg = CyberGloveConfig::new(dir.path().join("none"));
    cfg.backoff_min = Duration::from_millis(5);
    let glove = CyberGlove::open(cfg).unwrap();
    let st = glove.wait_status(LIMIT, |s| s.open_failures >= 1).unwrap();
    assert!(matches!(&st.link, GloveLink::Disconnected(w) if w.contains("cannot open")));
    assert!(glove.describe().contains("none"));
}

fn shared_glove() -> Option<PathBuf> {
    let manifest = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    [
        manifest.join("../../shared/glove"),
        manifest.join("../shared/glove"),
    ]
    .into_iter()
    .find(|p| p.is_dir())
}

#[test]
fn real_calibration_and_recording_through_the_wire() {
    let Some(dir) = shared_glove() else {
        eprintln!("skipping: ../shared/glove not found (the real calibration and recording)");
        return;
    };
    let cal = Calibration::load(&dir.join("asr_GloveCalibrationRight.cal")).unwrap();
    let trace = handyman::glove::load_trace(&dir.join("virtualhandsharp_mock.txt"), None).unwrap();
    let frames = raw_from_trace(&trace.samples, &cal).unwrap();
    let r = rig(
        SensorCount::TwentyTwo,
        GloveMode::Stream,
        frames.clone(),
        cal,
        |_| {},
    );
    let got = check_against_sent(&r, frames.len());
    // Through the glove's bytes and back, the recording survives within half a raw count
    // wherever its angle lies inside the sensor's 1..=254 range.
    let mut compared = 0;
    for (s, want) in got.iter().zip(&trace.samples) {
        for i in 0..22 {
            let g = cal.gain[i];
            if g == 0.0 {
                continue;
            }
            let raw = (want.values[i] - cal.offset[i]) / g;
            if (1.0..=254.0).contains(&raw) {
                assert!(
                    (s.values[i] - want.values[i]).abs() <= g.abs() * 0.5 + 1e-5,
                    "{}: {} vs {}",
                    Sensor::ALL[i].name(),
                    s.values[i],
                    want.values[i]
                );
                compared += 1;
            }
        }
    }
    assert!(compared > 300 * 10, "{compared}");
}

#[test]
fn silent_glove_is_disconnected_then_recovers() {
    let mut r = rig(
        SensorCount::TwentyTwo,
        GloveMode::Stream,
        test_pattern(10),
        Calibration::nominal_raw(),
        |c| {
            c.silence_timeout = Duration::from_millis(200);
            c.reply_timeout = Duration::from_millis(50);
        },
    );
    next(&r.glove);
    r.emu.set_muted(true).unwrap();
    let st = r
        .glove
        .wait_status(
            LIMIT,
            |s| matches!(&s.link, GloveLink::Disconnected(w) if w.contains("no data")),
        )
        .unwrap();
    assert!(st.read_errors >= 1, "{st:?}");
    r.emu.set_muted(false).unwrap();
    let st = r
        .glove
        .wait_status(LIMIT, |s| {
            s.link == GloveLink::Streaming && s.reconnects >= 1 && s.records > st.records
        })
        .unwrap();
    assert_eq!(st.open_failures, 0, "the port stayed: {st:?}");
}

#[test]
fn poll_timeouts_are_counted() {
    let mut r = rig(
        SensorCount::TwentyTwo,
        GloveMode::Poll,
        test_pattern(10),
        Calibration::nominal_raw(),
        |c| c.reply_timeout = Duration::from_millis(20),
    );
    next(&r.glove);
    r.emu.set_muted(true).unwrap();
    let st = r
        .glove
        .wait_status(LIMIT, |s| s.poll_timeouts >= 2)
        .unwrap();
    assert!(st.errors() >= 2);
    r.emu.set_muted(false).unwrap();
    r.glove
        .wait_status(LIMIT, |s| s.records > st.records)
        .unwrap();
}
