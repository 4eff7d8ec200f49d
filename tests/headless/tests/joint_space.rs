//! The joint-space baseline through the workcell (`--control joint`): the glove's joint angles
//! drive the built-in DLR/HIT Hand II and a corpus URDF hand directly, closing on the object,
//! holding it off its tray and opening again, several times in a row; and a switch
//! task → joint → task at run time moves no joint target by more than the ramp allows.
#![allow(clippy::unwrap_used)]

use handyman::poses::{grasp_pose, open_hand};
use tasklib::adapter::{Phase, TaskInput};
use tasklib::effector::EndEffector;
use tasklib::gesture::{FingerMode, GraspKind};
use tasklib::state::SlaveState;
use workcell::control::RAMP_CYCLES;
use workcell::{Control, Workcell, WorkcellConfig};

/// Glove angles `share` of the way from `a` to `b`.
fn blend(a: &[f32; 22], b: &[f32; 22], share: f32) -> [f32; 22] {
    std::array::from_fn(|i| a[i] + (b[i] - a[i]) * share)
}

/// Largest change of any joint target from one cycle to the next.
fn step(before: &[f32], after: &[f32]) -> f32 {
    before
        .iter()
        .zip(after)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f32::max)
}

/// What one round of [`grasp_rounds`] measured.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Round {
    /// The object was in reach when the glove began to close.
    in_reach: bool,
    /// Hand links touching the object at the end of the hold.
    touching: u32,
    /// The most hand links touching it at once while the glove was closed.
    touching_most: u32,
    /// The object was held off its tray at the end of the hold.
    held: bool,
    /// Hand links touching it once the glove had opened.
    touching_open: u32,
}

fn touching(cell: &Workcell) -> u32 {
    let id = cell.object_id().unwrap();
    cell.sim().unwrap().object_contacts(id).hand_links
}

/// Closes the glove over 0.3 s, holds 2 s, opens over 0.5 s and waits 1 s, `rounds` times.
fn grasp_rounds(cell: &mut Workcell, closed: &[f32; 22], rounds: usize) -> Vec<Round> {
    let open = open_hand();
    let mut out = Vec::new();
    for _ in 0..rounds {
        let in_reach = cell.object().unwrap().in_reach;
        for i in 0..=30 {
            cell.joint_cycle(&blend(&open, closed, i as f32 / 30.0))
                .unwrap();
        }
        let mut touching_most = 0;
        for _ in 0..200 {
            let r = cell.joint_cycle(closed).unwrap();
            assert_eq!(r.phase, Phase::JointSpace);
            touching_most = touching_most.max(touching(cell));
        }
        let o = cell.object().unwrap();
        let (held, touching_hold) = (o.held && !o.on_support, touching(cell));
        for i in 0..=50 {
            cell.joint_cycle(&blend(closed, &open, i as f32 / 50.0))
                .unwrap();
        }
        for _ in 0..100 {
            cell.joint_cycle(&open).unwrap();
        }
        out.push(Round {
            in_reach,
            touching: touching_hold,
            touching_most,
            held,
            touching_open: touching(cell),
        });
    }
    out
}

/// The `kind` grasp pose with the thumb, index and middle flexed `more` (rad) at every joint:
/// an operator in joint space closes until the hand squeezes the object.
fn squeeze(kind: GraspKind, more: f32) -> [f32; 22] {
    use handyman::Sensor as S;
    let mut p = grasp_pose(kind);
    for s in [
        S::ThumbMcp,
        S::ThumbIp,
        S::IndexMcp,
        S::IndexPip,
        S::MiddleMcp,
        S::MiddlePip,
    ] {
        p[s.index()] += more;
    }
    p
}

fn joint_cell(hand: String) -> Workcell {
    Workcell::new(WorkcellConfig {
        hand,
        mode: FingerMode::Three,
        control: Control::Joint,
        ..WorkcellConfig::default()
    })
    .unwrap()
}

#[test]
fn the_glove_grasps_holds_and_releases_the_box_on_the_builtin_hand() {
    let mut cell = joint_cell(engine::builtin::DEFAULT_HAND.into());
    // An operator in joint space closes until the hand squeezes the box.
    let rounds = grasp_rounds(&mut cell, &squeeze(GraspKind::Five, 0.45), 3);
    let o = cell.object().unwrap().clone();
    println!(
        "builtin, joint space: {rounds:?}; drops {}, re-placed {}",
        o.drops, o.replaced
    );
    // Opening the glove lets the fingers go at once (no set-down as in task space): the box
    // may tumble off its tray, and is re-placed when the next grasp begins.
    assert!(o.replaced >= rounds.iter().filter(|r| !r.in_reach).count() as u64);
    for (i, r) in rounds.iter().enumerate() {
        assert!(
            r.held && r.touching >= 3,
            "round {i}: held off its tray: {r:?}"
        );
        assert_eq!(r.touching_open, 0, "round {i}: the opened glove lets go");
    }
    assert_eq!(cell.errors(), 0);
    assert!(cell.report().is_some_and(|r| r.phase == Phase::JointSpace));
}

#[test]
fn the_glove_closes_and_opens_a_corpus_hand() {
    let Some(hand) = headless::corpus_hand("allegro_hand/allegro_hand_right.urdf") else {
        return;
    };
    let mut cell = joint_cell(hand);
    let open = open_hand();
    cell.joint_cycle(&open).unwrap();
    let rest = cell.joint_targets().to_vec();
    let rounds = grasp_rounds(&mut cell, &squeeze(GraspKind::Three, 0.3), 3);
    println!("allegro, joint space: {rounds:?}");
    for (i, r) in rounds.iter().enumerate() {
        assert!(r.in_reach, "round {i}: the object waits in reach");
        // The Allegro's fingers close on the box in joint space but do not hold it (nothing
        // adapts the pose to the object), so where it ends after 2 s of pushing turns on the
        // last bits of the arithmetic: count the contact while the glove is closed.
        assert!(
            r.touching_most >= 2,
            "round {i}: the fingers close on the object: {r:?}"
        );
        assert_eq!(r.touching_open, 0, "round {i}: and open off it");
    }
    assert!(
        step(&rest, cell.joint_targets()) < 1e-4,
        "the opened glove is the open hand again"
    );
    assert_eq!(cell.errors(), 0);
}

#[test]
fn a_switch_task_joint_task_ramps_the_joint_targets() {
    let mut cell = Workcell::new(WorkcellConfig::default()).unwrap();
    let grasp = TaskInput {
        state: SlaveState::Grasp(FingerMode::Three),
        targets: [0.0; 6],
    };
    for _ in 0..200 {
        cell.cycle(&grasp).unwrap();
    }
    assert_eq!(cell.report().unwrap().phase, Phase::Hold);
    let held_pose = cell.joint_targets().to_vec();
    let ranges: Vec<f32> = cell
        .sim()
        .unwrap()
        .joints()
        .iter()
        .map(|j| j.upper - j.lower)
        .collect();
    let bound = ranges.iter().copied().fold(0.0, f32::max) / RAMP_CYCLES + 1e-5;
    let mut largest = [0.0f32; 2];
    let mut travelled = [0.0f32; 2];
    // Task → joint: the glove is open, the hand held the box.
    cell.set_control(Control::Joint);
    assert!(
        cell.cycle(&grasp).is_err(),
        "a task command is refused in joint space"
    );
    let open = open_hand();
    let mut before = held_pose.clone();
    for _ in 0..100 {
        cell.joint_cycle(&open).unwrap();
        largest[0] = largest[0].max(step(&before, cell.joint_targets()));
        before = cell.joint_targets().to_vec();
    }
    assert!(!cell.ramping(), "the ramp has ended");
    travelled[0] = step(&held_pose, cell.joint_targets());
    // Joint → task: the glove is open, the slave grasps again.
    let joint_pose = cell.joint_targets().to_vec();
    cell.set_control(Control::Task);
    assert!(
        cell.joint_cycle(&open).is_err(),
        "glove angles are refused in task space"
    );
    for _ in 0..100 {
        cell.cycle(&TaskInput::STANDBY).unwrap();
        largest[1] = largest[1].max(step(&before, cell.joint_targets()));
        before = cell.joint_targets().to_vec();
    }
    travelled[1] = step(&joint_pose, cell.joint_targets());
    println!(
        "switch task→joint: largest target step {:.4} rad (travelled {:.3}); joint→task: {:.4} rad \
         (travelled {:.3}); ramp bound {bound:.4} rad/cycle",
        largest[0], travelled[0], largest[1], travelled[1]
    );
    for (k, step) in largest.iter().enumerate() {
        assert!(*step <= bound, "switch {k}: a step of {step} rad");
    }
    assert!(
        travelled[0] > 5.0 * bound,
        "the switch moved the hand: {travelled:?}"
    );
    assert_eq!(cell.errors(), 2, "the two refused cycles");
}
