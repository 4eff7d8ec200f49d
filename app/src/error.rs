//! The error type of the app library (`trainer`, `render`, `ui`); the CLI wraps it in `anyhow`.

use std::path::PathBuf;

/// Errors of the trainer, the renderer and the window.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// The task library refused something (a bad sample, an invalid configuration).
    #[error(transparent)]
    Tasklib(#[from] tasklib::Error),
    /// HandyMan refused something (a bad glove sample or trace, a recognizer setting).
    #[error(transparent)]
    Handyman(#[from] handyman::Error),
    /// The engine refused something (a hand that does not load, a bad joint index).
    #[error(transparent)]
    Engine(#[from] engine::Error),
    /// The slave side could not be assembled or run (a hand, adapter or object that does not
    /// fit).
    #[error(transparent)]
    Workcell(#[from] workcell::Error),
    /// No wgpu adapter (GPU or software rasterizer) could be found.
    #[error("no wgpu adapter available: {0}")]
    NoAdapter(String),
    /// A wgpu device could not be created or a GPU operation failed.
    #[error("GPU error: {0}")]
    Gpu(String),
    /// An argument was out of range.
    #[error("{0}")]
    Invalid(String),
    /// A file could not be written.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// PNG encoding failed.
    #[error("PNG encoding: {0}")]
    Png(#[from] png::EncodingError),
    /// The training history database failed.
    #[error("training history: {0}")]
    History(#[from] rusqlite::Error),
    /// An experiment could not be run (`taskman experiment`).
    #[error("experiment: {0}")]
    Experiment(String),
    /// A plot could not be drawn or written.
    #[error("{path}: the plot could not be drawn: {message}")]
    Plot {
        /// The plot's file.
        path: PathBuf,
        /// What went wrong.
        message: String,
    },
    /// The window could not be opened.
    #[error("{0}")]
    Window(String),
}

/// Result alias of the app library.
pub type Result<T, E = Error> = std::result::Result<T, E>;
