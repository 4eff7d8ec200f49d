//! Joint-space attempts: the conventional direct mapping the paper compares against (Sec.
//! V-B). The operator's calibrated glove angles drive the DLR/HIT Hand II's joints every
//! control cycle (`Workcell::joint_cycle`, the adapter's joint map): the operator closes the
//! hand on the box with the grasp pose, strokes the manipulation with the same finger motion
//! their task gesture uses, and holds still. Nothing is recognized and nothing is commanded in
//! task space, so an attempt succeeds when the object, still held, moved at least
//! [`JOINT_MOVED`] the intended way with the other DoF of its kind under 10 % of that (the
//! task-space rule's clean-motion test); it moved in the task frame a task-space 3-finger grasp
//! of the same box latches (the frame the tables measure in).

use std::sync::OnceLock;

use dlr_hit_hand::config::{CLOSING, FINGERS, JOINTS, assigned_fingers};
use dlr_hit_hand::joint_space::JointMap;
use engine::taskspace::TaskFrame;
use handyman::SENSORS;
use handyman::operator::{Builder, SyntheticOperator, Truth};
use handyman::poses::{self, Pose};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use tasklib::Gesture;
use tasklib::effector::{EndEffector, JointState};
use tasklib::gesture::Manipulation;
use tasklib::state::MasterState;
use workcell::{Control, Workcell, WorkcellConfig};

use super::task::{MODE, RANGE_STROKES, STROKE};
use crate::error::{Error, Result};
use crate::scenario::measure::{self, Asked, LIMITED_ENOUGH, MIN_SHARE, Reported};
use crate::scenario::{DirectSlave, TaskResult, TaskStep, run_steps};

/// Motion the intended way (mm or deg) that makes a joint-space attempt a success.
pub const JOINT_MOVED: f32 = LIMITED_ENOUGH;
/// Time the last glove pose is held after the trace (s), so the object comes to rest.
pub const SETTLE: f64 = 0.5;
/// The operator's squeeze (rad of flexion past the contact), drawn per attempt.
pub const SQUEEZE: (f32, f32) = (0.05, 0.2);
/// How long the operator holds the grasp before the stroke (s): the tray drops away first.
pub const GRASP_HOLD: f64 = 0.6;

/// What a task-space 3-finger grasp of the box looks like (computed once): the task frame
/// it latches, and the glove pose that the joint map turns into its finger joints.
#[derive(Debug, Clone, Copy)]
struct Reference {
    frame: TaskFrame,
    /// The glove pose (rad) whose direct mapping is the grasp's joints; the sensors the map
    /// does not use keep the 3-finger grasp gesture's values.
    glove: Pose,
    /// Which glove sensors drive a flexion joint of an assigned finger (the squeeze goes
    /// there), with the joint map's gain.
    squeeze: [f32; SENSORS],
}

fn reference() -> Result<Reference> {
    static REFERENCE: OnceLock<std::result::Result<Reference, String>> = OnceLock::new();
    REFERENCE
        .get_or_init(|| {
            let mut d = DirectSlave::new(super::task::workcell().map_err(|e| e.to_string())?);
            let grasp = TaskStep {
                task: Gesture::Grasp(MODE.grasp()),
                amount: 0.0,
            };
            run_steps(&mut d, &[grasp]);
            let frame = d
                .cell()
                .task_frame()
                .ok_or("the reference task-space grasp latched no task frame")?;
            let sim = d
                .cell()
                .sim()
                .ok_or("the reference workcell has no simulation")?;
            let mut state = vec![JointState::default(); sim.joints().len()];
            sim.read_state(&mut state).map_err(|e| e.to_string())?;
            let names: Vec<&str> = sim.joints().iter().map(|j| j.name.as_str()).collect();
            let mut glove = poses::pose_of(Gesture::Grasp(MODE.grasp())).unwrap_or([0.0; SENSORS]);
            let mut squeeze = [0.0; SENSORS];
            let map = JointMap::default();
            let assigned = assigned_fingers(MODE);
            for (f, finger) in FINGERS.iter().enumerate() {
                for (j, joint) in JOINTS.iter().enumerate() {
                    let src = map.sources[f][j];
                    let [Some(sensor), None] = src.sensors else {
                        continue;
                    };
                    let name = format!("{finger}_{joint}");
                    let Some(k) = names.iter().position(|n| *n == name) else {
                        return Err(format!("the hand has no joint {name}"));
                    };
                    if src.gain != 0.0 {
                        glove[sensor.index()] = (state[k].position - src.offset) / src.gain;
                        if assigned.contains(&f) && CLOSING[j] > 0.0 {
                            squeeze[sensor.index()] = CLOSING[j] / src.gain;
                        }
                    }
                }
            }
            Ok(Reference {
                frame,
                glove,
                squeeze,
            })
        })
        .clone()
        .map_err(Error::Experiment)
}

/// What one joint-space run saw.
struct Run {
    /// The object's displacement in the task frame from the stroke's start to the end.
    moved: [f32; 6],
    /// The furthest the intended way while held (mm or deg).
    furthest: f32,
    /// Whether the hand held the object when the stroke began, and at the end.
    held_at_start: bool,
    held_at_end: bool,
    /// Whether the tracker counted a drop after the stroke began (or the grasp never held).
    dropped: bool,
}

/// Runs the operator's joint-space trace: grasp pose, `strokes` strokes of `fraction` ×
/// a full one in `manip`, hold still.
fn run(
    op: &mut SyntheticOperator,
    manip: Manipulation,
    fraction: f32,
    strokes: usize,
    seed: u64,
) -> Result<Run> {
    let reference = reference()?;
    let frame = reference.frame;
    let profile = op.profile.clone();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    // The operator shapes the hand to the object they see and squeezes it by a habit of their
    // own, the fingers' flexion past the contact.
    let squeeze = rng.random_range(SQUEEZE.0..SQUEEZE.1);
    let mut grasp = reference.glove;
    for (g, k) in grasp.iter_mut().zip(reference.squeeze) {
        *g += squeeze * k;
    }
    let move_time = f64::from(profile.move_time) * rng.random_range(0.85..1.15);
    let mut b = Builder::new(&profile, &mut rng, MasterState::Standby);
    b.script.move_to(grasp, move_time);
    b.script.hold(GRASP_HOLD, Truth::Still);
    b.pause(Truth::Still);
    let stroke_at = b.script.duration();
    for i in 0..strokes {
        if i > 0 {
            b.pause(Truth::Still);
        }
        b.manipulate(MODE, manip, fraction);
    }
    b.pause(Truth::Still);
    let trace = op.render(&b.script, 1.0 / workcell::CONTROL_PERIOD)?;
    let mut cell = Workcell::new(WorkcellConfig {
        mode: MODE,
        control: Control::Joint,
        ..WorkcellConfig::default()
    })?;
    let settle = (SETTLE / workcell::CONTROL_PERIOD).round() as usize;
    let last = trace.samples.last().map(|s| s.values);
    let i = manip.dof.index();
    let sign = manip.dir.sign();
    let mut start = None;
    let mut drops_at_start = 0;
    let mut held_at_start = false;
    let mut furthest = 0.0f32;
    let angles = trace.samples.iter().map(|s| (s.t, s.values)).chain(
        last.into_iter()
            .flat_map(|v| std::iter::repeat_n((f64::INFINITY, v), settle)),
    );
    for (t, a) in angles {
        cell.joint_cycle(&a)?;
        let (Some(pose), Some(o)) = (cell.object_pose(), cell.object()) else {
            continue;
        };
        match start {
            None if t >= stroke_at => {
                start = Some(pose);
                drops_at_start = o.drops;
                held_at_start = o.held;
            }
            Some(s) if o.held && o.drops == drops_at_start => {
                let d = frame.displacement_of(pose * s.inverse());
                furthest = furthest.max(d[i] * sign);
            }
            _ => {}
        }
    }
    let (end, o) = (cell.object_pose(), cell.object());
    let moved = match (start, end) {
        (Some(s), Some(e)) => frame.displacement_of(e * s.inverse()),
        _ => [0.0; 6],
    };
    let held_at_end = o.is_some_and(|o| o.held);
    let dropped = o.is_some_and(|o| o.drops > drops_at_start) || (held_at_start && !held_at_end);
    Ok(Run {
        moved,
        furthest,
        held_at_start,
        held_at_end,
        dropped,
    })
}

/// One Table III attempt in joint space: the operator grasps, strokes `manip` once
/// ([`STROKE`]) and holds still; the attempt as one task (see the module docs).
pub fn attempt(op: &mut SyntheticOperator, manip: Manipulation, seed: u64) -> Result<TaskResult> {
    let run = run(op, manip, STROKE, 1, seed)?;
    let task = Gesture::Manipulate { mode: MODE, manip };
    let mut r = TaskResult::new(task);
    let needed = manip.dir.sign() * JOINT_MOVED / MIN_SHARE;
    let asked = Asked {
        commanded: needed,
        stroke: needed,
    };
    measure::manipulation(
        &mut r,
        (MODE, manip),
        asked,
        run.moved,
        Some(run.held_at_end),
        Reported::default(),
    );
    r.held = Some(run.held_at_end);
    if run.dropped || !run.held_at_start {
        r.success = false;
        r.dropped = run.dropped;
        r.note = Some(if run.held_at_start {
            "the object was dropped".into()
        } else {
            "the grasp never held the object".into()
        });
    } else if r.achieved * manip.dir.sign() <= -super::classify::MOVED {
        r.success = false;
        r.note = Some(format!(
            "unintended motion: the object went the wrong way ({:+.1} {})",
            r.achieved, r.unit
        ));
    } else if !r.success && r.note.as_deref().is_some_and(|n| n.starts_with("reached")) {
        r.note = Some(format!(
            "moved {:+.1} {} the intended way, under {JOINT_MOVED} {}",
            r.achieved, r.unit, r.unit
        ));
    }
    Ok(r)
}

/// One Table IV run in joint space: [`RANGE_STROKES`] full strokes of `manip`; the furthest
/// the object went that way while held (mm or deg).
pub fn reach(op: &mut SyntheticOperator, manip: Manipulation, seed: u64) -> Result<f32> {
    Ok(run(op, manip, 1.0, RANGE_STROKES, seed)?.furthest)
}
