//! Why a transition is refused, and per-reason counters (shared by master and slave).

use std::fmt;

use serde::{Deserialize, Serialize};

/// Why a gesture (master) or command (slave) is not a legal transition from the current
/// state. Each has a human message ([`RejectReason::message`], also its `Display`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum RejectReason {
    /// A 2- or 3-finger grasp straight from standby.
    NeedsFormation,
    /// A 5-finger or pistol grasp from a formation.
    NeedsStandby,
    /// A grasp whose finger mode differs from the current formation.
    GraspMismatch,
    /// A manipulation or trigger gesture while nothing is grasped.
    NothingGrasped,
    /// A manipulation in another finger mode than the grasp's.
    WrongMode,
    /// A DoF the finger mode cannot move (Z-rotate with two fingers).
    DofNotAllowed,
    /// A formation other than the grasp's own while grasping.
    FormationMismatch,
    /// A different grasp (or formation) while something is grasped: release first.
    AlreadyGrasping,
    /// A trigger gesture while no pistol grip is held.
    NoPistol,
    /// A manipulation while holding the pistol grip.
    PistolHasNoManipulation,
    /// A squeezed trigger straight from standby (the pistol grasp starts released).
    PistolStartsReleased,
}

impl RejectReason {
    /// Number of reasons.
    pub const COUNT: usize = 11;

    /// All reasons, in declaration order ([`RejectReason::index`]).
    pub const ALL: [RejectReason; Self::COUNT] = [
        RejectReason::NeedsFormation,
        RejectReason::NeedsStandby,
        RejectReason::GraspMismatch,
        RejectReason::NothingGrasped,
        RejectReason::WrongMode,
        RejectReason::DofNotAllowed,
        RejectReason::FormationMismatch,
        RejectReason::AlreadyGrasping,
        RejectReason::NoPistol,
        RejectReason::PistolHasNoManipulation,
        RejectReason::PistolStartsReleased,
    ];

    /// Position in [`RejectReason::ALL`].
    pub const fn index(self) -> usize {
        self as usize
    }

    /// Human-readable explanation.
    pub const fn message(self) -> &'static str {
        match self {
            RejectReason::NeedsFormation => "a 2- or 3-finger grasp needs its formation first",
            RejectReason::NeedsStandby => "5-finger and pistol grasps start from standby",
            RejectReason::GraspMismatch => "the grasp does not match the current formation",
            RejectReason::NothingGrasped => "nothing grasped",
            RejectReason::WrongMode => "manipulation in another finger mode than the grasp",
            RejectReason::DofNotAllowed => "this finger mode cannot move that DoF (no 2:ZR)",
            RejectReason::FormationMismatch => {
                "only the grasp's own formation (or STANDBY) releases it"
            }
            RejectReason::AlreadyGrasping => "already grasping: release first (STANDBY)",
            RejectReason::NoPistol => "trigger gestures need the pistol grip",
            RejectReason::PistolHasNoManipulation => "the pistol grip has no manipulations",
            RejectReason::PistolStartsReleased => {
                "the pistol grasp starts with the trigger released"
            }
        }
    }
}

impl fmt::Display for RejectReason {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.message())
    }
}

/// How many transitions were rejected, per [`RejectReason`].
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct RejectCounts {
    counts: [u64; RejectReason::COUNT],
}

impl RejectCounts {
    /// No rejections yet.
    pub const fn new() -> Self {
        Self {
            counts: [0; RejectReason::COUNT],
        }
    }

    /// Counts one rejection.
    pub fn record(&mut self, reason: RejectReason) {
        let c = &mut self.counts[reason.index()];
        *c = c.saturating_add(1);
    }

    /// Rejections for one reason.
    pub const fn get(&self, reason: RejectReason) -> u64 {
        self.counts[reason.index()]
    }

    /// All rejections.
    pub fn total(&self) -> u64 {
        self.counts.iter().sum()
    }

    /// The reasons with a non-zero count, with their counts.
    pub fn nonzero(&self) -> impl Iterator<Item = (RejectReason, u64)> + '_ {
        RejectReason::ALL
            .into_iter()
            .map(|r| (r, self.get(r)))
            .filter(|&(_, n)| n > 0)
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::*;

    #[test]
    fn indices_and_counts() {
        for (i, r) in RejectReason::ALL.iter().enumerate() {
            assert_eq!(r.index(), i);
            assert!(!r.message().is_empty());
        }
        let mut c = RejectCounts::default();
        c.record(RejectReason::WrongMode);
        c.record(RejectReason::WrongMode);
        c.record(RejectReason::NoPistol);
        assert_eq!(c.get(RejectReason::WrongMode), 2);
        assert_eq!(c.total(), 3);
        assert_eq!(c.nonzero().count(), 2);
        assert_eq!(
            RejectReason::NeedsFormation.to_string(),
            RejectReason::NeedsFormation.message()
        );
    }
}
