//! `taskman synth` (to be written).

/// Arguments of `taskman synth`.
#[derive(Debug, clap::Args)]
pub struct Args {}

/// Runs the subcommand.
pub fn run(_args: &Args) -> anyhow::Result<()> {
    anyhow::bail!("`taskman synth` is not implemented yet")
}
