//! `--transport udp|zenoh` and the lab network's options, shared by `taskman master`,
//! `taskman slave` and `taskman lab`. Zenoh is the cargo feature `zenoh`; without it,
//! `--transport zenoh` says how to build it.

use std::path::PathBuf;

#[cfg(feature = "zenoh")]
use anyhow::Context;

/// How the link's datagrams travel.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, clap::ValueEnum)]
pub enum Transport {
    /// Point to point over UDP (the paper's link).
    #[default]
    Udp,
    /// The lab's Zenoh network: a cell of many (`--lab`, `--cell`, `--zenoh-connect`).
    Zenoh,
}

/// Zenoh's mode for this process.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, clap::ValueEnum)]
pub enum ZenohMode {
    /// A peer (on one machine, or beside a router).
    #[default]
    Peer,
    /// A client of one router.
    Client,
    /// A router (across machines; `taskman lab --zenoh-mode router` can be the lab's router).
    Router,
}

/// The lab network's options.
#[derive(Debug, Clone, clap::Args)]
pub struct LabArgs {
    /// The lab's name (every key starts `taskman/<lab>/`).
    #[arg(long, default_value = "default")]
    pub lab: String,
    /// A Zenoh endpoint to connect to, `tcp/HOST:PORT` (repeatable). Multicast scouting is
    /// off: peers and routers are found only here, or by those they connect to.
    #[arg(long = "zenoh-connect", value_name = "tcp/HOST:PORT")]
    pub zenoh_connect: Vec<String>,
    /// A Zenoh endpoint to listen on, `tcp/HOST:PORT` (repeatable).
    #[arg(long = "zenoh-listen", value_name = "tcp/HOST:PORT")]
    pub zenoh_listen: Vec<String>,
    /// A Zenoh configuration file (JSON5; TLS, user/password, …): its settings apply, then
    /// the options given here.
    #[arg(long = "zenoh-config", value_name = "FILE")]
    pub zenoh_config: Option<PathBuf>,
    /// Zenoh's mode for this process.
    #[arg(long = "zenoh-mode", value_enum, default_value_t = ZenohMode::Peer)]
    pub zenoh_mode: ZenohMode,
}

/// The transport and, for Zenoh, the cell.
#[derive(Debug, Clone, clap::Args)]
pub struct TransportArgs {
    /// How datagrams travel: `udp` (point to point, the default) or `zenoh` (the lab
    /// network; a taskman built with `--features zenoh`).
    #[arg(long, value_enum, default_value_t = Transport::Udp)]
    pub transport: Transport,
    /// The cell (one master, one slave) on the lab network (`--transport zenoh`).
    #[arg(long, default_value = "cell1")]
    pub cell: String,
    /// The lab network.
    #[command(flatten)]
    pub lab: LabArgs,
}

/// The error for `--transport zenoh` (and `taskman lab`) in a build without it
/// ([`crate::carrier::NO_ZENOH`]); what `main` prints after `error: `.
pub fn no_zenoh() -> anyhow::Error {
    anyhow::anyhow!(crate::carrier::NO_ZENOH)
}

#[cfg(feature = "zenoh")]
impl LabArgs {
    /// The lab network's configuration.
    pub fn config(&self) -> lab::LabConfig {
        lab::LabConfig {
            mode: match self.zenoh_mode {
                ZenohMode::Peer => lab::Mode::Peer,
                ZenohMode::Client => lab::Mode::Client,
                ZenohMode::Router => lab::Mode::Router,
            },
            connect: self.zenoh_connect.clone(),
            listen: self.zenoh_listen.clone(),
            config_file: self.zenoh_config.clone(),
            ..lab::LabConfig::new(&self.lab)
        }
    }

    /// Joins the lab network.
    pub fn open(&self) -> anyhow::Result<lab::Lab> {
        Ok(lab::Lab::open(&self.config())?)
    }
}

/// How long a master asks the lab whether its cell has a master already.
#[cfg(feature = "zenoh")]
pub use crate::carrier::zenoh::ASK;

#[cfg(feature = "zenoh")]
impl TransportArgs {
    /// The master's end of the cell, for `operator` (`take_over`: replace a current master).
    pub fn master(
        &self,
        operator: &str,
        take_over: bool,
    ) -> anyhow::Result<crate::carrier::zenoh::ZenohMaster> {
        let lab = self.lab.open()?;
        crate::carrier::zenoh::ZenohMaster::open(&lab, &self.cell, operator, take_over)
            .with_context(|| format!("--cell {}", self.cell))
    }

    /// The slave's end of the cell.
    pub fn slave(&self) -> anyhow::Result<crate::carrier::zenoh::ZenohSlave> {
        let lab = self.lab.open()?;
        let c = lab::SlaveCarrier::open(&lab, &self.cell)
            .with_context(|| format!("--cell {}", self.cell))?;
        Ok(crate::carrier::zenoh::ZenohSlave::new(c))
    }
}

#[cfg(test)]
mod tests {
    /// What `taskman master --transport zenoh` (and `slave`, `lab`) says in a build without
    /// the feature: `main` prints it as `error: …` and exits with status 1. Tested here, on
    /// the function both the feature-less CLI paths and the window call, since the
    /// workspace's test build has the feature on.
    #[test]
    fn the_feature_less_error_is_a_sentence_that_says_how_to_build_it() {
        let e = super::no_zenoh().to_string();
        assert!(
            e.starts_with("this taskman was built without the `zenoh` feature"),
            "{e}"
        );
        assert!(e.contains("--features zenoh"), "{e}");
        assert!(e.contains("--transport udp"), "{e}");
        assert!(!e.contains('{') && !e.contains('\n'), "one sentence: {e}");
    }
}
