//! `taskman bench` (to be written).

/// Arguments of `taskman bench`.
#[derive(Debug, clap::Args)]
pub struct Args {}

/// Runs the subcommand.
pub fn run(_args: &Args) -> anyhow::Result<()> {
    anyhow::bail!("`taskman bench` is not implemented yet")
}
