//! A small drawing interface so the app can render the simulation without the engine
//! depending on a renderer (in the spirit of Rapier's `DebugRenderBackend`).

use rapier3d::math::{Pose, Vec3};

use crate::model::Shape;
use crate::sim::Sim;

/// Something that can draw the simulation.
pub trait DebugDraw {
    /// Draws one visual shape of a hand link at `pose` (world) with `color`.
    fn shape(&mut self, link: &str, pose: Pose, shape: &Shape, color: [f32; 4]);
    /// Draws a line segment (e.g. contact normals, frames).
    fn line(&mut self, a: Vec3, b: Vec3, color: [f32; 4]);
}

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
    }
}
