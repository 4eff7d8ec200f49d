//! [`Reader`]: a recording read back, bounded, with whatever part of a damaged file could be
//! read.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use mcap::McapError;
use serde::de::DeserializeOwned;

use crate::error::{Error, Result};
use crate::topic::Topic;

/// Largest recording read (bytes): 1 GiB (only that much + 1 byte is read).
pub const MAX_RECORDING_BYTES: u64 = 1 << 30;
/// Most messages read: 20 million (about 9 h of a session at 600 messages/s).
pub const MAX_MESSAGES: usize = 20_000_000;

/// One message of a recording.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct StoredMessage {
    /// Its topic, if it is one of ours (other topics are kept, unnamed).
    pub topic: Option<Topic>,
    /// Its log time (ns).
    pub log_time: u64,
    /// Its JSON payload.
    pub data: Vec<u8>,
}

/// A recording read from a file: its messages in file order and, for a file cut short or
/// damaged, what is wrong with it (the messages before the damage are there).
#[derive(Debug)]
pub struct Reader {
    path: PathBuf,
    messages: Vec<StoredMessage>,
    metadata: BTreeMap<String, String>,
    channels: std::collections::BTreeSet<String>,
    damage: Option<Error>,
}

impl Reader {
    /// Reads the recording at `path`. An unreadable file, one over [`MAX_RECORDING_BYTES`]
    /// and one that is no MCAP file are errors; a file cut short (a killed recorder) or
    /// damaged further on is read up to the damage, which [`Reader::damage`] describes.
    pub fn open(path: &Path) -> Result<Self> {
        let bytes =
            tasklib::file::read_bounded(path, MAX_RECORDING_BYTES).map_err(|e| match e {
                tasklib::file::BoundedReadError::Io(source) => Error::Read {
                    path: path.to_path_buf(),
                    source,
                },
                tasklib::file::BoundedReadError::TooLarge => Error::TooLarge {
                    path: path.to_path_buf(),
                    limit: tasklib::file::human_bytes(MAX_RECORDING_BYTES),
                },
            })?;
        Self::from_bytes(path, &bytes)
    }

    /// Reads a recording held in memory; `path` names it in errors.
    pub fn from_bytes(path: &Path, bytes: &[u8]) -> Result<Self> {
        if !bytes.starts_with(mcap::MAGIC) {
            return Err(Error::NotMcap {
                path: path.to_path_buf(),
            });
        }
        let finished = bytes.len() >= 2 * mcap::MAGIC.len() && bytes.ends_with(mcap::MAGIC);
        let stream = mcap::MessageStream::new_with_options(
            bytes,
            enumset::EnumSet::only(mcap::read::Options::IgnoreEndMagic),
        )
        .map_err(|e| damage(path, 0, finished, &e))?;
        let mut messages = Vec::new();
        let mut damage_found = None;
        for m in stream {
            match m {
                Ok(m) => {
                    if messages.len() >= MAX_MESSAGES {
                        damage_found = Some(Error::TooManyMessages {
                            path: path.to_path_buf(),
                            limit: MAX_MESSAGES,
                        });
                        break;
                    }
                    messages.push(StoredMessage {
                        topic: Topic::from_name(&m.channel.topic),
                        log_time: m.log_time,
                        data: m.data.into_owned(),
                    });
                }
                Err(e) => {
                    damage_found = Some(damage(path, messages.len(), finished, &e));
                    break;
                }
            }
        }
        if damage_found.is_none() && !finished {
            // A stream that ended cleanly at the last whole chunk of an unfinished file.
            damage_found = Some(Error::Truncated {
                path: path.to_path_buf(),
                messages: messages.len(),
                detail: "it has no summary or end marker: the recorder did not finish".into(),
            });
        }
        // A finished file lists its channels in the summary; a cut one has those whose
        // messages were read.
        let channels = match mcap::Summary::read(bytes) {
            Ok(Some(summary)) if finished => {
                summary.channels.values().map(|c| c.topic.clone()).collect()
            }
            _ => messages
                .iter()
                .filter_map(|m| m.topic.map(|t| t.name().to_string()))
                .collect(),
        };
        Ok(Self {
            path: path.to_path_buf(),
            messages,
            channels,
            metadata: session_metadata(bytes),
            damage: damage_found,
        })
    }

    /// The file.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Every message read, in file order.
    pub fn messages(&self) -> &[StoredMessage] {
        &self.messages
    }

    /// What is wrong with the file, if it was cut short or damaged (the messages before are
    /// in [`Self::messages`]).
    pub fn damage(&self) -> Option<&Error> {
        self.damage.as_ref()
    }

    /// The `session` metadata the writer was given (empty when the file has none or it lies
    /// past the damage).
    pub fn metadata(&self) -> &BTreeMap<String, String> {
        &self.metadata
    }

    /// The topics of the file's channels (a session's recording has a channel only for what
    /// it recorded).
    pub fn channels(&self) -> &std::collections::BTreeSet<String> {
        &self.channels
    }

    /// How many messages `topic` has.
    pub fn count(&self, topic: Topic) -> usize {
        self.messages
            .iter()
            .filter(|m| m.topic == Some(topic))
            .count()
    }

    /// The messages on `topic` decoded as `M`, with their log times (ns).
    pub fn decode<M: DeserializeOwned>(&self, topic: Topic) -> Result<Vec<(u64, M)>> {
        self.messages
            .iter()
            .filter(|m| m.topic == Some(topic))
            .enumerate()
            .map(|(index, m)| {
                serde_json::from_slice(&m.data)
                    .map(|v| (m.log_time, v))
                    .map_err(|source| Error::Decode {
                        path: self.path.clone(),
                        topic: topic.name(),
                        schema: topic.schema_name(),
                        index,
                        t: m.log_time as f64 * 1e-9,
                        source,
                    })
            })
            .collect()
    }

    /// As [`Self::decode`], an error when `topic` has no message.
    pub fn decode_some<M: DeserializeOwned>(&self, topic: Topic) -> Result<Vec<(u64, M)>> {
        let v = self.decode(topic)?;
        if v.is_empty() {
            return Err(Error::NoMessages {
                path: self.path.clone(),
                topic: topic.name(),
            });
        }
        Ok(v)
    }
}

/// The error for `e`, met after `messages` messages of a file that was (`finished`) or was
/// not closed by its writer.
fn damage(path: &Path, messages: usize, finished: bool, e: &McapError) -> Error {
    let cut = matches!(e, McapError::UnexpectedEof | McapError::UnexpectedEoc);
    let detail = e.to_string();
    if cut || !finished {
        Error::Truncated {
            path: path.to_path_buf(),
            messages,
            detail,
        }
    } else {
        Error::Corrupt {
            path: path.to_path_buf(),
            messages,
            detail,
        }
    }
}

/// The `session` metadata record's entries, read linearly (stops at the first damage).
fn session_metadata(bytes: &[u8]) -> BTreeMap<String, String> {
    let Ok(reader) = mcap::read::LinearReader::new_with_options(
        bytes,
        enumset::EnumSet::only(mcap::read::Options::IgnoreEndMagic),
    ) else {
        return BTreeMap::new();
    };
    for record in reader {
        match record {
            Ok(mcap::records::Record::Metadata(m)) if m.name == "session" => return m.metadata,
            Ok(_) => {}
            Err(_) => break,
        }
    }
    BTreeMap::new()
}
