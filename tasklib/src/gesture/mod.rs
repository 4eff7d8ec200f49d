//! The HandyMan task vocabulary: the paper's 43 task gestures (Sec. III-A).
//!
//! A [`Gesture`] is what the operator performs and what the recognizer reports. Text codes
//! (`STANDBY`, `FORM2`, `GRASP3`, `3:XTP`, `TRIGSQ`, …) are used on the command line and in
//! files; [`Gesture::code`] and [`str::parse`] round-trip.

use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

use crate::error::ParseError;

mod dof;
mod kinds;

pub use dof::{Axis, Direction, Dof, Manipulation, Motion};
pub use kinds::{FingerMode, Formation, GraspKind, Trigger};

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
                let unknown = || {
                    let what = if upper.starts_with("GRASP") {
                        "unknown grasp (expected GRASP2, GRASP3, GRASP5 or GRASPPISTOL)"
                    } else if upper.starts_with("FORM") {
                        "unknown formation (expected FORM2 or FORM3)"
                    } else if upper.starts_with("TRIG") {
                        "unknown trigger gesture (expected TRIGSQ or TRIGREL)"
                    } else {
                        "unknown gesture code (expected STANDBY, FORM2, FORM3, GRASP2, GRASP3, \
                         GRASP5, GRASPPISTOL, TRIGSQ, TRIGREL or MODE:XRN…ZTP)"
                    };
                    ParseError::new(t, what)
                };
                let (mode, code) = match upper.split_once(':') {
                    Some((m, c)) => (m.parse::<FingerMode>()?, c),
                    None => match default_mode {
                        Some(m) => (m, upper.as_str()),
                        // Only a manipulation code lacks its finger mode; anything else is
                        // not a gesture at all.
                        None if upper.parse::<Manipulation>().is_ok() => {
                            return Err(ParseError::new(
                                t,
                                format!("a manipulation needs a finger mode, e.g. 3:{upper}"),
                            ));
                        }
                        None => return Err(unknown()),
                    },
                };
                let manip: Manipulation = code.parse().map_err(|_| unknown())?;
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
