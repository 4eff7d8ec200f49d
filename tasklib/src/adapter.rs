//! The adapter trait: how a robot hand executes the slave's tasks.
//!
//! Every control cycle the slave TaskMan state machine hands its state (grasp kind, finger
//! mode, DoF and direction, trigger) and its per-DoF displacement targets ([`TaskInput`]) to the
//! hand's [`Adapter`], which turns them into joint impedance commands on an
//! [`EndEffector`] — the simulated hand or a real one's driver, usually behind a
//! [`crate::effector::LimitedEffector`]. Each adapter also declares which of the slave-side
//! tasks ([`slave_tasks`]) its hand can do, and refuses the others with a reason.

use std::fmt;

use serde::{Deserialize, Serialize};

use crate::effector::EndEffector;
pub use crate::effector::FramePose;
use crate::error::{Error, Result};
use crate::gesture::{FingerMode, Gesture, GraspKind, Trigger};
use crate::slave::Slave;
use crate::state::{SlaveState, TriggerState};

/// What the slave gives the adapter every cycle.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TaskInput {
    /// The slave's state (the task in force).
    pub state: SlaveState,
    /// Commanded object displacement per DoF since the grasp, indexed by
    /// [`crate::gesture::Dof::index`] (mm or degrees; see [`Slave::targets`]).
    pub targets: [f32; 6],
}

impl TaskInput {
    /// Standby with all targets at 0.
    pub const STANDBY: TaskInput = TaskInput {
        state: SlaveState::Standby,
        targets: [0.0; 6],
    };

    /// The slave's current state and targets.
    pub const fn from_slave(slave: &Slave) -> Self {
        Self {
            state: slave.state(),
            targets: slave.targets(),
        }
    }
}

/// The task a slave state asks for, as a library gesture: a grasp, a manipulation, a trigger
/// action (the pistol grip with the trigger released is the pistol grasp), or standby.
pub const fn task_of(state: SlaveState) -> Gesture {
    match state {
        SlaveState::Standby => Gesture::Standby,
        SlaveState::Grasp(m) => Gesture::Grasp(m.grasp()),
        SlaveState::Manipulate { mode, manip } => Gesture::Manipulate { mode, manip },
        SlaveState::Pistol(TriggerState::Released) => Gesture::Grasp(GraspKind::Pistol),
        SlaveState::Pistol(TriggerState::Squeezed) => Gesture::Trigger(Trigger::Squeeze),
    }
}

/// The 40 tasks an adapter is asked about: the 4 grasps, the 34 manipulations and the 2
/// trigger actions (standby needs no support; formations never reach the slave).
pub fn slave_tasks() -> impl Iterator<Item = Gesture> {
    Gesture::ALL
        .into_iter()
        .filter(|g| !matches!(g, Gesture::Standby | Gesture::Formation(_)))
}

/// Whether an adapter can perform one task.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct TaskSupport {
    /// The task.
    pub task: Gesture,
    /// `None` when supported; otherwise why not.
    pub refusal: Option<String>,
}

impl TaskSupport {
    /// A supported task.
    pub const fn supported(task: Gesture) -> Self {
        Self {
            task,
            refusal: None,
        }
    }

    /// A refused task and the reason.
    pub fn refused(task: Gesture, reason: impl Into<String>) -> Self {
        Self {
            task,
            refusal: Some(reason.into()),
        }
    }

    /// Whether the task is supported.
    pub const fn is_supported(&self) -> bool {
        self.refusal.is_none()
    }

    /// The task code (`GRASP3`, `3:XTP`, `TRIGSQ`, …).
    pub fn code(&self) -> String {
        self.task.code()
    }
}

/// The codes of the supported tasks in `support`.
pub fn supported_codes(support: &[TaskSupport]) -> Vec<String> {
    support
        .iter()
        .filter(|s| s.is_supported())
        .map(TaskSupport::code)
        .collect()
}

/// Whether `state` is allowed by `support` (standby always is): `Error::Unsupported` with the
/// adapter's reason otherwise.
pub fn check_support(support: &[TaskSupport], state: SlaveState) -> Result<()> {
    let task = task_of(state);
    if task == Gesture::Standby {
        return Ok(());
    }
    match support.iter().find(|s| s.task == task) {
        Some(TaskSupport {
            refusal: Some(reason),
            ..
        }) => Err(Error::Unsupported {
            task: task.code(),
            reason: reason.clone(),
        }),
        Some(_) => Ok(()),
        None => Err(Error::Unsupported {
            task: task.code(),
            reason: "the adapter does not list this task".into(),
        }),
    }
}

/// What the adapter is doing this cycle.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Phase {
    /// Open hand, nothing commanded beyond the rest pose.
    Idle,
    /// Moving the assigned fingers to the approach preshape.
    Preshape,
    /// Closing the assigned fingers at low stiffness until each touches.
    Approach,
    /// Every assigned finger touches; stiffness raised to hold.
    Hold,
    /// Moving the held object along/about the commanded DoF.
    Manipulate,
    /// Pistol grip held; the trigger finger follows the trigger state.
    Pistol,
    /// The task is not supported; the hand holds still.
    Refused,
    /// Following the operator's joint angles directly (the joint-space baseline).
    JointSpace,
    /// Letting go: the fingers back off along their approach before the hand opens.
    Release,
}

impl fmt::Display for Phase {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let s = match self {
            Phase::Idle => "idle",
            Phase::Preshape => "preshape",
            Phase::Approach => "approach",
            Phase::Hold => "hold",
            Phase::Manipulate => "manipulate",
            Phase::Pistol => "pistol",
            Phase::Refused => "refused",
            Phase::JointSpace => "joint-space",
            Phase::Release => "release",
        };
        f.write_str(s)
    }
}

/// What one adapter cycle did, for logs, the UI and tests.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CycleReport {
    /// The adapter's phase after the cycle.
    pub phase: Phase,
    /// Fingers assigned to the current grasp.
    pub assigned: u8,
    /// Assigned fingers detected in contact.
    pub in_contact: u8,
    /// Largest fingertip target the IK could not reach this cycle (mm; 0 outside manipulation).
    pub ik_error_mm: f32,
    /// Whether a displacement target lay beyond the grasp's workspace this cycle (the fingers
    /// hold the last reachable pose; measured by the grasp controller's IK).
    pub at_workspace_limit: bool,
    /// Whether the grasp controller held the displacement back this cycle because the
    /// measured object did not follow the fingertips (closed loop only; no workspace limit).
    pub object_held_back: bool,
}

impl CycleReport {
    /// A report of `phase` with no fingers and no IK error.
    pub const fn new(phase: Phase) -> Self {
        Self {
            phase,
            assigned: 0,
            in_contact: 0,
            ik_error_mm: 0.0,
            at_workspace_limit: false,
            object_held_back: false,
        }
    }
}

/// Executes the slave's tasks on one kind of hand.
pub trait Adapter: Send {
    /// The adapter's name (usually the hand's).
    fn name(&self) -> &str;

    /// Every slave-side task ([`slave_tasks`]) with whether this hand can do it.
    fn supported_tasks(&self) -> Vec<TaskSupport>;

    /// Runs one control cycle: reads the effector's state and sends one command per joint.
    /// An unsupported task is refused with [`Error::Unsupported`] and the hand holds still.
    fn cycle(&mut self, input: &TaskInput, effector: &mut dyn EndEffector) -> Result<CycleReport>;

    /// Forgets the grasp (task frame, contacts, latched poses) as after a release.
    fn reset(&mut self);

    /// The task frame of the current grasp in the hand's root frame, once latched (so a
    /// caller can measure the object's motion along the commanded DoF). `None` by default.
    fn task_frame_pose(&self) -> Option<FramePose> {
        None
    }

    /// Where an object must sit for this hand's `mode` grasp to close on it, and how wide it
    /// may be; `None` when the hand cannot grasp in `mode` (the default).
    fn grasp_site(&self, mode: FingerMode) -> Option<GraspSite> {
        let _ = mode;
        None
    }

    /// Where the pistol-grip tool must sit for this hand's pistol grip; `None` when it has
    /// none (the default).
    fn tool_site(&self) -> Option<FramePose> {
        None
    }

    /// The joint positions (the hand model's DoF order) the hand waits at between grasps,
    /// where they are not all at 0 clamped into their limits (a parallel gripper's jaws are
    /// closed at 0 and wait open); `None` (the default) when they are. A simulation starts
    /// the hand there, so an object placed at [`Adapter::grasp_site`] is not inside a finger.
    fn open_pose(&self) -> Option<Vec<f32>> {
        None
    }

    /// One cycle of the joint-space baseline (the paper's direct mapping, Sec. V-B):
    /// `angles`, the calibrated glove's 22 joint angles in radians in the CyberGlove's sensor
    /// order (`handyman::glove::sample::Sensor`; 0 is the flat open hand), drive the robot's
    /// joints directly, clamped to their limits. Any task-space grasp is forgotten, so the
    /// next [`Adapter::cycle`] starts afresh. Refused with [`Error::NoJointSpace`] by default.
    fn joint_cycle(
        &mut self,
        angles: &[f32; GLOVE_ANGLES],
        effector: &mut dyn EndEffector,
    ) -> Result<CycleReport> {
        let _ = (angles, effector);
        Err(Error::NoJointSpace {
            adapter: self.name().to_owned(),
            reason: "it maps no glove joint to its hand's joints".into(),
        })
    }
}

/// The glove joint angles a joint-space cycle takes: the CyberGlove's 22 sensors.
pub const GLOVE_ANGLES: usize = 22;

/// Where an object goes for a grasp ([`Adapter::grasp_site`]), in the hand's root frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GraspSite {
    /// The object's pose: its x axis from the thumb towards the opposing fingers, its y axis
    /// across the opposing fingertips (where there are several).
    pub pose: FramePose,
    /// Whether the site is round: the fingertips press at the object's centre from around it
    /// (three equal fingers of a claw), so the object is a ball of diameter `width`; else a
    /// block across the grasp axis.
    pub round: bool,
    /// The object's size between the thumb and the opposing fingers (m).
    pub width: f32,
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::effector::{DummyEffector, JointCommand, JointInfo, JointState};
    use crate::gesture::{Dof, Manipulation};

    /// A one-joint gripper: grasps close it, standby opens it; it cannot rotate about Z.
    struct Gripper;

    impl Adapter for Gripper {
        fn name(&self) -> &str {
            "gripper"
        }

        fn supported_tasks(&self) -> Vec<TaskSupport> {
            slave_tasks()
                .map(|t| match t {
                    Gesture::Grasp(_) => TaskSupport::supported(t),
                    _ => TaskSupport::refused(t, "a 1-DoF gripper only opens and closes"),
                })
                .collect()
        }

        fn cycle(
            &mut self,
            input: &TaskInput,
            effector: &mut dyn EndEffector,
        ) -> Result<CycleReport> {
            check_support(&self.supported_tasks(), input.state)?;
            let mut s = [JointState::default()];
            effector.read_state(&mut s)?;
            let closed = input.state.is_grasping();
            effector.command(&[JointCommand {
                position: if closed { 1.0 } else { 0.0 },
                stiffness: 1.0,
                damping: 0.0,
            }])?;
            Ok(CycleReport::new(if closed {
                Phase::Hold
            } else {
                Phase::Idle
            }))
        }

        fn reset(&mut self) {}
    }

    #[test]
    fn the_slave_side_has_40_tasks() {
        let tasks: Vec<_> = slave_tasks().collect();
        assert_eq!(tasks.len(), 40);
        assert!(tasks.contains(&Gesture::Trigger(Trigger::Release)));
        assert_eq!(
            task_of(SlaveState::Pistol(TriggerState::Released)),
            Gesture::Grasp(GraspKind::Pistol)
        );
    }

    #[test]
    fn adapter_drives_an_effector_and_refuses_with_a_reason() {
        let joint = JointInfo {
            name: "finger".into(),
            lower: 0.0,
            upper: 1.0,
            max_effort: 1.0,
            max_velocity: 1.0,
        };
        let mut hand = DummyEffector::new(vec![joint]);
        let mut a = Gripper;
        let mut slave = Slave::new();
        slave
            .receive(crate::wire::TaskCommand::new(SlaveState::Grasp(
                FingerMode::Two,
            )))
            .unwrap();
        let r = a.cycle(&TaskInput::from_slave(&slave), &mut hand).unwrap();
        assert_eq!(r.phase, Phase::Hold);
        assert_eq!(hand.commands()[0].position, 1.0);
        let manip = SlaveState::Manipulate {
            mode: FingerMode::Two,
            manip: Manipulation {
                dof: Dof::XT,
                dir: crate::gesture::Direction::Positive,
            },
        };
        let input = TaskInput {
            state: manip,
            targets: [0.0, 5.0, 0.0, 0.0, 0.0, 0.0],
        };
        let e = a.cycle(&input, &mut hand).unwrap_err();
        assert!(
            e.to_string().contains("2:XTP") && e.to_string().contains("1-DoF"),
            "{e}"
        );
        let codes = supported_codes(&a.supported_tasks());
        assert_eq!(codes, ["GRASP2", "GRASP3", "GRASP5", "GRASPPISTOL"]);
        a.cycle(&TaskInput::STANDBY, &mut hand).unwrap();
        assert_eq!(hand.commands()[0].position, 0.0);
        assert_eq!(a.name(), "gripper");
        let e = a.joint_cycle(&[0.5; GLOVE_ANGLES], &mut hand).unwrap_err();
        assert!(
            matches!(e, Error::NoJointSpace { .. }) && e.to_string().contains("gripper"),
            "an adapter without a joint map refuses joint space with a reason: {e}"
        );
    }

    #[test]
    fn unlisted_tasks_are_refused() {
        let e = check_support(&[], SlaveState::Grasp(FingerMode::Three)).unwrap_err();
        assert!(matches!(e, Error::Unsupported { .. }), "{e}");
        assert!(check_support(&[], SlaveState::Standby).is_ok());
    }
}
