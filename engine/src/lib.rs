//! # engine — simulated hands
//!
//! Will own URDF and mesh loading, kinematics (FK, Jacobians, IK), the Rapier simulation of
//! hands and objects, joint impedance control and contact sensing, and implement
//! [`tasklib::effector::EndEffector`] for the simulated hand. It never depends on a renderer.
