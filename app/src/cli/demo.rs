//! `taskman demo`: the whole TaskMan chain in the terminal — a synthetic operator performs a
//! session; HandyMan recognizes it; the master sends one task byte + displacement per cycle
//! (in a link datagram) to the slave, which acknowledges; the slave's workcell drives the
//! simulated hand and the box. Simulated time, no window.

use std::io::Write;

use anyhow::Context;
use handyman::operator::SyntheticOperator;
use handyman::recognizer::HandymanConfig;
use tasklib::state::MasterState;
use workcell::{ObjectKind, Workcell, WorkcellConfig};

use crate::master_side::{InProcess, MasterSide, SlaveEndpoint};

/// Arguments of `taskman demo`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Operator seed.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Glove sample rate (Hz).
    #[arg(long, default_value_t = 100.0)]
    pub rate: f64,
    /// The object in front of the hand.
    #[arg(long, value_enum, default_value_t = ObjectKind::Auto)]
    pub object: ObjectKind,
}

/// Runs the subcommand.
pub fn run(args: &Args) -> anyhow::Result<()> {
    let mut op = SyntheticOperator::new(args.seed);
    let script = op.session_script();
    let trace = op.render(&script, args.rate)?;
    let cell = Workcell::new(WorkcellConfig {
        object: args.object,
        ..WorkcellConfig::default()
    })?;
    let mut slave = InProcess::new(cell);
    let mut master = MasterSide::new(HandymanConfig::default())?;
    let stdout = std::io::stdout();
    let mut out = std::io::BufWriter::new(stdout.lock());
    writeln!(
        out,
        "synthetic operator {} performs a {:.0} s session at {} Hz; one 3-byte task frame per 40 ms cycle, in an 8-byte link datagram",
        args.seed,
        script.duration(),
        args.rate
    )?;
    writeln!(
        out,
        "{:>7}  {:<12} {:<10} {:<10} {:>8}  frame     object",
        "t [s]", "gesture", "master", "slave", "dx"
    )?;
    let mut last = (MasterState::Standby, String::new());
    for s in &trace.samples {
        let cycles = master
            .push(s, s.t, &mut slave, None)
            .context("recognizing the synthetic trace")?
            .to_vec();
        slave.advance_to(s.t, usize::MAX);
        for c in cycles {
            let r = c.report;
            let slave_label = slave.slave().state().label();
            if (r.state, slave_label.clone()) == last {
                continue;
            }
            let Some(command) = c.command else {
                continue;
            };
            let frame = command.encode();
            let object = slave.cell().object().map_or_else(String::new, |o| {
                format!(
                    "{}{}",
                    if o.held {
                        "held"
                    } else if o.on_support {
                        "on the tray"
                    } else {
                        "free"
                    },
                    if o.dropped { ", dropped" } else { "" }
                )
            });
            writeln!(
                out,
                "{:7.2}  {:<12} {:<10} {:<10} {:>8.1}  {:02x} {:02x} {:02x}  {object}",
                r.output.t,
                r.output.gesture.map_or_else(|| "-".into(), |g| g.code()),
                r.state.label(),
                slave_label,
                command.dx,
                frame[0],
                frame[1],
                frame[2]
            )?;
            last = (r.state, slave_label);
        }
    }
    let secs = trace.samples.last().map_or(0.0, |s| s.t).max(1e-9);
    let commands = master.commands();
    let o = slave.cell().object();
    writeln!(
        out,
        "{commands} commands, {} bytes: {:.0} bytes/s of link payload (15 joint angles as f32 would be {:.0} bytes/s); slave: {}, {} refused; object dropped {} times, re-placed {} times",
        slave.bytes_sent(),
        slave.bytes_sent() as f64 / secs,
        commands as f64 * 60.0 / secs,
        master.sync(),
        slave.slave().link().counters().refused,
        o.map_or(0, |o| o.drops),
        o.map_or(0, |o| o.replaced),
    )?;
    Ok(out.flush()?)
}
