#![allow(clippy::unwrap_used, clippy::expect_used)]

use super::*;

fn glove(t: f64) -> GloveMsg {
    GloveMsg {
        t,
        calibrated: (0..22).map(|i| i as f32 * 0.01 + t as f32).collect(),
        raw: None,
    }
}

fn write_session(path: &std::path::Path, n: usize) {
    let mut w = Writer::create(path, 0, &[("hand", "builtin:dlr_hit_hand".into())]).unwrap();
    for i in 0..n {
        let t = i as f64 * 0.01;
        w.write(Topic::Glove, t, &glove(t)).unwrap();
        w.write(
            Topic::Wire,
            t,
            &WireFrame {
                t,
                direction: Direction::MasterToSlave,
                seq: i as u64,
                bytes: vec![1, 2, 3, i as u8],
            },
        )
        .unwrap();
    }
    w.finish().unwrap();
}

#[test]
fn a_finished_recording_reads_back_every_message_in_order() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("s.mcap");
    write_session(&path, 300);
    let r = Reader::open(&path).unwrap();
    assert!(r.damage().is_none(), "{:?}", r.damage());
    assert_eq!(r.count(Topic::Glove), 300);
    let g: Vec<(u64, GloveMsg)> = r.decode(Topic::Glove).unwrap();
    for (i, (log, m)) in g.iter().enumerate() {
        assert_eq!(*m, glove(i as f64 * 0.01));
        assert_eq!(*log, secs_to_ns(i as f64 * 0.01));
    }
    let w: Vec<(u64, WireFrame)> = r.decode(Topic::Wire).unwrap();
    assert_eq!(w[299].1.seq, 299);
    assert_eq!(
        r.metadata().get("hand").map(String::as_str),
        Some("builtin:dlr_hit_hand")
    );
}

#[test]
fn a_file_cut_anywhere_reads_up_to_the_cut_and_says_so() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("s.mcap");
    // Several chunks: flushes between writes.
    let mut w = Writer::create(&path, 0, &[]).unwrap();
    for i in 0..50 {
        w.write(Topic::Glove, i as f64, &glove(i as f64)).unwrap();
        w.flush().unwrap();
    }
    w.finish().unwrap();
    let whole = std::fs::read(&path).unwrap();
    let mut previous = 0;
    for cut in (9..whole.len() - 1).step_by(97) {
        let cut_path = dir.path().join("cut.mcap");
        std::fs::write(&cut_path, &whole[..cut]).unwrap();
        let r = Reader::open(&cut_path).unwrap();
        let damage = r.damage().expect("a cut file is damaged");
        let text = damage.to_string();
        assert!(
            text.contains("cut.mcap") && text.contains("cut short"),
            "{text}"
        );
        let n = r.count(Topic::Glove);
        assert!(n >= previous, "a longer prefix reads no fewer messages");
        previous = n;
        // The messages read are the first ones, intact.
        for (i, (_, m)) in r
            .decode::<GloveMsg>(Topic::Glove)
            .unwrap()
            .iter()
            .enumerate()
        {
            assert_eq!(*m, glove(i as f64));
        }
    }
    assert!(
        previous >= 45,
        "nearly all chunks before the summary: {previous}"
    );
}

#[test]
fn a_killed_writer_leaves_every_flushed_message_readable() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("k.mcap");
    let mut w = Writer::create(&path, 0, &[]).unwrap();
    for i in 0..20 {
        w.write(Topic::Glove, i as f64, &glove(i as f64)).unwrap();
    }
    w.flush().unwrap();
    w.write(Topic::Glove, 99.0, &glove(99.0)).unwrap();
    // What a SIGKILL leaves: the file as it is, no summary (forget skips Drop's finish).
    std::mem::forget(w);
    let r = Reader::open(&path).unwrap();
    assert_eq!(r.count(Topic::Glove), 20);
    assert!(matches!(
        r.damage(),
        Some(Error::Truncated { messages: 20, .. })
    ));
}

#[test]
fn not_mcap_too_large_and_bad_messages_are_clear_errors() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("x.mcap");
    std::fs::write(&path, b"t,a,b\n0,1,2\n").unwrap();
    let e = Reader::open(&path).unwrap_err().to_string();
    assert!(e.contains("x.mcap") && e.contains("not an MCAP"), "{e}");
    let e = Reader::open(&dir.path().join("missing.mcap"))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("missing.mcap") && e.contains("cannot read"),
        "{e}"
    );
    // A message that is not its schema's shape.
    let mut w = Writer::create(&path, 0, &[]).unwrap();
    w.write(Topic::Glove, 0.5, &serde_json::json!({"t": "soon"}))
        .unwrap();
    w.finish().unwrap();
    let r = Reader::open(&path).unwrap();
    let e = r.decode::<GloveMsg>(Topic::Glove).unwrap_err().to_string();
    assert!(
        e.contains("x.mcap") && e.contains("/glove") && e.contains("0.500 s"),
        "{e}"
    );
    let e = r
        .decode_some::<WireFrame>(Topic::Wire)
        .unwrap_err()
        .to_string();
    assert!(e.contains("no /link/wire messages"), "{e}");
}

#[test]
fn corrupt_bytes_inside_a_finished_file_are_named_and_the_start_is_read() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("c.mcap");
    let mut w = Writer::create(&path, 0, &[]).unwrap();
    for i in 0..40 {
        w.write(Topic::Glove, i as f64, &glove(i as f64)).unwrap();
        if i % 10 == 9 {
            w.flush().unwrap();
        }
    }
    w.finish().unwrap();
    let mut bytes = std::fs::read(&path).unwrap();
    // Walk the records (opcode, u64 length, body) to the third chunk and give it a length
    // past the end of the file.
    let mut pos = 8;
    let mut chunks = 0;
    loop {
        let len = u64::from_le_bytes(bytes[pos + 1..pos + 9].try_into().unwrap()) as usize;
        if bytes[pos] == 0x06 {
            chunks += 1;
            if chunks == 3 {
                break;
            }
        }
        pos += 9 + len;
    }
    bytes[pos + 1..pos + 9].copy_from_slice(&(1u64 << 40).to_le_bytes());
    let r = Reader::from_bytes(&path, &bytes).unwrap();
    let e = r.damage().expect("damaged").to_string();
    assert!(e.contains("c.mcap") && e.contains("after"), "{e}");
    assert_eq!(
        r.count(Topic::Glove),
        30,
        "the chunks up to the damaged length (the third's own records are whole)"
    );
}

#[test]
fn every_topic_has_a_named_schema_and_a_json_schema_object() {
    for t in Topic::ALL {
        assert_eq!(Topic::from_name(t.name()), Some(t));
        assert_eq!(t.schema()["type"], "object", "{}", t.name());
    }
    assert_eq!(Topic::ObjectPose.schema_name(), "foxglove.FrameTransform");
}

#[test]
fn a_channel_without_messages_is_absent_from_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("s.mcap");
    write_session(&path, 5);
    let r = Reader::open(&path).unwrap();
    let topics: Vec<&str> = r.channels().iter().map(String::as_str).collect();
    assert_eq!(topics, ["/glove", "/link/wire"]);
    assert_eq!(r.count(Topic::JointStates), 0);
    // Two topics with one schema share it.
    let mut w = Writer::create(&path, 0, &[]).unwrap();
    let state = |t| StateMsg {
        t,
        state: "STANDBY".into(),
        hold: false,
    };
    w.write(Topic::SlaveState, 0.0, &state(0.0)).unwrap();
    w.write(Topic::MasterState, 0.1, &state(0.1)).unwrap();
    w.finish().unwrap();
    let r = Reader::open(&path).unwrap();
    assert_eq!(r.channels().len(), 2);
    let bytes = std::fs::read(&path).unwrap();
    let summary = mcap::Summary::read(&bytes).unwrap().unwrap();
    assert_eq!(summary.schemas.len(), 1, "one taskman.State schema");
    let s: Vec<(u64, StateMsg)> = r.decode(Topic::MasterState).unwrap();
    assert_eq!(s[0].1, state(0.1));
}
