//! The error type of the input crate.

use std::path::PathBuf;

use thiserror::Error;

/// Everything that can go wrong in an input source or the glove emulator.
#[derive(Debug, Error)]
pub enum Error {
    /// A serial port could not be opened or configured.
    #[error("serial port {path}: {source}")]
    Serial {
        /// The port's path.
        path: PathBuf,
        /// What the serial layer said.
        source: serialport::Error,
    },
    /// A device or file operation failed.
    #[error("{what}: {source}")]
    Io {
        /// What was being done ("writing to the glove", "creating the emulator link").
        what: String,
        /// The underlying error.
        source: std::io::Error,
    },
    /// A pseudo-terminal operation failed.
    #[error("pseudo-terminal: {what}: {source}")]
    Pty {
        /// The operation (`openpty`, `tcsetattr`, …).
        what: &'static str,
        /// The OS error.
        source: nix::Error,
    },
    /// A configuration value or option is invalid; names the field.
    #[error("invalid `{field}`: {message}")]
    Invalid {
        /// The field or option name.
        field: &'static str,
        /// What is wrong with it.
        message: String,
    },
    /// An error from the task library (calibration or trace files, bad samples).
    #[error(transparent)]
    Tasklib(#[from] tasklib::Error),
    /// HandyMan (glove sample or calibration) error.
    #[error(transparent)]
    Handyman(#[from] handyman::Error),
    /// The gamepad backend failed.
    #[error("gamepad: {0}")]
    Gamepad(String),
}

impl Error {
    /// An [`Error::Invalid`] for `field`.
    pub fn invalid(field: &'static str, message: impl Into<String>) -> Self {
        Self::Invalid {
            field,
            message: message.into(),
        }
    }

    /// An [`Error::Io`] saying what was being done.
    pub fn io(what: impl Into<String>, source: std::io::Error) -> Self {
        Self::Io {
            what: what.into(),
            source,
        }
    }
}

/// Result alias of the input crate.
pub type Result<T, E = Error> = std::result::Result<T, E>;
