//! `taskman recognize` (to be written).

/// Arguments of `taskman recognize`.
#[derive(Debug, clap::Args)]
pub struct Args {}

/// Runs the subcommand.
pub fn run(_args: &Args) -> anyhow::Result<()> {
    anyhow::bail!("`taskman recognize` is not implemented yet")
}
