//! Raw glove frames for the emulator: from a trace through an inverse calibration, from the
//! synthetic operator, or a deterministic test pattern.

use handyman::glove::calibration::Calibration;
use handyman::glove::sample::{GloveSample, SENSORS};

use crate::error::{Error, Result};

/// One frame of raw sensor bytes in the 22-sensor order (1..=254).
pub type RawFrame = [u8; SENSORS];

/// The raw bytes a glove with `cal` would send for `sample`: `(value − offset) / gain`,
/// rounded and clamped to 1..=254 (sensors with gain 0 send 128).
pub fn raw_from_sample(sample: &GloveSample, cal: &Calibration) -> RawFrame {
    std::array::from_fn(|i| {
        let g = cal.gain[i];
        if g == 0.0 || !g.is_finite() {
            return 128;
        }
        let r = ((sample.values[i] - cal.offset[i]) / g).round();
        if r.is_finite() {
            r.clamp(1.0, 254.0) as u8
        } else {
            128
        }
    })
}

/// Raw frames for a whole trace (see [`raw_from_sample`]); an empty trace is an
/// [`Error::Invalid`] for `trace`.
pub fn raw_from_trace(samples: &[GloveSample], cal: &Calibration) -> Result<Vec<RawFrame>> {
    if samples.is_empty() {
        return Err(Error::invalid("trace", "has no samples to replay"));
    }
    Ok(samples.iter().map(|s| raw_from_sample(s, cal)).collect())
}

/// A whole synthetic-operator session (all 43 gestures) by operator `seed` at `rate_hz`, as
/// the raw bytes of a glove with `cal`.
pub fn synthetic_session(seed: u64, rate_hz: f64, cal: &Calibration) -> Result<Vec<RawFrame>> {
    let trace = handyman::operator::session_trace(seed, rate_hz)?;
    raw_from_trace(&trace.samples, cal)
}

/// `n` distinct frames (frame k, sensor i: `1 + (7k + 11i) mod 254`), so a test can tell which
/// record a sample came from.
pub fn test_pattern(n: usize) -> Vec<RawFrame> {
    (0..n)
        .map(|k| std::array::from_fn(|i| 1 + ((7 * k + 11 * i) % 254) as u8))
        .collect()
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::*;

    #[test]
    fn inverse_calibration_round_trips() {
        let cal = Calibration::nominal_raw();
        for frame in test_pattern(50) {
            let s = cal.apply_bytes(0.0, &frame).unwrap();
            assert_eq!(raw_from_sample(&s, &cal), frame);
        }
        let mut nan = GloveSample::uniform(0.0, f32::NAN);
        nan.values[0] = 100.0;
        let r = raw_from_sample(&nan, &cal);
        assert_eq!(r[1], 128);
        assert_eq!(r[0], 254);
        assert!(raw_from_trace(&[], &cal).is_err());
    }

    #[test]
    fn synthetic_session_fits_the_byte_range() {
        let frames = synthetic_session(3, 50.0, &Calibration::nominal_raw()).unwrap();
        assert!(frames.len() > 1000);
        assert!(frames.iter().flatten().all(|b| (1..=254).contains(b)));
    }
}
