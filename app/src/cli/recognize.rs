//! `taskman recognize`: HandyMan and the master state machine over a glove trace.

use std::collections::BTreeMap;
use std::io::Write;
use std::path::PathBuf;

use anyhow::Context;
use handyman::glove::{TraceFormat, load_trace};
use handyman::recognizer::eval::{Evaluation, truths_at};
use handyman::recognizer::{CycleReport, HandymanConfig, Pipeline, RecognizerKind};
use serde::Serialize;
use tasklib::state::MasterState;
use tasklib::{FingerMode, Gesture};

/// Arguments of `taskman recognize`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Glove trace (CSV or VirtualHand recording), or an MCAP session recording (its glove
    /// channel).
    #[arg(long, required_unless_present = "print_config")]
    pub input: Option<PathBuf>,
    /// Trace format; by default chosen from the extension.
    #[arg(long, value_parser = parse_format)]
    pub format: Option<TraceFormat>,
    /// Start the master already grasped in this finger mode (for isolated manipulations).
    #[arg(long, value_parser = super::synth::parse_mode)]
    pub mode: Option<FingerMode>,
    /// Manipulation classifier: `robust` (default, drift-free) or `paper` (Eq. 1 literally).
    #[arg(long, value_parser = parse_kind)]
    pub recognizer: Option<RecognizerKind>,
    /// HandyMan configuration (TOML); missing fields take their defaults.
    #[arg(long)]
    pub config: Option<PathBuf>,
    /// One JSON object per cycle on stdout instead of the summary.
    #[arg(long)]
    pub json: bool,
    /// Print the HandyMan configuration in force as TOML (the defaults, with `--config` and
    /// `--recognizer` applied) — what `--config` reads — and exit.
    #[arg(long)]
    pub print_config: bool,
}

/// `--format`'s value parser.
pub(super) fn parse_format(s: &str) -> Result<TraceFormat, String> {
    s.parse().map_err(|e: tasklib::ParseError| e.to_string())
}

/// Loads the trace a command's option names, in `format` or the one its extension implies;
/// when the extension tells none, the error says to pass `--format` (every command that
/// takes a trace file this way has it). An MCAP recording (`.mcap`) gives its glove channel;
/// a recording cut short gives what was read, with a warning on stderr.
pub(super) fn load_trace_arg(
    path: &std::path::Path,
    format: Option<TraceFormat>,
) -> anyhow::Result<handyman::glove::Trace> {
    if format.is_none() && crate::recorder::replay::is_recording(path) {
        let replay = crate::recorder::replay::Replay::open(path)?;
        if let Some(damage) = &replay.damage {
            eprintln!("warning: {damage}");
        }
        return Ok(replay.trace);
    }
    if format.is_none() && TraceFormat::from_path(path).is_err() {
        let known = TraceFormat::ALL.map(TraceFormat::name).join(" or ");
        anyhow::bail!(
            "{}: cannot tell the trace format from its extension (.csv is csv, .txt or .vh \
             virtualhand); name it with --format {known}",
            path.display()
        );
    }
    Ok(load_trace(path, format)?)
}

fn parse_kind(s: &str) -> Result<RecognizerKind, String> {
    s.parse().map_err(|e: tasklib::ParseError| e.to_string())
}

/// One cycle as printed with `--json`.
#[derive(Debug, Serialize)]
struct CycleLine {
    t: f64,
    gesture: Option<String>,
    state: String,
    dof: Option<&'static str>,
    dx: f32,
    rejected: Option<String>,
}

impl From<&CycleReport> for CycleLine {
    fn from(r: &CycleReport) -> Self {
        Self {
            t: (r.output.t * 1e4).round() / 1e4,
            gesture: r.output.gesture.map(Gesture::code),
            state: r.state.label(),
            dof: r.output.active.map(|d| d.code()),
            dx: (r.output.active_dx() * 100.0).round() / 100.0,
            rejected: r.rejection.map(|x| x.to_string()),
        }
    }
}

/// `cfg` as a `handyman.toml` for `--config`, with a header saying what it is.
fn config_toml(cfg: &HandymanConfig) -> String {
    format!(
        "# HandyMan configuration for `taskman recognize --config FILE`: every parameter, \
         here with its value in force.\n# Fields left out take their defaults.\n\n{}",
        cfg.to_toml()
    )
}

/// Runs the subcommand.
pub fn run(args: &Args) -> anyhow::Result<()> {
    let mut cfg = match &args.config {
        Some(p) => HandymanConfig::load(p)?,
        None => HandymanConfig::default(),
    };
    if let Some(k) = args.recognizer {
        cfg.recognizer = k;
    }
    if args.print_config {
        print!("{}", config_toml(&cfg));
        return Ok(());
    }
    let Some(input) = &args.input else {
        anyhow::bail!("--input FILE is needed: the glove trace to recognize");
    };
    let trace = load_trace_arg(input, args.format)?;
    let start = args.mode.map_or(MasterState::Standby, MasterState::Grasp);
    let mut pipeline = Pipeline::new(cfg, start)?;
    let reports = pipeline
        .run(&trace.samples)
        .with_context(|| format!("recognizing {}", input.display()))?;

    let stdout = std::io::stdout();
    let mut out = std::io::BufWriter::new(stdout.lock());
    if args.json {
        for r in &reports {
            serde_json::to_writer(&mut out, &CycleLine::from(r))?;
            writeln!(out)?;
        }
        return Ok(out.flush()?);
    }
    let secs =
        trace.samples.last().map_or(0.0, |s| s.t) - trace.samples.first().map_or(0.0, |s| s.t);
    writeln!(
        out,
        "{}: {} samples over {secs:.2} s → {} cycles ({} recognizer), final state {}",
        input.display(),
        trace.samples.len(),
        reports.len(),
        match pipeline.recognizer().config().recognizer {
            RecognizerKind::Robust => "robust",
            RecognizerKind::Paper => "paper",
        },
        pipeline.master().state()
    )?;
    let mut counts: BTreeMap<String, u32> = BTreeMap::new();
    for g in reports.iter().filter_map(|r| r.output.gesture) {
        *counts.entry(g.code()).or_default() += 1;
    }
    writeln!(out, "cycles per recognized gesture:")?;
    for (g, n) in &counts {
        writeln!(out, "  {g:<12} {n}")?;
    }
    let rejected = pipeline.master().rejections().total();
    writeln!(
        out,
        "rejected transitions: {rejected}; spikes filtered: {}",
        pipeline.recognizer().spikes_filtered()
    )?;
    if let Some(labels) = &trace.labels {
        let times: Vec<f64> = trace.samples.iter().map(|s| s.t).collect();
        let mut eval = Evaluation::default();
        eval.add(&reports, &truths_at(&reports, &times, labels));
        writeln!(out, "against the label column:\n{}", eval.table())?;
    }
    Ok(out.flush()?)
}
