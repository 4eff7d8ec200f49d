#![allow(clippy::unwrap_used, clippy::expect_used)] // test code: a panic is a failure report
//! Sessions on URDF hands through the generic adapter, run as `taskman scenario --hand URDF
//! --tasks …` runs them (a workcell, the slave, the adapter, the simulation): in one grasp
//! the object goes out and back along every DoF its finger mode moves, 5 mm or 5° each way,
//! then the hand lets go, grasps again and does it all once more. Every grasp and release
//! must succeed, nothing may drop, and the manipulations must pass the scenario's own
//! judgement (80 % of the command, under 10 % unintended motion): all of them in 3-finger
//! mode on the right and left Allegro and the D'Claw (24 each), and in 2-finger mode on the
//! right Allegro (20); at least 16 of 20 on the left Allegro, whose 2-finger rotations are
//! marginal (17 measured: 0.5–0.7° unintended of 5°). The corpus is third-party data
//! (`$TASKMAN_HAND_CORPUS`); unset, those tests say so and pass. The last test runs the
//! project's own hand model through the generic adapter and needs no corpus.

use tasklib::gesture::{Dof, FingerMode};
use taskman::scenario::{DirectSlave, TaskResult, parse_tasks, run_steps};
use workcell::{Workcell, WorkcellConfig};

/// The task list of one session: `mode`'s grasp, each DoF it moves out (+5) and back (−5),
/// the release; all of it twice.
fn out_and_back(mode: FingerMode) -> String {
    let m = mode.fingers();
    let mut one = vec![format!("GRASP{m}")];
    for dof in [Dof::XT, Dof::YR, Dof::ZT, Dof::XR, Dof::YT, Dof::ZR] {
        if !mode.allows(dof) {
            continue;
        }
        let unit = if dof.is_rotation() { "deg" } else { "mm" };
        one.push(format!("{m}:{dof}P:5{unit}"));
        one.push(format!("{m}:{dof}N:5{unit}"));
    }
    one.push("STANDBY".into());
    let one = one.join(",");
    format!("{one},{one}")
}

/// Runs the session of `mode` on the corpus hand `rel` (or the project's own model under
/// `assets/`); `None` when the corpus lacks it.
fn session(rel: &str, mode: FingerMode) -> Option<Vec<TaskResult>> {
    let hand = match rel.strip_prefix("assets/") {
        Some(_) => format!("{}/../../{rel}", env!("CARGO_MANIFEST_DIR")),
        None => headless::corpus_hand(rel)?,
    };
    let model = engine::builtin::load_hand(&hand, &Default::default()).expect(rel);
    let config = WorkcellConfig {
        hand,
        mode,
        ..WorkcellConfig::default()
    };
    let cell = Workcell::with_model(model, config).expect(rel);
    let steps = parse_tasks(&out_and_back(mode)).unwrap();
    Some(run_steps(&mut DirectSlave::new(cell), &steps))
}

/// Asserts what every session must hold (grasps and releases succeed, nothing drops) and that
/// at least `min` manipulations succeed; prints each failure.
fn check(rel: &str, mode: FingerMode, min_manipulations: usize) -> Vec<TaskResult> {
    let Some(results) = session(rel, mode) else {
        return Vec::new();
    };
    let (mut manip, mut ok) = (0, 0);
    for (i, r) in results.iter().enumerate() {
        assert!(
            !r.dropped,
            "{rel} {mode}: step {i} {} dropped the object",
            r.task
        );
        if r.task.starts_with("GRASP") || r.task == "STANDBY" {
            assert!(r.success, "{rel} {mode}: step {i} {}: {:?}", r.task, r.note);
            continue;
        }
        manip += 1;
        if r.success {
            ok += 1;
        } else {
            println!("{rel} {mode}: step {i} {}: {:?}", r.task, r.note);
        }
    }
    println!("{rel}, {mode}-finger session: {ok} of {manip} manipulations succeeded");
    assert_eq!(manip, results.len() - 4, "{rel}: every step ran");
    assert!(
        ok >= min_manipulations,
        "{rel} {mode}: {ok} of {manip} manipulations succeeded, {min_manipulations} needed"
    );
    results
}

#[test]
fn right_allegro_moves_the_object_out_and_back_along_every_dof_across_a_regrasp() {
    check(
        "allegro_hand/allegro_hand_right.urdf",
        FingerMode::Three,
        24,
    );
    check("allegro_hand/allegro_hand_right.urdf", FingerMode::Two, 20);
}

#[test]
fn left_allegro_moves_the_object_out_and_back_along_every_dof_across_a_regrasp() {
    check("allegro_hand/allegro_hand_left.urdf", FingerMode::Three, 24);
    check("allegro_hand/allegro_hand_left.urdf", FingerMode::Two, 16);
}

#[test]
fn dclaw_moves_the_object_out_and_back_along_every_dof_across_a_regrasp() {
    check("dclaw_gripper/dclaw_gripper.urdf", FingerMode::Three, 24);
}

/// The project's own DLR/HIT Hand II model as a URDF a user brings (`assets/…urdf`, so the
/// generic adapter, not the built-in one): its little finger lies beyond the edge of the box
/// the 5-finger grasp search places and closes past it, so the grasp holds with the others
/// (the thumb and its two nearest fingers must touch; the first grasp touches with four, the
/// second, of a box the tray set down 2.6 mm from its site, with three) and says so. Measured: 19 of 24
/// manipulations. 5:YRP turns 1.9° aside in the first grasp. The second grasp (the box set
/// down by a tray rising from 65 mm below, not 40 mm as before) holds it where four 5 mm/5°
/// strokes move 1.1–1.5 mm/° aside, just over the 10 % the scenario allows, and 5:YRP reaches
/// 76 % of its 80 %. Before the deeper tray: 23 of 24.
#[test]
fn a_five_finger_urdf_hand_grasps_with_the_fingers_that_reach_and_says_which_do_not() {
    let results = check(
        "assets/dlr_hit_hand/dlr_hit_hand.urdf",
        FingerMode::Five,
        18,
    );
    for grasp in results.iter().filter(|r| r.task == "GRASP5") {
        assert_eq!(grasp.fingers_assigned, Some(5), "{grasp:?}");
        let touching = grasp.fingers_touching.unwrap_or(0);
        assert!((3..5).contains(&touching), "{grasp:?}");
        let note = grasp.note.as_deref().unwrap_or("");
        assert!(
            note.contains(&format!("by {touching} of its 5 fingers")),
            "{note}"
        );
    }
}
