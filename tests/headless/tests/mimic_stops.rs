//! Mimic followers that their coupling drives past their own limits, on the corpus hands
//! that have them: they stop at their limits while their leaders go on
//! (`engine::kinematics::Coupling`), in the workcell a scenario runs and in `check-urdf
//! --verify`'s verification.
//!
//! - The Schunk SVH left model's `left_hand_j5` follows the thumb opposition with the right
//!   hand's sign (`[0, 0.988]` against its limits `[−0.988, 0]`): it stays at 0 while the
//!   opposition moves, and the 5-finger grasp verifies as published.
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

fn cell(model: &engine::HandModel, hand: &str, object: ObjectKind) -> DirectSlave {
    let config = WorkcellConfig {
        hand: hand.to_string(),
        object,
        mode: FingerMode::Five,
        ..WorkcellConfig::default()
    };
    DirectSlave::new(Workcell::with_model(model.clone(), config).expect(hand))
}

#[test]
fn svh_left_palm_joint_stays_in_its_limits_and_the_five_finger_grasp_verifies() {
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
    for code in ["GRASP2", "GRASP3", "GRASP5"] {
        let (_, ok, note) = v.iter().find(|(c, ..)| c == code).expect(code);
        assert!(*ok, "{code}: {note}");
    }
    // Grasp, release, grasp, release, grasp: the opposition turns, j5 stays on its stop.
    let grasp = step(Gesture::Grasp(GraspKind::Five));
    let mut d = cell(&model, &hand, ObjectKind::Auto);
    let steps = [
        grasp,
        step(Gesture::Standby),
        grasp,
        step(Gesture::Standby),
        grasp,
    ];
    for (k, (ok, note, q)) in run_each(&mut d, &steps).iter().enumerate() {
        let (opp, j5) = (q["left_hand_Thumb_Opposition"], q["left_hand_j5"]);
        println!("step {k}: ok {ok} {note:?}, opposition {opp:.3}, j5 {j5:.4}");
        assert!(*ok, "step {k}: {note}");
        assert!(
            (-0.98786 - TOLERANCE..=TOLERANCE).contains(&j5),
            "step {k}: j5 {j5} left its limits [-0.988, 0]"
        );
        if k % 2 == 0 {
            assert!(opp > 0.1, "step {k}: the opposition was held back at {opp}");
        }
    }
    let sim = d.cell().sim().expect("a simulated cell");
    assert!(
        sim.max_coupling_error() < TOLERANCE,
        "{}",
        sim.max_coupling_error()
    );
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
        let mut d = cell(&model, &hand, ObjectKind::None);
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
        }
        // What verified before still verifies: a grasp in every mode.
        let v = verdicts(&hand, &model);
        for code in ["GRASP2", "GRASP3", "GRASP5"] {
            let (_, ok, note) = v.iter().find(|(c, ..)| c == code).expect(code);
            assert!(*ok, "{rel} {code}: {note}");
        }
    }
}
