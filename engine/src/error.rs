//! The engine's error type.

use std::path::PathBuf;

use thiserror::Error;

/// Everything that can go wrong while loading or simulating a hand.
///
/// Every URDF error names the file and the element (link, joint or mesh) at fault.
#[derive(Debug, Error)]
pub enum Error {
    /// A file could not be read.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// The URDF is not well-formed XML or does not match the URDF schema.
    #[error("{path}: malformed URDF: {message}")]
    Xml {
        /// The URDF file.
        path: PathBuf,
        /// The parser's message.
        message: String,
    },
    /// The URDF parses but describes an invalid robot.
    #[error("{path}: {element}: {message}")]
    Urdf {
        /// The URDF file.
        path: PathBuf,
        /// The element at fault, e.g. `joint "j1"` or `link "palm" collision 0`.
        element: String,
        /// What is wrong with it.
        message: String,
    },
    /// A mesh file named by the URDF does not exist or cannot be resolved.
    #[error("{path}: {element}: mesh `{uri}` not found{}", resolved.as_ref().map(|p| format!(" (looked at {})", p.display())).unwrap_or_default())]
    MissingMesh {
        /// The URDF file.
        path: PathBuf,
        /// The element naming the mesh.
        element: String,
        /// The URI as written.
        uri: String,
        /// Where it was looked for, when a path could be formed.
        resolved: Option<PathBuf>,
    },
    /// A mesh file exists but cannot be parsed.
    #[error("{path}: {element}: unreadable mesh {}: {message}", mesh.display())]
    BadMesh {
        /// The URDF file.
        path: PathBuf,
        /// The element naming the mesh.
        element: String,
        /// The mesh file.
        mesh: PathBuf,
        /// What is wrong with it.
        message: String,
    },
    /// A built-in hand name that does not exist.
    #[error("unknown built-in hand `{0}` (known: dlr_hit_hand)")]
    UnknownBuiltin(String),
    /// A name (joint, link, object) that the simulation does not know.
    #[error("unknown {kind} `{name}`")]
    Unknown {
        /// What kind of thing was looked up.
        kind: &'static str,
        /// The name asked for.
        name: String,
    },
    /// An argument outside what the operation accepts.
    #[error("invalid argument: {0}")]
    Invalid(String),
}

/// Result alias for the engine.
pub type Result<T, E = Error> = std::result::Result<T, E>;
