//! The `taskman` binary's tool commands, run as a user would run them.

#![allow(clippy::unwrap_used, clippy::expect_used)] // test code: a panic is a failure report

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

mod common;

use common::taskman;

fn shared(rel: &str) -> Option<PathBuf> {
    let p = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../shared")
        .join(rel);
    if p.exists() {
        Some(p)
    } else {
        println!(
            "skipped: {} not present (needs the shared/ folder beside the repo)",
            p.display()
        );
        None
    }
}

#[test]
fn help_lists_the_subcommands() {
    let out = taskman(&["--help"]);
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    for cmd in [
        "synth",
        "recognize",
        "check-urdf",
        "bench",
        "render",
        "window",
        "demo",
    ] {
        assert!(text.contains(cmd), "--help lacks {cmd}:\n{text}");
    }
}

#[test]
fn synth_then_recognize_json() {
    let dir = tempfile::tempdir().expect("tempdir");
    let csv = dir.path().join("xtp.csv");
    let csv_s = csv.to_str().expect("utf-8 path");
    let out = taskman(&[
        "synth",
        "--gesture",
        "XTP",
        "--mode",
        "3",
        "--cycles",
        "2",
        "--seed",
        "3",
        "--rate",
        "90",
        "--out",
        csv_s,
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let out = taskman(&["recognize", "--input", csv_s, "--mode", "3", "--json"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let lines: Vec<serde_json::Value> = String::from_utf8_lossy(&out.stdout)
        .lines()
        .map(|l| serde_json::from_str(l).expect("one JSON object per line"))
        .collect();
    assert!(lines.len() > 50);
    for l in &lines {
        assert!(
            l["t"].is_number() && l["state"].is_string() && l["dx"].is_number(),
            "{l}"
        );
        assert!(l["gesture"].is_string() || l["gesture"].is_null(), "{l}");
    }
    let max_dx = lines
        .iter()
        .filter(|l| l["gesture"] == "3:XTP")
        .map(|l| l["dx"].as_f64().unwrap_or(0.0))
        .fold(0.0, f64::max);
    assert!(
        max_dx > 10.0,
        "X-translate displacement reached only {max_dx} mm"
    );
    // Cycles are 40 ms apart.
    let dt = lines[11]["t"].as_f64().unwrap() - lines[10]["t"].as_f64().unwrap();
    assert!((dt - 0.04).abs() < 1e-3, "{dt}");
}

#[test]
fn session_summary_scores_against_labels() {
    let dir = tempfile::tempdir().expect("tempdir");
    let csv = dir.path().join("session.csv");
    let csv_s = csv.to_str().expect("utf-8 path");
    assert!(
        taskman(&["synth", "--session", "--seed", "9", "--out", csv_s])
            .status
            .success()
    );
    let out = taskman(&["recognize", "--input", csv_s]);
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("against the label column"), "{text}");
    assert!(text.contains("final state STANDBY"), "{text}");
    let paper = taskman(&["recognize", "--input", csv_s, "--recognizer", "paper"]);
    assert!(String::from_utf8_lossy(&paper.stdout).contains("paper recognizer"));
}

#[test]
fn real_recording_runs_through_the_recognizer() {
    let Some(path) = shared("glove/virtualhandsharp_mock.txt") else {
        return;
    };
    let out = taskman(&[
        "recognize",
        "--input",
        path.to_str().expect("utf-8"),
        "--format",
        "virtualhand",
        "--json",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let n = String::from_utf8_lossy(&out.stdout).lines().count();
    // 300 frames at 24 fps = 12.46 s = 312 cycles of 40 ms.
    assert_eq!(n, 312);
}

#[test]
fn bad_input_names_file_line_and_column() {
    let dir = tempfile::tempdir().expect("tempdir");
    let csv = dir.path().join("bad.csv");
    let mut text = String::from("t");
    for n in handyman::Sensor::NAMES {
        text.push(',');
        text.push_str(n);
    }
    text.push_str("\n0.0");
    for i in 0..22 {
        text.push_str(if i == 5 { ",abc" } else { ",0.1" });
    }
    text.push('\n');
    std::fs::write(&csv, text).expect("write");
    let out = taskman(&["recognize", "--input", csv.to_str().expect("utf-8")]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("bad.csv:2:7"), "{err}");
    let out = taskman(&["synth", "--gesture", "2:ZRP", "--out", "/nonexistent/x.csv"]);
    assert!(String::from_utf8_lossy(&out.stderr).contains("three fingers"));
    let cfg = dir.path().join("c.toml");
    std::fs::write(&cfg, "margin = \"wide\"\n").expect("write");
    let out = taskman(&[
        "recognize",
        "--input",
        csv.to_str().expect("utf-8"),
        "--config",
        cfg.to_str().expect("utf-8"),
    ]);
    assert!(String::from_utf8_lossy(&out.stderr).contains("margin"));
}

#[test]
fn no_display_means_a_clear_error_pointing_at_the_demo() {
    let out = Command::new(env!("CARGO_BIN_EXE_taskman"))
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .output()
        .expect("run taskman");
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("display") && err.contains("taskman demo"),
        "{err}"
    );
}

#[test]
fn render_writes_a_png_or_says_why_not() {
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("scene.png");
    let out = taskman(&[
        "render",
        "--width",
        "96",
        "--height",
        "64",
        "--out",
        png.to_str().unwrap(),
    ]);
    let err = String::from_utf8_lossy(&out.stderr);
    if !out.status.success() && err.contains("no wgpu adapter") {
        assert!(
            std::env::var("TASKMAN_REQUIRE_GPU").is_err(),
            "TASKMAN_REQUIRE_GPU is set: {err}"
        );
        println!("skipped: {err}");
        return;
    }
    assert!(out.status.success(), "{err}");
    let bytes = std::fs::read(&png).unwrap();
    assert_eq!(&bytes[..4], b"\x89PNG");
    let bad = taskman(&["render", "--object", "teapot", "--out", "x.png"]);
    assert!(!bad.status.success());
    assert!(String::from_utf8_lossy(&bad.stderr).contains("teapot"));
}

#[test]
fn check_urdf_reports_fingers_and_supported_tasks() {
    let out = taskman(&["check-urdf", "builtin:dlr_hit_hand", "--json"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("one JSON object");
    let fingers = v["fingers"].as_array().expect("fingers");
    assert_eq!(fingers.len(), 5);
    assert_eq!(fingers.iter().filter(|f| f["is_thumb"] == true).count(), 1);
    assert!(
        fingers
            .iter()
            .all(|f| f["links"].as_array().is_some_and(|l| !l.is_empty()))
    );
    let tasks: Vec<&str> = v["supported_tasks"]
        .as_array()
        .expect("supported_tasks")
        .iter()
        .filter_map(|t| t.as_str())
        .collect();
    for t in ["GRASP2", "GRASP3", "GRASP5", "3:XTP", "5:ZRN", "2:YTN"] {
        assert!(tasks.contains(&t), "{t} missing from {tasks:?}");
    }
    assert!(!tasks.contains(&"2:ZRN"));
    assert_eq!(v["links"].as_u64().map(|n| n > 0), Some(true));
    // Where the object goes for each grasp: the built-in hand's 5 cm box, in front of the palm.
    for mode in ["2", "3", "5"] {
        let site = &v["grasp_sites"][mode];
        assert_eq!(
            site["width_mm"].as_f64().map(|w| w.round()),
            Some(50.0),
            "{site}"
        );
        let centre: Vec<f64> = site["centre_mm"]
            .as_array()
            .map(|c| c.iter().filter_map(serde_json::Value::as_f64).collect())
            .unwrap_or_default();
        assert!(centre.len() == 3 && centre[0] > 50.0, "{site}");
    }
}

/// The corpus folder from `TASKMAN_HAND_CORPUS` (relative to the workspace), if set.
fn corpus() -> Option<PathBuf> {
    let Some(dir) = std::env::var_os("TASKMAN_HAND_CORPUS") else {
        println!("skipped the corpus hands: TASKMAN_HAND_CORPUS is not set");
        return None;
    };
    Some(Path::new(env!("CARGO_MANIFEST_DIR")).join("..").join(dir))
}

fn json_of(out: &Output) -> serde_json::Value {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("one JSON object")
}

fn codes(v: &serde_json::Value) -> Vec<String> {
    v.as_array()
        .expect("an array")
        .iter()
        .filter_map(|t| t.as_str().map(String::from))
        .collect()
}

#[test]
fn check_urdf_verify_declares_only_what_it_measured() {
    let v = json_of(&taskman(&[
        "check-urdf",
        "builtin:dlr_hit_hand",
        "--verify",
        "--json",
    ]));
    let verified = v["verified"].as_object().expect("verified");
    let supported = codes(&v["supported_tasks"]);
    // The built-in hand's own adapter declares its pistol grip, and it works.
    for t in [
        "GRASP2",
        "GRASP3",
        "GRASP5",
        "GRASPPISTOL",
        "TRIGSQ",
        "3:XTP",
        "5:ZRN",
    ] {
        assert!(
            supported.iter().any(|s| s == t),
            "{t} missing from {supported:?}"
        );
    }
    for t in &supported {
        assert_eq!(verified[t]["ok"], true, "{t}: {}", verified[t]);
    }
    let xtp = &verified["3:XTP"];
    assert_eq!(xtp["unit"], "mm");
    let achieved = xtp["achieved"].as_f64().unwrap();
    assert!((achieved - 5.0).abs() < 1.0, "{xtp}");
    assert!(xtp["unintended"].as_f64().unwrap() < 0.5, "{xtp}");
    // Every verified task was declared; nothing else was run.
    assert_eq!(verified.len(), supported.len(), "{verified:?}");

    // A hand whose declared grasp does not close on the box: refused with what was measured.
    let Some(dir) = corpus() else { return };
    let panda = dir.join("panda_gripper/panda_gripper_glb.urdf");
    let v = json_of(&taskman(&[
        "check-urdf",
        panda.to_str().unwrap(),
        "--verify",
        "--json",
    ]));
    let supported = codes(&v["supported_tasks"]);
    for t in &supported {
        assert_eq!(v["verified"][t]["ok"], true, "{t}");
    }
    for r in v["refused"].as_array().unwrap() {
        let task = r["task"].as_str().unwrap();
        if let Some(d) = v["verified"].get(task) {
            assert_eq!(d["ok"], false, "{task}");
            assert!(
                r["reason"]
                    .as_str()
                    .unwrap()
                    .contains("verification failed"),
                "{r}"
            );
        }
    }
}

#[test]
fn scenario_runs_the_grasp_closed_loop_or_open_loop_as_asked() {
    let tasks = "GRASP3,3:XTP:15mm,3:ZRP:10deg";
    let rows = |extra: &[&str]| -> Vec<serde_json::Value> {
        let mut args = vec!["scenario", "--tasks", tasks, "--json"];
        args.extend_from_slice(extra);
        let out = taskman(&args);
        String::from_utf8_lossy(&out.stdout)
            .lines()
            .filter_map(|l| serde_json::from_str(l).ok())
            .collect()
    };
    let (closed, open) = (rows(&[]), rows(&["--open-loop"]));
    assert_eq!((closed.len(), open.len()), (3, 3), "{closed:?} {open:?}");
    assert!(closed.iter().all(|r| r["success"] == true), "{closed:?}");
    // Open loop the Z-rotation after the X-translation leaks into the other rotations.
    let unintended = |r: &serde_json::Value| r["unintended"].as_f64().unwrap();
    assert!(
        unintended(&closed[2]) < unintended(&open[2]),
        "{closed:?} {open:?}"
    );
}

/// The example outputs in `docs/new-hand.md`: each block after an `<!-- output of: taskman
/// ARGS -->` line, its lines (but `…`) found in that order in what the command prints.
#[test]
fn the_new_hand_guides_example_output_is_what_the_cli_prints() {
    let Some(corpus) = corpus() else { return };
    let doc_path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../docs/new-hand.md");
    let doc = std::fs::read_to_string(&doc_path).unwrap();
    let mut lines = doc.lines();
    let mut checked = 0;
    while let Some(line) = lines.next() {
        let Some(cmd) = line
            .strip_prefix("<!-- output of: taskman ")
            .and_then(|c| c.strip_suffix(" -->"))
        else {
            continue;
        };
        assert_eq!(lines.next(), Some("```text"), "a text block follows {line}");
        let expected: Vec<&str> = lines.by_ref().take_while(|l| *l != "```").collect();
        let corpus_dir = corpus.to_string_lossy().into_owned();
        let args: Vec<String> = cmd
            .split_whitespace()
            .map(|a| a.replacen("../shared/hands", &corpus_dir, 1))
            .collect();
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let out = taskman(&args);
        assert!(out.status.success(), "taskman {cmd}: {out:?}");
        let printed = String::from_utf8_lossy(&out.stdout).replace(&corpus_dir, "../shared/hands");
        let mut rest = printed.lines();
        for want in expected.iter().filter(|l| l.trim() != "…") {
            assert!(
                rest.any(|got| got == *want),
                "taskman {cmd}: `{want}` is not printed (in this order):\n{printed}"
            );
        }
        checked += 1;
    }
    assert!(
        checked >= 1,
        "no example output found in {}",
        doc_path.display()
    );
}
