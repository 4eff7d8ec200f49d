//! # generic_urdf — the adapter for any URDF hand
//!
//! Analyses any [`engine::HandModel`] ([`analysis::analyse`]): its finger chains (palm to the
//! leaf links, fixed links merged), tip links and tip points, the opposing thumb and a palm
//! normal — or takes them from a small TOML ([`overrides::Overrides`]). From the fingers' DoF
//! it declares which slave tasks the hand can do and refuses the others with a reason
//! ([`support`]). [`GenericUrdf`] executes the supported ones through the same task-space core
//! and contact-aware grasp as the DLR/HIT Hand II adapter ([`engine::taskspace`]).
//!
//! `taskman check-urdf` prints [`HandAnalysis`] (`fingers`, `supported_tasks`, `problems`) from
//! [`analyse_with_toml`];
//! `docs/new-hand.md` shows how to add a hand.

pub mod adapter;
pub mod analysis;
pub mod findings;
pub mod joint_map;
pub mod overrides;
pub mod support;

pub use adapter::{GenericUrdf, GraspSite};
pub use analysis::{FingerAnalysis, HandAnalysis, analyse, analyse_hand, analyse_with_toml};
pub use joint_map::JointMap;
pub use overrides::Overrides;

/// Errors of the generic URDF adapter.
pub mod error {
    use std::path::PathBuf;

    use thiserror::Error;

    /// Everything that can go wrong analysing a hand or building its adapter.
    #[derive(Debug, Error)]
    pub enum Error {
        /// The hand model could not be loaded or its kinematics built.
        #[error(transparent)]
        Engine(#[from] engine::Error),
        /// The hand TOML could not be read.
        #[error("{}: {source}", file.display())]
        Io {
            /// The TOML file.
            file: PathBuf,
            /// What went wrong.
            source: std::io::Error,
        },
        /// The hand TOML is not valid TOML or has unknown keys.
        #[error("{}: {message}", file.display())]
        Toml {
            /// The TOML file.
            file: PathBuf,
            /// The parser's message.
            message: String,
        },
        /// A field of the hand TOML does not fit the hand.
        #[error("{}: `{field}`: {message}", file.display())]
        Override {
            /// The TOML file.
            file: PathBuf,
            /// The field (`thumb`, `finger[2].tip_link`, …).
            field: String,
            /// What is wrong with it.
            message: String,
        },
        /// The hand has no finger the adapter can use.
        #[error("hand `{0}`: no usable finger chain found")]
        NoFingers(String),
    }

    /// Result alias of the adapter.
    pub type Result<T, E = Error> = std::result::Result<T, E>;
}

pub use error::{Error, Result};
