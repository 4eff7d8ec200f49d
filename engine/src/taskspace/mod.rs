//! The task-space core shared by every adapter (written once, here).
//!
//! A grasp is latched from the fingers' positions when every assigned finger touches the
//! object ([`TaskSpace::latch`]): that fixes the task frame ([`TaskFrame`], paper Fig. 10)
//! and the initial contact points. Every control cycle, the slave's six displacement targets
//! move those contacts rigidly with the object ([`RigidGrasp`]), and a per-finger
//! damped-least-squares IK ([`Chain::solve`]) turns them into joint targets that respect the
//! joint limits and mimic couplings ([`TaskSpace::solve`]).
//!
//! Everything is in the hand's root (palm) frame, metres and radians; joint vectors are the
//! hand's independent DoF in command order ([`HandModel::dof_joints`]).
//!
//! The contact-aware approach that precedes the latch (close, detect contact, soften, hold
//! with a capped squeeze) is here too ([`grasp`]), and the one grasp controller every adapter
//! runs — phases, latch, squeeze offsets ([`controller`]) — with its joint I/O ([`JointIo`]).

mod chain;
pub mod controller;
mod feedback;
mod frame;
pub mod grasp;
mod io;
mod reach;

pub use chain::{Chain, IkParams, IkSolution, MAX_CHAIN_DOF, MAX_CHAIN_JOINTS};

pub use controller::{FingerLayout, Follower, GraspController, GraspPlan, GraspStep};
pub use feedback::Feedback;
use feedback::Tracking;
pub use frame::{
    FingerPoint, RigidGrasp, TaskFrame, advance, displacement_pose, from_frame_pose, to_frame_pose,
};
pub use grasp::{FingerApproach, FingerReading, GraspConfig};
pub use io::JointIo;
use reach::Reach;

use rapier3d::math::{Pose, Rotation, Vec3};

use crate::error::{Error, Result};
use crate::model::HandModel;

/// Which link is a finger's tip, and whether the finger is the thumb.
#[derive(Debug, Clone, PartialEq)]
pub struct FingerSpec {
    /// The finger's name (`thumb`, `index`, …).
    pub name: String,
    /// Its tip link.
    pub tip_link: String,
    /// The contact point in the tip link's frame (m).
    pub tip_offset: Vec3,
    /// Whether this finger is the opposing thumb.
    pub thumb: bool,
    /// Radius (m) of the fingertip sphere whose centre `tip_offset` is, or 0 when the tip point
    /// is not a sphere's centre. With a radius, [`TaskSpace::solve`] lets the tip roll on the
    /// object instead of assuming it is glued to it.
    pub rolling_radius: f32,
}

/// One finger: its spec and kinematic chain.
#[derive(Debug, Clone)]
pub struct Finger {
    /// What the finger is.
    pub spec: FingerSpec,
    /// Its chain from the root.
    pub chain: Chain,
}

/// The fingers of a hand and its DoF count.
#[derive(Debug, Clone)]
pub struct HandChains {
    fingers: Vec<Finger>,
    dofs: usize,
}

impl HandChains {
    /// Builds the chains of `specs` on `model`.
    pub fn new(model: &HandModel, specs: &[FingerSpec]) -> Result<Self> {
        let fingers = specs
            .iter()
            .map(|s| {
                Ok(Finger {
                    spec: s.clone(),
                    chain: Chain::new(model, &s.tip_link, s.tip_offset)?,
                })
            })
            .collect::<Result<Vec<_>>>()?;
        Ok(Self {
            fingers,
            dofs: model.dof_joints().len(),
        })
    }

    /// The fingers, in spec order.
    pub fn fingers(&self) -> &[Finger] {
        &self.fingers
    }

    /// The hand's number of independent DoF.
    pub fn num_dofs(&self) -> usize {
        self.dofs
    }

    /// Index of the finger named `name`.
    pub fn finger_index(&self, name: &str) -> Option<usize> {
        self.fingers.iter().position(|f| f.spec.name == name)
    }

    /// Tip position of finger `finger` for DoF values `q` (root frame, m).
    pub fn tip(&self, finger: usize, q: &[f32]) -> Option<Vec3> {
        self.fingers.get(finger).map(|f| f.chain.tip(q, None))
    }
}

/// A latched grasp: which fingers, the rigid-grasp model of their contacts.
#[derive(Debug, Clone, PartialEq)]
pub struct Grasp {
    /// Indices of the grasping fingers in [`HandChains::fingers`].
    pub fingers: Vec<usize>,
    /// Contacts and task frame.
    pub model: RigidGrasp,
    /// Per grasping finger: its tip link's orientation at the latch and the contact normal
    /// there (root frame, from the object towards the tip).
    rolling: Vec<(Rotation, Vec3)>,
}

/// The task-space core: latch a grasp, then map displacement targets to joint targets.
#[derive(Debug, Clone)]
pub struct TaskSpace {
    chains: HandChains,
    palm_normal: Vec3,
    /// IK settings.
    pub ik: IkParams,
    grasp: Option<Grasp>,
    scratch: Vec<Vec3>,
    /// How far [`Self::step`] has followed the targets.
    reach: Reach,
    /// Joint values before the last [`Self::step`] (restored when it was out of reach).
    q_before: Vec<f32>,
    /// Scratch joint values for a one-DoF trial in [`Self::step`].
    q_trial: Vec<f32>,
    /// The object feedback over the latched grasp ([`Self::correct`]).
    tracking: Tracking,
}

/// Result of [`TaskSpace::solve`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SolveReport {
    /// Largest distance of a fingertip from its target after IK (m).
    pub max_error: f32,
    /// IK iterations summed over the fingers.
    pub iterations: usize,
}

impl TaskSpace {
    /// A core over `chains`; `palm_normal` (root frame) points out of the palm.
    pub fn new(chains: HandChains, palm_normal: Vec3) -> Self {
        Self {
            chains,
            palm_normal,
            ik: IkParams::default(),
            grasp: None,
            scratch: Vec::new(),
            reach: Reach::default(),
            q_before: Vec::new(),
            q_trial: Vec::new(),
            tracking: Tracking::default(),
        }
    }

    /// The hand's finger chains.
    pub fn chains(&self) -> &HandChains {
        &self.chains
    }

    /// The latched grasp, if any.
    pub fn grasp(&self) -> Option<&Grasp> {
        self.grasp.as_ref()
    }

    /// The task frame of the latched grasp, if any.
    pub fn frame(&self) -> Option<&TaskFrame> {
        self.grasp.as_ref().map(|g| g.model.frame())
    }

    /// Latches a grasp by `fingers` (exactly one of them the thumb) at DoF values `q`: the
    /// fingertips there are the initial contacts.
    pub fn latch(&mut self, fingers: &[usize], q: &[f32]) -> Result<&Grasp> {
        let mut thumb = None;
        let mut opposing = Vec::new();
        let mut contacts = Vec::with_capacity(fingers.len());
        for &i in fingers {
            let f = self
                .chains
                .fingers
                .get(i)
                .ok_or_else(|| Error::Invalid(format!("no finger {i}")))?;
            let p = FingerPoint {
                base: f.chain.base(q),
                contact: f.chain.tip(q, None),
            };
            contacts.push(p.contact);
            if f.spec.thumb {
                if thumb.replace(p).is_some() {
                    return Err(Error::Invalid("a grasp has one thumb".into()));
                }
            } else {
                opposing.push(p);
            }
        }
        let thumb =
            thumb.ok_or_else(|| Error::Invalid("a task-space grasp needs the thumb".into()))?;
        let frame = TaskFrame::from_grasp(thumb, &opposing, self.palm_normal)?;
        // The thumb presses along the grasp axis, the others against it.
        let opposite =
            opposing.iter().fold(Vec3::ZERO, |s, f| s + f.contact) / opposing.len() as f32;
        let axis = (thumb.contact - opposite).normalize_or_zero();
        let rolling = fingers
            .iter()
            .map(|&i| {
                let f = &self.chains.fingers[i];
                let n = if f.spec.thumb { axis } else { -axis };
                (f.chain.tip_pose(q).rotation, n)
            })
            .collect();
        self.reach = Reach::default();
        self.tracking = Tracking::default();
        Ok(self.grasp.insert(Grasp {
            fingers: fingers.to_vec(),
            model: RigidGrasp::new(frame, contacts),
            rolling,
        }))
    }

    /// Forgets the grasp (after a release).
    pub fn release(&mut self) {
        self.grasp = None;
        self.reach = Reach::default();
        self.tracking = Tracking::default();
    }

    /// Moves the grasping fingers' DoF in `q` (a warm start, usually the last solution) so
    /// their tips follow the object displaced by `targets` (degrees and millimetres, Dof
    /// order). Errors without a latched grasp or on a `q` of the wrong length.
    pub fn solve(&mut self, targets: &[f32; 6], q: &mut [f32]) -> Result<SolveReport> {
        self.solve_displacement(frame::displacement_pose(targets), q)
    }

    /// The displacement [`Self::step`] has moved the object by so far (task frame).
    pub fn displacement(&self) -> Pose {
        self.reach.moved
    }

    /// [`Self::solve`] for a displacement `d` in the task frame.
    fn solve_displacement(&mut self, d: Pose, q: &mut [f32]) -> Result<SolveReport> {
        let grasp = self
            .grasp
            .as_ref()
            .ok_or_else(|| Error::Invalid("no grasp latched".into()))?;
        if q.len() != self.chains.dofs {
            return Err(Error::Invalid(format!(
                "{} joint values for {} DoF",
                q.len(),
                self.chains.dofs
            )));
        }
        self.scratch.clear();
        self.scratch.resize(grasp.fingers.len(), Vec3::ZERO);
        let d = self.tracking.correction * d;
        grasp.model.contacts_moved(d, &mut self.scratch);
        let object = grasp.model.frame().motion(d).rotation;
        let turned = object.to_scaled_axis();
        let mut report = SolveReport {
            max_error: 0.0,
            iterations: 0,
        };
        for ((&f, &glued), &(orient0, normal)) in
            grasp.fingers.iter().zip(&self.scratch).zip(&grasp.rolling)
        {
            let finger = &self.chains.fingers[f];
            let radius = finger.spec.rolling_radius;
            let rounds = if radius > 0.0 { ROLLING_ROUNDS } else { 1 };
            let mut s = IkSolution {
                error: 0.0,
                iterations: 0,
            };
            for round in 0..rounds {
                let mut target = glued;
                if round > 0 {
                    // The tip rolls on the object: its centre moves by r·(ω_rel × n) relative
                    // to the contact glued to the object (small-angle rotation vectors).
                    let tip_turned =
                        (finger.chain.tip_pose(q).rotation * orient0.inverse()).to_scaled_axis();
                    target += (tip_turned - turned).cross(object * normal) * radius;
                }
                let r = finger.chain.solve(target, q, &self.ik)?;
                s.error = r.error;
                s.iterations += r.iterations;
            }
            report.max_error = report.max_error.max(s.error);
            report.iterations += s.iterations;
        }
        Ok(report)
    }
}

/// IK rounds per rolling finger: glued first, then corrected for rolling twice.
const ROLLING_ROUNDS: usize = 3;

#[cfg(test)]
mod tests;
