#![allow(clippy::unwrap_used, clippy::expect_used)]
//! The DLR/HIT Hand II adapter on the simulated hand: slave commands → adapter → limited
//! end effector → Rapier. Grasps the 5 cm box in 2-, 3- and 5-finger mode and moves it in task
//! space. `survey_all_directions` (ignored; `MODE=2|3|5`) prints every direction's range.

use dlr_hit_hand::DlrHitHand;
use engine::{ObjectId, Pose, Sim, Vec3};
use tasklib::adapter::{Adapter, Phase, TaskInput};
use tasklib::effector::{EffectorLimits, LimitedEffector};
use tasklib::gesture::{Dof, FingerMode, Manipulation};
use tasklib::slave::Slave;
use tasklib::state::SlaveState;
use tasklib::wire::TaskCommand;

/// Control cycle (s) and physics steps per cycle.
const CYCLE: f32 = 0.01;
const STEPS: usize = 10;

struct Rig {
    mode: FingerMode,
    hand: LimitedEffector<Sim>,
    adapter: DlrHitHand,
    slave: Slave,
    object: ObjectId,
}

impl Rig {
    fn new() -> Self {
        Self::with_mode(FingerMode::Three)
    }

    fn with_mode(mode: FingerMode) -> Self {
        let (_, sim, object) = headless::builtin_box_scene(mode).unwrap();
        Self {
            mode,
            hand: LimitedEffector::new(sim, EffectorLimits::default()),
            adapter: DlrHitHand::new().unwrap(),
            slave: Slave::new(),
            object,
        }
    }

    fn cycle(&mut self, cmd: TaskCommand) -> tasklib::adapter::CycleReport {
        self.slave.receive(cmd).unwrap();
        let r = self
            .adapter
            .cycle(&TaskInput::from_slave(&self.slave), &mut self.hand)
            .unwrap();
        self.hand.inner_mut().step_n(STEPS, CYCLE / STEPS as f32);
        r
    }

    fn box_pose(&self) -> Pose {
        self.hand.inner().object_pose(self.object).unwrap()
    }
}

/// Grasps the box (gravity on once held); returns the box pose when the task frame latched.
fn grasp(rig: &mut Rig) -> Pose {
    let g = TaskCommand::new(SlaveState::Grasp(rig.mode));
    for i in 0..300 {
        let r = rig.cycle(g);
        if r.phase == Phase::Hold {
            rig.hand.inner_mut().set_gravity(Vec3::new(0.0, 0.0, -9.81));
        }
        if rig.adapter.task_frame().is_some() {
            println!("grasped after {} cycles: {r:?}", i + 1);
            return rig.box_pose();
        }
    }
    panic!("no grasp after 3 s: phase {:?}", rig.adapter.phase());
}

/// Ramps `manip` to `amount` (mm or deg) at 10 units/s, holds 0.5 s; returns the displacement
/// achieved in the task frame (all six DoF) and whether the box is still held.
fn manipulate(rig: &mut Rig, manip: Manipulation, amount: f32) -> ([f32; 6], bool) {
    let start = grasp(rig);
    let frame = rig.adapter.task_frame().unwrap();
    let state = SlaveState::Manipulate {
        mode: rig.mode,
        manip,
    };
    let n = (amount / (10.0 * CYCLE)).ceil() as usize;
    let mut last = None;
    for i in 1..=n + 50 {
        let dx = manip.dir.sign() * amount * (i.min(n) as f32 / n as f32);
        last = Some(rig.cycle(TaskCommand { state, dx }));
    }
    let motion = rig.box_pose() * start.inverse();
    let achieved = frame.displacement_of(motion);
    if std::env::var_os("DIAG").is_some() {
        diagnose(rig, motion);
    }
    let r = last.unwrap();
    let moved = (rig.box_pose().translation - start.translation).length();
    let held = r.in_contact >= 2 && moved < 0.05;
    println!("{manip}: achieved {achieved:.2?} report {r:?}");
    (achieved, held)
}

/// Prints, per finger, how far the measured cap centre is from its rigid-grasp target and
/// from where the box's actual motion would have put it (mm).
fn diagnose(rig: &Rig, motion: Pose) {
    use tasklib::effector::{EndEffector, JointState};
    let space = rig.adapter.task_space();
    let grasp = space.grasp().unwrap();
    let mut state = vec![JointState::default(); rig.hand.joints().len()];
    rig.hand.read_state(&mut state).unwrap();
    let q: Vec<f32> = state.iter().map(|s| s.position).collect();
    let mut targets = vec![Vec3::ZERO; grasp.fingers.len()];
    grasp
        .model
        .contact_targets(&TaskInput::from_slave(&rig.slave).targets, &mut targets);
    for ((&f, t), c0) in grasp
        .fingers
        .iter()
        .zip(&targets)
        .zip(grasp.model.contacts())
    {
        let cap = space.chains().tip(f, &q).unwrap();
        let glued = motion.transform_point(*c0);
        println!(
            "  finger {f}: cap-target {:.2?} mm, cap-glued {:.2?} mm",
            (cap - *t) * 1e3,
            (cap - glued) * 1e3
        );
    }
}

#[test]
fn every_mode_grasps_and_holds_the_box_under_gravity() {
    for mode in FingerMode::ALL {
        let mut rig = Rig::with_mode(mode);
        let start = grasp(&mut rig);
        let hold = TaskCommand::new(SlaveState::Grasp(mode));
        let mut r = rig.cycle(hold);
        for _ in 0..100 {
            r = rig.cycle(hold);
        }
        let sag = (rig.box_pose().translation - start.translation).length() * 1e3;
        let turn = (rig.box_pose().rotation * start.rotation.inverse())
            .to_axis_angle()
            .1
            .to_degrees();
        println!("mode {mode}: hold 1 s: sag {sag:.2} mm, turned {turn:.1} deg, {r:?}");
        assert_eq!(r.phase, Phase::Hold);
        assert_eq!(r.in_contact, r.assigned, "mode {mode}: {r:?}");
        assert!(
            sag < 2.0,
            "mode {mode}: box sagged {sag:.2} mm under gravity"
        );
        // Release: the fingers back off along their approach, then the hand opens.
        let mut r = rig.cycle(TaskCommand::new(SlaveState::Standby));
        assert_eq!(r.phase, Phase::Release);
        assert!(rig.adapter.task_frame().is_none());
        for _ in 0..60 {
            r = rig.cycle(TaskCommand::new(SlaveState::Standby));
        }
        assert_eq!(r.phase, Phase::Idle);
    }
}

#[test]
fn grasp3_and_grasp5_translate_the_box_along_y_and_z() {
    let cases = [
        (FingerMode::Three, "YTP", 1.0),
        (FingerMode::Three, "ZTN", -1.0),
        (FingerMode::Five, "YTP", 1.0),
    ];
    for (mode, code, sign) in cases {
        let mut rig = Rig::with_mode(mode);
        let m: Manipulation = code.parse().unwrap();
        let (achieved, held) = manipulate(&mut rig, m, 12.0);
        assert!(held, "{mode}:{code}: dropped: {achieved:?}");
        let along = sign * achieved[m.dof.index()];
        assert!(along >= 10.0, "{mode}:{code}: {along:.2} mm, {achieved:?}");
    }
}

#[test]
fn grasp3_moves_the_box_along_plus_x() {
    let mut rig = Rig::new();
    let xtp: Manipulation = "XTP".parse().unwrap();
    let (achieved, held) = manipulate(&mut rig, xtp, 12.0);
    assert!(held, "dropped: {achieved:?}");
    assert!(achieved[Dof::XT.index()] >= 10.0, "XT {achieved:?}");
}

#[test]
#[ignore = "survey printout"]
fn survey_all_directions() {
    let mode: FingerMode = std::env::var("MODE").map_or(FingerMode::Three, |m| m.parse().unwrap());
    for m in Manipulation::ALL.into_iter().filter(|m| mode.allows(m.dof)) {
        let mut rig = Rig::with_mode(mode);
        let amount: f32 = std::env::var("AMOUNT").map_or(0.6, |a| a.parse().unwrap())
            * [20.0, 17.0, 15.0, 26.0, 31.0, 26.0][m.dof.index()];
        let (a, held) = manipulate(&mut rig, m, amount);
        let i = m.dof.index();
        let unintended = a
            .iter()
            .enumerate()
            .filter(|(k, _)| *k != i)
            .fold(0.0f32, |u, (_, v)| u.max(v.abs()));
        println!(
            "SURVEY {m}: achieved {:.2} {} unintended {unintended:.2} held {held} saturated {}",
            a[i],
            m.dof.unit(),
            rig.adapter.saturated()
        );
    }
}

#[test]
fn a_jumping_target_moves_the_box_at_a_bounded_speed() {
    let mut rig = Rig::new();
    let start = grasp(&mut rig);
    let frame = rig.adapter.task_frame().unwrap();
    let manip: Manipulation = "YTP".parse().unwrap();
    let state = SlaveState::Manipulate {
        mode: FingerMode::Three,
        manip,
    };
    let speed = rig.adapter.config().max_task_speed;
    let along = |rig: &Rig| frame.displacement_of(rig.box_pose() * start.inverse())[3];
    // The slave's target jumps to 15 mm at once (as after a link outage).
    for _ in 0..10 {
        rig.cycle(TaskCommand { state, dx: 15.0 });
    }
    let after_100ms = along(&rig);
    assert!(
        after_100ms <= speed * 0.1 + 1.0,
        "moved {after_100ms:.1} mm in 0.1 s (limit {speed} mm/s)"
    );
    for _ in 0..90 {
        rig.cycle(TaskCommand { state, dx: 15.0 });
    }
    let after_1s = along(&rig);
    assert!(
        (after_1s - 15.0).abs() < 1.5,
        "reaches the target: {after_1s:.1} mm"
    );
}
