//! The one error type of the crate.

use std::path::PathBuf;

/// What went wrong writing or reading a recording; every variant names the file.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// The file could not be created.
    #[error("{}: cannot create the recording: {source}", path.display())]
    Create {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// Writing a record failed (disk full, the file went away).
    #[error("{}: cannot write the recording: {source}", path.display())]
    Write {
        /// The file.
        path: PathBuf,
        /// Why.
        source: mcap::McapError,
    },
    /// A message could not be encoded as JSON (a non-finite number has no JSON form).
    #[error("{}: cannot encode a {topic} message: {source}", path.display())]
    Encode {
        /// The file.
        path: PathBuf,
        /// The topic.
        topic: &'static str,
        /// Why.
        source: serde_json::Error,
    },
    /// The file could not be read.
    #[error("{}: cannot read the recording: {source}", path.display())]
    Read {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// The file is larger than a recording this tool reads.
    #[error("{}: larger than {limit}, more than any recording this tool reads", path.display())]
    TooLarge {
        /// The file.
        path: PathBuf,
        /// The limit, in words.
        limit: String,
    },
    /// The file does not start with MCAP's magic bytes.
    #[error("{}: not an MCAP recording (it does not start with the MCAP magic bytes)", path.display())]
    NotMcap {
        /// The file.
        path: PathBuf,
    },
    /// The file ends in the middle of a record: the recorder was killed, or the copy is
    /// incomplete. The messages before the cut were read.
    #[error(
        "{}: the recording is cut short after {messages} messages ({detail}); \
         the part before the cut was read", path.display()
    )]
    Truncated {
        /// The file.
        path: PathBuf,
        /// Messages read before the cut.
        messages: usize,
        /// What the MCAP reader saw.
        detail: String,
    },
    /// A record inside the file is damaged. The messages before it were read.
    #[error(
        "{}: the recording is damaged after {messages} messages ({detail}); \
         the part before the damage was read", path.display()
    )]
    Corrupt {
        /// The file.
        path: PathBuf,
        /// Messages read before the damage.
        messages: usize,
        /// What the MCAP reader saw.
        detail: String,
    },
    /// More messages than a recording this tool reads; the first ones were read.
    #[error("{}: more than {limit} messages; only the first {limit} were read", path.display())]
    TooManyMessages {
        /// The file.
        path: PathBuf,
        /// The limit.
        limit: usize,
    },
    /// A message is not what its topic's schema says.
    #[error("{}: message {index} on {topic} (at {t:.3} s) is not a valid {schema}: {source}", path.display())]
    Decode {
        /// The file.
        path: PathBuf,
        /// The topic.
        topic: &'static str,
        /// The schema's name.
        schema: &'static str,
        /// Its index among the topic's messages (0-based).
        index: usize,
        /// Its log time (s).
        t: f64,
        /// Why.
        source: serde_json::Error,
    },
    /// The recording has no message on a topic that was asked for.
    #[error("{}: the recording has no {topic} messages", path.display())]
    NoMessages {
        /// The file.
        path: PathBuf,
        /// The topic.
        topic: &'static str,
    },
}

/// `Result` with [`Error`].
pub type Result<T, E = Error> = std::result::Result<T, E>;
