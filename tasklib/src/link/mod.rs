//! The master ⇄ slave link over datagrams (UDP in the paper, Sec. II): sans-IO endpoints.
//!
//! Per cycle the master sends **one command datagram**: a header byte, a sequence number,
//! the 3-byte task frame of [`crate::wire`] and an integrity trailer — a CRC-16 (8 bytes in
//! all) or, when the two sides share a [`LinkKey`], a truncated HMAC-SHA256 tag (16 bytes).
//! The slave answers each intact datagram with an **ack**: its state, whether it holds, the
//! last sequence number it accepted and its clock, from which the master measures round
//! trip, loss and clock offset. A master in joint space sends a **joint frame** (the glove's
//! 22 angles, [`JointDatagram`]) instead of a command, under the same session, sequence,
//! freshness, rate and hold rules; a slave takes only the frames of the control it executes
//! and drops the others as [`DropReason::WrongControl`]. A master switches what the slave
//! executes with a **control request** ([`control_frame`]), which the slave takes under the
//! same rules and answers with a **control ack** reporting the control in force. Layouts:
//! [`datagram`] and `docs/protocol.md`.
//!
//! Nothing here touches a socket or a clock: [`MasterLink`] turns a cycle into bytes and
//! consumes ack bytes, [`SlaveLink`] consumes command bytes and produces ack bytes, and the
//! caller passes the time (`now`, seconds on its own clock) in. So the endpoints are tested
//! with simulated time, and the same code runs over real sockets.
//!
//! Guarantees (tested here and over loopback UDP through a fault-injecting proxy in
//! `tests/headless/tests/link_loopback.rs`):
//! - a datagram is applied only if intact, authentic (when keyed) and newer than every one
//!   accepted before: duplicates, reordered, replayed, truncated, oversize, corrupt and
//!   foreign datagrams are dropped and counted by [`DropReason`], never a panic;
//! - after [`HOLD_AFTER`] (100 ms) without a fresh datagram the slave enters a **fail-safe
//!   hold**: it keeps its state and targets and reports `hold`; only a fresh command the
//!   master flagged RESUME (after seeing the hold) resumes it; nothing releases by itself.

pub mod control_frame;
pub mod datagram;
pub mod key;
mod master_link;
pub mod session;
mod slave_link;
mod stats;

pub use control_frame::{ControlAckDatagram, ControlDatagram};
pub use datagram::{
    ACK_LEN, AckDatagram, CHALLENGE_LEN, COMMAND_LEN, CONTROL_ACK_LEN, CONTROL_LEN, Challenge,
    CommandDatagram, Datagram, DropReason, HELLO_LEN, JOINT_ANGLES, JOINT_LEN, JointDatagram, Kind,
    MAX_DATAGRAM, classify, decode_ack, decode_challenge, decode_command, decode_hello,
    decode_joint, encode_ack, encode_challenge, encode_command, encode_hello, encode_joint,
};
pub use key::{KeyWarning, LinkKey, MAX_KEY_FILE, TAG_LEN};
pub use master_link::{
    HELLO_RETRY, MasterEvent, MasterLink, MasterLinkConfig, MasterLinkStats, Outgoing, REKEY_AFTER,
};
pub use session::{NONCE_LEN, Nonce, Nonces};
pub use slave_link::{
    HOLD_AFTER, HOLD_EARLY, HOLD_RANGE, MIN_APPLY_INTERVAL, Receipt, SlaveCounters, SlaveEvent,
    SlaveLink, SlaveLinkConfig,
};
pub use stats::{DropCounts, RttStats};
