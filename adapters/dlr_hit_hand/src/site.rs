//! Where the built-in hand grasps: the 5 cm box placements its approach plans are made for,
//! one for the 3- and 5-finger grasp and one for the 2-finger pinch.

use engine::{Pose, Rotation, Vec3};
use tasklib::gesture::FingerMode;

/// A grasp of a box by the built-in hand: where the box sits and the joint values of thumb,
/// index and middle when the assigned fingertip caps touch it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BoxGrasp {
    /// Box edge (m).
    pub size: f32,
    /// Box centre in the palm frame (m).
    pub centre: [f32; 3],
    /// Box orientation: `yaw` about the palm's z after `pitch` about its y (rad).
    pub yaw: f32,
    /// See `yaw`.
    pub pitch: f32,
    /// Joint values `[abduction, MCP, PIP]` of thumb, index and middle at contact (rad); in
    /// the pinch, the middle finger's entry is the pose it waits near, clear of the box.
    pub contact: [[f32; 3]; 3],
}

impl BoxGrasp {
    /// The box's pose in the palm frame.
    pub fn pose(&self) -> Pose {
        Pose::from_parts(
            Vec3::from_array(self.centre),
            Rotation::from_rotation_z(self.yaw) * Rotation::from_rotation_y(self.pitch),
        )
    }

    /// The placement `mode`'s grasp is made for: [`BOX_PINCH`] with two fingers, else
    /// [`BOX_GRASP`].
    pub fn for_mode(mode: FingerMode) -> BoxGrasp {
        match mode {
            FingerMode::Two => BOX_PINCH,
            FingerMode::Three | FingerMode::Five => BOX_GRASP,
        }
    }
}

/// The built-in DLR/HIT Hand II's 3-finger grasp of a 5 cm box with the largest task-space
/// workspace (`workspace_search --place`): the thumb presses the box's lower front face,
/// index and middle its upper back face. The 5-finger grasp adds ring and little to it.
pub const BOX_GRASP: BoxGrasp = BoxGrasp {
    size: 0.05,
    centre: [0.08239, 0.02415, 0.16501],
    yaw: 0.01297,
    pitch: 0.4699,
    contact: [
        [0.0627, 0.4658, 0.6597],
        [-0.0028, 0.2054, 0.6157],
        [-0.0082, 0.1948, 0.7647],
    ],
};

/// The built-in hand's 2-finger pinch of the 5 cm box: thumb and index press opposite faces
/// through the box's centre (so gravity hardly turns it about the pinch axis). The box sits
/// turned 9° about the palm's z and tilted 6° more than at [`BOX_GRASP`], 15 mm towards the
/// index and 10 mm out from the palm, where the two fingers' ±15° abductions share its
/// sideways travel: Y-translation spans 1.4× Table IV in the simulated hand, from 0.96× at
/// [`BOX_GRASP`].
///
/// Found in two stages, climbing from the best so far: `workspace_search --two --candidates`
/// (kinematics, `COS_MIN=0.45 SPAN=1`: the pinch through the centre, pads facing each other,
/// every DoF's span) proposes placements around it, and `pinch_search` (the `headless`
/// crate's example) pinches each in the simulated workcell under gravity, at its placement
/// and at 5 jittered copies, keeping the one whose least span share over the copies is
/// largest. A pinch this near its limits is chaotic: a placement good only to its last digit
/// drops the box at the next one.
pub const BOX_PINCH: BoxGrasp = BoxGrasp {
    size: 0.05,
    centre: [0.09261, 0.03891, 0.16197],
    yaw: -0.13931,
    pitch: 0.58183,
    contact: [
        [0.09630, 0.26233, 0.72705],
        [-0.08295, 0.42776, 0.43841],
        // The middle finger waits straight, clear of the box.
        [0.0, 0.0, 0.0],
    ],
};
