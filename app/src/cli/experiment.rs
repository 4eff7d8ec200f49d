//! `taskman experiment`: the paper's experiments (Sec. V: Table III, Table IV, Fig. 12) in
//! simulation with a panel of synthetic operators, written as a report with tables beside the
//! paper's, CSVs, plots and `summary.json` (see `crate::experiment`).

use std::path::PathBuf;
use std::sync::Mutex;

use anyhow::Context;
use tasklib::Dof;

use super::progress::{Progress, Unit};
use crate::experiment::{self, Panel, Space, Which};

/// Arguments of `taskman experiment`.
#[derive(Debug, Clone, clap::Args)]
pub struct Args {
    /// Which experiment: `table3`, `table4`, `fig12` or `all`.
    #[arg(value_enum)]
    pub which: Which,
    /// The folder the report goes in (made if missing).
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// Synthetic operators in the panel.
    #[arg(long, default_value_t = 5, value_parser = clap::value_parser!(u16).range(1..=100))]
    pub operators: u16,
    /// Table III's attempts per DoF (the paper's protocol is 20; fewer for a quick look).
    #[arg(long, default_value_t = 20, value_parser = clap::value_parser!(u16).range(1..=1000))]
    pub attempts: u16,
    /// Seed of the run: the same seed gives the same results.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Worker threads (0: one per core). The results do not depend on it.
    #[arg(long, default_value_t = 0)]
    pub threads: usize,
}

fn name(w: Which) -> &'static str {
    match w {
        Which::Table3 => "Table III",
        Which::Table4 => "Table IV",
        Which::Fig12 => "Fig. 12",
        Which::All => "all",
    }
}

/// Runs `taskman experiment`.
pub fn run(a: &Args) -> anyhow::Result<()> {
    // Fail before minutes of work when the folder cannot take the report.
    std::fs::create_dir_all(&a.out)
        .with_context(|| format!("the report folder {} could not be made", a.out.display()))?;
    let probe = a.out.join(".taskman-experiment-probe");
    std::fs::write(&probe, b"")
        .with_context(|| format!("the report folder {} cannot be written", a.out.display()))?;
    let _ = std::fs::remove_file(&probe);
    let threads = if a.threads == 0 {
        std::thread::available_parallelism().map_or(1, usize::from)
    } else {
        a.threads
    };
    let panel = Panel {
        attempts: usize::from(a.attempts),
        ..Panel::new(usize::from(a.operators), a.seed)
    };
    let bar: Mutex<Option<(Which, Progress)>> = Mutex::new(None);
    let progress = |w: Which, done: usize, total: usize| {
        let Ok(mut b) = bar.lock() else { return };
        if b.as_ref().is_none_or(|(at, _)| *at != w) {
            if let Some((_, p)) = b.take() {
                p.finish();
            }
            *b = Some((w, Progress::new(name(w), total as f64, Unit::Count)));
        }
        if let Some((_, p)) = b.as_mut() {
            p.update(done as f64, "");
        }
    };
    let results = experiment::run(a.which, &panel, threads, &progress)
        .with_context(|| format!("the experiment {} failed", name(a.which)))?;
    if let Ok(mut b) = bar.lock()
        && let Some((_, p)) = b.take()
    {
        p.finish();
    }
    let files = experiment::write(&results, &a.out)
        .with_context(|| format!("the report could not be written to {}", a.out.display()))?;
    print_summary(&results);
    println!(
        "Wrote {} files to {} (open report.md or report.html).",
        files.len(),
        a.out.display()
    );
    Ok(())
}

fn print_summary(r: &experiment::Results) {
    if let Some(t3) = &r.table3 {
        println!("Table III, success (paper): task space | joint space");
        for dof in Dof::ALL {
            let m = |s| 100.0 * t3.fractions(s, dof)[0];
            let p = |s| experiment::paper::table3(s, dof)[0];
            println!(
                "  {}: {:>3.0} % ({:>3.0} %) | {:>3.0} % ({:>3.0} %)",
                dof.code(),
                m(Space::Task),
                p(Space::Task),
                m(Space::Joint),
                p(Space::Joint)
            );
        }
    }
    if let Some(t4) = &r.table4 {
        println!("Table IV, maximum range (paper): task space | joint space");
        for dof in Dof::ALL {
            let u = dof.unit();
            let p = |s| experiment::paper::table4_range(s, dof);
            println!(
                "  {}: {:.1} {u} ({} {u}) | {:.1} {u} ({} {u})",
                dof.code(),
                t4.max_range(Space::Task, dof),
                p(Space::Task),
                t4.max_range(Space::Joint, dof),
                p(Space::Joint)
            );
        }
    }
    if let Some(f) = &r.fig12 {
        use crate::experiment::fig12::Fig12;
        println!(
            "Fig. 12, worst Y-rotate drift over 10 X-translate cycles: paper recognizer {:.1} % of its range, robust {:.1} %",
            Fig12::max_drift_pct(&f.paper),
            Fig12::max_drift_pct(&f.robust)
        );
    }
}
