//! Checks of mimic couplings against the joints' own limits.

use crate::model::Joint;

/// How far (share of the coupled range) a mimic follower may leave its own limits before
/// the loader warns ([`range_warnings`]).
const SLACK: f32 = 0.1;

/// A warning per mimic follower that its coupling drives out of its own limits over its
/// leader's range (by more than [`SLACK`] of the coupled span): a left hand mirrored from a
/// right one with a multiplier's sign left as it was moves the follower the other way than
/// its limits say. Such a follower stops at its limits, its leader goes on
/// ([`crate::kinematics::Coupling`]).
pub(super) fn range_warnings(joints: &[Joint]) -> Vec<String> {
    joints
        .iter()
        .filter_map(|j| {
            let m = j.mimic?;
            let leader = joints.get(m.leader)?;
            let (lo, hi) = (leader.lower, leader.upper);
            if !(lo.is_finite() && hi.is_finite() && j.lower.is_finite() && j.upper.is_finite()) {
                return None;
            }
            let beyond = |multiplier: f32| {
                let (a, b) = (multiplier * lo + m.offset, multiplier * hi + m.offset);
                let (from, to) = (a.min(b), a.max(b));
                let excess = (j.lower - from).max(to - j.upper);
                (excess > SLACK * (to - from)).then_some((from, to, excess))
            };
            let (from, to, excess) = beyond(m.multiplier)?;
            let hint = if beyond(-m.multiplier).is_none() {
                format!(
                    " (a multiplier of {} would keep it inside them)",
                    -m.multiplier
                )
            } else {
                String::new()
            };
            // The leader positions over which the follower stays inside its limits.
            let (a, b) = (
                (j.lower - m.offset) / m.multiplier,
                (j.upper - m.offset) / m.multiplier,
            );
            // (+ 0.0: no "-0.000" in the message.)
            let (a, b) = (a.min(b).max(lo) + 0.0, a.max(b).min(hi) + 0.0);
            let stops = if b - a > 1e-3 * (hi - lo) {
                format!(
                    "it follows while \"{}\" is in [{a:.3}, {b:.3}] and stops at its limits \
                     beyond, while \"{}\" goes on",
                    leader.name, leader.name
                )
            } else {
                let rest = (m.multiplier * (lo + hi) * 0.5 + m.offset)
                    .max(j.lower)
                    .min(j.upper);
                format!(
                    "it stops at its limits: it rests at {rest} while \"{}\" moves",
                    leader.name
                )
            };
            Some(format!(
                "joint \"{}\" mimic: {} × \"{}\" over its range [{lo}, {hi}] gives [{from}, {to}], \
                 {excess:.3} beyond the joint's own limits [{}, {}]{hint}; {stops}",
                j.name, m.multiplier, leader.name, j.lower, j.upper
            ))
        })
        .collect()
}
