//! [`Workcell`]: the slave side, assembled once — the hand (simulated or real) behind the
//! limit wrapper, its adapter, the object on its tray, gravity, the control period and the
//! object tracker.

use std::path::PathBuf;

use engine::taskspace::{TaskFrame, from_frame_pose};
use engine::{HandModel, ObjectId, Pose, Sim};
use tasklib::adapter::{Adapter, CycleReport, Phase, TaskInput};
use tasklib::effector::{EffectorHealth, EndEffector, LimitedEffector};
use tasklib::gesture::FingerMode;

use crate::control::{Control, Ramp};
use crate::error::{Error, Result};
use crate::object::ObjectKind;
use crate::recovery::{APPROACH_CYCLES, Action, Recovery};
use crate::scene::{Placed, SetDown, observe};
use crate::support::{DROP_SPEED, PLACE_SPEED, RISE_SPEED};
use crate::tracker::ObjectStatus;

/// The slave's control period (s): the adapter runs at 100 Hz.
pub const CONTROL_PERIOD: f64 = 0.01;
/// How close (m) the tray must be to where it sets the object down to have arrived.
const ARRIVED: f32 = 5e-4;
/// How close (rad) the tray's turn must be to the set-down's to be lined up beneath the
/// object: well above what an `f32` quaternion's angle resolves near zero (~1e-3).
const LINED_UP: f32 = 0.01;
/// Longest a release waits for the tray to come up under the object (cycles): time for it to
/// rise [`crate::support::DROP`] at [`PLACE_SPEED`] and more.
pub const PLACE_CYCLES: u32 = 60;

/// Whether objects weigh.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, clap::ValueEnum, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Gravity {
    /// Objects weigh and rest on the tray between grasps (the pistol-grip tool in its
    /// cradle).
    #[default]
    On,
    /// The same as `on` (kept for scripts: objects used to weigh from the first hold on).
    OnGrasp,
    /// Along −y, across the fingers (the benchmarks' hardest case); the tray tilts with it.
    Sideways,
    /// Zero gravity throughout.
    Off,
}

/// What a workcell is made of.
#[derive(Debug, Clone, PartialEq)]
pub struct WorkcellConfig {
    /// The hand: `builtin:dlr_hit_hand` or a URDF path.
    pub hand: String,
    /// TOML overrides for the generic adapter.
    pub hand_toml: Option<PathBuf>,
    /// The object.
    pub object: ObjectKind,
    /// The grasp the object is placed for.
    pub mode: FingerMode,
    /// Whether objects weigh.
    pub gravity: Gravity,
    /// Physics step (s); the control period must be a whole number of them.
    pub physics_dt: f32,
    /// Whether a latched grasp closes its loop on the simulated object's measured pose
    /// ([`engine::taskspace::Feedback`]), or runs open loop as the paper's hand did (a real
    /// hand runs open loop unless its driver measures the object).
    pub object_feedback: bool,
    /// Soft-finger contacts of a simulated hand: each fingertip contact resists spin about
    /// its normal with up to this length (m) times its normal force
    /// ([`engine::HandOptions::torsional_friction`]; 0, the default, is point contacts).
    pub torsional_friction: f32,
    /// What the slave executes at the start: tasks, or the glove's joint angles
    /// ([`Workcell::set_control`] switches at run time).
    pub control: Control,
}

impl Default for WorkcellConfig {
    fn default() -> Self {
        Self {
            hand: engine::builtin::DEFAULT_HAND.into(),
            hand_toml: None,
            object: ObjectKind::Auto,
            mode: FingerMode::Three,
            gravity: Gravity::On,
            physics_dt: 0.001,
            object_feedback: true,
            torsional_friction: engine::hand::TORSIONAL_FRICTION,
            control: Control::Task,
        }
    }
}

/// Where the joint commands go.
enum Hand {
    /// The engine's simulation, with the object.
    Sim {
        hand: Box<LimitedEffector<Sim>>,
        object: Option<Box<Placed>>,
        /// Simulated time of the simulations this one replaced (s).
        offset: f64,
    },
    /// A real hand's driver.
    Real(Box<LimitedEffector<Box<dyn EndEffector>>>),
}

/// The slave side: one [`Workcell::cycle`] per control period (see the crate docs).
pub struct Workcell {
    config: WorkcellConfig,
    model: HandModel,
    adapter: Box<dyn Adapter>,
    hand: Hand,
    steps: usize,
    grasping: bool,
    /// A re-grasp of an object lost mid-grasp, if one is under way.
    recovery: Recovery,
    /// Cycles the current grasp has spent in its approach.
    approaching: u32,
    /// The last grasping input, held while a release sets the object down.
    held_input: Option<TaskInput>,
    /// Cycles spent setting the object down (0: not setting down).
    placing: u32,
    last: Option<CycleReport>,
    error: Option<String>,
    errors: u64,
    cycles: u64,
    /// Cycles whose adapter report said the target lay beyond the grasp's workspace.
    limited: u64,
    /// Cycles whose adapter report said the object did not follow and was held back.
    held_back: u64,
    /// What the slave executes now.
    control: Control,
    /// The rate limit on joint targets after a switch of control.
    ramp: Ramp,
    /// Cycles the hand has touched the object with the glove closed, in joint space.
    joint_touch: u32,
    /// The tightest index flexion of the joint-space grasp in progress (rad).
    joint_peak: f32,
    /// Whether the glove has opened below the grip since the last joint-space grasp.
    joint_armed: bool,
}

impl std::fmt::Debug for Workcell {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Workcell")
            .field("hand", &self.config.hand)
            .field("adapter", &self.adapter.name())
            .field("object", &self.config.object)
            .field("cycles", &self.cycles)
            .finish_non_exhaustive()
    }
}

impl Workcell {
    /// One control cycle of `input`: re-places a lost object when a grasp begins, lets the
    /// adapter command the hand, moves the tray (down while the grasp holds, up otherwise),
    /// advances the simulation one [`CONTROL_PERIOD`] and measures the object. An adapter error
    /// (an unsupported task, a lost hand) is returned and kept for [`Self::error`]; the hand
    /// then holds its last commands.
    pub fn cycle(&mut self, input: &TaskInput) -> Result<CycleReport> {
        self.expect_control(Control::Task)?;
        let grasping = input.state.is_grasping();
        // A grasp in another mode is placed for as it begins, or as soon as it is commanded
        // without a hold to keep (straight from another mode's grasp).
        let begun = grasping && !self.grasping;
        let moved = match input.state.grasp_mode() {
            Some(mode) if begun || !self.holds() => self.place_for(mode)?,
            _ => false,
        };
        if begun && !moved {
            self.replace_if_lost()?;
        }
        self.grasping = grasping;
        self.cycles += 1;
        let wanted = match self
            .recovery
            .step(input, self.last.map(|r| r.phase), self.lost())
        {
            Action::Run(i) => i,
            Action::Replace(i) => {
                self.replace()?;
                if let Hand::Sim {
                    object: Some(p), ..
                } = &mut self.hand
                {
                    p.tracker.regrasped();
                }
                i
            }
        };
        let effective = self.setting_down(&wanted);
        let result = match &mut self.hand {
            Hand::Sim { hand, .. } => self
                .adapter
                .cycle(&effective, &mut self.ramp.wrap(hand.as_mut())),
            Hand::Real(hand) => self
                .adapter
                .cycle(&effective, &mut self.ramp.wrap(hand.as_mut())),
        };
        let approaching = grasping && matches!(&result, Ok(r) if r.phase == Phase::Approach);
        self.approaching = if approaching { self.approaching + 1 } else { 0 };
        match &result {
            Ok(r) => {
                self.last = Some(*r);
                self.error = None;
                self.limited += u64::from(r.at_workspace_limit);
                self.held_back += u64::from(r.object_held_back);
            }
            Err(e) => {
                self.errors += 1;
                self.error = Some(e.to_string());
            }
        }
        let holding = self
            .last
            .is_some_and(|r| matches!(r.phase, Phase::Hold | Phase::Manipulate));
        let closed = holding || self.last.is_some_and(|r| r.phase == Phase::Pistol);
        self.advance(holding && grasping, closed, &effective)?;
        Ok(result?)
    }

    /// Moves the tray (down when `tray_down`, else up, or under the object being set down),
    /// advances the simulation one [`CONTROL_PERIOD`] and measures the object, for an
    /// `effective` input whose grasp is `closed`.
    fn advance(&mut self, tray_down: bool, closed: bool, effective: &TaskInput) -> Result<()> {
        let frame = self.task_frame();
        let dt = (CONTROL_PERIOD / self.steps as f64) as f32;
        let steps = self.steps;
        let placing = self.placing > 0;
        if let Hand::Sim { hand, object, .. } = &mut self.hand {
            let sim = hand.inner_mut();
            if let Some(p) = object
                && let Some((id, tray)) = &p.tray
            {
                if !placing {
                    p.set_down = None;
                } else if p.set_down.is_none() {
                    let at = sim.object_pose(p.id)?;
                    p.set_down = Some(SetDown::new(p.tracker.kind(), tray, p.site, at));
                }
                if let Some(s) = &mut p.set_down
                    && !s.lined_up
                {
                    let now = sim.support_pose(*id)?;
                    s.lined_up = (now.translation - s.beneath.translation).length() < ARRIVED
                        && now.rotation.angle_between(s.beneath.rotation) < LINED_UP;
                }
                let (to, speed) = if let Some(s) = p.set_down {
                    (if s.lined_up { s.at } else { s.beneath }, PLACE_SPEED)
                } else if tray_down {
                    (tray.down, DROP_SPEED)
                } else {
                    (tray.up, RISE_SPEED)
                };
                sim.move_support(*id, to, speed)?;
            }
            sim.step_n(steps, dt);
            if let Some(p) = object {
                observe(sim, p, frame, effective, closed)?;
            }
        }
        Ok(())
    }

    /// Whether the adapter's last cycle held a grasp (holding still or manipulating).
    fn holds(&self) -> bool {
        self.last
            .is_some_and(|r| matches!(r.phase, Phase::Hold | Phase::Manipulate))
    }

    /// Whether the object was lost by a grasp that is still commanded (see [`crate::recovery`]).
    fn lost(&self) -> bool {
        let approach_missed = self.approaching >= APPROACH_CYCLES;
        matches!(&self.hand, Hand::Sim { object: Some(p), .. }
            if p.tracker.lost_in_grasp() || approach_missed)
    }

    /// The input the adapter gets this cycle. A release while the hand holds the object above
    /// its tray first sets the object down: the hand keeps holding (the last grasp, its
    /// targets frozen) while the tray rises under the object, and opens once the object rests
    /// on it (or after [`PLACE_CYCLES`]) — so a released object is not dropped from the height
    /// the tray waited at.
    fn setting_down(&mut self, input: &TaskInput) -> TaskInput {
        if input.state.is_grasping() {
            self.held_input = Some(*input);
            self.placing = 0;
            return *input;
        }
        let holding = self
            .last
            .is_some_and(|r| matches!(r.phase, Phase::Hold | Phase::Manipulate));
        // Nothing to set down when the hand has lost the object; set down once the tray,
        // fitted around it, has arrived beneath it (touching a wall on the way is not yet).
        let on_tray = self.object().is_none_or(|o| {
            let lost = !o.held && !o.on_support;
            lost || (o.on_support && self.tray_arrived())
        });
        let has_tray = matches!(
            &self.hand,
            Hand::Sim {
                object: Some(p),
                ..
            } if p.tray.is_some()
        );
        let hold = self.held_input.and_then(|h| {
            h.state.grasp_mode().map(|mode| TaskInput {
                state: tasklib::state::SlaveState::Grasp(mode),
                targets: h.targets,
            })
        });
        match hold {
            Some(hold) if holding && has_tray && !on_tray && self.placing < PLACE_CYCLES => {
                self.placing += 1;
                hold
            }
            _ => {
                self.held_input = None;
                self.placing = 0;
                *input
            }
        }
    }

    /// Whether the tray has arrived where it comes up to set the object down.
    fn tray_arrived(&self) -> bool {
        let Hand::Sim {
            hand,
            object: Some(p),
            ..
        } = &self.hand
        else {
            return true;
        };
        match (&p.tray, p.set_down) {
            (Some((id, _)), Some(s)) => {
                s.lined_up
                    && hand
                        .inner()
                        .support_pose(*id)
                        .is_ok_and(|now| (now.translation - s.at.translation).length() < ARRIVED)
            }
            (None, _) => true,
            (Some(_), None) => false,
        }
    }

    /// Counts `t` seconds as already simulated, so a workcell made mid-session starts at the
    /// caller's clock instead of catching up.
    pub fn skip_to(&mut self, t: f64) {
        if let Hand::Sim { hand, offset, .. } = &mut self.hand {
            *offset = t - hand.inner().time();
        }
    }

    /// The workcell's clock (s): simulated time, or the real hand's clock.
    pub fn time(&self) -> f64 {
        match &self.hand {
            Hand::Sim { hand, offset, .. } => hand.inner().time() + offset,
            Hand::Real(h) => h.time(),
        }
    }

    /// The configuration.
    pub fn config(&self) -> &WorkcellConfig {
        &self.config
    }

    /// The hand model.
    pub fn model(&self) -> &HandModel {
        &self.model
    }

    /// The adapter.
    pub fn adapter(&self) -> &dyn Adapter {
        self.adapter.as_ref()
    }

    /// The last successful cycle's report.
    pub const fn report(&self) -> Option<CycleReport> {
        self.last
    }

    /// Why the last cycle failed, if it did.
    pub fn error(&self) -> Option<&str> {
        self.error.as_deref()
    }

    /// Failed cycles so far.
    pub const fn errors(&self) -> u64 {
        self.errors
    }

    /// Control cycles run.
    pub const fn cycles(&self) -> u64 {
        self.cycles
    }

    /// The latched task frame, if any.
    pub fn task_frame(&self) -> Option<TaskFrame> {
        self.adapter
            .task_frame_pose()
            .map(|f| TaskFrame::from_pose(from_frame_pose(&f)))
    }

    /// Where the object belongs: its grasp site (or the pistol's place), if one was placed.
    pub fn site(&self) -> Option<Pose> {
        match &self.hand {
            Hand::Sim {
                object: Some(p), ..
            } => Some(p.site),
            _ => None,
        }
    }

    /// The object's kind: the one placed (`--object auto` resolved to a box or a sphere for
    /// the grasp site), else the one configured.
    pub fn object_kind(&self) -> ObjectKind {
        match &self.hand {
            Hand::Sim {
                object: Some(p), ..
            } => p.tracker.kind(),
            _ => self.config.object,
        }
    }

    /// The object's measured state (a simulated object only).
    pub fn object(&self) -> Option<&ObjectStatus> {
        match &self.hand {
            Hand::Sim {
                object: Some(p), ..
            } => Some(p.tracker.status()),
            _ => None,
        }
    }

    /// The object's pose (a simulated object only).
    pub fn object_pose(&self) -> Option<Pose> {
        match &self.hand {
            Hand::Sim {
                hand,
                object: Some(p),
                ..
            } => hand.inner().object_pose(p.id).ok(),
            _ => None,
        }
    }

    /// The simulated object's id in [`Self::sim`].
    pub fn object_id(&self) -> Option<ObjectId> {
        match &self.hand {
            Hand::Sim {
                object: Some(p), ..
            } => Some(p.id),
            _ => None,
        }
    }

    /// How far the pistol's trigger is pulled (m), with the pistol as the object.
    pub fn trigger_travel(&self) -> Option<f32> {
        match &self.hand {
            Hand::Sim {
                hand,
                object: Some(p),
                ..
            } => hand.inner().trigger_travel(p.id),
            _ => None,
        }
    }

    /// The simulation (a simulated hand only).
    pub fn sim(&self) -> Option<&Sim> {
        match &self.hand {
            Hand::Sim { hand, .. } => Some(hand.inner()),
            Hand::Real(_) => None,
        }
    }

    /// The simulation, mutably (benchmarks, tests).
    pub fn sim_mut(&mut self) -> Option<&mut Sim> {
        match &mut self.hand {
            Hand::Sim { hand, .. } => Some(hand.inner_mut()),
            Hand::Real(_) => None,
        }
    }

    /// The hand's health: always fine for the simulation.
    pub fn health(&self) -> EffectorHealth {
        match &self.hand {
            Hand::Sim { .. } => EffectorHealth::ok(),
            Hand::Real(h) => h.health(),
        }
    }

    /// Control cycles so far in which the adapter reported a target beyond the grasp's
    /// workspace ([`CycleReport::at_workspace_limit`]); a task that did not reach its command
    /// compares this before and after to tell a workspace limit from a failure.
    pub const fn workspace_limited(&self) -> u64 {
        self.limited
    }

    /// Control cycles so far in which the adapter held the displacement back because the
    /// measured object did not follow ([`CycleReport::object_held_back`]).
    pub const fn held_back(&self) -> u64 {
        self.held_back
    }

    /// Commands clamped by the limits so far.
    pub fn clamped(&self) -> u64 {
        match &self.hand {
            Hand::Sim { hand, .. } => hand.clamped(),
            Hand::Real(h) => h.clamped(),
        }
    }

    /// Physics steps per control cycle.
    pub const fn steps_per_cycle(&self) -> usize {
        self.steps
    }
}

/// Physics steps per control period for a step of `dt`, which must divide it.
fn steps_per_cycle(dt: f32) -> Result<usize> {
    let n = (CONTROL_PERIOD / f64::from(dt)).round();
    if !(dt.is_finite() && dt > 0.0 && (1.0..=1000.0).contains(&n))
        || (n * f64::from(dt) - CONTROL_PERIOD).abs() > 1e-6
    {
        return Err(Error::Setting {
            field: "physics step",
            message: format!(
                "{dt} s does not divide the {:.0} ms control period",
                CONTROL_PERIOD * 1e3
            ),
        });
    }
    Ok(n as usize)
}

mod construct;
mod effector_state;
mod joint;
mod placing;

pub use effector_state::{Measurement, Unmeasured};
