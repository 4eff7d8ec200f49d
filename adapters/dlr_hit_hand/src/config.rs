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

impl ApproachPlan {
    /// The plan for the 5 cm box in 3-finger mode: thumb, index and middle close from an open
    /// hand; ring and little stay extended, spread away from the middle finger.
    pub const BOX_3: ApproachPlan = ApproachPlan {
        preshape: [
            [0.0, 0.0, 0.0],
            [0.0, 0.0, 0.0],
            [0.0, 0.0, 0.0],
            [0.2, 0.0, 0.0],
            [0.26, 0.0, 0.0],
        ],
        close: [
            [0.0, 0.45, 0.9],
            [0.0, 0.4, 1.0],
            [0.0, 0.4, 1.0],
            [0.2, 0.0, 0.0],
            [0.26, 0.0, 0.0],
        ],
    };

    /// The plan for the 5 cm box in 2-finger mode: thumb and index close; the others stay
    /// extended (the middle finger clear of the box, ring and little spread).
    pub const BOX_2: ApproachPlan = ApproachPlan {
        preshape: Self::BOX_3.preshape,
        close: [
            [0.0, 0.45, 0.9],
            [0.0, 0.4, 1.0],
            [0.0, 0.0, 0.0],
            [0.2, 0.0, 0.0],
            [0.26, 0.0, 0.0],
        ],
    };

    /// The plan for the 5 cm box in 5-finger mode: as in 3-finger mode, with ring and little
    /// following the middle finger's flexion ([`FOLLOWERS`]).
    pub const BOX_5: ApproachPlan = ApproachPlan {
        preshape: Self::BOX_3.preshape,
        close: [
            [0.0, 0.45, 0.9],
            [0.0, 0.4, 1.0],
            [0.0, 0.4, 1.0],
            [0.2, 0.4, 1.0],
            [0.26, 0.4, 1.0],
        ],
    };

    /// The box plan of a finger mode.
    pub const fn box_for(mode: FingerMode) -> ApproachPlan {
        match mode {
            FingerMode::Two => Self::BOX_2,
            FingerMode::Three => Self::BOX_3,
            FingerMode::Five => Self::BOX_5,
        }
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
        let p = ApproachPlan::BOX_3;
        assert_eq!(p.preshape[3], p.close[3], "unassigned fingers do not move");
    }
}
