//! What the `taskman` binary tells a user (#12 items 7–10), run as a user runs it: a failed
//! job exits non-zero with one clear sentence on standard error; no Rust debug text in what
//! it prints; messages that say what is wrong; one `--hand`/`--hand-toml` pair and one
//! `--object` vocabulary on every command that takes a hand.

#![allow(clippy::unwrap_used, clippy::expect_used)] // test code: a panic is a failure report

use std::path::Path;
use std::process::{Command, Output};

mod common;

use common::taskman;

fn stdout(out: &Output) -> String {
    String::from_utf8_lossy(&out.stdout).into_owned()
}

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// Exit status 1 and one `taskman: error: …` line on standard error that contains `needle`.
fn fails_saying(out: &Output, needle: &str) -> String {
    let err = stderr(out);
    assert_eq!(out.status.code(), Some(1), "{err}");
    let errors: Vec<&str> = err
        .lines()
        .filter(|l| l.starts_with("taskman: error"))
        .collect();
    assert_eq!(errors.len(), 1, "one error sentence: {err}");
    assert!(errors[0].contains(needle), "`{needle}` not in: {err}");
    err
}

/// Text a Rust `Debug` impl writes and a sentence never does.
fn assert_no_debug_text(text: &str) {
    for pattern in [
        "Some(",
        "None",
        " { ",
        "CycleReport",
        "InSync",
        "Manipulate {",
    ] {
        assert!(
            !text.contains(pattern),
            "debug text `{pattern}` in the output:\n{text}"
        );
    }
}

#[test]
fn a_scenario_with_a_failed_task_exits_1_after_its_summary() {
    // A manipulation with nothing grasped fails; the run goes on and reports every task.
    let out = taskman(&["scenario", "--tasks", "3:XTP:5mm,GRASP3"]);
    let err = fails_saying(&out, "1 of 2 tasks failed");
    let text = stdout(&out);
    assert!(text.contains("1/2 tasks succeeded"), "{text}\n{err}");
    assert!(
        text.contains("slave in STANDBY refuses 3:XTP: nothing grasped"),
        "{text}"
    );
    assert_no_debug_text(&text);
}

#[test]
fn a_scenario_reports_how_much_of_the_command_was_reached_and_the_workspace_limit() {
    let out = taskman(&["scenario", "--tasks", "GRASP3,3:XTP:5mm", "--json"]);
    let rows: Vec<serde_json::Value> = stdout(&out)
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(rows.len(), 2, "{rows:?}");
    assert!(rows[0]["reached"].is_null(), "a grasp commands no amount");
    let reached = rows[1]["reached"].as_f64().unwrap();
    let achieved = rows[1]["achieved"].as_f64().unwrap();
    assert!((reached - achieved / 5.0).abs() < 1e-3, "{}", rows[1]);
    assert!(rows[1]["workspace_limit"].is_boolean(), "{}", rows[1]);
    assert!(rows[1]["object_held_back"].is_boolean(), "{}", rows[1]);
    // A command far beyond the grasp's reach is stopped at the workspace's edge, reported,
    // and a move of more than 3 mm there is the task done.
    let out = taskman(&["scenario", "--tasks", "GRASP3,3:YTP:40mm", "--json"]);
    let last: serde_json::Value =
        serde_json::from_str(stdout(&out).lines().last().unwrap()).unwrap();
    assert_eq!(last["workspace_limit"], true, "{last}");
    assert!(last["reached"].as_f64().unwrap() < 0.8, "{last}");
    assert_eq!(last["success"], true, "{last}");
    assert!(
        last["note"]
            .as_str()
            .unwrap()
            .contains("the grasp's workspace ends there"),
        "{last}"
    );
    // The same in the table, in words.
    let out = taskman(&["scenario", "--tasks", "GRASP3,3:XTP:5mm"]);
    let text = stdout(&out);
    let header = text.lines().next().unwrap();
    assert!(
        header.contains("reached") && header.contains("limit"),
        "{text}"
    );
    assert_no_debug_text(&text);
}

#[test]
fn scenario_help_states_the_success_rule() {
    let out = taskman(&["scenario", "--help"]);
    let text = stdout(&out);
    assert!(out.status.success(), "{}", stderr(&out));
    for needle in ["80 %", "workspace", "exit with status 1"] {
        assert!(text.contains(needle), "`{needle}` not in --help:\n{text}");
    }
}

#[test]
fn a_screenshot_that_cannot_be_saved_fails_before_the_window_opens() {
    let out = Command::new(env!("CARGO_BIN_EXE_taskman"))
        .args(["window", "--screenshot", "/nonexistent/x.png"])
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .output()
        .unwrap();
    let err = fails_saying(&out, "cannot save the screenshot there");
    assert!(err.contains("/nonexistent"), "{err}");
}

#[test]
fn a_cyberglove_port_that_does_not_exist_fails_at_once() {
    let out = taskman(&[
        "master",
        "--connect",
        "127.0.0.1:9",
        "--input",
        "cyberglove:/nonexistent/ttyUSB0",
        "--duration",
        "30",
    ]);
    fails_saying(&out, "no serial port at /nonexistent/ttyUSB0");
    assert!(stdout(&out).is_empty(), "no status lines: {}", stdout(&out));
}

#[test]
fn a_glove_that_never_connects_fails_the_session_and_says_why() {
    // /dev/null exists but is no serial port: the driver keeps trying; the master holds.
    let out = taskman(&[
        "master",
        "--connect",
        "127.0.0.1:9",
        "--insecure",
        "--input",
        "cyberglove:/dev/null",
        "--duration",
        "1.5",
    ]);
    let err = fails_saying(&out, "the glove was disconnected at the end of the session");
    assert!(err.contains("cannot open /dev/null"), "{err}");
}

#[test]
fn bad_task_codes_and_amounts_say_what_is_wrong() {
    let out = taskman(&["scenario", "--tasks", "GRASP4"]);
    let err = fails_saying(&out, "unknown grasp");
    assert!(!err.contains("finger mode"), "{err}");
    let out = taskman(&["scenario", "--tasks", "XTP"]);
    fails_saying(&out, "a manipulation needs a finger mode, e.g. 3:XTP");
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("x.csv");
    let out = taskman(&[
        "synth",
        "--gesture",
        "BOGUS",
        "--out",
        csv.to_str().unwrap(),
    ]);
    let err = fails_saying(&out, "unknown gesture code");
    assert!(!err.contains("finger mode"), "{err}");
    let out = taskman(&["scenario", "--tasks", "3:XTP:9999mm"]);
    let err = fails_saying(&out, "at most 3000 mm");
    assert!(!err.contains("positive"), "{err}");
}

#[test]
fn a_trace_of_unknown_extension_points_to_the_format_option_the_command_has() {
    let dir = tempfile::tempdir().unwrap();
    let dat = dir.path().join("x.dat");
    std::fs::write(&dat, "not a trace\n").unwrap();
    let dat = dat.to_str().unwrap();
    let out = taskman(&["scenario", "--glove", dat]);
    fails_saying(&out, "--format csv or virtualhand");
    // … and scenario has that option: the file is read as CSV (and is no CSV).
    let out = taskman(&["scenario", "--glove", dat, "--format", "csv"]);
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(!err.contains("cannot tell the trace format"), "{err}");
    let out = taskman(&["recognize", "--input", dat]);
    fails_saying(&out, "--format csv or virtualhand");
}

/// The `--help` of every command that takes a hand.
const HAND_COMMANDS: [&[&str]; 7] = [
    &["window"],
    &["slave"],
    &["scenario"],
    &["bench", "sim"],
    &["render"],
    &["check-urdf"],
    &["hand-emulator"],
];

#[test]
fn every_command_that_takes_a_hand_has_the_same_hand_and_object_options() {
    let help = |cmd: &[&str]| {
        let mut args = cmd.to_vec();
        args.push("--help");
        let out = taskman(&args);
        assert!(out.status.success(), "{cmd:?}: {}", stderr(&out));
        stdout(&out)
    };
    let has_option =
        |text: &str, option: &str| text.lines().any(|l| l.trim_start().starts_with(option));
    // The `--object` option and its values, as `--help` lists them.
    let objects = |text: &str| -> Option<String> {
        let mut lines = text
            .lines()
            .skip_while(|l| !l.trim_start().starts_with("--object <OBJECT>"));
        let first = lines.next()?;
        let rest: Vec<&str> = lines
            .take_while(|l| !l.trim_start().starts_with("- spacemouse:"))
            .collect();
        Some(format!("{first}\n{}", rest.join("\n")))
    };
    let reference = help(&["scenario"]);
    assert!(
        objects(&reference).is_some_and(|o| o.contains("- pistol:")),
        "{reference}"
    );
    for cmd in HAND_COMMANDS {
        let text = help(cmd);
        assert!(has_option(&text, "--hand <HAND>"), "{cmd:?}:\n{text}");
        assert!(has_option(&text, "--hand-toml <FILE>"), "{cmd:?}:\n{text}");
        // bench sim's scene has its own object (the box).
        if cmd != ["bench", "sim"] && cmd != ["check-urdf"] {
            assert_eq!(objects(&text), objects(&reference), "{cmd:?}:\n{text}");
        }
    }
}

#[test]
fn the_hand_toml_is_read_wherever_a_hand_is() {
    let urdf =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/dlr_hit_hand/dlr_hit_hand.urdf");
    let urdf = urdf.to_str().unwrap();
    for args in [
        &["check-urdf", "--hand", urdf][..],
        &["render", "--hand", urdf, "--out", "/nonexistent/x.png"][..],
        &["scenario", "--hand", urdf, "--tasks", "GRASP3"][..],
    ] {
        let mut args = args.to_vec();
        args.extend(["--hand-toml", "/nonexistent/hand.toml"]);
        let out = taskman(&args);
        let err = stderr(&out);
        assert_eq!(out.status.code(), Some(1), "{args:?}: {err}");
        assert!(err.contains("/nonexistent/hand.toml"), "{args:?}: {err}");
    }
    // The path as the first argument of check-urdf is the same as --hand; both is an error.
    let out = taskman(&["check-urdf", urdf, "--hand", urdf]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
}

#[test]
fn bench_link_without_json_prints_sentences() {
    let out = taskman(&["bench", "link", "--script", "FORM3,GRASP3,STANDBY"]);
    let text = stdout(&out);
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(text.contains("commands in"), "{text}");
    assert!(text.contains("round trip: p50"), "{text}");
    assert_no_debug_text(&text);
    assert!(!text.contains("Report"), "{text}");
}

#[test]
fn urdf_values_are_quoted_as_the_file_writes_them() {
    let dir = tempfile::tempdir().unwrap();
    let urdf = |joint_xyz: &str, box_size: &str| {
        let path = dir.path().join("hand.urdf");
        std::fs::write(
            &path,
            format!(
                r#"<robot name="r"><link name="a"/><link name="b"><visual><geometry><box size="{box_size}"/></geometry></visual></link><joint name="j" type="revolute"><parent link="a"/><child link="b"/><origin xyz="{joint_xyz}"/><axis xyz="0 0 1"/><limit lower="0" upper="1" effort="1" velocity="1"/></joint></robot>"#
            ),
        )
        .unwrap();
        taskman(&["check-urdf", path.to_str().unwrap()])
    };
    let err = fails_saying(
        &urdf("1e308 0 0", "0.1 0.1 0.1"),
        r#"origin xyz "1e308 0 0""#,
    );
    assert!(!err.contains('['), "{err}");
    let err = fails_saying(
        &urdf("5000 0 0", "0.1 0.1 0.1"),
        r#"origin xyz "5000 0 0": 5000 m is beyond"#,
    );
    assert!(!err.contains('['), "{err}");
    let err = fails_saying(
        &urdf("0 0 0", "0.1 -1 0.1"),
        r#"box size must be positive: "0.1 -1 0.1""#,
    );
    assert!(!err.contains('['), "{err}");
}

#[test]
fn bench_sim_says_what_happened_to_the_object_in_words() {
    let out = taskman(&["bench", "sim", "--seconds", "0.3"]);
    let text = stdout(&out);
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(text.contains("the object stayed held"), "{text}");
    assert!(!text.contains("true") && !text.contains("false"), "{text}");
}

/// `taskman ARGS` under a virtual X server, or `None` (said) where `xvfb-run` is missing.
fn under_xvfb(args: &[&str]) -> Option<Output> {
    let run = Command::new("xvfb-run")
        .arg("-a")
        .arg(env!("CARGO_BIN_EXE_taskman"))
        .args(args)
        .output();
    match run {
        Ok(out) => Some(out),
        Err(e) => {
            println!("skipped: xvfb-run: {e}");
            None
        }
    }
}

#[test]
fn a_screenshot_the_window_cannot_write_fails_after_it_closes() {
    let dir = tempfile::tempdir().unwrap();
    let good = dir.path().join("shot.png");
    let Some(out) = under_xvfb(&[
        "window",
        "--frames",
        "5",
        "--screenshot",
        good.to_str().unwrap(),
    ]) else {
        return;
    };
    if !out.status.success() && stderr(&out).contains("wgpu") {
        println!("skipped: no wgpu adapter under Xvfb: {}", stderr(&out));
        return;
    }
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(good.exists());
    // /proc exists, but no file can be made in it: found only when the window saves.
    let out = under_xvfb(&["window", "--frames", "5", "--screenshot", "/proc/x.png"]).unwrap();
    fails_saying(&out, "--screenshot /proc/x.png: no screenshot was saved");
}
