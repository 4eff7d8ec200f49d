//! The generic adapter on the built-in hand model, driving a dummy hand.
#![allow(clippy::unwrap_used)]

use tasklib::effector::DummyEffector;
use tasklib::gesture::{Direction, Dof, GraspKind, Manipulation};
use tasklib::state::SlaveState;

use super::*;

fn adapter() -> GenericUrdf {
    GenericUrdf::new(&engine::builtin::dlr_hit_hand().unwrap(), None).unwrap()
}

fn run(a: &mut GenericUrdf, hand: &mut DummyEffector, input: &TaskInput, n: usize) -> CycleReport {
    let mut r = CycleReport::new(Phase::Idle);
    for _ in 0..n {
        r = a.cycle(input, hand).unwrap();
        hand.step(0.01);
    }
    r
}

#[test]
fn grasps_holds_and_manipulates_the_dummy_box() {
    let mut hand = dlr_hit_hand::dummy::hand_with_box();
    let mut a = adapter();
    assert_eq!(a.name(), "dlr_hit_hand");
    assert_eq!(
        run(&mut a, &mut hand, &TaskInput::STANDBY, 5).phase,
        Phase::Idle
    );
    let grasp = TaskInput {
        state: SlaveState::Grasp(FingerMode::Three),
        targets: [0.0; 6],
    };
    let r = run(&mut a, &mut hand, &grasp, 200);
    assert_eq!(
        (r.phase, r.assigned, r.in_contact),
        (Phase::Hold, 3, 3),
        "{r:?}"
    );
    assert!(a.task_frame().is_some(), "latched after settling");
    let little = hand.commands()[14];
    assert_eq!(little.position, 0.0, "unassigned fingers stay at rest");
    let manip = TaskInput {
        state: SlaveState::Manipulate {
            mode: FingerMode::Three,
            manip: Manipulation {
                dof: Dof::XT,
                dir: Direction::Positive,
            },
        },
        targets: [0.0, 1.0, 0.0, 0.0, 0.0, 0.0],
    };
    let before: Vec<f32> = hand.commands().iter().map(|c| c.position).collect();
    let r = run(&mut a, &mut hand, &manip, 3);
    assert_eq!(r.phase, Phase::Manipulate);
    let after: Vec<f32> = hand.commands().iter().map(|c| c.position).collect();
    assert!(before != after, "a 1 mm move changes the finger targets");
    assert!(!a.saturated() && r.ik_error_mm < 1.0, "{r:?}");
    assert_eq!(
        run(&mut a, &mut hand, &TaskInput::STANDBY, 1).phase,
        Phase::Release,
        "the fingers back off first"
    );
    assert!(a.task_frame().is_none(), "standby releases");
    assert_eq!(
        run(&mut a, &mut hand, &TaskInput::STANDBY, 60).phase,
        Phase::Idle
    );
}

#[test]
fn the_pistol_is_refused_with_a_reason_and_the_hand_holds_still() {
    let mut hand = dlr_hit_hand::dummy::hand_with_box();
    let mut a = adapter();
    run(&mut a, &mut hand, &TaskInput::STANDBY, 1);
    let pistol = TaskInput {
        state: SlaveState::Pistol(tasklib::state::TriggerState::Released),
        targets: [0.0; 6],
    };
    let e = a.cycle(&pistol, &mut hand).unwrap_err().to_string();
    assert!(e.contains("pistol"), "{e}");
    let s = a.supported_tasks();
    assert!(
        s.iter().any(
            |t| t.task == tasklib::gesture::Gesture::Grasp(GraspKind::Five) && t.is_supported()
        )
    );
    a.reset();
    assert_eq!(a.phase(), Phase::Idle);
}

#[test]
fn the_grasp_search_places_an_object_between_the_tips() {
    let a = adapter();
    for mode in [FingerMode::Two, FingerMode::Three, FingerMode::Five] {
        let s = a.grasp_site(mode).unwrap();
        assert!(s.width > 0.02 && s.width < 0.1, "{mode:?}: {s:?}");
        let axis = Vec3::from_array(s.axis);
        assert!((axis.length() - 1.0).abs() < 1e-4, "{s:?}");
    }
}

#[test]
fn the_builtin_hands_grasps_touch_the_box_with_the_fingertips_only() {
    let a = adapter();
    for (mode, found) in &a.sites {
        assert_eq!(
            found.as_ref().map(|f| f.touch),
            Some(site::Touch::Fingertips),
            "{mode:?}: the palm and the inner phalanges stay clear of the box"
        );
    }
}

#[test]
fn a_hand_whose_flexion_joints_are_locked_is_refused_its_grasps_naming_them() {
    // The built-in hand with every MCP/PIP/DIP locked where it rests (as a URDF with
    // lower == upper writes it): only the abduction joints move, so nothing can close.
    let mut model = engine::builtin::dlr_hit_hand().unwrap();
    for j in model.joints.iter_mut() {
        if ["_mcp", "_pip", "_dip"].iter().any(|s| j.name.ends_with(s)) {
            let at = 0.0f32.clamp(j.lower, j.upper);
            (j.lower, j.upper, j.locked) = (at, at, true);
        }
    }
    let a = GenericUrdf::new(&model, None).unwrap();
    let support = a.supported_tasks();
    for code in ["GRASP2", "GRASP3", "GRASP5"] {
        let s = support.iter().find(|s| s.task.code() == code).unwrap();
        let reason = s
            .refusal
            .as_deref()
            .unwrap_or_else(|| panic!("{code} declared"));
        assert!(
            reason.contains("joints are locked (lower = upper, held fixed)")
                && reason.contains("`thumb_mcp`"),
            "{code}: {reason}"
        );
    }
}
