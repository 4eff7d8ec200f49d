//! Operator variability: how one synthetic operator differs from the ideal one.

use rand::Rng;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use crate::glove::sample::SENSORS;

/// One operator's traits and the glove's imperfections. All angles in radians.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct OperatorProfile {
    /// Hand-size offsets added to every reading, per sensor.
    pub offset: [f32; SENSORS],
    /// Per-sensor gains (sensor sensitivity and range of motion).
    pub gain: [f32; SENSORS],
    /// Per paper sensor a–j: how much of the nominal stroke this operator moves it.
    pub stroke_gain: [f32; 10],
    /// Stroke amplitude (rad) of a full-range manipulation gesture.
    pub stroke_amplitude: f32,
    /// Duration (s) of one stroke.
    pub stroke_time: f32,
    /// Duration (s) of moves between static poses.
    pub move_time: f32,
    /// Pause (s) between strokes.
    pub pause_time: f32,
    /// Physiological tremor amplitude (rad) and frequency (Hz).
    pub tremor: (f32, f32),
    /// Sensor noise standard deviation (rad).
    pub noise: f32,
    /// Quantize like an 8-bit glove (1..254 over the sensor range).
    pub quantize_8bit: bool,
    /// Cross-finger leakage: fraction of a finger's motion that shows on its neighbours.
    pub leakage: f32,
    /// Probability per sample of a one-sample spike on one sensor.
    pub spike_probability: f32,
    /// Fraction of a positive stroke by which the thumb starts before the fingers (both finish
    /// together): an operator habit that makes XT strokes start thumb-only. When the
    /// thumb–index abduction sensor barely moves, Eq. 1 scores that phase as YRN as high as
    /// XTP and the paper's recognizer integrates it into Y-rotate — the drift of Fig. 12.
    pub thumb_lead: f32,
    /// Timing jitter of samples as a fraction of the sample period.
    pub jitter: f32,
    /// The glove slowly shifting on the hand: amplitude (rad) and period (s) of a wandering
    /// offset on every sensor (a sinusoid per sensor, its phase and period drawn per render).
    #[serde(default)]
    pub glove_drift: (f32, f32),
    /// Lost samples: probability per sample that a gap starts there, and the most samples a
    /// gap loses in a row (each gap loses 1..=that many). Lost samples are never delivered.
    #[serde(default)]
    pub dropout: (f32, u32),
}

impl OperatorProfile {
    /// A perfect operator on a perfect glove: no offsets, noise, leakage or spikes.
    pub fn ideal() -> Self {
        Self {
            offset: [0.0; SENSORS],
            gain: [1.0; SENSORS],
            stroke_gain: [1.0; 10],
            stroke_amplitude: 0.35,
            stroke_time: 0.6,
            move_time: 0.6,
            pause_time: 0.4,
            tremor: (0.0, 10.0),
            noise: 0.0,
            quantize_8bit: false,
            leakage: 0.0,
            spike_probability: 0.0,
            thumb_lead: 0.0,
            jitter: 0.0,
            glove_drift: (0.0, 30.0),
            dropout: (0.0, 1),
        }
    }

    /// A realistic operator drawn from `seed`: hand-size offsets ±0.08 rad, gains 0.85–1.15,
    /// stroke gains 0.7–1.3 (thumb–index abduction 0.2–0.5), amplitude 0.28–0.45 rad, stroke 0.45–0.9 s, tremor 1–3 mrad at
    /// 8–12 Hz, noise 2–4 mrad, 8-bit quantization, ~20 % leakage, spikes, thumb lead 15–35 %.
    pub fn random(seed: u64) -> Self {
        let mut r = ChaCha8Rng::seed_from_u64(seed ^ 0x7a5c_0a11);
        Self {
            offset: std::array::from_fn(|_| r.random_range(-0.08..0.08)),
            gain: std::array::from_fn(|_| r.random_range(0.85..1.15)),
            // The thumb–index abduction sensor (h) is the glove's least responsive one.
            stroke_gain: std::array::from_fn(|i| {
                if i == 7 {
                    r.random_range(0.2..0.5)
                } else {
                    r.random_range(0.7..1.3)
                }
            }),
            stroke_amplitude: r.random_range(0.28..0.45),
            stroke_time: r.random_range(0.45..0.9),
            move_time: r.random_range(0.45..0.8),
            pause_time: r.random_range(0.3..0.6),
            tremor: (r.random_range(0.001..0.003), r.random_range(8.0..12.0)),
            noise: r.random_range(0.002..0.004),
            quantize_8bit: true,
            leakage: r.random_range(0.15..0.25),
            spike_probability: 0.002,
            thumb_lead: r.random_range(0.15..0.35),
            jitter: 0.3,
            glove_drift: (0.0, 30.0),
            dropout: (0.0, 1),
        }
    }

    /// A deliberately poor operator (for training-score tests): noisy, shaky, uneven strokes.
    pub fn noisy(seed: u64) -> Self {
        let mut p = Self::random(seed);
        p.noise = 0.02;
        p.tremor = (0.02, 6.0);
        p.leakage = 0.6;
        p.thumb_lead = 0.35;
        p.spike_probability = 0.02;
        p
    }
}
