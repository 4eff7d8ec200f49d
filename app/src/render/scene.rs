//! A frame to draw, built on the CPU: instances of unit primitives and mesh parts with a pose,
//! a scale and a colour. [`Frame`] implements the engine's [`DebugDraw`], so
//! `sim.debug_draw(&mut frame)` fills it with the hand's visuals and the objects.

use std::sync::Arc;

use bytemuck::{Pod, Zeroable};
use engine::debug_draw::DebugDraw;
use engine::model::{Geometry, MeshData, Shape};
use engine::{ObjectShape, Pose, Sim, Vec3};
use rapier3d::math::glamx::{Mat3, Quat};

/// A unit primitive (see [`super::geometry`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Prim {
    /// Unit cube.
    Box,
    /// Cylinder of diameter 1, length 1 along z.
    Cylinder,
    /// Sphere of diameter 1.
    Sphere,
}

/// What an instance draws.
#[derive(Debug, Clone)]
pub enum MeshRef {
    /// A unit primitive.
    Prim(Prim),
    /// Part `usize` of a loaded mesh (uploaded once per mesh, keyed by the `Arc`).
    Part(Arc<MeshData>, usize),
}

/// Per-instance data as the shader reads it: rotation columns, translation, scale, colour.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct Instance {
    /// Rotation matrix columns (xyz; w unused).
    pub rot: [[f32; 4]; 3],
    /// Translation (xyz; w unused).
    pub translation: [f32; 4],
    /// Scale along the local axes (xyz; w unused).
    pub scale: [f32; 4],
    /// sRGB RGBA colour (converted to linear in the shader).
    pub color: [f32; 4],
}

impl Instance {
    /// An instance at `pose` scaled by `scale` with `color` (sRGB RGBA).
    pub fn new(pose: Pose, scale: Vec3, color: [f32; 4]) -> Self {
        let m = Mat3::from_quat(pose.rotation);
        let col = |v: Vec3| [v.x, v.y, v.z, 0.0];
        Self {
            rot: [col(m.x_axis), col(m.y_axis), col(m.z_axis)],
            translation: col(pose.translation),
            scale: col(scale),
            color,
        }
    }
}

/// One instance and its mesh.
#[derive(Debug, Clone)]
pub struct DrawItem {
    /// The mesh.
    pub mesh: MeshRef,
    /// Where and how.
    pub instance: Instance,
}

/// Everything to draw in one frame.
#[derive(Debug, Clone)]
pub struct Frame {
    /// The instances, in push order.
    pub items: Vec<DrawItem>,
    /// Clear colour (sRGB RGBA).
    pub background: [f32; 4],
    /// Draw the engine's per-link frame triads ([`DebugDraw::line`]) as thin rods.
    pub link_frames: bool,
    /// How many of the first items are the hand and its objects; later ones are scenery (the
    /// tray, the floor), left out of [`Frame::bounds`].
    pub subject: Option<usize>,
}

impl Default for Frame {
    fn default() -> Self {
        Self {
            items: Vec::new(),
            background: [0.13, 0.14, 0.16, 1.0],
            link_frames: false,
            subject: None,
        }
    }
}

/// Colours of the x, y, z axes.
pub const AXIS_COLORS: [[f32; 4]; 3] = [
    [0.9, 0.2, 0.2, 1.0],
    [0.2, 0.8, 0.3, 1.0],
    [0.25, 0.4, 0.95, 1.0],
];

fn col_t(i: &Instance) -> Vec3 {
    Vec3::new(i.translation[0], i.translation[1], i.translation[2])
}

impl Frame {
    /// The hand and objects of `sim`, plus the task frame's axes when given.
    pub fn from_sim(sim: &Sim, task_frame: Option<Pose>) -> Self {
        let mut f = Self::default();
        sim.debug_draw(&mut f);
        if let Some(p) = task_frame {
            f.axes(p, 0.06, 0.0015);
        }
        f
    }

    /// Axis-aligned world bounds of every instance but the scenery (tray, floor): mesh parts
    /// from their transformed vertices, primitives from the corners of their scaled unit
    /// cube; `None` when empty.
    pub fn bounds(&self) -> Option<(Vec3, Vec3)> {
        let mut lo = Vec3::splat(f32::INFINITY);
        let mut hi = Vec3::splat(f32::NEG_INFINITY);
        let n = self.subject.unwrap_or(self.items.len());
        for d in &self.items[..n] {
            let i = &d.instance;
            let col = |k: usize| Vec3::new(i.rot[k][0], i.rot[k][1], i.rot[k][2]);
            let (r, t) = (Mat3::from_cols(col(0), col(1), col(2)), col_t(i));
            let s = Vec3::new(i.scale[0], i.scale[1], i.scale[2]);
            let mut add = |v: Vec3| {
                let w = r * (v * s) + t;
                if w.is_finite() {
                    lo = lo.min(w);
                    hi = hi.max(w);
                }
            };
            match &d.mesh {
                MeshRef::Prim(_) => {
                    for k in 0..8 {
                        let corner = |b: usize| if k & b == 0 { -0.5 } else { 0.5 };
                        add(Vec3::new(corner(1), corner(2), corner(4)));
                    }
                }
                MeshRef::Part(m, k) => {
                    for v in m.parts.get(*k).map_or(&[][..], |p| &p.vertices[..]) {
                        add(Vec3::from_array(*v));
                    }
                }
            }
        }
        (lo.cmple(hi).all()).then_some((lo, hi))
    }

    /// Adds an instance.
    pub fn push(&mut self, mesh: MeshRef, pose: Pose, scale: Vec3, color: [f32; 4]) {
        self.items.push(DrawItem {
            mesh,
            instance: Instance::new(pose, scale, color),
        });
    }

    /// Adds a rod of `radius` from `a` to `b`.
    pub fn segment(&mut self, a: Vec3, b: Vec3, radius: f32, color: [f32; 4]) {
        let d = b - a;
        let len = d.length();
        if !(len.is_finite() && len > 1e-9) {
            return;
        }
        let rot = Quat::from_rotation_arc(Vec3::Z, d / len);
        let pose = Pose::from_parts(a + d * 0.5, rot);
        let w = 2.0 * radius;
        self.push(
            MeshRef::Prim(Prim::Cylinder),
            pose,
            Vec3::new(w, w, len),
            color,
        );
    }

    /// Adds x/y/z axes of `length` (red/green/blue rods) at `pose`.
    pub fn axes(&mut self, pose: Pose, length: f32, radius: f32) {
        let o = pose.translation;
        for (k, axis) in [Vec3::X, Vec3::Y, Vec3::Z].into_iter().enumerate() {
            let tip = pose.transform_point(axis * length);
            self.segment(o, tip, radius, AXIS_COLORS[k]);
        }
        self.push(
            MeshRef::Prim(Prim::Sphere),
            Pose::from_translation(o),
            Vec3::splat(radius * 3.0),
            [0.9, 0.9, 0.9, 1.0],
        );
    }
}

impl DebugDraw for Frame {
    fn shape(&mut self, _link: &str, pose: Pose, shape: &Shape, color: [f32; 4]) {
        match &shape.geometry {
            Geometry::Box { half_extents } => {
                self.push(MeshRef::Prim(Prim::Box), pose, *half_extents * 2.0, color);
            }
            Geometry::Cylinder { radius, length } => self.push(
                MeshRef::Prim(Prim::Cylinder),
                pose,
                Vec3::new(2.0 * radius, 2.0 * radius, *length),
                color,
            ),
            Geometry::Capsule { radius, length } => {
                let d = 2.0 * radius;
                self.push(
                    MeshRef::Prim(Prim::Cylinder),
                    pose,
                    Vec3::new(d, d, *length),
                    color,
                );
                for z in [-0.5 * length, 0.5 * length] {
                    let p = pose * Pose::from_translation(Vec3::Z * z);
                    self.push(MeshRef::Prim(Prim::Sphere), p, Vec3::splat(d), color);
                }
            }
            Geometry::Sphere { radius } => self.push(
                MeshRef::Prim(Prim::Sphere),
                pose,
                Vec3::splat(2.0 * radius),
                color,
            ),
            Geometry::Mesh(mesh) => {
                for (i, part) in mesh.parts.iter().enumerate() {
                    let c = if shape.color.is_some() {
                        color
                    } else {
                        part.color.unwrap_or(color)
                    };
                    self.push(MeshRef::Part(mesh.clone(), i), pose, Vec3::ONE, c);
                }
            }
        }
    }

    fn line(&mut self, a: Vec3, b: Vec3, color: [f32; 4]) {
        if self.link_frames {
            self.segment(a, b, 0.0006, color);
        }
    }

    /// A contact: a small red sphere where it touches and an arrow along its normal, 5 mm
    /// per newton (at most 4 cm).
    fn contact(&mut self, point: Vec3, normal: Vec3, force: f32) {
        let c = engine::debug_draw::CONTACT_COLOR;
        self.push(
            MeshRef::Prim(Prim::Sphere),
            Pose::from_translation(point),
            Vec3::splat(0.004),
            c,
        );
        let len = (0.005 * force).clamp(0.0, 0.04);
        if len > 1e-4 {
            self.segment(point, point + normal * len, 0.0012, c);
        }
    }

    fn environment(&mut self, _what: &str, pose: Pose, size: Vec3, color: [f32; 4]) {
        // The engine draws the scenery after the hand and the objects.
        self.subject.get_or_insert(self.items.len());
        self.push(MeshRef::Prim(Prim::Box), pose, size, color);
    }

    fn object(&mut self, _object: &str, pose: Pose, shape: &ObjectShape, color: [f32; 4]) {
        match *shape {
            ObjectShape::Box { size } => self.push(MeshRef::Prim(Prim::Box), pose, size, color),
            ObjectShape::Sphere { radius } => self.push(
                MeshRef::Prim(Prim::Sphere),
                pose,
                Vec3::splat(2.0 * radius),
                color,
            ),
            ObjectShape::Cylinder { radius, length } => self.push(
                MeshRef::Prim(Prim::Cylinder),
                pose,
                Vec3::new(2.0 * radius, 2.0 * radius, length),
                color,
            ),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_builtin_hand_fills_a_frame() -> engine::Result<()> {
        let cell = workcell::Workcell::new(workcell::WorkcellConfig::default())
            .map_err(|e| engine::Error::Invalid(e.to_string()))?;
        let sim = cell
            .sim()
            .ok_or_else(|| engine::Error::Invalid("no simulation".into()))?;
        let f = Frame::from_sim(sim, Some(Pose::IDENTITY));
        let hand_and_box = f.subject.unwrap_or(0);
        assert!(
            hand_and_box > 20 && f.items.len() > hand_and_box,
            "the tray and floor are drawn"
        );
        assert!(f.items.len() > 20, "{} items", f.items.len());
        for it in &f.items {
            let i = it.instance;
            assert!(i.translation.iter().all(|x| x.is_finite()));
            assert!(i.scale[..3].iter().all(|&s| s > 0.0), "{i:?}");
        }
        Ok(())
    }

    #[test]
    fn bounds_enclose_the_shapes() {
        assert!(Frame::default().bounds().is_none());
        let mut f = Frame::default();
        f.push(
            MeshRef::Prim(Prim::Box),
            Pose::from_translation(Vec3::X),
            Vec3::new(2.0, 1.0, 1.0),
            [1.0; 4],
        );
        let (lo, hi) = f.bounds().unwrap_or((Vec3::ZERO, Vec3::ZERO));
        assert!((lo - Vec3::new(0.0, -0.5, -0.5)).length() < 1e-6, "{lo}");
        assert!((hi - Vec3::new(2.0, 0.5, 0.5)).length() < 1e-6, "{hi}");
    }

    #[test]
    fn degenerate_segments_are_skipped() {
        let mut f = Frame::default();
        f.segment(Vec3::ZERO, Vec3::ZERO, 0.01, [1.0; 4]);
        f.segment(Vec3::ZERO, Vec3::splat(f32::NAN), 0.01, [1.0; 4]);
        assert!(f.items.is_empty());
        f.segment(Vec3::ZERO, -Vec3::Z, 0.01, [1.0; 4]);
        assert_eq!(f.items.len(), 1);
    }
}
