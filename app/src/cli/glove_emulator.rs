//! `taskman glove-emulator`: a CyberGlove on a pseudo-terminal, so the CyberGlove path
//! (`--input cyberglove:PATH` of `master`, the window's Input panel) can be tried without a
//! glove. It runs the `inputs` crate's emulator ([`inputs::GloveEmulator`], what the driver's
//! tests run against): a symlink at `--link` points at the pty, and the emulator answers the
//! glove protocol (polls, streaming, timestamps, status bytes) with the raw bytes of a trace
//! — a recorded one, or the synthetic operator's — replayed in a loop through an inverse
//! calibration, until `--duration` is over or the process is stopped (Ctrl-C).

use std::path::PathBuf;
use std::time::{Duration, Instant};

use anyhow::{Context, bail};
use handyman::glove::calibration::Calibration;
use inputs::emulator::{EmulatorConfig, GloveEmulator, raw_from_trace};
use inputs::protocol::SensorCount;

use super::session::session_trace;

/// Arguments of `taskman glove-emulator`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The path the driver opens: a symlink kept pointing at the emulator's pty (default:
    /// `taskman-glove` in the temporary directory; give each emulator its own).
    #[arg(long)]
    pub link: Option<PathBuf>,
    /// A glove trace to replay (CSV or VirtualHand); by default the synthetic operator.
    #[arg(long)]
    pub trace: Option<PathBuf>,
    /// What the synthetic operator performs: `session` (all 43 gestures) or gesture codes,
    /// comma-separated (`FORM3,GRASP3,3:YTP,FORM3,STANDBY`).
    #[arg(long, default_value = "session", conflicts_with = "trace")]
    pub script: String,
    /// The synthetic operator's seed.
    #[arg(long, default_value_t = 1, conflicts_with = "trace")]
    pub seed: u64,
    /// Sensors of the emulated glove (18 or 22; the driver's `sensors=` must match).
    #[arg(long, default_value_t = 22)]
    pub sensors: usize,
    /// Samples per second until the driver sets its own period.
    #[arg(long, default_value_t = 100.0)]
    pub rate: f64,
    /// The glove's calibration (as for the driver's `cal=FILE`), used backwards to turn the
    /// trace's angles into raw bytes; by default the driver's nominal one.
    #[arg(long)]
    pub cal: Option<PathBuf>,
    /// Stop after this many seconds (default: run until stopped).
    #[arg(long)]
    pub duration: Option<f64>,
}

/// Runs the subcommand: prints the path to give `--input cyberglove:`, then serves the glove.
pub fn run(args: &Args) -> anyhow::Result<()> {
    if !(args.rate.is_finite() && (0.1..=2000.0).contains(&args.rate)) {
        bail!(
            "--rate {}: must be between 0.1 and 2000 samples per second",
            args.rate
        );
    }
    if let Some(d) = args.duration
        && !(d.is_finite() && d > 0.0)
    {
        bail!("--duration {d}: must be a positive number of seconds");
    }
    let sensors = SensorCount::from_count(args.sensors).context("--sensors")?;
    let cal = match &args.cal {
        Some(p) => Calibration::load(p).with_context(|| format!("--cal {}", p.display()))?,
        None => Calibration::nominal_raw(),
    };
    let trace = match &args.trace {
        Some(p) => handyman::glove::load_trace(p, None)
            .with_context(|| format!("--trace {}", p.display()))?,
        None => session_trace(&args.script, args.seed, args.rate)?,
    };
    let seconds = trace.samples.last().map_or(0.0, |s| s.t);
    let what = match &args.trace {
        Some(p) => format!("{seconds:.1} s of {}", p.display()),
        None => format!(
            "{seconds:.1} s of the synthetic operator performing `{}` (seed {})",
            args.script, args.seed
        ),
    };
    let frames = raw_from_trace(&trace.samples, &cal).context("the glove's frames")?;
    let link = args
        .link
        .clone()
        .unwrap_or_else(|| std::env::temp_dir().join("taskman-glove"));
    let cfg = EmulatorConfig {
        sensors,
        period_s: 1.0 / args.rate,
        log_limit: 0,
        ..EmulatorConfig::new(&link, frames)
    };
    let emulator = GloveEmulator::start(cfg)
        .with_context(|| format!("starting the glove emulator at {}", link.display()))?;
    let option = if args.sensors == 18 {
        ",sensors=18"
    } else {
        ""
    };
    println!(
        "A {}-sensor CyberGlove is emulated at {}, replaying {what} in a loop.",
        args.sensors,
        emulator.path().display()
    );
    println!(
        "Use it with: --input cyberglove:{}{option}",
        emulator.path().display()
    );
    match args.duration {
        Some(d) => println!("It stops after {d} s (or Ctrl-C)."),
        None => println!("Ctrl-C stops it."),
    }
    let end = args
        .duration
        .map(|d| Instant::now() + Duration::from_secs_f64(d));
    serve(&emulator, end);
    let stats = emulator.stats();
    println!(
        "The glove emulator stopped after sending {} records ({} polls answered).",
        stats.records_sent, stats.polls
    );
    Ok(())
}

/// Reports each start and stop of the host's stream until `end` (never, if `None`).
fn serve(emulator: &GloveEmulator, end: Option<Instant>) {
    let mut streaming = false;
    loop {
        let wait = match end {
            Some(end) => match end.checked_duration_since(Instant::now()) {
                Some(d) if !d.is_zero() => d,
                _ => return,
            },
            None => Duration::from_secs(3600),
        };
        if let Some(s) = emulator.wait_stats(wait, |s| s.streaming != streaming) {
            streaming = s.streaming;
            if streaming {
                println!(
                    "A host started streaming ({} records sent so far).",
                    s.records_sent
                );
            } else {
                println!(
                    "The host stopped streaming ({} records sent).",
                    s.records_sent
                );
            }
        }
    }
}
