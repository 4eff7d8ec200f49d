//! The grasp controller every adapter runs (paper Sec. III-A, then task-space manipulation):
//! preshape the assigned fingers, close them at low stiffness until each touches
//! ([`FingerApproach`]), hold with a capped squeeze, latch the task frame once the hold
//! settles, then move the fingertips with the slave's displacement targets through the
//! task-space core ([`TaskSpace::step`]) — the latched squeeze offsets kept on top.
//!
//! An adapter supplies the hand's finger layout ([`FingerLayout`]) once and a [`GraspPlan`]
//! per finger mode (which fingers, their preshape and closing poses, where every other joint
//! stays, which fingers follow another); the controller owns the phases and the latch.

use tasklib::adapter::{Phase, TaskInput};
use tasklib::effector::{EndEffector, JointState, LinkContact};
use tasklib::gesture::{Dof, FingerMode};
use tasklib::state::SlaveState;

use super::grasp::{FingerApproach, FingerReading, GraspConfig};
use super::io::JointIo;
use super::{MAX_CHAIN_DOF, TaskFrame, TaskSpace};

/// Joints per finger in the controller (shorter fingers are padded with non-closing joints).
pub const N: usize = MAX_CHAIN_DOF;

/// A finger's joints and links.
#[derive(Debug, Clone, PartialEq)]
pub struct FingerLayout {
    /// Model DoF indices of its joints, base first (at most [`N`]).
    pub dofs: Vec<usize>,
    /// Closing direction per joint (see [`FingerReading::closing`]); 0 beyond `dofs`.
    pub closing: [f32; N],
    /// The links whose contact readouts count as this finger's.
    pub links: Vec<String>,
}

/// A finger that copies a leader's closing joints instead of closing on its own (the DLR/HIT
/// Hand II's ring and little fingers in a 5-finger grasp).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Follower {
    /// The following finger (index into the layout).
    pub finger: usize,
    /// The assigned finger it follows (index into the layout).
    pub leader: usize,
}

/// How one finger mode grasps: the adapter's plan for it.
#[derive(Debug, Clone, PartialEq)]
pub struct GraspPlan {
    /// The mode.
    pub mode: FingerMode,
    /// The assigned fingers (indices into the layout), the thumb among them.
    pub fingers: Vec<usize>,
    /// Per assigned finger: its pose before closing.
    pub preshape: Vec<[f32; N]>,
    /// Per assigned finger: where closing heads (beyond the expected contact).
    pub close: Vec<[f32; N]>,
    /// Targets of every model DoF not assigned (free stiffness).
    pub base: Vec<f32>,
    /// Fingers that follow an assigned one (soft, at contact stiffness).
    pub followers: Vec<Follower>,
    /// The first this many of `fingers` must touch the object before the hold starts; each
    /// one after them may instead close past it to its closed pose without touching
    /// ([`FingerApproach::Missed`]: a five-finger hand whose little finger lies beyond the
    /// object's edge) and is then left out of the grasp, back at its preshape. All of
    /// `fingers` is the strict rule.
    pub must_touch: usize,
}

/// The grasp in progress.
#[derive(Debug, Clone)]
struct Active {
    mode: FingerMode,
    phase: Phase,
    since: f64,
    approach: Vec<FingerApproach<N>>,
    /// Per assigned finger: closed past the object, left out of the hold and the task frame.
    left_out: Vec<bool>,
    hold: Vec<[f32; N]>,
    held_since: Option<f64>,
    /// Joint-space squeeze `hold target − measured` at the latch, per model DoF.
    offset: Vec<f32>,
    /// IK warm start / last solution, per model DoF.
    q_ik: Vec<f32>,
    saturated: bool,
    /// The last cycle held the displacement back: the object did not follow.
    held_back: bool,
    latched: bool,
    /// The object's measured pose at the latch (root frame), where the effector measures it.
    object_at_latch: Option<rapier3d::math::Pose>,
}

/// What one controller cycle commands and reports.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GraspStep {
    /// The phase after the cycle.
    pub phase: Phase,
    /// Fingers assigned to the grasp.
    pub assigned: u8,
    /// Assigned fingers in contact: the detector's verdict while closing, the live contact
    /// readout once holding (so a lost object shows).
    pub in_contact: u8,
    /// Largest fingertip target the IK missed this cycle (m; 0 before the latch).
    pub ik_error: f32,
    /// Whether the displacement target was beyond the grasp's reach this cycle
    /// ([`GraspController::saturated`]).
    pub saturated: bool,
    /// Whether the controller held the displacement back this cycle because the measured
    /// object did not follow the fingertips ([`TaskSpace::held_back`]).
    pub held_back: bool,
}

impl GraspStep {
    /// The step as the adapter reports it to the slave.
    pub const fn report(&self) -> tasklib::adapter::CycleReport {
        tasklib::adapter::CycleReport {
            phase: self.phase,
            assigned: self.assigned,
            in_contact: self.in_contact,
            ik_error_mm: self.ik_error * 1e3,
            at_workspace_limit: self.saturated,
            object_held_back: self.held_back,
        }
    }
}

/// How long a releasing finger opens off the object before it goes to its preshape (s).
const BACK_OFF_TIME: f64 = 0.15;
/// How far it opens along its closing joints meanwhile (rad).
const BACK_OFF: f32 = 0.25;

/// The shared grasp controller (see the module docs).
#[derive(Debug, Clone)]
pub struct GraspController {
    /// Gains and thresholds.
    pub config: GraspConfig,
    space: TaskSpace,
    layout: Vec<FingerLayout>,
    active: Option<Active>,
    targets: Vec<f32>,
    stiffness: Vec<f32>,
    ik_error: f32,
}

impl GraspController {
    /// A controller over `space` whose fingers (in `space`'s chain order) are `layout`.
    pub fn new(space: TaskSpace, layout: Vec<FingerLayout>, config: GraspConfig) -> Self {
        let n = space.chains().num_dofs();
        Self {
            config,
            space,
            layout,
            active: None,
            targets: vec![0.0; n],
            stiffness: vec![0.0; n],
            ik_error: 0.0,
        }
    }

    /// The task-space core (finger chains, IK settings).
    pub fn space(&self) -> &TaskSpace {
        &self.space
    }

    /// The finger layout.
    pub fn layout(&self) -> &[FingerLayout] {
        &self.layout
    }

    /// The task frame of the latched grasp, if any.
    pub fn frame(&self) -> Option<TaskFrame> {
        self.space.frame().copied()
    }

    /// The phase of the grasp in progress ([`Phase::Idle`] without one).
    pub fn phase(&self) -> Phase {
        self.active.as_ref().map_or(Phase::Idle, |a| a.phase)
    }

    /// The mode of the grasp in progress.
    pub fn mode(&self) -> Option<FingerMode> {
        self.active.as_ref().map(|a| a.mode)
    }

    /// Whether the last displacement target was out of the grasp's reach (the fingers hold
    /// the last reachable pose).
    pub fn saturated(&self) -> bool {
        self.active.as_ref().is_some_and(|a| a.saturated)
    }

    /// Forgets the grasp (task frame, contacts, latched poses) at once.
    pub fn release(&mut self) {
        self.active = None;
        self.space.release();
    }

    /// One cycle of letting go at time `now`, when the slave no longer asks for a grasp: a
    /// grasp that closed on the object first backs its fingers off to its plan's preshape
    /// (`plans` holds one per mode; along their approach, away from the object) for up to
    /// [`GraspConfig::preshape_timeout`], then is forgotten. Fills [`Self::targets`] and
    /// returns `true` while backing off; `false` when there is nothing to let go of (the
    /// caller sends the hand's rest pose).
    pub fn let_go(&mut self, plans: &[GraspPlan], io: &JointIo, now: f64) -> bool {
        let Some(a) = self.active.as_mut() else {
            return false;
        };
        let Some(plan) = plans.iter().find(|p| p.mode == a.mode) else {
            self.release();
            return false;
        };
        if matches!(a.phase, Phase::Preshape) {
            self.release();
            return false;
        }
        if a.phase != Phase::Release {
            self.space.release();
            a.phase = Phase::Release;
            a.since = now;
            a.latched = false;
            // Where each finger lets go from: it first opens from here, off the object.
            let q = io.positions();
            for (i, &f) in plan.fingers.iter().enumerate() {
                for (j, &k) in self.layout[f].dofs.iter().enumerate().take(N) {
                    a.hold[i][j] = q[k];
                }
            }
        }
        let cfg = self.config;
        let backed_off = plan.fingers.iter().enumerate().all(|(i, &f)| {
            self.layout[f]
                .dofs
                .iter()
                .enumerate()
                .take(N)
                .all(|(j, &k)| {
                    (io.positions()[k] - plan.preshape[i][j]).abs() <= cfg.preshape_tolerance
                })
        });
        // Off the object first — each finger opening along its own closing direction — and
        // only then to the preshape, so no fingertip drags the object across its tray.
        let opening = now - a.since < BACK_OFF_TIME;
        if (backed_off && !opening) || now - a.since >= cfg.preshape_timeout.max(BACK_OFF_TIME) {
            self.release();
            return false;
        }
        let poses: Vec<([f32; N], f32)> = plan
            .preshape
            .iter()
            .enumerate()
            .map(|(i, p)| {
                let pose = if opening {
                    let closing = &self.layout[plan.fingers[i]].closing;
                    std::array::from_fn(|j| a.hold[i][j] - closing[j] * BACK_OFF)
                } else {
                    *p
                };
                (pose, cfg.free_stiffness)
            })
            .collect();
        self.write(plan, &poses);
        true
    }

    /// Sends the last cycle's targets and stiffness through `io` (with the configured damping;
    /// the free stiffness for any DoF it does not set).
    pub fn send(&self, io: &mut JointIo, effector: &mut dyn EndEffector) -> tasklib::Result<()> {
        let cfg = self.config;
        io.send(
            &self.targets,
            &self.stiffness,
            cfg.damping,
            cfg.free_stiffness,
            effector,
        )
    }

    /// The per-DoF targets of the last cycle.
    pub fn targets(&self) -> &[f32] {
        &self.targets
    }

    /// The per-DoF stiffness of the last cycle.
    pub fn stiffness(&self) -> &[f32] {
        &self.stiffness
    }

    /// What finger `f` senses this cycle: its joints' state and its links' contact readouts.
    pub fn reading(&self, f: usize, io: &JointIo, contacts: &[LinkContact]) -> FingerReading<N> {
        let layout = &self.layout[f];
        let (mut touching, mut force) = (false, 0.0f32);
        for c in contacts.iter().filter(|c| layout.links.contains(&c.link)) {
            touching |= c.in_contact;
            force = force.max(c.normal_force);
        }
        let mut joints = [JointState::default(); N];
        for (s, &k) in joints.iter_mut().zip(&layout.dofs) {
            *s = io.state(k);
        }
        FingerReading {
            joints,
            closing: layout.closing,
            link_force: force,
            link_contact: touching,
        }
    }

    fn start(&mut self, plan: &GraspPlan, now: f64) {
        self.space.release();
        let n = self.targets.len();
        self.active = Some(Active {
            mode: plan.mode,
            phase: Phase::Preshape,
            since: now,
            approach: plan
                .preshape
                .iter()
                .map(|p| FingerApproach::start(*p))
                .collect(),
            left_out: vec![false; plan.fingers.len()],
            hold: plan.preshape.clone(),
            held_since: None,
            offset: vec![0.0; n],
            q_ik: vec![0.0; n],
            saturated: false,
            held_back: false,
            latched: false,
            object_at_latch: None,
        });
    }

    /// One cycle of `plan`'s grasp for the slave's `input` at time `now` (`dt` since the last
    /// cycle): fills the per-DoF [`Self::targets`] and [`Self::stiffness`] to send. In a
    /// manipulation the object follows the input's six displacement targets; otherwise the
    /// grasp holds. A plan for another mode than the grasp in progress starts a new grasp.
    pub fn cycle(
        &mut self,
        plan: &GraspPlan,
        input: &TaskInput,
        io: &JointIo,
        contacts: &[LinkContact],
        now: f64,
        dt: f32,
    ) -> tasklib::Result<GraspStep> {
        let manipulating = matches!(input.state, SlaveState::Manipulate { .. });
        let displacement = &input.targets;
        if self.active.as_ref().is_none_or(|a| a.mode != plan.mode) {
            self.start(plan, now);
        }
        let cfg = self.config;
        self.ik_error = 0.0;
        let readings: Vec<FingerReading<N>> = plan
            .fingers
            .iter()
            .map(|&f| self.reading(f, io, contacts))
            .collect();
        let Some(mut a) = self.active.take() else {
            return Err(tasklib::Error::NoGraspInProgress);
        };
        let width = |f: usize| self.layout[f].dofs.len().min(N);
        if a.phase == Phase::Preshape {
            let done = plan.fingers.iter().enumerate().all(|(i, &f)| {
                (0..width(f)).all(|j| {
                    (readings[i].joints[j].position - plan.preshape[i][j]).abs()
                        <= cfg.preshape_tolerance
                })
            });
            if done || now - a.since >= cfg.preshape_timeout {
                a.phase = Phase::Approach;
                a.since = now;
            }
        }
        let mut poses: Vec<([f32; N], f32)> = plan
            .preshape
            .iter()
            .map(|p| (*p, cfg.free_stiffness))
            .collect();
        if a.phase == Phase::Approach {
            for (i, pose) in poses.iter_mut().enumerate() {
                *pose = a.approach[i].update(&readings[i], &plan.close[i], dt, &cfg);
            }
            let ready = a
                .approach
                .iter()
                .enumerate()
                .all(|(i, f)| f.is_touching() || (i >= plan.must_touch && f.is_missed()));
            if ready {
                for (i, f) in a.approach.iter().enumerate() {
                    a.left_out[i] = !f.is_touching();
                }
                for (i, &f) in plan.fingers.iter().enumerate() {
                    if let Some(h) = a.approach[i].hold_targets(&self.layout[f].closing, &cfg) {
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
                let q = io.positions();
                let grasping: Vec<usize> = plan
                    .fingers
                    .iter()
                    .zip(&a.left_out)
                    .filter(|(_, out)| !**out)
                    .map(|(&f, _)| f)
                    .collect();
                self.space
                    .latch(&grasping, q)
                    .map_err(|e| tasklib::Error::Effector(e.to_string()))?;
                a.q_ik.copy_from_slice(q);
                a.offset.fill(0.0);
                for (i, &f) in plan.fingers.iter().enumerate() {
                    for (j, &k) in self.layout[f].dofs.iter().enumerate().take(N) {
                        a.offset[k] = a.hold[i][j] - q[k];
                    }
                }
                a.latched = true;
                a.object_at_latch = io.object();
            }
            if a.latched {
                // Where the object is measured, the fingertips are aimed so it ends on target
                // (while every assigned finger still touches it).
                let measured = match (a.object_at_latch, io.object(), self.space.frame()) {
                    (Some(at), Some(now_at), Some(frame))
                        if readings
                            .iter()
                            .zip(&a.left_out)
                            .all(|(r, out)| *out || r.link_contact)
                            && !a.saturated =>
                    {
                        let f = frame.pose();
                        Some(f.inverse() * now_at * at.inverse() * f)
                    }
                    _ => None,
                };
                let free = [Dof::XR, Dof::YR, Dof::ZR].map(|d| !a.mode.allows(d));
                self.space.correct(measured, free, &cfg.feedback, dt);
                // Outside the grasp's workspace the fingers stay at the last reachable pose.
                let (r, saturated) = self
                    .space
                    .step(
                        displacement,
                        cfg.max_task_speed * dt,
                        cfg.ik_tolerance,
                        &mut a.q_ik,
                    )
                    .map_err(|e| tasklib::Error::Effector(e.to_string()))?;
                a.saturated = saturated;
                a.held_back = self.space.held_back();
                self.ik_error = r.max_error;
                for (i, &f) in plan.fingers.iter().enumerate() {
                    if a.left_out[i] {
                        continue;
                    }
                    for (j, &k) in self.layout[f].dofs.iter().enumerate().take(N) {
                        poses[i].0[j] = a.q_ik[k] + a.offset[k];
                    }
                }
            }
            a.phase = if manipulating {
                Phase::Manipulate
            } else {
                Phase::Hold
            };
        }
        self.write(plan, &poses);
        let approaching = matches!(a.phase, Phase::Preshape | Phase::Approach);
        let in_contact = a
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
        let step = GraspStep {
            phase: a.phase,
            assigned: plan.fingers.len() as u8,
            in_contact: in_contact as u8,
            ik_error: self.ik_error,
            saturated: a.saturated,
            held_back: a.held_back,
        };
        self.active = Some(a);
        Ok(step)
    }

    /// Writes the base targets, the assigned fingers' poses (the first assigned finger last,
    /// so a DoF it shares with another is its own) and the followers'.
    fn write(&mut self, plan: &GraspPlan, poses: &[([f32; N], f32)]) {
        let cfg = self.config;
        self.targets.copy_from_slice(&plan.base);
        self.stiffness.fill(cfg.free_stiffness);
        for (i, &f) in plan.fingers.iter().enumerate().rev() {
            for (&k, &p) in self.layout[f].dofs.iter().zip(&poses[i].0) {
                self.targets[k] = p;
                self.stiffness[k] = poses[i].1;
            }
        }
        for fo in &plan.followers {
            let (Some(leader), Some(follower)) =
                (self.layout.get(fo.leader), self.layout.get(fo.finger))
            else {
                continue;
            };
            for (j, &k) in follower.dofs.iter().enumerate() {
                if leader.closing.get(j).is_some_and(|c| *c != 0.0)
                    && let Some(&lk) = leader.dofs.get(j)
                {
                    self.targets[k] = self.targets[lk];
                }
                // Soft: followers must not push the object if they brush it.
                self.stiffness[k] = cfg.contact_stiffness;
            }
        }
    }
}
