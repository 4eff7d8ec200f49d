//! TaskMan session recordings in [MCAP](https://mcap.dev): one [`Writer`], one [`Reader`],
//! one [`Error`].
//!
//! A recording holds one session: every message is JSON (`json` message encoding) described
//! by a JSON schema (`jsonschema`), so Foxglove, the `mcap` CLI and the Python reader show and
//! decode it with no code of ours. The object's pose and shape use Foxglove's well-known
//! `foxglove.FrameTransform` and `foxglove.SceneUpdate` shapes (its 3D panel draws the
//! object in the hand's frame); the channels are listed in [`Topic`], their messages in
//! [`messages`].
//!
//! - [`writer`]: [`Writer`], which closes and writes a chunk every [`FLUSH_INTERVAL`] so that a
//!   killed recorder loses at most that much;
//! - [`reader`]: [`Reader`], bounded ([`MAX_RECORDING_BYTES`], [`MAX_MESSAGES`]); a file cut
//!   short or damaged is read up to the damage, which it names;
//! - [`topic`]: the channels and their schemas;
//! - [`messages`]: the message types.
//!
//! The crate knows no TaskMan type beyond `tasklib`'s bounded file read: the `taskman` app
//! turns its glove samples, cycles and workcell states into these messages.

pub mod error;
pub mod messages;
pub mod reader;
pub mod topic;
pub mod writer;

pub use error::{Error, Result};
pub use messages::{
    Contact, CycleMsg, Direction, FrameTransform, GloveMsg, JointStateMsg, LinkStatsMsg, ObjectMsg,
    PhaseMsg, SceneUpdate, StateMsg, TaskInputMsg, TrainingMsg, WireFrame,
};
pub use reader::{MAX_MESSAGES, MAX_RECORDING_BYTES, Reader, StoredMessage};
pub use topic::Topic;
pub use writer::{FLUSH_INTERVAL, Writer};

/// `t` seconds as nanoseconds (negative or non-finite: 0; saturating).
pub fn secs_to_ns(t: f64) -> u64 {
    if t.is_finite() && t > 0.0 {
        (t * 1e9).round().min(u64::MAX as f64) as u64
    } else {
        0
    }
}

#[cfg(test)]
mod tests;
