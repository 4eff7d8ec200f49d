//! The synthetic operator: seeded, realistic 22-channel glove traces of every gesture and of
//! whole sessions, with operator variability (hand size, sensor gains, stroke speed and
//! amplitude, tremor, noise, 8-bit quantization, cross-finger leakage, spikes, timing jitter,
//! the glove drifting on the hand, lost samples).
//!
//! Used by tests, benchmarks, the trainer's demo input and experiments. [`population`] defines
//! the widened population that recognition is tested and tuned on.

pub mod live;
pub mod population;
pub mod profile;
pub mod script;

pub use population::Population;
pub use profile::OperatorProfile;
pub use script::{Builder, Script, Truth};

use rand::Rng;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use crate::error::{Error, Result};
use crate::glove::Trace;
use crate::glove::sample::{GloveSample, SENSORS};
use tasklib::gesture::{FingerMode, Formation, Gesture, GraspKind, Manipulation, Trigger};
use tasklib::state::{MasterState, TriggerState};

/// Sensor range assumed by the 8-bit quantization (rad), mapped onto raw values 1..=254.
pub const QUANT_RANGE: (f32, f32) = (-0.8, 2.2);

/// A seeded synthetic operator.
#[derive(Debug, Clone)]
pub struct SyntheticOperator {
    /// The operator's traits.
    pub profile: OperatorProfile,
    rng: ChaCha8Rng,
    /// Per sensor: phase (rad) and period factor of the glove's drift on the hand, fixed per
    /// operator so that pieces rendered one after another drift on smoothly.
    drift: [(f32, f32); SENSORS],
}

impl SyntheticOperator {
    /// A realistic operator drawn from `seed` ([`OperatorProfile::random`]).
    pub fn new(seed: u64) -> Self {
        Self::with_profile(OperatorProfile::random(seed), seed)
    }

    /// An operator with the given traits; `seed` drives per-stroke variation and noise.
    pub fn with_profile(profile: OperatorProfile, seed: u64) -> Self {
        // A stream of its own, so that adding the drift changed no other operator's traces.
        let mut d = ChaCha8Rng::seed_from_u64(seed ^ 0x0d71_f7ed);
        Self {
            profile,
            rng: ChaCha8Rng::seed_from_u64(seed),
            drift: std::array::from_fn(|_| {
                (
                    d.random_range(0.0..std::f32::consts::TAU),
                    d.random_range(0.7..1.3),
                )
            }),
        }
    }

    /// The glove's drift on the hand (rad) on sensor `i` at time `t` (s):
    /// [`OperatorProfile::glove_drift`]'s amplitude, its period varied ±30 % per sensor.
    pub fn glove_drift(&self, i: usize, t: f64) -> f32 {
        let (amp, period) = self.profile.glove_drift;
        match self.drift.get(i) {
            Some((phase, k)) if amp != 0.0 && period > 0.0 => {
                let w = std::f64::consts::TAU / f64::from(period * k);
                amp * ((w * t) as f32 + phase).sin()
            }
            _ => 0.0,
        }
    }

    /// The master state a gesture's isolated trace starts in (so that the gesture is legal).
    pub fn start_state(g: Gesture) -> MasterState {
        match g {
            Gesture::Manipulate { mode, .. } => MasterState::Grasp(mode),
            Gesture::Trigger(_) => MasterState::Pistol(TriggerState::Released),
            _ => MasterState::Standby,
        }
    }

    /// Script of `cycles` repetitions of one gesture, each followed by its natural return
    /// (a manipulation stroke out and back — see [`Builder::out_and_back`] —, a grasp then
    /// release, a trigger squeeze and release …). Returns the script and the master state it starts in.
    pub fn gesture_script(&mut self, g: Gesture, cycles: u32) -> Result<(Script, MasterState)> {
        if !g.is_valid() {
            return Err(Error::NotAGesture {
                gesture: g.to_string(),
            });
        }
        let start = Self::start_state(g);
        let profile = self.profile.clone();
        let mut b = Builder::new(&profile, &mut self.rng, start);
        match g {
            Gesture::Standby => {
                for _ in 0..cycles {
                    b.pose(Gesture::Formation(Formation::Three));
                    b.pose(Gesture::Standby);
                }
            }
            Gesture::Formation(_) | Gesture::Grasp(GraspKind::Five | GraspKind::Pistol) => {
                for _ in 0..cycles {
                    b.pose(g);
                    b.pose(Gesture::Standby);
                }
            }
            Gesture::Grasp(kind) => {
                let form = kind
                    .formation()
                    .map(Gesture::Formation)
                    .unwrap_or(Gesture::Standby);
                b.pose(form);
                for _ in 0..cycles {
                    b.pose(g);
                    b.pose(form);
                }
            }
            Gesture::Manipulate { mode, manip } => {
                for _ in 0..cycles {
                    b.out_and_back(mode, manip);
                }
            }
            Gesture::Trigger(t) => {
                let other = if t == Trigger::Squeeze {
                    Trigger::Release
                } else {
                    Trigger::Squeeze
                };
                let (first, second) = if t == Trigger::Squeeze {
                    (t, other)
                } else {
                    (other, t)
                };
                for _ in 0..cycles {
                    b.trigger(first);
                    b.pause(Truth::Still);
                    b.trigger(second);
                    b.pause(Truth::Still);
                }
            }
        }
        Ok((b.script, start))
    }

    /// Script of a whole session: standby → 3-finger formation → grasp → all 12 manipulations
    /// (out and back, shuffled) → release; then the same in 2-finger mode (10) and 5-finger
    /// mode (12); then the pistol grip with two trigger squeezes; back to standby. All 43
    /// gestures occur. Starts in standby.
    pub fn session_script(&mut self) -> Script {
        let profile = self.profile.clone();
        let mut order: Vec<Vec<Manipulation>> = Vec::new();
        for mode in [FingerMode::Three, FingerMode::Two, FingerMode::Five] {
            let mut m: Vec<Manipulation> = Manipulation::ALL
                .into_iter()
                .filter(|m| mode.allows(m.dof))
                .collect();
            for i in (1..m.len()).rev() {
                let j = self.rng.random_range(0..=i);
                m.swap(i, j);
            }
            order.push(m);
        }
        let mut b = Builder::new(&profile, &mut self.rng, MasterState::Standby);
        for (mode, manips) in [FingerMode::Three, FingerMode::Two, FingerMode::Five]
            .iter()
            .zip(&order)
        {
            let formation = match mode {
                FingerMode::Two => Some(Formation::Two),
                FingerMode::Three => Some(Formation::Three),
                FingerMode::Five => None,
            };
            if let Some(f) = formation {
                b.pose(Gesture::Formation(f));
            }
            b.pose(Gesture::Grasp(mode.grasp()));
            for m in manips {
                b.out_and_back(*mode, *m);
            }
            if let Some(f) = formation {
                b.pose(Gesture::Formation(f));
            }
            b.pose(Gesture::Standby);
        }
        b.pose(Gesture::Grasp(GraspKind::Pistol));
        for _ in 0..2 {
            b.trigger(Trigger::Squeeze);
            b.pause(Truth::Still);
            b.trigger(Trigger::Release);
            b.pause(Truth::Still);
        }
        b.pose(Gesture::Standby);
        b.script
    }

    /// Samples a script at `rate_hz` through this operator's hand and glove.
    pub fn render(&mut self, script: &Script, rate_hz: f64) -> Result<Trace> {
        if !(rate_hz.is_finite() && (1.0..=10_000.0).contains(&rate_hz)) {
            return Err(Error::OutOfRange {
                what: "sample rate (Hz)",
                value: rate_hz,
                min: 1.0,
                max: 10_000.0,
            });
        }
        let p = self.profile.clone();
        let n = (script.duration() * rate_hz).floor() as usize + 1;
        let phase: [f32; SENSORS] =
            std::array::from_fn(|_| self.rng.random_range(0.0..std::f32::consts::TAU));
        let mut samples = Vec::with_capacity(n);
        let mut labels = Vec::with_capacity(n);
        let (lo, hi) = QUANT_RANGE;
        let step = (hi - lo) / 253.0;
        let (drop_p, drop_burst) = p.dropout;
        // Samples still to lose in the current gap.
        let mut gap = 0u32;
        for k in 0..n {
            if gap > 0 {
                gap -= 1;
                continue;
            }
            if drop_p > 0.0 && self.rng.random::<f32>() < drop_p {
                gap = self.rng.random_range(1..=drop_burst.max(1)) - 1;
                continue;
            }
            let jitter = if p.jitter > 0.0 {
                f64::from(self.rng.random_range(-0.5..0.5f32) * p.jitter)
            } else {
                0.0
            };
            let t = ((k as f64 + jitter) / rate_hz).max(0.0);
            let (pose, truth) = script.at(t);
            let mut v = [0.0f32; SENSORS];
            let tf = t as f32;
            for i in 0..SENSORS {
                let tremor =
                    p.tremor.0 * (std::f32::consts::TAU * p.tremor.1 * tf + phase[i]).sin();
                v[i] = p.gain[i] * pose[i]
                    + p.offset[i]
                    + self.glove_drift(i, t)
                    + tremor
                    + p.noise * self.gaussian();
            }
            if p.spike_probability > 0.0 && self.rng.random::<f32>() < p.spike_probability {
                let i = self.rng.random_range(0..SENSORS);
                let sign = if self.rng.random::<bool>() { 1.0 } else { -1.0 };
                v[i] += sign * self.rng.random_range(0.4..1.0);
            }
            if p.quantize_8bit {
                for x in &mut v {
                    let raw = ((*x - lo) / step).round().clamp(0.0, 253.0);
                    *x = lo + raw * step;
                }
            }
            samples.push(GloveSample { t, values: v });
            labels.push(truth.label());
        }
        Ok(Trace {
            samples,
            labels: Some(labels),
        })
    }

    fn gaussian(&mut self) -> f32 {
        // Box–Muller.
        let u1: f32 = self.rng.random_range(f32::EPSILON..1.0);
        let u2: f32 = self.rng.random();
        (-2.0 * u1.ln()).sqrt() * (std::f32::consts::TAU * u2).cos()
    }
}

/// Convenience: a labelled trace of `cycles` repetitions of `g` by operator `seed`, sampled at
/// `rate_hz`, and the master state it starts in.
pub fn gesture_trace(
    g: Gesture,
    cycles: u32,
    seed: u64,
    rate_hz: f64,
) -> Result<(Trace, MasterState)> {
    let mut op = SyntheticOperator::new(seed);
    let (script, start) = op.gesture_script(g, cycles)?;
    Ok((op.render(&script, rate_hz)?, start))
}

/// Convenience: a labelled whole-session trace by operator `seed` at `rate_hz`.
pub fn session_trace(seed: u64, rate_hz: f64) -> Result<Trace> {
    let mut op = SyntheticOperator::new(seed);
    let script = op.session_script();
    op.render(&script, rate_hz)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn traces_are_deterministic_by_seed() {
        let g: Gesture = "3:XTP".parse().unwrap();
        let a = gesture_trace(g, 2, 7, 100.0).unwrap().0;
        let b = gesture_trace(g, 2, 7, 100.0).unwrap().0;
        let c = gesture_trace(g, 2, 8, 100.0).unwrap().0;
        assert_eq!(a, b);
        assert_ne!(a, c);
    }

    #[test]
    fn timestamps_increase_at_the_requested_rate() {
        let t = session_trace(3, 90.0).unwrap();
        assert!(t.samples.windows(2).all(|w| w[1].t > w[0].t));
        let secs = t.samples.last().unwrap().t;
        let rate = t.samples.len() as f64 / secs;
        assert!((rate - 90.0).abs() < 1.0, "{rate}");
        assert!(secs > 40.0, "a session covers all gestures: {secs}s");
    }

    #[test]
    fn session_contains_all_43_gestures() {
        let t = session_trace(5, 60.0).unwrap();
        let labels = t.labels.unwrap();
        for g in Gesture::ALL {
            assert!(labels.iter().any(|l| *l == g.code()), "{g} missing");
        }
    }

    /// An ideal operator holding the open hand for `secs`, with `edit` applied to its profile.
    fn held(secs: f64, rate: f64, edit: impl FnOnce(&mut OperatorProfile)) -> Trace {
        let mut p = OperatorProfile::ideal();
        edit(&mut p);
        let mut op = SyntheticOperator::with_profile(p, 3);
        let mut script = Script::new(crate::poses::open_hand());
        script.hold(secs, Truth::Still);
        op.render(&script, rate).unwrap()
    }

    #[test]
    fn lost_samples_never_arrive() {
        let all = held(10.0, 100.0, |_| {});
        let lossy = held(10.0, 100.0, |p| p.dropout = (0.05, 3));
        assert_eq!(all.samples.len(), 1001);
        let lost = all.samples.len() - lossy.samples.len();
        // 5 % of samples start a gap of 1–3: about 10 % lost.
        assert!((50..=160).contains(&lost), "{lost} lost");
        let gaps: Vec<f64> = lossy.samples.windows(2).map(|w| w[1].t - w[0].t).collect();
        assert!(gaps.iter().any(|g| *g > 0.035), "a gap of 3 samples occurs");
        // Gaps are whole sample periods; one loses at most 3 (two may follow each other).
        assert!(
            gaps.iter()
                .all(|g| ((g * 100.0) - (g * 100.0).round()).abs() < 1e-6)
        );
        let long = gaps.iter().filter(|g| **g > 0.045).count();
        assert!(long * 20 < gaps.len() / 10, "{long} merged gaps");
        // What arrives is what would have arrived: lost samples are dropped, not shifted.
        for s in &lossy.samples {
            assert!(all.samples.iter().any(|a| a.t == s.t));
        }
        assert_eq!(lossy.labels.unwrap().len(), lossy.samples.len());
    }

    #[test]
    fn the_glove_drifts_slowly_on_the_hand() {
        let still = held(60.0, 50.0, |_| {});
        let drift = held(60.0, 50.0, |p| p.glove_drift = (0.05, 20.0));
        let i = crate::Sensor::WristYaw.index();
        let moved: Vec<f32> = drift
            .samples
            .iter()
            .zip(&still.samples)
            .map(|(d, s)| d.values[i] - s.values[i])
            .collect();
        let (lo, hi) = moved
            .iter()
            .fold((f32::MAX, f32::MIN), |(a, b), x| (a.min(*x), b.max(*x)));
        // Over 60 s (two to four periods) it wanders the whole ±50 mrad, and never faster
        // than a 50 mrad sinusoid of 14 s (the shortest period) moves.
        assert!(
            lo < -0.045 && hi > 0.045 && lo >= -0.05 && hi <= 0.05,
            "{lo}..{hi}"
        );
        let fastest = moved
            .windows(2)
            .map(|w| (w[1] - w[0]).abs() * 50.0)
            .fold(0.0f32, f32::max);
        assert!(
            fastest < 0.05 * std::f32::consts::TAU / 14.0 * 1.05,
            "{fastest}"
        );
        assert!(fastest > 0.0);
    }

    #[test]
    fn quantization_uses_254_levels() {
        let (t, _) = gesture_trace("GRASP3".parse().unwrap(), 1, 1, 100.0).unwrap();
        let (lo, hi) = QUANT_RANGE;
        let step = (hi - lo) / 253.0;
        for s in &t.samples {
            for v in s.values {
                let k = (v - lo) / step;
                assert!((k - k.round()).abs() < 1e-3);
            }
        }
    }
}
