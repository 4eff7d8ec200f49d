//! [`Writer`]: a recording being written, flushed often enough that a killed recorder loses
//! at most the last [`FLUSH_INTERVAL`].

use std::collections::BTreeMap;
use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use mcap::records::{MessageHeader, Metadata};
use serde::Serialize;

use crate::error::{Error, Result};
use crate::topic::Topic;

/// How long written messages may stay in memory: each write after this long closes the
/// current chunk and flushes it to the file (so `kill -9` loses at most this much, plus the
/// messages of a loop that stopped writing, see [`Writer::flush_if_due`]).
pub const FLUSH_INTERVAL: Duration = Duration::from_millis(250);

/// Largest chunk kept in memory before it is written (bytes).
const CHUNK_SIZE: u64 = 1 << 20;

/// A recording being written: a [`Topic`]'s schema and channel are registered with its first
/// message, so a channel the session had nothing for is absent from the file (not empty);
/// [`Writer::finish`] (or dropping it) writes the summary that makes the file seekable.
pub struct Writer {
    path: PathBuf,
    inner: Option<mcap::Writer<BufWriter<File>>>,
    channels: BTreeMap<Topic, u16>,
    sequence: u32,
    epoch_ns: u64,
    last_flush: Instant,
    buffer: Vec<u8>,
    messages: u64,
    bytes: u64,
}

impl std::fmt::Debug for Writer {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Writer")
            .field("path", &self.path)
            .field("messages", &self.messages)
            .finish_non_exhaustive()
    }
}

impl Writer {
    /// Creates (or replaces) the recording at `path`. A message at time `t` (s, the session's
    /// clock) is logged at `epoch_ns + t·10⁹` ns: pass the Unix time of `t = 0` for a live
    /// session (Foxglove shows wall-clock times), 0 for a simulated one. `metadata` goes into
    /// a `session` metadata record (hand, command line, tool version).
    pub fn create(path: &Path, epoch_ns: u64, metadata: &[(&str, String)]) -> Result<Self> {
        let file = File::create(path).map_err(|source| Error::Create {
            path: path.to_path_buf(),
            source,
        })?;
        let write_err = |source| Error::Write {
            path: path.to_path_buf(),
            source,
        };
        // Chunks are buffered in memory and written whole, so a killed recorder leaves whole
        // chunks and a clean cut; uncompressed (no C compressors to build; see docs).
        let options = mcap::WriteOptions::new()
            .compression(None)
            .profile("")
            .library(concat!(
                "taskman-studio recording ",
                env!("CARGO_PKG_VERSION")
            ))
            .chunk_size(Some(CHUNK_SIZE))
            .disable_seeking(true);
        let mut inner = options.create(BufWriter::new(file)).map_err(write_err)?;
        let metadata = Metadata {
            name: "session".into(),
            metadata: metadata
                .iter()
                .map(|(k, v)| ((*k).to_string(), v.clone()))
                .collect(),
        };
        inner.write_metadata(&metadata).map_err(write_err)?;
        inner.flush().map_err(write_err)?;
        Ok(Self {
            path: path.to_path_buf(),
            inner: Some(inner),
            channels: BTreeMap::new(),
            sequence: 0,
            epoch_ns,
            last_flush: Instant::now(),
            buffer: Vec::with_capacity(1024),
            messages: 0,
            bytes: 0,
        })
    }

    /// Writes `message` on `topic` at `t` (s, the session's clock); flushes when the last
    /// flush is [`FLUSH_INTERVAL`] old.
    pub fn write<M: Serialize>(&mut self, topic: Topic, t: f64, message: &M) -> Result<()> {
        self.buffer.clear();
        serde_json::to_writer(&mut self.buffer, message).map_err(|source| Error::Encode {
            path: self.path.clone(),
            topic: topic.name(),
            source,
        })?;
        let Some(inner) = self.inner.as_mut() else {
            return Ok(());
        };
        let channel_id = match self.channels.get(&topic) {
            Some(&id) => id,
            None => {
                let write_err = |source| Error::Write {
                    path: self.path.clone(),
                    source,
                };
                // `add_schema` returns the id of a schema already added (two topics share
                // `taskman.State` and `taskman.JointState`).
                let schema = topic.schema().to_string();
                let schema_id = inner
                    .add_schema(topic.schema_name(), "jsonschema", schema.as_bytes())
                    .map_err(write_err)?;
                let id = inner
                    .add_channel(schema_id, topic.name(), "json", &BTreeMap::new())
                    .map_err(write_err)?;
                self.channels.insert(topic, id);
                id
            }
        };
        let log_time = self.epoch_ns.saturating_add(crate::secs_to_ns(t));
        let header = MessageHeader {
            channel_id,
            sequence: self.sequence,
            log_time,
            publish_time: log_time,
        };
        inner
            .write_to_known_channel(&header, &self.buffer)
            .map_err(|source| Error::Write {
                path: self.path.clone(),
                source,
            })?;
        self.sequence = self.sequence.wrapping_add(1);
        self.messages += 1;
        self.bytes += self.buffer.len() as u64;
        self.flush_if_due()
    }

    /// Flushes when the last flush is [`FLUSH_INTERVAL`] old: a loop that may stop writing
    /// for a while (a paused input) calls this once per iteration.
    pub fn flush_if_due(&mut self) -> Result<()> {
        if self.last_flush.elapsed() >= FLUSH_INTERVAL {
            self.flush()?;
        }
        Ok(())
    }

    /// Closes the current chunk and flushes it to the file.
    pub fn flush(&mut self) -> Result<()> {
        self.last_flush = Instant::now();
        match self.inner.as_mut() {
            Some(w) => w.flush().map_err(|source| Error::Write {
                path: self.path.clone(),
                source,
            }),
            None => Ok(()),
        }
    }

    /// Writes the summary and closes the file.
    pub fn finish(mut self) -> Result<()> {
        self.close()
    }

    fn close(&mut self) -> Result<()> {
        match self.inner.take() {
            Some(mut w) => w.finish().map(drop).map_err(|source| Error::Write {
                path: self.path.clone(),
                source,
            }),
            None => Ok(()),
        }
    }

    /// The file.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Messages written so far.
    pub const fn messages(&self) -> u64 {
        self.messages
    }

    /// Message payload bytes written so far (without MCAP's framing).
    pub const fn payload_bytes(&self) -> u64 {
        self.bytes
    }
}

impl Drop for Writer {
    fn drop(&mut self) {
        // A recording dropped unfinished (an error unwound the loop) still gets its summary;
        // a failure here has no one to tell, and the flushed chunks stay readable.
        let _ = self.close();
    }
}
