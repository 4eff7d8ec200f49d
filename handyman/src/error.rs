//! Error type of HandyMan.

use std::path::PathBuf;

use thiserror::Error;

/// Everything that can go wrong reading glove data, recognizing or scoring.
#[derive(Debug, Error)]
pub enum Error {
    /// A code or value did not parse.
    #[error(transparent)]
    Parse(#[from] tasklib::ParseError),
    /// A file could not be read or written.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// A line of an input file is malformed.
    #[error("{path}:{line}:{column}: {message}")]
    Format {
        /// The file (or `<memory>` for in-memory input).
        path: PathBuf,
        /// 1-based line number.
        line: usize,
        /// 1-based column (field) number; 0 when the whole line is wrong.
        column: usize,
        /// What is wrong.
        message: String,
    },
    /// A configuration file or value is invalid.
    #[error("config {path}: {message}")]
    Config {
        /// The file, or `<defaults>`.
        path: PathBuf,
        /// What is wrong (names the field).
        message: String,
    },
    /// An argument is outside what the operation accepts.
    #[error("invalid argument: {0}")]
    Invalid(String),
    /// The TaskMan state machines refused something (a start state, a gesture).
    #[error(transparent)]
    TaskMan(#[from] tasklib::Error),
}

/// Result alias of HandyMan.
pub type Result<T, E = Error> = std::result::Result<T, E>;
