//! The CyberGlove serial driver: a [`GloveSource`] reading a real glove (or the
//! [`crate::emulator`]) over a serial port.
//!
//! A background thread opens the port (115200 8N1, through `serialport` without libudev),
//! stops any running stream, configures timestamp, status byte and sample period, then polls
//! (`G`) or streams (`S`) records, decodes them with resynchronisation
//! ([`crate::protocol::Decoder`]), calibrates them into [`GloveSample`]s (time = seconds since
//! the driver was created, or since the epoch given to [`CyberGlove::open_at`], host clock) and
//! hands them to [`GloveSource::poll`].
//!
//! When the port disappears, a read or write fails, or the glove stays silent for
//! `silence_timeout`, the status turns [`GloveLink::Disconnected`] with the reason and the
//! thread re-opens the same path with exponential backoff (`backoff_min` … `backoff_max`); an
//! `e g` reply also shows as disconnected until records flow again. [`CyberGlove::status`]
//! has the counters the UI shows.

pub mod config;
mod worker;

pub use config::{CyberGloveConfig, GloveMode};

use std::sync::mpsc::{self, Receiver, TryRecvError};
use std::sync::{Arc, Condvar, Mutex};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use handyman::glove::sample::GloveSample;
use handyman::glove::source::{Connection, GloveSource, SourceHealth, SourcePoll};

use crate::error::{Error, Result};
use crate::protocol::TIMESTAMP_BYTES;
use worker::{Shared, SharedRef, lock};

/// Samples buffered between the driver thread and [`GloveSource::poll`]; beyond this the
/// newest are dropped and counted.
pub const QUEUE: usize = 4096;

/// Where the link to the glove stands.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub enum GloveLink {
    /// Opening and configuring the port the first time (re-opens after a loss keep
    /// [`GloveLink::Disconnected`] and its reason until the glove is configured again).
    #[default]
    Connecting,
    /// Configured; in poll mode, polling records.
    Connected,
    /// Streaming records.
    Streaming,
    /// The glove is gone, and why; the driver keeps re-opening the port.
    Disconnected(String),
}

/// The driver's status for the UI.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct GloveStatus {
    /// Connection state.
    pub link: GloveLink,
    /// Records decoded and calibrated.
    pub records: u64,
    /// `e s` / `e g` replies received.
    pub error_replies: u64,
    /// Bytes skipped while resynchronising.
    pub garbage_bytes: u64,
    /// Sessions lost to read/write errors or silence.
    pub read_errors: u64,
    /// Records rejected: framed but with a 0x00 sensor byte, or not calibrating.
    pub bad_records: u64,
    /// Polled records that did not come within the reply timeout.
    pub poll_timeouts: u64,
    /// Failed attempts to open the port.
    pub open_failures: u64,
    /// Successful re-opens after a loss.
    pub reconnects: u64,
    /// Samples dropped because nobody polled them (the queue held [`QUEUE`]).
    pub dropped: u64,
    /// The last problem, for the UI.
    pub last_error: Option<String>,
    /// The status byte of the last record, when enabled.
    pub last_status_byte: Option<u8>,
    /// The timestamp bytes of the last record, when enabled.
    pub last_timestamp: Option<[u8; TIMESTAMP_BYTES]>,
}

impl GloveStatus {
    /// Errors counted: error replies, garbage bytes, lost sessions, bad records and poll
    /// timeouts.
    pub fn errors(&self) -> u64 {
        self.error_replies
            + self.garbage_bytes
            + self.read_errors
            + self.bad_records
            + self.poll_timeouts
    }

    /// One line for the UI ("streaming 22 sensors · 1234 records · 0 errors").
    pub fn summary(&self) -> String {
        let state = match &self.link {
            GloveLink::Connecting => "connecting".to_string(),
            GloveLink::Connected => "connected".to_string(),
            GloveLink::Streaming => "streaming".to_string(),
            GloveLink::Disconnected(why) => format!("disconnected: {why}"),
        };
        format!(
            "{state} · {} records · {} errors",
            self.records,
            self.errors()
        )
    }
}

/// A CyberGlove on a serial port (see the module doc).
#[derive(Debug)]
pub struct CyberGlove {
    cfg: CyberGloveConfig,
    shared: SharedRef,
    rx: Receiver<worker::Reading>,
    /// The record bytes of the sample `poll` last returned.
    last_raw: Option<Vec<u8>>,
    thread: Option<JoinHandle<()>>,
}

impl CyberGlove {
    /// Validates `cfg` and starts the driver thread; it connects in the background (see
    /// [`CyberGlove::status`]). A missing port is not an error here: it shows as disconnected
    /// and is retried.
    pub fn open(cfg: CyberGloveConfig) -> Result<Self> {
        Self::open_at(cfg, Instant::now())
    }

    /// Like [`CyberGlove::open`], with sample times in seconds since `epoch` (so several
    /// inputs, or the app's own clock, share one time base).
    pub fn open_at(cfg: CyberGloveConfig, epoch: Instant) -> Result<Self> {
        cfg.validate()?;
        let shared: SharedRef = Arc::new((Mutex::new(Shared::default()), Condvar::new()));
        let (tx, rx) = mpsc::sync_channel(QUEUE);
        let start = epoch;
        let thread = {
            let cfg = cfg.clone();
            let shared = Arc::clone(&shared);
            std::thread::Builder::new()
                .name("cyberglove".into())
                .spawn(move || worker::run(&cfg, &shared, &tx, start))
                .map_err(|e| Error::io("starting the glove thread", e))?
        };
        Ok(Self {
            cfg,
            shared,
            rx,
            last_raw: None,
            thread: Some(thread),
        })
    }

    /// Parses `PATH[,option…]` ([`CyberGloveConfig::parse`]) and opens it.
    pub fn open_spec(spec: &str) -> Result<Self> {
        Self::open(CyberGloveConfig::parse(spec)?)
    }

    /// The configuration in use.
    pub fn config(&self) -> &CyberGloveConfig {
        &self.cfg
    }

    /// A snapshot of the status.
    pub fn status(&self) -> GloveStatus {
        lock(&self.shared).status.clone()
    }

    /// Waits up to `timeout` until `pred` holds for the status; returns the status then, or
    /// `None` on timeout. For tests and for a UI that waits for the first connection.
    pub fn wait_status(
        &self,
        timeout: Duration,
        mut pred: impl FnMut(&GloveStatus) -> bool,
    ) -> Option<GloveStatus> {
        let deadline = Instant::now() + timeout;
        let mut g = lock(&self.shared);
        loop {
            if pred(&g.status) {
                return Some(g.status.clone());
            }
            let now = Instant::now();
            if now >= deadline {
                return None;
            }
            g = self
                .shared
                .1
                .wait_timeout(g, deadline - now)
                .map(|(g, _)| g)
                .unwrap_or_else(|e| e.into_inner().0);
        }
    }

    /// Waits up to `timeout` for the next sample.
    pub fn recv_timeout(&self, timeout: Duration) -> Option<GloveSample> {
        self.rx.recv_timeout(timeout).ok().map(|(s, _)| s)
    }

    /// Discards every sample queued so far; returns how many.
    pub fn drain(&self) -> usize {
        self.rx.try_iter().count()
    }
}

impl Drop for CyberGlove {
    fn drop(&mut self) {
        lock(&self.shared).stop = true;
        self.shared.1.notify_all();
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

impl GloveSource for CyberGlove {
    fn describe(&self) -> String {
        format!(
            "CyberGlove {} ({} sensors, {})",
            self.cfg.path.display(),
            self.cfg.sensors.count(),
            match self.cfg.mode {
                GloveMode::Poll => "poll",
                GloveMode::Stream => "stream",
            }
        )
    }

    /// The next queued sample, or `Pending` (also while disconnected: watch
    /// [`GloveSource::health`]). A live glove never finishes.
    fn poll(&mut self) -> handyman::Result<SourcePoll> {
        match self.rx.try_recv() {
            Ok((s, raw)) => {
                self.last_raw = Some(raw);
                Ok(SourcePoll::Sample(s))
            }
            Err(TryRecvError::Empty | TryRecvError::Disconnected) => Ok(SourcePoll::Pending),
        }
    }

    /// The bytes of the record the last polled sample was calibrated from.
    fn last_raw(&self) -> Option<&[u8]> {
        self.last_raw.as_deref()
    }

    fn health(&self) -> SourceHealth {
        let s = self.status();
        let connection = match s.link {
            GloveLink::Connecting => Connection::Connecting,
            GloveLink::Connected | GloveLink::Streaming => Connection::Connected,
            GloveLink::Disconnected(_) => Connection::Disconnected,
        };
        SourceHealth {
            connection,
            detail: s.summary(),
            errors: s.errors(),
        }
    }
}
