//! Built-in hands, embedded in the binary, and `builtin:NAME` hand specs.

use std::path::{Path, PathBuf};

use rapier3d::math::{Pose, Rotation, Vec3};

use crate::error::{Error, Result};
use crate::model::HandModel;
use crate::urdf::{LoadOptions, load_file, load_str};

/// The URDF text of our DLR/HIT Hand II model (authored from published kinematics).
pub const DLR_HIT_HAND_URDF: &str = include_str!("../../assets/dlr_hit_hand/dlr_hit_hand.urdf");

/// The spec of the default hand.
pub const DEFAULT_HAND: &str = "builtin:dlr_hit_hand";

/// Names of the built-in hands (use as `builtin:NAME`).
pub const BUILTIN_NAMES: &[&str] = &["dlr_hit_hand"];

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
/// (the `workspace_search` example of the DLR/HIT adapter): the thumb presses the box's lower
/// front face, index and middle its upper back face.
pub const DLR_BOX_GRASP: BoxGrasp = BoxGrasp {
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

/// Loads the built-in DLR/HIT Hand II model.
pub fn dlr_hit_hand() -> Result<HandModel> {
    builtin("dlr_hit_hand")
}

/// Loads the built-in hand `name`.
pub fn builtin(name: &str) -> Result<HandModel> {
    match name {
        "dlr_hit_hand" => load_str(
            DLR_HIT_HAND_URDF,
            Path::new("builtin:dlr_hit_hand"),
            Path::new("."),
            &LoadOptions::default(),
        ),
        other => Err(Error::UnknownBuiltin(other.to_string())),
    }
}

/// Loads a hand from a spec: `builtin:NAME` or a path to a URDF file.
pub fn load_hand(spec: &str, options: &LoadOptions) -> Result<HandModel> {
    match spec.strip_prefix("builtin:") {
        Some(name) => builtin(name),
        None => load_file(&PathBuf::from(spec), options),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn builtin_hand_has_15_dof_and_5_couplings() -> Result<()> {
        let m = dlr_hit_hand()?;
        assert_eq!(m.dof_joints().len(), 15);
        assert_eq!(m.joints.iter().filter(|j| j.mimic.is_some()).count(), 5);
        assert!(m.mass_fallbacks.is_empty(), "{:?}", m.mass_fallbacks);
        assert!(m.warnings.is_empty(), "{:?}", m.warnings);
        Ok(())
    }

    #[test]
    fn unknown_builtin_is_an_error() {
        assert!(matches!(
            load_hand("builtin:nope", &LoadOptions::default()),
            Err(Error::UnknownBuiltin(_))
        ));
    }
}
