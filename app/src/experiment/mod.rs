//! `taskman experiment`: the paper's experiments (Sec. V) in simulation, with a panel of
//! synthetic operators, in task space and joint space. The CLI is `cli::experiment`; this is
//! the logic, one file per part:
//!
//! - [`classify`](mod@classify): Table III's classes (success, no movement, false movement, drop), shared
//!   with the end-to-end test;
//! - [`task`] and [`joint`]: one attempt in task space (the whole chain) and in joint space
//!   (the paper's direct mapping of glove joints to robot joints);
//! - [`table3`], [`table4`], [`fig12`]: the protocols (20 attempts per DoF; the maximum
//!   attained range; ten X-translate cycles with both recognizers);
//! - [`paper`]: the paper's own numbers, printed beside ours;
//! - [`summary`]: `summary.json`; [`report`]: `report.md`/`report.html`; [`csv`]: the CSVs;
//!   [`plots`]: the PNG/SVG charts;
//! - [`parallel`]: the jobs over the cores, in a fixed order (a seed gives one result).

pub mod classify;
pub mod csv;
pub mod fig12;
pub mod joint;
pub mod panel;
pub mod paper;
pub mod parallel;
pub mod plots;
pub mod report;
pub mod summary;
pub mod table3;
pub mod table4;
pub mod task;

pub use classify::{Outcome, classify};
pub use panel::{Panel, Space};

use std::path::Path;

use crate::error::Result;

/// Which experiment to run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Which {
    /// Table III: success and failure rates, 20 attempts per DoF, task vs joint space.
    Table3,
    /// Table IV: the maximum attained range of motion per DoF, task vs joint space.
    Table4,
    /// Fig. 12: Y-rotate drift over ten X-translate cycles, paper vs robust recognizer.
    Fig12,
    /// All three.
    All,
}

impl Which {
    /// Whether this choice runs `other` (a single experiment, not `All`).
    pub fn includes(self, other: Which) -> bool {
        self == Which::All || self == other
    }
}

/// What one run measured (the experiments not run are `None`).
#[derive(Debug, Clone, PartialEq)]
pub struct Results {
    /// The panel the experiments ran with.
    pub panel: Panel,
    /// Table III, if run.
    pub table3: Option<table3::Table3>,
    /// Table IV, if run.
    pub table4: Option<table4::Table4>,
    /// Fig. 12, if run.
    pub fig12: Option<fig12::Fig12>,
}

/// Progress of one experiment: `(experiment, done, total)`; called from worker threads.
pub type ProgressFn<'a> = dyn Fn(Which, usize, usize) + Sync + 'a;

/// Runs `which` with `panel` on up to `threads` threads.
pub fn run(
    which: Which,
    panel: &Panel,
    threads: usize,
    progress: &ProgressFn<'_>,
) -> Result<Results> {
    let table3 = which
        .includes(Which::Table3)
        .then(|| table3::run(panel, threads, &|d, t| progress(Which::Table3, d, t)))
        .transpose()?;
    let table4 = which
        .includes(Which::Table4)
        .then(|| table4::run(panel, threads, &|d, t| progress(Which::Table4, d, t)))
        .transpose()?;
    let fig12 = which
        .includes(Which::Fig12)
        .then(|| fig12::run_panel(panel, threads, &|d, t| progress(Which::Fig12, d, t)))
        .transpose()?;
    Ok(Results {
        panel: panel.clone(),
        table3,
        table4,
        fig12,
    })
}

/// Writes everything `results` holds into `dir` (made if missing): `report.md`,
/// `report.html`, `summary.json`, the CSVs and the plots; returns the files written.
pub fn write(results: &Results, dir: &Path) -> Result<Vec<std::path::PathBuf>> {
    std::fs::create_dir_all(dir).map_err(|source| crate::Error::Io {
        path: dir.to_path_buf(),
        source,
    })?;
    let mut files = csv::write(results, dir)?;
    files.extend(plots::write(results, dir)?);
    files.push(summary::write(results, dir)?);
    files.extend(report::write(results, dir, &files)?);
    Ok(files)
}
