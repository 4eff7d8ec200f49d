//! Running scenarios: a task list straight into the slave, or a glove trace through the whole
//! chain (HandyMan → master → wire bytes → slave); one [`TaskResult`] per task.

use engine::Pose;
use handyman::glove::Trace;
use handyman::recognizer::{HandymanConfig, Pipeline};
use serde::Serialize;
use tasklib::adapter::{CycleReport, Phase};
use tasklib::gesture::{Dof, Manipulation};
use tasklib::state::{MasterState, SlaveState};
use tasklib::wire::TaskCommand;
use tasklib::{FingerMode, Gesture};

use super::rig::{CONTROL_PERIOD, ScenarioRig};
use super::steps::TaskStep;
use crate::error::Result;

/// Speed of a commanded manipulation ramp (mm/s or deg/s).
pub const RAMP_RATE: f32 = 10.0;
/// Time a task's final command is held before it is measured (s).
pub const SETTLE: f32 = 0.5;
/// Longest a grasp may take to close and latch (s).
pub const GRASP_TIMEOUT: f32 = 3.0;
/// An object further than this from where it was grasped is dropped (m).
pub const DROP_DISTANCE: f32 = 0.03;
/// A manipulation succeeds when it moves at least this share of the commanded amount the
/// right way…
pub const MIN_SHARE: f32 = 0.5;
/// …and the largest motion in the other DoF is at most this share of it (or [`NOISE_FLOOR`]).
pub const MAX_UNINTENDED: f32 = 0.1;
/// Unintended motion below this (mm or deg) never fails a task.
pub const NOISE_FLOOR: f32 = 0.5;
/// In a glove-driven run the operator may command more than the grasp can reach: a
/// manipulation episode that moves this far the right way (mm or deg) has done its job.
pub const MOVED_ENOUGH: f32 = 3.0;

/// The outcome of one task.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TaskResult {
    /// The task's code (`3:XTP`, `GRASP3`, …).
    pub task: String,
    /// Whether it did what it asked.
    pub success: bool,
    /// Motion along/about the commanded DoF (mm or deg; 0 for other tasks).
    pub achieved: f32,
    /// The commanded displacement (mm or deg; 0 for other tasks).
    pub commanded: f32,
    /// `mm`, `deg`, or empty.
    pub unit: &'static str,
    /// Largest motion in the other DoF of the same kind that the grasp controls (mm or deg).
    pub unintended: f32,
    /// Largest motion in the DoF of the other kind (deg during a translation, mm during a
    /// rotation).
    pub unintended_other: f32,
    /// Whether the object left the grasp.
    pub dropped: bool,
    /// Simulated time the task took (s).
    pub seconds: f32,
    /// Why it failed or what was special, if anything.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub note: Option<String>,
}

impl TaskResult {
    fn new(task: Gesture) -> Self {
        Self {
            task: task.code(),
            success: false,
            achieved: 0.0,
            commanded: 0.0,
            unit: "",
            unintended: 0.0,
            unintended_other: 0.0,
            dropped: false,
            seconds: 0.0,
            note: None,
        }
    }
}

/// Object motion of one manipulation, split as [`TaskResult`] reports it.
fn measure(
    r: &mut TaskResult,
    (mode, manip): (FingerMode, Manipulation),
    commanded: f32,
    enough: Option<f32>,
    d: [f32; 6],
) {
    let i = manip.dof.index();
    r.unit = manip.dof.unit();
    r.commanded = commanded;
    r.achieved = d[i];
    for dof in Dof::ALL.into_iter().filter(|&k| k != manip.dof) {
        let v = d[dof.index()].abs();
        if dof.is_rotation() != manip.dof.is_rotation() {
            r.unintended_other = r.unintended_other.max(v);
        } else if mode.allows(dof) {
            r.unintended = r.unintended.max(v);
        }
    }
    let share = MIN_SHARE * commanded.abs();
    let needed = enough.map_or(share, |e| e.min(share)).max(f32::EPSILON);
    let right_way = r.achieved * manip.dir.sign() >= needed;
    let clean = r.unintended <= (MAX_UNINTENDED * r.achieved.abs()).max(NOISE_FLOOR);
    r.success = right_way && clean && !r.dropped;
    if !right_way {
        r.note = Some(format!(
            "moved {:.1} {} of the {:.1} commanded",
            r.achieved, r.unit, commanded
        ));
    } else if !clean {
        r.note = Some(format!(
            "unintended motion {:.1} {} is over {:.0} % of {:.1}",
            r.unintended,
            r.unit,
            MAX_UNINTENDED * 100.0,
            r.achieved.abs()
        ));
    }
}

/// Runs `steps` on `rig`: each static task is commanded until it is done (a grasp latched, the
/// hand open), each manipulation is ramped to its amount at [`RAMP_RATE`] and held
/// [`SETTLE`]. A task the slave or the adapter refuses fails with the reason and the run goes
/// on.
pub fn run_steps(rig: &mut ScenarioRig, steps: &[TaskStep]) -> Vec<TaskResult> {
    let mut grasped: Option<Pose> = None;
    steps
        .iter()
        .map(|step| {
            let t0 = rig.cycles();
            let mut r = TaskResult::new(step.task);
            let outcome = match step.task {
                Gesture::Manipulate { mode, manip } => {
                    run_manipulation(rig, mode, manip, step.amount, &mut r)
                }
                _ => run_static(rig, step, &mut r, &mut grasped),
            };
            if let Err(e) = outcome {
                r.success = false;
                r.note = Some(e.to_string());
            }
            if let (Some(start), Some(now)) = (grasped, rig.object_pose())
                && (now.translation - start.translation).length() > DROP_DISTANCE
            {
                r.dropped = true;
                r.success = false;
            }
            r.seconds = (rig.cycles() - t0) as f32 * CONTROL_PERIOD;
            r
        })
        .collect()
}

fn cycles(seconds: f32) -> usize {
    (seconds / CONTROL_PERIOD).round().max(1.0) as usize
}

fn run_static(
    rig: &mut ScenarioRig,
    step: &TaskStep,
    r: &mut TaskResult,
    grasped: &mut Option<Pose>,
) -> Result<()> {
    let cmd = TaskCommand::new(step.slave_state());
    match step.slave_state() {
        SlaveState::Standby => {
            let mut last = rig.cycle(cmd)?;
            for _ in 0..cycles(SETTLE) {
                last = rig.cycle(cmd)?;
            }
            *grasped = None;
            r.success = last.phase == Phase::Idle;
        }
        SlaveState::Grasp(_) => {
            let mut last: Option<CycleReport> = None;
            for _ in 0..cycles(GRASP_TIMEOUT) {
                last = Some(rig.cycle(cmd)?);
                if rig.task_frame().is_some() {
                    break;
                }
            }
            let start = rig.object_pose();
            for _ in 0..cycles(SETTLE) {
                last = Some(rig.cycle(cmd)?);
            }
            let held = last.is_some_and(|l| l.assigned > 0 && l.in_contact == l.assigned);
            r.success = held && rig.task_frame().is_some();
            if !r.success {
                r.note = Some(format!("not held after {GRASP_TIMEOUT} s: {last:?}"));
            }
            if grasped.is_none() {
                *grasped = start;
            }
        }
        SlaveState::Pistol(_) => run_pistol(rig, step, cmd, r, grasped)?,
        SlaveState::Manipulate { .. } => {}
    }
    Ok(())
}

/// Trigger travel that counts as squeezed / released (share of the full travel).
const SQUEEZED: f32 = 0.8;
const RELEASED: f32 = 0.2;

/// A pistol task: grip the tool (until the grip holds), squeeze or release the trigger;
/// `achieved` is the trigger's travel (mm).
fn run_pistol(
    rig: &mut ScenarioRig,
    step: &TaskStep,
    cmd: TaskCommand,
    r: &mut TaskResult,
    grasped: &mut Option<Pose>,
) -> Result<()> {
    let mut last = rig.cycle(cmd)?;
    for _ in 0..cycles(GRASP_TIMEOUT) {
        if last.phase == Phase::Hold {
            break;
        }
        last = rig.cycle(cmd)?;
    }
    for _ in 0..cycles(SETTLE) {
        last = rig.cycle(cmd)?;
    }
    if grasped.is_none() {
        *grasped = rig.object_pose();
    }
    let full = super::rig::PISTOL.travel;
    let travel = rig.trigger_travel().unwrap_or(0.0);
    r.unit = "mm";
    r.achieved = travel * 1e3;
    let held = last.phase == Phase::Hold && last.in_contact == last.assigned;
    let trigger_ok = match step.task {
        Gesture::Trigger(tasklib::gesture::Trigger::Squeeze) => {
            r.commanded = full * 1e3;
            travel >= SQUEEZED * full
        }
        _ => travel <= RELEASED * full,
    };
    r.success = held && trigger_ok;
    if !held {
        r.note = Some(format!("the grip does not hold: {last:?}"));
    } else if !trigger_ok {
        r.note = Some(format!(
            "trigger at {:.1} of {:.1} mm",
            travel * 1e3,
            full * 1e3
        ));
    }
    Ok(())
}

fn run_manipulation(
    rig: &mut ScenarioRig,
    mode: FingerMode,
    manip: Manipulation,
    amount: f32,
    r: &mut TaskResult,
) -> Result<()> {
    let frame = rig.task_frame();
    let start = rig.object_pose();
    let base = rig.slave().target(manip.dof);
    let state = SlaveState::Manipulate { mode, manip };
    let ramp = cycles(amount.abs() / RAMP_RATE);
    for i in 1..=ramp + cycles(SETTLE) {
        let share = i.min(ramp) as f32 / ramp as f32;
        rig.cycle(TaskCommand {
            state,
            dx: base + amount * share,
        })?;
    }
    let (Some(frame), Some(start), Some(end)) = (frame, start, rig.object_pose()) else {
        r.note = Some("no grasp to manipulate".into());
        return Ok(());
    };
    r.dropped = (end.translation - start.translation).length() > DROP_DISTANCE;
    let d = frame.displacement_of(end * start.inverse());
    measure(r, (mode, manip), amount, None, d);
    Ok(())
}

/// One episode of the full chain: a slave state held from `start` cycles on.
struct Episode {
    state: SlaveState,
    start_cycle: u64,
    object: Option<Pose>,
    target: f32,
}

/// Runs a glove trace through the whole chain in simulated time — HandyMan recognition and
/// the master TaskMan every recognition cycle, its command encoded to wire bytes and decoded
/// by the slave, the rig every control cycle — and reports every slave state it went through
/// as a task (a manipulation episode measured like [`run_steps`]' manipulations, with the
/// master's displacement as the commanded amount).
pub fn run_trace(rig: &mut ScenarioRig, trace: &Trace) -> Result<Vec<TaskResult>> {
    let cfg = HandymanConfig::default();
    let per_cycle = (cfg.cycle_s / f64::from(CONTROL_PERIOD)).round().max(1.0) as usize;
    let mut pipeline = Pipeline::new(cfg, MasterState::Standby)?;
    let mut reports = Vec::new();
    let mut results = Vec::new();
    let mut episode = Episode {
        state: SlaveState::Standby,
        start_cycle: 0,
        object: rig.object_pose(),
        target: 0.0,
    };
    let mut grasped: Option<Pose> = None;
    let mut last = None;
    for s in &trace.samples {
        reports.clear();
        pipeline.push(s, &mut reports)?;
        for out in &reports {
            let cmd = pipeline.master_mut().command(out.output.active_dx());
            let frame = cmd.encode();
            let _ = rig.slave_mut().receive_frame(&frame);
            let ack = rig.slave().ack();
            pipeline.master_mut().on_ack(ack);
            let now = rig.slave().state();
            if now != episode.state {
                results.push(close_episode(rig, &episode, last, &mut grasped));
                episode = Episode {
                    state: now,
                    start_cycle: rig.cycles(),
                    object: rig.object_pose(),
                    target: episode_target(rig, now),
                };
            }
            for _ in 0..per_cycle {
                last = rig.run_cycle().ok();
            }
        }
    }
    results.push(close_episode(rig, &episode, last, &mut grasped));
    results.retain(|r| r.task != Gesture::Standby.code() || r.seconds > 0.0);
    Ok(results)
}

fn episode_target(rig: &ScenarioRig, state: SlaveState) -> f32 {
    match state {
        SlaveState::Manipulate { manip, .. } => rig.slave().target(manip.dof),
        _ => 0.0,
    }
}

fn close_episode(
    rig: &ScenarioRig,
    e: &Episode,
    last: Option<CycleReport>,
    grasped: &mut Option<Pose>,
) -> TaskResult {
    let mut r = TaskResult::new(tasklib::adapter::task_of(e.state));
    r.seconds = (rig.cycles() - e.start_cycle) as f32 * CONTROL_PERIOD;
    let now = rig.object_pose();
    match e.state {
        SlaveState::Manipulate { mode, manip } => {
            let commanded = rig.slave().target(manip.dof) - e.target;
            if let (Some(frame), Some(start), Some(end)) = (rig.task_frame(), e.object, now) {
                let d = frame.displacement_of(end * start.inverse());
                measure(&mut r, (mode, manip), commanded, Some(MOVED_ENOUGH), d);
            } else {
                r.note = Some("no grasp to manipulate".into());
            }
        }
        SlaveState::Grasp(_) | SlaveState::Pistol(_) => {
            r.success = last.is_some_and(|l| l.assigned > 0 && l.in_contact == l.assigned);
            if grasped.is_none() {
                *grasped = now;
            }
        }
        SlaveState::Standby => {
            r.success = last.is_none_or(|l| l.phase == Phase::Idle);
            *grasped = None;
        }
    }
    if let (Some(start), Some(now)) = (*grasped, now)
        && (now.translation - start.translation).length() > DROP_DISTANCE
    {
        r.dropped = true;
        r.success = false;
    }
    r
}
