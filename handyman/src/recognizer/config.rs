//! Every HandyMan parameter in one struct, loadable from TOML, with documented defaults.

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use tasklib::gesture::Dof;

/// Which manipulation classifier runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum RecognizerKind {
    /// Drift-free classifier (default): normalized pattern match with margin, temporal
    /// confirmation and single-DoF integration.
    #[default]
    Robust,
    /// The paper's Eq. 1 taken literally, for comparison.
    Paper,
}

impl std::str::FromStr for RecognizerKind {
    type Err = tasklib::ParseError;
    fn from_str(s: &str) -> std::result::Result<Self, Self::Err> {
        match s.trim().to_ascii_lowercase().as_str() {
            "robust" => Ok(RecognizerKind::Robust),
            "paper" => Ok(RecognizerKind::Paper),
            _ => Err(tasklib::ParseError::new(
                s,
                "recognizer must be `robust` or `paper`",
            )),
        }
    }
}

/// HandyMan configuration. Rates are in calibrated rad/s, angles in rad, times in s.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct HandymanConfig {
    /// Recognition cycle (paper: 40 ms). Input of any rate is resampled to it.
    pub cycle_s: f64,
    /// Window over which sensor rates are fitted (least squares), ending at the cycle time.
    pub rate_window_s: f64,
    /// Classifier for manipulation gestures.
    pub recognizer: RecognizerKind,
    /// Per-sample jump (rad) above which a lone sample counts as a spike and is filtered.
    pub spike_jump: f32,
    /// Typical stroke rate of each paper sensor a–j (rad/s); rates are divided by it.
    pub sensor_scale: [f32; 10],
    /// Minimum pattern-projected normalized rate for a manipulation (the rate threshold).
    pub rate_threshold: f32,
    /// |Normalized rate| below which a sensor counts as not moving: the paper mode's Z band,
    /// and the robust mode's soft dead band against sensor noise.
    pub zero_band: f32,
    /// Robust mode: minimum cosine similarity between the rate vector and the pattern.
    pub min_cosine: f32,
    /// Robust mode: minimum cosine margin of the winner over the runner-up.
    pub margin: f32,
    /// Robust mode: consecutive cycles a new manipulation must win before it is emitted,
    /// unless its evidence is unambiguous (see `instant_cosine`).
    pub confirm_cycles: u32,
    /// Robust mode: cosine margin over the runner-up at which a manipulation is unambiguous
    /// and emitted without waiting for confirmation.
    pub instant_margin: f32,
    /// Robust mode: factor (< 1) applied to thresholds while a manipulation continues.
    pub hysteresis: f32,
    /// Robust mode: an unambiguous new manipulation is emitted at once only when its
    /// projected rate is at least this many times `rate_threshold`; weaker evidence waits for
    /// confirmation (sensor noise and 8-bit quantization steps make brief, weak, one-sensor
    /// rate pulses that match a one-sensor pattern perfectly).
    pub instant_rate: f32,
    /// Robust mode: a continuing manipulation ends once its projected rate falls below this
    /// fraction of the stroke's peak (the rate window lags the end of a fast stroke).
    pub release_fraction: f32,
    /// `k_gain` per DoF (XR, XT, YR, YT, ZR, ZT): mm or degrees per rad of sensor motion.
    pub gains: [f32; 6],
    /// Commanded range per DoF (±, mm or degrees); displacement saturates there.
    pub range: [f32; 6],
    /// Static gestures: largest feature distance (rad) from a reference pose.
    pub pose_tolerance: f32,
    /// Static gestures: cycles the pose must be held still before it triggers.
    pub dwell_cycles: u32,
    /// Static gestures: largest normalized rate norm that counts as holding still.
    pub still_rate: f32,
    /// Pistol trigger: index-PIP rate (rad/s) that squeezes/releases the trigger.
    pub trigger_rate: f32,
    /// Seconds without a valid glove sample after which the input counts as lost.
    pub input_timeout_s: f64,
}

impl Default for HandymanConfig {
    fn default() -> Self {
        Self {
            cycle_s: 0.040,
            rate_window_s: 0.100,
            recognizer: RecognizerKind::Robust,
            spike_jump: 0.25,
            sensor_scale: [0.6; 10],
            rate_threshold: 0.3,
            zero_band: 0.15,
            min_cosine: 0.75,
            margin: 0.12,
            confirm_cycles: 2,
            instant_margin: 0.45,
            hysteresis: 0.7,
            instant_rate: 1.5,
            release_fraction: 0.3,
            gains: [60.0, 60.0, 45.0, 75.0, 90.0, 75.0],
            range: [30.0, 30.0, 25.0, 35.0, 40.0, 35.0],
            pose_tolerance: 0.55,
            dwell_cycles: 3,
            still_rate: 1.0,
            trigger_rate: 0.5,
            input_timeout_s: 0.25,
        }
    }
}

impl HandymanConfig {
    /// Reads and validates a TOML file (at most [`crate::file::MAX_CONFIG_BYTES`]); missing
    /// fields take their defaults.
    pub fn load(path: &Path) -> Result<Self> {
        let text = crate::file::read_text(path, crate::file::MAX_CONFIG_BYTES)?;
        Self::from_toml(&text, path)
    }

    /// Parses and validates TOML text (`origin` names it in errors).
    pub fn from_toml(text: &str, origin: &Path) -> Result<Self> {
        let cfg: Self = toml::from_str(text).map_err(|e| Error::Config {
            path: origin.to_path_buf(),
            message: e.to_string(),
        })?;
        cfg.validate().map_err(|message| Error::Config {
            path: origin.to_path_buf(),
            message,
        })?;
        Ok(cfg)
    }

    /// Serializes to TOML (for `--print-config` style tooling).
    pub fn to_toml(&self) -> String {
        toml::to_string_pretty(self).unwrap_or_default()
    }

    /// Checks every field's range; the message names the field.
    pub fn validate(&self) -> std::result::Result<(), String> {
        let pos = |name: &str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(format!("`{name}` must be > 0, got {v}"))
            }
        };
        pos("cycle_s", self.cycle_s)?;
        pos("rate_window_s", self.rate_window_s)?;
        pos("spike_jump", f64::from(self.spike_jump))?;
        pos("rate_threshold", f64::from(self.rate_threshold))?;
        pos("zero_band", f64::from(self.zero_band))?;
        pos("pose_tolerance", f64::from(self.pose_tolerance))?;
        pos("still_rate", f64::from(self.still_rate))?;
        pos("trigger_rate", f64::from(self.trigger_rate))?;
        pos("input_timeout_s", self.input_timeout_s)?;
        if self.cycle_s > 1.0 {
            return Err(format!(
                "`cycle_s` must be at most 1 s, got {}",
                self.cycle_s
            ));
        }
        for (i, s) in self.sensor_scale.iter().enumerate() {
            pos(&format!("sensor_scale[{i}]"), f64::from(*s))?;
        }
        for (i, d) in Dof::ALL.iter().enumerate() {
            pos(&format!("range[{i}] ({d})"), f64::from(self.range[i]))?;
            if !self.gains[i].is_finite() {
                return Err(format!("`gains[{i}]` ({d}) must be finite"));
            }
        }
        if !(0.0..=1.0).contains(&self.min_cosine) {
            return Err(format!(
                "`min_cosine` must be in 0..=1, got {}",
                self.min_cosine
            ));
        }
        if !(0.0..2.0).contains(&self.instant_margin) {
            return Err(format!(
                "`instant_margin` must be in 0..2, got {}",
                self.instant_margin
            ));
        }
        if !(0.0..=1.0).contains(&self.hysteresis) {
            return Err(format!(
                "`hysteresis` must be in 0..=1, got {}",
                self.hysteresis
            ));
        }
        if !(self.instant_rate.is_finite() && self.instant_rate >= 1.0) {
            return Err(format!(
                "`instant_rate` must be at least 1, got {}",
                self.instant_rate
            ));
        }
        if !(0.0..1.0).contains(&self.release_fraction) {
            return Err(format!(
                "`release_fraction` must be in 0..1, got {}",
                self.release_fraction
            ));
        }
        if !(0.0..2.0).contains(&self.margin) {
            return Err(format!("`margin` must be in 0..2, got {}", self.margin));
        }
        if self.confirm_cycles > 20 {
            return Err(format!(
                "`confirm_cycles` must be at most 20, got {}",
                self.confirm_cycles
            ));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_validate_and_round_trip() {
        let c = HandymanConfig::default();
        c.validate().unwrap();
        let back = HandymanConfig::from_toml(&c.to_toml(), Path::new("x.toml")).unwrap();
        assert_eq!(back, c);
    }

    #[test]
    fn partial_file_takes_defaults() {
        let c =
            HandymanConfig::from_toml("cycle_s = 0.02\nrecognizer = \"paper\"\n", Path::new("a"))
                .unwrap();
        assert_eq!(c.cycle_s, 0.02);
        assert_eq!(c.recognizer, RecognizerKind::Paper);
        assert_eq!(c.margin, HandymanConfig::default().margin);
    }

    #[test]
    fn bad_values_name_the_field() {
        let e = HandymanConfig::from_toml("cycle_s = -1.0", Path::new("c.toml")).unwrap_err();
        assert!(
            e.to_string().contains("cycle_s") && e.to_string().contains("c.toml"),
            "{e}"
        );
        let e = HandymanConfig::from_toml("nonsense = 1", Path::new("c.toml")).unwrap_err();
        assert!(e.to_string().contains("nonsense"), "{e}");
        let e = HandymanConfig::from_toml("gains = [1.0]", Path::new("c.toml")).unwrap_err();
        assert!(e.to_string().contains("gains"), "{e}");
    }
}
