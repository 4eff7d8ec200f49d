//! Finger modes, formations, grasp kinds and trigger actions.

use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

use crate::error::ParseError;
use crate::gesture::dof::Dof;

/// How many robot fingers take part in a grasp or manipulation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum FingerMode {
    /// Thumb and index.
    Two,
    /// Thumb, index and middle.
    Three,
    /// All five fingers (ring and little follow the middle finger).
    Five,
}

impl FingerMode {
    /// All modes, in order.
    pub const ALL: [FingerMode; 3] = [FingerMode::Two, FingerMode::Three, FingerMode::Five];

    /// Number of fingers: 2, 3 or 5.
    pub const fn fingers(self) -> u8 {
        match self {
            FingerMode::Two => 2,
            FingerMode::Three => 3,
            FingerMode::Five => 5,
        }
    }

    /// The mode for a finger count (2, 3 or 5).
    pub fn from_fingers(n: u8) -> Result<Self, ParseError> {
        match n {
            2 => Ok(FingerMode::Two),
            3 => Ok(FingerMode::Three),
            5 => Ok(FingerMode::Five),
            _ => Err(ParseError::new(
                n.to_string(),
                "finger mode must be 2, 3 or 5",
            )),
        }
    }

    /// The degrees of freedom this mode can manipulate: all six, except Z-rotate with two
    /// fingers (a minimum of three fingers is needed to rotate about the grasp axis).
    pub fn allows(self, dof: Dof) -> bool {
        !(self == FingerMode::Two && dof == Dof::ZR)
    }

    /// The grasp that enters this mode.
    pub const fn grasp(self) -> GraspKind {
        match self {
            FingerMode::Two => GraspKind::Two,
            FingerMode::Three => GraspKind::Three,
            FingerMode::Five => GraspKind::Five,
        }
    }
}

impl fmt::Display for FingerMode {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.fingers())
    }
}

impl FromStr for FingerMode {
    type Err = ParseError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let n: u8 = s
            .trim()
            .parse()
            .map_err(|_| ParseError::new(s, "finger mode must be 2, 3 or 5"))?;
        FingerMode::from_fingers(n)
    }
}

/// A master-only preshape gesture: the operator retracts unused fingers.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum Formation {
    /// Thumb and index out, others retracted.
    Two,
    /// Thumb, index and middle out, ring and little retracted.
    Three,
}

impl Formation {
    /// Both formations.
    pub const ALL: [Formation; 2] = [Formation::Two, Formation::Three];

    /// The finger mode this formation narrows to.
    pub const fn mode(self) -> FingerMode {
        match self {
            Formation::Two => FingerMode::Two,
            Formation::Three => FingerMode::Three,
        }
    }
}

/// The four approach/grasp tasks.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum GraspKind {
    /// Thumb–index pinch.
    Two,
    /// Thumb, index and middle.
    Three,
    /// All five fingers.
    Five,
    /// Pistol grip on a trigger tool (all five fingers; index on the trigger).
    Pistol,
}

impl GraspKind {
    /// All grasp kinds.
    pub const ALL: [GraspKind; 4] = [
        GraspKind::Two,
        GraspKind::Three,
        GraspKind::Five,
        GraspKind::Pistol,
    ];

    /// The manipulation mode this grasp enables (`None` for the pistol grip, which only
    /// operates its trigger).
    pub const fn mode(self) -> Option<FingerMode> {
        match self {
            GraspKind::Two => Some(FingerMode::Two),
            GraspKind::Three => Some(FingerMode::Three),
            GraspKind::Five => Some(FingerMode::Five),
            GraspKind::Pistol => None,
        }
    }

    /// The formation that must precede this grasp, if any (5-finger and pistol grasps start
    /// from standby).
    pub const fn formation(self) -> Option<Formation> {
        match self {
            GraspKind::Two => Some(Formation::Two),
            GraspKind::Three => Some(Formation::Three),
            GraspKind::Five | GraspKind::Pistol => None,
        }
    }

    /// Text code: `GRASP2`, `GRASP3`, `GRASP5`, `GRASPPISTOL`.
    pub const fn code(self) -> &'static str {
        match self {
            GraspKind::Two => "GRASP2",
            GraspKind::Three => "GRASP3",
            GraspKind::Five => "GRASP5",
            GraspKind::Pistol => "GRASPPISTOL",
        }
    }
}

/// Pistol-grip trigger action.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum Trigger {
    /// Squeeze the trigger (index flexes).
    Squeeze,
    /// Release the trigger (index extends).
    Release,
}

impl Trigger {
    /// Text code: `TRIGSQ` or `TRIGREL`.
    pub const fn code(self) -> &'static str {
        match self {
            Trigger::Squeeze => "TRIGSQ",
            Trigger::Release => "TRIGREL",
        }
    }
}
