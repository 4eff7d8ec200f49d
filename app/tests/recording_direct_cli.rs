//! Recordings of sessions with no master or link, through the real binary, on the built-in
//! hand and a URDF hand (Allegro): `scenario --tasks … --record` holds the slave's task
//! inputs, states, joints and object and nothing it had no data for (no glove, cycles or
//! wire), and `recognize`/`scenario --glove` refuse it with a sentence; `scenario --control
//! joint --record` holds the glove angles it executed, which replay into the same grasps.

#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use std::collections::BTreeSet;

use common::taskman;
use recording::{JointStateMsg, Reader, StateMsg, TaskInputMsg, Topic};

fn ok(out: &std::process::Output) -> String {
    assert!(
        out.status.success(),
        "{}\n{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

fn channels(r: &Reader) -> BTreeSet<&str> {
    r.channels().iter().map(String::as_str).collect()
}

#[test]
fn a_task_list_recording_holds_the_slave_side_and_no_glove() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("tasks.mcap");
    let p = path.to_str().unwrap();
    for hand in common::hands() {
        // Twice in a row into the same file: each run replaces it with its own session.
        for round in 0..2 {
            let list = if round == 0 {
                "GRASP3,3:XTP:10mm,STANDBY"
            } else {
                "GRASP3,3:ZRN:15deg,STANDBY"
            };
            ok(&taskman(&[
                "scenario", "--hand", &hand, "--tasks", list, "--record", p, "--json",
            ]));
            let r = Reader::open(&path).unwrap();
            assert!(r.damage().is_none(), "{hand}: {:?}", r.damage());
            assert_eq!(
                channels(&r),
                BTreeSet::from([
                    "/slave/state",
                    "/slave/task_input",
                    "/slave/joint_targets",
                    "/slave/joint_states",
                    "/slave/adapter_phase",
                    "/object",
                    "/tf",
                    "/object/scene",
                ]),
                "{hand}: what a task list has, and nothing else"
            );
            assert_eq!(r.metadata().get("tasks").map(String::as_str), Some(list));
            assert!(r.metadata()["object"].starts_with("simulated"), "{hand}");
            let inputs: Vec<(u64, TaskInputMsg)> = r.decode(Topic::TaskInput).unwrap();
            let states: Vec<String> = inputs.iter().map(|(_, m)| m.state.clone()).collect();
            let (manip, dof, amount) = if round == 0 {
                ("3:XTP", 1, 10.0)
            } else {
                ("3:ZRN", 4, -15.0)
            };
            for s in ["GRASP3", manip, "STANDBY"] {
                assert!(states.iter().any(|x| x == s), "{hand}: {s} in {states:?}");
            }
            let peak = inputs
                .iter()
                .map(|(_, m)| m.targets[dof])
                .fold(0.0f32, |a, b| if b.abs() > a.abs() { b } else { a });
            assert!(
                (peak - amount).abs() < 1e-3,
                "{hand}: the commanded target {peak}"
            );
            let slave: Vec<(u64, StateMsg)> = r.decode(Topic::SlaveState).unwrap();
            assert_eq!(slave[0].1.state, "GRASP3", "{hand}");
            let joints: Vec<(u64, JointStateMsg)> = r.decode(Topic::JointStates).unwrap();
            let targets = r.count(Topic::JointTargets);
            assert!(joints.len() > 100 && joints.len() == targets, "{hand}");
            let n = joints[0].1.name.len();
            assert!(n >= 12, "{hand}: {n} joints");
            assert!(joints.iter().all(|(_, j)| j.position.len() == n));
            assert_eq!(r.count(Topic::Object), joints.len(), "{hand}");
        }
        // No glove channel: a replay says so in a sentence and fails.
        for cmd in [
            vec!["recognize", "--input", p],
            vec!["scenario", "--hand", &hand, "--glove", p],
        ] {
            let out = taskman(&cmd);
            let err = String::from_utf8_lossy(&out.stderr);
            assert_eq!(out.status.code(), Some(1), "{cmd:?}: {err}");
            assert!(
                err.contains("tasks.mcap: the recording has no glove samples (/glove)")
                    && !err.contains("panicked"),
                "{cmd:?}: {err}"
            );
        }
    }
}

#[test]
fn a_joint_space_recording_holds_the_glove_it_executed_and_replays_into_the_same_grasps() {
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("f.mcap");
    let r = dir.path().join("r.mcap");
    let (f_s, r_s) = (f.to_str().unwrap(), r.to_str().unwrap());
    for hand in common::hands() {
        let first = ok(&taskman(&[
            "scenario",
            "--hand",
            &hand,
            "--control",
            "joint",
            "--synthetic",
            "5",
            "--script",
            "GRASP3,STANDBY,GRASP3,STANDBY",
            "--record",
            f_s,
            "--json",
        ]));
        assert!(first.lines().count() >= 2, "{hand}: two grasps: {first}");
        let second = ok(&taskman(&[
            "scenario",
            "--hand",
            &hand,
            "--control",
            "joint",
            "--glove",
            f_s,
            "--record",
            r_s,
            "--json",
        ]));
        assert_eq!(first, second, "{hand}: the replay grasps as the original");
        let (rf, rr) = (Reader::open(&f).unwrap(), Reader::open(&r).unwrap());
        assert_eq!(
            channels(&rf),
            BTreeSet::from([
                "/glove",
                "/slave/joint_targets",
                "/slave/joint_states",
                "/slave/adapter_phase",
                "/object",
                "/tf",
                "/object/scene",
            ]),
            "{hand}: no tasks, master or link in joint space"
        );
        assert_eq!(rf.metadata()["control"], "joint");
        let glove = |r: &Reader| {
            r.decode::<recording::GloveMsg>(Topic::Glove)
                .unwrap()
                .into_iter()
                .map(|(_, g)| g)
                .collect::<Vec<_>>()
        };
        assert_eq!(glove(&rf), glove(&rr), "{hand}: the same angles again");
        assert!(glove(&rf).len() > 200, "{hand}");
        // 100 control cycles a second over the trace's samples at 100 Hz.
        let cycles = rf.count(Topic::JointStates);
        assert!(
            cycles.abs_diff(glove(&rf).len()) <= 1,
            "{hand}: {cycles} cycles"
        );
    }
}
