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
    /// A file holds more bytes than HandyMan reads (see [`crate::file::read_text`]).
    #[error("{path}: the file is larger than {} (the limit for this kind of file); refusing to read it", human_bytes(*limit))]
    FileTooLarge {
        /// The file.
        path: PathBuf,
        /// The limit (bytes).
        limit: u64,
    },
    /// A text file is not valid UTF-8.
    #[error("{path}: not a UTF-8 text file (invalid byte at offset {offset})")]
    NotUtf8 {
        /// The file.
        path: PathBuf,
        /// Byte offset of the first invalid byte.
        offset: usize,
    },
    /// A trace holds more samples than [`crate::glove::MAX_TRACE_SAMPLES`].
    #[error("{path}:{line}: the trace has more than {limit} samples (the limit); split it")]
    TooManySamples {
        /// The trace file.
        path: PathBuf,
        /// 1-based line of the first sample over the limit.
        line: usize,
        /// The limit.
        limit: usize,
    },
    /// A trace sample lies past [`crate::glove::MAX_TRACE_TIME_S`] (24 h).
    #[error(
        "{path}:{line}: field `t`: {t} s is past the {limit_s} s (24 h) a trace may last (times run from 0); split the trace"
    )]
    TraceTooLong {
        /// The trace file.
        path: PathBuf,
        /// 1-based line of the sample.
        line: usize,
        /// Its time (s).
        t: f64,
        /// The limit (s).
        limit_s: f64,
    },
    /// A trace file holds no samples (empty, comments only, or a header without rows).
    #[error("{path}: the trace holds no samples ({what})")]
    NoSamples {
        /// The trace file.
        path: PathBuf,
        /// What the file holds instead, e.g. `a header but no data rows`.
        what: &'static str,
    },
    /// A glove sample's time is outside what the recognizer accepts (|t| ≤
    /// [`crate::glove::MAX_ABS_TIME_S`]), e.g. from a live source.
    #[error(
        "glove sample time t = {t} s is outside ±{limit} s; timestamps that large lose sub-millisecond precision"
    )]
    TimeOutOfRange {
        /// The sample's time.
        t: f64,
        /// The limit (s).
        limit: f64,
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

pub(crate) use tasklib::file::human_bytes;

/// Result alias of HandyMan.
pub type Result<T, E = Error> = std::result::Result<T, E>;
