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

use engine::clearance::HandShapes;
use engine::taskspace::controller::N;
use engine::taskspace::grasp::GraspConfig;
use engine::taskspace::{
    Feedback, FingerLayout, GraspController, GraspPlan, HandChains, JointIo, TaskFrame, TaskSpace,
    to_frame_pose,
};
use engine::{HandModel, Pose, Rotation, Vec3};
use tasklib::adapter::{Adapter, CycleReport, FramePose, Phase, TaskInput, TaskSupport};
use tasklib::effector::EndEffector;
use tasklib::gesture::FingerMode;

use crate::analysis::{HandAnalysis, fingertip_links, rest_pose};
use crate::error::{Error, Result};
use crate::joint_map::JointMap;
use crate::overrides::Overrides;
use crate::support::{assigned, task_support};
use plan::plan;

/// A finger's joints for the grasp search and the approach.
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

impl FingerCtl {
    /// This finger closing with its first (proximal) closing joint moving `bend` of its
    /// closing range while the others move theirs (1: unchanged; 0: it curls at its distal
    /// joints alone; negative: the proximal joint opens outwards, a claw).
    fn bent(&self, bend: f32) -> FingerCtl {
        let mut bent = self.clone();
        if let Some(j) = self.closing.iter().position(|&c| c != 0.0) {
            bent.close[j] = self.rest[j] + bend * (self.close[j] - self.rest[j]);
        }
        bent
    }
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
    /// narrower than this fits. For a round site, the ball's diameter.
    pub width: f32,
    /// A round site: a ball of diameter `width` at `centre`, the fingertips pressing at its
    /// centre from around it (a tripod of equal fingers); else a box across the grasp axis.
    pub round: bool,
}

impl GraspSite {
    /// The object's pose at this site: its x axis along the grasp axis, its y axis along the
    /// opposing fingertips' spread (when there are several), so a box face is centred under
    /// them.
    pub fn pose(&self) -> Pose {
        let axis = Vec3::from_array(self.axis);
        let towards_axis = Rotation::from_rotation_arc(Vec3::X, axis);
        let spread = Vec3::from_array(self.spread);
        let rotation = if spread.length() < 0.5 {
            towards_axis
        } else {
            Rotation::from_rotation_arc(towards_axis * Vec3::Y, spread) * towards_axis
        };
        Pose::from_parts(Vec3::from_array(self.centre), rotation)
    }
}

/// The adapter for any analysed URDF hand.
#[derive(Debug, Clone)]
pub struct GenericUrdf {
    name: String,
    analysis: HandAnalysis,
    grasp: GraspController,
    io: JointIo,
    rest: Vec<f32>,
    /// The controller's plan per finger mode, where the hand can grasp in it.
    plans: Vec<GraspPlan>,
    support: Vec<TaskSupport>,
    /// The grasp pose search's result per finger mode ([`site::search`]).
    sites: Vec<(FingerMode, Option<site::Found>)>,
    /// The joint-space baseline's glove-to-joint map.
    joint_map: JointMap,
}

impl GenericUrdf {
    /// Analyses `model` (with `overrides`, if any) and builds its adapter with default gains.
    pub fn new(model: &HandModel, overrides: Option<&Overrides>) -> Result<Self> {
        let analysis = crate::analysis::require_fingers(model, overrides)?;
        Self::from_analysis(model, analysis, Self::default_config())
    }

    /// The gains [`GenericUrdf::new`] uses: [`GraspConfig::default`] with twice its hold
    /// stiffness (20 N·m/rad) and its squeeze (0.06 rad, capped by a doubled grip torque of
    /// 0.6 N·m to 0.03 rad), and 2.5 × its joint damping (0.05 N·m·s/rad). Corpus hands
    /// standing as their URDF has them (fingers up) carry the box by friction alone: the
    /// Schunk SVH's short, mimic-coupled fingers need the doubled grip to keep it, and the
    /// Allegro's heavier fingers need the damping (a +Y rotation leaked ~0.7° into the other
    /// axes below 0.04; 0.1 loses most grasps). The stiffer hold makes the fingertips track
    /// their task-space targets under the grip's load at the same grip torque: at 10 N·m/rad
    /// the object lagged the command or turned aside (`check-urdf --verify`, strokes
    /// verified: the right Allegro 13, at 20 16; the left 14 both). A stiffer hold squeezes
    /// fewer radians under the same cap: at 40 (0.015 rad) the DLR/HIT Hand II model's
    /// fingers, touching by lag, ended short of its box and let it fall. The grasp runs closed
    /// loop on the object where it is measured, with [`generic_feedback`]'s thresholds.
    pub fn default_config() -> GraspConfig {
        GraspConfig {
            hold_stiffness: 20.0,
            hold_squeeze: 0.06,
            max_grip_torque: 0.6,
            damping: 0.05,
            feedback: generic_feedback(),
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
        let mut support = task_support(&analysis.fingers);
        let radii: Vec<f32> = analysis.fingers.iter().map(|f| f.tip_radius).collect();
        let shapes = HandShapes::new(model);
        let tips: Vec<Vec<usize>> = analysis
            .fingers
            .iter()
            .map(|f| {
                model
                    .link_index(&f.tip_link)
                    .map_or_else(Vec::new, |l| fingertip_links(model, l))
            })
            .collect();
        let links: Vec<Vec<usize>> = analysis
            .fingers
            .iter()
            .map(|f| f.links.iter().filter_map(|l| model.link_index(l)).collect())
            .collect();
        let clearance = site::Clearance {
            model,
            shapes: &shapes,
            tips: &tips,
            links: &links,
        };
        let sites: Vec<(FingerMode, Option<site::Found>)> = FingerMode::ALL
            .into_iter()
            .map(|mode| {
                let found = assigned(&analysis.fingers, mode).and_then(|set| {
                    let boxed = site::search(&chains, &fingers, &radii, &set, &rest, &clearance);
                    // Where no box is held by the fingertips alone, a ball pressed from around
                    // may be (three equal fingers at 120° cannot press square on a box).
                    match boxed {
                        Some(f) if f.touch == site::Touch::Fingertips => Some(f),
                        other => round::search(&chains, &fingers, &radii, &set, &rest, &clearance)
                            .or(other),
                    }
                });
                (mode, found)
            })
            .collect();
        for (mode, found) in &sites {
            match found {
                None => refuse_unplaced(&mut support, &analysis, *mode),
                Some(f) if f.touch == site::Touch::Fingers => {
                    refuse_inner_grasp(&mut support, *mode);
                }
                Some(_) => {}
            }
        }
        note_locked(&mut support, &analysis, model);
        let plans = FingerMode::ALL
            .into_iter()
            .filter_map(|mode| {
                let set = assigned(&analysis.fingers, mode)?;
                let found = sites
                    .iter()
                    .find(|(m, _)| *m == mode)
                    .and_then(|(_, f)| f.as_ref());
                Some(plan(mode, &set, &fingers, found, &rest))
            })
            .collect();
        let layout = fingers
            .iter()
            .map(|f| FingerLayout {
                dofs: f.dofs.clone(),
                closing: f.closing,
                links: f.links.clone(),
            })
            .collect();
        let space = TaskSpace::new(chains, Vec3::from_array(analysis.palm_normal));
        Ok(Self {
            joint_map: JointMap::new(model, &analysis.fingers, &rest),
            sites,
            plans,
            name: model.name.clone(),
            analysis,
            grasp: GraspController::new(space, layout, config),
            io: JointIo::new(model),
            rest,
            support,
        })
    }

    /// The hand analysis the adapter works from.
    pub fn analysis(&self) -> &HandAnalysis {
        &self.analysis
    }

    /// The gains in use.
    pub fn config(&self) -> &GraspConfig {
        &self.grasp.config
    }

    /// The task frame of the current grasp (root frame), once latched.
    pub fn task_frame(&self) -> Option<TaskFrame> {
        self.grasp.frame()
    }

    /// Whether the last displacement target was out of the grasp's reach.
    pub fn saturated(&self) -> bool {
        self.grasp.saturated()
    }

    /// The current phase.
    pub fn phase(&self) -> Phase {
        self.grasp.phase()
    }

    /// The task-space core (finger chains, IK settings).
    pub fn task_space(&self) -> &TaskSpace {
        self.grasp.space()
    }

    /// Where an object for a `mode` grasp should sit so the assigned fingers close on it: the
    /// pose the grasp search found (`site.rs`), where the thumb's and the opposing fingertips'
    /// pads press straight at each other; `width` is the gap between the tip surfaces there.
    /// `None` when the hand cannot grasp in `mode` or no such pose exists.
    pub fn grasp_site(&self, mode: FingerMode) -> Option<GraspSite> {
        self.sites
            .iter()
            .find(|(m, _)| *m == mode)
            .and_then(|(_, f)| f.as_ref())
            .map(|f| f.site)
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

    fn send_rest(&mut self, effector: &mut dyn EndEffector) -> tasklib::Result<()> {
        let cfg = *self.config();
        let stiffness = vec![cfg.free_stiffness; self.rest.len()];
        self.io.send(
            &self.rest,
            &stiffness,
            cfg.damping,
            cfg.free_stiffness,
            effector,
        )
    }
}

/// Refuses the `mode` grasp and its manipulations where the grasp search found no object
/// placement for them (a task the analysis allowed: the fingers are there, but do not meet).
fn refuse_unplaced(support: &mut [TaskSupport], analysis: &HandAnalysis, mode: FingerMode) {
    let Some(set) = assigned(&analysis.fingers, mode) else {
        return;
    };
    let names: Vec<String> = set
        .iter()
        .filter_map(|&i| analysis.fingers.get(i))
        .map(|f| format!("`{}`", f.name))
        .collect();
    let reason = format!(
        "the grasp search found no pose where the {} fingers {} press at each other across an \
         object (at least {:.0} % of a finger's length wide) as they close, each of them \
         reaching it before the end of its range, with the palm and every other phalanx clear \
         of it",
        mode.fingers(),
        names.join(", "),
        site::MIN_GAP_SHARE * 100.0
    );
    refuse(support, mode, true, &reason);
}

/// Adds to every refusal of a mode whose fingers' chains hold locked joints (`lower ==
/// upper`, simulated as fixed) which joints those are: a finger whose flexion joints are
/// locked closes on nothing and moves nothing, whatever the first reason found.
fn note_locked(support: &mut [TaskSupport], analysis: &HandAnalysis, model: &HandModel) {
    const SHOWN: usize = 6;
    for mode in FingerMode::ALL {
        let Some(set) = assigned(&analysis.fingers, mode) else {
            continue;
        };
        let fingers: Vec<&crate::FingerAnalysis> = set
            .iter()
            .filter_map(|&i| analysis.fingers.get(i))
            .collect();
        let locked = locked_joints(model, &fingers);
        if locked.is_empty() {
            continue;
        }
        let mut list: Vec<String> = locked
            .iter()
            .take(SHOWN)
            .map(|j| format!("`{j}`"))
            .collect();
        if locked.len() > SHOWN {
            list.push(format!("{} more", locked.len() - SHOWN));
        }
        let note = format!(
            "; {} of these fingers' joints are locked (lower = upper, held fixed): {}",
            locked.len(),
            list.join(", ")
        );
        for s in support.iter_mut() {
            let of_mode = match s.task {
                tasklib::Gesture::Grasp(k) => k.mode() == Some(mode),
                tasklib::Gesture::Manipulate { mode: m, .. } => m == mode,
                _ => false,
            };
            if let (true, Some(reason)) = (of_mode, s.refusal.as_mut()) {
                reason.push_str(&note);
            }
        }
    }
}

/// The locked joints (`lower == upper`) whose child link belongs to one of `fingers`, in the
/// model's order.
fn locked_joints<'a>(model: &'a HandModel, fingers: &[&crate::FingerAnalysis]) -> Vec<&'a str> {
    model
        .joints
        .iter()
        .filter(|j| j.locked)
        .filter(|j| {
            model
                .links
                .get(j.child)
                .is_some_and(|child| fingers.iter().any(|f| f.links.contains(&child.name)))
        })
        .map(|j| j.name.as_str())
        .collect()
}

/// Refuses the `mode` manipulations where the grasp search found only grasps that hold the
/// object against inner phalanges: the fingertips cannot move it from there.
fn refuse_inner_grasp(support: &mut [TaskSupport], mode: FingerMode) {
    let reason = format!(
        "the grasp search found no {}-finger pose where only the fingertips touch the object (it \
         rests against inner phalanges too): the fingertips cannot move it in task space",
        mode.fingers()
    );
    refuse(support, mode, false, &reason);
}

/// Refuses the still supported `mode` manipulations, and its grasp if `grasp`, with `reason`.
fn refuse(support: &mut [TaskSupport], mode: FingerMode, grasp: bool, reason: &str) {
    for s in support.iter_mut().filter(|s| s.refusal.is_none()) {
        let of_mode = match s.task {
            tasklib::Gesture::Grasp(k) => grasp && k.mode() == Some(mode),
            tasklib::Gesture::Manipulate { mode: m, .. } => m == mode,
            _ => false,
        };
        if of_mode {
            s.refusal = Some(reason.to_string());
        }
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
        let (now, dt) = self.io.begin(effector, &self.support, input.state)?;
        let Some(mode) = input.state.grasp_mode() else {
            if self.grasp.let_go(&self.plans, &self.io, now) {
                return self.send_grasp(Phase::Release, effector);
            }
            self.send_rest(effector)?;
            return Ok(CycleReport::new(Phase::Idle));
        };
        let Some(i) = self.plans.iter().position(|p| p.mode == mode) else {
            return Err(tasklib::Error::Unsupported {
                task: input.state.label(),
                reason: format!("{} has no {mode}-finger grasp", self.name),
            });
        };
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

    fn grasp_site(&self, mode: FingerMode) -> Option<tasklib::adapter::GraspSite> {
        GenericUrdf::grasp_site(self, mode).map(|s| tasklib::adapter::GraspSite {
            pose: to_frame_pose(s.pose()),
            round: s.round,
            // The grasp search sized the object: its faces are where the fingertip pads meet it.
            width: s.width,
        })
    }

    fn open_pose(&self) -> Option<Vec<f32>> {
        Some(self.rest.clone())
    }

    fn joint_cycle(
        &mut self,
        angles: &[f32; tasklib::adapter::GLOVE_ANGLES],
        effector: &mut dyn EndEffector,
    ) -> tasklib::Result<CycleReport> {
        if self.joint_map.is_empty() {
            return Err(tasklib::Error::NoJointSpace {
                adapter: self.name.clone(),
                reason: "none of its fingers' joints takes a glove joint".into(),
            });
        }
        self.io.read(effector)?;
        self.io.mark_time(effector.time());
        self.grasp.release();
        let q = self.joint_map.targets(angles, &self.rest);
        let cfg = *self.config();
        let stiffness = vec![cfg.free_stiffness; q.len()];
        self.io
            .send(&q, &stiffness, cfg.damping, cfg.free_stiffness, effector)?;
        Ok(CycleReport::new(Phase::JointSpace))
    }

    fn reset(&mut self) {
        self.grasp.release();
        self.io.forget_time();
    }
}

mod plan;
mod round;
mod site;

#[cfg(test)]
mod tests;

/// The object feedback of [`GenericUrdf::default_config`]: [`Feedback::default`] (3 mm / 4°
/// of correction at most) corrected at 6 per second, and an object counted as not following
/// only when it is 2 mm or 2° off its target for 0.3 s. A URDF hand's softer servo lets the
/// object trail the fingertips by more than the built-in hand's 0.5 mm / 0.5° during a stroke:
/// at those thresholds the feedback held strokes back until they were cut short as the
/// workspace's edge. Measured with `check-urdf --verify` on the 17 corpus URDFs (tasks
/// verified of 138 declared): open loop 104, [`Feedback::default`] 108, these 134; a session of
/// every DoF out and back, twice with a re-grasp (Allegro right and left in 2- and 3-finger
/// mode, D'Claw in 3): open loop 87 of 132 steps, these 129.
pub fn generic_feedback() -> Feedback {
    Feedback {
        rate: 6.0,
        follow_shift: 0.002,
        follow_turn: 2f32.to_radians(),
        accept_after: 0.3,
        ..Feedback::default()
    }
}
