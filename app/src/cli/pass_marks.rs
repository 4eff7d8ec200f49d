//! `taskman pass-marks`: the training pass marks from a panel of good synthetic operators.

use std::path::PathBuf;

use anyhow::{Context, bail};
use handyman::training::lessons;

use crate::cli::args::HandArgs;
use crate::cli::progress::{Progress, Unit};
use crate::trainer::panel::{self, PanelMarks};
use crate::trainer::store::write_atomic;

/// Arguments of `taskman pass-marks`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The hand the panel runs on.
    #[command(flatten)]
    pub hand: HandArgs,
    /// The lesson (its identifier, e.g. `standby` or `grasps`), or `all`.
    #[arg(long, default_value = "all")]
    pub lesson: String,
    /// Good synthetic operators in the panel (seeds `--seed`, `--seed`+1, …).
    #[arg(long, default_value_t = 8)]
    pub operators: usize,
    /// The first panel operator's seed.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Where to write the marks (JSON, written atomically); the trainer ships
    /// `assets/training/pass_marks.json`.
    #[arg(long)]
    pub out: PathBuf,
}

/// Runs the subcommand.
pub fn run(args: &Args) -> anyhow::Result<()> {
    if args.operators < 2 {
        bail!(
            "a panel needs at least 2 operators to have a spread (got {})",
            args.operators
        );
    }
    let chosen: Vec<_> = if args.lesson == "all" {
        lessons::all()
    } else {
        let l = lessons::by_id(&args.lesson).with_context(|| {
            let ids: Vec<&str> = lessons::all().iter().map(|l| l.id).collect();
            format!(
                "no lesson `{}` (expected all or one of {})",
                args.lesson,
                ids.join(", ")
            )
        })?;
        vec![l]
    };
    let hand = args.hand.hand.clone();
    let toml = args.hand.hand_toml.as_deref();
    let total = chosen.len() * args.operators;
    let mut progress = Progress::new("panel of good operators", total as f64, Unit::Count);
    let mut done = 0usize;
    let mut out = PanelMarks {
        hand: hand.clone(),
        operators: args.operators,
        seed: args.seed,
        lessons: Vec::new(),
    };
    for lesson in &chosen {
        progress.update(done as f64, lesson.id);
        let marks = panel::pass_marks(&hand, toml, lesson, args.operators, args.seed, || {
            done += 1;
            progress.update(done as f64, lesson.id);
        })
        .with_context(|| format!("lesson {}", lesson.id))?;
        out.lessons.push(marks);
    }
    progress.finish();
    let json = serde_json::to_string_pretty(&out)?;
    write_atomic(&args.out, format!("{json}\n").as_bytes())
        .with_context(|| format!("cannot write {}", args.out.display()))?;
    for l in &out.lessons {
        let marks: Vec<String> = l
            .marks
            .iter()
            .map(|m| format!("{} {:.2}", m.metric.label(), m.mark()))
            .collect();
        println!("{}: {}", l.lesson, marks.join("; "));
    }
    println!(
        "Wrote the pass marks of {} lesson(s) from {} operators to {}.",
        out.lessons.len(),
        args.operators,
        args.out.display()
    );
    Ok(())
}
