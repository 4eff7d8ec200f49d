//! `taskman experiment` through the real binary: a short Table III (two attempts per DoF, one
//! operator) writes its report, plots, CSVs and a `summary.json` with exactly the keys,
//! fractions summing to 1 per DoF; the same seed gives the same summary on one thread or two;
//! Table IV's ranges and Fig. 12's drift land under their keys; an unwritable `--out` fails
//! with a sentence and status 1.

#![allow(clippy::unwrap_used, clippy::expect_used)] // test code: a panic is a failure report

use std::path::Path;

use serde_json::Value;

mod common;

use common::taskman;

const DOFS: [&str; 6] = ["XR", "XT", "YR", "YT", "ZR", "ZT"];
const SPACES: [&str; 2] = ["task_space", "joint_space"];

fn run(args: &[&str]) -> Value {
    let out = taskman(args);
    assert!(
        out.status.success(),
        "taskman {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let dir = args[args.iter().position(|a| *a == "--out").unwrap() + 1];
    serde_json::from_str(&std::fs::read_to_string(Path::new(dir).join("summary.json")).unwrap())
        .unwrap()
}

fn keys(v: &Value) -> Vec<&str> {
    v.as_object().unwrap().keys().map(String::as_str).collect()
}

#[test]
fn a_short_table3_writes_its_report_and_the_summarys_keys_and_is_the_same_per_seed() {
    let tmp = tempfile::tempdir().unwrap();
    let (a, b) = (tmp.path().join("a"), tmp.path().join("b"));
    let (a_s, b_s) = (a.to_str().unwrap(), b.to_str().unwrap());
    let common = ["--operators", "1", "--attempts", "2", "--seed", "5"];
    let mut args = vec!["experiment", "table3", "--out", a_s];
    args.extend(common);
    let summary = run(&args);
    for f in [
        "report.md",
        "report.html",
        "summary.json",
        "table3.csv",
        "table3_attempts.csv",
        "confusion.csv",
        "confusion_paper.csv",
        "table3_success.png",
        "table3_success.svg",
        "confusion.png",
        "confusion.svg",
        "confusion_paper.png",
        "confusion_paper.svg",
    ] {
        let len = std::fs::metadata(a.join(f)).map(|m| m.len()).unwrap_or(0);
        assert!(len > 100, "{f} is missing or empty ({len} bytes)");
    }
    assert_eq!(keys(&summary), ["table3"], "only the experiment run");
    let t3 = &summary["table3"];
    assert_eq!(keys(t3), ["joint_space", "task_space"]);
    for space in SPACES {
        let mut dofs = keys(&t3[space]);
        dofs.sort_unstable();
        assert_eq!(dofs, DOFS, "{space}");
        for dof in DOFS {
            let classes = &t3[space][dof];
            let mut k = keys(classes);
            k.sort_unstable();
            assert_eq!(k, ["drop", "false_movement", "no_movement", "success"]);
            let values: Vec<f64> = k.iter().map(|c| classes[c].as_f64().unwrap()).collect();
            assert!(
                values.iter().all(|v| (0.0..=1.0).contains(v)),
                "{space} {dof}: {values:?}"
            );
            let sum: f64 = values.iter().sum();
            assert!((sum - 1.0).abs() < 1e-6, "{space} {dof} sums to {sum}");
        }
    }
    let report = std::fs::read_to_string(a.join("report.md")).unwrap();
    assert!(
        report.contains("Table III") && report.contains("(100 %)"),
        "{report}"
    );
    // The same seed on one thread: the same summary, byte for byte.
    let mut args = vec!["experiment", "table3", "--out", b_s, "--threads", "1"];
    args.extend(common);
    run(&args);
    assert_eq!(
        std::fs::read(a.join("summary.json")).unwrap(),
        std::fs::read(b.join("summary.json")).unwrap()
    );
    assert_eq!(
        std::fs::read(a.join("table3_attempts.csv")).unwrap(),
        std::fs::read(b.join("table3_attempts.csv")).unwrap()
    );
}

#[test]
fn table4_and_fig12_land_under_their_keys() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("f");
    let summary = run(&[
        "experiment",
        "fig12",
        "--out",
        dir.to_str().unwrap(),
        "--operators",
        "3",
    ]);
    assert_eq!(keys(&summary), ["fig12"]);
    let drift = |r: &str| summary["fig12"][r]["max_drift_pct"].as_f64().unwrap();
    assert!(drift("robust") < 2.0, "robust drift {}", drift("robust"));
    assert!(
        drift("paper") > drift("robust") + 5.0,
        "paper drift {}",
        drift("paper")
    );
    assert!(dir.join("fig12_drift.png").exists() && dir.join("fig12_curves.csv").exists());

    let dir = tmp.path().join("t4");
    let summary = run(&[
        "experiment",
        "table4",
        "--out",
        dir.to_str().unwrap(),
        "--operators",
        "1",
    ]);
    assert_eq!(keys(&summary), ["table4"]);
    for space in SPACES {
        for dof in DOFS {
            let range = summary["table4"][space][dof]["range"].as_f64().unwrap();
            assert!((0.0..200.0).contains(&range), "{space} {dof}: {range}");
        }
    }
    let task: f64 = DOFS
        .iter()
        .map(|d| {
            summary["table4"]["task_space"][d]["range"]
                .as_f64()
                .unwrap()
        })
        .sum();
    assert!(task > 30.0, "task space moves the object: {task}");
    assert!(dir.join("table4_range.svg").exists());
}

#[test]
fn an_unwritable_out_fails_with_a_sentence() {
    let tmp = tempfile::tempdir().unwrap();
    let file = tmp.path().join("a-file");
    std::fs::write(&file, "not a folder").unwrap();
    let out = file.join("report");
    let o = taskman(&["experiment", "fig12", "--out", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(1));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("could not be made"), "{err}");
    assert!(!err.contains("Os {"), "a sentence, not a Rust value: {err}");
}
