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
    /// A gesture code is not one of the paper's 43 gestures.
    #[error("{gesture} is not one of the 43 gestures")]
    NotAGesture {
        /// The gesture as it was given.
        gesture: String,
    },
    /// A number is outside the range an operation accepts.
    #[error("{what} {value} is outside {min}..={max}")]
    OutOfRange {
        /// What the number is, e.g. `sample rate (Hz)`.
        what: &'static str,
        /// The number given.
        value: f64,
        /// The least accepted.
        min: f64,
        /// The most accepted.
        max: f64,
    },
    /// A glove sample's time is not a finite number.
    #[error("glove sample time {t} is not finite")]
    NonFiniteTime {
        /// The time given.
        t: f64,
    },
    /// A glove sample's sensor value is not a finite number.
    #[error("glove sample at t = {t:.3} s: sensor {sensor} is {value}")]
    NonFiniteSensor {
        /// The sample's time (s).
        t: f64,
        /// The sensor's name.
        sensor: &'static str,
        /// Its value.
        value: f32,
    },
    /// A sample in a list of samples (a trace to write or replay) holds a non-finite value.
    #[error("{source_name}: sample {number} (t = {t} s) holds a non-finite value")]
    NonFiniteSample {
        /// Where the samples go or come from (a file, `replay`).
        source_name: String,
        /// The sample's 1-based number.
        number: usize,
        /// Its time (s).
        t: f64,
    },
    /// Sample times go backwards.
    #[error("{source_name}: glove sample time goes backwards ({t} s after {previous} s)")]
    TimeGoesBack {
        /// Where the samples go or come from (a file, `replay`, `glove input`).
        source_name: String,
        /// The later sample's time (s).
        t: f64,
        /// The time before it (s).
        previous: f64,
    },
    /// A trace to write has a label count unlike its sample count.
    #[error("{path}: {labels} label(s) for {samples} sample(s)")]
    LabelCount {
        /// The file to be written.
        path: PathBuf,
        /// Labels given.
        labels: usize,
        /// Samples given.
        samples: usize,
    },
    /// A path to write names no file (it ends in `..` or is a root).
    #[error("{path}: not a file path (no file name)")]
    NotAFilePath {
        /// The path.
        path: PathBuf,
    },
    /// No temporary file could be made beside the file to write.
    #[error("{dir}: cannot create a temporary file")]
    NoTemporaryFile {
        /// The folder.
        dir: PathBuf,
    },
    /// A trace file's name does not tell its format.
    #[error(
        "{path}: cannot tell the trace format from {found} (known: .csv → csv, .txt/.vh → virtualhand)"
    )]
    UnknownTraceFormat {
        /// The file.
        path: PathBuf,
        /// What its name ends in, e.g. ``extension `.dat` ``.
        found: String,
    },
    /// A CyberGlove record has neither 18 nor 22 sensor bytes.
    #[error("a glove record has 18 or {expected} sensor bytes, got {got}")]
    RecordLength {
        /// The full record's sensor count.
        expected: usize,
        /// The bytes given.
        got: usize,
    },
    /// A trace to replay holds no samples.
    #[error("replay: the trace has no samples")]
    EmptyReplay,
    /// The TaskMan state machines refused something (a start state, a gesture).
    #[error(transparent)]
    TaskMan(#[from] tasklib::Error),
}

pub(crate) use tasklib::file::human_bytes;

/// Result alias of HandyMan.
pub type Result<T, E = Error> = std::result::Result<T, E>;
