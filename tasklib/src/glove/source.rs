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

/// A stream of glove samples with non-decreasing timestamps.
pub trait GloveSource: Send {
    /// A short human-readable description ("synthetic operator seed 7", "file x.csv", …).
    fn describe(&self) -> String;

    /// Returns the next sample, `Pending` or `Finished`. Errors name the device or file and
    /// what went wrong; a source may recover from some (e.g. a glove re-plugged).
    fn poll(&mut self) -> Result<SourcePoll>;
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
