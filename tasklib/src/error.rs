//! Error types of the task library.

use std::path::PathBuf;

use thiserror::Error;

/// A code or value that does not parse: what was given and why it is wrong.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
#[error("`{input}`: {reason}")]
pub struct ParseError {
    /// The offending text.
    pub input: String,
    /// What is wrong with it.
    pub reason: String,
}

impl ParseError {
    /// Builds a parse error for `input`.
    pub fn new(input: impl Into<String>, reason: impl Into<String>) -> Self {
        Self {
            input: input.into(),
            reason: reason.into(),
        }
    }
}

/// Everything that can go wrong in the task library.
#[derive(Debug, Error)]
pub enum Error {
    /// A code or value did not parse.
    #[error(transparent)]
    Parse(#[from] ParseError),
    /// A file could not be read or written.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// A configuration file or value is invalid.
    #[error("config {path}: {message}")]
    Config {
        /// The file, or `<defaults>`.
        path: PathBuf,
        /// What is wrong (names the field).
        message: String,
    },
    /// A wire byte or datagram does not decode.
    #[error("wire: {0}")]
    Wire(String),
    /// An end effector rejected a command or lost its connection.
    #[error("end effector: {0}")]
    Effector(String),
    /// A list's length does not match the effector's joints.
    #[error("{got} {what} for {joints} joints")]
    CountMismatch {
        /// What was given: `joint commands`, `positions`, `state slots`.
        what: &'static str,
        /// Its length.
        got: usize,
        /// The joint count.
        joints: usize,
    },
    /// A joint an adapter drives is not among the end effector's joints.
    #[error("the end effector has no joint `{name}`")]
    NoSuchJoint {
        /// The joint's name.
        name: String,
    },
    /// A grasp cycle was asked for with no grasp begun.
    #[error("no grasp in progress")]
    NoGraspInProgress,
    /// A master cannot start in a state the task rules do not allow.
    #[error("{state}: {reason}")]
    StartState {
        /// The state, as the task grammar writes it.
        state: String,
        /// Why it is not allowed.
        reason: crate::reject::RejectReason,
    },
    /// A joint command held NaN or an infinity; nothing was sent to the hand.
    #[error("joint `{joint}`: {field} is not finite")]
    NonFinite {
        /// The joint's name.
        joint: String,
        /// Which value (`position`, `stiffness`, `damping`).
        field: &'static str,
    },
    /// A link key of the wrong length.
    #[error("a link key of {len} bytes: it must have 16 to 64 bytes (32 recommended)")]
    KeyLength {
        /// The length given.
        len: usize,
    },
    /// A key file larger than any key file (a wrong path, `/dev/zero`).
    #[error("{path}: larger than {limit} bytes, so not a key file")]
    KeyFileTooLarge {
        /// The file.
        path: PathBuf,
        /// The largest accepted size, bytes.
        limit: u64,
    },
    /// A new key file would overwrite an existing one.
    #[error(
        "{path} exists already; a new key is written only to a new file (remove it first to pair again)"
    )]
    KeyFileExists {
        /// The file.
        path: PathBuf,
    },
    /// The operating system's random number generator failed (no nonce, no key).
    #[error("the operating system gave no random bytes: {0}")]
    NoRandomness(String),
    /// An adapter cannot perform a task on its hand.
    #[error("{task} not supported: {reason}")]
    Unsupported {
        /// The task code (`3:ZRP`, `GRASPPISTOL`, …).
        task: String,
        /// Why not.
        reason: String,
    },
    /// An adapter has no joint-space map (the glove's joint angles cannot drive its hand).
    #[error("the {adapter} adapter cannot run joint space: {reason}")]
    NoJointSpace {
        /// The adapter's name.
        adapter: String,
        /// Why not.
        reason: String,
    },
}

/// Result alias for the task library.
pub type Result<T, E = Error> = std::result::Result<T, E>;
