#![allow(clippy::unwrap_used, clippy::expect_used)]
//! The generic URDF adapter on the hand corpus (`$TASKMAN_HAND_CORPUS`, relative values against
//! the workspace root; CI sets `../shared/hands`; unset, the corpus tests print a skip message):
//! Allegro (4 fingers incl. the thumb), Schunk SVH (5 fingers, mimic couplings), the Panda
//! gripper (2 fingers on one DoF: grasp only, refusals with reasons) and the hittwo DLR/HIT
//! model; and a grasp of the 5 cm box on the built-in hand in the simulation.

use std::path::Path;

use engine::urdf::{LoadOptions, load_file};
use engine::{Sim, SimConfig, Vec3};
use generic_urdf::{GenericUrdf, HandAnalysis, analyse};
use tasklib::adapter::{Adapter, Phase, TaskInput};
use tasklib::effector::{EffectorLimits, LimitedEffector};
use tasklib::gesture::FingerMode;
use tasklib::slave::Slave;
use tasklib::state::SlaveState;
use tasklib::wire::TaskCommand;

use headless::corpus_dir;

fn skip() {
    println!("skipped: TASKMAN_HAND_CORPUS is not set (CI sets it to ../shared/hands)");
}

fn load(dir: &Path, rel: &str) -> (engine::HandModel, HandAnalysis) {
    let model =
        load_file(&dir.join(rel), &LoadOptions::default()).unwrap_or_else(|e| panic!("{rel}: {e}"));
    let a = analyse(&model);
    println!(
        "{rel}: palm {}, normal {:?}, fingers {:?}, thumb {:?}, {} tasks supported, problems {:?}",
        a.palm,
        a.palm_normal,
        a.fingers
            .iter()
            .map(|f| format!("{} ({} DoF, closing {:?})", f.name, f.dof, f.closing))
            .collect::<Vec<_>>(),
        a.thumb,
        a.supported_tasks.len(),
        a.problems
    );
    (model, a)
}

fn supports(a: &HandAnalysis, code: &str) -> bool {
    a.supported_tasks.iter().any(|c| c == code)
}

fn refusal<'a>(a: &'a HandAnalysis, code: &str) -> &'a str {
    a.refused
        .iter()
        .find(|r| r.task == code)
        .map_or("", |r| r.reason.as_str())
}

/// A user's session on `cell` through the slave: each grasp of `grasps` in turn, released
/// after it. Every step must succeed with nothing dropped, the object held after each grasp
/// and let go after each release; returns the results.
fn grasp_release_session(
    cell: workcell::Workcell,
    grasps: &[tasklib::gesture::GraspKind],
    what: &str,
) -> Vec<taskman::scenario::TaskResult> {
    let step = |task| taskman::scenario::TaskStep { task, amount: 0.0 };
    let steps: Vec<taskman::scenario::TaskStep> = grasps
        .iter()
        .flat_map(|&k| {
            [
                step(tasklib::Gesture::Grasp(k)),
                step(tasklib::Gesture::Standby),
            ]
        })
        .collect();
    let results =
        taskman::scenario::run_steps(&mut taskman::scenario::DirectSlave::new(cell), &steps);
    for (i, r) in results.iter().enumerate() {
        assert!(
            r.success && !r.dropped,
            "{what}: step {i} {}: {:?}",
            r.task,
            r.note
        );
        assert_eq!(r.held, Some(i % 2 == 0), "{what}: step {i} {}", r.task);
    }
    results
}

/// A few grasp cycles on the simulated hand through the generic adapter: no error, fingers
/// assigned as the mode says.
fn smoke(model: &engine::HandModel, mode: FingerMode, fingers: u8) {
    let mut adapter = GenericUrdf::new(model, None).unwrap();
    let sim = Sim::new(model, &SimConfig::default()).unwrap();
    let mut hand = LimitedEffector::new(sim, EffectorLimits::default());
    let input = TaskInput {
        state: SlaveState::Grasp(mode),
        targets: [0.0; 6],
    };
    let mut r = adapter.cycle(&input, &mut hand).unwrap();
    for _ in 0..20 {
        hand.inner_mut().step_n(10, 0.001);
        r = adapter.cycle(&input, &mut hand).unwrap();
    }
    assert_eq!(r.assigned, fingers, "{}: {r:?}", model.name);
    assert!(
        matches!(r.phase, Phase::Preshape | Phase::Approach | Phase::Hold),
        "{r:?}"
    );
}

/// D'Claw: three equal fingers 120° apart, one taken as the thumb. Three close on a box; two
/// never press at each other, so the adapter refuses the 2-finger grasp with the grasp
/// search's reason instead of declaring a grasp it has nowhere to place an object for.
/// The error a fresh generic adapter on `model` answers a `mode` grasp with.
fn refused_grasp(model: &engine::HandModel, mode: FingerMode) -> String {
    let mut adapter = GenericUrdf::new(model, None).unwrap();
    let sim = Sim::new(model, &SimConfig::default()).unwrap();
    let mut hand = LimitedEffector::new(sim, EffectorLimits::default());
    adapter
        .cycle(
            &TaskInput {
                state: SlaveState::Grasp(mode),
                targets: [0.0; 6],
            },
            &mut hand,
        )
        .unwrap_err()
        .to_string()
}

#[test]
fn dclaw_holds_a_ball_from_around_and_moves_it_with_its_fingertips() {
    let Some(dir) = corpus_dir() else {
        return skip();
    };
    let (model, a) = load(&dir, "dclaw_gripper/dclaw_gripper.urdf");
    assert_eq!(a.fingers.len(), 3, "{a:#?}");
    let adapter = GenericUrdf::new(&model, None).unwrap();
    let support = adapter.supported_tasks();
    let reason = |code: &str| {
        support
            .iter()
            .find(|s| s.code() == code)
            .and_then(|s| s.refusal.clone())
    };
    assert_eq!(reason("GRASP3"), None, "{support:?}");
    assert!(adapter.grasp_site(FingerMode::Two).is_none());
    for code in ["GRASP2", "2:XTP", "2:YRN"] {
        let r = reason(code).unwrap_or_default();
        assert!(r.contains("grasp search found no pose"), "{code}: {r}");
    }
    let r = reason("GRASP5").unwrap_or_default();
    assert!(r.contains("has 3 finger(s), 2 of them opposing"), "{r}");
    // Three equal fingers at 120° press square on no box face (every box pose found rests
    // on the base and the proximal links too), but on a ball they press at its centre from
    // around it: a round site, and the fingertips alone touch the ball, so 3-finger
    // manipulations are declared (and verification keeps those that work).
    let site = adapter.grasp_site(FingerMode::Three).unwrap();
    assert!(site.round, "{site:?}");
    assert!((0.03..0.12).contains(&site.width), "{site:?}");
    for code in ["3:XTP", "3:ZRN", "3:YTP"] {
        assert_eq!(reason(code), None, "{code}");
    }
    // A session as a user runs it, through the slave with the default object (a ball here):
    // grasp, one stroke, release, for three strokes in turn. (A stroke and its way back in
    // one grasp does not work yet: the way back reaches 67 %.)
    let config = workcell::WorkcellConfig {
        hand: "dclaw".into(),
        mode: FingerMode::Three,
        ..workcell::WorkcellConfig::default()
    };
    let cell = workcell::Workcell::with_model(model, config).unwrap();
    let step = |code: &str, amount: f32| taskman::scenario::TaskStep {
        task: code.parse().unwrap(),
        amount,
    };
    let steps: Vec<_> = [("3:YTP", 5.0), ("3:ZTN", -5.0), ("3:XRP", 5.0)]
        .into_iter()
        .flat_map(|(code, amount)| {
            [
                step("GRASP3", 0.0),
                step(code, amount),
                step("STANDBY", 0.0),
            ]
        })
        .collect();
    let results =
        taskman::scenario::run_steps(&mut taskman::scenario::DirectSlave::new(cell), &steps);
    for (i, r) in results.iter().enumerate() {
        println!("dclaw step {i} {}: {:?} {:?}", r.task, r.success, r.note);
        assert!(r.success && !r.dropped, "step {i} {}: {:?}", r.task, r.note);
        assert_eq!(
            r.held,
            Some(i % 3 != 2),
            "step {i} {}: held while grasped",
            r.task
        );
    }
}

#[test]
fn allegro_has_four_fingers_and_a_thumb() {
    let Some(dir) = corpus_dir() else {
        return skip();
    };
    for rel in [
        "allegro_hand/allegro_hand_right.urdf",
        "allegro_hand/allegro_hand_left.urdf",
    ] {
        let (model, a) = load(&dir, rel);
        assert_eq!(a.fingers.len(), 4, "{rel}: {a:#?}");
        let thumb: Vec<_> = a.fingers.iter().filter(|f| f.is_thumb).collect();
        assert_eq!(thumb.len(), 1, "{rel}");
        assert!(
            thumb[0].joints.iter().any(|j| j.contains("12")),
            "{rel}: the thumb is joints 12–15: {:?}",
            thumb[0]
        );
        assert!(a.fingers.iter().all(|f| f.dof == 4), "{rel}");
        // link_tip.obj is a hemisphere of r 12 mm on a cylinder: every tip rolls.
        for f in &a.fingers {
            assert!((f.tip_radius - 0.012).abs() < 5e-4, "{rel}: {f:?}");
        }
        let site = GenericUrdf::new(&model, None)
            .unwrap()
            .grasp_site(FingerMode::Three)
            .unwrap();
        println!("{rel}: GRASP3 site {site:?}");
        assert!(site.width > 0.04 && site.width < 0.1, "{rel}: {site:?}");
        for code in ["GRASP2", "GRASP3", "2:XTP", "3:YRN"] {
            assert!(supports(&a, code), "{rel}: {code}: {:?}", a.refused);
        }
        // Four fingers: no 5-finger grasp, no pistol grip.
        for code in ["GRASP5", "5:ZTP"] {
            assert!(
                refusal(&a, code).contains("4 opposing fingers"),
                "{rel}: {code}"
            );
        }
        assert!(refusal(&a, "GRASPPISTOL").contains("five fingers"), "{rel}");
        smoke(&model, FingerMode::Three, 3);
    }
}

#[test]
fn schunk_svh_has_five_fingers_with_mimic_couplings() {
    let Some(dir) = corpus_dir() else {
        return skip();
    };
    for rel in [
        "schunk_svh_hand/schunk_svh_hand_right.urdf",
        "schunk_svh_hand/schunk_svh_hand_left.urdf",
    ] {
        let (model, a) = load(&dir, rel);
        let names: Vec<&str> = a.fingers.iter().map(|f| f.name.as_str()).collect();
        assert_eq!(names.len(), 5, "{rel}: {a:#?}");
        for n in ["thumb", "index", "middle", "ring", "little"] {
            assert!(names.contains(&n), "{rel}: {names:?}");
        }
        assert_eq!(a.thumb.as_deref(), Some("thumb"), "{rel}");
        let thumb = &a.fingers[a.fingers.iter().position(|f| f.is_thumb).unwrap()];
        assert!(
            thumb.joints.len() > thumb.dof,
            "{rel}: the thumb's mimic joints are in its chain: {thumb:?}"
        );
        for code in ["GRASP2", "GRASP3", "GRASP5"] {
            assert!(supports(&a, code), "{rel}: {code}: {:?}", a.refused);
        }
        let r = refusal(&a, "3:XTP");
        assert!(r.contains("thumb") && r.contains("DoF"), "{rel}: {r}");
        // The little finger flexes with its coupled `Pinky` joint; its spread (shared with the
        // ring finger) does not close it.
        let little = a.fingers.iter().find(|f| f.name == "little").unwrap();
        for (joint, closing) in little.dof_joints.iter().zip(&little.closing) {
            assert_eq!(
                *closing != 0.0,
                joint.ends_with("Pinky"),
                "{rel}: {joint} closing {closing}"
            );
        }
        // Ring and little hang on the thumb's opposition coupling: GRASP3 is index + middle.
        let three = generic_urdf::support::assigned(&a.fingers, FingerMode::Three).unwrap();
        let three: Vec<&str> = three.iter().map(|&i| a.fingers[i].name.as_str()).collect();
        assert_eq!(three, ["thumb", "index", "middle"], "{rel}");
        smoke(&model, FingerMode::Two, 2);
    }
}

#[test]
fn panda_gripper_grasps_with_two_fingers_and_refuses_the_rest() {
    let Some(dir) = corpus_dir() else {
        return skip();
    };
    let (model, a) = load(&dir, "panda_gripper/panda_gripper_glb.urdf");
    assert_eq!(a.fingers.len(), 2, "{a:#?}");
    assert_eq!(a.fingers.iter().filter(|f| f.is_thumb).count(), 1);
    assert!(
        a.fingers
            .iter()
            .all(|f| f.dof == 1 && f.closing == [1.0] || f.closing == [-1.0])
    );
    assert_eq!(a.supported_tasks, ["GRASP2"], "{:?}", a.refused);
    let r = refusal(&a, "GRASP3");
    assert!(
        r.contains("2 opposing fingers") && r.contains("1 of them opposing"),
        "{r}"
    );
    let r = refusal(&a, "2:XTP");
    assert!(
        r.contains("1 independent DoF") && r.contains("cannot move"),
        "{r}"
    );
    assert!(refusal(&a, "GRASPPISTOL").contains("five fingers"));
    assert!(refusal(&a, "TRIGSQ").contains("five fingers"));
    // The jaws' frames sit on their slides: the contact point is the pad's inner face
    // (y = 0, 45 mm up the finger), not the frame's origin nor the pad's outer corner.
    for f in &a.fingers {
        let [x, y, z] = f.tip_point;
        assert!(
            x.abs() < 1e-3 && y.abs() < 1e-3 && (z - 0.045).abs() < 2e-3,
            "{}: {:?}",
            f.name,
            f.tip_point
        );
    }
    // Closed at 0, the jaws start open in the workcell, so the box is not placed inside them.
    let mut cell = workcell::Workcell::with_model(
        model.clone(),
        workcell::WorkcellConfig {
            hand: dir
                .join("panda_gripper/panda_gripper_glb.urdf")
                .to_string_lossy()
                .into_owned(),
            mode: FingerMode::Two,
            ..Default::default()
        },
    )
    .unwrap();
    let q = cell.sim().unwrap().joint_states()[0].position;
    assert!((q - 0.04).abs() < 1e-4, "the jaws start at {q} m");
    cell.cycle(&TaskInput::STANDBY).unwrap();
    let contacts = cell
        .sim()
        .unwrap()
        .object_contacts(cell.object_id().unwrap());
    assert_eq!(
        contacts.hand_links, 0,
        "nothing touches the box as it is placed"
    );
    // A user's session: grasp, release, three times in a row, through the slave. The jaws'
    // gains are revolute ones scaled to a slide (engine::taskspace::io::PRISMATIC_LEVER):
    // unscaled, they stopped at the box with 0 of 2 jaws sensing it.
    use tasklib::gesture::GraspKind::Two;
    grasp_release_session(cell, &[Two, Two, Two], "panda");
    smoke(&model, FingerMode::Two, 2);
    // A refused task errors with the reason.
    let e = refused_grasp(&model, FingerMode::Three);
    assert!(e.contains("GRASP3") && e.contains("opposing"), "{e}");
}

#[test]
fn hittwo_dlr_model_has_five_fingers_with_only_abduction_free() {
    let Some(dir) = corpus_dir() else {
        return skip();
    };
    let (model, a) = load(&dir, "dlr_hit_hand_ii/hittwo.urdf");
    assert_eq!(a.fingers.len(), 5, "{a:#?}");
    assert_eq!(a.thumb.as_deref(), Some("thumb"));
    // This model locks every flexion joint (lower == upper): one free DoF per finger.
    assert!(
        a.fingers.iter().all(|f| f.dof == 1 && f.joints.len() == 1),
        "{a:#?}"
    );
    for mode in ["2", "3", "5"] {
        // Each finger has a joint the analysis takes as closing (its abduction)…
        assert!(supports(&a, &format!("GRASP{mode}")), "{:?}", a.refused);
        let r = refusal(&a, &format!("{mode}:XRP"));
        assert!(r.contains("DoF"), "{mode}:XRP refused with a reason: {r:?}");
    }
    assert!(
        a.problems.iter().any(|p| p.contains("1 DoF")),
        "{:?}",
        a.problems
    );
    // …but spreading fingers never press at each other: the adapter declares no grasp, and
    // commanding one is an error that says why.
    let support = GenericUrdf::new(&model, None).unwrap().supported_tasks();
    assert!(support.iter().all(|s| s.refusal.is_some()), "{support:?}");
    let e = refused_grasp(&model, FingerMode::Five);
    assert!(e.contains("GRASP5") && e.contains("grasp search"), "{e}");
}

#[test]
fn builtin_hand_grasps_the_box_through_the_generic_adapter() {
    let (model, sim, object) = headless::builtin_box_scene(FingerMode::Three).unwrap();
    let mut hand = LimitedEffector::new(sim, EffectorLimits::default());
    let mut adapter = GenericUrdf::new(&model, None).unwrap();
    let mut slave = Slave::new();
    slave
        .receive(TaskCommand::new(SlaveState::Grasp(FingerMode::Three)))
        .unwrap();
    let mut latched = None;
    for i in 0..300 {
        let r = adapter
            .cycle(&TaskInput::from_slave(&slave), &mut hand)
            .unwrap();
        hand.inner_mut().step_n(10, 0.001);
        if r.phase == Phase::Hold {
            hand.inner_mut().set_gravity(Vec3::new(0.0, 0.0, -9.81));
        }
        if adapter.task_frame().is_some() && latched.is_none() {
            println!("latched after {} cycles: {r:?}", i + 1);
            latched = Some(hand.inner().object_pose(object).unwrap());
        }
        if let Some(start) = latched
            && i >= 250
        {
            let sag = (hand.inner().object_pose(object).unwrap().translation - start.translation)
                .length()
                * 1e3;
            println!("held, sag {sag:.2} mm: {r:?}");
            assert_eq!((r.phase, r.in_contact), (Phase::Hold, 3), "{r:?}");
            assert!(sag < 5.0, "box sagged {sag:.2} mm");
            manipulate_y(&mut adapter, &mut hand, &mut slave, object);
            return;
        }
    }
    panic!("no grasp after 3 s: phase {:?}", adapter.phase());
}

/// Ramps `3:YTP` to 5 mm and holds; the box follows along the task frame's Y.
fn manipulate_y(
    adapter: &mut GenericUrdf,
    hand: &mut LimitedEffector<Sim>,
    slave: &mut Slave,
    object: engine::ObjectId,
) {
    let frame = adapter.task_frame().unwrap();
    let start = hand.inner().object_pose(object).unwrap();
    let manip = tasklib::gesture::Manipulation {
        dof: tasklib::gesture::Dof::YT,
        dir: tasklib::gesture::Direction::Positive,
    };
    let state = SlaveState::Manipulate {
        mode: FingerMode::Three,
        manip,
    };
    let mut r = None;
    for i in 1..=100usize {
        let dx = 5.0 * (i.min(50) as f32 / 50.0);
        slave.receive(TaskCommand { state, dx }).unwrap();
        r = Some(
            adapter
                .cycle(&TaskInput::from_slave(slave), &mut *hand)
                .unwrap(),
        );
        hand.inner_mut().step_n(10, 0.001);
    }
    let motion = hand.inner().object_pose(object).unwrap() * start.inverse();
    let achieved = frame.displacement_of(motion);
    println!("3:YTP 5 mm: achieved {achieved:.2?}, {r:?}");
    assert!(achieved[3] > 2.0, "the box follows +Y: {achieved:.2?}");
    assert_eq!(r.unwrap().in_contact, 3, "still held");
}

/// A Robotiq-style gripper written for this test (`fixtures/four_bar_gripper.urdf`): each side
/// a four-bar written as two branches from the palm, the inner knuckle only following the
/// knuckle → inner finger → pad branch through mimic couplings.
#[test]
fn a_four_bar_gripper_written_as_mimic_branches_is_two_fingers_and_grasps_again_and_again() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("fixtures/four_bar_gripper.urdf");
    let model = load_file(&path, &LoadOptions::default()).unwrap();
    let a = analyse(&model);
    let names: Vec<&str> = a.fingers.iter().map(|f| f.name.as_str()).collect();
    assert_eq!(names, ["left_pad", "right_pad"], "{a:#?}");
    for f in &a.fingers {
        let side = f.name.trim_end_matches("_pad");
        assert!(
            f.links.contains(&format!("{side}_inner_knuckle")),
            "the inner knuckle is part of the {side} finger: {:?}",
            f.links
        );
        // The pad's inner face, half way up the inner finger (the pad frame is at its top).
        let [x, y, z] = f.tip_point;
        assert!(
            x.abs() < 1e-4 && y.abs() < 1e-4 && (z + 0.02).abs() < 1e-4,
            "{f:?}"
        );
    }
    assert_eq!(a.supported_tasks, ["GRASP2"], "{:?}", a.refused);
    assert!(refusal(&a, "GRASP3").contains("2 finger(s), 1 of them opposing"));
    assert!(refusal(&a, "2:XTP").contains("1 independent DoF"));
    // A user's session: grasp and release three times in a row through the slave.
    let cell = workcell::Workcell::with_model(
        model,
        workcell::WorkcellConfig {
            hand: path.to_string_lossy().into_owned(),
            mode: FingerMode::Two,
            ..Default::default()
        },
    )
    .unwrap();
    use tasklib::gesture::GraspKind::Two;
    grasp_release_session(cell, &[Two, Two, Two], "four-bar gripper");
}

/// The Ability hand's fingers flex on one joint each from 0 (the lower end of its range). Its
/// index used to be read as closing towards 0 — out of its range — so it "opened" fully
/// flexed and its pinch never held. A user's session: each grasp in turn, released in between;
/// the object moves to each mode's site (they lie apart on this hand) with the counts kept.
#[test]
fn ability_hand_closes_every_finger_into_its_range_and_grasps_in_every_mode_in_one_session() {
    let Some(dir) = corpus_dir() else {
        return skip();
    };
    for rel in [
        "ability_hand/ability_hand_right.urdf",
        "ability_hand/ability_hand_left.urdf",
    ] {
        let (model, a) = load(&dir, rel);
        for f in a.fingers.iter().filter(|f| !f.is_thumb) {
            assert_eq!(
                (f.closing.as_slice(), f.open.as_slice()),
                (&[1.0][..], &[0.0][..]),
                "{rel}: {f:?}"
            );
        }
        let cell = workcell::Workcell::with_model(
            model,
            workcell::WorkcellConfig {
                hand: dir.join(rel).to_string_lossy().into_owned(),
                mode: FingerMode::Two,
                ..Default::default()
            },
        )
        .unwrap();
        use tasklib::gesture::GraspKind::{Five, Three, Two};
        let results = grasp_release_session(cell, &[Two, Three, Five, Two], rel);
        // Placed afresh before GRASP3, GRASP5 and GRASP2 again, and only then.
        let replaced: Vec<u64> = results.iter().map(|r| r.replaced).collect();
        assert_eq!(replaced, [0, 0, 1, 0, 1, 0, 1, 0], "{rel}");
    }
}

/// The Schunk SVH left hand's 5-finger grasp search used to place the box where the tips met
/// it on average only: the little finger closed past the box's edge, so the approach never
/// ended ("approach, 0 of 5 fingers touching"). Each assigned finger must reach the object
/// it is placed for: on the right hand every finger touches the box and the first grasp
/// holds; the left model's j5 rests on its stop (its coupling's sign), which the failure names.
#[test]
fn svh_five_finger_approach_ends_with_every_finger_on_the_box_on_both_hands() {
    let Some(dir) = corpus_dir() else {
        return skip();
    };
    for rel in [
        "schunk_svh_hand/schunk_svh_hand_right.urdf",
        "schunk_svh_hand/schunk_svh_hand_left.urdf",
    ] {
        let (model, _) = load(&dir, rel);
        // The left model's palm joint follows the thumb's opposition with the right hand's sign.
        let mimic: Vec<&String> = model
            .warnings
            .iter()
            .filter(|w| w.contains("mimic"))
            .collect();
        let left = rel.contains("left");
        assert_eq!(mimic.len(), usize::from(left), "{rel}: {mimic:?}");
        assert!(
            mimic.iter().all(|w| w.contains("\"left_hand_j5\"")
                && w.contains("a multiplier of -1 would keep it inside them")),
            "{rel}: {mimic:?}"
        );
        let cell = workcell::Workcell::with_model(
            model,
            workcell::WorkcellConfig {
                hand: dir.join(rel).to_string_lossy().into_owned(),
                mode: FingerMode::Five,
                ..Default::default()
            },
        )
        .unwrap();
        let steps = [taskman::scenario::TaskStep {
            task: tasklib::Gesture::Grasp(tasklib::gesture::GraspKind::Five),
            amount: 0.0,
        }];
        let results =
            taskman::scenario::run_steps(&mut taskman::scenario::DirectSlave::new(cell), &steps);
        let note = results[0].note.clone().unwrap_or_default();
        println!("{rel}: GRASP5 success {} note {note:?}", results[0].success);
        if left {
            // j5 rests on its stop: the failure says so (mimic_stops.rs).
            assert!(
                note.contains("joint `left_hand_j5` rests on its limit 0"),
                "{note}"
            );
            continue;
        }
        assert!(!note.contains("approach"), "{rel}: {note}");
        assert!(results[0].success && !results[0].dropped, "{rel}: {note}");
    }
}
