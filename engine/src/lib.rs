//! # engine — simulated hands
//!
//! URDF and mesh loading ([`urdf`], [`model`], [`builtin`]), kinematics ([`kinematics`]), the
//! Rapier simulation of hands and objects ([`Sim`]), joint impedance control ([`control`]) and
//! contact sensing; implements [`tasklib::effector::EndEffector`] for the simulated hand. It
//! never depends on a renderer: the app draws through [`debug_draw::DebugDraw`].
//!
//! ```no_run
//! let model = engine::builtin::load_hand("builtin:dlr_hit_hand", &Default::default())?;
//! let mut sim = engine::Sim::new(&model, &engine::SimConfig::default())?;
//! let i = sim.dof_index("index_mcp")?;
//! let command = engine::Impedance { target: 0.5, stiffness: 2.0, damping: 0.05, max_effort: 0.6 };
//! sim.set_impedance(i, command)?;
//! sim.step(0.001);
//! let _state = sim.joint_state(i); // position, velocity, estimated torque
//! let _contacts = sim.link_contacts(); // per-link contact flag and normal force
//! # Ok::<(), engine::Error>(())
//! ```
//!
//! ## Speed
//!
//! `taskman bench sim --scene grasp3` (15-DoF hand, 5 cm box, 1 ms steps) gets its speed from:
//! one multibody per finger chain (DESIGN.md: 3–4× over one multibody for the hand); the
//! measured solver settings (1 solver iteration × 4 PGS); capsule phalanges (2 contact points
//! per finger–box pair instead of 4 for boxes); Rapier's length unit set to hand scale (0.1 m:
//! 2 mm of speculative contacts instead of 2 cm); fingers that are at rest and touch nothing
//! may sleep (objects never do, so a holding finger is always simulated); no CCD; the joint
//! controller lives in the multibody's implicit springs and dampers, not in constraint motors;
//! joint limits reach Rapier only while a joint is on or past one (`joint_limits`: Rapier
//! would otherwise build and solve an idle constraint per limited joint every step, ~6 % of a
//! grasp's step). [`Sim::step_load`] counts what a step simulates; docs/performance.md has the
//! profile and the MuJoCo comparison.

pub mod builtin;
pub mod clearance;
pub mod control;
pub mod debug_draw;
mod effector;
pub mod error;
pub mod file;
pub mod hand;
mod joint_limits;
pub mod kinematics;
mod mimic_stops;
pub mod model;
pub mod objects;
pub mod report;
pub mod scenes;
mod sensing;
pub mod sim;
mod sim_objects;
mod soft_contact;
mod step_load;
pub mod support;
pub mod taskspace;
#[cfg(test)]
mod test_rig;
pub mod urdf;
mod world;

pub use control::Impedance;
pub use error::{Error, Result};
pub use hand::HandOptions;
pub use model::HandModel;
pub use objects::{ObjectId, ObjectShape, ObjectSpec, PistolSpec, PuckSpec, TableSpec};
pub use rapier3d::math::{Matrix3, Pose, Rotation, Vec3};
pub use sensing::ContactPoint;
pub use sim::{RunControl, Sim, SimConfig, Snapshot};
pub use sim_objects::ObjectContacts;
pub use step_load::{HeldJoint, HoldState, StepLoad};
pub use support::{SupportId, SupportPart, SupportSpec};
