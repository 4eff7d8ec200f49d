//! `taskman check-urdf` (to be written).

/// Arguments of `taskman check-urdf`.
#[derive(Debug, clap::Args)]
pub struct Args {}

/// Runs the subcommand.
pub fn run(_args: &Args) -> anyhow::Result<()> {
    anyhow::bail!("`taskman check-urdf` is not implemented yet")
}
