//! Re-grasping an object lost while its grasp is still commanded.
//!
//! The operator's grasp gesture is still on (the master still says GRASP or a manipulation)
//! but the object has left the hand — dropped onto the lowered tray, or never held by a grasp
//! that closed. A real operator would let go and grasp again; the slave does it for them so
//! the session goes on: the hand opens (a release the adapter runs as usual), the workcell
//! re-places the object at the grasp site, and the grasp starts over. The master's targets
//! at that moment become the new grasp's zero, so the fresh grasp does not jump to where the
//! lost one was. Each re-grasp is counted ([`crate::ObjectStatus::regrasps`]).

use tasklib::adapter::{Phase, TaskInput};

/// Longest a grasp may stay in its approach before it counts as having missed the object
/// (cycles, 3 s).
pub const APPROACH_CYCLES: u32 = 300;
/// Longest the hand may take to open before the object is re-placed anyway (cycles, 1 s).
pub const OPEN_CYCLES: u32 = 100;

/// Where a re-grasp stands.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(crate) enum Recovery {
    /// The grasp is the operator's own.
    #[default]
    None,
    /// The object was lost: the hand opens (for `cycles` so far).
    Opening {
        /// Cycles spent opening.
        cycles: u32,
    },
    /// The object is back at its site and the grasp starts over; targets are taken relative
    /// to `zero`.
    Regrasping {
        /// The master's targets when the object was re-placed.
        zero: [f32; 6],
    },
}

/// What the workcell does this cycle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Action {
    /// Pass this input to the adapter.
    Run(TaskInput),
    /// Re-place the object, then pass this input.
    Replace(TaskInput),
}

impl Recovery {
    /// The step for `input` when the last cycle's adapter phase was `phase` and the object
    /// `lost` (its tracker says so).
    pub(crate) fn step(&mut self, input: &TaskInput, phase: Option<Phase>, lost: bool) -> Action {
        if !input.state.is_grasping() {
            *self = Self::None;
            return Action::Run(*input);
        }
        match *self {
            Self::None | Self::Regrasping { .. } if lost => {
                *self = Self::Opening { cycles: 0 };
                Action::Run(TaskInput::STANDBY)
            }
            Self::None => Action::Run(*input),
            Self::Opening { cycles } => {
                let open = phase.is_none_or(|p| p == Phase::Idle);
                if open || cycles >= OPEN_CYCLES {
                    *self = Self::Regrasping {
                        zero: input.targets,
                    };
                    Action::Replace(TaskInput {
                        state: input.state,
                        targets: [0.0; 6],
                    })
                } else {
                    *self = Self::Opening { cycles: cycles + 1 };
                    Action::Run(TaskInput::STANDBY)
                }
            }
            Self::Regrasping { zero } => {
                let mut shifted = *input;
                for (t, z) in shifted.targets.iter_mut().zip(zero) {
                    *t -= z;
                }
                Action::Run(shifted)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use tasklib::FingerMode;
    use tasklib::gesture::{Direction, Dof, Manipulation};
    use tasklib::state::SlaveState;

    fn manipulating(x: f32) -> TaskInput {
        let mut targets = [0.0; 6];
        targets[Dof::XT.index()] = x;
        TaskInput {
            state: SlaveState::Manipulate {
                mode: FingerMode::Three,
                manip: Manipulation {
                    dof: Dof::XT,
                    dir: Direction::Positive,
                },
            },
            targets,
        }
    }

    #[test]
    fn a_lost_object_is_released_re_placed_and_grasped_from_the_current_targets() {
        let mut r = Recovery::default();
        assert_eq!(
            r.step(&manipulating(4.0), Some(Phase::Manipulate), false),
            Action::Run(manipulating(4.0))
        );
        assert_eq!(
            r.step(&manipulating(5.0), Some(Phase::Manipulate), true),
            Action::Run(TaskInput::STANDBY)
        );
        assert_eq!(
            r.step(&manipulating(5.0), Some(Phase::Release), false),
            Action::Run(TaskInput::STANDBY)
        );
        assert_eq!(
            r.step(&manipulating(6.0), Some(Phase::Idle), false),
            Action::Replace(manipulating(0.0))
        );
        // The fresh grasp moves by what is commanded from now on.
        assert_eq!(
            r.step(&manipulating(8.0), Some(Phase::Hold), false),
            Action::Run(manipulating(2.0))
        );
        assert!(matches!(r, Recovery::Regrasping { .. }));
        // The operator's release ends it.
        assert_eq!(
            r.step(&TaskInput::STANDBY, Some(Phase::Hold), false),
            Action::Run(TaskInput::STANDBY)
        );
        assert_eq!(r, Recovery::None);
    }

    #[test]
    fn a_hand_that_does_not_open_still_gets_the_object_back_after_a_second() {
        let mut r = Recovery::default();
        let grasp = manipulating(0.0);
        r.step(&grasp, Some(Phase::Hold), true);
        for _ in 0..OPEN_CYCLES {
            assert_eq!(
                r.step(&grasp, Some(Phase::Release), false),
                Action::Run(TaskInput::STANDBY)
            );
        }
        assert!(matches!(
            r.step(&grasp, Some(Phase::Release), false),
            Action::Replace(_)
        ));
    }
}
