//! The adapter on the dummy hand: phases, commands, refusals, joint-space baseline.
use super::*;
use tasklib::gesture::Manipulation;
use tasklib::state::SlaveState;

fn run(
    a: &mut DlrHitHand,
    hand: &mut tasklib::effector::DummyEffector,
    input: &TaskInput,
    cycles: usize,
) -> CycleReport {
    let mut r = CycleReport::new(Phase::Idle);
    for _ in 0..cycles {
        r = a.cycle(input, hand).unwrap();
        hand.step(0.01);
    }
    r
}

#[test]
fn grasps_and_manipulates_a_dummy_hand() {
    let mut hand = crate::dummy::hand_with_box();
    let mut a = DlrHitHand::new().unwrap();
    let r = run(&mut a, &mut hand, &TaskInput::STANDBY, 5);
    assert_eq!(r.phase, Phase::Idle);
    let grasp = TaskInput {
        state: SlaveState::Grasp(FingerMode::Three),
        targets: [0.0; 6],
    };
    let r = run(&mut a, &mut hand, &grasp, 1);
    assert_eq!(r.phase, Phase::Preshape, "the open hand preshapes first");
    let r = run(&mut a, &mut hand, &grasp, 60);
    assert_ne!(r.phase, Phase::Preshape, "preshape ends by its timeout");
    let r = run(&mut a, &mut hand, &grasp, 150);
    assert_eq!(
        (r.phase, r.assigned, r.in_contact),
        (Phase::Hold, 3, 3),
        "{r:?}"
    );
    assert!(a.task_frame().is_some(), "latched after settling");
    let cfg = *a.config();
    let thumb_mcp = hand.commands()[1];
    assert!(
        (thumb_mcp.position - (crate::dummy::BOX_CONTACT[0][0] + cfg.squeeze())).abs() < 0.02,
        "{thumb_mcp:?}"
    );
    assert_eq!(thumb_mcp.stiffness, cfg.hold_stiffness);
    assert_eq!(hand.commands()[10].position, 0.0, "ring stays extended");
    assert_eq!(hand.commands()[9].position, 0.2, "ring stays spread");
    // A small Z-translation moves the commands, within reach.
    let before: Vec<f32> = hand.commands().iter().map(|c| c.position).collect();
    let manip = TaskInput {
        state: SlaveState::Manipulate {
            mode: FingerMode::Three,
            manip: "ZTN".parse::<Manipulation>().unwrap(),
        },
        targets: [0.0, 0.0, 0.0, 0.0, 0.0, -3.0],
    };
    let r = run(&mut a, &mut hand, &manip, 1);
    assert_eq!(r.phase, Phase::Manipulate);
    assert!(r.ik_error_mm < 1.0 && !a.saturated(), "{r:?}");
    let moved = hand
        .commands()
        .iter()
        .zip(&before)
        .any(|(c, b)| (c.position - b).abs() > 1e-3);
    assert!(moved);
    // Standby lets go: the fingers first open off the object along their closing joints,
    // then back off to their preshape, then the hand opens.
    let held = hand.commands()[1].position;
    let r = run(&mut a, &mut hand, &TaskInput::STANDBY, 1);
    assert_eq!(r.phase, Phase::Release);
    assert!(a.task_frame().is_none(), "the task frame goes at once");
    let opened = hand.commands()[1].position;
    assert!(
        opened < held - 0.15,
        "thumb MCP opens off the object: {held} → {opened}"
    );
    let preshape = crate::config::ApproachPlan::box_for(FingerMode::Three).preshape;
    let mut backed_off = false;
    for _ in 0..50 {
        let r = run(&mut a, &mut hand, &TaskInput::STANDBY, 1);
        if (hand.commands()[1].position - preshape[0][1]).abs() < 1e-6 {
            backed_off = r.phase == Phase::Release;
            break;
        }
    }
    assert!(
        backed_off,
        "thumb MCP backs off to its preshape, still releasing"
    );
    let r = run(&mut a, &mut hand, &TaskInput::STANDBY, 60);
    assert_eq!(r.phase, Phase::Idle);
    assert!(hand.commands().iter().all(|c| c.position == 0.0));
}

#[test]
fn every_slave_task_is_supported_and_the_pistol_grip_squeezes_with_the_index() {
    let a = DlrHitHand::new().unwrap();
    let supported = tasklib::adapter::supported_codes(&a.supported_tasks());
    assert_eq!(
        supported.len(),
        40,
        "4 grasps, 34 manipulations, 2 trigger actions"
    );
    let mut hand = crate::dummy::hand_with_box();
    let mut a = DlrHitHand::new().unwrap();
    let pistol = |t| TaskInput {
        state: SlaveState::Pistol(t),
        targets: [0.0; 6],
    };
    use tasklib::state::TriggerState::{Released, Squeezed};
    let r = run(&mut a, &mut hand, &pistol(Released), 1);
    assert_eq!((r.phase, r.assigned), (Phase::Preshape, 3));
    run(&mut a, &mut hand, &pistol(Released), 200);
    let rest = hand.commands()[4].position;
    let r = run(&mut a, &mut hand, &pistol(Squeezed), 1);
    let squeezed = hand.commands()[4].position;
    if r.phase == Phase::Hold {
        assert!(
            squeezed > rest + 0.2,
            "index MCP flexes: {rest} → {squeezed}"
        );
    }
    let r = run(&mut a, &mut hand, &TaskInput::STANDBY, 1);
    assert_eq!(r.phase, Phase::Idle, "standby lets go of the tool");
}

#[test]
fn joint_space_baseline_follows_the_glove_and_drops_the_grasp() {
    let mut hand = crate::dummy::hand_with_box();
    let mut a = DlrHitHand::new().unwrap();
    let grasp = TaskInput {
        state: SlaveState::Grasp(FingerMode::Three),
        targets: [0.0; 6],
    };
    run(&mut a, &mut hand, &grasp, 150);
    assert!(a.task_frame().is_some());
    let mut s = handyman::GloveSample::uniform(0.0, 0.0);
    s.set(handyman::Sensor::MiddleMcp, 0.6);
    let r = a.joint_space_cycle(&s, &mut hand).unwrap();
    assert_eq!(r.phase, Phase::JointSpace);
    assert!(a.task_frame().is_none());
    assert_eq!(hand.commands()[7].position, 0.6, "middle MCP");
    assert_eq!(
        hand.commands()[1].position,
        0.0,
        "thumb MCP follows the glove's 0"
    );
    let r = run(&mut a, &mut hand, &grasp, 1);
    assert_ne!(r.phase, Phase::Hold, "a new grasp starts from its preshape");
}

#[test]
fn an_effector_without_the_hands_joints_is_an_error() {
    let joint = tasklib::effector::JointInfo {
        name: "gripper".into(),
        lower: 0.0,
        upper: 1.0,
        max_effort: 1.0,
        max_velocity: 1.0,
    };
    let mut other = tasklib::effector::DummyEffector::new(vec![joint]);
    let mut a = DlrHitHand::new().unwrap();
    let e = a.cycle(&TaskInput::STANDBY, &mut other).unwrap_err();
    assert!(e.to_string().contains("thumb_abd"), "{e}");
}

#[test]
fn each_mode_grasps_at_its_placement_and_a_caller_can_give_others() {
    use crate::site::{BOX_GRASP, BOX_PINCH};
    let site = |a: &DlrHitHand, m: FingerMode| a.grasp_site(m).unwrap().pose;
    let a = DlrHitHand::new().unwrap();
    assert_eq!(site(&a, FingerMode::Two), to_frame_pose(BOX_PINCH.pose()));
    assert_eq!(site(&a, FingerMode::Three), to_frame_pose(BOX_GRASP.pose()));
    assert_eq!(site(&a, FingerMode::Five), to_frame_pose(BOX_GRASP.pose()));
    // The pinch closes thumb and index on its own placement's contact pose.
    let plan = ApproachPlan::box_for(FingerMode::Two);
    assert_eq!(plan.close[1][0], BOX_PINCH.contact[1][0]);
    let moved = BoxGrasp {
        centre: [0.09, 0.0, 0.17],
        ..BOX_PINCH
    };
    let b =
        DlrHitHand::with_placements(GraspConfig::default(), [moved, BOX_GRASP, BOX_GRASP]).unwrap();
    assert_eq!(site(&b, FingerMode::Two), to_frame_pose(moved.pose()));
    assert_eq!(site(&b, FingerMode::Three), to_frame_pose(BOX_GRASP.pose()));
}
