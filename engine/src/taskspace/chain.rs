//! Finger chains of a [`HandModel`]: fast forward kinematics, positional Jacobians and a
//! damped-least-squares IK that respects joint limits and mimic couplings.
//!
//! A chain is the list of joints from the hand's root to a fingertip link. Each joint's angle is
//! an independent DoF (command order, as [`HandModel::dof_joints`]), a mimic follower of one
//! (`q = m·q_leader + o`, so its motion enters the leader's Jacobian column with gain `m`; a
//! follower resting on its limit, [`Coupling`], with gain 0), or a constant (fixed or locked). Positions are in the root (palm) frame, metres.

use rapier3d::math::{Pose, Vec3};

use crate::error::{Error, Result};
use crate::kinematics::Coupling;
use crate::model::{HandModel, Joint, JointKind};

/// Most independent DoF one finger chain may have.
pub const MAX_CHAIN_DOF: usize = 8;
/// Most moving joints (DoF and their mimic followers) one finger chain may have.
pub const MAX_CHAIN_JOINTS: usize = 24;

/// How one chain joint's position is obtained.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Source {
    /// `q[dof]`, or a follower's law of it; `local` = index of `dof` among the chain's own DoF.
    Dof { local: usize, law: Option<Coupling> },
    /// A constant (fixed joint: 0; locked joint: its value).
    Const(f32),
}

#[derive(Debug, Clone)]
struct ChainJoint {
    joint: Joint,
    source: Source,
}

/// The kinematic chain from the root to one fingertip.
#[derive(Debug, Clone)]
pub struct Chain {
    joints: Vec<ChainJoint>,
    /// The chain's independent DoF (command-order indices), root to tip.
    dofs: Vec<usize>,
    lower: Vec<f32>,
    upper: Vec<f32>,
    tip_offset: Vec3,
    /// Index of the first chain joint that moves (the finger's base).
    base_joint: usize,
}

/// Settings of [`Chain::solve`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IkParams {
    /// Damping λ of the least-squares step (m): `Δq = Jᵀ(JJᵀ + λ²I)⁻¹e`.
    pub damping: f32,
    /// Largest joint change per iteration (rad or m).
    pub max_step: f32,
    /// Stop when the tip is this close to the target (m).
    pub tolerance: f32,
    /// Most iterations.
    pub max_iterations: usize,
}

impl Default for IkParams {
    /// λ = 5 mm, 0.2 rad steps, 0.05 mm tolerance, 50 iterations.
    fn default() -> Self {
        Self {
            damping: 0.005,
            max_step: 0.2,
            tolerance: 5e-5,
            max_iterations: 50,
        }
    }
}

/// Outcome of one IK solve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IkSolution {
    /// Distance from the reached tip to the target (m).
    pub error: f32,
    /// Iterations used.
    pub iterations: usize,
}

impl Chain {
    /// The chain from `model`'s root to `tip_link`, the tip point at `tip_offset` in that
    /// link's frame. Errors when the link is unknown, has no movable joint above it, or the
    /// chain has more than [`MAX_CHAIN_DOF`] DoF.
    pub fn new(model: &HandModel, tip_link: &str, tip_offset: Vec3) -> Result<Self> {
        let link = model.link_index(tip_link).ok_or_else(|| Error::Unknown {
            kind: "link",
            name: tip_link.to_string(),
        })?;
        let mut path = Vec::new();
        let mut l = link;
        while let Some(j) = model.links[l].parent_joint {
            path.push(j);
            l = model.joints[j].parent;
            if path.len() > model.joints.len() {
                return Err(Error::Invalid(format!("link `{tip_link}`: joint loop")));
            }
        }
        path.reverse();
        let dof_joints = model.dof_joints();
        let mut dofs: Vec<usize> = Vec::new();
        let mut joints = Vec::with_capacity(path.len());
        for &j in &path {
            let joint = &model.joints[j];
            let law = Coupling::of(model, j);
            let leader = law.map_or(j, |c| c.leader);
            let source = match dof_joints.iter().position(|&d| d == leader) {
                Some(k) if joint.is_movable() => {
                    let local = match dofs.iter().position(|&d| d == k) {
                        Some(i) => i,
                        None => {
                            dofs.push(k);
                            dofs.len() - 1
                        }
                    };
                    Source::Dof { local, law }
                }
                _ => Source::Const(if joint.locked { joint.lower } else { 0.0 }),
            };
            joints.push(ChainJoint {
                joint: joint.clone(),
                source,
            });
        }
        if dofs.is_empty() {
            return Err(Error::Invalid(format!(
                "link `{tip_link}` has no movable joint between it and the root"
            )));
        }
        let moving = joints
            .iter()
            .filter(|c| matches!(c.source, Source::Dof { .. }))
            .count();
        if dofs.len() > MAX_CHAIN_DOF || moving > MAX_CHAIN_JOINTS {
            return Err(Error::Invalid(format!(
                "link `{tip_link}`: {} DoF and {moving} moving joints in the chain (at most \
                 {MAX_CHAIN_DOF} and {MAX_CHAIN_JOINTS})",
                dofs.len()
            )));
        }
        let limit = |k: usize, upper: bool| {
            let j = &model.joints[dof_joints[k]];
            if upper { j.upper } else { j.lower }
        };
        let lower = dofs.iter().map(|&k| limit(k, false)).collect();
        let upper = dofs.iter().map(|&k| limit(k, true)).collect();
        let base_joint = joints
            .iter()
            .position(|c| matches!(c.source, Source::Dof { .. }))
            .unwrap_or(0);
        Ok(Self {
            joints,
            dofs,
            lower,
            upper,
            tip_offset,
            base_joint,
        })
    }

    /// The chain's independent DoF (command-order indices), root to tip.
    pub fn dofs(&self) -> &[usize] {
        &self.dofs
    }

    /// Lower and upper limits of the chain's DoF (same order as [`Chain::dofs`]).
    pub fn limits(&self) -> (&[f32], &[f32]) {
        (&self.lower, &self.upper)
    }

    /// Position of chain joint `c` and its gain `∂q_c/∂q_dof` for DoF values `q`.
    fn joint_q(&self, c: &ChainJoint, q: &[f32]) -> (f32, f32) {
        match c.source {
            Source::Dof { local, law } => {
                let v = self
                    .dofs
                    .get(local)
                    .and_then(|&k| q.get(k))
                    .copied()
                    .unwrap_or(0.0);
                law.map_or((v, 1.0), |l| (l.position(v), l.gain(v)))
            }
            Source::Const(v) => (v, 0.0),
        }
    }

    /// Tip position and, if `jac` is given, its Jacobian columns (one per chain DoF) for the
    /// hand's DoF values `q` (command order, all joints).
    pub fn tip(&self, q: &[f32], jac: Option<&mut [Vec3; MAX_CHAIN_DOF]>) -> Vec3 {
        let mut frames = [(Vec3::ZERO, Vec3::ZERO, 0usize, 0.0f32, false); MAX_CHAIN_JOINTS];
        let mut nf = 0;
        let mut pose = Pose::IDENTITY;
        for c in &self.joints {
            let (qj, gain) = self.joint_q(c, q);
            if let (Source::Dof { local, .. }, true) = (c.source, nf < frames.len()) {
                let frame = pose * c.joint.origin;
                let axis = frame.rotation * c.joint.axis;
                let prismatic = c.joint.kind == JointKind::Prismatic;
                frames[nf] = (frame.translation, axis, local, gain, prismatic);
                nf += 1;
            }
            pose *= c.joint.child_pose(qj);
        }
        let tip = pose.transform_point(self.tip_offset);
        if let Some(cols) = jac {
            cols.iter_mut().for_each(|c| *c = Vec3::ZERO);
            for &(origin, axis, local, gain, prismatic) in &frames[..nf] {
                let col = if prismatic {
                    axis
                } else {
                    axis.cross(tip - origin)
                };
                if let Some(c) = cols.get_mut(local) {
                    *c += col * gain;
                }
            }
        }
        tip
    }

    /// Pose of the tip link (root frame) for DoF values `q`; the tip point is
    /// `tip_pose(q).transform_point(tip_offset)`.
    pub fn tip_pose(&self, q: &[f32]) -> Pose {
        let mut pose = Pose::IDENTITY;
        for c in &self.joints {
            pose *= c.joint.child_pose(self.joint_q(c, q).0);
        }
        pose
    }

    /// Position of the finger's base (the first moving joint's origin) for DoF values `q`.
    pub fn base(&self, q: &[f32]) -> Vec3 {
        let mut pose = Pose::IDENTITY;
        for (i, c) in self.joints.iter().enumerate() {
            if i == self.base_joint {
                return (pose * c.joint.origin).translation;
            }
            pose *= c.joint.child_pose(self.joint_q(c, q).0);
        }
        pose.translation
    }

    /// Moves the chain's DoF in `q` (command order, all joints; others untouched) so the tip
    /// approaches `target`, staying inside the joint limits. Joints at a limit that the step
    /// would push further are frozen for that iteration. Non-finite targets are refused.
    pub fn solve(&self, target: Vec3, q: &mut [f32], params: &IkParams) -> Result<IkSolution> {
        if !target.is_finite() {
            return Err(Error::Invalid("IK target is not finite".into()));
        }
        if let Some(&k) = self.dofs.iter().find(|&&k| k >= q.len()) {
            return Err(Error::Invalid(format!(
                "IK: DoF {k} outside the {} given",
                q.len()
            )));
        }
        let n = self.dofs.len();
        for (i, &k) in self.dofs.iter().enumerate() {
            q[k] = clamp(q[k], self.lower[i], self.upper[i]);
        }
        let lambda2 = params.damping * params.damping;
        let mut cols = [Vec3::ZERO; MAX_CHAIN_DOF];
        for it in 0..params.max_iterations.max(1) {
            let tip = self.tip(q, Some(&mut cols));
            let e = target - tip;
            let error = e.length();
            if error <= params.tolerance {
                return Ok(IkSolution {
                    error,
                    iterations: it,
                });
            }
            let mut free = [true; MAX_CHAIN_DOF];
            let mut dq = [0.0f32; MAX_CHAIN_DOF];
            for _pass in 0..2 {
                dls_step(&cols[..n], &free[..n], e, lambda2, &mut dq[..n]);
                let mut changed = false;
                for i in 0..n {
                    let v = q[self.dofs[i]];
                    let at_lo = v <= self.lower[i] && dq[i] < 0.0;
                    let at_hi = v >= self.upper[i] && dq[i] > 0.0;
                    if free[i] && (at_lo || at_hi) {
                        free[i] = false;
                        changed = true;
                    }
                }
                if !changed {
                    break;
                }
            }
            let biggest = dq[..n].iter().fold(0.0f32, |m, d| m.max(d.abs()));
            let scale = if biggest > params.max_step {
                params.max_step / biggest
            } else {
                1.0
            };
            for (i, (&k, d)) in self.dofs.iter().zip(&dq).enumerate() {
                q[k] = clamp(q[k] + d * scale, self.lower[i], self.upper[i]);
            }
        }
        Ok(IkSolution {
            error: (target - self.tip(q, None)).length(),
            iterations: params.max_iterations.max(1),
        })
    }
}

/// `v` clamped into `[lo, hi]` where those are finite.
fn clamp(v: f32, lo: f32, hi: f32) -> f32 {
    let v = if lo.is_finite() { v.max(lo) } else { v };
    if hi.is_finite() { v.min(hi) } else { v }
}

/// One damped-least-squares step over the `free` columns: `Δq = Jᵀ(JJᵀ + λ²I)⁻¹e` (the
/// damped matrix is symmetric positive definite for `λ > 0`: Cholesky). A step that cannot be
/// solved is no step.
fn dls_step(cols: &[Vec3], free: &[bool], e: Vec3, lambda2: f32, dq: &mut [f32]) {
    let mut a = nalgebra::Matrix3::<f32>::identity() * lambda2;
    for (c, _) in cols.iter().zip(free).filter(|(_, f)| **f) {
        let v = nalgebra::Vector3::new(c.x, c.y, c.z);
        a += v * v.transpose();
    }
    let y = a
        .cholesky()
        .map(|ch| ch.solve(&nalgebra::Vector3::new(e.x, e.y, e.z)))
        .filter(|y| y.iter().all(|v| v.is_finite()))
        .unwrap_or_else(nalgebra::Vector3::zeros);
    for ((d, c), f) in dq.iter_mut().zip(cols).zip(free) {
        *d = if *f {
            c.x * y[0] + c.y * y[1] + c.z * y[2]
        } else {
            0.0
        };
    }
}
