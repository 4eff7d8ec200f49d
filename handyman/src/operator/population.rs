//! The widened operator population (issue #14 §3): the one place that says how unlike the
//! realistic operators of [`OperatorProfile::random`] the operators that recognition is tested
//! and tuned on may be. Seeded and deterministic: member `i` of population `seed` is always the
//! same operator on the same glove at the same sample rate.
//!
//! Each member starts from a realistic operator and widens it:
//!
//! | trait | realistic ([`OperatorProfile::random`]) | widened |
//! |---|---|---|
//! | stroke rate | amplitude 0.28–0.45 rad over 0.45–0.9 s | × 0.5–2 (log-uniform; half on the amplitude, half on the time) |
//! | cross-finger leakage | 15–25 % | 0–40 % |
//! | per-sensor gain | 0.85–1.15 | 0.7–1.3 |
//! | per-sensor offset | ±0.08 rad | ±0.15 rad |
//! | tremor | 1–3 mrad at 8–12 Hz | 0.5–5 mrad at 6–12 Hz |
//! | sensor noise | 2–4 mrad | 2–6 mrad |
//! | glove drift on the hand | none | 0–50 mrad, period 20–60 s |
//! | lost samples | none | 0–5 % of samples start a gap of 1–3 samples |
//! | sample rate | the caller's | 60–150 Hz |
//!
//! Recognition runs with the default [`crate::recognizer::HandymanConfig`]: no operator gets a
//! calibration of its own (the paper's point: rates need only the glove's coarse calibration).

use rand::Rng;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use crate::error::Result;
use crate::glove::Trace;
use crate::operator::{OperatorProfile, SyntheticOperator};
use tasklib::gesture::{FingerMode, Gesture, Manipulation};
use tasklib::state::MasterState;

/// Sample rates of the population's gloves (Hz).
pub const RATE_HZ: (f64, f64) = (60.0, 150.0);
/// Stroke rates as a factor of the realistic operators' (log-uniform).
pub const SPEED: (f32, f32) = (0.5, 2.0);
/// Largest cross-finger leakage.
pub const MAX_LEAKAGE: f32 = 0.4;

/// A seeded population of operators unlike ours (see the module doc).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Population {
    /// Seed of the whole population.
    pub seed: u64,
}

/// One member of a [`Population`]: the operator's traits and its glove's sample rate.
#[derive(Debug, Clone, PartialEq)]
pub struct Member {
    /// The operator and its glove.
    pub profile: OperatorProfile,
    /// The glove's sample rate (Hz).
    pub rate_hz: f64,
    /// Drives the member's per-stroke variation and noise.
    pub seed: u64,
    /// The member's stroke-rate factor (× the realistic operators').
    pub speed: f32,
}

impl Population {
    /// Population `seed`.
    pub fn new(seed: u64) -> Self {
        Self { seed }
    }

    /// Member `index`.
    pub fn member(&self, index: u64) -> Member {
        let seed = self
            .seed
            .wrapping_mul(0x9e37_79b9_7f4a_7c15)
            .wrapping_add(index.wrapping_mul(0xbf58_476d_1ce4_e5b9));
        let mut r = ChaCha8Rng::seed_from_u64(seed ^ 0x51de_0e11);
        let mut p = OperatorProfile::random(seed);
        let speed = (r.random_range(SPEED.0.ln()..=SPEED.1.ln())).exp();
        p.stroke_amplitude *= speed.sqrt();
        p.stroke_time /= speed.sqrt();
        p.move_time /= speed.sqrt();
        p.leakage = r.random_range(0.0..=MAX_LEAKAGE);
        p.gain = std::array::from_fn(|_| r.random_range(0.7..1.3));
        p.offset = std::array::from_fn(|_| r.random_range(-0.15..0.15));
        p.tremor = (r.random_range(0.0005..0.005), r.random_range(6.0..12.0));
        p.noise = r.random_range(0.002..0.006);
        p.glove_drift = (r.random_range(0.0..0.05), r.random_range(20.0..60.0));
        p.dropout = (r.random_range(0.0..0.05), 3);
        Member {
            profile: p,
            rate_hz: r.random_range(RATE_HZ.0..=RATE_HZ.1).round(),
            seed,
            speed,
        }
    }

    /// The manipulations recognition is scored on in `mode` (those the mode allows).
    pub fn manipulations(mode: FingerMode) -> impl Iterator<Item = Manipulation> {
        Manipulation::ALL
            .into_iter()
            .filter(move |m| mode.allows(m.dof))
    }

    /// Member `index` performing `cycles` repetitions of `g` ([`SyntheticOperator::gesture_script`])
    /// on its glove: the labelled trace and the master state it starts in. Each gesture gets
    /// its own per-stroke variation.
    pub fn gesture_trace(
        &self,
        index: u64,
        g: Gesture,
        cycles: u32,
    ) -> Result<(Trace, MasterState)> {
        let m = self.member(index);
        let gi = Gesture::ALL.iter().position(|x| *x == g).unwrap_or(0) as u64;
        let mut op = SyntheticOperator::with_profile(m.profile, m.seed ^ (gi << 40));
        let (script, start) = op.gesture_script(g, cycles)?;
        Ok((op.render(&script, m.rate_hz)?, start))
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    #[test]
    fn members_are_deterministic_and_span_the_ranges() {
        let pop = Population::new(3);
        assert_eq!(pop.member(5), pop.member(5));
        assert_ne!(pop.member(5), pop.member(6));
        assert_ne!(pop.member(5), Population::new(4).member(5));
        let members: Vec<Member> = (0..200).map(|i| pop.member(i)).collect();
        let min = |f: &dyn Fn(&Member) -> f64| members.iter().map(f).fold(f64::MAX, f64::min);
        let max = |f: &dyn Fn(&Member) -> f64| members.iter().map(f).fold(f64::MIN, f64::max);
        let speed = |m: &Member| f64::from(m.speed);
        assert!(min(&speed) >= 0.5 && min(&speed) < 0.6, "{}", min(&speed));
        assert!(max(&speed) <= 2.0 && max(&speed) > 1.8, "{}", max(&speed));
        let rate = |m: &Member| m.rate_hz;
        assert!(min(&rate) >= 60.0 && min(&rate) < 65.0);
        assert!(max(&rate) <= 150.0 && max(&rate) > 145.0);
        let leak = |m: &Member| f64::from(m.profile.leakage);
        assert!(max(&leak) > 0.38 && max(&leak) <= 0.4);
        let drift = |m: &Member| f64::from(m.profile.glove_drift.0);
        assert!(max(&drift) > 0.04);
        let drop = |m: &Member| f64::from(m.profile.dropout.0);
        assert!(max(&drop) > 0.045);
        let gain = |m: &Member| f64::from(m.profile.gain.iter().copied().fold(0.0, f32::max));
        assert!(max(&gain) > 1.28 && max(&gain) < 1.3);
        let gain = |m: &Member| f64::from(m.profile.gain.iter().copied().fold(9.0, f32::min));
        assert!(min(&gain) < 0.72 && min(&gain) >= 0.7);
        let offset =
            |m: &Member| f64::from(m.profile.offset.iter().map(|o| o.abs()).fold(0.0, f32::max));
        assert!(max(&offset) > 0.14 && max(&offset) < 0.15);
        let tremor = |m: &Member| f64::from(m.profile.tremor.0);
        assert!(max(&tremor) > 0.0045 && min(&tremor) < 0.001);
    }

    #[test]
    fn a_members_strokes_run_at_its_speed() {
        // The stroke rate (amplitude over time) is the realistic operator's × the speed.
        let pop = Population::new(2);
        for i in 0..20 {
            let m = pop.member(i);
            let base = OperatorProfile::random(m.seed);
            let rate = |p: &OperatorProfile| p.stroke_amplitude / p.stroke_time;
            let ratio = rate(&m.profile) / rate(&base);
            assert!(
                (ratio - m.speed).abs() < 1e-4 * m.speed,
                "{ratio} vs {}",
                m.speed
            );
        }
    }

    #[test]
    fn a_member_performs_at_its_own_rate() {
        let pop = Population::new(1);
        let g: Gesture = "2:YTP".parse().unwrap();
        let (t, start) = pop.gesture_trace(4, g, 1).unwrap();
        assert_eq!(start, MasterState::Grasp(FingerMode::Two));
        let m = pop.member(4);
        let secs = t.samples.last().unwrap().t - t.samples[0].t;
        let per_s = t.samples.len() as f64 / secs;
        // Lost samples make it a little less.
        assert!(
            per_s <= m.rate_hz + 1.0 && per_s > 0.9 * m.rate_hz,
            "{per_s}"
        );
        assert_eq!(Population::manipulations(FingerMode::Two).count(), 10);
        assert_eq!(Population::manipulations(FingerMode::Five).count(), 12);
    }
}
