//! TaskMan task states shared by the master and slave state machines (paper Figs. 2–3).

use std::fmt;

use serde::{Deserialize, Serialize};

use crate::gesture::{FingerMode, Formation, GraspKind, Manipulation};

/// Whether the pistol-grip trigger is held squeezed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum TriggerState {
    /// Trigger released (the state right after the pistol grasp).
    Released,
    /// Trigger squeezed.
    Squeezed,
}

/// State of the master (HMI) TaskMan state machine.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum MasterState {
    /// Open hand; nothing grasped.
    Standby,
    /// 2- or 3-finger preshape (master only; never crosses the link).
    Formation(Formation),
    /// Object grasped in a finger mode and held still.
    Grasp(FingerMode),
    /// Object being moved along/about one DoF this cycle.
    Manipulate {
        /// The grasp's finger mode.
        mode: FingerMode,
        /// DoF and direction being commanded.
        manip: Manipulation,
    },
    /// Pistol-grip tool grasped; trigger state.
    Pistol(TriggerState),
}

/// State of the slave (robot hand) TaskMan state machine: the master's without formations.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum SlaveState {
    /// Open hand; nothing grasped.
    Standby,
    /// Object grasped in a finger mode and held still.
    Grasp(FingerMode),
    /// Object being moved along/about one DoF.
    Manipulate {
        /// The grasp's finger mode.
        mode: FingerMode,
        /// DoF and direction being commanded.
        manip: Manipulation,
    },
    /// Pistol-grip tool grasped; trigger state.
    Pistol(TriggerState),
}

impl MasterState {
    /// The slave-relevant projection: formations are master-only and project to standby.
    pub const fn slave_projection(self) -> SlaveState {
        match self {
            MasterState::Standby | MasterState::Formation(_) => SlaveState::Standby,
            MasterState::Grasp(m) => SlaveState::Grasp(m),
            MasterState::Manipulate { mode, manip } => SlaveState::Manipulate { mode, manip },
            MasterState::Pistol(t) => SlaveState::Pistol(t),
        }
    }

    /// The finger mode of the current grasp, if an object (not the pistol) is held.
    pub const fn grasp_mode(self) -> Option<FingerMode> {
        match self {
            MasterState::Grasp(m) | MasterState::Manipulate { mode: m, .. } => Some(m),
            _ => None,
        }
    }

    /// Short label used in logs and JSON (`STANDBY`, `FORM3`, `GRASP3`, `3:XTP`, `PISTOL`,
    /// `PISTOL:SQ`).
    pub fn label(self) -> String {
        match self {
            MasterState::Standby => "STANDBY".into(),
            MasterState::Formation(Formation::Two) => "FORM2".into(),
            MasterState::Formation(Formation::Three) => "FORM3".into(),
            other => other.slave_projection().label(),
        }
    }
}

impl SlaveState {
    /// The finger mode of the current grasp, if an object (not the pistol) is held.
    pub const fn grasp_mode(self) -> Option<FingerMode> {
        match self {
            SlaveState::Grasp(m) | SlaveState::Manipulate { mode: m, .. } => Some(m),
            _ => None,
        }
    }

    /// Whether something (object or tool) is grasped.
    pub const fn is_grasping(self) -> bool {
        !matches!(self, SlaveState::Standby)
    }

    /// The grasp kind in force, if any.
    pub const fn grasp_kind(self) -> Option<GraspKind> {
        match self {
            SlaveState::Standby => None,
            SlaveState::Pistol(_) => Some(GraspKind::Pistol),
            SlaveState::Grasp(m) | SlaveState::Manipulate { mode: m, .. } => Some(m.grasp()),
        }
    }

    /// Short label (see [`MasterState::label`]).
    pub fn label(self) -> String {
        match self {
            SlaveState::Standby => "STANDBY".into(),
            SlaveState::Grasp(m) => format!("GRASP{m}"),
            SlaveState::Manipulate { mode, manip } => format!("{mode}:{manip}"),
            SlaveState::Pistol(TriggerState::Released) => "PISTOL".into(),
            SlaveState::Pistol(TriggerState::Squeezed) => "PISTOL:SQ".into(),
        }
    }
}

impl fmt::Display for MasterState {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.label())
    }
}

impl fmt::Display for SlaveState {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.label())
    }
}
