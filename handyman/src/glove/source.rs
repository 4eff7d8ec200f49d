//! The [`GloveSource`] trait every input plugs in through (file, synthetic operator, serial
//! CyberGlove, gamepad), and an in-memory trace source.

use crate::error::Result;
use crate::glove::sample::GloveSample;

/// What a source has to offer right now.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SourcePoll {
    /// A new sample.
    Sample(GloveSample),
    /// Nothing new yet (a live device between frames); poll again later.
    Pending,
    /// The stream has ended (end of a file or trace); no more samples will come.
    Finished,
}

/// Whether a source's device is there, for the UI's input panel.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Connection {
    /// Ready or delivering samples (files and synthetic sources always are).
    Connected,
    /// Opening or configuring its device; no samples yet.
    Connecting,
    /// Its device is gone (unplugged, not answering); the source keeps trying to reconnect.
    Disconnected,
}

impl std::fmt::Display for Connection {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Self::Connected => "connected",
            Self::Connecting => "connecting",
            Self::Disconnected => "disconnected",
        })
    }
}

/// A source's health: connection, a one-line reason and an error count.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SourceHealth {
    /// Whether the device is there.
    pub connection: Connection,
    /// What the UI should say ("streaming 22 sensors", "glove unplugged: read error …").
    pub detail: String,
    /// Device errors counted since the source was created (error replies, garbage, read
    /// failures, reconnects).
    pub errors: u64,
}

impl SourceHealth {
    /// Connected, no errors, with `detail`.
    pub fn connected(detail: impl Into<String>) -> Self {
        Self {
            connection: Connection::Connected,
            detail: detail.into(),
            errors: 0,
        }
    }
}

/// A stream of glove samples with non-decreasing timestamps.
pub trait GloveSource: Send {
    /// A short human-readable description ("synthetic operator seed 7", "file x.csv", …).
    fn describe(&self) -> String;

    /// Returns the next sample, `Pending` or `Finished`. Errors name the device or file and
    /// what went wrong; a source may recover from some (e.g. a glove re-plugged).
    fn poll(&mut self) -> Result<SourcePoll>;

    /// The source's health for the UI. Sources without a device are always connected (the
    /// default); device drivers report connecting/disconnected with the reason.
    fn health(&self) -> SourceHealth {
        SourceHealth::connected(self.describe())
    }

    /// Lets `dt` seconds of the caller's clock pass. Sources paced by the caller (file replay,
    /// the live synthetic operator) hand out samples up to their clock; sources on their own
    /// clock (live devices) and unpaced ones ignore it (the default).
    fn advance(&mut self, dt: f64) {
        let _ = dt;
    }

    /// The raw sensor reading behind the sample [`Self::poll`] last returned, where the source
    /// has one: a CyberGlove's record bytes (0–255) as the glove sent them, 22 in glove order
    /// or 18 in [`crate::glove::sample::Sensor::eighteen`] order. Sources that hand out
    /// calibrated values only (files, synthetic operators, gamepads) have none (the default).
    fn last_raw(&self) -> Option<&[u8]> {
        None
    }
}

/// A source replaying an in-memory trace (a loaded file, a synthetic trace).
#[derive(Debug, Clone)]
pub struct TraceSource {
    name: String,
    samples: Vec<GloveSample>,
    next: usize,
}

impl TraceSource {
    /// Wraps `samples` (non-decreasing `t`) under a description.
    pub fn new(name: impl Into<String>, samples: Vec<GloveSample>) -> Self {
        Self {
            name: name.into(),
            samples,
            next: 0,
        }
    }

    /// The whole trace.
    pub fn samples(&self) -> &[GloveSample] {
        &self.samples
    }

    /// Rewinds to the first sample.
    pub fn rewind(&mut self) {
        self.next = 0;
    }
}

impl GloveSource for TraceSource {
    fn describe(&self) -> String {
        self.name.clone()
    }

    fn poll(&mut self) -> Result<SourcePoll> {
        match self.samples.get(self.next) {
            Some(s) => {
                self.next += 1;
                Ok(SourcePoll::Sample(*s))
            }
            None => Ok(SourcePoll::Finished),
        }
    }
}

/// Drains a finite source into a vector (stops at `Finished`; `Pending` is retried).
pub fn collect(source: &mut dyn GloveSource) -> Result<Vec<GloveSample>> {
    let mut out = Vec::new();
    loop {
        match source.poll()? {
            SourcePoll::Sample(s) => out.push(s),
            SourcePoll::Pending => std::thread::yield_now(),
            SourcePoll::Finished => return Ok(out),
        }
    }
}
