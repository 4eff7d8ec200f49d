//! `taskman scenario --control joint` through the binary: a glove trace that closes on the box,
//! holds and opens twice drives the built-in hand in joint space; each grasp is reported.
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use handyman::glove::csv::write_csv;
use handyman::poses::{grasp_pose, open_hand};
use handyman::{GloveSample, Sensor};
use tasklib::gesture::GraspKind;

/// Two rounds at 100 Hz: open 0.5 s, close over 0.3 s into a squeeze, hold 2 s, open over 0.5 s.
fn trace() -> Vec<GloveSample> {
    let open = open_hand();
    let mut closed = grasp_pose(GraspKind::Five);
    for s in [
        Sensor::ThumbMcp,
        Sensor::ThumbIp,
        Sensor::IndexMcp,
        Sensor::IndexPip,
        Sensor::MiddleMcp,
        Sensor::MiddlePip,
    ] {
        closed[s.index()] += 0.45;
    }
    let mut poses = Vec::new();
    for _ in 0..2 {
        poses.extend(std::iter::repeat_n(open, 50));
        poses.extend((0..=30).map(|i| blend(&open, &closed, i as f32 / 30.0)));
        poses.extend(std::iter::repeat_n(closed, 200));
        poses.extend((0..=50).map(|i| blend(&closed, &open, i as f32 / 50.0)));
    }
    poses.extend(std::iter::repeat_n(open, 50));
    poses
        .into_iter()
        .enumerate()
        .map(|(i, values)| GloveSample {
            t: i as f64 * 0.01,
            values,
        })
        .collect()
}

fn blend(a: &[f32; 22], b: &[f32; 22], share: f32) -> [f32; 22] {
    std::array::from_fn(|i| a[i] + (b[i] - a[i]) * share)
}

#[test]
fn scenario_control_joint_grasps_holds_and_opens_twice() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("squeeze.csv");
    write_csv(&path, &trace(), None).unwrap();
    let out = common::taskman(&[
        "scenario",
        "--glove",
        path.to_str().unwrap(),
        "--control",
        "joint",
        "--mode",
        "5",
        "--json",
    ]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{stdout}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let grasps: Vec<serde_json::Value> = stdout
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(grasps.len(), 2, "{stdout}");
    for g in &grasps {
        assert_eq!(g["held"], true, "{g}");
        assert!(
            g["held_seconds"].as_f64().unwrap() > 1.5,
            "held through the hold: {g}"
        );
        assert!(g["seconds"].as_f64().unwrap() > 2.0, "{g}");
    }
    let refused = common::taskman(&["scenario", "--tasks", "GRASP3", "--control", "joint"]);
    assert!(!refused.status.success());
    assert!(
        String::from_utf8_lossy(&refused.stderr).contains("--glove FILE or --synthetic SEED"),
        "a task list has no glove angles"
    );
}
