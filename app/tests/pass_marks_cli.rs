//! `taskman pass-marks` through the binary: a panel's marks written and read back, and a
//! mistaken command refused in words with a failing exit code.

#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use taskman::trainer::panel::PanelMarks;

#[test]
fn a_panel_writes_marks_the_trainer_reads() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("marks.json");
    let panel = |out: &std::path::Path| {
        common::taskman(&[
            "pass-marks",
            "--lesson",
            "formations",
            "--operators",
            "2",
            "--seed",
            "5",
            "--out",
            out.to_str().unwrap(),
        ])
    };
    let o = panel(&out);
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(
        o.status.success(),
        "{stdout}{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(
        stdout.contains("Wrote the pass marks of 1 lesson(s) from 2 operators"),
        "{stdout}"
    );
    let marks = PanelMarks::read(&out).unwrap();
    assert_eq!((marks.operators, marks.seed), (2, 5));
    let l = marks.lesson("formations").unwrap();
    assert!(
        l.marks
            .iter()
            .all(|m| m.n == 2 && m.mean.is_finite() && m.sd >= 0.0)
    );
    // Deterministic for its seeds.
    let again = dir.path().join("again.json");
    let o = panel(&again);
    assert!(o.status.success());
    assert_eq!(std::fs::read(&out).unwrap(), std::fs::read(&again).unwrap());
}

#[test]
fn a_mistaken_panel_is_refused_in_words() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("marks.json");
    let out = out.to_str().unwrap();
    for (args, says) in [
        (
            vec!["--lesson", "nope"],
            "no lesson `nope` (expected all or one of standby",
        ),
        (
            vec!["--operators", "1"],
            "a panel needs at least 2 operators",
        ),
    ] {
        let mut all = vec!["pass-marks", "--out", out];
        all.extend(args);
        let o = common::taskman(&all);
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "{all:?}: {stderr}");
        assert!(stderr.contains(says), "{all:?}: {stderr}");
    }
    assert!(!std::path::Path::new(out).exists(), "nothing written");
    let o = common::taskman(&[
        "pass-marks",
        "--lesson",
        "standby",
        "--out",
        "/nonexistent/dir/m.json",
    ]);
    assert_eq!(o.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&o.stderr).contains("cannot write /nonexistent/dir/m.json"));
}
