//! One Zenoh session for the lab: its configuration (multicast scouting off, endpoints
//! explicit) and the cells' two ends opened on it.

use std::path::PathBuf;
use std::time::{Duration, Instant};

use zenoh::Wait;

use crate::keys::{CellKeys, check_name};
use crate::{Error, Result};

/// The Zenoh mode of a session.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Mode {
    /// A peer: talks to the peers and routers it connects to or that connect to it.
    #[default]
    Peer,
    /// A client: talks through the one router it connects to.
    Client,
    /// A router: routes between peers and clients (across machines).
    Router,
}

impl Mode {
    const fn json(self) -> &'static str {
        match self {
            Self::Peer => "\"peer\"",
            Self::Client => "\"client\"",
            Self::Router => "\"router\"",
        }
    }
}

/// How to join the lab network.
#[derive(Debug, Clone, Default)]
pub struct LabConfig {
    /// The lab's name (the second chunk of every key).
    pub lab: String,
    /// Peer, client or router.
    pub mode: Mode,
    /// Endpoints to connect to (`tcp/HOST:PORT`).
    pub connect: Vec<String>,
    /// Endpoints to listen on (`tcp/HOST:PORT`).
    pub listen: Vec<String>,
    /// A Zenoh configuration file (JSON5): its settings apply, then `mode`, `connect` and
    /// `listen` where given.
    pub config_file: Option<PathBuf>,
    /// How long [`Lab::open`] waits for a peer or router at `connect` (zero: not at all).
    pub connect_wait: Duration,
}

impl LabConfig {
    /// A peer of `lab` with no endpoints yet.
    pub fn new(lab: &str) -> Self {
        Self {
            lab: lab.to_string(),
            connect_wait: Duration::from_secs(5),
            ..Self::default()
        }
    }

    /// The Zenoh configuration this describes.
    pub fn zenoh(&self) -> Result<zenoh::Config> {
        let mut c = match &self.config_file {
            Some(p) => zenoh::Config::from_file(p).map_err(|e| Error::ConfigFile {
                path: p.clone(),
                reason: e.to_string(),
            })?,
            None => zenoh::Config::default(),
        };
        let set = |c: &mut zenoh::Config, key: &str, value: &str| {
            c.insert_json5(key, value).map_err(|e| Error::Config {
                key: key.to_string(),
                reason: e.to_string(),
            })
        };
        let file = self.config_file.is_some();
        if !file || self.mode != Mode::Peer {
            set(&mut c, "mode", self.mode.json())?;
        }
        if !file {
            // Discovery only over the links given: no multicast on the lab's network.
            set(&mut c, "scouting/multicast/enabled", "false")?;
        }
        for (key, endpoints) in [
            ("connect/endpoints", &self.connect),
            ("listen/endpoints", &self.listen),
        ] {
            endpoints.iter().try_for_each(|e| check_endpoint(e))?;
            if !file || !endpoints.is_empty() {
                let list = serde_json::to_string(endpoints).map_err(|e| Error::Config {
                    key: key.to_string(),
                    reason: e.to_string(),
                })?;
                set(&mut c, key, &list)?;
            }
        }
        Ok(c)
    }
}

/// Checks that `endpoint` is `tcp/HOST:PORT` (the only transport this build has).
pub fn check_endpoint(endpoint: &str) -> Result<()> {
    let bad = |reason: &str| Error::BadEndpoint {
        endpoint: endpoint.to_string(),
        reason: reason.to_string(),
    };
    let Some(addr) = endpoint.strip_prefix("tcp/") else {
        return Err(bad(
            "expected tcp/HOST:PORT (this build carries Zenoh over TCP only)",
        ));
    };
    let addr = addr.split(['?', '#']).next().unwrap_or(addr);
    match addr.rsplit_once(':') {
        Some((host, port)) if !host.is_empty() && port.parse::<u16>().is_ok() => {}
        _ => return Err(bad("expected tcp/HOST:PORT with a port number")),
    }
    endpoint
        .parse::<zenoh::config::EndPoint>()
        .map(|_| ())
        .map_err(|e| bad(&e.to_string()))
}

/// One Zenoh session on the lab network.
#[derive(Debug, Clone)]
pub struct Lab {
    pub(crate) session: zenoh::Session,
    pub(crate) lab: String,
}

impl Lab {
    /// Opens the session `config` describes; with endpoints to connect to, waits up to
    /// `config.connect_wait` until a peer or router is there.
    pub fn open(config: &LabConfig) -> Result<Self> {
        check_name("lab", &config.lab)?;
        let z = config.zenoh()?;
        let session = zenoh::open(z)
            .wait()
            .map_err(|e| Error::Open(e.to_string()))?;
        let lab = Self {
            session,
            lab: config.lab.clone(),
        };
        if !config.connect.is_empty() && !config.connect_wait.is_zero() {
            let until = Instant::now() + config.connect_wait;
            while !lab.connected() {
                if Instant::now() >= until {
                    return Err(Error::NotConnected {
                        endpoints: config.connect.join(", "),
                        seconds: config.connect_wait.as_secs_f64(),
                    });
                }
                std::thread::sleep(Duration::from_millis(5));
            }
        }
        Ok(lab)
    }

    /// Whether another peer or a router is connected.
    pub fn connected(&self) -> bool {
        let info = self.session.info();
        info.peers_zid().wait().next().is_some() || info.routers_zid().wait().next().is_some()
    }

    /// The lab's name.
    pub fn name(&self) -> &str {
        &self.lab
    }

    /// This session's Zenoh id.
    pub fn id(&self) -> String {
        self.session.zid().to_string()
    }

    /// The keys of `cell` in this lab.
    pub fn cell(&self, cell: &str) -> Result<CellKeys> {
        CellKeys::new(&self.lab, cell)
    }

    /// Closes the session: its tokens are withdrawn at once (the others see the cell's slave
    /// or master go).
    pub fn close(&self) {
        // Closing an already closed session is not an error worth reporting.
        let _ = self.session.close().wait();
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    #[test]
    fn endpoints_are_tcp_with_a_port() {
        check_endpoint("tcp/127.0.0.1:7447").unwrap();
        check_endpoint("tcp/[::1]:7447").unwrap();
        check_endpoint("tcp/lab-router.local:7447").unwrap();
        for bad in [
            "udp/127.0.0.1:7447",
            "127.0.0.1:7447",
            "tcp/127.0.0.1",
            "tcp/:1",
        ] {
            assert!(
                matches!(check_endpoint(bad), Err(Error::BadEndpoint { .. })),
                "{bad}"
            );
        }
    }

    #[test]
    fn the_config_has_no_multicast_and_the_endpoints_given() {
        let c = LabConfig {
            connect: vec!["tcp/127.0.0.1:7447".into()],
            mode: Mode::Client,
            ..LabConfig::new("lab")
        }
        .zenoh()
        .unwrap();
        assert_eq!(c.get_json("scouting/multicast/enabled").unwrap(), "false");
        assert_eq!(c.get_json("mode").unwrap(), "\"client\"");
        assert!(
            c.get_json("connect/endpoints")
                .unwrap()
                .contains("tcp/127.0.0.1:7447")
        );
        assert_eq!(c.get_json("listen/endpoints").unwrap(), "[]");
    }
}
