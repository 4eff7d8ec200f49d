//! The error type of `hand_io`.

use std::path::PathBuf;

/// Everything that can go wrong talking to a real hand.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A socket or serial-port operation failed.
    #[error("{what}: {source}")]
    Io {
        /// What was being done.
        what: String,
        /// The cause.
        source: std::io::Error,
    },
    /// A datagram or packet that does not parse; the field is named.
    #[error("malformed {what}: {reason}")]
    Malformed {
        /// Which datagram or packet.
        what: &'static str,
        /// Why.
        reason: String,
    },
    /// The hand stopped answering: no state for longer than the timeout.
    #[error("connection lost: no state from {peer} for {silent_ms} ms (limit {limit_ms} ms)")]
    Lost {
        /// Who went silent.
        peer: String,
        /// How long nothing arrived.
        silent_ms: u64,
        /// The configured limit.
        limit_ms: u64,
    },
    /// A Dynamixel servo reported an error or did not answer.
    #[error("servo {id}: {reason}")]
    Servo {
        /// The servo id.
        id: u8,
        /// What happened.
        reason: String,
    },
    /// A configuration file or value is wrong; the field is named.
    #[error("{path}: {message}")]
    Config {
        /// The file (or `--option`).
        path: PathBuf,
        /// What is wrong, naming the field.
        message: String,
    },
    /// A file larger than any file of its kind (a wrong path, `/dev/zero`): not read.
    #[error("{path}: larger than {limit}, so not a {what}; refusing to read it")]
    FileTooLarge {
        /// The file.
        path: PathBuf,
        /// What it should have been.
        what: &'static str,
        /// The largest accepted size, in words.
        limit: String,
    },
    /// More joints or contact links than a datagram carries, or none.
    #[error("{driver}: {got} {what} ({min}..={max} fit a datagram)")]
    TooMany {
        /// The driver, e.g. `udp-joints`.
        driver: &'static str,
        /// What was counted: `joints`, `contact links`.
        what: &'static str,
        /// How many were given.
        got: usize,
        /// The least that fit.
        min: usize,
        /// The most that fit.
        max: usize,
    },
    /// A list's length does not match the hand's joints.
    #[error("{driver}: {got} {what} for {joints} joints")]
    CountMismatch {
        /// The driver.
        driver: &'static str,
        /// What was given: `commands`, `state slots`.
        what: &'static str,
        /// Its length.
        got: usize,
        /// The hand's joint count.
        joints: usize,
    },
    /// A joint command was refused before anything was sent.
    #[error("{driver}: joint `{joint}` {reason}: nothing sent")]
    TargetRefused {
        /// The driver.
        driver: &'static str,
        /// The joint.
        joint: String,
        /// What is wrong with the command, with its values and the joint's limits.
        reason: String,
    },
    /// The hand's state says it is in fault.
    #[error("{driver}: the hand reports a fault")]
    HandFault {
        /// The driver.
        driver: &'static str,
    },
    /// Fewer servos answered a bus read than were asked.
    #[error("{port}: {answered} of {asked} servos answered")]
    ServosMissing {
        /// The serial port.
        port: String,
        /// Servos that answered.
        answered: usize,
        /// Servos asked.
        asked: usize,
    },
}

impl From<Error> for tasklib::Error {
    fn from(e: Error) -> Self {
        tasklib::Error::Effector(e.to_string())
    }
}

/// Result alias of `hand_io`.
pub type Result<T, E = Error> = std::result::Result<T, E>;
