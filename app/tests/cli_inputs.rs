//! Bounded, honest inputs (#12 items 5 and 6) through the real `taskman` binary: hostile or
//! silently wrong glove traces, URDFs and configuration files are refused with one line that
//! names the file, the line and the field, and a non-zero exit — never an abort, never "0
//! samples … 100 % quiet".

#![allow(clippy::unwrap_used, clippy::expect_used)] // test code: a panic is a failure report

use std::path::{Path, PathBuf};

mod common;

use common::taskman;

/// Runs `args`, expects a failure whose one-line error contains every `needle`.
#[track_caller]
fn refused(args: &[&str], needles: &[&str]) -> String {
    let out = taskman(args);
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(!out.status.success(), "{args:?} succeeded:\n{err}");
    // A clean error exit (1), not an abort (134) or a stack overflow.
    assert_eq!(out.status.code(), Some(1), "{args:?}: {err}");
    let line = err
        .lines()
        .find(|l| l.contains("error"))
        .unwrap_or_else(|| panic!("{args:?}: no error line in:\n{err}"));
    for n in needles {
        assert!(line.contains(n), "{args:?}: `{line}` lacks `{n}`");
    }
    line.to_string()
}

fn path_str(p: &Path) -> &str {
    p.to_str().expect("utf-8 path")
}

/// A valid CSV trace of `n` rows 10 ms apart, written by `taskman synth`'s format: the
/// header line and rows from the synthetic operator.
fn synth(dir: &Path) -> (String, Vec<String>) {
    let p = dir.join("ok.csv");
    let out = taskman(&[
        "synth",
        "--gesture",
        "XTP",
        "--mode",
        "3",
        "--cycles",
        "1",
        "--seed",
        "4",
        "--rate",
        "90",
        "--out",
        path_str(&p),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&p).unwrap();
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    let header = lines.next().unwrap().to_string();
    (header, lines.map(str::to_string).collect())
}

fn with_t(row: &str, t: &str) -> String {
    let rest = row.split_once(',').map_or("", |(_, r)| r);
    format!("{t},{rest}")
}

fn write(dir: &Path, name: &str, header: &str, rows: &[String]) -> PathBuf {
    let p = dir.join(name);
    let mut text = format!("{header}\n");
    for r in rows {
        text.push_str(r);
        text.push('\n');
    }
    std::fs::write(&p, text).unwrap();
    p
}

#[test]
fn a_trace_at_1e15_s_is_refused_by_recognize_scenario_and_master() {
    let dir = tempfile::tempdir().unwrap();
    let (h, rows) = synth(dir.path());
    let rows: Vec<String> = rows[..5]
        .iter()
        .enumerate()
        .map(|(i, r)| with_t(r, &format!("{}", 1e15 + i as f64)))
        .collect();
    let p = write(dir.path(), "big_t.csv", &h, &rows);
    let p = path_str(&p);
    let needles = ["big_t.csv:2: field `t`", "past the 86400 s"];
    refused(&["recognize", "--input", p], &needles);
    refused(&["scenario", "--glove", p], &needles);
    refused(
        &[
            "master",
            "--input",
            p,
            "--connect",
            "127.0.0.1:9",
            "--insecure",
        ],
        &needles,
    );
}

#[test]
fn equal_and_nanosecond_apart_times_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let (h, rows) = synth(dir.path());
    let equal: Vec<String> = rows[..5].iter().map(|r| with_t(r, "1.0")).collect();
    let p = write(dir.path(), "equal.csv", &h, &equal);
    refused(
        &["recognize", "--input", path_str(&p)],
        &["equal.csv:3:1:", "`t`", "equal to", "at least 1 µs"],
    );
    let ns: Vec<String> = rows[..5]
        .iter()
        .enumerate()
        .map(|(i, r)| with_t(r, &format!("{:.9}", 1.0 + i as f64 * 1e-9)))
        .collect();
    let p = write(dir.path(), "ns.csv", &h, &ns);
    refused(
        &["recognize", "--input", path_str(&p)],
        &["ns.csv:3:1:", "at least 1 µs"],
    );
}

#[test]
fn header_only_and_empty_traces_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let (h, _) = synth(dir.path());
    let p = write(dir.path(), "header.csv", &h, &[]);
    refused(
        &["recognize", "--input", path_str(&p)],
        &["header.csv", "no samples"],
    );
    let p = dir.path().join("empty.txt");
    std::fs::write(&p, "").unwrap();
    refused(
        &["recognize", "--input", path_str(&p)],
        &["empty.txt", "no samples"],
    );
    refused(
        &["scenario", "--glove", path_str(&p)],
        &["empty.txt", "no samples"],
    );
}

#[test]
fn a_row_with_an_extra_field_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let (h, rows) = synth(dir.path());
    let mut rows = rows[..5].to_vec();
    rows[2] = rows[2].replacen(',', ",0.5,", 1);
    let p = write(dir.path(), "extra.csv", &h, &rows);
    refused(
        &["recognize", "--input", path_str(&p)],
        &["extra.csv:4:", "extra field"],
    );
}

#[test]
fn dev_zero_is_refused_as_trace_config_and_urdf() {
    if !Path::new("/dev/zero").exists() {
        return;
    }
    refused(
        &["recognize", "--input", "/dev/zero", "--format", "csv"],
        &["/dev/zero", "larger than 256 MiB"],
    );
    let dir = tempfile::tempdir().unwrap();
    let (h, rows) = synth(dir.path());
    let p = write(dir.path(), "ok2.csv", &h, &rows);
    refused(
        &[
            "recognize",
            "--input",
            path_str(&p),
            "--config",
            "/dev/zero",
        ],
        &["/dev/zero", "larger than 1 MiB"],
    );
    refused(
        &["check-urdf", "/dev/zero"],
        &["/dev/zero", "URDF file is larger than 64 MiB"],
    );
}

#[test]
fn hostile_urdfs_are_refused_by_check_urdf() {
    let dir = tempfile::tempdir().unwrap();
    let deep = dir.path().join("deep.urdf");
    let n = 200_000;
    std::fs::write(
        &deep,
        format!(
            "<robot name=\"t\">\n<link name=\"a\">{}{}</link></robot>\n",
            "<x>".repeat(n),
            "</x>".repeat(n)
        ),
    )
    .unwrap();
    refused(
        &["check-urdf", path_str(&deep)],
        &["deep.urdf:2:", "nested more than 256"],
    );
    let robt = dir.path().join("robt.urdf");
    std::fs::write(&robt, "<robt name=\"t\"><link name=\"a\"/></robt>\n").unwrap();
    refused(
        &["check-urdf", path_str(&robt)],
        &["robt.urdf:1:", "expected `<robot>`"],
    );
    let mut chain = String::from("<robot name=\"c\">\n");
    for i in 0..20_000 {
        chain.push_str(&format!("<link name=\"l{i}\"/>\n"));
    }
    for i in 1..20_000 {
        chain.push_str(&format!(
            "<joint name=\"j{i}\" type=\"revolute\"><parent link=\"l{}\"/><child link=\"l{i}\"/>\
             <axis xyz=\"0 0 1\"/><limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint>\n",
            i - 1
        ));
    }
    chain.push_str("</robot>\n");
    let p = dir.path().join("chain.urdf");
    std::fs::write(&p, chain).unwrap();
    refused(
        &["check-urdf", path_str(&p)],
        &["chain.urdf", "more than 10000 links"],
    );
    let far = dir.path().join("far.urdf");
    std::fs::write(
        &far,
        "<robot name=\"f\">\n<link name=\"a\"/>\n<link name=\"b\"/>\n<joint name=\"j\" type=\"revolute\">\
         <origin xyz=\"1e308 0 0\"/><parent link=\"a\"/><child link=\"b\"/><axis xyz=\"0 0 1\"/>\
         <limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint>\n</robot>\n",
    )
    .unwrap();
    refused(
        &["check-urdf", path_str(&far)],
        &["far.urdf:4:", "joint \"j\"", "origin xyz"],
    );
}
