//! Gains, thresholds and the pre-programmed approach poses of the DLR/HIT Hand II adapter.
//!
//! Every finger has three commanded joints in the order abduction, MCP flexion, PIP flexion
//! (the DIP follows the PIP 1:1 in the hand). Flexion is positive towards the palm for the
//! thumb too. As in the paper, the approach poses are static, one per finger mode and object.

use tasklib::gesture::FingerMode;

/// Finger names, in the hand's joint order.
pub const FINGERS: [&str; 5] = ["thumb", "index", "middle", "ring", "little"];
/// Joint suffixes of one finger, in command order.
pub const JOINTS: [&str; 3] = ["abd", "mcp", "pip"];

/// Targets of one finger's three joints (abduction, MCP, PIP; rad).
pub type FingerPose = [f32; 3];

/// The point each fingertip holds the object by, in its `*_tip` link frame (m): the centre of
/// the distal capsule's 9 mm end cap. It stays 9 mm from the face it touches whichever part
/// of the cap touches, so the rigid-grasp model holds as the finger rolls on the face.
pub const TIP_CONTACT: [f32; 3] = [0.0, 0.0, -TIP_RADIUS];
/// Radius of the distal capsule's end cap (m): the fingertips roll on the object with it.
pub const TIP_RADIUS: f32 = 0.009;

/// The palm normal in the palm frame (palmar side is +x in the built-in model).
pub const PALM_NORMAL: [f32; 3] = [1.0, 0.0, 0.0];

/// Closing direction of a finger's abduction, MCP and PIP joints (see
/// [`engine::taskspace::FingerReading::closing`]).
pub const CLOSING: [f32; 3] = [0.0, 1.0, 1.0];

/// How the assigned fingers approach an object: from `preshape` along a straight line in
/// joint space towards `close`, which lies beyond the expected contact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ApproachPlan {
    /// Pose of each finger (index as [`FINGERS`]) before closing; unassigned fingers stay
    /// here (out of the way, not retracted).
    pub preshape: [FingerPose; 5],
    /// Closing targets of the assigned fingers.
    pub close: [FingerPose; 5],
}

/// How far the preshape opens each flexion joint from the contact pose (rad).
pub const PRESHAPE_OPENING: f32 = 0.35;
/// How far beyond the contact pose the closing targets lie (rad): the approach never stops
/// short of the object.
pub const CLOSE_OVERSHOOT: f32 = 0.3;
/// Ring and little finger in every box plan: extended, spread away from the middle finger.
const SPREAD: [FingerPose; 2] = [[0.2, 0.0, 0.0], [0.26, 0.0, 0.0]];

fn opened(p: FingerPose) -> FingerPose {
    [
        p[0],
        (p[1] - PRESHAPE_OPENING).max(0.0),
        (p[2] - PRESHAPE_OPENING).max(0.0),
    ]
}

fn beyond(p: FingerPose) -> FingerPose {
    [p[0], p[1] + CLOSE_OVERSHOOT, p[2] + CLOSE_OVERSHOOT]
}

impl ApproachPlan {
    /// The plan for the 5 cm box placed for `mode` ([`crate::site::BoxGrasp::for_mode`]):
    /// the assigned fingers open [`PRESHAPE_OPENING`] from their contact pose and close
    /// towards [`CLOSE_OVERSHOOT`] beyond it; ring and little stay extended and spread (in
    /// 5-finger mode they follow the middle finger's flexion, [`FOLLOWERS`]); in 2-finger mode
    /// thumb and index pinch the box through its centre and the middle finger stays at its
    /// preshape, clear of the box.
    pub fn box_for(mode: FingerMode) -> ApproachPlan {
        Self::box_at(mode, &crate::site::BoxGrasp::for_mode(mode))
    }

    /// As [`ApproachPlan::box_for`], for the box placed at `site`.
    pub fn box_at(mode: FingerMode, site: &crate::site::BoxGrasp) -> ApproachPlan {
        let contact = site.contact;
        let preshape = [
            opened(contact[0]),
            opened(contact[1]),
            opened(contact[2]),
            SPREAD[0],
            SPREAD[1],
        ];
        let mut close = preshape;
        for &f in assigned_fingers(mode) {
            close[f] = beyond(contact[f]);
        }
        if mode == FingerMode::Five {
            for (k, f) in FOLLOWERS.into_iter().enumerate() {
                close[f] = [SPREAD[k][0], close[LEADER][1], close[LEADER][2]];
            }
        }
        ApproachPlan { preshape, close }
    }
}

/// Fingers (as [`FINGERS`]) that in 5-finger mode copy the middle finger's flexion targets
/// instead of closing on their own: ring and little.
pub const FOLLOWERS: [usize; 2] = [3, 4];
/// The finger the [`FOLLOWERS`] follow: the middle finger.
pub const LEADER: usize = 2;

/// Indices (as [`FINGERS`]) of the fingers a mode closes, detects contact with and moves in
/// task space; in 5-finger mode ring and little follow the middle finger ([`FOLLOWERS`]).
pub fn assigned_fingers(mode: FingerMode) -> &'static [usize] {
    match mode {
        FingerMode::Two => &[0, 1],
        FingerMode::Three | FingerMode::Five => &[0, 1, 2],
    }
}

/// Gains and thresholds of the contact-aware grasp (shared with every adapter).
pub use engine::taskspace::GraspConfig;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn box_plans_keep_unassigned_fingers_still() {
        assert_eq!(assigned_fingers(FingerMode::Three), [0, 1, 2]);
        let p = ApproachPlan::box_for(FingerMode::Three);
        assert_eq!(p.preshape[3], p.close[3], "unassigned fingers do not move");
    }
}
