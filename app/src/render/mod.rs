//! A small wgpu scene renderer with its own WGSL shaders: instanced unit boxes, cylinders and
//! spheres and loaded mesh triangles, each with its colour, lit by a key light, a head light
//! and a sky term; an orbit/pan/zoom [`Camera`].
//!
//! The engine never depends on it: a [`Frame`] is filled through the engine's
//! `DebugDraw` trait (hand visuals at `Sim::link_poses`, objects), plus the task frame's axes.
//! The same [`SceneRenderer`] draws off-screen ([`Offscreen`], for `taskman render` and the
//! headless tests) and inside the window (the viewport's egui paint callback). Translucent
//! instances — a replayed recording's hand and object, the [`ghost`] — are blended over the
//! opaque scene.

pub mod camera;
pub mod geometry;
pub mod ghost;
pub mod gpu;
pub mod offscreen;
pub mod scene;

pub use camera::Camera;
pub use gpu::{RenderTarget, SceneRenderer};
pub use offscreen::{Offscreen, RgbaImage};
pub use scene::Frame;
