//! Mimic followers that their coupling drives past their own limits, on the corpus hands
//! that have them: they stop at their limits while their leaders go on
//! (`engine::kinematics::Coupling`), in the workcell a scenario runs and in `check-urdf
//! --verify`'s verification.
//!
//! - The Schunk SVH left model's `left_hand_j5` follows the thumb opposition with the right
//!   hand's sign (`[0, 0.988]` against its limits `[−0.988, 0]`): it stays at 0 while the
//!   opposition moves, and `--verify` refuses the 5-finger grasp naming it.
//! - The Ability hand's `*_q2` follow `*_q1` × 1.0585 + 0.7235, 0.282 rad past their upper
//!   limit 2.6586 once `*_q1` passes 1.828: closed on air, the `q1` go on to their own limit and
//!   the `q2` rest on theirs.
//!
//! Unset, `TASKMAN_HAND_CORPUS` skips them, saying so.

#![allow(clippy::unwrap_used, clippy::expect_used)] // test code: a panic is a failure report

use std::collections::HashMap;

use headless::corpus_hand;
use tasklib::gesture::GraspKind;
use tasklib::{FingerMode, Gesture};
use taskman::scenario::{DirectSlave, TaskStep, run_steps, verify};
use workcell::{ObjectKind, Workcell, WorkcellConfig};

/// Room for the solver's coupling error (rad).
const TOLERANCE: f32 = 2e-3;

fn load(hand: &str) -> engine::HandModel {
    engine::builtin::load_hand(hand, &Default::default()).expect(hand)
}

/// `check-urdf --verify`'s verdicts on `hand`: (code, ok, note).
fn verdicts(hand: &str, model: &engine::HandModel) -> Vec<(String, bool, String)> {
    let adapter = workcell::hand::adapter_for(hand, model, None).expect(hand);
    let base = WorkcellConfig {
        hand: hand.to_string(),
        ..WorkcellConfig::default()
    };
    let v = verify(model, &base, &adapter.supported_tasks(), &mut |_, _, _| {}).expect(hand);
    v.verdicts
        .iter()
        .map(|(code, d)| (code.clone(), d.ok, d.note.clone()))
        .collect()
}

/// Every movable joint's position in the cell's simulation, by name.
fn positions(d: &DirectSlave) -> HashMap<String, f32> {
    d.cell()
        .sim()
        .expect("a simulated cell")
        .all_joint_positions()
        .into_iter()
        .collect()
}

/// Runs `steps` one at a time; after each, every joint's position and whether it succeeded.
fn run_each(d: &mut DirectSlave, steps: &[TaskStep]) -> Vec<(bool, String, HashMap<String, f32>)> {
    steps
        .iter()
        .map(|s| {
            let r = run_steps(d, std::slice::from_ref(s)).remove(0);
            (r.success, r.note.unwrap_or_default(), positions(d))
        })
        .collect()
}

fn step(task: Gesture) -> TaskStep {
    TaskStep { task, amount: 0.0 }
}

fn cell(
    model: &engine::HandModel,
    hand: &str,
    object: ObjectKind,
    mode: FingerMode,
) -> DirectSlave {
    let config = WorkcellConfig {
        hand: hand.to_string(),
        object,
        mode,
        ..WorkcellConfig::default()
    };
    DirectSlave::new(Workcell::with_model(model.clone(), config).expect(hand))
}

/// The j5 limits `[-0.98786, 0]`, widened by the solver's room.
fn j5_in_limits(j5: f32) -> bool {
    (-0.98786 - TOLERANCE..=TOLERANCE).contains(&j5)
}

/// As published the left SVH's palm part under the ring and little fingers stays flat (j5 on
/// its stop at 0) while the opposition turns: the 5-finger grasp holds the box with only the
/// thumb and two fingers on it (3 of 5), so `--verify` refuses GRASP5 (a whole-hand grasp may
/// leave out one finger, not two), naming j5 and its limit in the measured reason, and keeps GRASP2 and GRASP3, which a grasp–release–grasp cycle
/// runs with j5 in its limits. With the multiplier fixed to −1 (a copy of the model in a
/// temporary folder) nothing rests on a stop and GRASP5 verifies.
#[test]
fn svh_left_palm_joint_stays_on_its_stop_and_the_five_finger_grasp_is_refused_naming_it() {
    let Some(hand) = corpus_hand("schunk_svh_hand/schunk_svh_hand_left.urdf") else {
        return;
    };
    let model = load(&hand);
    let warning = model
        .warnings
        .iter()
        .find(|w| w.contains("\"left_hand_j5\" mimic"))
        .expect("the j5 warning");
    assert!(warning.contains("it stops at its limits"), "{warning}");
    let v = verdicts(&hand, &model);
    println!("{v:?}");
    let verdict = |code: &str| v.iter().find(|(c, ..)| c == code).expect(code).clone();
    for code in ["GRASP2", "GRASP3"] {
        let (_, ok, note) = verdict(code);
        assert!(ok, "{code}: {note}");
    }
    let (_, ok, note) = verdict("GRASP5");
    assert!(!ok, "GRASP5 verified: {note}");
    assert!(
        note.contains(
            "joint `left_hand_j5` rests on its limit 0 where its mimic coupling (1 × \
             `left_hand_Thumb_Opposition`) asks 0.9"
        ),
        "{note}"
    );
    // A user's cycle of what verified, then the refused grasp: j5 never leaves its limits,
    // the opposition is not held back.
    let mut d = cell(&model, &hand, ObjectKind::Auto, FingerMode::Three);
    let grasp3 = step(Gesture::Grasp(GraspKind::Three));
    let steps = [
        grasp3,
        step(Gesture::Standby),
        grasp3,
        step(Gesture::Standby),
    ];
    for (k, (ok, note, q)) in run_each(&mut d, &steps).iter().enumerate() {
        let (opp, j5) = (q["left_hand_Thumb_Opposition"], q["left_hand_j5"]);
        println!("step {k}: ok {ok} {note:?}, opposition {opp:.3}, j5 {j5:.4}");
        assert!(*ok, "step {k}: {note}");
        assert!(j5_in_limits(j5), "step {k}: j5 {j5} left its limits");
    }
    let mut d = cell(&model, &hand, ObjectKind::Auto, FingerMode::Five);
    let (_, _, q) = run_each(&mut d, &[step(Gesture::Grasp(GraspKind::Five))]).remove(0);
    let (opp, j5) = (q["left_hand_Thumb_Opposition"], q["left_hand_j5"]);
    assert!(j5_in_limits(j5) && opp > 0.5, "opposition {opp}, j5 {j5}");
    let sim = d.cell().sim().expect("a simulated cell");
    assert!(
        sim.max_coupling_error() < TOLERANCE,
        "{}",
        sim.max_coupling_error()
    );

    // The model with j5's multiplier fixed.
    let tmp = tempfile::tempdir().expect("temporary folder");
    let src = std::path::Path::new(&hand)
        .parent()
        .expect("the model's folder");
    copy_dir(src, tmp.path());
    let text = std::fs::read_to_string(&hand).expect("the model");
    let at = text.find("name=\"left_hand_j5\"").expect("j5");
    let mimic = "<mimic joint=\"left_hand_Thumb_Opposition\" multiplier=\"1\"";
    let m = at + text[at..].find(mimic).expect("j5's mimic");
    let fixed = format!(
        "{}<mimic joint=\"left_hand_Thumb_Opposition\" multiplier=\"-1\"{}",
        &text[..m],
        &text[m + mimic.len()..]
    );
    let path = tmp.path().join("fixed_left.urdf");
    std::fs::write(&path, fixed).expect("write the fixed model");
    let fixed_hand = path.to_string_lossy().into_owned();
    let fixed_model = load(&fixed_hand);
    assert!(!fixed_model.warnings.iter().any(|w| w.contains("mimic:")));
    let v = verdicts(&fixed_hand, &fixed_model);
    for code in ["GRASP2", "GRASP3", "GRASP5"] {
        let (_, ok, note) = v.iter().find(|(c, ..)| c == code).expect(code);
        assert!(*ok, "fixed model {code}: {note}");
    }
}

/// Copies the files under `from` into `to` (the corpus model's meshes).
fn copy_dir(from: &std::path::Path, to: &std::path::Path) {
    for e in std::fs::read_dir(from).expect("read the model's folder") {
        let e = e.expect("folder entry");
        let target = to.join(e.file_name());
        if e.file_type().expect("file type").is_dir() {
            std::fs::create_dir_all(&target).expect("create folder");
            copy_dir(&e.path(), &target);
        } else {
            std::fs::copy(e.path(), &target).expect("copy file");
        }
    }
}

#[test]
fn ability_q2_rest_on_their_limit_while_q1_close_on() {
    for rel in [
        "ability_hand/ability_hand_left.urdf",
        "ability_hand/ability_hand_right.urdf",
    ] {
        let Some(hand) = corpus_hand(rel) else {
            return;
        };
        let model = load(&hand);
        // Closed on air, every finger goes to the end of its closing.
        let mut d = cell(&model, &hand, ObjectKind::None, FingerMode::Five);
        let results = run_each(&mut d, &[step(Gesture::Grasp(GraspKind::Five))]);
        let (_, note, q) = &results[0];
        for finger in ["index", "middle", "ring", "pinky"] {
            let (q1, q2) = (q[&format!("{finger}_q1")], q[&format!("{finger}_q2")]);
            println!("{rel}: {finger} q1 {q1:.3} q2 {q2:.4} ({note})");
            assert!(
                q2 <= 2.6586 + TOLERANCE,
                "{rel}: {finger}_q2 {q2} past its limit"
            );
            assert!(q1 > 1.9, "{rel}: {finger}_q1 held back at {q1}");
            assert!(
                (q2 - 2.6586).abs() < TOLERANCE,
                "{rel}: {finger}_q2 {q2} not on its stop"
            );
            // Nothing to hold: the failure names each follower on its stop, measured.
            let named = format!(
                "joint `{finger}_q2` rests on its limit 2.6586 where its mimic coupling \
                 (1.0585133 × `{finger}_q1`) asks 2.9"
            );
            assert!(note.contains(&named), "{rel}: {note}");
        }
        // What verified before still verifies: a grasp in every mode.
        let v = verdicts(&hand, &model);
        for code in ["GRASP2", "GRASP3", "GRASP5"] {
            let (_, ok, note) = v.iter().find(|(c, ..)| c == code).expect(code);
            assert!(*ok, "{rel} {code}: {note}");
        }
    }
}
