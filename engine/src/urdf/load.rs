//! URDF parsing (urdf-rs) and validation into a [`HandModel`].

use std::collections::{BTreeMap, HashMap};
use std::path::{Path, PathBuf};
use std::sync::Arc;

use rapier3d::math::{Pose, Rotation, Vec3};

use super::mesh::load_mesh;
use super::resolve::resolve_mesh_uri;
use super::xml;
use crate::error::{Error, Result};
use crate::file::{MAX_COORDINATE_M, MAX_MIMIC_DEPTH, MAX_URDF_BYTES, read_text_bounded};
use crate::model::{Geometry, HandModel, Inertial, Joint, JointKind, Link, MeshData, Mimic, Shape};

/// Options for loading a URDF.
#[derive(Debug, Clone, Default)]
pub struct LoadOptions {
    /// `package://NAME` → folder overrides, consulted before walking up from the URDF.
    pub package_overrides: HashMap<String, PathBuf>,
    /// Skip loading visual meshes (collision meshes are always loaded). Visual mesh files
    /// must still exist.
    pub skip_visual_meshes: bool,
}

/// Loads and validates the URDF file at `path` (at most [`MAX_URDF_BYTES`]; the other limits
/// are listed in [`crate::file`]).
pub fn load_file(path: &Path, options: &LoadOptions) -> Result<HandModel> {
    let text = read_text_bounded(path, "URDF", MAX_URDF_BYTES)?;
    let dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
    load_str(&text, path, &dir, options)
}

/// URDF text written in a test, loaded as `name` with default options (meshes against `.`).
#[cfg(test)]
pub(crate) fn load_test_str(text: &str, name: &str) -> Result<HandModel> {
    load_str(
        text,
        Path::new(name),
        Path::new("."),
        &LoadOptions::default(),
    )
}

/// Loads and validates URDF text. `source` names it in errors; meshes resolve against `dir`.
/// The text is checked against the limits of [`crate::file`] (nesting, node, link and joint
/// counts) and for a `<robot>` root before urdf-rs sees it.
pub fn load_str(text: &str, source: &Path, dir: &Path, options: &LoadOptions) -> Result<HandModel> {
    let pre = xml::check(text, source)?;
    let robot = urdf_rs::read_from_string(text).map_err(|e| Error::Xml {
        path: source.to_path_buf(),
        message: e.to_string(),
    })?;
    Builder {
        source,
        dir,
        options,
        meshes: HashMap::new(),
        warnings: pre.warnings,
        lines: pre.lines,
    }
    .build(&robot)
}

struct Builder<'a> {
    source: &'a Path,
    dir: &'a Path,
    options: &'a LoadOptions,
    meshes: HashMap<(PathBuf, [u32; 3]), Arc<MeshData>>,
    warnings: Vec<String>,
    /// `link "name"` / `joint "name"` → 1-based line of the element.
    lines: HashMap<String, u32>,
}

fn f(x: f64) -> f32 {
    x as f32
}

impl Builder<'_> {
    fn err(&self, element: impl Into<String>, message: impl Into<String>) -> Error {
        let element = element.into();
        // `link "palm" collision 0` → the line of `link "palm"`.
        let key = element
            .match_indices('"')
            .nth(1)
            .map_or(element.as_str(), |(i, _)| &element[..=i]);
        Error::Urdf {
            path: self.source.to_path_buf(),
            line: self.lines.get(key).copied().unwrap_or(0),
            element,
            message: message.into(),
        }
    }

    /// Every value finite and within `f32` (what the simulation computes in); errors quote
    /// the values as a URDF attribute lists them.
    fn finite(&self, element: &str, what: &str, values: &[f64]) -> Result<()> {
        match values
            .iter()
            .find(|v| !(v.is_finite() && f(**v).is_finite()))
        {
            None => Ok(()),
            Some(bad) => Err(self.err(
                element,
                format!(
                    "{what} \"{}\": {} is not a finite number within ±3.4e38",
                    listed(values),
                    number(*bad)
                ),
            )),
        }
    }

    fn pose(&self, element: &str, p: &urdf_rs::Pose) -> Result<Pose> {
        self.finite(element, "origin xyz", &p.xyz.0)?;
        self.finite(element, "origin rpy", &p.rpy.0)?;
        if let Some(bad) = p.xyz.0.iter().find(|v| v.abs() > MAX_COORDINATE_M) {
            return Err(self.err(
                element,
                format!(
                    "origin xyz \"{}\": {} m is beyond ±{MAX_COORDINATE_M} m",
                    listed(&p.xyz.0),
                    number(*bad)
                ),
            ));
        }
        let [x, y, z] = p.xyz.0;
        let [r, pi, yaw] = p.rpy.0;
        // URDF rpy: fixed-axis X, then Y, then Z, i.e. R = Rz(yaw)·Ry(pitch)·Rx(roll).
        let rot = Rotation::from_euler(rapier3d::glamx::EulerRot::ZYX, f(yaw), f(pi), f(r));
        Ok(Pose::from_parts(Vec3::new(f(x), f(y), f(z)), rot))
    }

    fn build(mut self, robot: &urdf_rs::Robot) -> Result<HandModel> {
        let mut link_index = HashMap::new();
        for (i, l) in robot.links.iter().enumerate() {
            if link_index.insert(l.name.as_str(), i).is_some() {
                return Err(self.err(format!("link \"{}\"", l.name), "duplicate link name"));
            }
        }
        if robot.links.is_empty() {
            return Err(self.err("robot", "no links"));
        }
        let materials: HashMap<&str, [f32; 4]> = robot
            .materials
            .iter()
            .filter_map(|m| m.color.as_ref().map(|c| (m.name.as_str(), rgba(&c.rgba.0))))
            .collect();
        let mut mesh_formats = BTreeMap::new();
        let mut links = Vec::with_capacity(robot.links.len());
        let mut mass_fallbacks = Vec::new();
        for l in &robot.links {
            let link = self.link(l, &materials, &mut mesh_formats)?;
            if link.inertial.is_none() {
                mass_fallbacks.push(link.name.clone());
            }
            links.push(link);
        }
        let mut joint_index = HashMap::new();
        for (i, j) in robot.joints.iter().enumerate() {
            if joint_index.insert(j.name.as_str(), i).is_some() {
                return Err(self.err(format!("joint \"{}\"", j.name), "duplicate joint name"));
            }
        }
        let mut joints = Vec::with_capacity(robot.joints.len());
        for (ji, j) in robot.joints.iter().enumerate() {
            let joint = self.joint(j, &link_index, &joint_index)?;
            let child = &mut links[joint.child];
            if let Some(other) = child.parent_joint {
                return Err(self.err(
                    format!("joint \"{}\"", j.name),
                    format!(
                        "link \"{}\" already has parent joint \"{}\" (a link may have one parent)",
                        j.child.link, robot.joints[other].name
                    ),
                ));
            }
            child.parent_joint = Some(ji);
            links[joint.parent].child_joints.push(ji);
            joints.push(joint);
        }
        let root = self.find_root(&links, &joints)?;
        self.check_mimic_chains(&joints)?;
        self.warnings.extend(super::mimic::range_warnings(&joints));
        Ok(HandModel {
            name: robot.name.clone(),
            source: self.source.to_path_buf(),
            links,
            joints,
            root,
            warnings: self.warnings,
            mass_fallbacks,
            mesh_formats,
        })
    }

    fn find_root(&self, links: &[Link], joints: &[Joint]) -> Result<usize> {
        let roots: Vec<usize> = (0..links.len())
            .filter(|&l| links[l].parent_joint.is_none())
            .collect();
        let root = match roots.as_slice() {
            [r] => *r,
            [] => {
                let j = joints.first().map(|j| j.name.as_str()).unwrap_or("?");
                return Err(self.err(
                    format!("joint \"{j}\""),
                    "the joint graph has a cycle (every link has a parent, so there is no root)",
                ));
            }
            many => {
                let names: Vec<String> = many
                    .iter()
                    .map(|&l| format!("\"{}\"", links[l].name))
                    .collect();
                return Err(self.err(
                    format!("link {}", names.join(", link ")),
                    format!(
                        "{} root links (links with no parent joint); a hand has one",
                        many.len()
                    ),
                ));
            }
        };
        // Every link reachable from the root, else the rest form a cycle.
        let mut seen = vec![false; links.len()];
        let mut stack = vec![root];
        while let Some(l) = stack.pop() {
            if std::mem::replace(&mut seen[l], true) {
                continue;
            }
            stack.extend(links[l].child_joints.iter().map(|&j| joints[j].child));
        }
        if let Some(l) = (0..links.len()).find(|&l| !seen[l]) {
            let j = links[l]
                .parent_joint
                .map(|j| joints[j].name.as_str())
                .unwrap_or("?");
            return Err(self.err(
                format!("joint \"{j}\""),
                format!(
                    "the joint graph has a cycle through link \"{}\"",
                    links[l].name
                ),
            ));
        }
        Ok(root)
    }

    /// No mimic cycles and no mimic chain (a mimic joint following a mimic joint …) longer
    /// than [`MAX_MIMIC_DEPTH`]: at most that many steps per joint, so linear in the joints.
    fn check_mimic_chains(&self, joints: &[Joint]) -> Result<()> {
        for (i, j) in joints.iter().enumerate() {
            let mut cur = i;
            for _ in 0..=MAX_MIMIC_DEPTH {
                match joints[cur].mimic {
                    Some(m) => cur = m.leader,
                    None => break,
                }
                if cur == i {
                    return Err(self.err(format!("joint \"{}\" mimic", j.name), "mimic cycle"));
                }
            }
            if joints[cur].mimic.is_some() {
                return Err(self.err(
                    format!("joint \"{}\" mimic", j.name),
                    format!(
                        "a chain of more than {MAX_MIMIC_DEPTH} mimic joints following each other \
                         (or a mimic cycle)"
                    ),
                ));
            }
        }
        Ok(())
    }

    fn joint(
        &mut self,
        j: &urdf_rs::Joint,
        links: &HashMap<&str, usize>,
        joints: &HashMap<&str, usize>,
    ) -> Result<Joint> {
        let el = format!("joint \"{}\"", j.name);
        let parent = *links
            .get(j.parent.link.as_str())
            .ok_or_else(|| self.err(&el, format!("unknown parent link \"{}\"", j.parent.link)))?;
        let child = *links
            .get(j.child.link.as_str())
            .ok_or_else(|| self.err(&el, format!("unknown child link \"{}\"", j.child.link)))?;
        if parent == child {
            return Err(self.err(&el, "parent and child are the same link (a cycle)"));
        }
        let origin = self.pose(&el, &j.origin)?;
        self.finite(&el, "axis xyz", &j.axis.xyz.0)?;
        let [ax, ay, az] = j.axis.xyz.0;
        let axis = Vec3::new(f(ax), f(ay), f(az));
        let (kind, urdf_type) = match j.joint_type {
            urdf_rs::JointType::Revolute => (JointKind::Revolute, "revolute"),
            urdf_rs::JointType::Continuous => (JointKind::Continuous, "continuous"),
            urdf_rs::JointType::Prismatic => (JointKind::Prismatic, "prismatic"),
            urdf_rs::JointType::Fixed => (JointKind::Fixed, "fixed"),
            urdf_rs::JointType::Floating => (JointKind::Unsupported, "floating"),
            urdf_rs::JointType::Planar => (JointKind::Unsupported, "planar"),
            urdf_rs::JointType::Spherical => (JointKind::Unsupported, "spherical"),
        };
        if kind == JointKind::Unsupported {
            self.warnings
                .push(format!("{el}: type {urdf_type} is simulated as fixed"));
        }
        let movable = matches!(
            kind,
            JointKind::Revolute | JointKind::Continuous | JointKind::Prismatic
        );
        let axis = if movable {
            let n = axis.length();
            if n < 1e-9 {
                return Err(self.err(&el, "axis has zero length"));
            }
            if (n - 1.0).abs() > 1e-4 {
                self.warnings
                    .push(format!("{el}: axis normalised (length {n})"));
            }
            axis / n
        } else {
            Vec3::X
        };
        let lim = &j.limit;
        self.finite(&el, "limit", &[lim.effort, lim.velocity])?;
        let (lower, upper) = if kind == JointKind::Continuous {
            (f32::NEG_INFINITY, f32::INFINITY)
        } else {
            self.finite(&el, "limit lower/upper", &[lim.lower, lim.upper])?;
            (f(lim.lower), f(lim.upper))
        };
        if lower > upper {
            return Err(self.err(&el, format!("limit lower {lower} > upper {upper}")));
        }
        let locked = matches!(kind, JointKind::Revolute | JointKind::Prismatic) && lower == upper;
        let damping = match &j.dynamics {
            Some(d) => {
                self.finite(&el, "dynamics", &[d.damping, d.friction])?;
                f(d.damping).max(0.0)
            }
            None => 0.0,
        };
        let mimic = match &j.mimic {
            None => None,
            Some(m) => {
                let leader = *joints.get(m.joint.as_str()).ok_or_else(|| {
                    self.err(
                        format!("{el} mimic"),
                        format!("unknown leader joint \"{}\"", m.joint),
                    )
                })?;
                let multiplier = m.multiplier.unwrap_or(1.0);
                let offset = m.offset.unwrap_or(0.0);
                self.finite(
                    &format!("{el} mimic"),
                    "multiplier/offset",
                    &[multiplier, offset],
                )?;
                Some(Mimic {
                    leader,
                    multiplier: f(multiplier),
                    offset: f(offset),
                })
            }
        };
        Ok(Joint {
            name: j.name.clone(),
            kind,
            urdf_type: urdf_type.to_string(),
            parent,
            child,
            origin,
            axis,
            lower,
            upper,
            effort: f(lim.effort).max(0.0),
            velocity: f(lim.velocity).max(0.0),
            damping,
            mimic: if movable { mimic } else { None },
            locked,
        })
    }

    fn link(
        &mut self,
        l: &urdf_rs::Link,
        materials: &HashMap<&str, [f32; 4]>,
        formats: &mut BTreeMap<String, usize>,
    ) -> Result<Link> {
        let el = format!("link \"{}\"", l.name);
        let inertial = self.inertial(&format!("{el} inertial"), &l.inertial)?;
        let mut visuals = Vec::with_capacity(l.visual.len());
        for (i, v) in l.visual.iter().enumerate() {
            let el = format!("{el} visual {i}");
            let color = v.material.as_ref().and_then(|m| {
                m.color
                    .as_ref()
                    .map(|c| rgba(&c.rgba.0))
                    .or_else(|| materials.get(m.name.as_str()).copied())
            });
            let skip = self.options.skip_visual_meshes;
            let origin = self.pose(&el, &v.origin)?;
            let geometry = self.geometry(&el, &v.geometry, skip, formats)?;
            let color = color.or_else(|| mesh_color(&geometry));
            visuals.push(Shape {
                origin,
                geometry,
                color,
            });
        }
        let mut collisions = Vec::with_capacity(l.collision.len());
        for (i, c) in l.collision.iter().enumerate() {
            let el = format!("{el} collision {i}");
            let origin = self.pose(&el, &c.origin)?;
            let geometry = self.geometry(&el, &c.geometry, false, formats)?;
            collisions.push(Shape {
                origin,
                geometry,
                color: None,
            });
        }
        Ok(Link {
            name: l.name.clone(),
            parent_joint: None,
            child_joints: Vec::new(),
            inertial,
            visuals,
            collisions,
        })
    }

    fn inertial(&mut self, el: &str, i: &urdf_rs::Inertial) -> Result<Option<Inertial>> {
        let origin = self.pose(el, &i.origin)?;
        let t = &i.inertia;
        let tensor = [t.ixx, t.ixy, t.ixz, t.iyy, t.iyz, t.izz];
        self.finite(el, "mass", &[i.mass.value])?;
        self.finite(el, "inertia", &tensor)?;
        if i.mass.value < 0.0 {
            return Err(self.err(el, format!("negative mass {}", i.mass.value)));
        }
        for (name, v) in [("ixx", t.ixx), ("iyy", t.iyy), ("izz", t.izz)] {
            if v < 0.0 {
                return Err(self.err(
                    el,
                    format!("inertia {name} = {v} is negative (a moment of inertia is ≥ 0)"),
                ));
            }
        }
        // No or zero inertia (or mass): the fallback in `hand::link_mass` applies.
        if i.mass.value <= 0.0 || (t.ixx <= 0.0 && t.iyy <= 0.0 && t.izz <= 0.0) {
            return Ok(None);
        }
        let (a, b, c) = (t.ixx, t.iyy, t.izz);
        let slack = 1e-6 * (a + b + c);
        if a + b + slack < c || b + c + slack < a || a + c + slack < b {
            self.warnings.push(format!(
                "{el}: inertia ixx = {a}, iyy = {b}, izz = {c} violate the triangle inequality \
                 (no real body has them); simulated as given"
            ));
        }
        Ok(Some(Inertial {
            mass: f(i.mass.value),
            origin,
            inertia: tensor.map(f),
        }))
    }

    fn geometry(
        &mut self,
        el: &str,
        g: &urdf_rs::Geometry,
        skip_mesh_load: bool,
        formats: &mut BTreeMap<String, usize>,
    ) -> Result<Geometry> {
        let positive = |this: &Self, what: &str, v: &[f64]| -> Result<()> {
            this.finite(el, what, v)?;
            if v.iter().any(|&x| x <= 0.0) {
                return Err(this.err(el, format!("{what} must be positive: \"{}\"", listed(v))));
            }
            Ok(())
        };
        Ok(match g {
            urdf_rs::Geometry::Box { size } => {
                positive(self, "box size", &size.0)?;
                let [x, y, z] = size.0;
                Geometry::Box {
                    half_extents: Vec3::new(f(x), f(y), f(z)) * 0.5,
                }
            }
            urdf_rs::Geometry::Cylinder { radius, length } => {
                positive(self, "cylinder radius/length", &[*radius, *length])?;
                Geometry::Cylinder {
                    radius: f(*radius),
                    length: f(*length),
                }
            }
            urdf_rs::Geometry::Capsule { radius, length } => {
                positive(self, "capsule radius/length", &[*radius, *length])?;
                Geometry::Capsule {
                    radius: f(*radius),
                    length: f(*length),
                }
            }
            urdf_rs::Geometry::Sphere { radius } => {
                positive(self, "sphere radius", &[*radius])?;
                Geometry::Sphere { radius: f(*radius) }
            }
            urdf_rs::Geometry::Mesh { filename, scale } => {
                let s = scale.as_ref().map(|s| s.0).unwrap_or([1.0; 3]);
                self.finite(el, "mesh scale", &s)?;
                if s.contains(&0.0) {
                    return Err(self.err(
                        el,
                        format!("mesh scale {s:?} has a zero component (the mesh would be flat)"),
                    ));
                }
                let scale = Vec3::new(f(s[0]), f(s[1]), f(s[2]));
                let path = resolve_mesh_uri(filename, self.dir, &self.options.package_overrides)
                    .map_err(|resolved| Error::MissingMesh {
                        path: self.source.to_path_buf(),
                        element: el.to_string(),
                        uri: filename.clone(),
                        resolved,
                    })?;
                let ext = path
                    .extension()
                    .and_then(|e| e.to_str())
                    .map(str::to_ascii_lowercase)
                    .unwrap_or_default();
                *formats.entry(ext.clone()).or_insert(0) += 1;
                if skip_mesh_load {
                    return Ok(Geometry::Mesh(Arc::new(MeshData {
                        path,
                        format: ext,
                        parts: Vec::new(),
                    })));
                }
                let key = (path.clone(), scale.to_array().map(f32::to_bits));
                if let Some(m) = self.meshes.get(&key) {
                    return Ok(Geometry::Mesh(m.clone()));
                }
                let mesh = load_mesh(&path, scale).map_err(|message| Error::BadMesh {
                    path: self.source.to_path_buf(),
                    element: el.to_string(),
                    mesh: path.clone(),
                    message,
                })?;
                let mesh = Arc::new(mesh);
                self.meshes.insert(key, mesh.clone());
                Geometry::Mesh(mesh)
            }
        })
    }
}

fn rgba(c: &[f64; 4]) -> [f32; 4] {
    c.map(|x| {
        if x.is_finite() {
            x.clamp(0.0, 1.0) as f32
        } else {
            1.0
        }
    })
}

/// Numbers as a URDF attribute lists them: `1e308 0 0.5`.
fn listed(values: &[f64]) -> String {
    values
        .iter()
        .map(|&v| number(v))
        .collect::<Vec<_>>()
        .join(" ")
}

/// `v` as a person writes it: `0.5`, `1e308`, `NaN`.
fn number(v: f64) -> String {
    if v.is_finite() && v != 0.0 && !(1e-4..1e6).contains(&v.abs()) {
        format!("{v:e}")
    } else {
        v.to_string()
    }
}

fn mesh_color(g: &Geometry) -> Option<[f32; 4]> {
    match g {
        Geometry::Mesh(m) => m.parts.iter().find_map(|p| p.color),
        _ => None,
    }
}

#[cfg(test)]
#[path = "load_tests.rs"]
mod tests;
