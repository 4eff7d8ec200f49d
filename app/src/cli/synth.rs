//! `taskman synth`: synthetic operator traces as CSV.

use std::path::PathBuf;

use anyhow::{Context, bail};
use handyman::glove::csv::write_csv;
use handyman::operator::{OperatorProfile, SyntheticOperator};
use tasklib::{FingerMode, Gesture};

/// Arguments of `taskman synth`.
#[derive(Debug, clap::Args)]
#[command(group(clap::ArgGroup::new("what").required(true).args(["gesture", "session"])))]
pub struct Args {
    /// Gesture code (`STANDBY`, `FORM3`, `GRASP3`, `3:XTP`, `XTP` with --mode, `TRIGSQ`, …).
    #[arg(long)]
    pub gesture: Option<String>,
    /// A whole session: standby → formation → grasp → manipulations → release, all 43 gestures.
    #[arg(long)]
    pub session: bool,
    /// Finger mode for a bare manipulation code such as `XTP`.
    #[arg(long, value_parser = parse_mode)]
    pub mode: Option<FingerMode>,
    /// Repetitions of the gesture (each with its natural return).
    #[arg(long, default_value_t = 3)]
    pub cycles: u32,
    /// Operator seed: traits, stroke variation and noise all follow from it.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Glove sample rate (Hz); timestamps are jittered like a real glove's.
    #[arg(long, default_value_t = 100.0)]
    pub rate: f64,
    /// Operator profile: `realistic` (seeded variability), `ideal` or `noisy`.
    #[arg(long, default_value = "realistic")]
    pub profile: String,
    /// Output CSV file (written atomically; has a `label` column with the ground truth).
    #[arg(long)]
    pub out: PathBuf,
}

/// Parses a finger mode (2, 3 or 5).
pub fn parse_mode(s: &str) -> Result<FingerMode, String> {
    s.parse().map_err(|e: tasklib::ParseError| e.to_string())
}

/// Runs the subcommand.
pub fn run(args: &Args) -> anyhow::Result<()> {
    let profile = match args.profile.as_str() {
        "realistic" => OperatorProfile::random(args.seed),
        "ideal" => OperatorProfile::ideal(),
        "noisy" => OperatorProfile::noisy(args.seed),
        other => bail!("unknown profile `{other}` (expected realistic, ideal or noisy)"),
    };
    let mut op = SyntheticOperator::with_profile(profile, args.seed);
    let script = match &args.gesture {
        Some(code) => {
            let g = Gesture::parse_with_mode(code, args.mode)?;
            op.gesture_script(g, args.cycles)?.0
        }
        None => op.session_script(),
    };
    let trace = op.render(&script, args.rate)?;
    write_csv(&args.out, &trace.samples, trace.labels.as_deref())
        .with_context(|| format!("writing {}", args.out.display()))?;
    eprintln!(
        "wrote {} samples ({:.1} s at {} Hz) to {}",
        trace.samples.len(),
        script.duration(),
        args.rate,
        args.out.display()
    );
    Ok(())
}
