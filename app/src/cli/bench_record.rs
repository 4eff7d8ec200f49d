//! `taskman bench record`: what recording costs. The synthetic operator's session runs in
//! process twice at once, in lockstep — without a recorder and with one writing to a
//! temporary MCAP file — and each glove sample's cycle (the master side's push, the slave's
//! control cycles due by then) is timed; the medians are compared, and the file's size per
//! minute of session given.

use std::time::Instant;

use handyman::recognizer::HandymanConfig;
use serde::Serialize;
use workcell::Workcell;

use super::args::HandArgs;
use super::session::session_trace;
use crate::master_side::{InProcess, MasterSide};
use crate::recorder::Recorder;

/// Arguments of `taskman bench record`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The hand.
    #[command(flatten)]
    pub hand: HandArgs,
    /// The synthetic operator's seed.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// The script (`session`: all 43 gestures).
    #[arg(long, default_value = "session")]
    pub script: String,
    /// Print one JSON object.
    #[arg(long)]
    pub json: bool,
}

/// What `taskman bench record` measured.
#[derive(Debug, Serialize)]
pub struct RecordBench {
    /// The hand.
    pub hand: String,
    /// Glove-sample cycles timed per run.
    pub cycles: usize,
    /// Median cycle without recording (µs).
    pub median_us_plain: f64,
    /// Median cycle while recording (µs).
    pub median_us_recording: f64,
    /// The difference (µs).
    pub overhead_us: f64,
    /// Messages written.
    pub messages: u64,
    /// The file's size (bytes).
    pub file_bytes: u64,
    /// Session length (s of simulated time).
    pub session_s: f64,
    /// File bytes per minute of session.
    pub bytes_per_minute: f64,
}

/// One session's master and slave sides, recording into `recorder` if given.
struct Run {
    side: InProcess,
    master: MasterSide,
    times: Vec<f64>,
}

impl Run {
    fn new(args: &Args, recorder: Option<&Recorder>) -> anyhow::Result<Self> {
        let mut side = InProcess::new(Workcell::new(args.hand.workcell())?);
        let mut master = MasterSide::new(HandymanConfig::default())?;
        side.set_recorder(recorder.cloned());
        master.set_recorder(recorder.cloned());
        Ok(Self {
            side,
            master,
            times: Vec::new(),
        })
    }

    /// One glove sample's cycle: the master side's push, the control cycles due by then.
    fn cycle(&mut self, s: &handyman::GloveSample) -> anyhow::Result<()> {
        let started = Instant::now();
        self.master.push(s, s.t, &mut self.side, None)?;
        self.side.advance_to(s.t, usize::MAX);
        self.times.push(started.elapsed().as_secs_f64());
        Ok(())
    }
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    v.get(v.len() / 2).copied().unwrap_or(0.0)
}

/// Runs the benchmark: the two sessions advance in lockstep, sample by sample (which of the
/// two goes first alternates), so a busy machine slows both alike.
pub fn bench(args: &Args) -> anyhow::Result<RecordBench> {
    let dir = tempfile_dir()?;
    let path = dir.join("bench.mcap");
    let trace = session_trace(&args.script, args.seed, 100.0)?;
    let recorder = Recorder::create(&path, 0, &[("command", "bench record".into())])?;
    let mut plain = Run::new(args, None)?;
    let mut rec = Run::new(args, Some(&recorder))?;
    for (i, s) in trace.samples.iter().enumerate() {
        if i % 2 == 0 {
            plain.cycle(s)?;
            rec.cycle(s)?;
        } else {
            rec.cycle(s)?;
            plain.cycle(s)?;
        }
    }
    recorder.finish()?;
    let span = trace.samples.last().map_or(0.0, |s| s.t);
    let (messages, _) = recorder.written();
    let file_bytes = std::fs::metadata(&path)?.len();
    let _ = std::fs::remove_dir_all(&dir);
    let (p, r) = (median(&mut plain.times) * 1e6, median(&mut rec.times) * 1e6);
    Ok(RecordBench {
        hand: args.hand.hand.clone(),
        cycles: plain.times.len(),
        median_us_plain: p,
        median_us_recording: r,
        overhead_us: r - p,
        messages,
        file_bytes,
        session_s: span,
        bytes_per_minute: file_bytes as f64 / (span / 60.0).max(1e-9),
    })
}

/// A fresh directory under the system's temporary directory.
fn tempfile_dir() -> anyhow::Result<std::path::PathBuf> {
    let dir = std::env::temp_dir().join(format!("taskman-bench-record-{}", std::process::id()));
    std::fs::create_dir_all(&dir)?;
    Ok(dir)
}

/// Runs `taskman bench record`.
pub fn run_cli(args: &Args) -> anyhow::Result<()> {
    let b = bench(args)?;
    if args.json {
        println!("{}", serde_json::to_string_pretty(&b)?);
        return Ok(());
    }
    println!(
        "{} cycles on {}: median {:.1} µs without recording, {:.1} µs recording ({:+.1} µs); \
         {} messages, {} for {:.0} s of session ({:.1} MiB per minute)",
        b.cycles,
        b.hand,
        b.median_us_plain,
        b.median_us_recording,
        b.overhead_us,
        b.messages,
        tasklib::file::human_bytes(b.file_bytes),
        b.session_s,
        b.bytes_per_minute / (1 << 20) as f64
    );
    if cfg!(debug_assertions) {
        println!("  (debug build: timings are not representative; use --release)");
    }
    Ok(())
}
