//! The trainer's live input sources behind HandyMan's `GloveSource` — the synthetic operator
//! (gesture picker and scripted demo), file replay, the CyberGlove on a serial port and,
//! with the `gamepad` feature, a gamepad — and the guard that makes the master hold when
//! a glove stops sending or sends NaN or spikes.

use handyman::glove::replay::ReplaySource;
use handyman::glove::source::{Connection, GloveSource, SourceHealth};
use handyman::operator::live::LiveOperator;
use handyman::{GloveSample, SENSORS};

/// A live input with its type-specific controls.
pub enum LiveInput {
    /// The synthetic operator on request: "perform 3:XTP", the demo session.
    Synthetic(Box<LiveOperator>),
    /// A recorded trace with play/pause/seek/speed.
    Replay(ReplaySource),
    /// A session recording (MCAP): its glove channel replayed like a trace, with what the
    /// recording holds beside it (the master's cycles, the object).
    Recording(Box<(ReplaySource, crate::recorder::replay::Replay)>),
    /// A CyberGlove on a serial port.
    CyberGlove(Box<inputs::CyberGlove>),
    /// A gamepad through gilrs.
    #[cfg(feature = "gamepad")]
    Gamepad(inputs::gamepad::GamepadSource),
    /// Any other source (tools, tests); watched like a device.
    Other(Box<dyn GloveSource>),
}

impl std::fmt::Debug for LiveInput {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.source().describe())
    }
}

impl LiveInput {
    /// The source behind the controls.
    pub fn source(&self) -> &dyn GloveSource {
        match self {
            Self::Synthetic(s) => s.as_ref(),
            Self::Replay(s) => s,
            Self::Recording(r) => &r.0,
            Self::CyberGlove(s) => s.as_ref(),
            #[cfg(feature = "gamepad")]
            Self::Gamepad(s) => s,
            Self::Other(s) => s.as_ref(),
        }
    }

    /// The source, mutably.
    pub fn source_mut(&mut self) -> &mut dyn GloveSource {
        match self {
            Self::Synthetic(s) => s.as_mut(),
            Self::Replay(s) => s,
            Self::Recording(r) => &mut r.0,
            Self::CyberGlove(s) => s.as_mut(),
            #[cfg(feature = "gamepad")]
            Self::Gamepad(s) => s,
            Self::Other(s) => s.as_mut(),
        }
    }

    /// Whether the source is a device on its own clock (silence there means trouble).
    pub fn is_device(&self) -> bool {
        !matches!(
            self,
            Self::Synthetic(_) | Self::Replay(_) | Self::Recording(_)
        )
    }

    /// The replayed trace or recording, with its play/pause/seek/speed controls.
    pub fn replay(&self) -> Option<&ReplaySource> {
        match self {
            Self::Replay(s) => Some(s),
            Self::Recording(r) => Some(&r.0),
            _ => None,
        }
    }

    /// The replay, mutably.
    pub fn replay_mut(&mut self) -> Option<&mut ReplaySource> {
        match self {
            Self::Replay(s) => Some(s),
            Self::Recording(r) => Some(&mut r.0),
            _ => None,
        }
    }

    /// A short name for the history ("synthetic", "replay", "cyberglove", "gamepad", "other").
    pub fn kind_name(&self) -> &'static str {
        match self {
            Self::Synthetic(_) => "synthetic",
            Self::Replay(_) | Self::Recording(_) => "replay",
            Self::CyberGlove(_) => "cyberglove",
            #[cfg(feature = "gamepad")]
            Self::Gamepad(_) => "gamepad",
            Self::Other(_) => "other",
        }
    }

    /// The source's health.
    pub fn health(&self) -> SourceHealth {
        self.source().health()
    }
}

/// Why the input was declared lost.
#[derive(Debug, Clone, PartialEq)]
pub struct InputLoss {
    /// Trainer time (s).
    pub t: f64,
    /// What happened, for the UI.
    pub reason: String,
}

/// Watches the samples and the source's health; says when the input must count as lost.
#[derive(Debug, Clone)]
pub struct InputGuard {
    /// Silence from a device longer than this is a loss (s).
    pub silence_s: f64,
    /// A jump of any sensor larger than this between two samples counts as a spike (rad).
    pub spike_rad: f32,
    /// This many spikes within one second are a loss.
    pub spike_burst: usize,
    last: Option<GloveSample>,
    last_seen: f64,
    spikes: Vec<f64>,
    /// The last sample jumped away from the one before (its way back is the same spike).
    in_spike: bool,
    lost: bool,
}

impl Default for InputGuard {
    fn default() -> Self {
        Self {
            silence_s: 0.5,
            spike_rad: 0.5,
            spike_burst: 6,
            last: None,
            last_seen: 0.0,
            spikes: Vec::new(),
            in_spike: false,
            lost: false,
        }
    }
}

impl InputGuard {
    /// Starts watching at trainer time `t`.
    pub fn reset(&mut self, t: f64) {
        self.last = None;
        self.last_seen = t;
        self.spikes.clear();
        self.in_spike = false;
        self.lost = false;
    }

    /// Whether the input is currently lost (until good samples flow again).
    pub fn is_lost(&self) -> bool {
        self.lost
    }

    /// Checks one sample at trainer time `now`: `Err(reason)` when it must not reach the
    /// recognizer and the input counts as lost (NaN/inf, a burst of spikes).
    pub fn check(&mut self, s: &GloveSample, now: f64) -> Result<(), String> {
        self.last_seen = now;
        if let Some(i) = s.values.iter().position(|v| !v.is_finite()) {
            self.lost = true;
            return Err(format!(
                "the glove sent {} on sensor {i} at t = {:.2} s",
                s.values[i], s.t
            ));
        }
        if !s.t.is_finite() {
            self.lost = true;
            return Err("the glove sent a sample with no valid time".into());
        }
        if let Some(prev) = self.last {
            let jump = (0..SENSORS)
                .map(|i| (s.values[i] - prev.values[i]).abs())
                .fold(0.0f32, f32::max);
            if jump > self.spike_rad {
                // A one-sample spike jumps away and straight back: the way back is the same
                // spike, not a second one (a glove's lone glitches are no burst).
                if !self.in_spike {
                    self.spikes.push(now);
                }
                self.in_spike = !self.in_spike;
            } else {
                self.in_spike = false;
            }
        }
        self.spikes.retain(|&t| now - t < 1.0);
        self.last = Some(*s);
        if self.spikes.len() >= self.spike_burst {
            let n = self.spikes.len();
            self.spikes.clear();
            self.lost = true;
            return Err(format!(
                "the glove sent {n} spikes (jumps > {:.1} rad) within a second",
                self.spike_rad
            ));
        }
        self.lost = false;
        Ok(())
    }

    /// Checks the source between samples at trainer time `now`: `Some(reason)` the first
    /// time a device is disconnected, or silent for longer than `silence_s` after it sent.
    pub fn idle(&mut self, health: &SourceHealth, is_device: bool, now: f64) -> Option<String> {
        if self.lost || !is_device {
            return None;
        }
        let why = match health.connection {
            Connection::Disconnected => Some(format!("glove disconnected: {}", health.detail)),
            _ if self.last.is_some() && now - self.last_seen > self.silence_s => Some(format!(
                "the glove stopped sending ({:.1} s without a sample; {})",
                now - self.last_seen,
                health.detail
            )),
            _ => None,
        };
        if why.is_some() {
            self.lost = true;
        }
        why
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::*;

    fn sample(t: f64, v: f32) -> GloveSample {
        GloveSample {
            t,
            values: [v; SENSORS],
        }
    }

    #[test]
    fn nan_is_a_loss_that_names_the_sensor() {
        let mut g = InputGuard::default();
        let mut s = sample(0.0, 0.1);
        s.values[5] = f32::NAN;
        let e = g.check(&s, 0.0).unwrap_err();
        assert!(e.contains("NaN on sensor 5"), "{e}");
        assert!(g.is_lost());
        assert!(g.check(&sample(0.01, 0.1), 0.01).is_ok());
        assert!(!g.is_lost(), "good samples recover");
    }

    #[test]
    fn a_burst_of_spikes_is_a_loss_a_lone_one_is_not() {
        let mut g = InputGuard::default();
        assert!(g.check(&sample(0.0, 0.1), 0.0).is_ok());
        assert!(
            g.check(&sample(0.01, 0.9), 0.01).is_ok(),
            "one spike is filtered later"
        );
        let mut k = 2;
        let r = loop {
            let v = if k % 2 == 0 { 0.1 } else { 0.9 };
            let t = f64::from(k) * 0.01;
            if let Err(e) = g.check(&sample(t, v), t) {
                break e;
            }
            k += 1;
            // Six spikes, each away and back: within 12 samples.
            assert!(k < 13);
        };
        assert!(r.contains("spikes"), "{r}");
    }

    #[test]
    fn lone_spikes_close_together_are_no_burst() {
        // Three one-sample glitches within 0.4 s, as the synthetic operator's glove sends
        // them (each jumps away and back: three spikes, not six).
        let mut g = InputGuard::default();
        for k in 0..100 {
            let v = if [10, 30, 50].contains(&k) { 0.9 } else { 0.1 };
            let t = f64::from(k) * 0.01;
            assert!(g.check(&sample(t, v), t).is_ok(), "sample {k}");
        }
        assert!(!g.is_lost());
    }

    #[test]
    fn silence_and_disconnection_of_a_device() {
        let mut g = InputGuard::default();
        g.reset(0.0);
        let ok = SourceHealth::connected("streaming");
        assert_eq!(
            g.idle(&ok, true, 0.8),
            None,
            "no sample yet: still connecting"
        );
        assert!(g.check(&sample(0.0, 0.1), 0.0).is_ok());
        assert_eq!(g.idle(&ok, true, 0.3), None);
        assert_eq!(g.idle(&ok, false, 5.0), None, "paced sources may pause");
        let why = g.idle(&ok, true, 0.8).unwrap();
        assert!(why.contains("stopped sending"), "{why}");
        assert_eq!(g.idle(&ok, true, 0.9), None, "said once");
        g.reset(1.0);
        let gone = SourceHealth {
            connection: Connection::Disconnected,
            detail: "read error: unplugged".into(),
            errors: 1,
        };
        let why = g.idle(&gone, true, 1.1).unwrap();
        assert!(why.contains("unplugged"), "{why}");
    }
}
