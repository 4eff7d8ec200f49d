//! What the analysis of a hand found ([`crate::analysis`]), as `taskman check-urdf` prints it:
//! its fingers, thumb and palm, and which tasks it supports ([`crate::support`]).

use engine::Vec3;
use engine::taskspace::FingerSpec;
use serde::{Deserialize, Serialize};

/// One detected finger.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FingerAnalysis {
    /// Its name (`thumb`, `index`, … when the URDF names them; else the tip link's name).
    pub name: String,
    /// Its links, from the first moving one to the tip (fixed links included).
    pub links: Vec<String>,
    /// Its movable joints, palm to tip (mimic followers included).
    pub joints: Vec<String>,
    /// Whether it is the opposing thumb.
    pub is_thumb: bool,
    /// The tip link.
    pub tip_link: String,
    /// The contact point in the tip link's frame (m).
    pub tip_point: [f32; 3],
    /// Radius of the fingertip's sphere cap (m), 0 when the tip is not round (or its tip
    /// point was given).
    #[serde(default)]
    pub tip_radius: f32,
    /// The centre of that cap in the tip link's frame (m); the tip point when not round.
    #[serde(default)]
    pub tip_centre: [f32; 3],
    /// Its independent DoF (mimic followers resolved to their leaders; shared ones counted).
    pub dof: usize,
    /// The names of those DoF joints.
    pub dof_joints: Vec<String>,
    /// Closing direction per DoF (same order): `+1`, `-1` or `0` (does not close the finger).
    pub closing: Vec<f32>,
    /// The finger's base (its first moving joint) at the rest pose, root frame (m).
    pub base: [f32; 3],
    /// The open pose of each DoF (same order): its rest value, or for a joint that closes
    /// towards the rest value (a closed parallel gripper) the other end of its range.
    pub open: Vec<f32>,
}

/// The analysis of a hand, as `taskman check-urdf` prints it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct HandAnalysis {
    /// `<robot name>`.
    pub robot: String,
    /// The palm link.
    pub palm: String,
    /// Out of the palm (root frame).
    pub palm_normal: [f32; 3],
    /// The fingers, in URDF order.
    pub fingers: Vec<FingerAnalysis>,
    /// The thumb's name, if the hand has one.
    pub thumb: Option<String>,
    /// Codes of the supported slave tasks (`GRASP3`, `3:XTP`, …).
    pub supported_tasks: Vec<String>,
    /// The refused tasks and why.
    pub refused: Vec<Refusal>,
    /// Findings that limit what the hand can do.
    pub problems: Vec<String>,
}

impl HandAnalysis {
    /// The thumb's index in [`HandAnalysis::fingers`].
    pub fn thumb_index(&self) -> Option<usize> {
        self.fingers.iter().position(|f| f.is_thumb)
    }

    /// Finger specs for [`engine::taskspace::HandChains`].
    pub fn finger_specs(&self) -> Vec<FingerSpec> {
        self.fingers
            .iter()
            .map(|f| FingerSpec {
                name: f.name.clone(),
                tip_link: f.tip_link.clone(),
                tip_offset: Vec3::from_array(if f.tip_radius > 0.0 {
                    f.tip_centre
                } else {
                    f.tip_point
                }),
                thumb: f.is_thumb,
                rolling_radius: f.tip_radius,
            })
            .collect()
    }
}

/// A refused task and the reason.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Refusal {
    /// The task code.
    pub task: String,
    /// Why the hand cannot do it.
    pub reason: String,
}
