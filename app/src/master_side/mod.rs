//! The master side, once: glove samples → HandyMan → the master TaskMan state machine →
//! one command per recognition cycle to a slave endpoint, whose acknowledgements come back to
//! the master (its sync is what the slave acknowledged).
//!
//! - [`side`]: [`MasterSide`], the one loop the trainer, `taskman master`, `demo` and
//!   `scenario --glove/--synthetic` run;
//! - [`endpoint`]: the [`SlaveEndpoint`] trait — where commands go;
//! - [`in_process`]: [`InProcess`], a slave in this process (link datagrams really encoded
//!   and decoded, the workcell beside it, simulated time);
//! - [`udp`]: [`RemoteSlave`] (alias [`UdpSlave`]), a slave process over UDP or the lab's
//!   Zenoh network (`taskman slave`), through a [`crate::carrier::Carrier`];
//! - [`control`]: switching what the slave behind an endpoint executes
//!   ([`MasterSide::request_control`], [`SlaveControl`]).

pub mod control;
pub mod endpoint;
pub mod in_process;
pub mod side;
pub mod udp;

pub use control::SlaveControl;
pub use endpoint::SlaveEndpoint;
pub use in_process::InProcess;
pub use side::{MasterCycle, MasterSide};
pub use udp::{RemoteSlave, UdpSlave};
