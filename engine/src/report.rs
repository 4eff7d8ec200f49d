//! What `taskman check-urdf` reports about a loaded hand.

use std::collections::BTreeMap;

use serde::Serialize;

use crate::model::{Geometry, HandModel, Shape};

/// One mimic coupling as reported.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct MimicReport {
    /// Follower joint.
    pub joint: String,
    /// Leader joint (as written).
    pub leader: String,
    /// Multiplier.
    pub multiplier: f32,
    /// Offset.
    pub offset: f32,
}

/// Summary of a loaded URDF.
#[derive(Debug, Clone, Serialize)]
pub struct UrdfReport {
    /// Where the model came from.
    pub file: String,
    /// `<robot name>`.
    pub robot: String,
    /// Number of links.
    pub links: usize,
    /// Number of joints.
    pub joints: usize,
    /// Joints by URDF type.
    pub joint_types: BTreeMap<String, usize>,
    /// Mimic couplings.
    pub mimic: Vec<MimicReport>,
    /// Independent DoF: revolute, continuous and prismatic joints that are not mimic
    /// followers (locked joints included, as the URDF declares them movable).
    pub dof: usize,
    /// DoF free in simulation (`dof` minus the locked joints): the commanded joints.
    pub free_dof: usize,
    /// Free DoF joint names (command order).
    pub dof_joints: Vec<String>,
    /// Locked joints (lower == upper).
    pub locked: Vec<String>,
    /// Visual shapes by kind (`box`, `cylinder`, `sphere`, `capsule`, or mesh extension).
    pub visual: BTreeMap<String, usize>,
    /// Collision shapes by kind.
    pub collision: BTreeMap<String, usize>,
    /// Mesh references by file format.
    pub mesh_formats: BTreeMap<String, usize>,
    /// Links that use the mass fallback.
    pub mass_fallbacks: Vec<String>,
    /// Non-fatal findings.
    pub warnings: Vec<String>,
}

fn kind(s: &Shape) -> String {
    match &s.geometry {
        Geometry::Box { .. } => "box".into(),
        Geometry::Cylinder { .. } => "cylinder".into(),
        Geometry::Capsule { .. } => "capsule".into(),
        Geometry::Sphere { .. } => "sphere".into(),
        Geometry::Mesh(m) => m.format.clone(),
    }
}

impl UrdfReport {
    /// Builds the report of `model`.
    pub fn new(model: &HandModel) -> Self {
        let mut visual = BTreeMap::new();
        let mut collision = BTreeMap::new();
        for l in &model.links {
            for s in &l.visuals {
                *visual.entry(kind(s)).or_insert(0) += 1;
            }
            for s in &l.collisions {
                *collision.entry(kind(s)).or_insert(0) += 1;
            }
        }
        let mut warnings = model.warnings.clone();
        if collision.values().sum::<usize>() > 0
            && collision.keys().any(|k| k.len() == 3 && k != "box")
        {
            warnings.push("collision meshes are simulated as their convex hulls".into());
        }
        let dofs = model.dof_joints();
        Self {
            file: model.source.display().to_string(),
            robot: model.name.clone(),
            links: model.links.len(),
            joints: model.joints.len(),
            joint_types: model.joint_type_counts(),
            mimic: model
                .joints
                .iter()
                .filter_map(|j| {
                    j.mimic.map(|m| MimicReport {
                        joint: j.name.clone(),
                        leader: model.joints[m.leader].name.clone(),
                        multiplier: m.multiplier,
                        offset: m.offset,
                    })
                })
                .collect(),
            dof: model
                .joints
                .iter()
                .filter(|j| j.mimic.is_none() && (j.is_movable() || j.locked))
                .count(),
            free_dof: dofs.len(),
            dof_joints: dofs.iter().map(|&j| model.joints[j].name.clone()).collect(),
            locked: model
                .joints
                .iter()
                .filter(|j| j.locked)
                .map(|j| j.name.clone())
                .collect(),
            visual,
            collision,
            mesh_formats: model.mesh_formats.clone(),
            mass_fallbacks: model.mass_fallbacks.clone(),
            warnings,
        }
    }
}
