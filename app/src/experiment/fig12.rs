//! Fig. 12: ten full-range X-translate cycles (out and back) in 3-finger mode through HandyMan
//! alone, with the paper's literal Eq. 1 recognizer and with the robust one; the Y-rotate
//! command drifts in the paper's (bursts of false recognition, coupled to X-translate) and
//! should not in the robust one. The drift is the worst |Y-rotate| command as a share of its
//! range.

use handyman::operator::SyntheticOperator;
use handyman::recognizer::{HandymanConfig, Pipeline, RecognizerKind};
use serde::Serialize;
use tasklib::{Dof, Gesture};

use crate::error::Result;

/// X-translate cycles per run (the paper's ten).
pub const CYCLES: u32 = 10;
/// Glove sample rate of the runs (Hz).
pub const RATE_HZ: f64 = 100.0;

/// One operator's ten cycles with one recognizer.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DriftRun {
    /// The operator's seed.
    pub operator: u64,
    /// `paper` or `robust`.
    pub recognizer: &'static str,
    /// Recognition cycle times (s).
    pub t: Vec<f64>,
    /// The Δx command of every DoF at each cycle (DoF order XR, XT, YR, YT, ZR, ZT).
    pub dx: Vec<[f32; 6]>,
    /// The Y-rotate command's range (±deg).
    pub yr_range: f32,
    /// The largest |Y-rotate| command (deg).
    pub max_yr: f32,
    /// The largest |X-translate| command (mm).
    pub max_xt: f32,
    /// The X-translate command at the end (mm): near 0 after ten out-and-back cycles.
    pub end_xt: f32,
}

impl DriftRun {
    /// The worst unintended Y-rotation as a percentage of its range.
    pub fn drift_pct(&self) -> f32 {
        if self.yr_range > 0.0 {
            100.0 * self.max_yr / self.yr_range
        } else {
            0.0
        }
    }
}

/// The recognizer's name in the report and `summary.json`.
pub const fn name(kind: RecognizerKind) -> &'static str {
    match kind {
        RecognizerKind::Paper => "paper",
        RecognizerKind::Robust => "robust",
    }
}

/// Ten full-range 3-finger X-translate cycles by operator `seed` through HandyMan with
/// recognizer `kind` (the rest of the configuration at its defaults).
pub fn run(kind: RecognizerKind, seed: u64) -> Result<DriftRun> {
    let cfg = HandymanConfig {
        recognizer: kind,
        ..HandymanConfig::default()
    };
    let yr_range = cfg.range[Dof::YR.index()];
    let mut op = SyntheticOperator::new(seed);
    let g = Gesture::Manipulate {
        mode: tasklib::FingerMode::Three,
        manip: tasklib::gesture::Manipulation {
            dof: Dof::XT,
            dir: tasklib::gesture::Direction::Positive,
        },
    };
    let (script, start) = op.gesture_script(g, CYCLES)?;
    let trace = op.render(&script, RATE_HZ)?;
    let mut p = Pipeline::new(cfg, start)?;
    let reports = p.run(&trace.samples)?;
    let max = |dof: Dof| {
        reports
            .iter()
            .map(|r| r.output.dx[dof.index()].abs())
            .fold(0.0, f32::max)
    };
    Ok(DriftRun {
        operator: seed,
        recognizer: name(kind),
        t: reports.iter().map(|r| r.output.t).collect(),
        dx: reports.iter().map(|r| r.output.dx).collect(),
        yr_range,
        max_yr: max(Dof::YR),
        max_xt: max(Dof::XT),
        end_xt: reports.last().map_or(0.0, |r| r.output.dx[Dof::XT.index()]),
    })
}

/// Fig. 12 over a panel: every operator with both recognizers (paper first).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Fig12 {
    /// The paper's recognizer, one run per operator.
    pub paper: Vec<DriftRun>,
    /// The robust recognizer, one run per operator.
    pub robust: Vec<DriftRun>,
}

impl Fig12 {
    /// The worst drift (% of range) of a recognizer's runs.
    pub fn max_drift_pct(runs: &[DriftRun]) -> f32 {
        runs.iter().map(DriftRun::drift_pct).fold(0.0, f32::max)
    }

    /// The run with the worst drift of `runs` (the curve the report plots).
    pub fn worst(runs: &[DriftRun]) -> Option<&DriftRun> {
        runs.iter()
            .max_by(|a, b| a.drift_pct().total_cmp(&b.drift_pct()))
    }
}

/// Fig. 12 for every operator of `panel`, both recognizers, on up to `threads` threads;
/// `progress(done, total)` after each run.
pub fn run_panel(
    panel: &super::Panel,
    threads: usize,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Fig12> {
    let jobs: Vec<(RecognizerKind, u64)> = [RecognizerKind::Paper, RecognizerKind::Robust]
        .into_iter()
        .flat_map(|k| panel.operators.iter().map(move |&s| (k, s)))
        .collect();
    let total = jobs.len();
    let runs = super::parallel::map(&jobs, threads, &|&(k, s)| run(k, s), &|d| {
        progress(d, total);
    });
    let mut fig = Fig12 {
        paper: Vec::new(),
        robust: Vec::new(),
    };
    for r in runs {
        let r = r?;
        if r.recognizer == name(RecognizerKind::Paper) {
            fig.paper.push(r);
        } else {
            fig.robust.push(r);
        }
    }
    Ok(fig)
}
