//! File replay with play/pause/seek/speed: a [`GloveSource`] driven by the caller's clock.
//!
//! The caller advances the replay by the wall time that passed ([`ReplaySource::advance`]);
//! while playing, the trace cursor moves `speed` times as fast, and [`GloveSource::poll`]
//! hands out every sample up to the cursor. Output timestamps are on the *replay clock* (play
//! time since the start, paused time excluded), so at speed 2 a stroke reaches the recognizer
//! twice as fast, and they never decrease — also across seeks and speed changes. A seek opens
//! a gap of [`SEEK_GAP_S`] on the replay clock, longer than the recognizer's input timeout, so
//! the recognizer starts a fresh input stretch instead of reading the jump as motion.

use std::path::Path;

use crate::error::{Error, Result};
use crate::glove::sample::GloveSample;
use crate::glove::source::{GloveSource, SourcePoll};
use crate::glove::{Trace, TraceFormat, load_trace};

/// Gap (s) a seek inserts into the output clock.
pub const SEEK_GAP_S: f64 = 1.0;
/// Slowest and fastest replay speed.
pub const SPEED_RANGE: (f64, f64) = (0.05, 20.0);

/// A trace replayed under the caller's control (see the module doc).
#[derive(Debug, Clone)]
pub struct ReplaySource {
    name: String,
    samples: Vec<GloveSample>,
    next: usize,
    /// Trace time of the cursor.
    cursor: f64,
    /// Replay-clock time (play time).
    clock: f64,
    /// Where the current segment (since the last seek/speed change) began: clock, trace time.
    anchor: (f64, f64),
    speed: f64,
    playing: bool,
    looping: bool,
    last_out: f64,
}

impl ReplaySource {
    /// Wraps `samples` (at least one, finite, non-decreasing `t`); it starts playing at the
    /// first sample at speed 1. Bad input names the sample.
    pub fn new(name: impl Into<String>, samples: Vec<GloveSample>) -> Result<Self> {
        let Some(first) = samples.first() else {
            return Err(Error::EmptyReplay);
        };
        for (i, s) in samples.iter().enumerate() {
            if !s.is_finite() {
                return Err(Error::NonFiniteSample {
                    source_name: "replay".into(),
                    number: i + 1,
                    t: s.t,
                });
            }
            if i > 0 && s.t < samples[i - 1].t {
                return Err(Error::TimeGoesBack {
                    source_name: format!("replay: sample {}", i + 1),
                    t: s.t,
                    previous: samples[i - 1].t,
                });
            }
        }
        let start = first.t;
        Ok(Self {
            name: name.into(),
            samples,
            next: 0,
            cursor: start,
            clock: 0.0,
            anchor: (0.0, start),
            speed: 1.0,
            playing: true,
            looping: false,
            last_out: f64::NEG_INFINITY,
        })
    }

    /// Replays a loaded trace (labels are not needed here).
    pub fn from_trace(name: impl Into<String>, trace: Trace) -> Result<Self> {
        Self::new(name, trace.samples)
    }

    /// Loads a trace file ([`crate::glove::load_trace`]; the format from the extension when
    /// `None`) and replays it under the file's name.
    pub fn load(path: &Path, format: Option<TraceFormat>) -> Result<Self> {
        let trace = load_trace(path, format)?;
        Self::from_trace(format!("file {}", path.display()), trace)
    }

    /// Trace time of the first and the last sample.
    pub fn span(&self) -> (f64, f64) {
        let first = self.samples.first().map_or(0.0, |s| s.t);
        let last = self.samples.last().map_or(first, |s| s.t);
        (first, last)
    }

    /// Length of the trace (s).
    pub fn duration(&self) -> f64 {
        let (a, b) = self.span();
        b - a
    }

    /// Where the cursor is, in trace time.
    pub fn position(&self) -> f64 {
        self.cursor
    }

    /// The replay clock (play time so far; output timestamps are on it).
    pub fn clock(&self) -> f64 {
        self.clock
    }

    /// Whether it is playing.
    pub fn is_playing(&self) -> bool {
        self.playing
    }

    /// Resumes playing (at the end of a non-looping trace: from the start).
    pub fn play(&mut self) {
        if !self.looping && self.next >= self.samples.len() {
            self.seek(self.span().0);
        }
        self.playing = true;
    }

    /// Pauses: the cursor and the replay clock stand still.
    pub fn pause(&mut self) {
        self.playing = false;
    }

    /// Play ↔ pause.
    pub fn toggle(&mut self) {
        if self.playing {
            self.pause();
        } else {
            self.play();
        }
    }

    /// The replay speed (1 = as recorded).
    pub fn speed(&self) -> f64 {
        self.speed
    }

    /// Sets the speed, within [`SPEED_RANGE`]; anything else is an error that names it.
    pub fn set_speed(&mut self, speed: f64) -> Result<()> {
        let (lo, hi) = SPEED_RANGE;
        if !(speed.is_finite() && (lo..=hi).contains(&speed)) {
            return Err(Error::OutOfRange {
                what: "replay speed",
                value: speed,
                min: lo,
                max: hi,
            });
        }
        self.anchor = (self.clock, self.cursor);
        self.speed = speed;
        Ok(())
    }

    /// Whether the end wraps around to the start.
    pub fn set_looping(&mut self, looping: bool) {
        self.looping = looping;
    }

    /// Moves the cursor to trace time `t` (clamped to the trace); the next sample handed out
    /// is the first at or after `t`. Opens a [`SEEK_GAP_S`] gap on the replay clock.
    pub fn seek(&mut self, t: f64) {
        let (a, b) = self.span();
        let t = if t.is_finite() { t.clamp(a, b) } else { a };
        self.next = self.samples.partition_point(|s| s.t < t);
        self.cursor = t;
        self.clock += SEEK_GAP_S;
        self.anchor = (self.clock, t);
    }

    /// Lets `dt` seconds of wall time pass (ignored while paused or for non-positive `dt`).
    pub fn advance(&mut self, dt: f64) {
        if !(self.playing && dt.is_finite() && dt > 0.0) {
            return;
        }
        self.clock += dt;
        self.cursor = self.anchor.1 + (self.clock - self.anchor.0) * self.speed;
    }

    fn out_time(&self, trace_t: f64) -> f64 {
        (self.anchor.0 + (trace_t - self.anchor.1) / self.speed).max(self.last_out)
    }
}

impl GloveSource for ReplaySource {
    fn advance(&mut self, dt: f64) {
        ReplaySource::advance(self, dt);
    }

    fn describe(&self) -> String {
        format!(
            "{} ({} at {:.2}×, {:.1}/{:.1} s)",
            self.name,
            if self.playing { "playing" } else { "paused" },
            self.speed,
            self.cursor - self.span().0,
            self.duration()
        )
    }

    /// The next sample up to the cursor, `Pending` until the cursor reaches it (or while
    /// paused), `Finished` past the end of a non-looping trace.
    fn poll(&mut self) -> Result<SourcePoll> {
        if self.next >= self.samples.len() {
            if !self.looping {
                return Ok(SourcePoll::Finished);
            }
            let overshoot = (self.cursor - self.span().1).max(0.0);
            self.seek(self.span().0);
            self.advance_cursor_only(overshoot);
        }
        let s = self.samples[self.next];
        if s.t > self.cursor {
            return Ok(SourcePoll::Pending);
        }
        self.next += 1;
        let t = self.out_time(s.t);
        self.last_out = t;
        Ok(SourcePoll::Sample(GloveSample {
            t,
            values: s.values,
        }))
    }
}

impl ReplaySource {
    /// After wrapping around: carries the cursor's overshoot past the end into the new lap.
    fn advance_cursor_only(&mut self, trace_dt: f64) {
        self.cursor += trace_dt;
        self.anchor.0 -= trace_dt / self.speed;
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::*;

    /// 11 samples at 0.0, 0.1 … 1.0 s whose value is their index.
    fn source() -> ReplaySource {
        let s = (0..=10)
            .map(|i| GloveSample::uniform(f64::from(i) * 0.1, i as f32))
            .collect();
        ReplaySource::new("test", s).unwrap()
    }

    impl ReplaySource {
        fn samples_for_test(&self) -> &[GloveSample] {
            &self.samples
        }
    }

    fn drain(r: &mut ReplaySource) -> Vec<GloveSample> {
        let mut out = Vec::new();
        while let SourcePoll::Sample(s) = r.poll().unwrap() {
            out.push(s);
        }
        out
    }

    fn ids(v: &[GloveSample]) -> Vec<f32> {
        v.iter().map(|s| s.values[0]).collect()
    }

    #[test]
    fn plays_at_the_callers_pace() {
        let mut r = source();
        assert_eq!(ids(&drain(&mut r)), vec![0.0]);
        r.advance(0.25);
        assert_eq!(ids(&drain(&mut r)), vec![1.0, 2.0]);
        assert!(matches!(r.poll().unwrap(), SourcePoll::Pending));
        r.advance(10.0);
        assert_eq!(drain(&mut r).len(), 8);
        assert!(matches!(r.poll().unwrap(), SourcePoll::Finished));
    }

    #[test]
    fn paced_through_the_trait_object() {
        let mut r = source();
        let src: &mut dyn GloveSource = &mut r;
        src.advance(0.25);
        let mut n = 0;
        while let SourcePoll::Sample(_) = src.poll().unwrap() {
            n += 1;
        }
        assert_eq!(n, 3);
        assert_eq!(
            src.health().connection,
            crate::glove::source::Connection::Connected
        );
    }

    #[test]
    fn pause_stops_cursor_and_clock() {
        let mut r = source();
        r.pause();
        r.advance(1.0);
        assert_eq!(r.position(), 0.0);
        assert_eq!(drain(&mut r).len(), 1);
        r.toggle();
        r.advance(0.1);
        let got = drain(&mut r);
        assert_eq!(ids(&got), vec![1.0]);
        assert!(
            (got[0].t - 0.1).abs() < 1e-9,
            "paused time is not on the clock"
        );
    }

    #[test]
    fn speed_scales_output_time() {
        let mut r = source();
        r.set_speed(2.0).unwrap();
        r.advance(0.25);
        let got = drain(&mut r);
        assert_eq!(ids(&got), vec![0.0, 1.0, 2.0, 3.0, 4.0, 5.0]);
        assert!((got[4].t - 0.2).abs() < 1e-9, "{}", got[4].t);
        r.set_speed(0.5).unwrap();
        r.advance(0.21);
        let got2 = drain(&mut r);
        assert_eq!(ids(&got2), vec![6.0]);
        assert!((got2[0].t - 0.45).abs() < 1e-9, "{}", got2[0].t);
        for bad in [0.0, -1.0, f64::NAN, 100.0] {
            let e = r.set_speed(bad).unwrap_err().to_string();
            assert!(e.contains("speed"), "{e}");
        }
    }

    #[test]
    fn seek_jumps_with_a_gap_and_time_never_goes_back() {
        let mut r = source();
        r.advance(0.55);
        let a = drain(&mut r);
        r.seek(0.2);
        assert_eq!(ids(&drain(&mut r)), vec![2.0]);
        r.advance(0.1);
        let b = drain(&mut r);
        assert_eq!(ids(&b), vec![3.0]);
        let last_a = a.last().unwrap().t;
        assert!(b[0].t >= last_a + SEEK_GAP_S, "{} vs {last_a}", b[0].t);
        r.seek(99.0);
        assert_eq!(ids(&drain(&mut r)), vec![10.0]);
        assert!(matches!(r.poll().unwrap(), SourcePoll::Finished));
        r.play(); // at the end: starts over
        assert_eq!(ids(&drain(&mut r)), vec![0.0]);
    }

    #[test]
    fn looping_wraps_around() {
        let mut r = source();
        r.set_looping(true);
        r.advance(2.05);
        let got = drain(&mut r);
        assert!(got.len() >= 21, "{}", got.len());
        assert!(got.windows(2).all(|w| w[1].t >= w[0].t));
        assert!(r.describe().contains("playing"));
    }

    #[test]
    fn loads_files() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("t.csv");
        crate::glove::csv::write_csv(&p, source().samples_for_test(), None).unwrap();
        let mut r = ReplaySource::load(&p, None).unwrap();
        assert!(r.describe().contains("t.csv"));
        r.advance(2.0);
        assert_eq!(drain(&mut r).len(), 11);
        let e = ReplaySource::load(&dir.path().join("none.csv"), None).unwrap_err();
        assert!(e.to_string().contains("none.csv"), "{e}");
    }

    #[test]
    fn bad_traces_are_refused() {
        assert!(ReplaySource::new("x", vec![]).is_err());
        let back = vec![
            GloveSample::uniform(1.0, 0.0),
            GloveSample::uniform(0.5, 0.0),
        ];
        let e = ReplaySource::new("x", back).unwrap_err().to_string();
        assert!(e.contains("sample 2"), "{e}");
        let nan = vec![GloveSample::uniform(0.0, f32::NAN)];
        assert!(ReplaySource::new("x", nan).is_err());
    }
}
