//! `taskman demo`: the whole TaskMan chain in the terminal — a synthetic operator performs a
//! session; HandyMan recognizes it; the master sends one task byte + displacement per cycle
//! over the wire codec to the slave, which acknowledges. Simulated time, no window.

use std::io::Write;

use anyhow::Context;
use handyman::operator::SyntheticOperator;
use handyman::recognizer::{HandymanConfig, Pipeline};
use tasklib::slave::Slave;
use tasklib::state::MasterState;
use tasklib::wire::TaskCommand;

/// Arguments of `taskman demo`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Operator seed.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Glove sample rate (Hz).
    #[arg(long, default_value_t = 100.0)]
    pub rate: f64,
}

/// Runs the subcommand.
pub fn run(args: &Args) -> anyhow::Result<()> {
    let mut op = SyntheticOperator::new(args.seed);
    let script = op.session_script();
    let trace = op.render(&script, args.rate)?;
    let mut pipeline = Pipeline::new(HandymanConfig::default(), MasterState::Standby)?;
    let mut slave = Slave::new();
    let stdout = std::io::stdout();
    let mut out = std::io::BufWriter::new(stdout.lock());
    writeln!(
        out,
        "synthetic operator {} performs a {:.0} s session at {} Hz; one 3-byte frame per 40 ms cycle",
        args.seed,
        script.duration(),
        args.rate
    )?;
    writeln!(
        out,
        "{:>7}  {:<12} {:<10} {:<10} {:>8}  frame",
        "t [s]", "gesture", "master", "slave", "dx"
    )?;
    let mut reports = Vec::new();
    let (mut frames, mut bytes) = (0u64, 0u64);
    let mut last = (MasterState::Standby, String::new());
    for s in &trace.samples {
        reports.clear();
        pipeline
            .push(s, &mut reports)
            .context("recognizing the synthetic trace")?;
        for r in &reports {
            let cmd = pipeline.master_mut().command(r.output.active_dx());
            let frame = cmd.encode();
            frames += 1;
            bytes += frame.len() as u64;
            let decoded = TaskCommand::decode(&frame)?;
            let _ = slave.receive(decoded);
            pipeline.master_mut().on_ack(slave.ack());
            let slave_label = slave.state().label();
            if (r.state, slave_label.clone()) != last {
                writeln!(
                    out,
                    "{:7.2}  {:<12} {:<10} {:<10} {:>8.1}  {:02x} {:02x} {:02x}",
                    r.output.t,
                    r.output.gesture.map_or_else(|| "-".into(), |g| g.code()),
                    r.state.label(),
                    slave_label,
                    cmd.dx,
                    frame[0],
                    frame[1],
                    frame[2]
                )?;
                last = (r.state, slave_label);
            }
        }
    }
    let secs = trace.samples.last().map_or(0.0, |s| s.t).max(1e-9);
    writeln!(
        out,
        "{frames} frames, {bytes} bytes: {:.0} bytes/s of task payload (15 joint angles as f32 would be {:.0} bytes/s); slave rejections: {}",
        bytes as f64 / secs,
        frames as f64 * 60.0 / secs,
        slave.rejections().total()
    )?;
    Ok(out.flush()?)
}
