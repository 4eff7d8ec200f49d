//! [`DlrHitHand`]: the [`Adapter`] of the DLR/HIT Hand II — its finger layout and approach
//! plans on the shared grasp controller ([`GraspController`]), plus its extras: the pistol
//! grip ([`crate::pistol`]) and the joint-space baseline ([`crate::joint_space`]).

use engine::Vec3;
use engine::taskspace::controller::N;
use engine::taskspace::{
    FingerLayout, FingerSpec, Follower, GraspController, GraspPlan, HandChains, JointIo, TaskFrame,
    TaskSpace, to_frame_pose,
};
use tasklib::adapter::{
    Adapter, CycleReport, FramePose, GraspSite, Phase, TaskInput, TaskSupport, slave_tasks,
};
use tasklib::effector::{EndEffector, LinkContact};
use tasklib::gesture::FingerMode;
use tasklib::state::SlaveState;

use crate::config::{
    ApproachPlan, CLOSING, FINGERS, FOLLOWERS, FingerPose, GraspConfig, JOINTS, LEADER,
    PALM_NORMAL, TIP_CONTACT, TIP_RADIUS, assigned_fingers,
};
use crate::error::{Error, Result};
use crate::grasp::FingerReading;
use crate::joint_space::JointMap;
use crate::pistol::{PistolGrip, PistolPlan};
use crate::site::BoxGrasp;

/// The DLR/HIT Hand II adapter: preshape, contact-aware grasp and task-space manipulation.
#[derive(Debug, Clone)]
pub struct DlrHitHand {
    grasp: GraspController,
    plans: [GraspPlan; 3],
    /// Model DoF index of each finger joint, `[finger][joint]`.
    dof: [[usize; 3]; 5],
    io: JointIo,
    /// The pistol grip in progress, if any.
    pistol: Option<PistolGrip>,
    support: Vec<TaskSupport>,
    /// Where the tool sits for the pistol grip (palm frame).
    tool: Option<engine::Pose>,
    /// Where the box sits for each finger mode's grasp, in [`FingerMode::ALL`] order.
    sites: [BoxGrasp; 3],
    /// Glove-to-robot map of the joint-space baseline.
    pub joint_map: JointMap,
}

/// A 3-joint finger pose padded to the controller's joints.
fn padded(p: FingerPose) -> [f32; N] {
    let mut out = [0.0; N];
    out[..3].copy_from_slice(&p);
    out
}

impl DlrHitHand {
    /// The adapter for the built-in model with default gains.
    pub fn new() -> Result<Self> {
        Self::with_config(
            GraspConfig::default(),
            FingerMode::ALL.map(ApproachPlan::box_for),
        )
    }

    /// The adapter grasping the box at other placements than the built-in ones (one per finger
    /// mode, in [`FingerMode::ALL`] order: 2, 3, 5), each with its plan
    /// ([`ApproachPlan::box_at`]): how a placement search tries its candidates in physics.
    pub fn with_placements(config: GraspConfig, sites: [BoxGrasp; 3]) -> Result<Self> {
        let plans = [0, 1, 2].map(|i| ApproachPlan::box_at(FingerMode::ALL[i], &sites[i]));
        let mut hand = Self::with_config(config, plans)?;
        hand.sites = sites;
        Ok(hand)
    }

    /// The adapter with the given gains and approach plans (one per finger mode, in
    /// [`FingerMode::ALL`] order: 2, 3, 5) for the built-in box placements
    /// ([`BoxGrasp::for_mode`]).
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
        let io = JointIo::new(&model);
        let mut dof = [[0usize; 3]; 5];
        for (f, finger) in FINGERS.iter().enumerate() {
            for (j, joint) in JOINTS.iter().enumerate() {
                let name = format!("{finger}_{joint}");
                dof[f][j] = io
                    .names()
                    .iter()
                    .position(|n| *n == name)
                    .ok_or(Error::MissingJoint(name))?;
            }
        }
        let layout = FINGERS
            .iter()
            .zip(&dof)
            .map(|(finger, dofs)| FingerLayout {
                dofs: dofs.to_vec(),
                closing: padded(CLOSING),
                links: model
                    .links
                    .iter()
                    .filter(|l| {
                        l.name
                            .strip_prefix(finger)
                            .is_some_and(|r| r.starts_with('_'))
                    })
                    .map(|l| l.name.clone())
                    .collect(),
            })
            .collect();
        let n = io.len();
        let grasp_plans = [0, 1, 2].map(|i| grasp_plan(FingerMode::ALL[i], &plans[i], &dof, n));
        let space = TaskSpace::new(chains, Vec3::from_array(PALM_NORMAL));
        Ok(Self {
            grasp: GraspController::new(space, layout, config),
            plans: grasp_plans,
            dof,
            io,
            pistol: None,
            support: support(),
            tool: crate::pistol::pistol_pose().ok(),
            sites: FingerMode::ALL.map(BoxGrasp::for_mode),
            joint_map: JointMap::default(),
        })
    }

    /// The gains in use.
    pub fn config(&self) -> &GraspConfig {
        &self.grasp.config
    }

    /// The task frame of the current grasp (palm frame), once latched.
    pub fn task_frame(&self) -> Option<TaskFrame> {
        self.grasp.frame()
    }

    /// Whether the last displacement target was out of the grasp's reach (the fingers hold
    /// the last reachable pose).
    pub fn saturated(&self) -> bool {
        self.grasp.saturated()
    }

    /// The current phase.
    pub fn phase(&self) -> Phase {
        if let Some(p) = &self.pistol {
            return p.phase();
        }
        self.grasp.phase()
    }

    /// The task-space core (finger chains, IK settings).
    pub fn task_space(&self) -> &TaskSpace {
        self.grasp.space()
    }

    /// One cycle of the joint-space baseline: the glove's joint angles, mapped by
    /// [`DlrHitHand::joint_map`], drive the robot joints directly at free-motion stiffness.
    /// Any task-space grasp is forgotten; the next task-space command starts afresh.
    pub fn joint_space_cycle(
        &mut self,
        sample: &handyman::GloveSample,
        effector: &mut dyn EndEffector,
    ) -> tasklib::Result<CycleReport> {
        self.io.read(effector)?;
        self.io.mark_time(effector.time());
        self.grasp.release();
        self.pistol = None;
        let targets = self.joint_map.targets(sample);
        self.send_fingers(&targets, &[self.config().free_stiffness; 5], effector)?;
        Ok(CycleReport::new(Phase::JointSpace))
    }

    /// What finger `f` senses, as the pistol grip reads it (its three joints).
    fn reading(&self, f: usize, contacts: &[LinkContact]) -> FingerReading {
        let r = self.grasp.reading(f, &self.io, contacts);
        FingerReading {
            joints: [r.joints[0], r.joints[1], r.joints[2]],
            closing: CLOSING,
            link_force: r.link_force,
            link_contact: r.link_contact,
        }
    }

    /// Sends per-finger targets and stiffness.
    fn send_fingers(
        &mut self,
        targets: &[FingerPose; 5],
        stiffness: &[f32; 5],
        effector: &mut dyn EndEffector,
    ) -> tasklib::Result<()> {
        let n = self.io.len();
        let (mut q, mut k) = (vec![0.0; n], vec![0.0; n]);
        for ((dofs, pose), &s) in self.dof.iter().zip(targets).zip(stiffness) {
            for (&d, &p) in dofs.iter().zip(pose) {
                q[d] = p;
                k[d] = s;
            }
        }
        let cfg = *self.config();
        self.io
            .send(&q, &k, cfg.damping, cfg.free_stiffness, effector)
    }

    /// Sends the grasp controller's targets; reports `phase`.
    fn send_grasp(
        &mut self,
        phase: Phase,
        effector: &mut dyn EndEffector,
    ) -> tasklib::Result<CycleReport> {
        self.grasp.send(&mut self.io, effector)?;
        Ok(CycleReport::new(phase))
    }

    fn pistol_cycle(
        &mut self,
        trigger: tasklib::state::TriggerState,
        now: f64,
        dt: f32,
        effector: &mut dyn EndEffector,
    ) -> tasklib::Result<CycleReport> {
        self.grasp.release();
        let contacts = effector.contacts();
        let readings: [FingerReading; 5] = [0, 1, 2, 3, 4].map(|f| self.reading(f, &contacts));
        let cfg = *self.config();
        let grip = self
            .pistol
            .get_or_insert_with(|| PistolGrip::start(PistolPlan::builtin(), now));
        let (targets, stiffness, touching) = grip.cycle(trigger, &readings, now, dt, &cfg);
        let phase = grip.phase();
        self.send_fingers(&targets, &stiffness, effector)?;
        Ok(CycleReport {
            phase,
            assigned: crate::pistol::HOLDING_FINGERS.len() as u8,
            in_contact: touching,
            ik_error_mm: 0.0,
            at_workspace_limit: false,
            object_held_back: false,
        })
    }
}

/// The controller's plan for `mode` from the adapter's approach plan: the assigned fingers
/// close from their preshape, every other finger stays at its preshape; in 5-finger mode the
/// ring and little fingers follow the middle finger's flexion.
fn grasp_plan(mode: FingerMode, plan: &ApproachPlan, dof: &[[usize; 3]; 5], n: usize) -> GraspPlan {
    let assigned = assigned_fingers(mode);
    let mut base = vec![0.0; n];
    for (dofs, pose) in dof.iter().zip(&plan.preshape) {
        for (&d, &p) in dofs.iter().zip(pose) {
            base[d] = p;
        }
    }
    GraspPlan {
        mode,
        must_touch: assigned.len(),
        fingers: assigned.to_vec(),
        preshape: assigned.iter().map(|&f| padded(plan.preshape[f])).collect(),
        close: assigned.iter().map(|&f| padded(plan.close[f])).collect(),
        base,
        followers: if mode == FingerMode::Five {
            FOLLOWERS
                .iter()
                .map(|&finger| Follower {
                    finger,
                    leader: LEADER,
                })
                .collect()
        } else {
            Vec::new()
        },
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
        let (now, dt) = self.io.begin(effector, &self.support, input.state)?;
        if let SlaveState::Pistol(trigger) = input.state {
            return self.pistol_cycle(trigger, now, dt, effector);
        }
        self.pistol = None;
        let Some(mode) = input.state.grasp_mode() else {
            if self.grasp.let_go(&self.plans, &self.io, now) {
                return self.send_grasp(Phase::Release, effector);
            }
            let rest = [[0.0; 3]; 5];
            self.send_fingers(&rest, &[self.config().free_stiffness; 5], effector)?;
            return Ok(CycleReport::new(Phase::Idle));
        };
        let i = FingerMode::ALL.iter().position(|m| *m == mode).unwrap_or(1);
        let contacts = effector.contacts();
        let step = self
            .grasp
            .cycle(&self.plans[i], input, &self.io, &contacts, now, dt)?;
        self.send_grasp(step.phase, effector)?;
        Ok(step.report())
    }

    fn task_frame_pose(&self) -> Option<FramePose> {
        self.task_frame().map(|f| f.frame_pose())
    }

    fn grasp_site(&self, mode: FingerMode) -> Option<GraspSite> {
        // The built-in pinch has a box placement of its own; 3 and 5 fingers share one.
        let i = FingerMode::ALL.iter().position(|m| *m == mode).unwrap_or(1);
        let site = self.sites[i];
        Some(GraspSite {
            pose: to_frame_pose(site.pose()),
            round: false,
            width: site.size,
        })
    }

    fn tool_site(&self) -> Option<FramePose> {
        self.tool.map(to_frame_pose)
    }

    fn joint_cycle(
        &mut self,
        angles: &[f32; tasklib::adapter::GLOVE_ANGLES],
        effector: &mut dyn EndEffector,
    ) -> tasklib::Result<CycleReport> {
        let sample = handyman::GloveSample {
            t: effector.time(),
            values: *angles,
        };
        self.joint_space_cycle(&sample, effector)
    }

    fn reset(&mut self) {
        self.grasp.release();
        self.pistol = None;
        self.io.forget_time();
    }
}

#[cfg(test)]
mod tests;
