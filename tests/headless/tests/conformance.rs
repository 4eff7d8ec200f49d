#![allow(clippy::unwrap_used, clippy::expect_used)]
//! The adapter conformance suite: one suite, run against every adapter through the same
//! scenario runner `taskman scenario` uses. For each finger mode a hand supports, every
//! supported manipulation direction is commanded from a fresh grasp of the box; the box must
//! move the right way, with unintended motion in the other controlled DoF ≤ 10 % of the
//! intended and no drop. On the built-in DLR/HIT Hand II the range of each DoF (the positive
//! and negative reach together) must reach the paper's Table IV. Unsupported tasks must be
//! refused with a reason.
//!
//! Corpus hands come from `TASKMAN_HAND_CORPUS`; without it those cases print that they are
//! skipped.

use headless::corpus_hand;
use headless::direct;
use tasklib::adapter::TaskSupport;
use tasklib::gesture::{Dof, GraspKind, Manipulation};
use tasklib::{FingerMode, Gesture};
use taskman::scenario::{TaskResult, TaskStep, run_steps};
use workcell::ObjectKind;

/// Table IV of the paper: the largest task-space range of motion per DoF (deg or mm),
/// [`Dof::index`] order (XR, XT, YR, YT, ZR, ZT).
const TABLE_IV: [f32; 6] = [20.0, 17.0, 15.0, 26.0, 31.0, 26.0];

/// What one direction did.
struct DirectionRun {
    manip: Manipulation,
    grasp: TaskResult,
    result: TaskResult,
}

fn supported(support: &[TaskSupport], g: Gesture) -> bool {
    support.iter().any(|s| s.task == g && s.refusal.is_none())
}

/// Grasps the box in `mode` and commands each supported direction of `mode` by `amount(manip)`
/// (from a fresh rig each time).
fn run_mode(
    hand: &str,
    mode: FingerMode,
    amount: impl Fn(Manipulation) -> f32,
) -> Vec<DirectionRun> {
    let probe = direct(hand, ObjectKind::Box, mode);
    let support = probe.cell().adapter().supported_tasks();
    let grasp_task = Gesture::Grasp(mode.grasp());
    assert!(
        supported(&support, grasp_task),
        "{hand}: {grasp_task:?} refused"
    );
    Manipulation::ALL
        .into_iter()
        .filter(|m| mode.allows(m.dof))
        .filter(|&manip| supported(&support, Gesture::Manipulate { mode, manip }))
        .map(|manip| {
            let mut rig = direct(hand, ObjectKind::Box, mode);
            let steps = [
                TaskStep {
                    task: grasp_task,
                    amount: 0.0,
                },
                TaskStep {
                    task: Gesture::Manipulate { mode, manip },
                    amount: manip.dir.sign() * amount(manip),
                },
            ];
            let mut r = run_steps(&mut rig, &steps).into_iter();
            DirectionRun {
                manip,
                grasp: r.next().unwrap(),
                result: r.next().unwrap(),
            }
        })
        .collect()
}

/// Prints the runs as a table and checks each direction; returns the range per DoF.
fn check_directions(label: &str, runs: &[DirectionRun]) -> [f32; 6] {
    println!("{label}:");
    println!("  dir   commanded  achieved  unintended  other  dropped");
    let mut range = [0.0f32; 6];
    let mut failures = Vec::new();
    for run in runs {
        let r = &run.result;
        println!(
            "  {}  {:>8.1}  {:>8.2}  {:>10.2}  {:>5.2}  {}  {}",
            run.manip,
            r.commanded,
            r.achieved,
            r.unintended,
            r.unintended_other,
            r.dropped,
            r.note.as_deref().unwrap_or("")
        );
        if !run.grasp.success {
            failures.push(format!("{}: grasp failed: {:?}", run.manip, run.grasp.note));
        }
        if !r.success {
            failures.push(format!("{}: {:?}", run.manip, r.note));
        }
        if r.achieved * run.manip.dir.sign() > 0.0 {
            range[run.manip.dof.index()] += r.achieved.abs();
        }
    }
    assert!(failures.is_empty(), "{label}: {failures:#?}");
    range
}

fn check_table_iv(label: &str, mode: FingerMode, range: [f32; 6], exempt: &[(Dof, f32)]) {
    for dof in Dof::ALL.into_iter().filter(|&d| mode.allows(d)) {
        let i = dof.index();
        let need = exempt
            .iter()
            .find(|(d, _)| *d == dof)
            .map_or(TABLE_IV[i], |&(_, v)| v);
        println!(
            "  {label} {dof} range {:.1} {} (Table IV {:.0})",
            range[i],
            dof.unit(),
            TABLE_IV[i]
        );
        assert!(
            range[i] >= need,
            "{label}: {dof} range {:.1} {} < {need}",
            range[i],
            dof.unit()
        );
    }
}

/// Each direction is commanded 60 % of Table IV's range, so both directions together must
/// span 1.2 × the table to pass with the 50 % success share.
fn table_amount(manip: Manipulation) -> f32 {
    0.6 * TABLE_IV[manip.dof.index()]
}

#[test]
fn builtin_hand_three_fingers_reaches_table_iv() {
    let runs = run_mode(
        engine::builtin::DEFAULT_HAND,
        FingerMode::Three,
        table_amount,
    );
    assert_eq!(runs.len(), 12);
    let range = check_directions("built-in, 3 fingers", &runs);
    check_table_iv("built-in, 3 fingers", FingerMode::Three, range, &[]);
}

#[test]
fn builtin_hand_five_fingers_reaches_table_iv() {
    let runs = run_mode(
        engine::builtin::DEFAULT_HAND,
        FingerMode::Five,
        table_amount,
    );
    assert_eq!(runs.len(), 12);
    let range = check_directions("built-in, 5 fingers", &runs);
    check_table_iv("built-in, 5 fingers", FingerMode::Five, range, &[]);
}

/// Two fingers: 5 DoF (Z-rotation about the pinch axis is not controllable, so it is not
/// counted as unintended), at the pinch's own box placement (`dlr_hit_hand::site::BOX_PINCH`,
/// where thumb and index share the sideways travel their ±15° abduction allows).
#[test]
fn builtin_hand_two_fingers_reaches_table_iv() {
    let runs = run_mode(engine::builtin::DEFAULT_HAND, FingerMode::Two, table_amount);
    assert_eq!(runs.len(), 10, "no ZR with two fingers");
    let range = check_directions("built-in, 2 fingers", &runs);
    check_table_iv("built-in, 2 fingers", FingerMode::Two, range, &[]);
}

/// Every refused task names a reason.
fn refusals_are_clear(hand: &str, mode: FingerMode) -> Vec<TaskSupport> {
    let rig = direct(hand, ObjectKind::Box, mode);
    let support = rig.cell().adapter().supported_tasks();
    assert_eq!(support.len(), 40, "every slave task is declared");
    for s in &support {
        if let Some(reason) = &s.refusal {
            assert!(
                reason.len() > 10,
                "{hand}: {:?} refused without reason",
                s.task
            );
        }
    }
    support
}

#[test]
fn allegro_through_the_generic_adapter() {
    let Some(hand) = corpus_hand("allegro_hand/allegro_hand_right.urdf") else {
        return;
    };
    let support = refusals_are_clear(&hand, FingerMode::Three);
    assert!(!supported(&support, Gesture::Grasp(GraspKind::Pistol)));
    let runs = run_mode(&hand, FingerMode::Three, |_| 5.0);
    assert_eq!(
        runs.len(),
        12,
        "Allegro's fingers have 4 DoF: every direction"
    );
    check_directions("Allegro, 3 fingers", &runs);
}

#[test]
fn schunk_svh_through_the_generic_adapter() {
    let Some(hand) = corpus_hand("schunk_svh_hand/schunk_svh_hand_right.urdf") else {
        return;
    };
    let support = refusals_are_clear(&hand, FingerMode::Three);
    let runs = run_mode(&hand, FingerMode::Three, |_| 5.0);
    let manipulates = support
        .iter()
        .any(|s| matches!(s.task, Gesture::Manipulate { .. }) && s.refusal.is_none());
    assert_eq!(runs.is_empty(), !manipulates);
    check_directions("Schunk SVH, 3 fingers", &runs);
    // Whatever it supports, it grasps and holds the box.
    let mut rig = direct(&hand, ObjectKind::Box, FingerMode::Three);
    let grasp = TaskStep {
        task: Gesture::Grasp(GraspKind::Three),
        amount: 0.0,
    };
    let r = run_steps(&mut rig, &[grasp]);
    assert!(r[0].success && !r[0].dropped, "{:?}", r[0]);
}

#[test]
fn panda_gripper_refuses_clearly() {
    let Some(hand) = corpus_hand("panda_gripper/panda_gripper_glb.urdf") else {
        return;
    };
    let support = refusals_are_clear(&hand, FingerMode::Two);
    let refused: Vec<&TaskSupport> = support.iter().filter(|s| s.refusal.is_some()).collect();
    for s in &refused {
        println!("  {:?}: {}", s.task, s.refusal.as_deref().unwrap_or(""));
    }
    assert!(
        refused.iter().any(|s| matches!(
            s.task,
            Gesture::Manipulate {
                manip: Manipulation {
                    dof: Dof::XR | Dof::YR | Dof::ZR,
                    ..
                },
                ..
            }
        )),
        "a 1-DoF gripper cannot rotate"
    );
}

/// The pistol grip on the built-in hand: thumb, middle, ring and little grip the tool, the
/// index pulls the trigger through its travel and lets it go, twice.
#[test]
fn builtin_hand_pistol_trigger_moves_through_its_travel() {
    let mut rig = direct(
        engine::builtin::DEFAULT_HAND,
        ObjectKind::Pistol,
        FingerMode::Five,
    );
    let steps = taskman::scenario::parse_tasks("GRASPPISTOL,TRIGSQ,TRIGREL,TRIGSQ,TRIGREL,STANDBY")
        .unwrap();
    let results = run_steps(&mut rig, &steps);
    let travel = workcell::object::pistol_spec(engine::Pose::IDENTITY).travel * 1e3;
    for r in &results {
        println!(
            "  {:<12} {} trigger {:.2} mm {}",
            r.task,
            r.success,
            r.achieved,
            r.note.as_deref().unwrap_or("")
        );
        assert!(r.success && !r.dropped, "{r:?}");
    }
    assert!(results[1].achieved >= 0.8 * travel, "{:?}", results[1]);
    assert!(results[2].achieved <= 0.2 * travel, "{:?}", results[2]);
}
