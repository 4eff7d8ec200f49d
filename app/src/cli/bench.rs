//! `taskman bench`: benchmarks (`taskman bench sim`, `link`, `record`).

use anyhow::Context;
use engine::scenes::{GravityDir, Scene, SceneParams, run_hand};
use engine::urdf::LoadOptions;
use tasklib::FingerMode;
use workcell::WorkcellConfig;

use super::args::HandArgs;

/// Arguments of `taskman bench`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Which benchmark.
    #[command(subcommand)]
    pub which: Bench,
}

/// The benchmarks.
#[derive(Debug, clap::Subcommand)]
pub enum Bench {
    /// Simulation speed and grasp quality of the Rapier hand.
    #[command(after_help = super::examples::BENCH_SIM)]
    Sim(SimArgs),
    /// The master ⇄ slave link on loopback: bytes per cycle and per second, latency from
    /// glove sample to slave joint targets, round-trip time.
    #[command(after_help = super::examples::BENCH_LINK)]
    Link(super::bench_link::Args),
    /// Many cells at once on one lab network on loopback (a router here, a slave and a master
    /// process per cell): CPU per cell and missed control cycles (feature `zenoh`).
    #[command(after_help = super::examples::BENCH_LAB)]
    Lab(super::bench_lab::Args),
    /// What recording a session (MCAP) costs per cycle, and its bytes per minute.
    #[command(after_help = super::examples::BENCH_RECORD)]
    Record(super::bench_record::Args),
}

/// Scene of `taskman bench sim`.
#[derive(Debug, Clone, Copy, clap::ValueEnum)]
pub enum SceneArg {
    /// All joints through a periodic pattern.
    Hand,
    /// The hand's adapter grasps the box from its tray (3 fingers by default, `--mode`) and
    /// holds it under gravity.
    Grasp3,
}

/// Gravity direction.
#[derive(Debug, Clone, Copy, clap::ValueEnum)]
pub enum GravityArg {
    /// Along the fingers (−z).
    Down,
    /// Across the fingers (−y).
    Sideways,
}

/// Arguments of `taskman bench sim`.
#[derive(Debug, clap::Args)]
pub struct SimArgs {
    /// The hand (any hand whose adapter grasps a box; the `grasp3` scene's object is always
    /// the box).
    #[command(flatten)]
    pub hand: HandArgs,
    /// The grasp of the `grasp3` scene (2, 3 or 5 fingers).
    #[arg(long, default_value = "3")]
    pub mode: FingerMode,
    /// Scene.
    #[arg(long, value_enum, default_value = "grasp3")]
    pub scene: SceneArg,
    /// Seconds: the hold under gravity for `grasp3`, the whole run for `hand`.
    #[arg(long, default_value_t = 5.0)]
    pub seconds: f64,
    /// Time step (s).
    #[arg(long, default_value_t = 0.001)]
    pub dt: f32,
    /// Gravity direction.
    #[arg(long, value_enum, default_value = "down")]
    pub gravity: GravityArg,
    /// Print one JSON object.
    #[arg(long)]
    pub json: bool,
    /// `grasp3`: hold the grasp open loop (no object feedback), to compare.
    #[arg(long)]
    pub open_loop: bool,
}

/// Runs the subcommand.
pub fn run(args: &Args) -> anyhow::Result<()> {
    match &args.which {
        Bench::Sim(a) => sim(a),
        Bench::Link(a) => super::bench_link::run(a),
        Bench::Lab(a) => super::bench_lab::run(a),
        Bench::Record(a) => super::bench_record::run_cli(a),
    }
}

fn sim(a: &SimArgs) -> anyhow::Result<()> {
    let params = SceneParams {
        scene: match a.scene {
            SceneArg::Hand => Scene::Hand,
            SceneArg::Grasp3 => Scene::Grasp3,
        },
        seconds: a.seconds,
        dt: a.dt,
        gravity: match a.gravity {
            GravityArg::Down => GravityDir::Down,
            GravityArg::Sideways => GravityDir::Sideways,
        },
    };
    let r = match params.scene {
        Scene::Hand => {
            let model = engine::builtin::load_hand(&a.hand.hand, &LoadOptions::default())
                .with_context(|| a.hand.context())?;
            run_hand(&model, &params)?
        }
        Scene::Grasp3 => workcell::bench::grasp_hold(
            &WorkcellConfig {
                mode: a.mode,
                object_feedback: !a.open_loop,
                ..a.hand.workcell()
            },
            &params,
        )?,
    };
    if a.json {
        println!("{}", serde_json::to_string_pretty(&r)?);
        return Ok(());
    }
    println!(
        "{} on {} (dt {} s, gravity {}): {} steps, {:.0} steps/s, real-time factor {:.1}",
        match a.scene {
            SceneArg::Hand => "hand",
            SceneArg::Grasp3 => "grasp3",
        },
        r.hand,
        r.dt,
        match a.gravity {
            GravityArg::Down => "down",
            GravityArg::Sideways => "sideways",
        },
        r.steps,
        r.steps_per_s,
        r.real_time_factor
    );
    if let (Some(s), Some(d)) = (r.slip_mm, r.object_dropped) {
        let window = a.seconds.min(workcell::bench::SLIP_WINDOW);
        let object = if d {
            "the object was dropped"
        } else {
            "the object stayed held"
        };
        println!("  slip {s:.4} mm over the last {window} s of the hold; {object}");
    }
    println!(
        "  max mimic coupling error {:.2e} rad",
        r.max_coupling_error_rad
    );
    if cfg!(debug_assertions) {
        println!("  (debug build: timings are not representative; use --release)");
    }
    Ok(())
}
