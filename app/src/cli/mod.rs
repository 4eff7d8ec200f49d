//! Subcommands, one file each.

use clap::{Parser, Subcommand};

pub mod args;
pub mod bench;
pub mod bench_lab;
pub mod bench_link;
pub mod bench_record;
#[cfg(feature = "zenoh")]
mod bench_relay;
pub mod check_urdf;
pub mod demo;
pub mod examples;
pub mod experiment;
pub mod glove_emulator;
pub mod hand_emulator;
pub mod lab_view;
mod malloc_tuning;
pub mod master;
pub(crate) mod net;
pub mod pair;
pub mod pass_marks;
mod progress;
pub mod recognize;
pub mod render;
pub mod scenario;
pub mod session;
pub mod slave;
pub mod synth;
pub mod transport;
pub mod window;

/// TaskMan Studio: gesture-commanded task-space telemanipulation of robot hands.
#[derive(Debug, Parser)]
#[command(name = "taskman", version, about, long_about = None)]
pub struct Cli {
    /// Subcommand; none opens the trainer window (`taskman window` with its defaults).
    #[command(subcommand)]
    pub command: Option<Command>,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// The TaskMan chain in the terminal: operator → HandyMan → master → link → slave → hand.
    #[command(after_help = examples::DEMO)]
    Demo(demo::Args),
    /// Generate synthetic glove traces (one gesture, or a whole session) as CSV.
    #[command(after_help = examples::SYNTH)]
    Synth(synth::Args),
    /// Run HandyMan and the master state machine over a glove trace.
    #[command(after_help = examples::RECOGNIZE)]
    Recognize(recognize::Args),
    /// Load a URDF hand and report what was found.
    #[command(after_help = examples::CHECK_URDF)]
    CheckUrdf(check_urdf::Args),
    /// Benchmarks (`taskman bench sim`, …).
    #[command(after_help = examples::BENCH)]
    Bench(bench::Args),
    /// Render the 3D scene off-screen (no window) to a PNG.
    #[command(after_help = examples::RENDER)]
    Render(render::Args),
    /// Open the trainer window (what `taskman` with no arguments does).
    #[command(after_help = examples::WINDOW)]
    Window(window::Args),
    /// The hand's side of the link: UDP or Zenoh commands → slave → adapter → sim or real hand.
    #[command(after_help = examples::SLAVE)]
    Slave(slave::Args),
    /// The operator's side of the link: glove → HandyMan → master → UDP or Zenoh commands.
    #[command(after_help = examples::MASTER)]
    Master(master::Args),
    /// The cells on the lab's Zenoh network, live (builds with the `zenoh` feature).
    #[command(after_help = examples::LAB)]
    Lab(lab_view::Args),
    /// Make a new pairing key file for the link (mode 0600).
    Pair(pair::Args),
    /// A reference `udp-joints` receiver that simulates the hand and answers with its state.
    #[command(after_help = examples::HAND_EMULATOR)]
    HandEmulator(hand_emulator::Args),
    /// A CyberGlove emulated on a pseudo-terminal, for `--input cyberglove:PATH` without a glove.
    #[command(after_help = examples::GLOVE_EMULATOR)]
    GloveEmulator(glove_emulator::Args),
    /// Drive the simulated hand from a task list or a glove trace and report each task.
    #[command(after_help = examples::SCENARIO, long_about = scenario::long_about())]
    Scenario(scenario::Args),
    /// Run the paper's experiments (Table III, Table IV, Fig. 12) and write a report.
    #[command(after_help = examples::EXPERIMENT)]
    Experiment(experiment::Args),
    /// Set the training pass marks from a panel of good synthetic operators.
    #[command(after_help = examples::PASS_MARKS)]
    PassMarks(pass_marks::Args),
}

/// Runs the parsed command line.
pub fn run(cli: Cli) -> anyhow::Result<()> {
    match cli.command {
        Some(Command::Demo(a)) => demo::run(&a),
        Some(Command::Synth(a)) => synth::run(&a),
        Some(Command::Recognize(a)) => recognize::run(&a),
        Some(Command::CheckUrdf(a)) => check_urdf::run(&a),
        Some(Command::Bench(a)) => bench::run(&a),
        Some(Command::Render(a)) => render::run(&a),
        Some(Command::Window(a)) => window::run(&a),
        Some(Command::Slave(a)) => slave::run(&a),
        Some(Command::Master(a)) => master::run(&a),
        Some(Command::Lab(a)) => lab_view::run(&a),
        Some(Command::Pair(a)) => pair::run(&a),
        Some(Command::HandEmulator(a)) => hand_emulator::run(&a),
        Some(Command::GloveEmulator(a)) => glove_emulator::run(&a),
        Some(Command::Scenario(a)) => scenario::run(&a),
        Some(Command::Experiment(a)) => experiment::run(&a),
        Some(Command::PassMarks(a)) => pass_marks::run(&a),
        None => window::run(&window::Args::default()),
    }
}
