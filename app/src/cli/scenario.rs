//! `taskman scenario`: drive the slave from a task list (or the whole chain from a glove
//! trace) on the simulated hand, and report each task.

use std::path::PathBuf;

use anyhow::{Context, bail};
use tasklib::FingerMode;

use crate::scenario::{ObjectChoice, ScenarioRig, TaskResult, parse_tasks, run_steps, run_trace};

/// Arguments of `taskman scenario`.
#[derive(Debug, Clone, clap::Args)]
pub struct Args {
    /// Hand: `builtin:dlr_hit_hand` or a URDF path (any other hand runs the generic adapter).
    #[arg(long, default_value = engine::builtin::DEFAULT_HAND)]
    pub hand: String,
    /// TOML overrides for the generic adapter (finger chains, tips, thumb, palm frame).
    #[arg(long)]
    pub hand_toml: Option<PathBuf>,
    /// Object: box, cylinder, sphere, pistol or spacemouse.
    #[arg(long, default_value = "box")]
    pub object: String,
    /// Task list, e.g. `GRASP3,3:XTP:10mm,3:ZRN:15deg,STANDBY` (the slave is driven directly).
    #[arg(long, conflicts_with_all = ["glove", "synthetic"])]
    pub tasks: Option<String>,
    /// A glove trace (CSV or CyberGlove text) run through HandyMan → master → wire → slave.
    #[arg(long, conflicts_with = "synthetic")]
    pub glove: Option<PathBuf>,
    /// The synthetic operator with this seed performs `--script` through the whole chain.
    #[arg(long)]
    pub synthetic: Option<u64>,
    /// The synthetic operator's script: `session` or gesture codes
    /// (`FORM3,GRASP3,3:XTP,FORM3,STANDBY`).
    #[arg(
        long,
        default_value = "FORM3,GRASP3,3:XTP,3:YTP,3:ZTN,3:XRP,3:YRN,3:ZRP,FORM3,STANDBY"
    )]
    pub script: String,
    /// Finger mode the object is placed for (2, 3 or 5); by default the first grasp's.
    #[arg(long)]
    pub mode: Option<FingerMode>,
    /// One JSON object per task on its own line.
    #[arg(long)]
    pub json: bool,
}

/// The finger mode of the first grasp in `codes`, if any.
fn first_mode(codes: &str) -> Option<FingerMode> {
    codes
        .split(',')
        .filter_map(|c| c.trim().parse::<tasklib::Gesture>().ok())
        .find_map(|g| match g {
            tasklib::Gesture::Grasp(k) => k.mode(),
            tasklib::Gesture::Manipulate { mode, .. } => Some(mode),
            _ => None,
        })
}

/// Runs `taskman scenario`.
pub fn run(args: &Args) -> anyhow::Result<()> {
    let object: ObjectChoice = args.object.parse()?;
    let results = if let Some(list) = &args.tasks {
        let steps = parse_tasks(list)?;
        let mode = args
            .mode
            .or_else(|| first_mode(list))
            .unwrap_or(FingerMode::Three);
        let mut rig = ScenarioRig::new(&args.hand, args.hand_toml.as_deref(), object, mode)?;
        run_steps(&mut rig, &steps)
    } else {
        let (trace, codes) = if let Some(path) = &args.glove {
            let t = handyman::glove::load_trace(path, None)
                .with_context(|| format!("--glove {}", path.display()))?;
            (t, String::new())
        } else if let Some(seed) = args.synthetic {
            let t = super::rig::session_trace(&args.script, seed, 100.0)?;
            (t, args.script.clone())
        } else {
            bail!("give --tasks, --glove FILE or --synthetic SEED");
        };
        let mode = args
            .mode
            .or_else(|| first_mode(&codes))
            .unwrap_or(FingerMode::Three);
        let mut rig = ScenarioRig::new(&args.hand, args.hand_toml.as_deref(), object, mode)?;
        run_trace(&mut rig, &trace)?
    };
    print_results(&results, args.json)
}

fn print_results(results: &[TaskResult], json: bool) -> anyhow::Result<()> {
    if json {
        for r in results {
            println!("{}", serde_json::to_string(r)?);
        }
        return Ok(());
    }
    println!(
        "{:<12} {:>7} {:>10} {:>10} {:>11} {:>8}  note",
        "task", "success", "commanded", "achieved", "unintended", "dropped"
    );
    for r in results {
        println!(
            "{:<12} {:>7} {:>7.1} {:<3}{:>7.1} {:<3}{:>8.2} {:<3}{:>7}  {}",
            r.task,
            r.success,
            r.commanded,
            r.unit,
            r.achieved,
            r.unit,
            r.unintended,
            r.unit,
            r.dropped,
            r.note.as_deref().unwrap_or("")
        );
    }
    let ok = results.iter().filter(|r| r.success).count();
    println!("{ok}/{} tasks succeeded", results.len());
    Ok(())
}
