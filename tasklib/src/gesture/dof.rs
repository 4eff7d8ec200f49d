//! Degrees of freedom and manipulation types: the rows of the paper's Table I.

use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

use crate::error::ParseError;

/// A rigid-body axis of the task frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum Axis {
    /// Bisector between thumb and opposing finger.
    X,
    /// Completes the right-handed frame.
    Y,
    /// Along the palm normal / grasp approach.
    Z,
}

/// Rotation about or translation along an axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum Motion {
    /// Rotation about the axis (degrees on the wire).
    Rotate,
    /// Translation along the axis (millimetres on the wire).
    Translate,
}

/// One of the six object degrees of freedom, named as in the paper (XR, XT, …).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub struct Dof {
    /// Task-frame axis.
    pub axis: Axis,
    /// Rotation or translation.
    pub motion: Motion,
}

impl Dof {
    /// X-rotate.
    pub const XR: Dof = Dof {
        axis: Axis::X,
        motion: Motion::Rotate,
    };
    /// X-translate.
    pub const XT: Dof = Dof {
        axis: Axis::X,
        motion: Motion::Translate,
    };
    /// Y-rotate.
    pub const YR: Dof = Dof {
        axis: Axis::Y,
        motion: Motion::Rotate,
    };
    /// Y-translate.
    pub const YT: Dof = Dof {
        axis: Axis::Y,
        motion: Motion::Translate,
    };
    /// Z-rotate.
    pub const ZR: Dof = Dof {
        axis: Axis::Z,
        motion: Motion::Rotate,
    };
    /// Z-translate.
    pub const ZT: Dof = Dof {
        axis: Axis::Z,
        motion: Motion::Translate,
    };

    /// The six DoF in the paper's table order.
    pub const ALL: [Dof; 6] = [Dof::XR, Dof::XT, Dof::YR, Dof::YT, Dof::ZR, Dof::ZT];

    /// Index 0..6 in [`Dof::ALL`].
    pub const fn index(self) -> usize {
        let a = match self.axis {
            Axis::X => 0,
            Axis::Y => 2,
            Axis::Z => 4,
        };
        match self.motion {
            Motion::Rotate => a,
            Motion::Translate => a + 1,
        }
    }

    /// Two-letter code: `XR`, `XT`, `YR`, `YT`, `ZR`, `ZT`.
    pub const fn code(self) -> &'static str {
        ["XR", "XT", "YR", "YT", "ZR", "ZT"][self.index()]
    }

    /// Whether this is a rotation.
    pub const fn is_rotation(self) -> bool {
        matches!(self.motion, Motion::Rotate)
    }

    /// The unit of this DoF's displacement: `"deg"` or `"mm"`.
    pub const fn unit(self) -> &'static str {
        if self.is_rotation() { "deg" } else { "mm" }
    }
}

impl fmt::Display for Dof {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.code())
    }
}

impl FromStr for Dof {
    type Err = ParseError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Dof::ALL
            .into_iter()
            .find(|d| d.code().eq_ignore_ascii_case(s.trim()))
            .ok_or_else(|| ParseError::new(s, "DoF must be one of XR, XT, YR, YT, ZR, ZT"))
    }
}

/// Direction of a manipulation along/about its axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum Direction {
    /// Negative (`N`).
    Negative,
    /// Positive (`P`).
    Positive,
}

impl Direction {
    /// +1.0 or −1.0.
    pub const fn sign(self) -> f32 {
        match self {
            Direction::Negative => -1.0,
            Direction::Positive => 1.0,
        }
    }

    /// The opposite direction.
    pub const fn flip(self) -> Direction {
        match self {
            Direction::Negative => Direction::Positive,
            Direction::Positive => Direction::Negative,
        }
    }
}

/// A manipulation type: a DoF and a direction, the rows of the paper's Table I.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub struct Manipulation {
    /// The degree of freedom.
    pub dof: Dof,
    /// The direction.
    pub dir: Direction,
}

impl Manipulation {
    /// The 12 manipulation types in Table I order (XRN, XRP, XTN, …, ZTP).
    pub const ALL: [Manipulation; 12] = {
        let mut out = [Manipulation {
            dof: Dof::XR,
            dir: Direction::Negative,
        }; 12];
        let mut i = 0;
        while i < 12 {
            out[i] = Manipulation {
                dof: Dof::ALL[i / 2],
                dir: if i % 2 == 0 {
                    Direction::Negative
                } else {
                    Direction::Positive
                },
            };
            i += 1;
        }
        out
    };

    /// Index 0..12 in [`Manipulation::ALL`] (Table I row).
    pub const fn index(self) -> usize {
        self.dof.index() * 2
            + match self.dir {
                Direction::Negative => 0,
                Direction::Positive => 1,
            }
    }

    /// The paper's three-letter code, e.g. `XTP`.
    pub const fn code(self) -> &'static str {
        [
            "XRN", "XRP", "XTN", "XTP", "YRN", "YRP", "YTN", "YTP", "ZRN", "ZRP", "ZTN", "ZTP",
        ][self.index()]
    }

    /// The same DoF in the opposite direction.
    pub const fn opposite(self) -> Manipulation {
        Manipulation {
            dof: self.dof,
            dir: self.dir.flip(),
        }
    }
}

impl fmt::Display for Manipulation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.code())
    }
}

impl FromStr for Manipulation {
    type Err = ParseError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Manipulation::ALL
            .into_iter()
            .find(|m| m.code().eq_ignore_ascii_case(s.trim()))
            .ok_or_else(|| {
                ParseError::new(s, "manipulation must be a Table I code such as XTP or ZRN")
            })
    }
}
