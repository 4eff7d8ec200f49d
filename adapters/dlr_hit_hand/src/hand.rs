//! [`DlrHitHand`]: the [`Adapter`] of the DLR/HIT Hand II.

use engine::Vec3;
use engine::taskspace::{FingerSpec, HandChains, TaskFrame, TaskSpace};
use tasklib::adapter::slave_tasks;
use tasklib::adapter::{Adapter, CycleReport, Phase, TaskInput, TaskSupport, check_support};
use tasklib::effector::{EndEffector, JointCommand, JointState, LinkContact};
use tasklib::gesture::FingerMode;

use crate::config::{
    ApproachPlan, FINGERS, FOLLOWERS, FingerPose, GraspConfig, JOINTS, LEADER, assigned_fingers,
};
use crate::error::{Error, Result};
use crate::grasp::{CLOSING, FingerApproach, FingerReading};
use crate::joint_space::JointMap;
use crate::pistol::{PistolGrip, PistolPlan};

/// The point each fingertip holds the object by, in its `*_tip` link frame (m): the centre of
/// the distal capsule's 9 mm end cap. It stays 9 mm from the face it touches whichever part
/// of the cap touches, so the rigid-grasp model holds as the finger rolls on the face.
pub const TIP_CONTACT: [f32; 3] = [0.0, 0.0, -TIP_RADIUS];
/// Radius of the distal capsule's end cap (m): the fingertips roll on the object with it.
pub const TIP_RADIUS: f32 = 0.009;

/// The palm normal in the palm frame (palmar side is +x in the built-in model).
pub const PALM_NORMAL: [f32; 3] = [1.0, 0.0, 0.0];

/// The grasp in progress.
#[derive(Debug, Clone)]
struct Active {
    mode: FingerMode,
    phase: Phase,
    since: f64,
    approach: [FingerApproach; 5],
    hold: [FingerPose; 5],
    held_since: Option<f64>,
    /// Joint-space squeeze `hold target − measured` at latch, per hand DoF (model order).
    offset: Vec<f32>,
    /// IK warm start / last solution, per hand DoF (model order).
    q_ik: Vec<f32>,
    /// Whether the last target was out of reach.
    saturated: bool,
    latched: bool,
}

/// The DLR/HIT Hand II adapter: preshape, contact-aware grasp and task-space manipulation.
#[derive(Debug, Clone)]
pub struct DlrHitHand {
    config: GraspConfig,
    plans: [ApproachPlan; 3],
    space: TaskSpace,
    /// Model DoF index of each finger joint, `[finger][joint]`.
    dof: [[usize; 3]; 5],
    /// Model DoF names (model order), to map the effector's joints by name.
    dof_names: Vec<String>,
    /// Effector joint index of each model DoF, resolved on the first cycle.
    map: Vec<usize>,
    active: Option<Active>,
    /// The pistol grip in progress, if any.
    pistol: Option<PistolGrip>,
    last_time: Option<f64>,
    state: Vec<JointState>,
    q: Vec<f32>,
    commands: Vec<JointCommand>,
    last_ik_error: f32,
    support: Vec<TaskSupport>,
    /// Glove-to-robot map of the joint-space baseline.
    pub joint_map: JointMap,
}

impl DlrHitHand {
    /// The adapter for the built-in model with default gains.
    pub fn new() -> Result<Self> {
        Self::with_config(
            GraspConfig::default(),
            FingerMode::ALL.map(ApproachPlan::box_for),
        )
    }

    /// The adapter with the given gains and approach plans (one per finger mode, in
    /// [`FingerMode::ALL`] order: 2, 3, 5).
    pub fn with_config(config: GraspConfig, plans: [ApproachPlan; 3]) -> Result<Self> {
        let model = engine::builtin::dlr_hit_hand()?;
        let specs: Vec<FingerSpec> = FINGERS
            .iter()
            .map(|f| FingerSpec {
                name: (*f).into(),
                tip_link: format!("{f}_tip"),
                tip_offset: Vec3::from_array(TIP_CONTACT),
                thumb: *f == "thumb",
                rolling_radius: TIP_RADIUS,
            })
            .collect();
        let chains = HandChains::new(&model, &specs)?;
        let dof_names: Vec<String> = model
            .dof_joints()
            .iter()
            .map(|&j| model.joints[j].name.clone())
            .collect();
        let mut dof = [[0usize; 3]; 5];
        for (f, finger) in FINGERS.iter().enumerate() {
            for (j, joint) in JOINTS.iter().enumerate() {
                let name = format!("{finger}_{joint}");
                dof[f][j] = dof_names
                    .iter()
                    .position(|n| *n == name)
                    .ok_or(Error::MissingJoint(name))?;
            }
        }
        let n = dof_names.len();
        Ok(Self {
            config,
            plans,
            space: TaskSpace::new(chains, Vec3::from_array(PALM_NORMAL)),
            dof,
            dof_names,
            map: Vec::new(),
            active: None,
            pistol: None,
            last_time: None,
            state: vec![JointState::default(); n],
            q: vec![0.0; n],
            commands: Vec::with_capacity(n),
            last_ik_error: 0.0,
            support: support(),
            joint_map: JointMap::default(),
        })
    }

    /// The gains in use.
    pub fn config(&self) -> &GraspConfig {
        &self.config
    }

    /// The task frame of the current grasp (palm frame), once latched.
    pub fn task_frame(&self) -> Option<TaskFrame> {
        self.space.frame().copied()
    }

    /// Whether the last displacement target was out of the grasp's reach (the fingers hold
    /// the last reachable pose).
    pub fn saturated(&self) -> bool {
        self.active.as_ref().is_some_and(|a| a.saturated)
    }

    /// The current phase.
    pub fn phase(&self) -> Phase {
        if let Some(p) = &self.pistol {
            return p.phase();
        }
        self.active.as_ref().map_or(Phase::Idle, |a| a.phase)
    }

    /// The task-space core (finger chains, IK settings).
    pub fn task_space(&self) -> &TaskSpace {
        &self.space
    }

    /// One cycle of the joint-space baseline: the glove's joint angles, mapped by
    /// [`DlrHitHand::joint_map`], drive the robot joints directly at free-motion stiffness.
    /// Any task-space grasp is forgotten; the next task-space command starts afresh.
    pub fn joint_space_cycle(
        &mut self,
        sample: &handyman::GloveSample,
        effector: &mut dyn EndEffector,
    ) -> tasklib::Result<CycleReport> {
        self.resolve(effector)?;
        effector.read_state(&mut self.state)?;
        self.last_time = Some(effector.time());
        if self.active.take().is_some() {
            self.space.release();
        }
        let targets = self.joint_map.targets(sample);
        self.send(&targets, &[self.config.free_stiffness; 5], effector)?;
        Ok(CycleReport::new(Phase::JointSpace))
    }

    /// Maps the effector's joints to the model's DoF by name (once).
    fn resolve(&mut self, effector: &dyn EndEffector) -> tasklib::Result<()> {
        if self.map.len() == self.dof_names.len() {
            return Ok(());
        }
        let joints = effector.joints();
        let mut map = Vec::with_capacity(self.dof_names.len());
        for name in &self.dof_names {
            let i = joints.iter().position(|j| j.name == *name).ok_or_else(|| {
                tasklib::Error::Invalid(format!("the end effector has no joint `{name}`"))
            })?;
            map.push(i);
        }
        self.map = map;
        let n = joints.len();
        self.state.resize(n, JointState::default());
        Ok(())
    }

    fn reading(&self, finger: usize, contacts: &[LinkContact]) -> FingerReading {
        let name = FINGERS[finger];
        let (mut touching, mut force) = (false, 0.0f32);
        let mine = |link: &str| link.strip_prefix(name).is_some_and(|r| r.starts_with('_'));
        for c in contacts.iter().filter(|c| mine(&c.link)) {
            touching |= c.in_contact;
            force = force.max(c.normal_force);
        }
        FingerReading {
            joints: self.dof[finger].map(|k| self.state[self.map[k]]),
            closing: CLOSING,
            link_force: force,
            link_contact: touching,
        }
    }

    /// Fills `self.commands` (effector order) from per-finger targets and stiffness.
    fn send(
        &mut self,
        targets: &[FingerPose; 5],
        stiffness: &[f32; 5],
        effector: &mut dyn EndEffector,
    ) -> tasklib::Result<()> {
        let n = self.state.len();
        self.commands.clear();
        self.commands.resize(
            n,
            JointCommand {
                position: 0.0,
                stiffness: self.config.free_stiffness,
                damping: self.config.damping,
            },
        );
        for ((dofs, pose), &k) in self.dof.iter().zip(targets).zip(stiffness) {
            for (&dof, &position) in dofs.iter().zip(pose) {
                self.commands[self.map[dof]] = JointCommand {
                    position,
                    stiffness: k,
                    damping: self.config.damping,
                };
            }
        }
        effector.command(&self.commands)
    }

    fn plan(&self, mode: FingerMode) -> ApproachPlan {
        let i = FingerMode::ALL.iter().position(|m| *m == mode).unwrap_or(1);
        self.plans[i]
    }

    fn start(&self, mode: FingerMode, now: f64) -> Active {
        Active {
            mode,
            phase: Phase::Preshape,
            since: now,
            approach: self.plan(mode).preshape.map(FingerApproach::start),
            hold: self.plan(mode).preshape,
            held_since: None,
            offset: vec![0.0; self.dof_names.len()],
            q_ik: vec![0.0; self.dof_names.len()],
            saturated: false,
            latched: false,
        }
    }

    /// One grasp/manipulation cycle for an active grasp; returns targets and stiffness.
    fn grasp_cycle(
        &mut self,
        input: &TaskInput,
        now: f64,
        dt: f32,
        contacts: &[LinkContact],
    ) -> tasklib::Result<([FingerPose; 5], [f32; 5], u8, u8)> {
        let cfg = self.config;
        let plan = match self.active.as_ref() {
            Some(a) => self.plan(a.mode),
            None => return Err(tasklib::Error::Invalid("no grasp in progress".into())),
        };
        let readings: [FingerReading; 5] = [0, 1, 2, 3, 4].map(|f| self.reading(f, contacts));
        let Some(a) = self.active.as_mut() else {
            return Err(tasklib::Error::Invalid("no grasp in progress".into()));
        };
        let assigned = assigned_fingers(a.mode);
        let mut targets = plan.preshape;
        let mut stiffness = [cfg.free_stiffness; 5];
        if a.phase == Phase::Preshape {
            let done = assigned.iter().all(|&f| {
                readings[f]
                    .positions()
                    .iter()
                    .zip(&plan.preshape[f])
                    .all(|(q, t)| (q - t).abs() <= cfg.preshape_tolerance)
            });
            if done || now - a.since >= cfg.preshape_timeout {
                a.phase = Phase::Approach;
                a.since = now;
            }
        }
        if a.phase == Phase::Approach {
            for &f in assigned {
                let (t, k) = a.approach[f].update(&readings[f], &plan.close[f], dt, &cfg);
                targets[f] = t;
                stiffness[f] = k;
            }
            if assigned.iter().all(|&f| a.approach[f].is_touching()) {
                for &f in assigned {
                    if let Some(h) = a.approach[f].hold_targets(&CLOSING, &cfg) {
                        a.hold[f] = h;
                    }
                }
                a.phase = Phase::Hold;
                a.held_since = Some(now);
            }
        }
        if matches!(a.phase, Phase::Hold | Phase::Manipulate) {
            for &f in assigned {
                targets[f] = a.hold[f];
                stiffness[f] = cfg.hold_stiffness;
            }
            let settled = a.held_since.is_some_and(|t| now - t >= cfg.settle_time);
            if settled && !a.latched {
                for (k, q) in self.q.iter_mut().enumerate() {
                    *q = self.state[self.map[k]].position;
                }
                let fingers = assigned.to_vec();
                self.space
                    .latch(&fingers, &self.q)
                    .map_err(|e| tasklib::Error::Effector(e.to_string()))?;
                a.q_ik.copy_from_slice(&self.q);
                a.offset.iter_mut().for_each(|o| *o = 0.0);
                for &f in assigned {
                    for j in 0..3 {
                        let k = self.dof[f][j];
                        a.offset[k] = a.hold[f][j] - self.q[k];
                    }
                }
                a.latched = true;
            }
            if a.latched {
                // Outside the grasp's workspace the fingers stay at the last reachable pose.
                let (r, saturated) = self
                    .space
                    .step(
                        &input.targets,
                        cfg.max_task_speed * dt,
                        cfg.ik_tolerance,
                        &mut a.q_ik,
                    )
                    .map_err(|e| tasklib::Error::Effector(e.to_string()))?;
                self.last_ik_error = r.max_error;
                a.saturated = saturated;
                for &f in assigned {
                    targets[f] = self.dof[f].map(|k| a.q_ik[k] + a.offset[k]);
                }
            }
            a.phase = if matches!(input.state, tasklib::state::SlaveState::Manipulate { .. }) {
                Phase::Manipulate
            } else {
                Phase::Hold
            };
        }
        if a.mode == FingerMode::Five {
            for f in FOLLOWERS {
                targets[f] = [plan.preshape[f][0], targets[LEADER][1], targets[LEADER][2]];
                // Soft: they follow, and must not push the object if they brush it.
                stiffness[f] = cfg.contact_stiffness;
            }
        }
        // While closing, the detector's verdict; once holding, the live contact readout (so a
        // dropped object shows).
        let approaching = matches!(a.phase, Phase::Preshape | Phase::Approach);
        let touching = assigned
            .iter()
            .filter(|&&f| {
                if approaching {
                    a.approach[f].is_touching()
                } else {
                    readings[f].link_contact
                }
            })
            .count();
        Ok((targets, stiffness, assigned.len() as u8, touching as u8))
    }
}

/// What this adapter can do: the 2-, 3- and 5-finger grasps and their manipulations (the
/// slave never sends a 2-finger Z-rotation), and the pistol grip with its trigger.
fn support() -> Vec<TaskSupport> {
    slave_tasks().map(TaskSupport::supported).collect()
}

impl Adapter for DlrHitHand {
    fn name(&self) -> &str {
        "dlr_hit_hand"
    }

    fn supported_tasks(&self) -> Vec<TaskSupport> {
        self.support.clone()
    }

    fn cycle(
        &mut self,
        input: &TaskInput,
        effector: &mut dyn EndEffector,
    ) -> tasklib::Result<CycleReport> {
        self.resolve(effector)?;
        effector.read_state(&mut self.state)?;
        let now = effector.time();
        let dt = self.last_time.map_or(0.0, |t| (now - t).max(0.0)) as f32;
        self.last_time = Some(now);
        self.last_ik_error = 0.0;
        if let Err(e) = check_support(&self.support, input.state) {
            // Hold still: keep the last commands.
            if self.commands.len() == self.state.len() {
                effector.command(&self.commands)?;
            }
            return Err(e);
        }
        if let tasklib::state::SlaveState::Pistol(trigger) = input.state {
            if self.active.take().is_some() {
                self.space.release();
            }
            let contacts = effector.contacts();
            let readings: [FingerReading; 5] = [0, 1, 2, 3, 4].map(|f| self.reading(f, &contacts));
            let grip = self
                .pistol
                .get_or_insert_with(|| PistolGrip::start(PistolPlan::builtin(), now));
            let (targets, stiffness, touching) =
                grip.cycle(trigger, &readings, now, dt, &self.config);
            let phase = grip.phase();
            self.send(&targets, &stiffness, effector)?;
            return Ok(CycleReport {
                phase,
                assigned: crate::pistol::HOLDING_FINGERS.len() as u8,
                in_contact: touching,
                ik_error_mm: 0.0,
            });
        }
        self.pistol = None;
        let Some(mode) = input.state.grasp_mode() else {
            if self.active.take().is_some() {
                self.space.release();
            }
            let rest = [[0.0; 3]; 5];
            self.send(&rest, &[self.config.free_stiffness; 5], effector)?;
            return Ok(CycleReport::new(Phase::Idle));
        };
        if self.active.as_ref().is_none_or(|a| a.mode != mode) {
            self.space.release();
            self.active = Some(self.start(mode, now));
        }
        let contacts = effector.contacts();
        let (targets, stiffness, assigned, in_contact) =
            self.grasp_cycle(input, now, dt, &contacts)?;
        self.send(&targets, &stiffness, effector)?;
        Ok(CycleReport {
            phase: self.phase(),
            assigned,
            in_contact,
            ik_error_mm: self.last_ik_error * 1e3,
        })
    }

    fn task_frame_pose(&self) -> Option<tasklib::adapter::FramePose> {
        self.task_frame().map(|f| f.frame_pose())
    }

    fn reset(&mut self) {
        self.active = None;
        self.pistol = None;
        self.space.release();
        self.last_time = None;
    }
}

#[cfg(test)]
mod tests;
