//! Resampling to the recognition cycle: spike filtering, and per-sensor position and rate at
//! each cycle time from input of any (even jittered) sample rate.

use std::collections::VecDeque;

use crate::glove::sample::{GloveSample, SENSORS};

/// Position and rate of every sensor at one cycle time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CycleInput {
    /// Cycle time (s).
    pub t: f64,
    /// Sensor values at `t` (rad), after spike filtering.
    pub pos: [f32; SENSORS],
    /// Least-squares sensor rates over the rate window ending at `t` (rad/s).
    pub rate: [f32; SENSORS],
}

/// Turns a stream of samples into one [`CycleInput`] per recognition cycle.
#[derive(Debug, Clone)]
pub struct Resampler {
    cycle: f64,
    window: f64,
    spike_jump: f32,
    flagged: [bool; SENSORS],
    filtered: VecDeque<GloveSample>,
    next_cycle: Option<f64>,
    last_t: Option<f64>,
    spikes: u64,
}

impl Resampler {
    /// A resampler emitting a cycle every `cycle` s with rates fitted over `window` s;
    /// lone samples jumping more than `spike_jump` rad are filtered out.
    pub fn new(cycle: f64, window: f64, spike_jump: f32) -> Self {
        Self {
            cycle,
            window,
            spike_jump,
            flagged: [false; SENSORS],
            filtered: VecDeque::with_capacity(64),
            next_cycle: None,
            last_t: None,
            spikes: 0,
        }
    }

    /// Number of spike values filtered so far.
    pub fn spikes_filtered(&self) -> u64 {
        self.spikes
    }

    /// Time of the last accepted sample.
    pub fn last_time(&self) -> Option<f64> {
        self.last_t
    }

    /// Forgets all history (after an input outage); the next sample restarts the clock.
    pub fn reset(&mut self) {
        self.flagged = [false; SENSORS];
        self.filtered.clear();
        self.next_cycle = None;
        self.last_t = None;
    }

    /// Adds a sample (finite, time not going backwards — the caller checks) and appends the
    /// cycles it completes to `out`.
    pub fn push(&mut self, s: GloveSample, out: &mut Vec<CycleInput>) {
        if self.last_t.is_some_and(|t| s.t <= t) {
            return; // duplicate timestamp: nothing new
        }
        self.last_t = Some(s.t);
        let f = self.despike(s);
        self.filtered.push_back(f);
        let newest = f.t;
        // Keep enough history for the rate window plus one cycle.
        let horizon = newest - self.window - 2.0 * self.cycle;
        while self.filtered.len() > 3 && self.filtered.front().is_some_and(|x| x.t < horizon) {
            self.filtered.pop_front();
        }
        let mut next = self.next_cycle.unwrap_or(f.t);
        while next <= newest {
            out.push(self.cycle_at(next));
            let after = next + self.cycle;
            if after <= next {
                // `t` so large that a cycle no longer advances the clock (the recognizer
                // refuses such times): one cycle, never an endless loop.
                next = f64::INFINITY;
                break;
            }
            next = after;
        }
        self.next_cycle = Some(next);
    }

    /// Causal spike filter (no delay): a value jumping more than `spike_jump` (plus what a
    /// fast real motion of 8 rad/s covers between the two samples) from the last accepted one
    /// is held at that value for one sample; a jump that persists is real and
    /// accepted on the next sample.
    fn despike(&mut self, s: GloveSample) -> GloveSample {
        let Some(prev) = self.filtered.back().copied() else {
            self.flagged = [false; SENSORS];
            return s;
        };
        // A fast real motion moves up to ~8 rad/s: allow for it at low sample rates.
        let limit = self.spike_jump + 8.0 * (s.t - prev.t).max(0.0) as f32;
        let mut out = s;
        for i in 0..SENSORS {
            if (s.values[i] - prev.values[i]).abs() > limit && !self.flagged[i] {
                out.values[i] = prev.values[i];
                self.flagged[i] = true;
                self.spikes += 1;
            } else {
                self.flagged[i] = false;
            }
        }
        out
    }

    fn cycle_at(&self, t: f64) -> CycleInput {
        let mut pos = [0.0; SENSORS];
        let mut rate = [0.0; SENSORS];
        // Position: linear interpolation between the samples around t.
        let idx = self.filtered.iter().rposition(|x| x.t <= t).unwrap_or(0);
        let s0 = self.filtered[idx];
        match self.filtered.get(idx + 1) {
            Some(s1) if s1.t > s0.t => {
                let w = ((t - s0.t) / (s1.t - s0.t)).clamp(0.0, 1.0) as f32;
                for ((p, a), b) in pos.iter_mut().zip(&s0.values).zip(&s1.values) {
                    *p = a + w * (b - a);
                }
            }
            _ => pos = s0.values,
        }
        // Rate: least-squares slope over samples in [t - window, t] (at least two samples).
        let start = t - self.window;
        let mut first = self
            .filtered
            .iter()
            .position(|x| x.t >= start)
            .unwrap_or(idx);
        if idx.saturating_sub(first) < 1 {
            first = idx.saturating_sub(1);
        }
        let n = idx + 1 - first;
        if n >= 2 {
            let mut tm = 0.0;
            for k in first..=idx {
                tm += self.filtered[k].t;
            }
            tm /= n as f64;
            let mut stt = 0.0f64;
            let mut mean = [0.0f32; SENSORS];
            for k in first..=idx {
                let x = &self.filtered[k];
                let dt = x.t - tm;
                stt += dt * dt;
                for (m, v) in mean.iter_mut().zip(&x.values) {
                    *m += v;
                }
            }
            if stt > 0.0 {
                let inv_n = 1.0 / n as f32;
                for m in &mut mean {
                    *m *= inv_n;
                }
                for k in first..=idx {
                    let x = &self.filtered[k];
                    let dt = (x.t - tm) as f32;
                    for ((r, v), m) in rate.iter_mut().zip(&x.values).zip(&mean) {
                        *r += dt * (v - m);
                    }
                }
                let inv = 1.0 / stt as f32;
                for r in &mut rate {
                    *r *= inv;
                }
            }
        }
        CycleInput { t, pos, rate }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ramp(rate_hz: f64, secs: f64, slope: f32) -> Vec<GloveSample> {
        let n = (secs * rate_hz) as usize;
        (0..n)
            .map(|k| {
                let t = k as f64 / rate_hz;
                let mut s = GloveSample::uniform(t, 0.0);
                s.values[3] = slope * t as f32;
                s
            })
            .collect()
    }

    #[test]
    fn emits_one_cycle_per_period_at_any_rate() {
        for hz in [24.0, 60.0, 100.0, 1000.0] {
            let mut r = Resampler::new(0.04, 0.12, 0.25);
            let mut out = Vec::new();
            for s in ramp(hz, 2.0, 0.5) {
                r.push(s, &mut out);
            }
            assert!(
                (out.len() as i64 - 50).abs() <= 2,
                "{hz} Hz: {} cycles",
                out.len()
            );
            for c in &out[5..] {
                assert!((c.rate[3] - 0.5).abs() < 1e-3, "{hz} Hz rate {}", c.rate[3]);
                assert!((c.pos[3] - 0.5 * c.t as f32).abs() < 1e-3);
            }
            let dt: Vec<f64> = out.windows(2).map(|w| w[1].t - w[0].t).collect();
            assert!(dt.iter().all(|d| (d - 0.04).abs() < 1e-9));
        }
    }

    #[test]
    fn huge_times_give_bounded_output() {
        // At 1e15 s one f64 step is 0.125 s: `t + 0.04` is `t`. One cycle, not an endless loop.
        let mut r = Resampler::new(0.04, 0.12, 0.25);
        let mut out = Vec::new();
        r.push(GloveSample::uniform(1e15, 0.0), &mut out);
        r.push(GloveSample::uniform(1e15 + 1.0, 0.0), &mut out);
        assert!(out.len() <= 2, "{}", out.len());
        // The recognizer refuses such times with an error that says why.
        let mut rec = crate::Recognizer::new(crate::HandymanConfig::default()).unwrap();
        let e = rec
            .push(&GloveSample::uniform(1e15, 0.0), &mut Vec::new())
            .unwrap_err();
        assert!(matches!(e, crate::Error::TimeOutOfRange { .. }), "{e:?}");
        rec.push(&GloveSample::uniform(1.7e9, 0.0), &mut Vec::new())
            .unwrap();
    }

    #[test]
    fn lone_spikes_are_removed() {
        let mut r = Resampler::new(0.04, 0.12, 0.25);
        let mut out = Vec::new();
        for (k, mut s) in ramp(100.0, 1.0, 0.0).into_iter().enumerate() {
            if k == 50 {
                s.values[7] = 1.5;
            }
            r.push(s, &mut out);
        }
        assert_eq!(r.spikes_filtered(), 1);
        assert!(
            out.iter()
                .all(|c| c.pos[7].abs() < 1e-6 && c.rate[7].abs() < 1e-6)
        );
    }
}
