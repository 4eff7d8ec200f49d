//! `taskman scenario`: drive the slave from a task list (or the whole chain from a glove
//! trace) on the simulated hand, and report each task.

use std::path::PathBuf;

use anyhow::{Context, bail};
use handyman::glove::TraceFormat;
use tasklib::FingerMode;
use workcell::{Control, Gravity, Workcell, WorkcellConfig};

use super::args::{HandArgs, ObjectArgs, RecordArgs, finish_recording};

use super::progress::{Progress, Unit};
use crate::master_side::InProcess;
use crate::scenario::measure::percent;
use crate::scenario::{
    DirectSlave, TaskResult, parse_tasks, run_steps, run_trace_with_progress, tally,
};

/// What `taskman scenario --help` says first: what it does and how it judges a task.
pub fn long_about() -> clap::builder::StyledStr {
    format!(
        "Drive the simulated hand from a task list or a glove trace and report each task.\n\n\
         How a task is judged: {}",
        crate::scenario::measure::SUCCESS_RULE
    )
    .into()
}

/// Arguments of `taskman scenario`.
#[derive(Debug, Clone, clap::Args)]
pub struct Args {
    /// The hand.
    #[command(flatten)]
    pub hand: HandArgs,
    /// The object.
    #[command(flatten)]
    pub object: ObjectArgs,
    /// Whether objects weigh (the pistol-grip tool too: it rests in its cradle between grips).
    #[arg(long, value_enum, default_value_t = Gravity::On)]
    pub gravity: Gravity,
    /// Task list, e.g. `GRASP3,3:XTP:10mm,3:ZRN:15deg,STANDBY` (the slave is driven directly).
    #[arg(long, conflicts_with_all = ["glove", "synthetic"])]
    pub tasks: Option<String>,
    /// A glove trace (CSV or CyberGlove text) run through HandyMan → master → wire → slave.
    #[arg(long, conflicts_with = "synthetic")]
    pub glove: Option<PathBuf>,
    /// The `--glove` trace's format (`csv` or `virtualhand`); by default chosen from the
    /// extension.
    #[arg(long, requires = "glove", value_parser = super::recognize::parse_format)]
    pub format: Option<TraceFormat>,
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
    /// What the slave executes: `task` (TaskMan's tasks, recognized from the glove) or
    /// `joint` (the paper's baseline: the glove's joint angles mapped directly onto the hand;
    /// needs `--glove` or `--synthetic`, and reports each grasp instead of each task).
    #[arg(long, value_enum, default_value_t = Control::Task)]
    pub control: Control,
    /// Grasps run open loop, as the paper's hand did: the fingertips follow the targets
    /// without correcting for where the simulated object really is (by default they do).
    #[arg(long)]
    pub open_loop: bool,
    /// The MCAP recording: the whole chain with `--glove` or `--synthetic` (`--glove F
    /// --record R.mcap` records the samples read from F, so `--glove R.mcap` replays the same
    /// session); with `--tasks`, the slave's task inputs, states, joints and object (no glove,
    /// master or link); with `--control joint`, the glove angles executed, joints and object.
    #[command(flatten)]
    pub record: RecordArgs,
}

/// The finger mode of the first grasp in `codes`, if any.
fn first_mode(codes: &str) -> Option<FingerMode> {
    codes
        .split(',')
        .filter_map(|c| {
            c.trim()
                .split(':')
                .take(2)
                .collect::<Vec<_>>()
                .join(":")
                .parse::<tasklib::Gesture>()
                .ok()
        })
        .find_map(|g| match g {
            tasklib::Gesture::Grasp(k) => k.mode(),
            tasklib::Gesture::Manipulate { mode, .. } => Some(mode),
            _ => None,
        })
}

impl Args {
    /// Starts the `--record` recording, if asked for, on the simulated clock: the command,
    /// the hand, what the slave executes, who measures the joints and the object, and `extra`.
    fn start_recording(
        &self,
        cell: &Workcell,
        extra: &[(&str, String)],
    ) -> anyhow::Result<Option<crate::recorder::Recorder>> {
        let mut meta = vec![
            ("command", "scenario".to_string()),
            ("hand", self.hand.hand.clone()),
            ("clock", "simulated".into()),
            ("control", self.control.to_string()),
        ];
        meta.extend(crate::recorder::cell_metadata(cell));
        meta.extend(extra.iter().cloned());
        self.record.start(0, &meta)
    }

    fn workcell(&self, mode: FingerMode) -> anyhow::Result<Workcell> {
        Workcell::new(WorkcellConfig {
            object: self.object.object,
            mode,
            gravity: self.gravity,
            object_feedback: !self.open_loop,
            control: self.control,
            ..self.hand.workcell()
        })
        .with_context(|| self.hand.context())
    }
}

/// Runs `taskman scenario`; fails (non-zero exit) when a task fails (the rule:
/// [`crate::scenario::measure::SUCCESS_RULE`]).
pub fn run(args: &Args) -> anyhow::Result<()> {
    if args.control == Control::Joint {
        return run_joint_space(args);
    }
    let results = if let Some(list) = &args.tasks {
        let steps = parse_tasks(list)?;
        let mode = args
            .mode
            .or_else(|| first_mode(list))
            .unwrap_or(FingerMode::Three);
        let mut direct = DirectSlave::new(args.workcell(mode)?);
        let recorder = args.start_recording(direct.cell(), &[("tasks", list.clone())])?;
        direct.set_recorder(recorder.clone());
        let results = run_steps(&mut direct, &steps);
        finish_recording(recorder.as_ref())?;
        results
    } else {
        let (trace, codes) = if let Some(path) = &args.glove {
            let t = super::recognize::load_trace_arg(path, args.format)
                .with_context(|| format!("--glove {}", path.display()))?;
            (t, String::new())
        } else if let Some(seed) = args.synthetic {
            let t = super::session::session_trace(&args.script, seed, 100.0)?;
            (t, args.script.clone())
        } else {
            bail!("give --tasks, --glove FILE or --synthetic SEED");
        };
        let mode = args
            .mode
            .or_else(|| first_mode(&codes))
            .unwrap_or(FingerMode::Three);
        let mut side = InProcess::new(args.workcell(mode)?);
        let recorder = args.start_recording(side.slave().cell(), &[])?;
        side.set_recorder(recorder.clone());
        let mut progress = Progress::new("glove samples", trace.samples.len() as f64, Unit::Count);
        let results = run_trace_with_progress(&mut side, &trace, &mut |done, _| {
            progress.update(done as f64, "");
        })?;
        progress.finish();
        finish_recording(recorder.as_ref())?;
        results
    };
    print_results(&results, args.json)
}

/// `scenario --control joint`: the glove trace in joint space, one line per grasp.
fn run_joint_space(args: &Args) -> anyhow::Result<()> {
    if args.tasks.is_some() {
        bail!(
            "--control joint drives the hand with the glove's joint angles: give --glove FILE or \
             --synthetic SEED, not --tasks"
        );
    }
    let (trace, codes) = if let Some(path) = &args.glove {
        let t = super::recognize::load_trace_arg(path, args.format)
            .with_context(|| format!("--glove {}", path.display()))?;
        (t, String::new())
    } else if let Some(seed) = args.synthetic {
        (
            super::session::session_trace(&args.script, seed, 100.0)?,
            args.script.clone(),
        )
    } else {
        bail!("give --glove FILE or --synthetic SEED");
    };
    let mode = args
        .mode
        .or_else(|| first_mode(&codes))
        .unwrap_or(FingerMode::Three);
    let mut cell = args.workcell(mode)?;
    let recorder = args.start_recording(&cell, &[])?;
    let mut progress = Progress::new("glove samples", trace.samples.len() as f64, Unit::Count);
    let grasps =
        crate::scenario::run_joint(&mut cell, &trace, recorder.as_ref(), &mut |done, _| {
            progress.update(done as f64, "");
        });
    progress.finish();
    finish_recording(recorder.as_ref())?;
    let grasps = grasps?;
    let drops = cell.object().map_or(0, |o| o.drops);
    if args.json {
        for g in &grasps {
            println!("{}", serde_json::to_string(g)?);
        }
    } else {
        println!(
            "{:<6} {:>8} {:>8} {:>5} {:>7} {:>8} {:>7}",
            "grasp", "start s", "length s", "held", "held s", "moved mm", "dropped"
        );
        let yes_no = |b: bool| if b { "yes" } else { "no" };
        for (i, g) in grasps.iter().enumerate() {
            println!(
                "{:<6} {:>8.2} {:>8.2} {:>5} {:>7.2} {:>8.1} {:>7}",
                i + 1,
                g.start,
                g.seconds,
                yes_no(g.held),
                g.held_seconds,
                g.moved_mm,
                yes_no(g.dropped)
            );
        }
        let held = grasps.iter().filter(|g| g.held).count();
        println!(
            "joint space on {}: {} grasps, {held} held the object, {drops} drops, {} failed cycles",
            cell.adapter().name(),
            grasps.len(),
            cell.errors()
        );
    }
    if let Some(e) = cell.error() {
        bail!("the last cycle failed: {e}");
    }
    Ok(())
}

fn print_results(results: &[TaskResult], json: bool) -> anyhow::Result<()> {
    let (ok, applicable) = tally(results);
    if json {
        for r in results {
            println!("{}", serde_json::to_string(r)?);
        }
    } else {
        print_table(results);
        let skipped = results.len() - applicable;
        if skipped > 0 {
            println!("{ok}/{applicable} tasks succeeded ({skipped} not applicable in this scene)");
        } else {
            println!("{ok}/{applicable} tasks succeeded");
        }
    }
    if ok < applicable {
        bail!("{} of {applicable} tasks failed", applicable - ok);
    }
    Ok(())
}

fn print_table(results: &[TaskResult]) {
    println!(
        "{:<12} {:>7} {:>10} {:>10} {:>7} {:>5} {:>11} {:>7}  note",
        "task", "success", "commanded", "achieved", "reached", "limit", "unintended", "dropped"
    );
    let yes_no = |b: bool| if b { "yes" } else { "no" };
    for r in results {
        let success = if r.applicable {
            yes_no(r.success)
        } else {
            "n/a"
        };
        let reached = r
            .reached
            .map_or_else(|| "-".to_string(), |x| format!("{:.0} %", percent(x)));
        let limit = if r.unit.is_empty() {
            "-"
        } else {
            yes_no(r.workspace_limit)
        };
        println!(
            "{:<12} {:>7} {:>7.1} {:<3}{:>7.1} {:<3}{:>7} {:>5} {:>8.2} {:<3}{:>7}  {}",
            r.task,
            success,
            r.commanded,
            r.unit,
            r.achieved,
            r.unit,
            reached,
            limit,
            r.unintended,
            r.unit,
            yes_no(r.dropped),
            r.note.as_deref().unwrap_or("")
        );
    }
}
