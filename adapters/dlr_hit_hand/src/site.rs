//! Where the built-in hand grasps: the 5 cm box placement its approach plans are made for.

use engine::{Pose, Rotation, Vec3};

/// A three-finger grasp of a box by the built-in hand: where the box sits and the joint values
/// of thumb, index and middle when their fingertip caps touch it.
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
    /// Joint values `[abduction, MCP, PIP]` of thumb, index and middle at contact (rad).
    pub contact: [[f32; 3]; 3],
    /// Thumb and index joint values in the 2-finger grasp of the same box (rad): they pinch it
    /// through its centre, so gravity does not turn it about the pinch axis.
    pub two: [[f32; 3]; 2],
}

impl BoxGrasp {
    /// The box's pose in the palm frame.
    pub fn pose(&self) -> Pose {
        Pose::from_parts(
            Vec3::from_array(self.centre),
            Rotation::from_rotation_z(self.yaw) * Rotation::from_rotation_y(self.pitch),
        )
    }
}

/// The built-in DLR/HIT Hand II's grasp of a 5 cm box with the largest task-space workspace
/// (the `workspace_search` example): the thumb presses the box's lower front face, index and
/// middle its upper back face.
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
    two: [[0.0576, 0.4450, 0.6923], [0.1778, 0.1887, 0.6374]],
};
