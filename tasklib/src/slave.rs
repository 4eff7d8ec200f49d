//! The slave (robot hand) TaskMan state machine (paper Fig. 3).
//!
//! The slave has the master's states without formations ([`SlaveState`]). Every cycle it
//! receives a [`TaskCommand`] — the state it should be in and the active DoF's displacement —
//! applies it when the transition is legal ([`check`]), rejects it with a reason otherwise
//! (counted), and acknowledges its state ([`Slave::ack`]) so the master can resynchronize.
//!
//! Rules (the master's, projected: a formation is standby here):
//! - a command equal to the current state is always accepted (repeats are harmless);
//! - standby → any grasp (2, 3, 5), or the pistol grip with the trigger released;
//! - grasped in a mode → a manipulation in the same mode whose DoF the mode allows, or the
//!   same grasp (hold); pistol → either trigger state;
//! - anything → standby (release: every displacement target resets to 0);
//! - everything else is rejected ([`RejectReason`]).
//!
//! Displacement targets are per DoF, indexed by [`Dof::index`]: in `Manipulate{manip}` the
//! slave sets `targets[manip.dof.index()] = dx`, the absolute displacement since the grasp
//! (Eq. 2), so a lost or repeated command does no harm.

use std::fmt;

use serde::{Deserialize, Serialize};

use crate::gesture::Dof;
use crate::reject::{RejectCounts, RejectReason};
use crate::state::{SlaveState, TriggerState};
use crate::wire::{TaskCommand, WireError};

/// Whether the slave may go from `from` to `to` in one command, or why not.
///
/// This is the one statement of the slave's rules; the master uses it too, to lead a slave
/// that fell behind ([`crate::master::Master::command`]).
pub fn check(from: SlaveState, to: SlaveState) -> Result<(), RejectReason> {
    use SlaveState as S;
    if let S::Manipulate { mode, manip } = to
        && !mode.allows(manip.dof)
    {
        return Err(RejectReason::DofNotAllowed);
    }
    if from == to {
        return Ok(());
    }
    match (from, to) {
        (_, S::Standby) => Ok(()),
        (S::Standby, S::Grasp(_) | S::Pistol(TriggerState::Released)) => Ok(()),
        (S::Standby, S::Pistol(TriggerState::Squeezed)) => Err(RejectReason::PistolStartsReleased),
        (S::Standby, S::Manipulate { .. }) => Err(RejectReason::NothingGrasped),
        (S::Grasp(m) | S::Manipulate { mode: m, .. }, S::Grasp(n)) => {
            if m == n {
                Ok(())
            } else {
                Err(RejectReason::AlreadyGrasping)
            }
        }
        (S::Grasp(m) | S::Manipulate { mode: m, .. }, S::Manipulate { mode: n, .. }) => {
            if m == n {
                Ok(())
            } else {
                Err(RejectReason::WrongMode)
            }
        }
        (S::Grasp(_) | S::Manipulate { .. }, S::Pistol(_)) => Err(RejectReason::AlreadyGrasping),
        (S::Pistol(_), S::Pistol(_)) => Ok(()),
        (S::Pistol(_), S::Grasp(_)) => Err(RejectReason::AlreadyGrasping),
        (S::Pistol(_), S::Manipulate { .. }) => Err(RejectReason::PistolHasNoManipulation),
    }
}

/// A legal change of slave state (possibly a no-op).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct SlaveTransition {
    /// State before the command.
    pub from: SlaveState,
    /// State after the command.
    pub to: SlaveState,
    /// Whether the object or tool was released (displacement targets reset).
    pub released: bool,
}

/// A command the slave refused: what it was told, where it was, and why.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct SlaveRejection {
    /// The commanded state.
    pub command: SlaveState,
    /// The slave's state (unchanged).
    pub state: SlaveState,
    /// Why the transition is illegal.
    pub reason: RejectReason,
}

impl fmt::Display for SlaveRejection {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "slave in {} refuses {}: {}",
            self.state, self.command, self.reason
        )
    }
}

impl std::error::Error for SlaveRejection {}

/// Why a received frame was not applied.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum SlaveError {
    /// The frame does not decode.
    Wire(WireError),
    /// The frame decodes but the transition is illegal.
    Rejected(SlaveRejection),
}

impl fmt::Display for SlaveError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SlaveError::Wire(e) => write!(f, "{e}"),
            SlaveError::Rejected(r) => write!(f, "{r}"),
        }
    }
}

impl std::error::Error for SlaveError {}

/// The slave TaskMan state machine, with per-DoF displacement targets and counters.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Slave {
    state: SlaveState,
    targets: [f32; 6],
    rejections: RejectCounts,
    received: u64,
    decode_errors: u64,
    ignored_dx: u64,
}

impl Default for Slave {
    fn default() -> Self {
        Self::new()
    }
}

impl Slave {
    /// A slave in standby with all targets at 0.
    pub const fn new() -> Self {
        Self {
            state: SlaveState::Standby,
            targets: [0.0; 6],
            rejections: RejectCounts::new(),
            received: 0,
            decode_errors: 0,
            ignored_dx: 0,
        }
    }

    /// The current state.
    pub const fn state(&self) -> SlaveState {
        self.state
    }

    /// The acknowledgement to send back to the master: the slave's state.
    pub const fn ack(&self) -> SlaveState {
        self.state
    }

    /// Commanded object displacement per DoF since the grasp (index [`Dof::index`]; mm or
    /// degrees).
    pub const fn targets(&self) -> [f32; 6] {
        self.targets
    }

    /// The commanded displacement of one DoF.
    pub const fn target(&self, dof: Dof) -> f32 {
        self.targets[dof.index()]
    }

    /// Rejected commands, per reason.
    pub const fn rejections(&self) -> &RejectCounts {
        &self.rejections
    }

    /// Commands received (applied or rejected; frames that did not decode excluded).
    pub const fn received(&self) -> u64 {
        self.received
    }

    /// Frames that did not decode.
    pub const fn decode_errors(&self) -> u64 {
        self.decode_errors
    }

    /// Manipulation commands whose displacement was not finite (the target was held).
    pub const fn ignored_dx(&self) -> u64 {
        self.ignored_dx
    }

    /// Applies one command if the transition is legal; otherwise counts and returns the
    /// rejection and leaves state and targets unchanged.
    pub fn receive(&mut self, cmd: TaskCommand) -> Result<SlaveTransition, SlaveRejection> {
        self.received = self.received.saturating_add(1);
        let from = self.state;
        if let Err(reason) = check(from, cmd.state) {
            self.rejections.record(reason);
            return Err(SlaveRejection {
                command: cmd.state,
                state: from,
                reason,
            });
        }
        let released = from.is_grasping() && !cmd.state.is_grasping();
        if released {
            self.targets = [0.0; 6];
        }
        self.state = cmd.state;
        if let SlaveState::Manipulate { manip, .. } = cmd.state {
            if cmd.dx.is_finite() {
                self.targets[manip.dof.index()] = cmd.dx;
            } else {
                self.ignored_dx = self.ignored_dx.saturating_add(1);
            }
        }
        Ok(SlaveTransition {
            from,
            to: cmd.state,
            released,
        })
    }

    /// Decodes a wire frame ([`TaskCommand::decode_frame`]) and applies it; a frame that
    /// does not decode is counted and changes nothing.
    pub fn receive_frame(&mut self, frame: &[u8]) -> Result<SlaveTransition, SlaveError> {
        match TaskCommand::decode_frame(frame) {
            Ok(cmd) => self.receive(cmd).map_err(SlaveError::Rejected),
            Err(e) => {
                self.decode_errors = self.decode_errors.saturating_add(1);
                Err(SlaveError::Wire(e))
            }
        }
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::*;
    use crate::gesture::{FingerMode, Manipulation};

    fn manip(mode: FingerMode, code: &str) -> SlaveState {
        SlaveState::Manipulate {
            mode,
            manip: code.parse::<Manipulation>().unwrap(),
        }
    }

    fn cmd(state: SlaveState, dx: f32) -> TaskCommand {
        TaskCommand { state, dx }
    }

    #[test]
    fn grasp_manipulate_release() {
        let mut s = Slave::new();
        assert_eq!(s.ack(), SlaveState::Standby);
        s.receive(TaskCommand::new(SlaveState::Grasp(FingerMode::Three)))
            .unwrap();
        s.receive(cmd(manip(FingerMode::Three, "XTP"), 12.5))
            .unwrap();
        s.receive(cmd(manip(FingerMode::Three, "YRN"), -3.0))
            .unwrap(); // mixed DoF
        s.receive(cmd(manip(FingerMode::Three, "XTP"), 14.0))
            .unwrap(); // absolute, not added
        assert_eq!(s.target(Dof::XT), 14.0);
        assert_eq!(s.target(Dof::YR), -3.0);
        let t = s
            .receive(TaskCommand::new(SlaveState::Grasp(FingerMode::Three)))
            .unwrap();
        assert!(!t.released);
        assert_eq!(s.target(Dof::XT), 14.0, "holding keeps the targets");
        let t = s.receive(TaskCommand::new(SlaveState::Standby)).unwrap();
        assert!(t.released);
        assert_eq!(s.targets(), [0.0; 6]);
        assert_eq!(s.rejections().total(), 0);
        assert_eq!(s.received(), 6);
    }

    #[test]
    fn repeated_and_lost_commands_are_harmless() {
        let mut a = Slave::new();
        let mut b = Slave::new();
        let seq = [
            TaskCommand::new(SlaveState::Grasp(FingerMode::Five)),
            cmd(manip(FingerMode::Five, "ZTP"), 1.0),
            cmd(manip(FingerMode::Five, "ZTP"), 2.0),
            cmd(manip(FingerMode::Five, "ZTP"), 3.0),
        ];
        for c in seq {
            a.receive(c).unwrap();
            a.receive(c).unwrap();
        }
        b.receive(seq[0]).unwrap();
        b.receive(seq[3]).unwrap(); // 1.0 and 2.0 lost
        assert_eq!(a.targets(), b.targets());
        assert_eq!(a.state(), b.state());
    }

    #[test]
    fn illegal_commands_are_rejected_and_counted() {
        let mut s = Slave::new();
        let cases = [
            (
                manip(FingerMode::Three, "XTP"),
                RejectReason::NothingGrasped,
            ),
            (
                SlaveState::Pistol(TriggerState::Squeezed),
                RejectReason::PistolStartsReleased,
            ),
            (manip(FingerMode::Two, "ZRP"), RejectReason::DofNotAllowed),
        ];
        for (c, reason) in cases {
            let r = s.receive(cmd(c, 1.0)).unwrap_err();
            assert_eq!(r.reason, reason, "{c}");
            assert_eq!(s.state(), SlaveState::Standby);
        }
        s.receive(TaskCommand::new(SlaveState::Grasp(FingerMode::Two)))
            .unwrap();
        let r = s
            .receive(cmd(manip(FingerMode::Three, "XTP"), 1.0))
            .unwrap_err();
        assert_eq!(r.reason, RejectReason::WrongMode);
        assert!(r.to_string().contains("GRASP2"), "{r}");
        let r = s
            .receive(TaskCommand::new(SlaveState::Grasp(FingerMode::Five)))
            .unwrap_err();
        assert_eq!(r.reason, RejectReason::AlreadyGrasping);
        let r = s.receive(TaskCommand::new(SlaveState::Pistol(TriggerState::Released)));
        assert_eq!(r.unwrap_err().reason, RejectReason::AlreadyGrasping);
        assert_eq!(s.targets(), [0.0; 6], "rejected commands move nothing");
        s.receive(TaskCommand::new(SlaveState::Standby)).unwrap();
        s.receive(TaskCommand::new(SlaveState::Pistol(TriggerState::Released)))
            .unwrap();
        s.receive(TaskCommand::new(SlaveState::Pistol(TriggerState::Squeezed)))
            .unwrap();
        let r = s
            .receive(cmd(manip(FingerMode::Five, "XRN"), 1.0))
            .unwrap_err();
        assert_eq!(r.reason, RejectReason::PistolHasNoManipulation);
        let r = s
            .receive(TaskCommand::new(SlaveState::Grasp(FingerMode::Five)))
            .unwrap_err();
        assert_eq!(r.reason, RejectReason::AlreadyGrasping);
        assert_eq!(s.rejections().total(), 8);
        assert_eq!(s.rejections().get(RejectReason::AlreadyGrasping), 3);
    }

    #[test]
    fn frames_and_non_finite_dx() {
        let mut s = Slave::new();
        let e = s.receive_frame(&[0x00, 0, 0]).unwrap_err();
        assert!(matches!(e, SlaveError::Wire(_)), "{e}");
        assert!(s.receive_frame(&[0x30]).is_err());
        assert_eq!(s.decode_errors(), 2);
        s.receive_frame(&[0x30, 0, 0]).unwrap();
        s.receive_frame(&cmd(manip(FingerMode::Five, "YTP"), 7.25).encode())
            .unwrap();
        assert!(
            (s.target(Dof::YT) - 7.3).abs() < 1e-4,
            "{}",
            s.target(Dof::YT)
        );
        s.receive(cmd(manip(FingerMode::Five, "YTP"), f32::NAN))
            .unwrap();
        assert!(
            (s.target(Dof::YT) - 7.3).abs() < 1e-4,
            "NaN holds the target"
        );
        assert_eq!(s.ignored_dx(), 1);
        let e = s.receive_frame(&[0x20, 0, 0]).unwrap_err();
        assert!(matches!(e, SlaveError::Rejected(_)), "{e}");
    }
}
