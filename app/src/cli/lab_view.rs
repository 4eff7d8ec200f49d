//! `taskman lab`: the cells the lab network carries, live — cell, hand, master operator,
//! state, sync, round-trip time, loss, holds — from the statuses their slaves and masters
//! publish (5 Hz) and their liveliness tokens. A table on a terminal; `--json` one line per
//! update of a cell.

#[cfg(feature = "zenoh")]
use std::time::{Duration, Instant};

use super::transport::LabArgs;

/// Arguments of `taskman lab`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The lab network.
    #[command(flatten)]
    pub lab: LabArgs,
    /// One JSON line per update of a cell (with a `"cell"` field), else a table once a second.
    #[arg(long)]
    pub json: bool,
    /// Stop after this many seconds (default: run until interrupted).
    #[arg(long)]
    pub duration: Option<f64>,
}

/// Runs the subcommand.
#[cfg(feature = "zenoh")]
pub fn run(args: &Args) -> anyhow::Result<()> {
    use super::net;
    let lab = args.lab.open()?;
    let mut watch = lab::LabWatch::open(&lab)?;
    let start = Instant::now();
    let end = args
        .duration
        .map(|d| start + Duration::from_secs_f64(d.max(0.0)));
    let mut next_table = start + Duration::from_secs(1);
    loop {
        let now = Instant::now();
        if end.is_some_and(|e| now >= e) {
            break;
        }
        let wake = end.map_or(next_table, |e| e.min(next_table));
        let changed = watch.poll(Some(wake));
        if args.json {
            for c in changed {
                if let Some(v) = watch.cells().get(&c) {
                    net::json_line(v)?;
                }
            }
        } else if Instant::now() >= next_table {
            net::text_line(&table(watch.cells().values()))?;
            next_table += Duration::from_secs(1);
        }
    }
    if !args.json {
        net::text_line(&table(watch.cells().values()))?;
    }
    lab.close();
    Ok(())
}

/// Without the `zenoh` feature: a clear error.
#[cfg(not(feature = "zenoh"))]
pub fn run(_args: &Args) -> anyhow::Result<()> {
    Err(super::transport::no_zenoh())
}

/// The cells as a text table.
#[cfg(feature = "zenoh")]
pub fn table<'a>(cells: impl Iterator<Item = &'a lab::CellView>) -> String {
    let dash = || "-".to_string();
    let mut out = format!(
        "{:<12} {:<14} {:<12} {:<10} {:<5} {:>8} {:>6} {:>5}  {}",
        "cell", "hand", "operator", "state", "sync", "rtt ms", "loss %", "holds", "slave"
    );
    let mut n = 0;
    for c in cells {
        n += 1;
        out.push('\n');
        out.push_str(&format!(
            "{:<12} {:<14} {:<12} {:<10} {:<5} {:>8} {:>6} {:>5}  {}",
            c.cell,
            c.hand.clone().unwrap_or_else(dash),
            if c.master_alive {
                c.operator.clone().unwrap_or_else(dash)
            } else {
                dash()
            },
            c.state.clone().unwrap_or_else(dash),
            c.sync
                .map_or_else(dash, |s| if s { "yes" } else { "no" }.into()),
            c.rtt_ms.map_or_else(dash, |r| format!("{r:.2}")),
            c.loss.map_or_else(dash, |l| format!("{:.1}", l * 100.0)),
            c.holds.map_or_else(dash, |h| h.to_string()),
            if !c.slave_alive {
                "gone"
            } else if c.hold == Some(true) {
                "HOLD"
            } else {
                "up"
            },
        ));
    }
    if n == 0 {
        out.push_str("\n(no cells seen yet)");
    }
    out
}
