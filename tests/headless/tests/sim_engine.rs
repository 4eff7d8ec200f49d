//! End-to-end checks of the simulation: the grasp3 scene — the adapter grasping the box from
//! its tray on a workcell — holds (also sideways), stepping is deterministic, snapshots restore
//! exactly, objects (pistol trigger, 6-DoF puck) read out, and the hand works through
//! tasklib's `EndEffector` trait.

#![allow(clippy::unwrap_used, clippy::expect_used)] // test code: a panic is a failure report

use engine::scenes::{GravityDir, Scene, SceneParams, run_hand};
use engine::{Impedance, ObjectSpec, PistolSpec, Pose, PuckSpec, Sim, SimConfig, TableSpec, Vec3};
use tasklib::effector::{EndEffector, JointCommand, JointState};

const SLIP_BOUND_MM: f64 = 0.05;
const COUPLING_BOUND_RAD: f64 = 1e-3;

fn hand() -> engine::HandModel {
    engine::builtin::dlr_hit_hand().expect("built-in hand")
}

#[test]
fn grasp3_holds_the_box_with_gravity_down_and_sideways() {
    let m = hand();
    assert_eq!(m.dof_joints().len(), 15);
    for gravity in [GravityDir::Down, GravityDir::Sideways] {
        let r = workcell::bench::grasp_hold(
            &workcell::WorkcellConfig::default(),
            &SceneParams {
                scene: Scene::Grasp3,
                gravity,
                ..SceneParams::default()
            },
        )
        .expect("scene");
        println!(
            "{gravity:?}: slip {:.4} mm, dropped {:?}, coupling {:.2e} rad",
            r.slip_mm.unwrap_or(f64::NAN),
            r.object_dropped,
            r.max_coupling_error_rad
        );
        assert_eq!(r.object_dropped, Some(false), "{gravity:?}: dropped");
        let slip = r.slip_mm.expect("slip");
        assert!(
            slip <= SLIP_BOUND_MM,
            "{gravity:?}: slip {slip} mm > {SLIP_BOUND_MM}"
        );
        assert!(
            r.max_coupling_error_rad <= COUPLING_BOUND_RAD,
            "{gravity:?}: {r:?}"
        );
        assert!(!r.non_finite);
        assert_eq!((r.dof, r.multibodies), (15, 5), "one multibody per finger");
    }
}

#[test]
fn hand_scene_moves_every_joint_without_blowing_up() {
    let r = run_hand(
        &hand(),
        &SceneParams {
            scene: Scene::Hand,
            seconds: 2.0,
            ..SceneParams::default()
        },
    )
    .expect("scene");
    assert!(!r.non_finite);
    assert!(r.max_coupling_error_rad <= COUPLING_BOUND_RAD, "{r:?}");
    assert!(r.slip_mm.is_none() && r.object_dropped.is_none());
}

fn scene_with_box() -> (Sim, engine::ObjectId) {
    let mut sim = Sim::new(&hand(), &SimConfig::default()).expect("sim");
    let grasp = dlr_hit_hand::site::BOX_GRASP;
    let id = sim.add_object(&ObjectSpec::cube("box", grasp.size, 0.1, grasp.pose()));
    for i in 0..sim.dof_info().len() {
        let name = sim.dof_info()[i].name.clone();
        // Thumb, index and middle press 0.3 rad beyond contact; the others stay open.
        let finger = ["thumb", "index", "middle"]
            .iter()
            .position(|f| name.starts_with(f));
        let joint = ["_abd", "_mcp", "_pip"]
            .iter()
            .position(|j| name.ends_with(j));
        let t = match (finger, joint) {
            (Some(f), Some(j)) => grasp.contact[f][j] + if j == 0 { 0.0 } else { 0.3 },
            _ => 0.0,
        };
        sim.set_impedance(
            i,
            Impedance {
                target: t,
                stiffness: 2.0,
                damping: 0.02,
                max_effort: 0.6,
            },
        )
        .expect("cmd");
    }
    (sim, id)
}

#[test]
fn stepping_is_deterministic_and_snapshots_restore_exactly() {
    let (mut a, id) = scene_with_box();
    let (mut b, _) = scene_with_box();
    a.step_n(300, 0.001);
    b.step_n(300, 0.001);
    assert_eq!(
        a.object_pose(id).expect("pose"),
        b.object_pose(id).expect("pose")
    );
    let snap = a.snapshot();
    a.step_n(200, 0.001);
    let after: Vec<JointState> = a.joint_states();
    let pose = a.object_pose(id).expect("pose");
    a.restore(&snap);
    assert!((a.time() - 0.3).abs() < 1e-6);
    a.step_n(200, 0.001);
    assert_eq!(
        a.joint_states(),
        after,
        "restore + same steps = same joints"
    );
    assert_eq!(
        a.object_pose(id).expect("pose"),
        pose,
        "restore + same steps = same object"
    );
}

#[test]
fn run_pause_and_single_step() {
    let (mut sim, _) = scene_with_box();
    sim.fixed_dt = 0.001;
    assert_eq!(sim.advance(0.01, 100), 0, "paused: no steps");
    sim.single_step();
    assert_eq!(sim.advance(0.0, 100), 1);
    sim.play();
    assert_eq!(sim.advance(0.0105, 100), 10);
    sim.pause();
    assert!(!sim.is_running());
    assert_eq!(sim.steps(), 11);
}

#[test]
fn end_effector_trait_drives_the_hand() {
    let (sim, _) = scene_with_box();
    let mut ee: Box<dyn EndEffector> = Box::new(sim);
    let n = ee.joints().len();
    assert_eq!(n, 15);
    let names: Vec<String> = ee.joints().iter().map(|j| j.name.clone()).collect();
    assert!(names.iter().any(|n| n == "index_mcp"));
    assert!(ee.command(&[]).is_err(), "wrong length is an error");
    let mut cmd = vec![
        JointCommand {
            position: 0.0,
            stiffness: 2.0,
            damping: 0.02
        };
        n
    ];
    let idx = names
        .iter()
        .position(|n| n == "index_abd")
        .expect("index_abd");
    cmd[idx].position = 0.1;
    ee.command(&cmd).expect("command");
    let mut state = vec![JointState::default(); n];
    assert!(ee.read_state(&mut state[..1]).is_err());
    ee.read_state(&mut state).expect("state");
    assert!(ee.time() == 0.0);
    assert!(
        state[idx].effort > 0.1,
        "torque estimate follows the controller: {:?}",
        state[idx]
    );
    let contacts = ee.contacts();
    assert!(contacts.iter().any(|c| c.link == "index_distal"));
}

#[test]
fn contacts_and_torque_show_a_pressing_finger() {
    let (mut sim, id) = scene_with_box();
    sim.step_n(600, 0.001);
    let c = sim.link_contacts();
    let touching: Vec<&str> = c
        .iter()
        .filter(|c| c.in_contact)
        .map(|c| c.link.as_str())
        .collect();
    println!("touching: {touching:?}");
    assert!(
        touching.iter().any(|l| l.starts_with("thumb")),
        "{touching:?}"
    );
    assert!(
        touching.iter().any(|l| l.starts_with("index")),
        "{touching:?}"
    );
    let force: f32 = c
        .iter()
        .filter(|c| c.link.starts_with("index"))
        .map(|c| c.normal_force)
        .sum();
    assert!(force > 0.5, "index normal force {force}");
    // The same contacts as points with normals and forces (what the viewport draws).
    let points = sim.contact_points();
    let index: Vec<_> = points
        .iter()
        .filter(|p| p.link.starts_with("index"))
        .collect();
    assert!(!index.is_empty(), "{points:?}");
    let sum: f32 = index.iter().map(|p| p.force).sum();
    assert!(
        (sum - force).abs() < 0.1 * force + 0.05,
        "points {sum} N vs link {force} N"
    );
    let box_centre = sim.object_pose(id).expect("pose").translation;
    for p in &index {
        assert!((p.normal.length() - 1.0).abs() < 1e-3);
        // Normals point from the box into the finger.
        assert!(p.normal.dot(p.point - box_centre) > 0.0, "{p:?}");
    }
    let i = sim.dof_index("index_mcp").expect("joint");
    let s = sim.joint_state(i);
    assert!(s.effort > 0.05, "blocked finger shows torque: {s:?}");
    assert!(
        !c.iter()
            .any(|c| c.link.starts_with("little") && c.in_contact)
    );
}

#[test]
fn pistol_trigger_travel_is_readable() {
    let mut sim = Sim::new(
        &hand(),
        &SimConfig {
            gravity: Vec3::ZERO,
            ..SimConfig::default()
        },
    )
    .expect("sim");
    let spec = PistolSpec {
        pose: Pose::from_translation(Vec3::new(0.3, 0.0, 0.0)),
        ..PistolSpec::default()
    };
    let id = sim.add_pistol(&spec).expect("pistol");
    sim.step_n(100, 0.001);
    let t0 = sim.trigger_travel(id).expect("travel");
    assert!(t0.abs() < 1e-3, "released trigger at {t0}");
    assert!(sim.trigger_travel(engine::ObjectId(99)).is_none());
    assert!(sim.puck_displacement(id).is_none());
}

#[test]
fn puck_reports_six_dof_displacement_and_springs_back() {
    let mut sim = Sim::new(&hand(), &SimConfig::default()).expect("sim");
    let rest = Pose::from_translation(Vec3::new(0.0, 0.3, 0.0));
    let id = sim
        .add_puck(&PuckSpec {
            pose: rest,
            ..PuckSpec::default()
        })
        .expect("puck");
    sim.step_n(500, 0.001);
    let d = sim.puck_displacement(id).expect("displacement");
    // Gravity (0.1 kg at 800 N/m) sags it ~1.2 mm along -z, nothing else.
    assert!((d[2] + 0.981 / 800.0).abs() < 3e-4, "{d:?}");
    assert!(d[0].abs() < 1e-4 && d[1].abs() < 1e-4, "{d:?}");
    // Push it sideways and let go: it returns.
    let mut p = rest;
    p.translation += Vec3::new(0.01, 0.0, 0.0);
    sim.set_object_pose(id, p).expect("teleport");
    sim.step_n(2000, 0.001);
    let d = sim.puck_displacement(id).expect("displacement");
    assert!(d[0].abs() < 1e-3, "springs back: {d:?}");
}

#[test]
fn table_and_kinematic_mount() {
    let cfg = SimConfig {
        table: Some(TableSpec {
            top: Vec3::new(0.0, 0.0, -0.05),
            size: Vec3::new(0.5, 0.5, 0.02),
            friction: 1.0,
        }),
        hand: engine::HandOptions {
            kinematic_mount: true,
            ..engine::HandOptions::default()
        },
        ..SimConfig::default()
    };
    let mut sim = Sim::new(&hand(), &cfg).expect("sim");
    let id = sim.add_object(&ObjectSpec::cube(
        "c",
        0.03,
        0.05,
        Pose::from_translation(Vec3::new(0.2, 0.0, 0.0)),
    ));
    sim.step_n(1000, 0.001);
    let z = sim.object_pose(id).expect("pose").translation.z;
    assert!(
        (z - (-0.05 + 0.015)).abs() < 2e-3,
        "cube rests on the table: z = {z}"
    );
    let before = sim.link_pose("index_tip").expect("tip").translation;
    sim.set_mount_pose(Pose::from_translation(Vec3::new(0.0, 0.0, 0.02)));
    sim.step_n(50, 0.001);
    let after = sim.link_pose("index_tip").expect("tip").translation;
    assert!(
        (after.z - before.z - 0.02).abs() < 2e-3,
        "hand follows its mount: {before:?} → {after:?}"
    );
}
