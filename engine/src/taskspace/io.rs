//! An adapter's joint I/O: the hand model's DoF (command order of [`HandModel::dof_joints`])
//! mapped by name onto any end effector's joints, the state read each cycle and the
//! impedance commands sent — written once for every adapter.

use tasklib::adapter::{TaskSupport, check_support};
use tasklib::effector::{EndEffector, JointCommand, JointState};
use tasklib::state::SlaveState;

use rapier3d::math::Pose;

use super::from_frame_pose;
use crate::model::HandModel;

/// Joint I/O between a hand model's DoF and an end effector (see the module docs).
#[derive(Debug, Clone)]
pub struct JointIo {
    names: Vec<String>,
    /// Effector joint index of each model DoF, resolved on the first read.
    map: Vec<usize>,
    /// The effector's joint states, in its order.
    state: Vec<JointState>,
    /// Measured positions per model DoF.
    q: Vec<f32>,
    commands: Vec<JointCommand>,
    /// The effector's clock at the last [`JointIo::begin`] (s).
    last_time: Option<f64>,
    /// The object's pose as the effector measured it at the last read, if it can.
    object: Option<Pose>,
    /// Per model DoF, the factor on its stiffness and damping: 1 for a revolute joint,
    /// 1 / [`PRISMATIC_LEVER`]² for a prismatic one.
    gain: Vec<f32>,
}

/// The lever (m) that makes a prismatic joint's gains match a revolute finger's: the
/// controller's gains are set in N·m/rad, which at a fingertip this far from its joint is the
/// same push as gain / lever² in N/m on a slide.
pub const PRISMATIC_LEVER: f32 = 0.05;

impl JointIo {
    /// The I/O for `model`'s DoF (nothing resolved yet).
    pub fn new(model: &HandModel) -> Self {
        let names: Vec<String> = model
            .dof_joints()
            .iter()
            .map(|&j| model.joints[j].name.clone())
            .collect();
        let n = names.len();
        Self {
            names,
            map: Vec::new(),
            state: vec![JointState::default(); n],
            q: vec![0.0; n],
            commands: Vec::with_capacity(n),
            last_time: None,
            object: None,
            gain: model
                .dof_joints()
                .iter()
                .map(|&j| {
                    if model.joints[j].is_prismatic() {
                        1.0 / (PRISMATIC_LEVER * PRISMATIC_LEVER)
                    } else {
                        1.0
                    }
                })
                .collect(),
        }
    }

    /// The start of every adapter cycle: reads the hand ([`Self::read`]) and refuses a task
    /// `support` declares unsupported (the hand then holds its last commands). Returns the
    /// effector's clock and the time since the last cycle (0 on the first).
    pub fn begin(
        &mut self,
        effector: &mut dyn EndEffector,
        support: &[TaskSupport],
        state: SlaveState,
    ) -> tasklib::Result<(f64, f32)> {
        self.read(effector)?;
        let now = effector.time();
        let dt = self.last_time.map_or(0.0, |t| (now - t).max(0.0)) as f32;
        self.last_time = Some(now);
        if let Err(e) = check_support(support, state) {
            self.repeat(effector)?;
            return Err(e);
        }
        Ok((now, dt))
    }

    /// Marks `now` as the last cycle's time (a cycle that did not go through [`Self::begin`]).
    pub fn mark_time(&mut self, now: f64) {
        self.last_time = Some(now);
    }

    /// Forgets the last cycle's time (after a reset the next cycle's step is 0).
    pub fn forget_time(&mut self) {
        self.last_time = None;
    }

    /// The model's DoF names, in command order.
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// Number of model DoF.
    pub fn len(&self) -> usize {
        self.names.len()
    }

    /// Whether the model has no DoF.
    pub fn is_empty(&self) -> bool {
        self.names.is_empty()
    }

    /// Maps the effector's joints by name (once) and reads their state. An effector that lacks
    /// one of the model's joints is an error naming it.
    pub fn read(&mut self, effector: &dyn EndEffector) -> tasklib::Result<()> {
        if self.map.len() != self.names.len() {
            let joints = effector.joints();
            let mut map = Vec::with_capacity(self.names.len());
            for name in &self.names {
                let i = joints
                    .iter()
                    .position(|j| j.name == *name)
                    .ok_or_else(|| tasklib::Error::NoSuchJoint { name: name.clone() })?;
                map.push(i);
            }
            self.map = map;
            self.state.resize(joints.len(), JointState::default());
        }
        effector.read_state(&mut self.state)?;
        for (q, &e) in self.q.iter_mut().zip(&self.map) {
            *q = self.state[e].position;
        }
        self.object = effector.object_pose().map(|p| from_frame_pose(&p));
        Ok(())
    }

    /// The object's pose in the hand's root frame as of the last [`Self::read`], where the
    /// effector measures one ([`EndEffector::object_pose`]).
    pub fn object(&self) -> Option<Pose> {
        self.object
    }

    /// The measured state of model DoF `dof` (as of the last [`Self::read`]).
    pub fn state(&self, dof: usize) -> JointState {
        self.map
            .get(dof)
            .and_then(|&e| self.state.get(e))
            .copied()
            .unwrap_or_default()
    }

    /// The measured positions per model DoF (as of the last [`Self::read`]).
    pub fn positions(&self) -> &[f32] {
        &self.q
    }

    /// Sends one command per effector joint: model DoF `k` gets `targets[k]` at
    /// `stiffness[k]`; effector joints outside the model get position 0 at `rest_stiffness`.
    /// Every joint gets `damping`.
    pub fn send(
        &mut self,
        targets: &[f32],
        stiffness: &[f32],
        damping: f32,
        rest_stiffness: f32,
        effector: &mut dyn EndEffector,
    ) -> tasklib::Result<()> {
        self.commands.clear();
        self.commands.resize(
            self.state.len(),
            JointCommand {
                position: 0.0,
                stiffness: rest_stiffness,
                damping,
            },
        );
        for (((&e, &position), &k), &g) in
            self.map.iter().zip(targets).zip(stiffness).zip(&self.gain)
        {
            self.commands[e] = JointCommand {
                position,
                stiffness: k * g,
                damping: damping * g,
            };
        }
        effector.command(&self.commands)
    }

    /// Sends the last commands again (the hand holds still), if any were sent.
    pub fn repeat(&mut self, effector: &mut dyn EndEffector) -> tasklib::Result<()> {
        if self.commands.len() == self.state.len() && !self.commands.is_empty() {
            effector.command(&self.commands)?;
        }
        Ok(())
    }
}
