//! Running scenarios: a task list straight into the slave ([`run_steps`]), or a glove trace
//! through the whole chain ([`run_trace`]: HandyMan → master → link datagrams → slave); one
//! [`TaskResult`] per task.

use engine::Pose;
use handyman::glove::Trace;
use handyman::recognizer::HandymanConfig;
use tasklib::adapter::{CycleReport, Phase};
use tasklib::gesture::{Manipulation, Trigger};
use tasklib::state::SlaveState;
use tasklib::wire::TaskCommand;
use tasklib::{FingerMode, Gesture};
use workcell::{CONTROL_PERIOD, Workcell};

use super::direct::DirectSlave;
use super::measure::{self, TaskResult, Watch};
use super::steps::TaskStep;
use crate::error::Result;
use crate::master_side::{InProcess, MasterSide};

/// Speed of a commanded manipulation ramp (mm/s or deg/s).
pub const RAMP_RATE: f32 = 10.0;
/// Time a task's final command is held before it is measured (s).
pub const SETTLE: f32 = 0.5;
/// Longest a grasp may take to close and latch (s).
pub const GRASP_TIMEOUT: f32 = 3.0;
/// Longest a release may take to set the object down and open the hand (s).
pub const RELEASE_TIMEOUT: f32 = 2.0;
/// Trigger travel that counts as squeezed / released (share of the full travel).
const SQUEEZED: f32 = 0.8;
const RELEASED: f32 = 0.2;

fn cycles(seconds: f32) -> usize {
    (seconds / CONTROL_PERIOD as f32).round().max(1.0) as usize
}

/// The adapter's report in words: "approach, 0 of 3 fingers touching".
fn in_words(r: Option<CycleReport>) -> String {
    match r {
        Some(r) if r.assigned > 0 => format!(
            "{}, {} of {} fingers touching",
            r.phase, r.in_contact, r.assigned
        ),
        Some(r) => r.phase.to_string(),
        None => "no adapter cycle ran".into(),
    }
}

/// The mimic followers resting on their limits where their couplings ask beyond, measured
/// in the cell's simulation (`engine::Sim::followers_at_stops`), as a clause to add to a
/// failure's note; empty when there are none.
fn followers_at_stops(cell: &Workcell) -> String {
    let stops = cell
        .sim()
        .map(|s| s.followers_at_stops())
        .unwrap_or_default();
    stops.iter().map(|f| format!("; {f}")).collect()
}

/// Whether a grasp holds: measured on the object when there is one, else every assigned
/// finger touching.
fn holds(cell: &Workcell, last: Option<CycleReport>) -> bool {
    match cell.object() {
        Some(o) => o.held,
        None => last.is_some_and(|l| l.assigned > 0 && l.in_contact == l.assigned),
    }
}

/// Runs `steps` on `d`: each static task is commanded until it is done (a grasp latched, the
/// hand open), each manipulation is ramped to its amount at [`RAMP_RATE`] and held
/// [`SETTLE`]. A task the slave or the adapter refuses fails with the reason and the run goes
/// on.
pub fn run_steps(d: &mut DirectSlave, steps: &[TaskStep]) -> Vec<TaskResult> {
    steps
        .iter()
        .map(|step| {
            let t0 = d.cell().cycles();
            let watch = Watch::start(d.cell());
            let mut r = TaskResult::new(step.task);
            if !r.check_applicable(step.slave_state(), d.cell()) {
                return r;
            }
            let outcome = match step.task {
                Gesture::Manipulate { mode, manip } => {
                    run_manipulation(d, mode, manip, step.amount, &mut r)
                }
                _ => run_static(d, step, &mut r),
            };
            if let Err(e) = outcome {
                r.success = false;
                r.note = Some(e.to_string());
            }
            watch.finish(d.cell(), &mut r);
            r.seconds = (d.cell().cycles() - t0) as f32 * CONTROL_PERIOD as f32;
            r
        })
        .collect()
}

fn run_static(d: &mut DirectSlave, step: &TaskStep, r: &mut TaskResult) -> Result<()> {
    let cmd = TaskCommand::new(step.slave_state());
    match step.slave_state() {
        SlaveState::Standby => {
            let mut last = d.cycle(cmd)?;
            for _ in 0..cycles(RELEASE_TIMEOUT) {
                if last.phase == Phase::Idle {
                    break;
                }
                last = d.cycle(cmd)?;
            }
            for _ in 0..cycles(SETTLE) {
                last = d.cycle(cmd)?;
            }
            r.success = last.phase == Phase::Idle;
            if !r.success {
                r.note = Some(format!("the hand did not open: {}", in_words(Some(last))));
            }
        }
        SlaveState::Grasp(_) => {
            let mut last = None;
            for _ in 0..cycles(GRASP_TIMEOUT) {
                last = Some(d.cycle(cmd)?);
                if d.cell().task_frame().is_some() {
                    break;
                }
            }
            let mut touching = Vec::with_capacity(cycles(SETTLE));
            for _ in 0..cycles(SETTLE) {
                let report = d.cycle(cmd)?;
                touching.push(report.in_contact);
                last = Some(report);
            }
            touching.sort_unstable();
            let touching = touching.get(touching.len() / 2).copied();
            let assigned = last.map(|l| l.assigned).filter(|&n| n > 0);
            r.fingers_touching = touching.filter(|_| assigned.is_some());
            r.fingers_assigned = assigned;
            let held = holds(d.cell(), last) && d.cell().task_frame().is_some();
            // Held by fewer fingers than assigned, the grasp is not what its mode says: the
            // note says so (the Panda gripper's GRASP2 holds with one jaw's contact read).
            let all = match (touching, assigned) {
                (Some(t), Some(n)) => t >= n,
                _ => true,
            };
            r.success = held;
            if !held {
                r.note = Some(format!(
                    "not held after {GRASP_TIMEOUT} s: {}{}",
                    in_words(last),
                    followers_at_stops(d.cell())
                ));
            } else if let (false, Some(t), Some(n)) = (all, touching, assigned) {
                r.note = Some(format!(
                    "held, but by {t} of its {n} fingers: the others do not touch the object \
                     (the fingers' contact readout){}",
                    followers_at_stops(d.cell())
                ));
            }
        }
        SlaveState::Pistol(_) => run_pistol(d, step, cmd, r)?,
        SlaveState::Manipulate { .. } => {}
    }
    Ok(())
}

/// A pistol task: grip the tool (until the grip holds), squeeze or release the trigger;
/// `achieved` is the trigger's travel (mm).
fn run_pistol(
    d: &mut DirectSlave,
    step: &TaskStep,
    cmd: TaskCommand,
    r: &mut TaskResult,
) -> Result<()> {
    let mut last = d.cycle(cmd)?;
    for _ in 0..cycles(GRASP_TIMEOUT) {
        if last.phase == Phase::Hold {
            break;
        }
        last = d.cycle(cmd)?;
    }
    for _ in 0..cycles(SETTLE) {
        last = d.cycle(cmd)?;
    }
    let full = workcell::object::pistol_spec(Pose::IDENTITY).travel;
    let travel = d.cell().trigger_travel().unwrap_or(0.0);
    r.unit = "mm";
    r.achieved = travel * 1e3;
    let held = last.phase == Phase::Hold && holds(d.cell(), Some(last));
    let trigger_ok = match step.task {
        Gesture::Trigger(Trigger::Squeeze) => {
            r.commanded = full * 1e3;
            travel >= SQUEEZED * full
        }
        _ => travel <= RELEASED * full,
    };
    r.success = held && trigger_ok;
    if !held {
        r.note = Some(format!("the grip does not hold: {}", in_words(Some(last))));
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
    d: &mut DirectSlave,
    mode: FingerMode,
    manip: Manipulation,
    amount: f32,
    r: &mut TaskResult,
) -> Result<()> {
    let frame = d.cell().task_frame();
    let start = d.cell().object_pose();
    let watch = Watch::start(d.cell());
    let base = d.slave().target(manip.dof);
    let at = d.cell().object().map(|o| o.displacement[manip.dof.index()]);
    let state = SlaveState::Manipulate { mode, manip };
    let ramp = cycles(amount.abs() / RAMP_RATE);
    for i in 1..=ramp + cycles(SETTLE) {
        let share = i.min(ramp) as f32 / ramp as f32;
        d.cycle(TaskCommand {
            state,
            dx: base + amount * share,
        })?;
    }
    let (Some(frame), Some(start), Some(end)) = (frame, start, d.cell().object_pose()) else {
        measure::without_frame(r, amount, d.cell().object().map(|o| o.held));
        return Ok(());
    };
    let moved = frame.displacement_of(end * start.inverse());
    let held = d.cell().object().map(|o| o.held);
    let reported = watch.reported(d.cell());
    let asked = measure::Asked::new(base, amount, at);
    measure::manipulation(r, (mode, manip), asked, moved, held, reported);
    Ok(())
}

/// One episode of the full chain: a slave state held from `start_cycle` on.
struct Episode {
    state: SlaveState,
    start_cycle: u64,
    object: Option<Pose>,
    /// The manipulated DoF's target before the episode's first command.
    target: f32,
    /// Its target when the manipulation ended (the hold after it keeps it; a release after
    /// the hold resets it before the episode is measured).
    end_target: Option<f32>,
    /// The object's displacement since the grasp in the manipulated DoF, at the start.
    at: Option<f32>,
    watch: Watch,
}

impl Episode {
    /// An episode of `state`, which the command just applied began; `before` are the
    /// slave's targets before that command.
    fn begin(side: &InProcess, state: SlaveState, before: [f32; 6]) -> Self {
        let (target, at) = match state {
            SlaveState::Manipulate { manip, .. } => (
                before[manip.dof.index()],
                side.cell()
                    .object()
                    .map(|o| o.displacement[manip.dof.index()]),
            ),
            _ => (0.0, None),
        };
        Self {
            state,
            start_cycle: side.cell().cycles(),
            object: side.cell().object_pose(),
            target,
            end_target: None,
            at,
            watch: Watch::start(side.cell()),
        }
    }

    /// The episode as a task, measured now.
    fn close(&self, side: &InProcess) -> TaskResult {
        let cell = side.cell();
        let mut r = TaskResult::new(tasklib::adapter::task_of(self.state));
        r.seconds = (cell.cycles() - self.start_cycle) as f32 * CONTROL_PERIOD as f32;
        let last = cell.report();
        if !r.check_applicable(self.state, cell) {
            return r;
        }
        match self.state {
            SlaveState::Manipulate { mode, manip } => {
                let end = self
                    .end_target
                    .unwrap_or_else(|| side.slave().link().slave().target(manip.dof));
                let stroke = end - self.target;
                let asked = measure::Asked::new(self.target, stroke, self.at);
                let commanded = asked.commanded;
                match (cell.task_frame(), self.object, cell.object_pose()) {
                    (Some(frame), Some(start), Some(end)) => {
                        let d = frame.displacement_of(end * start.inverse());
                        let held = cell.object().map(|o| o.held);
                        let reported = self.watch.reported(cell);
                        measure::manipulation(&mut r, (mode, manip), asked, d, held, reported);
                    }
                    _ => measure::without_frame(&mut r, commanded, cell.object().map(|o| o.held)),
                }
            }
            SlaveState::Grasp(_) | SlaveState::Pistol(_) => {
                r.success = holds(cell, last);
                if !r.success {
                    r.note = Some(format!("not held: {}", in_words(last)));
                }
            }
            SlaveState::Standby => {
                // Letting go takes a moment (setting the object down, backing off).
                r.success = last.is_none_or(|l| matches!(l.phase, Phase::Idle | Phase::Release));
            }
        }
        self.watch.finish(cell, &mut r);
        r
    }
}

/// Runs a glove trace through the whole chain in simulated time — HandyMan recognition and
/// the master TaskMan every recognition cycle ([`MasterSide`]), each command a link datagram
/// encoded and decoded on its way to the slave ([`InProcess`]), the workcell every control
/// cycle — and reports every slave state it went through as a task (a manipulation episode
/// measured like [`run_steps`]' manipulations, with the master's displacement as the
/// commanded amount, at the end of the hold that follows it: the object is still on its way
/// when the operator's stroke ends). A recorder set on `side` ([`InProcess::set_recorder`])
/// records the master side as well.
pub fn run_trace(side: &mut InProcess, trace: &Trace) -> Result<Vec<TaskResult>> {
    run_trace_with_progress(side, trace, &mut |_, _| {})
}

/// [`run_trace`], calling `progress(done, total)` with the glove samples run so far.
pub fn run_trace_with_progress(
    side: &mut InProcess,
    trace: &Trace,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<Vec<TaskResult>> {
    let mut master = MasterSide::new(HandymanConfig::default())?;
    // A recording of this session (`scenario --record`) holds the master side too.
    master.set_recorder(side.slave().recorder().cloned());
    let mut results = Vec::new();
    let mut episode = Episode::begin(side, SlaveState::Standby, [0.0; 6]);
    // A manipulation whose hold follows: its motion goes on while the hand holds the targets
    // (the grasp moves the object at a bounded speed), so it is measured when the hold ends.
    let mut stroke: Option<Episode> = None;
    let total = trace.samples.len();
    for (i, s) in trace.samples.iter().enumerate() {
        progress(i, total);
        let before = side.slave().link().slave().targets();
        master.push(s, s.t, side, None)?;
        let now = side.slave().state();
        if now != episode.state {
            let mut ended = std::mem::replace(&mut episode, Episode::begin(side, now, before));
            if let SlaveState::Manipulate { manip, .. } = ended.state {
                ended.end_target = Some(before[manip.dof.index()]);
            }
            if let Some(m) = stroke.take() {
                results.push(m.close(side));
            }
            match ended.state {
                // Only a real stroke: a manipulation recognized for a moment while the grasp
                // settles commands nothing, and the settling is no motion of its.
                SlaveState::Manipulate { mode, manip }
                    if now == SlaveState::Grasp(mode)
                        && (before[manip.dof.index()] - ended.target).abs()
                            >= measure::NOISE_FLOOR =>
                {
                    stroke = Some(ended);
                }
                _ => results.push(ended.close(side)),
            }
        }
        side.advance_to(s.t, usize::MAX);
    }
    progress(total, total);
    if let Some(m) = stroke.take() {
        results.push(m.close(side));
    }
    results.push(episode.close(side));
    results.retain(|r| r.task != Gesture::Standby.code() || r.seconds > 0.0);
    Ok(results)
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]

    use workcell::{Workcell, WorkcellConfig};

    use super::*;
    use crate::cli::session::session_trace;

    /// A session's last stroke is measured once the hold after it ends, here in a release:
    /// what it commanded is the stroke the master sent (from the target before its first
    /// command to its last), not a target the release has reset to 0. Three seeds, each a
    /// grasp, one stroke each way, the hold and the release.
    #[test]
    fn the_last_stroke_before_a_release_is_measured_against_what_it_commanded() {
        for seed in [1, 2, 4] {
            let trace = session_trace("FORM3,GRASP3,3:ZRP,FORM3,STANDBY", seed, 100.0).unwrap();
            let mut side = InProcess::new(Workcell::new(WorkcellConfig::default()).unwrap());
            let results = run_trace(&mut side, &trace).unwrap();
            let stroke = results.iter().find(|r| r.task == "3:ZRP").unwrap();
            assert!(
                stroke.success && stroke.commanded > 10.0,
                "seed {seed}: {stroke:?}"
            );
            let reached = stroke.achieved / stroke.commanded;
            assert!((0.8..1.5).contains(&reached), "seed {seed}: {stroke:?}");
        }
    }
}
