//! The loaded description of a robot hand: links, joints, shapes, resolved meshes.
//!
//! Built by [`crate::urdf::load_file`] (or [`crate::builtin`]); consumed by the simulation and by
//! `taskman check-urdf`. Everything is already validated: indices are in range, numbers are
//! finite, axes are unit length, the joint graph is a tree.

use std::collections::BTreeMap;
use std::path::PathBuf;
use std::sync::Arc;

use rapier3d::math::{Pose, Vec3};

/// A robot hand model (a URDF after validation and mesh loading).
#[derive(Debug, Clone)]
pub struct HandModel {
    /// The `<robot name>`.
    pub name: String,
    /// Where it came from: a file path, or `builtin:NAME`.
    pub source: PathBuf,
    /// All links, in file order.
    pub links: Vec<Link>,
    /// All joints, in file order.
    pub joints: Vec<Joint>,
    /// Index of the root link (the palm or base).
    pub root: usize,
    /// Non-fatal findings (ignored joint types, hull approximations, …).
    pub warnings: Vec<String>,
    /// Names of the links whose mass came from the fallback (see [`crate::urdf`]).
    pub mass_fallbacks: Vec<String>,
    /// Mesh file formats used, by lower-case extension → number of references.
    pub mesh_formats: BTreeMap<String, usize>,
}

/// One link.
#[derive(Debug, Clone)]
pub struct Link {
    /// Link name.
    pub name: String,
    /// Joint whose child this link is (`None` for the root).
    pub parent_joint: Option<usize>,
    /// Joints whose parent this link is.
    pub child_joints: Vec<usize>,
    /// Mass properties; `None` when the URDF gives no usable inertia (fallback applies).
    pub inertial: Option<Inertial>,
    /// Visual shapes, in the link frame.
    pub visuals: Vec<Shape>,
    /// Collision shapes, in the link frame.
    pub collisions: Vec<Shape>,
}

/// Mass properties of a link as written in the URDF.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Inertial {
    /// Mass in kg.
    pub mass: f32,
    /// Frame of the centre of mass (and of the inertia tensor) in the link frame.
    pub origin: Pose,
    /// Inertia tensor entries `[ixx, ixy, ixz, iyy, iyz, izz]` (kg·m²) in `origin`'s frame.
    pub inertia: [f32; 6],
}

/// A visual or collision shape.
#[derive(Debug, Clone)]
pub struct Shape {
    /// Pose in the link frame.
    pub origin: Pose,
    /// The geometry.
    pub geometry: Geometry,
    /// RGBA colour (URDF material, else the mesh's own material), if any.
    pub color: Option<[f32; 4]>,
}

/// Shape geometry. Lengths in metres.
#[derive(Debug, Clone)]
pub enum Geometry {
    /// A box with the given half extents.
    Box {
        /// Half extents along x, y, z.
        half_extents: Vec3,
    },
    /// A cylinder along z.
    Cylinder {
        /// Radius.
        radius: f32,
        /// Full length along z.
        length: f32,
    },
    /// A capsule along z (length between the cap centres).
    Capsule {
        /// Radius.
        radius: f32,
        /// Length of the cylindrical part along z.
        length: f32,
    },
    /// A sphere.
    Sphere {
        /// Radius.
        radius: f32,
    },
    /// A triangle mesh (scale and node transforms already applied).
    Mesh(Arc<MeshData>),
}

/// A loaded mesh.
#[derive(Debug, Clone)]
pub struct MeshData {
    /// The resolved file.
    pub path: PathBuf,
    /// Lower-case file extension (`stl`, `obj`, `dae`, `glb`, …).
    pub format: String,
    /// Sub-meshes (one per material or glTF primitive).
    pub parts: Vec<MeshPart>,
}

impl MeshData {
    /// All vertices of all parts.
    pub fn all_vertices(&self) -> impl Iterator<Item = Vec3> + '_ {
        self.parts
            .iter()
            .flat_map(|p| p.vertices.iter().map(|v| Vec3::from_array(*v)))
    }
}

/// One part of a mesh.
#[derive(Debug, Clone, Default)]
pub struct MeshPart {
    /// Vertex positions in the mesh frame (metres, scaled).
    pub vertices: Vec<[f32; 3]>,
    /// Triangles as vertex indices.
    pub triangles: Vec<[u32; 3]>,
    /// Diffuse colour of the part's material, if any.
    pub color: Option<[f32; 4]>,
}

/// Joint type after normalisation.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JointKind {
    /// Hinge with limits.
    Revolute,
    /// Hinge without limits.
    Continuous,
    /// Slider with limits.
    Prismatic,
    /// Rigid connection (merged into the parent body in simulation).
    Fixed,
    /// Any other URDF type (floating, planar, spherical): simulated as fixed, with a warning.
    Unsupported,
}

impl JointKind {
    /// The URDF type name.
    pub fn urdf_name(self) -> &'static str {
        match self {
            JointKind::Revolute => "revolute",
            JointKind::Continuous => "continuous",
            JointKind::Prismatic => "prismatic",
            JointKind::Fixed => "fixed",
            JointKind::Unsupported => "unsupported",
        }
    }
}

/// A mimic coupling: `q = multiplier · q_leader + offset`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mimic {
    /// Index of the leader joint.
    pub leader: usize,
    /// Multiplier (default 1).
    pub multiplier: f32,
    /// Offset (default 0).
    pub offset: f32,
}

/// One joint.
#[derive(Debug, Clone)]
pub struct Joint {
    /// Joint name.
    pub name: String,
    /// Normalised type.
    pub kind: JointKind,
    /// The URDF type as written (for reports: `floating`, `planar`, …).
    pub urdf_type: String,
    /// Parent link index.
    pub parent: usize,
    /// Child link index.
    pub child: usize,
    /// Pose of the joint frame (= child link frame at q = 0) in the parent link frame.
    pub origin: Pose,
    /// Unit axis in the joint frame.
    pub axis: Vec3,
    /// Lower limit (rad or m); `-inf` for continuous joints.
    pub lower: f32,
    /// Upper limit (rad or m); `+inf` for continuous joints.
    pub upper: f32,
    /// Effort limit (N·m or N); 0 when the URDF gives none.
    pub effort: f32,
    /// Velocity limit (rad/s or m/s); 0 when the URDF gives none.
    pub velocity: f32,
    /// Viscous damping from `<dynamics>`.
    pub damping: f32,
    /// Mimic coupling, if the joint follows another.
    pub mimic: Option<Mimic>,
    /// True when `lower == upper` on a revolute or prismatic joint: simulated as fixed at `lower`.
    pub locked: bool,
}

impl Joint {
    /// Whether the joint moves at all (revolute, continuous or prismatic, not locked).
    pub fn is_movable(&self) -> bool {
        matches!(
            self.kind,
            JointKind::Revolute | JointKind::Continuous | JointKind::Prismatic
        ) && !self.locked
    }

    /// Whether the joint is an independent degree of freedom (movable and not a mimic follower).
    pub fn is_dof(&self) -> bool {
        self.is_movable() && self.mimic.is_none()
    }

    /// Whether the joint is prismatic.
    pub fn is_prismatic(&self) -> bool {
        self.kind == JointKind::Prismatic
    }

    /// Pose of the child link in the parent link frame at joint position `q`.
    pub fn child_pose(&self, q: f32) -> Pose {
        match self.kind {
            JointKind::Revolute | JointKind::Continuous => {
                self.origin
                    * Pose::from_rotation(rapier3d::math::Rotation::from_axis_angle(self.axis, q))
            }
            JointKind::Prismatic => self.origin * Pose::from_translation(self.axis * q),
            JointKind::Fixed | JointKind::Unsupported => self.origin,
        }
    }
}

impl HandModel {
    /// Index of the link named `name`.
    pub fn link_index(&self, name: &str) -> Option<usize> {
        self.links.iter().position(|l| l.name == name)
    }

    /// Index of the joint named `name`.
    pub fn joint_index(&self, name: &str) -> Option<usize> {
        self.joints.iter().position(|j| j.name == name)
    }

    /// Indices of the independent DoF joints, in file order (the command order).
    pub fn dof_joints(&self) -> Vec<usize> {
        (0..self.joints.len())
            .filter(|&j| self.joints[j].is_dof())
            .collect()
    }

    /// Joint counts by URDF type name.
    pub fn joint_type_counts(&self) -> BTreeMap<String, usize> {
        let mut m = BTreeMap::new();
        for j in &self.joints {
            *m.entry(j.urdf_type.clone()).or_insert(0) += 1;
        }
        m
    }

    /// The chain of a mimic follower resolved to its independent leader:
    /// `(leader, multiplier, offset)` with `q = multiplier · q_leader + offset`.
    /// Returns `None` for joints that are not mimic followers.
    pub fn resolved_mimic(&self, joint: usize) -> Option<(usize, f32, f32)> {
        let mut m = self.joints.get(joint)?.mimic?;
        let (mut mul, mut off) = (m.multiplier, m.offset);
        // Validation guarantees the mimic graph is acyclic; bound the walk anyway.
        for _ in 0..self.joints.len() {
            match self.joints[m.leader].mimic {
                Some(next) => {
                    off += mul * next.offset;
                    mul *= next.multiplier;
                    m = next;
                }
                None => return Some((m.leader, mul, off)),
            }
        }
        None
    }

    /// Links in depth-first order from the root (parents before children).
    pub fn links_topological(&self) -> Vec<usize> {
        let mut order = Vec::with_capacity(self.links.len());
        let mut stack = vec![self.root];
        while let Some(l) = stack.pop() {
            order.push(l);
            for &j in self.links[l].child_joints.iter().rev() {
                stack.push(self.joints[j].child);
            }
        }
        order
    }
}
