//! # dlr_hit_hand — the DLR/HIT Hand II adapter
//!
//! Executes the slave TaskMan's tasks on the 15-DoF DLR/HIT Hand II (five identical fingers:
//! abduction, MCP flexion, PIP flexion with the DIP coupled 1:1) through any
//! [`tasklib::effector::EndEffector`] — the simulated hand or a real one.
//!
//! - **Preshape**: the assigned fingers move to the object's pre-programmed approach pose;
//!   unused fingers stay out of the way, not retracted ([`config::ApproachPlan`]).
//! - **Grasp**: the assigned fingers close at low stiffness; each finger's contact is detected
//!   from its contact readout, position lag or torque estimate; a touching finger is lowered
//!   further in stiffness; once every assigned finger touches, stiffness rises to hold with a
//!   capped squeeze ([`grasp`], [`config::GraspConfig`]).
//! - **Manipulation**: after the hold settles, the task frame is latched from the contacts and
//!   the slave's six displacement targets drive the fingertips through the shared task-space
//!   core ([`engine::taskspace`]).
//! - **Joint-space baseline**: the conventional direct glove-to-joint mapping the paper
//!   compares against, switchable at any cycle ([`hand::DlrHitHand::joint_space_cycle`],
//!   [`joint_space::JointMap`]).
//!
//! - **Pistol grip**: thumb, middle, ring and little grip the tool's handle, the index rests
//!   on the trigger and squeezes it by flexing ([`pistol`]).
//!
//! Every slave task is supported: 2-, 3- and 5-finger grasp and manipulation (in 5-finger
//! mode ring and little follow the middle finger) and the pistol grip with its trigger.

pub mod config;
pub mod dummy;
pub mod grasp;
pub mod hand;
pub mod joint_space;
pub mod pistol;
pub mod site;

pub use config::{ApproachPlan, GraspConfig};
pub use hand::DlrHitHand;

/// Errors of the DLR/HIT Hand II adapter.
pub mod error {
    use thiserror::Error;

    /// Everything that can go wrong building the adapter.
    #[derive(Debug, Error)]
    pub enum Error {
        /// The hand model could not be loaded or its kinematics built.
        #[error(transparent)]
        Engine(#[from] engine::Error),
        /// The model lacks a joint the adapter needs.
        #[error("the hand model has no joint `{0}`")]
        MissingJoint(String),
    }

    /// Result alias of the adapter.
    pub type Result<T, E = Error> = std::result::Result<T, E>;
}

pub use error::{Error, Result};
