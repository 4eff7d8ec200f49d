//! [`GenericUrdf`]: the [`Adapter`] of any analysed hand.
//!
//! The same phases as the DLR/HIT Hand II adapter, on fingers of any length: the hand starts
//! open (every DoF at its open value, [`crate::FingerAnalysis::open`]), the assigned fingers close from it at low stiffness
//! along their closing directions ([`engine::taskspace::grasp`]: contact by readout, lag or
//! torque, softer on contact, a capped squeeze to hold), and once the hold settles the task
//! frame is latched and the slave's displacement targets move the fingertips through the
//! shared task-space core ([`TaskSpace`]). Unassigned fingers stay at rest.
//!
//! A DoF shared by several fingers (the Schunk SVH's spread and opposition couplings) is
//! commanded by the thumb first, then by the finger nearest it.

use engine::taskspace::grasp::{FingerApproach, FingerReading, GraspConfig};
use engine::taskspace::{HandChains, MAX_CHAIN_DOF, TaskFrame, TaskSpace};
use engine::{HandModel, Vec3};
use tasklib::adapter::{Adapter, CycleReport, Phase, TaskInput, TaskSupport, check_support};
use tasklib::effector::{EndEffector, JointCommand, JointState, LinkContact};
use tasklib::gesture::FingerMode;
use tasklib::state::SlaveState;

use crate::analysis::{HandAnalysis, rest_pose};
use crate::error::{Error, Result};
use crate::overrides::Overrides;
use crate::support::{assigned, task_support};

/// Joints per finger in the shared approach (fingers are padded to it).
const N: usize = MAX_CHAIN_DOF;

/// A finger's joints for the approach.
#[derive(Debug, Clone)]
struct FingerCtl {
    /// Model DoF indices of its chain.
    dofs: Vec<usize>,
    closing: [f32; N],
    rest: [f32; N],
    close: [f32; N],
    /// Joint range (lower, upper) per chain DoF.
    range: [(f32, f32); N],
    links: Vec<String>,
}

/// The grasp in progress.
#[derive(Debug, Clone)]
struct Active {
    mode: FingerMode,
    phase: Phase,
    since: f64,
    fingers: Vec<usize>,
    /// Per assigned finger: its open (preshape) and closed poses for this grasp.
    rest: Vec<[f32; N]>,
    close: Vec<[f32; N]>,
    approach: Vec<FingerApproach<N>>,
    hold: Vec<[f32; N]>,
    held_since: Option<f64>,
    offset: Vec<f32>,
    q_ik: Vec<f32>,
    saturated: bool,
    latched: bool,
}

/// Where an object fits a hand's grasp ([`GenericUrdf::grasp_site`]), in the root frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GraspSite {
    /// Centre between the thumb and the opposing fingertips (m).
    pub centre: [f32; 3],
    /// Unit direction from the thumb towards the opposing fingers.
    pub axis: [f32; 3],
    /// Unit direction across the opposing fingertips, perpendicular to `axis` (zero with a
    /// single opposing finger): a box's edge goes along it, so its face is centred under them.
    pub spread: [f32; 3],
    /// Distance between the thumb and the opposing fingertips there (m); an object somewhat
    /// narrower than this fits.
    pub width: f32,
}

/// The adapter for any analysed URDF hand.
#[derive(Debug, Clone)]
pub struct GenericUrdf {
    name: String,
    analysis: HandAnalysis,
    config: GraspConfig,
    space: TaskSpace,
    fingers: Vec<FingerCtl>,
    dof_names: Vec<String>,
    rest: Vec<f32>,
    map: Vec<usize>,
    state: Vec<JointState>,
    q: Vec<f32>,
    targets: Vec<f32>,
    stiffness: Vec<f32>,
    commands: Vec<JointCommand>,
    active: Option<Active>,
    last_time: Option<f64>,
    last_ik_error: f32,
    support: Vec<TaskSupport>,
    /// The grasp pose search's result per finger mode ([`site::search`]).
    sites: Vec<(FingerMode, Option<site::Found>)>,
}

impl GenericUrdf {
    /// Analyses `model` (with `overrides`, if any) and builds its adapter with default gains.
    pub fn new(model: &HandModel, overrides: Option<&Overrides>) -> Result<Self> {
        let analysis = crate::analysis::require_fingers(model, overrides)?;
        Self::from_analysis(model, analysis, Self::default_config())
    }

    /// The gains [`GenericUrdf::new`] uses: [`GraspConfig::default`] with twice its hold
    /// squeeze (0.06 rad, grip torque capped at 0.6 N·m) and 2.5 × its joint damping
    /// (0.05 N·m·s/rad). Corpus hands standing as their URDF has them (fingers up) carry the
    /// box by friction alone; with the default squeeze the Schunk SVH's short, mimic-coupled
    /// fingers let it slide out, and with the default damping the Allegro's heavier fingers
    /// let a +Y rotation leak ~0.7° into the other axes (0.04–0.05 keeps it under 0.5°).
    pub fn default_config() -> GraspConfig {
        GraspConfig {
            hold_squeeze: 0.06,
            max_grip_torque: 0.6,
            damping: 0.05,
            ..GraspConfig::default()
        }
    }

    /// Loads a hand spec (`builtin:NAME` or a URDF path) and, if given, its TOML overrides.
    pub fn load(spec: &str, toml: Option<&std::path::Path>) -> Result<Self> {
        let model = engine::builtin::load_hand(spec, &Default::default())?;
        let overrides = toml.map(Overrides::load).transpose()?;
        Self::new(&model, overrides.as_ref())
    }

    /// The adapter for `model` as `analysis` describes it, with gains `config`.
    pub fn from_analysis(
        model: &HandModel,
        analysis: HandAnalysis,
        config: GraspConfig,
    ) -> Result<Self> {
        if analysis.fingers.is_empty() {
            return Err(Error::NoFingers(model.name.clone()));
        }
        let chains = HandChains::new(model, &analysis.finger_specs())?;
        let mut rest = rest_pose(model);
        let dof_joints = model.dof_joints();
        for f in &analysis.fingers {
            for (name, &open) in f.dof_joints.iter().zip(&f.open) {
                if let Some(k) = dof_joints
                    .iter()
                    .position(|&j| model.joints[j].name == *name)
                {
                    rest[k] = open;
                }
            }
        }
        let fingers: Vec<FingerCtl> = chains
            .fingers()
            .iter()
            .zip(&analysis.fingers)
            .map(|(f, a)| {
                let dofs = f.chain.dofs().to_vec();
                let mut ctl = FingerCtl {
                    dofs: dofs.clone(),
                    closing: [0.0; N],
                    rest: [0.0; N],
                    close: [0.0; N],
                    range: [(0.0, 0.0); N],
                    links: a.links.clone(),
                };
                for (i, &k) in dofs.iter().enumerate().take(N) {
                    let c = a.closing.get(i).copied().unwrap_or(0.0);
                    let j = &model.joints[dof_joints[k]];
                    ctl.closing[i] = c;
                    ctl.rest[i] = rest[k];
                    ctl.range[i] = (j.lower, j.upper);
                    let limit = if c > 0.0 { j.upper } else { j.lower };
                    ctl.close[i] = if c == 0.0 {
                        rest[k]
                    } else if limit.is_finite() {
                        limit
                    } else {
                        rest[k] + c * 1.5
                    };
                }
                ctl
            })
            .collect();
        let n = dof_joints.len();
        let support = task_support(&analysis.fingers);
        let radii: Vec<f32> = analysis.fingers.iter().map(|f| f.tip_radius).collect();
        let sites = [FingerMode::Two, FingerMode::Three, FingerMode::Five]
            .into_iter()
            .map(|mode| {
                let found = assigned(&analysis.fingers, mode)
                    .and_then(|set| site::search(&chains, &fingers, &radii, &set, &rest));
                (mode, found)
            })
            .collect();
        let space = TaskSpace::new(chains, Vec3::from_array(analysis.palm_normal));
        Ok(Self {
            sites,
            name: model.name.clone(),
            analysis,
            config,
            space,
            fingers,
            dof_names: dof_joints
                .iter()
                .map(|&j| model.joints[j].name.clone())
                .collect(),
            rest,
            map: Vec::new(),
            state: vec![JointState::default(); n],
            q: vec![0.0; n],
            targets: vec![0.0; n],
            stiffness: vec![0.0; n],
            commands: Vec::with_capacity(n),
            active: None,
            last_time: None,
            last_ik_error: 0.0,
            support,
        })
    }

    /// The hand analysis the adapter works from.
    pub fn analysis(&self) -> &HandAnalysis {
        &self.analysis
    }

    /// The gains in use.
    pub fn config(&self) -> &GraspConfig {
        &self.config
    }

    /// The task frame of the current grasp (root frame), once latched.
    pub fn task_frame(&self) -> Option<TaskFrame> {
        self.space.frame().copied()
    }

    /// Whether the last displacement target was out of the grasp's reach.
    pub fn saturated(&self) -> bool {
        self.active.as_ref().is_some_and(|a| a.saturated)
    }

    /// The current phase.
    pub fn phase(&self) -> Phase {
        self.active.as_ref().map_or(Phase::Idle, |a| a.phase)
    }

    /// The task-space core (finger chains, IK settings).
    pub fn task_space(&self) -> &TaskSpace {
        &self.space
    }

    /// Where an object for a `mode` grasp should sit so the assigned fingers close on it: the
    /// pose the grasp search found ([`site`]), where the thumb's and the opposing fingertips'
    /// pads press straight at each other; `width` is the gap between the tip surfaces there.
    /// `None` when the hand cannot grasp in `mode` or no such pose exists.
    pub fn grasp_site(&self, mode: FingerMode) -> Option<GraspSite> {
        self.found(mode).map(|f| f.site)
    }

    fn found(&self, mode: FingerMode) -> Option<&site::Found> {
        self.sites
            .iter()
            .find(|(m, _)| *m == mode)
            .and_then(|(_, f)| f.as_ref())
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
        self.state.resize(joints.len(), JointState::default());
        Ok(())
    }

    fn reading(&self, finger: usize, contacts: &[LinkContact]) -> FingerReading<N> {
        let ctl = &self.fingers[finger];
        let (mut touching, mut force) = (false, 0.0f32);
        for c in contacts.iter().filter(|c| ctl.links.contains(&c.link)) {
            touching |= c.in_contact;
            force = force.max(c.normal_force);
        }
        let mut joints = [JointState::default(); N];
        for (s, &k) in joints.iter_mut().zip(&ctl.dofs) {
            *s = self.state[self.map[k]];
        }
        FingerReading {
            joints,
            closing: ctl.closing,
            link_force: force,
            link_contact: touching,
        }
    }

    /// Writes a finger's pose and stiffness into the per-DoF targets.
    fn put(&mut self, finger: usize, pose: &[f32; N], k: f32) {
        for (&dof, &p) in self.fingers[finger].dofs.iter().zip(pose) {
            self.targets[dof] = p;
            self.stiffness[dof] = k;
        }
    }

    fn send(&mut self, effector: &mut dyn EndEffector) -> tasklib::Result<()> {
        self.commands.clear();
        self.commands.resize(
            self.state.len(),
            JointCommand {
                position: 0.0,
                stiffness: self.config.free_stiffness,
                damping: self.config.damping,
            },
        );
        for (k, &e) in self.map.iter().enumerate() {
            self.commands[e] = JointCommand {
                position: self.targets[k],
                stiffness: self.stiffness[k],
                damping: self.config.damping,
            };
        }
        effector.command(&self.commands)
    }

    fn start(&self, mode: FingerMode, now: f64) -> Active {
        let fingers = assigned(&self.analysis.fingers, mode).unwrap_or_default();
        let n = self.dof_names.len();
        let preshape = self.found(mode).map_or(&[][..], |f| f.preshape.as_slice());
        let (mut rest, mut close): (Vec<[f32; N]>, Vec<[f32; N]>) = fingers
            .iter()
            .map(|&f| (self.fingers[f].rest, self.fingers[f].close))
            .unzip();
        for (i, &f) in fingers.iter().enumerate() {
            let ctl = &self.fingers[f];
            for (j, k) in ctl.dofs.iter().enumerate().take(N) {
                if let Some(&(_, v)) = preshape.iter().find(|(d, _)| d == k) {
                    rest[i][j] = v;
                    if ctl.closing[j] == 0.0 {
                        close[i][j] = v;
                    }
                }
            }
        }
        Active {
            mode,
            phase: Phase::Preshape,
            since: now,
            approach: rest.iter().map(|r| FingerApproach::start(*r)).collect(),
            hold: rest.clone(),
            rest,
            close,
            fingers,
            held_since: None,
            offset: vec![0.0; n],
            q_ik: vec![0.0; n],
            saturated: false,
            latched: false,
        }
    }

    /// One grasp/manipulation cycle; fills the targets; returns (assigned, in contact).
    fn grasp_cycle(
        &mut self,
        input: &TaskInput,
        now: f64,
        dt: f32,
        contacts: &[LinkContact],
    ) -> tasklib::Result<(u8, u8)> {
        let cfg = self.config;
        let Some(mut a) = self.active.take() else {
            return Err(tasklib::Error::Invalid("no grasp in progress".into()));
        };
        let readings: Vec<FingerReading<N>> = a
            .fingers
            .iter()
            .map(|&f| self.reading(f, contacts))
            .collect();
        self.targets.copy_from_slice(&self.rest);
        self.stiffness.fill(cfg.free_stiffness);
        if a.phase == Phase::Preshape {
            let done = a.fingers.iter().enumerate().all(|(i, &f)| {
                let n = self.fingers[f].dofs.len().min(N);
                (0..n).all(|j| {
                    (readings[i].joints[j].position - a.rest[i][j]).abs() <= cfg.preshape_tolerance
                })
            });
            if done || now - a.since >= cfg.preshape_timeout {
                a.phase = Phase::Approach;
                a.since = now;
            }
        }
        let mut poses: Vec<([f32; N], f32)> =
            a.rest.iter().map(|r| (*r, cfg.free_stiffness)).collect();
        if a.phase == Phase::Approach {
            for (i, pose) in poses.iter_mut().enumerate() {
                *pose = a.approach[i].update(&readings[i], &a.close[i], dt, &cfg);
            }
            if a.approach.iter().all(FingerApproach::is_touching) {
                for (i, &f) in a.fingers.iter().enumerate() {
                    if let Some(h) = a.approach[i].hold_targets(&self.fingers[f].closing, &cfg) {
                        a.hold[i] = h;
                    }
                }
                a.phase = Phase::Hold;
                a.held_since = Some(now);
            }
        }
        if matches!(a.phase, Phase::Hold | Phase::Manipulate) {
            for (i, p) in poses.iter_mut().enumerate() {
                *p = (a.hold[i], cfg.hold_stiffness);
            }
            let settled = a.held_since.is_some_and(|t| now - t >= cfg.settle_time);
            if settled && !a.latched {
                for (k, q) in self.q.iter_mut().enumerate() {
                    *q = self.state[self.map[k]].position;
                }
                self.space
                    .latch(&a.fingers, &self.q)
                    .map_err(|e| tasklib::Error::Effector(e.to_string()))?;
                a.q_ik.copy_from_slice(&self.q);
                a.offset.fill(0.0);
                for (i, &f) in a.fingers.iter().enumerate() {
                    for (j, &k) in self.fingers[f].dofs.iter().enumerate().take(N) {
                        a.offset[k] = a.hold[i][j] - self.q[k];
                    }
                }
                a.latched = true;
            }
            if a.latched {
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
                for (i, &f) in a.fingers.iter().enumerate() {
                    for (j, &k) in self.fingers[f].dofs.iter().enumerate().take(N) {
                        poses[i].0[j] = a.q_ik[k] + a.offset[k];
                    }
                }
            }
            a.phase = if matches!(input.state, SlaveState::Manipulate { .. }) {
                Phase::Manipulate
            } else {
                Phase::Hold
            };
        }
        // The thumb (first) is written last so a DoF it shares wins.
        for (i, &f) in a.fingers.iter().enumerate().rev() {
            self.put(f, &poses[i].0, poses[i].1);
        }
        let approaching = matches!(a.phase, Phase::Preshape | Phase::Approach);
        let touching = a
            .approach
            .iter()
            .zip(&readings)
            .filter(|(ap, r)| {
                if approaching {
                    ap.is_touching()
                } else {
                    r.link_contact
                }
            })
            .count();
        let n = a.fingers.len();
        self.active = Some(a);
        Ok((n as u8, touching as u8))
    }
}

impl Adapter for GenericUrdf {
    fn name(&self) -> &str {
        &self.name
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
            if self.commands.len() == self.state.len() {
                effector.command(&self.commands)?;
            }
            return Err(e);
        }
        let Some(mode) = input.state.grasp_mode() else {
            if self.active.take().is_some() {
                self.space.release();
            }
            self.targets.copy_from_slice(&self.rest);
            self.stiffness.fill(self.config.free_stiffness);
            self.send(effector)?;
            return Ok(CycleReport::new(Phase::Idle));
        };
        if self.active.as_ref().is_none_or(|a| a.mode != mode) {
            self.space.release();
            self.active = Some(self.start(mode, now));
        }
        let contacts = effector.contacts();
        let (assigned, in_contact) = self.grasp_cycle(input, now, dt, &contacts)?;
        self.send(effector)?;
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
        self.space.release();
        self.last_time = None;
    }
}

mod site;

#[cfg(test)]
mod tests;
