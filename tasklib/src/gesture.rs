//! The HandyMan task vocabulary: the paper's 43 task gestures (Sec. III-A).
//!
//! A [`Gesture`] is what the operator performs and what the recognizer reports. Text codes
//! (`STANDBY`, `FORM2`, `GRASP3`, `3:XTP`, `TRIGSQ`, …) are used on the command line and in
//! files; [`Gesture::code`] and [`str::parse`] round-trip.

use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

use crate::error::ParseError;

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

/// One of the paper's 43 HandyMan task gestures.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum Gesture {
    /// Fully opened hand: starts or restarts TaskMan, releases any object.
    Standby,
    /// Preshape narrowing to 2- or 3-finger mode (master only).
    Formation(Formation),
    /// Approach and grasp.
    Grasp(GraspKind),
    /// A manipulation in a finger mode (the mode must allow the DoF).
    Manipulate {
        /// Finger mode the manipulation is performed in.
        mode: FingerMode,
        /// DoF and direction.
        manip: Manipulation,
    },
    /// Pistol-grip trigger squeeze or release.
    Trigger(Trigger),
}

const fn manip_row(mode: FingerMode, skip_zr: bool) -> [Option<Gesture>; 12] {
    let mut out = [None; 12];
    let mut i = 0;
    while i < 12 {
        let m = Manipulation::ALL[i];
        let is_zr = matches!(
            m.dof,
            Dof {
                axis: Axis::Z,
                motion: Motion::Rotate
            }
        );
        if !(skip_zr && is_zr) {
            out[i] = Some(Gesture::Manipulate { mode, manip: m });
        }
        i += 1;
    }
    out
}

impl Gesture {
    /// Number of gestures in the library.
    pub const COUNT: usize = 43;

    /// All 43 gestures: standby, 2 formations, 4 grasps, 34 manipulations (12 in 3-finger
    /// mode, 12 in 5-finger mode, 10 in 2-finger mode) and 2 trigger gestures.
    pub const ALL: [Gesture; 43] = {
        let mut out = [Gesture::Standby; 43];
        out[1] = Gesture::Formation(Formation::Two);
        out[2] = Gesture::Formation(Formation::Three);
        out[3] = Gesture::Grasp(GraspKind::Two);
        out[4] = Gesture::Grasp(GraspKind::Three);
        out[5] = Gesture::Grasp(GraspKind::Five);
        out[6] = Gesture::Grasp(GraspKind::Pistol);
        let mut n = 7;
        let rows = [
            manip_row(FingerMode::Two, true),
            manip_row(FingerMode::Three, false),
            manip_row(FingerMode::Five, false),
        ];
        let mut r = 0;
        while r < 3 {
            let mut i = 0;
            while i < 12 {
                if let Some(g) = rows[r][i] {
                    out[n] = g;
                    n += 1;
                }
                i += 1;
            }
            r += 1;
        }
        out[41] = Gesture::Trigger(Trigger::Squeeze);
        out[42] = Gesture::Trigger(Trigger::Release);
        out
    };

    /// A manipulation gesture, if `mode` allows the DoF.
    pub fn manipulate(mode: FingerMode, manip: Manipulation) -> Option<Gesture> {
        mode.allows(manip.dof)
            .then_some(Gesture::Manipulate { mode, manip })
    }

    /// Whether this is one of the 43 library gestures (rejects 2-finger Z-rotate).
    pub fn is_valid(self) -> bool {
        match self {
            Gesture::Manipulate { mode, manip } => mode.allows(manip.dof),
            _ => true,
        }
    }

    /// The manipulation, for manipulation gestures.
    pub const fn manipulation(self) -> Option<Manipulation> {
        match self {
            Gesture::Manipulate { manip, .. } => Some(manip),
            _ => None,
        }
    }

    /// Whether this is a static (pose) gesture recognized by threshold triggers rather than
    /// by sensor rates.
    pub const fn is_static(self) -> bool {
        matches!(
            self,
            Gesture::Standby | Gesture::Formation(_) | Gesture::Grasp(_)
        )
    }

    /// The text code (`STANDBY`, `FORM3`, `GRASPPISTOL`, `3:XTP`, `TRIGSQ`, …).
    pub fn code(self) -> String {
        match self {
            Gesture::Standby => "STANDBY".into(),
            Gesture::Formation(Formation::Two) => "FORM2".into(),
            Gesture::Formation(Formation::Three) => "FORM3".into(),
            Gesture::Grasp(k) => k.code().into(),
            Gesture::Manipulate { mode, manip } => format!("{mode}:{manip}"),
            Gesture::Trigger(t) => t.code().into(),
        }
    }

    /// Parses a code; a bare manipulation code (`XTP`) takes `default_mode`.
    pub fn parse_with_mode(s: &str, default_mode: Option<FingerMode>) -> Result<Self, ParseError> {
        let t = s.trim();
        let upper = t.to_ascii_uppercase();
        let g = match upper.as_str() {
            "STANDBY" => Gesture::Standby,
            "FORM2" => Gesture::Formation(Formation::Two),
            "FORM3" => Gesture::Formation(Formation::Three),
            "GRASP2" => Gesture::Grasp(GraspKind::Two),
            "GRASP3" => Gesture::Grasp(GraspKind::Three),
            "GRASP5" => Gesture::Grasp(GraspKind::Five),
            "GRASPPISTOL" => Gesture::Grasp(GraspKind::Pistol),
            "TRIGSQ" => Gesture::Trigger(Trigger::Squeeze),
            "TRIGREL" => Gesture::Trigger(Trigger::Release),
            _ => {
                let (mode, code) = match upper.split_once(':') {
                    Some((m, c)) => (m.parse::<FingerMode>()?, c),
                    None => (
                        default_mode.ok_or_else(|| {
                            ParseError::new(t, "a manipulation needs a finger mode, e.g. 3:XTP")
                        })?,
                        upper.as_str(),
                    ),
                };
                let manip: Manipulation = code.parse().map_err(|_| {
                    ParseError::new(
                        t,
                        "unknown gesture code (expected STANDBY, FORM2, FORM3, GRASP2, GRASP3, \
                         GRASP5, GRASPPISTOL, TRIGSQ, TRIGREL or MODE:XRN…ZTP)",
                    )
                })?;
                Gesture::manipulate(mode, manip).ok_or_else(|| {
                    ParseError::new(t, "Z-rotate needs at least three fingers (no 2:ZR*)")
                })?
            }
        };
        Ok(g)
    }
}

impl fmt::Display for Gesture {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.code())
    }
}

impl FromStr for Gesture {
    type Err = ParseError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Gesture::parse_with_mode(s, None)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::HashSet;

    #[test]
    fn library_has_the_papers_43_gestures() {
        let all: HashSet<_> = Gesture::ALL.iter().copied().collect();
        assert_eq!(all.len(), 43, "no duplicates");
        let count = |f: &dyn Fn(&Gesture) -> bool| Gesture::ALL.iter().filter(|g| f(g)).count();
        assert_eq!(count(&|g| *g == Gesture::Standby), 1);
        assert_eq!(count(&|g| matches!(g, Gesture::Formation(_))), 2);
        assert_eq!(count(&|g| matches!(g, Gesture::Grasp(_))), 4);
        assert_eq!(count(&|g| matches!(g, Gesture::Trigger(_))), 2);
        for (mode, n) in [
            (FingerMode::Two, 10),
            (FingerMode::Three, 12),
            (FingerMode::Five, 12),
        ] {
            assert_eq!(
                count(&|g| matches!(g, Gesture::Manipulate { mode: m, .. } if *m == mode)),
                n,
                "manipulations in mode {mode}"
            );
        }
        assert!(Gesture::ALL.iter().all(|g| g.is_valid()));
    }

    #[test]
    fn codes_round_trip() {
        for g in Gesture::ALL {
            let code = g.code();
            assert_eq!(code.parse::<Gesture>(), Ok(g), "{code}");
            assert_eq!(code.to_lowercase().parse::<Gesture>(), Ok(g), "{code}");
        }
        assert_eq!(
            Gesture::parse_with_mode("XTP", Some(FingerMode::Three)),
            Ok(Gesture::Manipulate {
                mode: FingerMode::Three,
                manip: "XTP".parse().unwrap()
            })
        );
    }

    #[test]
    fn invalid_codes_are_rejected_with_reason() {
        let e = "2:ZRP".parse::<Gesture>().unwrap_err();
        assert!(e.to_string().contains("three fingers"), "{e}");
        assert!("XTP".parse::<Gesture>().is_err());
        assert!("4:XTP".parse::<Gesture>().is_err());
        assert!("FORM5".parse::<Gesture>().is_err());
        assert!("3:XXX".parse::<Gesture>().is_err());
    }

    #[test]
    fn manipulation_indices_follow_table_one() {
        for (i, m) in Manipulation::ALL.iter().enumerate() {
            assert_eq!(m.index(), i);
            assert_eq!(m.code().parse::<Manipulation>(), Ok(*m));
        }
        assert_eq!(Manipulation::ALL[3].code(), "XTP");
        assert_eq!(Manipulation::ALL[8].code(), "ZRN");
    }
}
