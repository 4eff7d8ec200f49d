#![allow(clippy::unwrap_used, clippy::expect_used)]

use super::*;
use tasklib::Gesture;

fn attempt(code: &str, score: f32, recognized: bool) -> AttemptScore {
    AttemptScore {
        target: code.parse::<Gesture>().unwrap(),
        recognized,
        time_to_recognition_s: recognized.then_some(0.9),
        false_detections: u32::from(!recognized),
        false_gestures: if recognized {
            vec![]
        } else {
            vec!["3:YRN".parse().unwrap()]
        },
        drift: 0.5,
        worst_drift: None,
        steadiness: 0.9,
        unsteady_sensor: None,
        score,
        feedback: vec!["your index knuckle bent: that reads as X-translate, \"XT\"".into()],
        outcome: None,
        metrics: Default::default(),
    }
}

#[test]
fn opens_in_wal_mode_with_a_versioned_schema() {
    let dir = tempfile::tempdir().unwrap();
    let s = Store::open(&dir.path().join("h.sqlite")).unwrap();
    assert_eq!(s.schema_version().unwrap(), SCHEMA_VERSION);
    let mode: String = s
        .conn
        .query_row("PRAGMA journal_mode", [], |r| r.get(0))
        .unwrap();
    assert_eq!(mode, "wal");
}

#[test]
fn history_survives_a_restart_and_a_crash() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("history.sqlite");
    let (op, first) = {
        let mut s = Store::open(&path).unwrap();
        let op = s.operator("  Ada ").unwrap();
        assert_eq!(op.name, "Ada");
        let sess = s.start_session(op.id, "standby", "synthetic").unwrap();
        s.record_attempt(sess, 0, &attempt("STANDBY", 90.0, true))
            .unwrap();
        s.finish_session(sess).unwrap();
        (op, sess)
    }; // dropped: a clean restart
    {
        let mut s = Store::open(&path).unwrap();
        assert_eq!(
            s.operator("Ada").unwrap().id,
            op.id,
            "same operator after restart"
        );
        let sess = s.start_session(op.id, "manip3", "synthetic").unwrap();
        s.record_attempt(sess, 0, &attempt("3:XRN", 80.0, true))
            .unwrap();
        s.record_attempt(sess, 1, &attempt("3:XRP", 20.0, false))
            .unwrap();
        // A crash: the connection is never closed and the session never finished.
        std::mem::forget(s);
    }
    let s = Store::open(&path).unwrap();
    let p = s.progress(op.id).unwrap();
    assert_eq!(p.len(), 2);
    assert_eq!(p[0].id, first);
    assert_eq!(p[0].score, Some(90.0));
    assert_eq!((p[1].attempts, p[1].score), (2, Some(50.0)));
    let a = s.attempts(p[1].id).unwrap();
    assert_eq!(a.len(), 2);
    assert_eq!(a[1].target, "3:XRP");
    assert!(!a[1].recognized && a[1].false_detections == 1);
    assert_eq!(s.session_operator(p[1].id).unwrap(), Some(op.id));
    assert_eq!(s.operators().unwrap().len(), 1);
}

#[test]
fn a_newer_schema_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("h.sqlite");
    {
        let c = Connection::open(&path).unwrap();
        c.pragma_update(None, "user_version", 99).unwrap();
    }
    let e = Store::open(&path).unwrap_err().to_string();
    assert!(e.contains("schema 99 is newer"), "{e}");
}

#[test]
fn bad_input_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let mut s = Store::open(&dir.path().join("h.sqlite")).unwrap();
    assert!(s.operator("   ").is_err());
    assert!(
        s.record_attempt(42, 0, &attempt("STANDBY", 1.0, true))
            .is_err()
    );
    assert!(
        s.attempts(42).unwrap().is_empty(),
        "the refused attempt was rolled back"
    );
}

#[test]
fn csv_export_is_atomic_and_quoted() {
    let dir = tempfile::tempdir().unwrap();
    let mut s = Store::open(&dir.path().join("h.sqlite")).unwrap();
    let ada = s.operator("Ada").unwrap();
    let bob = s.operator("Bob, Jr.").unwrap();
    for (op, n) in [(&ada, 2), (&bob, 1)] {
        let sess = s.start_session(op.id, "formations", "synthetic").unwrap();
        for k in 0..n {
            s.record_attempt(sess, k, &attempt("FORM2", 70.0, true))
                .unwrap();
        }
    }
    let out = dir.path().join("history.csv");
    assert_eq!(s.export_csv(None, &out).unwrap(), 3);
    assert_eq!(s.export_csv(Some(ada.id), &out).unwrap(), 2);
    let text = std::fs::read_to_string(&out).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 3);
    assert!(lines[0].starts_with("operator,session,lesson"));
    assert!(lines[1].starts_with("Ada,"));
    assert!(
        lines[1].contains("\"your index knuckle bent: that reads as X-translate, \"\"XT\"\"\"")
    );
    s.export_csv(Some(bob.id), &out).unwrap();
    let text = std::fs::read_to_string(&out).unwrap();
    assert!(text.lines().nth(1).unwrap().starts_with("\"Bob, Jr.\","));
    let left: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().contains(".tmp"))
        .collect();
    assert!(left.is_empty(), "no temporary file left behind");
    assert!(
        s.export_csv(None, &dir.path().join("missing/dir/x.csv"))
            .is_err()
    );
}

#[test]
fn a_version_1_history_gains_the_metrics_and_keeps_its_attempts() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("old.sqlite");
    {
        // A history as TaskMan wrote it before the metrics.
        let c = Connection::open(&path).unwrap();
        c.execute_batch(SCHEMA_V1).unwrap();
        c.pragma_update(None, "user_version", 1).unwrap();
        c.execute(
            "INSERT INTO operators (name, created) VALUES ('Ada', 0)",
            [],
        )
        .unwrap();
        c.execute(
            "INSERT INTO sessions (operator_id, lesson, source, started, attempts, score)
             VALUES (1, 'grasps', 'synthetic', 0, 1, 80)",
            [],
        )
        .unwrap();
        c.execute(
            "INSERT INTO attempts (session_id, prompt, target, recognized, time_s,
                 false_detections, false_gestures, drift, steadiness, score, feedback, at)
             VALUES (1, 0, 'GRASP3', 1, 1.0, 0, '', 0, 1, 80, '', 0)",
            [],
        )
        .unwrap();
    }
    let mut s = Store::open(&path).unwrap();
    assert_eq!(s.schema_version().unwrap(), 2);
    assert_eq!(s.attempts(1).unwrap().len(), 1, "the old attempt is kept");
    assert!(s.metrics(1).unwrap().is_empty(), "with no metrics to show");
    let mut a = attempt("GRASP3", 90.0, true);
    a.metrics = AttemptMetrics {
        completion_s: Some(2.5),
        glove_path: 3.0,
        drops: Some(1),
        peak_force_n: Some(12.0),
        ..AttemptMetrics::default()
    };
    s.record_attempt(1, 1, &a).unwrap();
    assert_eq!(s.metrics(1).unwrap(), vec![a.metrics]);
    let progress = s.progress(1).unwrap();
    assert_eq!(progress[0].metrics.completion_s, Some(2.5));
    assert_eq!(progress[0].metrics.drops, Some(1));
    assert_eq!(progress[0].metrics.score, Some(85.0));
    let out = dir.path().join("h.csv");
    s.export_csv(None, &out).unwrap();
    let text = std::fs::read_to_string(&out).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert!(lines[0].ends_with(
        "completion_s,glove_path,object_path_mm_deg,range,drops,peak_force_n,excessive_force_s,smoothness"
    ));
    assert!(
        lines[1].ends_with(",,,,,,,"),
        "the old attempt: nothing measured: {}",
        lines[1]
    );
    assert!(
        lines[2].ends_with(",2.500,3.000,,,1,12.000,,"),
        "{}",
        lines[2]
    );
}
