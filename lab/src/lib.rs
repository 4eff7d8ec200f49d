//! TaskMan Studio's lab network: many cells — one master (an operator's glove station) and
//! one slave (a hand) each — on one [Zenoh](https://zenoh.io) network, in peer mode on one
//! machine or through a router across machines (docs/lab.md).
//!
//! The lab carries the link's datagrams (`tasklib::link`: the paper's 8/16-byte commands,
//! HMAC-tagged, with their acks) unchanged as Zenoh payloads, so freshness, the rate limit, the
//! fail-safe hold and the session keys stay end to end; Zenoh only moves bytes.
//!
//! - [`keys`]: the key expressions `taskman/<lab>/<cell>/{cmd,ack,status,joints,record}` and
//!   the liveliness tokens of a cell's slave and master;
//! - [`LabConfig`] / [`Lab`]: one Zenoh session, multicast scouting off, endpoints explicit;
//! - [`MasterCarrier`] / [`SlaveCarrier`]: a cell's two ends, a blocking API over Zenoh's
//!   async runtime (received payloads wait in a bounded ring channel that the caller polls);
//! - [`LabWatch`]: every cell's status and liveliness, for `taskman lab`;
//! - [`cdr`]: ROS 2 messages (`sensor_msgs/msg/JointState`, `geometry_msgs/msg/PoseStamped`)
//!   encoded as CDR, for `zenoh-bridge-ros2dds` or `rmw_zenoh` (docs/ros2.md).

pub mod cdr;
mod cell;
mod config;
pub mod keys;
mod watch;

pub use cell::{MasterCarrier, PeerState, SlaveCarrier, Subscription};
pub use config::{Lab, LabConfig, Mode};
pub use watch::{CellView, LabWatch};

/// Payloads a carrier keeps before the oldest is dropped (the link drops stale ones anyway).
pub const QUEUE: usize = 256;

/// What went wrong on the lab network.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A lab, cell or operator name that cannot be one chunk of a key expression.
    #[error(
        "`{name}` cannot be a {what} name: use 1 to 64 letters, digits, `-`, `_` or `.` (no `/`, `*`, `$`, `?`, `#`)"
    )]
    BadName {
        /// What the name is for (`lab`, `cell`, `operator`).
        what: &'static str,
        /// The name given.
        name: String,
    },
    /// An endpoint that is not `tcp/HOST:PORT`.
    #[error("`{endpoint}` is not a Zenoh endpoint this build can use: {reason}")]
    BadEndpoint {
        /// The endpoint given.
        endpoint: String,
        /// Why not.
        reason: String,
    },
    /// A Zenoh configuration file that could not be read or parsed.
    #[error("the Zenoh config file {path}: {reason}")]
    ConfigFile {
        /// The file.
        path: std::path::PathBuf,
        /// What Zenoh said.
        reason: String,
    },
    /// A configuration value Zenoh refused.
    #[error("the Zenoh config value `{key}`: {reason}")]
    Config {
        /// The key.
        key: String,
        /// What Zenoh said.
        reason: String,
    },
    /// The Zenoh session did not open (an endpoint not listening, a port in use).
    #[error("the Zenoh session did not open: {0}")]
    Open(String),
    /// No peer or router answered at the endpoints in time.
    #[error("no Zenoh peer or router answered at {endpoints} within {seconds} s")]
    NotConnected {
        /// The endpoints tried.
        endpoints: String,
        /// How long it waited.
        seconds: f64,
    },
    /// A publisher, subscriber or liveliness token could not be declared.
    #[error("declaring the {what} on `{key}`: {reason}")]
    Declare {
        /// Publisher, subscriber, token.
        what: &'static str,
        /// Its key expression.
        key: String,
        /// What Zenoh said.
        reason: String,
    },
    /// A payload could not be published (the session closed).
    #[error("publishing on `{key}`: {reason}")]
    Publish {
        /// The key expression.
        key: String,
        /// What Zenoh said.
        reason: String,
    },
    /// The cell already has a master and this one did not ask to take over.
    #[error(
        "cell `{cell}` already has a master (operator {operator}); a second master is refused unless it takes over (--take-over)"
    )]
    CellHasMaster {
        /// The cell.
        cell: String,
        /// The current master's operator.
        operator: String,
    },
    /// Another master took the cell over: this one no longer commands it.
    #[error("cell `{cell}` was taken over by operator {operator}: this master stopped commanding")]
    TakenOver {
        /// The cell.
        cell: String,
        /// The operator who took over.
        operator: String,
    },
    /// A CDR message that ended early or holds what its type cannot (a lab observer reading
    /// a cell's joint state).
    #[error("the CDR message is malformed at byte {at}, reading {what}")]
    Cdr {
        /// What was being read.
        what: &'static str,
        /// The byte offset.
        at: usize,
    },
    /// A liveliness query failed.
    #[error("asking who is alive on `{key}`: {reason}")]
    Query {
        /// The key expression asked.
        key: String,
        /// What Zenoh said.
        reason: String,
    },
}

/// Result alias of the lab crate.
pub type Result<T> = std::result::Result<T, Error>;
