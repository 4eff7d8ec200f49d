//! The slave side's hardware rig: the hand's adapter driving an output end effector (the
//! simulated hand with its object, or a real hand's output from `hand_io`), behind the same
//! limits; plus the synthetic operator's scripted sessions, and the in-process reference run
//! that the two-process tests compare against.

use anyhow::{Context, bail};
use dlr_hit_hand::DlrHitHand;
use engine::taskspace::TaskFrame;
use engine::{HandModel, ObjectId, ObjectSpec, Pose, Sim, SimConfig, Vec3};
use generic_urdf::GenericUrdf;
use hand_io::{DynamixelHand, OutputHealth, UdpJoints};
use handyman::glove::Trace;
use handyman::operator::{Builder, Script, SyntheticOperator, Truth};
use handyman::recognizer::{HandymanConfig, Pipeline};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::Serialize;
use tasklib::Gesture;
use tasklib::adapter::{Adapter, CycleReport, Phase, TaskInput};
use tasklib::effector::{EffectorLimits, EndEffector, LimitedEffector};
use tasklib::slave::Slave;
use tasklib::state::{MasterState, SlaveState};

/// Control cycle of the slave (s): the adapter runs at 100 Hz.
pub const CONTROL_PERIOD: f64 = 0.01;
/// Physics steps per control cycle in the simulated output.
pub const SIM_STEPS: usize = 10;
/// The 5 cm, 0.1 kg box where the built-in hand's thumb, index and middle close on it
/// ([`engine::builtin::DLR_BOX_GRASP`], the placement the DLR/HIT adapter is tuned for; the
/// headless adapter tests use the same).
pub fn box_spec() -> ObjectSpec {
    let grasp = engine::builtin::DLR_BOX_GRASP;
    ObjectSpec::cube("box", grasp.size, 0.1, grasp.pose())
}
/// Distance (m) the object may move from where it was grasped before it counts as dropped.
pub const DROP_DISTANCE: f32 = 0.03;

/// The hand's adapter: the DLR/HIT Hand II's own, or the generic one for any URDF.
pub enum HandAdapter {
    /// `builtin:dlr_hit_hand`.
    Dlr(Box<DlrHitHand>),
    /// Any other URDF hand.
    Generic(Box<GenericUrdf>),
}

impl HandAdapter {
    /// The adapter and model for `spec` (`builtin:dlr_hit_hand` or a URDF path).
    pub fn load(spec: &str) -> anyhow::Result<(Self, HandModel)> {
        let model = engine::builtin::load_hand(spec, &Default::default())
            .with_context(|| format!("--hand {spec}"))?;
        let adapter = if spec == engine::builtin::DEFAULT_HAND {
            Self::Dlr(Box::new(DlrHitHand::new()?))
        } else {
            Self::Generic(Box::new(GenericUrdf::new(&model, None)?))
        };
        Ok((adapter, model))
    }

    fn adapter(&mut self) -> &mut dyn Adapter {
        match self {
            Self::Dlr(a) => a.as_mut(),
            Self::Generic(a) => a.as_mut(),
        }
    }

    fn task_frame(&self) -> Option<TaskFrame> {
        match self {
            Self::Dlr(a) => a.task_frame(),
            Self::Generic(a) => a.task_frame(),
        }
    }
}

/// Where the slave's joint commands go.
pub enum Output {
    /// The engine's simulation of the hand, with the object (if any).
    Sim {
        /// The simulated hand behind the limits.
        hand: Box<LimitedEffector<Sim>>,
        /// The object.
        object: Option<ObjectId>,
        /// Whether gravity was switched on (at the first firm grasp).
        gravity: bool,
        /// Whether to switch gravity on at the first firm grasp.
        gravity_on_grasp: bool,
    },
    /// A hand behind the `udp-joints` stream.
    UdpJoints(Box<LimitedEffector<UdpJoints>>),
    /// Dynamixel servos.
    Dynamixel(Box<LimitedEffector<DynamixelHand>>),
}

impl Output {
    /// The simulated hand of `model` in zero gravity, with the 5 cm box between its pads
    /// if `object` is `box`.
    pub fn sim(model: &HandModel, object: &str) -> anyhow::Result<Self> {
        let config = SimConfig {
            gravity: Vec3::ZERO,
            ..SimConfig::default()
        };
        let mut sim = Sim::new(model, &config)?;
        let object = match object {
            "box" => Some(sim.add_object(&box_spec())),
            "none" => None,
            other => bail!("--object {other:?}: expected box or none"),
        };
        Ok(Self::Sim {
            hand: Box::new(LimitedEffector::new(sim, EffectorLimits::default())),
            object,
            gravity: false,
            gravity_on_grasp: true,
        })
    }

    /// Whether the simulated object starts weighing at the first firm grasp (default) or
    /// floats in zero gravity throughout.
    pub fn with_gravity_on_grasp(mut self, on: bool) -> Self {
        if let Self::Sim {
            gravity_on_grasp, ..
        } = &mut self
        {
            *gravity_on_grasp = on;
        }
        self
    }

    fn effector(&mut self) -> &mut dyn EndEffector {
        match self {
            Self::Sim { hand, .. } => hand.as_mut(),
            Self::UdpJoints(h) => h.as_mut(),
            Self::Dynamixel(h) => h.as_mut(),
        }
    }

    /// The output's health: always fine for the simulation.
    pub fn health(&self) -> OutputHealth {
        match self {
            Self::Sim { .. } => OutputHealth::ok(),
            Self::UdpJoints(h) => h.inner().health(),
            Self::Dynamixel(h) => h.inner().health(),
        }
    }

    /// Commands clamped by the limits so far.
    pub fn clamped(&self) -> u64 {
        match self {
            Self::Sim { hand, .. } => hand.clamped(),
            Self::UdpJoints(h) => h.clamped(),
            Self::Dynamixel(h) => h.clamped(),
        }
    }

    fn object_pose(&self) -> Option<Pose> {
        match self {
            Self::Sim {
                hand,
                object: Some(o),
                ..
            } => hand.inner().object_pose(*o).ok(),
            _ => None,
        }
    }
}

/// The simulated object's state, as the slave reports it.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct ObjectStatus {
    /// Position in the palm frame (mm).
    pub position_mm: [f32; 3],
    /// Displacement since the grasp latched, in the task frame (DoF order XR, XT, YR, YT,
    /// ZR, ZT: degrees and mm); zeros before any grasp.
    pub displacement: [f32; 6],
    /// Per DoF, the largest displacement reached while that DoF was commanded positive.
    pub peak_positive: [f32; 6],
    /// Per DoF, the smallest (most negative) displacement reached while that DoF was
    /// commanded negative.
    pub peak_negative: [f32; 6],
    /// Whether the object left the grasp (moved more than [`DROP_DISTANCE`] while held).
    pub dropped: bool,
}

/// Adapter + output: one [`SlaveRig::cycle`] per control period.
pub struct SlaveRig {
    adapter: HandAdapter,
    output: Output,
    grasp_pose: Option<Pose>,
    object: ObjectStatus,
    last: Option<CycleReport>,
    errors: u64,
    last_error: Option<String>,
    cycles: u64,
    commanded_at: Option<std::time::Instant>,
}

impl SlaveRig {
    /// A rig of `adapter` driving `output`.
    pub fn new(adapter: HandAdapter, output: Output) -> Self {
        Self {
            adapter,
            output,
            grasp_pose: None,
            object: ObjectStatus::default(),
            last: None,
            errors: 0,
            last_error: None,
            cycles: 0,
            commanded_at: None,
        }
    }

    /// The built-in hand in the simulation with the box (the reference rig).
    pub fn builtin_sim() -> anyhow::Result<Self> {
        let (adapter, model) = HandAdapter::load(engine::builtin::DEFAULT_HAND)?;
        Ok(Self::new(adapter, Output::sim(&model, "box")?))
    }

    /// One control cycle of `input`: the adapter commands the output; the simulation (if
    /// that is the output) advances one [`CONTROL_PERIOD`]. An adapter or output error is
    /// counted and kept (the hand is left at its last commands; the real outputs stop or
    /// hold by themselves when they lose their connection).
    pub fn cycle(&mut self, input: &TaskInput) -> Option<CycleReport> {
        self.cycles += 1;
        let res = self.adapter.adapter().cycle(input, self.output.effector());
        self.commanded_at = Some(std::time::Instant::now());
        let report = match res {
            Ok(r) => Some(r),
            Err(e) => {
                self.errors += 1;
                self.last_error = Some(e.to_string());
                None
            }
        };
        if let Output::Sim {
            hand,
            gravity,
            gravity_on_grasp,
            ..
        } = &mut self.output
        {
            if report.is_some_and(|r| r.phase == Phase::Hold) && !*gravity && *gravity_on_grasp {
                // The box floats until first held, then weighs.
                hand.inner_mut().set_gravity(Vec3::new(0.0, 0.0, -9.81));
                *gravity = true;
            }
            hand.inner_mut()
                .step_n(SIM_STEPS, (CONTROL_PERIOD / SIM_STEPS as f64) as f32);
        }
        self.track_object(input.state);
        if report.is_some() {
            self.last = report;
        }
        report
    }

    fn track_object(&mut self, state: SlaveState) {
        let Some(pose) = self.output.object_pose() else {
            return;
        };
        self.object.position_mm = (pose.translation * 1e3).to_array();
        let Some(frame) = self.adapter.task_frame() else {
            self.grasp_pose = None;
            return;
        };
        let start = *self.grasp_pose.get_or_insert(pose);
        let d = frame.displacement_of(pose * start.inverse());
        self.object.displacement = d;
        if (pose.translation - start.translation).length() > DROP_DISTANCE {
            self.object.dropped = true;
        }
        if let SlaveState::Manipulate { manip, .. } = state {
            let i = manip.dof.index();
            if manip.dir == tasklib::gesture::Direction::Positive {
                self.object.peak_positive[i] = self.object.peak_positive[i].max(d[i]);
            } else {
                self.object.peak_negative[i] = self.object.peak_negative[i].min(d[i]);
            }
        }
    }

    /// The object's state (simulated output with an object only).
    pub fn object(&self) -> Option<&ObjectStatus> {
        self.output.object_pose().map(|_| &self.object)
    }

    /// The last successful cycle's report.
    pub const fn last_report(&self) -> Option<CycleReport> {
        self.last
    }

    /// Failed cycles so far and the last error.
    pub fn errors(&self) -> (u64, Option<&str>) {
        (self.errors, self.last_error.as_deref())
    }

    /// When the last cycle's joint targets went to the output (wall clock).
    pub const fn commanded_at(&self) -> Option<std::time::Instant> {
        self.commanded_at
    }

    /// Control cycles run.
    pub const fn cycles(&self) -> u64 {
        self.cycles
    }

    /// The output.
    pub const fn output(&self) -> &Output {
        &self.output
    }
}

/// A synthetic operator's session: the whole standard session (`session`), or a
/// comma-separated list of gesture codes (`FORM3,GRASP3,3:YTP,3:ZTN,FORM3,STANDBY`): static
/// gestures are posed and held until recognized, manipulations are performed out and back,
/// by the operator's full stroke or by a fraction of it written after `*` (`3:YTP*0.5`).
/// Returns the script, the operator who renders it and the master state it starts in.
pub fn session_script(spec: &str, seed: u64) -> anyhow::Result<(Script, SyntheticOperator)> {
    let mut op = SyntheticOperator::new(seed);
    if spec == "session" {
        let script = op.session_script();
        return Ok((script, op));
    }
    let profile = op.profile.clone();
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0x5C21_9700);
    let mut b = Builder::new(&profile, &mut rng, MasterState::Standby);
    for step in spec.split(',').map(str::trim).filter(|c| !c.is_empty()) {
        let (code, fraction) = match step.split_once('*') {
            Some((c, f)) => {
                let f: f32 = f
                    .parse()
                    .ok()
                    .filter(|f: &f32| *f > 0.0 && *f <= 2.0)
                    .with_context(|| {
                        format!(
                            "--script: step {step:?}: the amplitude after `*` must be in (0, 2]"
                        )
                    })?;
                (c, f)
            }
            None => (step, 1.0),
        };
        let g: Gesture = code
            .parse()
            .with_context(|| format!("--script: step {step:?}"))?;
        match g {
            Gesture::Manipulate { mode, manip } => {
                // Out by `fraction` of the operator's full stroke, and back.
                let start = b.script.current();
                b.manipulate(mode, manip, fraction);
                b.pause(Truth::Still);
                if manip.dof == tasklib::gesture::Dof::ZR {
                    // Table I does not mirror Z-rotate: an unscored move back.
                    b.script.move_to(start, f64::from(profile.stroke_time));
                } else {
                    b.manipulate(mode, manip.opposite(), fraction);
                }
                b.pause(Truth::Still);
            }
            Gesture::Trigger(t) => {
                b.trigger(t);
                b.pause(Truth::Still);
            }
            other => b.pose(other),
        }
    }
    Ok((b.script, op))
}

/// The glove trace of [`session_script`] at `rate_hz`.
pub fn session_trace(spec: &str, seed: u64, rate_hz: f64) -> anyhow::Result<Trace> {
    let (script, mut op) = session_script(spec, seed)?;
    Ok(op.render(&script, rate_hz)?)
}

/// The script the two-process acceptance test performs: a 3-finger grasp, the six DoF out
/// and back, and the release.
pub const ACCEPTANCE_SCRIPT: &str =
    "FORM3,GRASP3,3:XTP*0.5,3:YTP*0.5,3:ZTN*0.5,3:XRP*0.5,3:YRP*0.5,3:ZRP*0.5,FORM3,STANDBY";

/// What the in-process reference run ends with.
#[derive(Debug, Clone, Serialize)]
pub struct ReferenceRun {
    /// Slave states in the order they were entered.
    pub states: Vec<String>,
    /// The object at the end.
    pub object: Option<ObjectStatus>,
    /// Commands sent (one per 40 ms recognition cycle).
    pub commands: u64,
}

/// Runs `trace` in one process, in simulated time: HandyMan + master → slave (no link) →
/// rig, [`CONTROL_PERIOD`] cycles per recognition cycle, then 1 s more of the last command.
pub fn run_in_process(trace: &Trace, rig: &mut SlaveRig) -> anyhow::Result<ReferenceRun> {
    let cfg = HandymanConfig::default();
    let per_cycle = (cfg.cycle_s / CONTROL_PERIOD).round().max(1.0) as usize;
    let mut pipeline = Pipeline::new(cfg, MasterState::Standby)?;
    let mut slave = Slave::new();
    let mut states = vec![slave.state().label()];
    let mut reports = Vec::new();
    let mut commands = 0;
    for s in &trace.samples {
        reports.clear();
        pipeline.push(s, &mut reports)?;
        for r in &reports {
            let cmd = pipeline.master_mut().command(r.output.active_dx());
            commands += 1;
            let _ = slave.receive(cmd.quantized());
            pipeline.master_mut().on_ack(slave.ack());
            let label = slave.state().label();
            if states.last() != Some(&label) {
                states.push(label);
            }
            for _ in 0..per_cycle {
                rig.cycle(&TaskInput::from_slave(&slave));
            }
        }
    }
    for _ in 0..100 {
        rig.cycle(&TaskInput::from_slave(&slave));
    }
    Ok(ReferenceRun {
        states,
        object: rig.object().cloned(),
        commands,
    })
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::*;

    #[test]
    fn scripts_parse_with_errors_naming_the_step() {
        let (s, _) = session_script("FORM3,GRASP3,3:YTP*0.5,3:ZRP,FORM3,STANDBY", 1).unwrap();
        let (full, _) = session_script("FORM3,GRASP3,3:YTP,3:ZRP,FORM3,STANDBY", 1).unwrap();
        assert!(s.duration() > 5.0 && full.duration() > 5.0);
        let e = session_script("FORM3,GRASP9", 1).unwrap_err();
        assert!(format!("{e:#}").contains("GRASP9"), "{e:#}");
        for bad in ["3:YTP*0", "3:YTP*3", "3:YTP*x"] {
            let e = session_script(bad, 1).unwrap_err();
            assert!(format!("{e:#}").contains("amplitude"), "{bad}: {e:#}");
        }
        assert!(session_script("session", 2).unwrap().0.duration() > 60.0);
    }
}
