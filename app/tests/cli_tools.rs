//! What helps a user find their way: examples in every `--help`, the recognizer's
//! configuration printed for `--config`, the CyberGlove emulator as a command, and progress
//! lines on a standard error that is not a terminal.

#![allow(clippy::unwrap_used, clippy::expect_used)] // test code: a panic is a failure report

use std::io::{BufRead, BufReader};
use std::path::Path;
use std::process::{Command, Output, Stdio};
use std::time::Duration;

use clap::CommandFactory;
use handyman::glove::calibration::Calibration;
use handyman::recognizer::{HandymanConfig, RecognizerKind};
use inputs::emulator::{raw_from_sample, raw_from_trace};

mod common;

use common::taskman;

fn stdout(out: &Output) -> String {
    assert!(
        out.status.success(),
        "taskman failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// Every subcommand (and sub-subcommand) with the examples its help ends with.
fn examples_of(cmd: &clap::Command, path: &str, out: &mut Vec<(String, Vec<String>)>) {
    for sub in cmd.get_subcommands() {
        let name = format!("{path} {}", sub.get_name());
        let lines: Vec<String> = sub
            .get_after_help()
            .map(|h| h.to_string())
            .unwrap_or_default()
            .lines()
            .skip_while(|l| *l != "Examples:")
            .skip(1)
            .map(|l| l.trim().to_string())
            .collect();
        // `--help` prints the long text when there is one: it must end with them too.
        if let Some(long) = sub.get_after_long_help() {
            let long = long.to_string();
            assert!(
                long.trim_end()
                    .ends_with(lines.last().map_or("", String::as_str)),
                "`{name} --help` (after_long_help) does not end with its examples:\n{long}"
            );
        }
        out.push((name.clone(), lines));
        examples_of(sub, &name, out);
    }
}

#[test]
fn every_subcommands_help_ends_with_two_or_three_examples() {
    let mut all = Vec::new();
    examples_of(&taskman::cli::Cli::command(), "taskman", &mut all);
    assert!(all.len() >= 12, "{all:?}");
    for (name, lines) in &all {
        assert!(
            (2..=3).contains(&lines.len()),
            "`{name} --help` should end with 2–3 examples (app/src/cli/examples.rs), has {lines:?}"
        );
        for l in lines {
            assert!(
                l.contains("taskman "),
                "`{name}`: the example `{l}` runs no taskman command"
            );
        }
        assert!(
            lines.iter().any(|l| l.contains(name.as_str())),
            "`{name}`: no example runs `{name}`: {lines:?}"
        );
    }
    // And the binary's `--help` prints them last.
    for (name, lines) in &all {
        let mut args: Vec<&str> = name.split(' ').skip(1).collect();
        args.push("--help");
        let help = stdout(&taskman(&args));
        let tail: Vec<String> = help
            .trim_end()
            .lines()
            .rev()
            .take(lines.len())
            .map(|l| l.trim().to_string())
            .collect();
        let want: Vec<String> = lines.iter().rev().cloned().collect();
        assert_eq!(
            tail, want,
            "`{name} --help` does not end with its examples:\n{help}"
        );
    }
}

#[test]
fn the_printed_config_is_what_config_reads() {
    let dir = tempfile::tempdir().unwrap();
    let toml = dir.path().join("handyman.toml");
    std::fs::write(&toml, stdout(&taskman(&["recognize", "--print-config"]))).unwrap();
    assert_eq!(
        HandymanConfig::load(&toml).unwrap(),
        HandymanConfig::default()
    );

    // The file drives `recognize` exactly as the defaults do.
    let csv = dir.path().join("xtp.csv");
    let csv_s = csv.to_str().unwrap();
    stdout(&taskman(&[
        "synth",
        "--gesture",
        "XTP",
        "--mode",
        "3",
        "--cycles",
        "2",
        "--seed",
        "4",
        "--out",
        csv_s,
    ]));
    let toml_s = toml.to_str().unwrap();
    let plain = stdout(&taskman(&["recognize", "--input", csv_s, "--mode", "3"]));
    let configured = stdout(&taskman(&[
        "recognize",
        "--input",
        csv_s,
        "--mode",
        "3",
        "--config",
        toml_s,
    ]));
    assert_eq!(plain, configured);

    // What is printed is the configuration in force: --recognizer over --config.
    let paper = dir.path().join("paper.toml");
    let text = stdout(&taskman(&[
        "recognize",
        "--config",
        toml_s,
        "--recognizer",
        "paper",
        "--print-config",
    ]));
    std::fs::write(&paper, text).unwrap();
    let cfg = HandymanConfig::load(&paper).unwrap();
    assert_eq!(cfg.recognizer, RecognizerKind::Paper);
    assert_eq!(
        HandymanConfig {
            recognizer: RecognizerKind::Robust,
            ..cfg
        },
        HandymanConfig::default()
    );
}

#[test]
fn recognize_without_input_or_print_config_says_what_it_needs() {
    let out = taskman(&["recognize"]);
    assert!(!out.status.success());
    assert!(
        String::from_utf8_lossy(&out.stderr).contains("--input"),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// Kills the child when the test ends, however it ends.
struct Child(std::process::Child);

impl Drop for Child {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

#[test]
fn the_glove_emulator_serves_its_trace_to_the_cyberglove_driver() {
    let script = "FORM3,GRASP3,STANDBY";
    let dir = tempfile::tempdir().unwrap();
    let link = dir.path().join("glove");
    let mut child = Child(
        Command::new(env!("CARGO_BIN_EXE_taskman"))
            .args(["glove-emulator", "--script", script, "--seed", "4"])
            .arg("--link")
            .arg(&link)
            .stdout(Stdio::piped())
            .spawn()
            .unwrap(),
    );
    let mut lines = BufReader::new(child.0.stdout.take().unwrap()).lines();
    let spec = lines
        .by_ref()
        .map_while(Result::ok)
        .find_map(|l| {
            l.strip_prefix("Use it with: --input cyberglove:")
                .map(str::to_string)
        })
        .expect("the emulator prints the path to use");
    assert_eq!(Path::new(&spec), link);

    // The real driver reads the emulated glove: the raw bytes of consecutive frames of the
    // synthetic operator's trace.
    let trace = taskman::cli::session::session_trace(script, 4, 100.0).unwrap();
    let cal = Calibration::nominal_raw();
    let frames = raw_from_trace(&trace.samples, &cal).unwrap();
    let glove = inputs::CyberGlove::open_spec(&spec).unwrap();
    let got: Vec<_> = (0..30)
        .map(|_| {
            let s = glove
                .recv_timeout(Duration::from_secs(10))
                .expect("a sample from the emulated glove");
            raw_from_sample(&s, &cal)
        })
        .collect();
    let first = frames
        .iter()
        .position(|f| *f == got[0])
        .expect("the first record is a frame of the trace");
    for (k, raw) in got.iter().enumerate() {
        assert_eq!(*raw, frames[(first + k) % frames.len()], "record {k}");
    }
    // Stopped, it has said what it saw (the rest of its output ends there).
    drop(glove);
    child.0.kill().unwrap();
    child.0.wait().unwrap();
    assert!(
        lines
            .map_while(Result::ok)
            .any(|l| l.starts_with("A host started streaming")),
        "the emulator reports the driver's stream"
    );
}

#[test]
fn long_work_prints_progress_lines_when_stderr_is_not_a_terminal() {
    let out = taskman(&[
        "scenario",
        "--synthetic",
        "3",
        "--script",
        "FORM3,GRASP3,STANDBY",
        "--json",
    ]);
    let err = String::from_utf8_lossy(&out.stderr);
    let progress: Vec<&str> = err
        .lines()
        .filter(|l| l.starts_with("glove samples: "))
        .collect();
    let percents: Vec<String> = (1..=10).map(|t| format!("{} %", t * 10)).collect();
    assert_eq!(progress.len(), 10, "{err}");
    for (line, p) in progress.iter().zip(&percents) {
        assert!(line.contains(p.as_str()), "{line} should say {p}");
    }
    // Standard output stays one JSON object per line.
    for l in String::from_utf8_lossy(&out.stdout).lines() {
        serde_json::from_str::<serde_json::Value>(l).unwrap();
    }
}
