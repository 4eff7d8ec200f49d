//! The master (HMI) TaskMan state machine (paper Fig. 2).
//!
//! Recognized gestures drive [`Master::apply`]; a cycle without a recognized gesture is
//! [`Master::idle`]. Transitions ([`next_state`]):
//!
//! | state | gesture | next |
//! |---|---|---|
//! | Standby | `STANDBY` | Standby (no-op) |
//! | Standby | `FORM2`/`FORM3` | Formation |
//! | Standby | `GRASP5` / `GRASPPISTOL` | Grasp(5) / Pistol(released) |
//! | Formation(f) | `STANDBY` / `FORMn` | Standby / Formation(n) |
//! | Formation(f) | `GRASPn`, n = f | Grasp(n) |
//! | Grasp(m), Manipulate{m,..} | manipulation in mode m | Manipulate (any allowed DoF) |
//! | Grasp(m), Manipulate{m,..} | `STANDBY` / `FORMm` | Standby / Formation (release) |
//! | Grasp(m), Manipulate{m,..} | `GRASPm` | no-op |
//! | Pistol(t) | `TRIGSQ` / `TRIGREL` | Pistol(squeezed / released) |
//! | Pistol(t) | `STANDBY` / `GRASPPISTOL` | Standby (release) / no-op |
//! | Manipulate{m,..} | (idle cycle) | Grasp(m) (hold) |
//!
//! Everything else is rejected with a [`RejectReason`] and counted, never applied. Releases
//! (leaving a grasp or the pistol for standby or a formation) are flagged in the
//! [`Transition`] so the recognizer can re-latch x₀ and reset accumulated drift.
//!
//! Per cycle: `apply`/`idle`, then [`Master::command`] builds what to send, the slave
//! answers with its state and [`Master::on_ack`] tracks synchronization (see [`sync`]).

pub mod sync;

use std::fmt;

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::gesture::{FingerMode, Gesture, GraspKind, Trigger};
use crate::state::{MasterState, SlaveState, TriggerState};

pub use crate::reject::{RejectCounts, RejectReason};
pub use sync::{LOST_AFTER, SyncStatus};

/// The state a gesture leads to from `state`, or why it is illegal. The master's rules in one
/// place (see the module table).
pub fn next_state(state: MasterState, gesture: Gesture) -> Result<MasterState, RejectReason> {
    use Gesture as G;
    use MasterState as S;
    if let G::Manipulate { mode, manip } = gesture
        && !mode.allows(manip.dof)
    {
        return Err(RejectReason::DofNotAllowed);
    }
    match state {
        S::Standby => match gesture {
            G::Standby => Ok(S::Standby),
            G::Formation(f) => Ok(S::Formation(f)),
            G::Grasp(GraspKind::Five) => Ok(S::Grasp(FingerMode::Five)),
            G::Grasp(GraspKind::Pistol) => Ok(S::Pistol(TriggerState::Released)),
            G::Grasp(_) => Err(RejectReason::NeedsFormation),
            G::Manipulate { .. } | G::Trigger(_) => Err(RejectReason::NothingGrasped),
        },
        S::Formation(f) => match gesture {
            G::Standby => Ok(S::Standby),
            G::Formation(n) => Ok(S::Formation(n)),
            G::Grasp(k) => match k.formation() {
                Some(kf) if kf == f => Ok(S::Grasp(f.mode())),
                Some(_) => Err(RejectReason::GraspMismatch),
                None => Err(RejectReason::NeedsStandby),
            },
            G::Manipulate { .. } | G::Trigger(_) => Err(RejectReason::NothingGrasped),
        },
        S::Grasp(mode) | S::Manipulate { mode, .. } => match gesture {
            G::Standby => Ok(S::Standby),
            G::Formation(f) if f.mode() == mode => Ok(S::Formation(f)),
            G::Formation(_) => Err(RejectReason::FormationMismatch),
            G::Grasp(k) if k == mode.grasp() => Ok(state),
            G::Grasp(_) => Err(RejectReason::AlreadyGrasping),
            G::Manipulate { mode: m, manip } if m == mode => Ok(S::Manipulate { mode, manip }),
            G::Manipulate { .. } => Err(RejectReason::WrongMode),
            G::Trigger(_) => Err(RejectReason::NoPistol),
        },
        S::Pistol(_) => match gesture {
            G::Standby => Ok(S::Standby),
            G::Trigger(Trigger::Squeeze) => Ok(S::Pistol(TriggerState::Squeezed)),
            G::Trigger(Trigger::Release) => Ok(S::Pistol(TriggerState::Released)),
            G::Grasp(GraspKind::Pistol) => Ok(state),
            G::Grasp(_) | G::Formation(_) => Err(RejectReason::AlreadyGrasping),
            G::Manipulate { .. } => Err(RejectReason::PistolHasNoManipulation),
        },
    }
}

/// Whether going from `from` to `to` releases a grasped object or tool.
pub const fn is_release(from: MasterState, to: MasterState) -> bool {
    let holding = matches!(
        from,
        MasterState::Grasp(_) | MasterState::Manipulate { .. } | MasterState::Pistol(_)
    );
    let open = matches!(to, MasterState::Standby | MasterState::Formation(_));
    holding && open
}

/// An applied master transition (possibly a no-op).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Transition {
    /// State before the cycle.
    pub from: MasterState,
    /// State after the cycle.
    pub to: MasterState,
    /// Whether the object or tool was released: reset accumulated drift / re-latch x₀.
    pub released: bool,
}

impl Transition {
    /// Whether the state changed.
    pub fn changed(&self) -> bool {
        self.from != self.to
    }
}

/// A gesture the master refused: the gesture, the (unchanged) state and why.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Rejection {
    /// The recognized gesture.
    pub gesture: Gesture,
    /// The master's state, unchanged.
    pub state: MasterState,
    /// Why the transition is illegal.
    pub reason: RejectReason,
}

impl fmt::Display for Rejection {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} rejected in {}: {}",
            self.gesture, self.state, self.reason
        )?;
        match (self.reason, self.gesture) {
            (RejectReason::NeedsFormation, Gesture::Grasp(k)) => match k.formation() {
                Some(form) => write!(f, " (FORM{} first)", form.mode()),
                None => Ok(()),
            },
            _ => Ok(()),
        }
    }
}

impl std::error::Error for Rejection {}

/// The master TaskMan state machine with its rejection counters and sync tracking.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Master {
    state: MasterState,
    rejections: RejectCounts,
    releases: u64,
    sync: sync::Tracker,
}

impl Default for Master {
    fn default() -> Self {
        Self::new()
    }
}

impl Master {
    /// A master in standby; the slave is assumed in standby too (both start there).
    pub const fn new() -> Self {
        Self {
            state: MasterState::Standby,
            rejections: RejectCounts::new(),
            releases: 0,
            sync: sync::Tracker::new(),
        }
    }

    /// A master starting in `state` (e.g. already grasped, for isolated manipulation
    /// traces); the slave is still assumed in standby and is led there by
    /// [`Master::command`]. A manipulation the mode does not allow is an error.
    pub fn with_state(state: MasterState) -> Result<Self> {
        if let MasterState::Manipulate { mode, manip } = state
            && !mode.allows(manip.dof)
        {
            return Err(Error::StartState {
                state: format!("{mode}:{manip}"),
                reason: RejectReason::DofNotAllowed,
            });
        }
        let mut m = Self::new();
        m.state = state;
        m.sync.reset_status(state.slave_projection());
        Ok(m)
    }

    /// A master already holding an object in `mode` (e.g. `taskman recognize --mode 3`);
    /// see [`Master::with_state`].
    pub fn grasped(mode: FingerMode) -> Self {
        let mut m = Self::new();
        m.state = MasterState::Grasp(mode);
        m.sync.reset_status(m.state.slave_projection());
        m
    }

    /// The current state.
    pub const fn state(&self) -> MasterState {
        self.state
    }

    /// The slave-relevant projection of the current state.
    pub const fn slave_projection(&self) -> SlaveState {
        self.state.slave_projection()
    }

    /// Rejected gestures, per reason.
    pub const fn rejections(&self) -> &RejectCounts {
        &self.rejections
    }

    /// How many releases happened.
    pub const fn releases(&self) -> u64 {
        self.releases
    }

    /// Applies a recognized gesture: the transition, or the counted rejection (state
    /// unchanged). A standby or formation gesture is an explicit release: it also lets go of a
    /// grasp the slave inherited from another session ([`Master::inherited_grasp`]).
    pub fn apply(&mut self, gesture: Gesture) -> Result<Transition, Rejection> {
        if matches!(gesture, Gesture::Standby | Gesture::Formation(_)) {
            self.sync.on_explicit_release();
        }
        let from = self.state;
        match next_state(from, gesture) {
            Ok(to) => Ok(self.enter(to)),
            Err(reason) => {
                self.rejections.record(reason);
                Err(Rejection {
                    gesture,
                    state: from,
                    reason,
                })
            }
        }
    }

    /// A cycle with no recognized gesture: a manipulation stops and holds (Grasp); every
    /// other state stays.
    pub fn idle(&mut self) -> Transition {
        let to = match self.state {
            MasterState::Manipulate { mode, .. } => MasterState::Grasp(mode),
            s => s,
        };
        self.enter(to)
    }

    /// One cycle: [`Master::apply`] for `Some`, [`Master::idle`] for `None`.
    pub fn step(&mut self, gesture: Option<Gesture>) -> Result<Transition, Rejection> {
        match gesture {
            Some(g) => self.apply(g),
            None => Ok(self.idle()),
        }
    }

    fn enter(&mut self, to: MasterState) -> Transition {
        let from = self.state;
        let released = is_release(from, to);
        if released {
            self.releases = self.releases.saturating_add(1);
            self.sync.on_release();
        }
        self.state = to;
        Transition { from, to, released }
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::*;
    use crate::gesture::{FingerMode, Formation};

    fn g(code: &str) -> Gesture {
        code.parse().unwrap()
    }

    fn run(codes: &[&str]) -> Master {
        let mut m = Master::new();
        for c in codes {
            m.apply(g(c)).unwrap_or_else(|r| panic!("{c}: {r}"));
        }
        m
    }

    fn rejects(codes: &[&str], last: &str, reason: RejectReason) {
        let mut m = run(codes);
        let before = m.state();
        let r = m.apply(g(last)).unwrap_err();
        assert_eq!(r.reason, reason, "{codes:?} then {last}");
        assert_eq!(r.state, before);
        assert_eq!(m.state(), before, "rejections change nothing");
        assert_eq!(m.rejections().get(reason), 1);
    }

    #[test]
    fn standby_transitions() {
        assert_eq!(run(&["STANDBY"]).state(), MasterState::Standby);
        assert_eq!(
            run(&["FORM3"]).state(),
            MasterState::Formation(Formation::Three)
        );
        assert_eq!(
            run(&["GRASP5"]).state(),
            MasterState::Grasp(FingerMode::Five)
        );
        assert_eq!(
            run(&["GRASPPISTOL"]).state(),
            MasterState::Pistol(TriggerState::Released)
        );
        rejects(&[], "GRASP2", RejectReason::NeedsFormation);
        rejects(&[], "GRASP3", RejectReason::NeedsFormation);
        rejects(&[], "3:XTP", RejectReason::NothingGrasped);
        rejects(&[], "TRIGSQ", RejectReason::NothingGrasped);
        let r = Master::new().apply(g("GRASP3")).unwrap_err();
        assert!(r.to_string().ends_with("(FORM3 first)"), "{r}");
        let m = Master::grasped(FingerMode::Two);
        assert_eq!(m.state(), MasterState::Grasp(FingerMode::Two));
        assert!(!m.sync().is_in_sync(), "the slave is assumed in standby");
    }

    #[test]
    fn formation_transitions() {
        assert_eq!(run(&["FORM2", "STANDBY"]).state(), MasterState::Standby);
        assert_eq!(
            run(&["FORM2", "FORM3"]).state(),
            MasterState::Formation(Formation::Three)
        );
        assert_eq!(
            run(&["FORM2", "GRASP2"]).state(),
            MasterState::Grasp(FingerMode::Two)
        );
        assert_eq!(
            run(&["FORM3", "GRASP3"]).state(),
            MasterState::Grasp(FingerMode::Three)
        );
        rejects(&["FORM2"], "GRASP3", RejectReason::GraspMismatch);
        rejects(&["FORM3"], "GRASP5", RejectReason::NeedsStandby);
        rejects(&["FORM3"], "GRASPPISTOL", RejectReason::NeedsStandby);
        rejects(&["FORM3"], "3:XTP", RejectReason::NothingGrasped);
        rejects(&["FORM2"], "TRIGREL", RejectReason::NothingGrasped);
    }

    #[test]
    fn grasp_and_manipulate_transitions() {
        let m = run(&["FORM3", "GRASP3", "3:XTP", "3:YRN", "3:ZRP"]);
        assert_eq!(
            m.state().slave_projection().label(),
            "3:ZRP",
            "mixed DoF in succession"
        );
        assert_eq!(
            run(&["FORM3", "GRASP3", "3:XTP", "GRASP3"]).state().label(),
            "3:XTP"
        );
        assert_eq!(
            run(&["GRASP5", "GRASP5"]).state(),
            MasterState::Grasp(FingerMode::Five)
        );
        rejects(&["FORM2", "GRASP2"], "3:XTP", RejectReason::WrongMode);
        rejects(
            &["FORM2", "GRASP2", "2:XTP"],
            "5:XTP",
            RejectReason::WrongMode,
        );
        rejects(&["GRASP5"], "FORM3", RejectReason::FormationMismatch);
        rejects(
            &["FORM2", "GRASP2"],
            "FORM3",
            RejectReason::FormationMismatch,
        );
        rejects(&["GRASP5"], "GRASPPISTOL", RejectReason::AlreadyGrasping);
        rejects(
            &["FORM3", "GRASP3", "3:XRN"],
            "GRASP5",
            RejectReason::AlreadyGrasping,
        );
        rejects(&["GRASP5"], "TRIGSQ", RejectReason::NoPistol);
        // 2:ZR is not a valid gesture, but the type can spell it.
        let mut m = run(&["FORM2", "GRASP2"]);
        let zr = Gesture::Manipulate {
            mode: FingerMode::Two,
            manip: "ZRP".parse().unwrap(),
        };
        assert_eq!(m.apply(zr).unwrap_err().reason, RejectReason::DofNotAllowed);
    }

    #[test]
    fn releases_are_reported() {
        let mut m = run(&["FORM3", "GRASP3", "3:XTP"]);
        let t = m.apply(g("FORM3")).unwrap();
        assert!(t.released && t.changed());
        assert_eq!(m.state(), MasterState::Formation(Formation::Three));
        let t = m.apply(g("GRASP3")).unwrap();
        assert!(!t.released);
        let t = m.apply(g("STANDBY")).unwrap();
        assert!(t.released);
        m.apply(g("GRASPPISTOL")).unwrap();
        assert!(m.apply(g("STANDBY")).unwrap().released);
        assert!(
            !m.apply(g("FORM2")).unwrap().released,
            "formation from standby"
        );
        assert_eq!(m.releases(), 3);
    }

    #[test]
    fn pistol_transitions() {
        let mut m = run(&["GRASPPISTOL", "TRIGSQ"]);
        assert_eq!(m.state(), MasterState::Pistol(TriggerState::Squeezed));
        m.apply(g("GRASPPISTOL")).unwrap();
        assert_eq!(
            m.state(),
            MasterState::Pistol(TriggerState::Squeezed),
            "no-op"
        );
        m.apply(g("TRIGREL")).unwrap();
        assert_eq!(m.state(), MasterState::Pistol(TriggerState::Released));
        rejects(
            &["GRASPPISTOL"],
            "5:XTP",
            RejectReason::PistolHasNoManipulation,
        );
        rejects(&["GRASPPISTOL"], "GRASP5", RejectReason::AlreadyGrasping);
        rejects(&["GRASPPISTOL"], "FORM2", RejectReason::AlreadyGrasping);
    }

    #[test]
    fn idle_holds_a_manipulation() {
        let mut m = run(&["GRASP5", "5:ZTP"]);
        let t = m.idle();
        assert_eq!(t.to, MasterState::Grasp(FingerMode::Five));
        assert!(!t.released);
        for s in ["STANDBY", "FORM2", "GRASPPISTOL", "TRIGSQ"] {
            let mut m = Master::new();
            if s != "STANDBY" {
                let _ = m.apply(g(if s == "TRIGSQ" { "GRASPPISTOL" } else { s }));
                let _ = m.apply(g(s));
            }
            let before = m.state();
            assert!(!m.step(None).unwrap().changed(), "{before}");
        }
    }

    #[test]
    fn every_gesture_from_every_state_is_decided() {
        let mut states = vec![MasterState::Standby];
        states.extend(Formation::ALL.map(MasterState::Formation));
        states.extend(FingerMode::ALL.map(MasterState::Grasp));
        states.extend([TriggerState::Released, TriggerState::Squeezed].map(MasterState::Pistol));
        for g in Gesture::ALL {
            if let Gesture::Manipulate { mode, manip } = g {
                states.push(MasterState::Manipulate { mode, manip });
            }
        }
        let mut accepted = 0;
        for s in &states {
            for gst in Gesture::ALL {
                let mut m = Master::with_state(*s).unwrap();
                match m.apply(gst) {
                    Ok(t) => {
                        accepted += 1;
                        assert_eq!(t.to, next_state(*s, gst).unwrap());
                        // Every accepted master move projects to a legal slave move.
                        let (a, b) = (s.slave_projection(), t.to.slave_projection());
                        assert_eq!(crate::slave::check(a, b), Ok(()), "{s} --{gst}--> {}", t.to);
                    }
                    Err(r) => assert_eq!(m.rejections().total(), 1, "{r}"),
                }
            }
        }
        assert!(accepted > 100, "{accepted}");
        let zr = MasterState::Manipulate {
            mode: FingerMode::Two,
            manip: "ZRN".parse().unwrap(),
        };
        assert!(Master::with_state(zr).is_err());
    }

    #[test]
    fn serializes_to_json() {
        let mut m = run(&["GRASP5"]);
        let t = m.apply(g("5:XTP")).unwrap();
        let json = serde_json::to_string(&t).unwrap();
        assert!(json.contains("Manipulate"), "{json}");
        let r = m.apply(g("3:XTP")).unwrap_err();
        let back: Rejection = serde_json::from_str(&serde_json::to_string(&r).unwrap()).unwrap();
        assert_eq!(back, r);
        let copy: Master = serde_json::from_str(&serde_json::to_string(&m).unwrap()).unwrap();
        assert_eq!(copy, m);
    }
}
