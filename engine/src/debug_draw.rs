//! A small drawing interface so the app can render the simulation without the engine
//! depending on a renderer (in the spirit of Rapier's `DebugRenderBackend`).

use rapier3d::math::{Pose, Vec3};

use crate::model::Shape;
use crate::objects::ObjectShape;
use crate::sim::Sim;
use crate::world::TAG_OBJECT;

/// Something that can draw the simulation.
pub trait DebugDraw {
    /// Draws one visual shape of a hand link at `pose` (world) with `color`.
    fn shape(&mut self, link: &str, pose: Pose, shape: &Shape, color: [f32; 4]);
    /// Draws a line segment (e.g. contact normals, frames).
    fn line(&mut self, a: Vec3, b: Vec3, color: [f32; 4]);
    /// Draws one collision shape of object `object` at `pose` (world). Cylinders run along the
    /// pose's z axis. The default draws nothing.
    fn object(&mut self, object: &str, pose: Pose, shape: &ObjectShape, color: [f32; 4]) {
        let _ = (object, pose, shape, color);
    }
    /// Draws one box of the environment — a support tray or the floor (`what` names it) — at
    /// `pose` (world), `size` its full edge lengths. The default draws nothing.
    fn environment(&mut self, what: &str, pose: Pose, size: Vec3, color: [f32; 4]) {
        let _ = (what, pose, size, color);
    }
    /// Draws a contact of a hand link: where, its normal (into the link) and its normal force
    /// (N). The default draws the normal as a line, 5 mm per newton.
    fn contact(&mut self, point: Vec3, normal: Vec3, force: f32) {
        self.line(point, point + normal * (0.005 * force), CONTACT_COLOR);
    }
}

/// Colour of contact points and force arrows.
pub const CONTACT_COLOR: [f32; 4] = [0.95, 0.2, 0.25, 1.0];

/// Colour of objects.
pub const OBJECT_COLOR: [f32; 4] = [0.85, 0.75, 0.3, 1.0];

/// Colour of support trays.
pub const SUPPORT_COLOR: [f32; 4] = [0.45, 0.55, 0.68, 1.0];

/// Colour of the floor and tables.
pub const FLOOR_COLOR: [f32; 4] = [0.32, 0.33, 0.36, 1.0];

/// Default colour of shapes without a material.
pub const DEFAULT_COLOR: [f32; 4] = [0.7, 0.7, 0.72, 1.0];

impl Sim {
    /// Draws every hand visual and a frame triad at each link origin.
    pub fn debug_draw(&self, d: &mut dyn DebugDraw) {
        let poses = self.link_poses();
        for (l, link) in self.model().links.iter().enumerate() {
            let p = poses[l];
            for s in &link.visuals {
                d.shape(
                    &link.name,
                    p * s.origin,
                    s,
                    s.color.unwrap_or(DEFAULT_COLOR),
                );
            }
            let o = p.translation;
            let k = 0.01;
            d.line(o, p.transform_point(Vec3::X * k), [1.0, 0.0, 0.0, 1.0]);
            d.line(o, p.transform_point(Vec3::Y * k), [0.0, 1.0, 0.0, 1.0]);
            d.line(o, p.transform_point(Vec3::Z * k), [0.0, 0.0, 1.0, 1.0]);
        }
        for (name, pose, shape) in self.object_shapes() {
            d.object(&name, pose, &shape, OBJECT_COLOR);
        }
        for (name, pose, size) in self.support_boxes() {
            let color = if name == "table" {
                FLOOR_COLOR
            } else {
                SUPPORT_COLOR
            };
            d.environment(&name, pose, size, color);
        }
        for c in self.contact_points() {
            d.contact(c.point, c.normal, c.force);
        }
    }

    /// Every object collider as `(object name, world pose, shape)` (pistol parts and the
    /// trigger included); cylinders run along the returned pose's z axis.
    pub fn object_shapes(&self) -> Vec<(String, Pose, ObjectShape)> {
        let mut out = Vec::new();
        for (_, c) in self.world.colliders.iter() {
            if c.user_data & !0xffff_ffff != TAG_OBJECT {
                continue;
            }
            let Some(name) = self
                .objects
                .get((c.user_data & 0xffff_ffff) as usize)
                .map(|o| o.name.clone())
            else {
                continue;
            };
            let pose = *c.position();
            let sh = c.shape();
            let item = if let Some(b) = sh.as_cuboid() {
                (
                    pose,
                    ObjectShape::Box {
                        size: b.half_extents * 2.0,
                    },
                )
            } else if let Some(b) = sh.as_ball() {
                (pose, ObjectShape::Sphere { radius: b.radius })
            } else if let Some(cy) = sh.as_cylinder() {
                // Parry's cylinder runs along y; report it along z.
                let to_z = Pose::from_rotation(rapier3d::math::Rotation::from_rotation_x(
                    -std::f32::consts::FRAC_PI_2,
                ));
                (
                    pose * to_z,
                    ObjectShape::Cylinder {
                        radius: cy.radius,
                        length: cy.half_height * 2.0,
                    },
                )
            } else {
                continue;
            };
            out.push((name, item.0, item.1));
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::objects::{ObjectSpec, PistolSpec};
    use crate::sim::SimConfig;

    #[derive(Default)]
    struct Count {
        shapes: usize,
        lines: usize,
        objects: usize,
    }

    impl DebugDraw for Count {
        fn shape(&mut self, _: &str, _: Pose, _: &Shape, _: [f32; 4]) {
            self.shapes += 1;
        }
        fn line(&mut self, _: Vec3, _: Vec3, _: [f32; 4]) {
            self.lines += 1;
        }
        fn object(&mut self, _: &str, _: Pose, _: &ObjectShape, _: [f32; 4]) {
            self.objects += 1;
        }
    }

    #[test]
    fn draws_hand_and_objects() -> crate::Result<()> {
        let m = crate::builtin::dlr_hit_hand()?;
        let mut sim = Sim::new(&m, &SimConfig::default())?;
        sim.add_object(&ObjectSpec::cube(
            "c",
            0.05,
            0.1,
            Pose::from_translation(Vec3::X),
        ));
        sim.add_pistol(&PistolSpec {
            pose: Pose::from_translation(-Vec3::X),
            ..Default::default()
        })?;
        let mut d = Count::default();
        sim.debug_draw(&mut d);
        assert!(d.shapes > 20 && d.lines == 3 * m.links.len());
        assert_eq!(d.objects, 5, "cube + grip + its front + barrel + trigger");
        Ok(())
    }
}
