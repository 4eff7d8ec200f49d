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
    /// A file holds more bytes than the engine reads (see [`crate::file`]).
    #[error("{path}: the {what} file is larger than {} (the limit); refusing to read it", crate::file::human_bytes(*limit))]
    FileTooLarge {
        /// The file.
        path: PathBuf,
        /// What kind of file (`URDF`, `mesh`, …).
        what: &'static str,
        /// The limit (bytes).
        limit: u64,
    },
    /// A text file is not valid UTF-8.
    #[error("{path}: the {what} file is not UTF-8 text (invalid byte at offset {offset})")]
    NotUtf8 {
        /// The file.
        path: PathBuf,
        /// What kind of file.
        what: &'static str,
        /// Byte offset of the first invalid byte.
        offset: usize,
    },
    /// A URDF has more of something (links, joints, XML nodes) than the engine accepts.
    #[error("{path}: more than {limit} {what} (the limit)")]
    TooMany {
        /// The URDF file.
        path: PathBuf,
        /// What there are too many of (`links`, `joints`, `XML nodes`).
        what: &'static str,
        /// The limit.
        limit: usize,
    },
    /// XML elements nested deeper than [`crate::file::MAX_XML_DEPTH`].
    #[error(
        "{path}:{line}: element `<{element}>` is nested more than {limit} elements deep (the limit)"
    )]
    TooDeep {
        /// The URDF file.
        path: PathBuf,
        /// 1-based line of the element past the limit.
        line: u32,
        /// Its tag name.
        element: String,
        /// The limit.
        limit: usize,
    },
    /// The URDF's root element is not `<robot>`.
    #[error("{path}:{line}: the root element is `<{found}>`, expected `<robot>`")]
    NotARobot {
        /// The URDF file.
        path: PathBuf,
        /// 1-based line of the root element.
        line: u32,
        /// The root element's tag name.
        found: String,
    },
    /// A chain of links hanging off the palm has more movable joints than one simulated
    /// multibody takes ([`crate::hand::MAX_MULTIBODY_DOFS`]; Rapier's multibody memory grows
    /// with the square of its joints).
    #[error(
        "{path}: link \"{link}\": its chain from the palm has {dofs} movable joints, more than {limit} (the limit for one multibody)"
    )]
    ChainTooLong {
        /// The URDF file.
        path: PathBuf,
        /// The link that first exceeds the limit.
        link: String,
        /// Movable joints in its chain (at least).
        dofs: usize,
        /// The limit.
        limit: usize,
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
    #[error("{}: {element}: {message}", at_line(path, *line))]
    Urdf {
        /// The URDF file.
        path: PathBuf,
        /// 1-based line of the link or joint element at fault; 0 when not known.
        line: u32,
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

/// `path:line`, or `path` alone for line 0.
fn at_line(path: &std::path::Path, line: u32) -> String {
    if line == 0 {
        path.display().to_string()
    } else {
        format!("{}:{line}", path.display())
    }
}

/// Result alias for the engine.
pub type Result<T, E = Error> = std::result::Result<T, E>;
