//! Configuration of the CyberGlove driver and its option string.

use std::path::{Path, PathBuf};
use std::time::Duration;

use handyman::glove::calibration::Calibration;

use crate::error::{Error, Result};
use crate::protocol::{RecordFormat, SensorCount};

/// How records are requested.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum GloveMode {
    /// Send `G` once per sample period and read one record each time.
    Poll,
    /// Send `S` once; the glove streams at its sample period (stopped with 0x03).
    #[default]
    Stream,
}

/// Everything the driver needs to talk to one glove.
#[derive(Debug, Clone, PartialEq)]
pub struct CyberGloveConfig {
    /// Serial device (`/dev/ttyUSB0`, or a symlink the driver reopens after an unplug).
    pub path: PathBuf,
    /// Sensors the glove has (18 or 22).
    pub sensors: SensorCount,
    /// Poll or stream.
    pub mode: GloveMode,
    /// Ask for the 5-byte timestamp in every record (`D 1`).
    pub timestamp: bool,
    /// Ask for the status byte in every record (`U 1`).
    pub status_byte: bool,
    /// Sample period (s): sent as `t W1 W2` and used as the poll interval.
    pub period_s: f64,
    /// Raw bytes → radians.
    pub calibration: Calibration,
    /// How long to wait for the reply to a configuration command or a polled record.
    pub reply_timeout: Duration,
    /// No byte from the glove for this long while it should be sending: it counts as gone
    /// and the port is reopened.
    pub silence_timeout: Duration,
    /// First wait before re-opening a lost port; doubles per failed attempt …
    pub backoff_min: Duration,
    /// … up to this.
    pub backoff_max: Duration,
}

impl CyberGloveConfig {
    /// Defaults for `path`: 22 sensors, stream mode, no timestamp or status byte, 10 ms period,
    /// [`Calibration::nominal_raw`], 100 ms reply timeout, 1 s silence timeout, backoff
    /// 100 ms … 2 s.
    pub fn new(path: impl Into<PathBuf>) -> Self {
        Self {
            path: path.into(),
            sensors: SensorCount::TwentyTwo,
            mode: GloveMode::Stream,
            timestamp: false,
            status_byte: false,
            period_s: 0.010,
            calibration: Calibration::nominal_raw(),
            reply_timeout: Duration::from_millis(100),
            silence_timeout: Duration::from_secs(1),
            backoff_min: Duration::from_millis(100),
            backoff_max: Duration::from_secs(2),
        }
    }

    /// Parses `PATH[,option…]` as given to `--input cyberglove:…`. Options: `sensors=18|22`,
    /// `mode=poll|stream`, `timestamp`, `status`, `period=SECONDS`, `cal=FILE` (a `.cal`
    /// two-point or `.toml` gain/offset calibration, see [`Calibration::load`]).
    /// Example: `/dev/ttyUSB0,sensors=18,mode=poll,cal=glove.cal`.
    pub fn parse(spec: &str) -> Result<Self> {
        let mut parts = spec.split(',');
        let path = parts.next().unwrap_or("").trim();
        if path.is_empty() {
            return Err(Error::invalid(
                "path",
                format!("`{spec}` names no serial device (expected PATH[,option…])"),
            ));
        }
        let mut cfg = Self::new(path);
        for opt in parts.map(str::trim).filter(|o| !o.is_empty()) {
            let (key, value) = opt.split_once('=').unwrap_or((opt, ""));
            match key {
                "sensors" => {
                    let n = value.parse::<usize>().map_err(|_| {
                        Error::invalid("sensors", format!("`{value}` is not 18 or 22"))
                    })?;
                    cfg.sensors = SensorCount::from_count(n)?;
                }
                "mode" => {
                    cfg.mode = match value {
                        "poll" => GloveMode::Poll,
                        "stream" => GloveMode::Stream,
                        _ => {
                            return Err(Error::invalid(
                                "mode",
                                format!("`{value}`: expected `poll` or `stream`"),
                            ));
                        }
                    }
                }
                "timestamp" => cfg.timestamp = true,
                "status" => cfg.status_byte = true,
                "period" => {
                    cfg.period_s = value
                        .parse::<f64>()
                        .ok()
                        .filter(|p| p.is_finite() && (0.001..=10.0).contains(p))
                        .ok_or_else(|| {
                            Error::invalid(
                                "period",
                                format!("`{value}`: expected seconds in 0.001..=10"),
                            )
                        })?;
                }
                "cal" => cfg.calibration = Calibration::load(Path::new(value))?,
                _ => {
                    return Err(Error::invalid(
                        "option",
                        format!(
                            "unknown option `{key}` (known: sensors, mode, timestamp, status, \
                             period, cal)"
                        ),
                    ));
                }
            }
        }
        Ok(cfg)
    }

    /// The record layout this configuration asks the glove for.
    pub fn record_format(&self) -> RecordFormat {
        RecordFormat {
            sensors: self.sensors,
            timestamp: self.timestamp,
            status: self.status_byte,
        }
    }

    /// Checks the durations and the period; names the bad field.
    pub fn validate(&self) -> Result<()> {
        if !(self.period_s.is_finite() && (0.001..=10.0).contains(&self.period_s)) {
            return Err(Error::invalid(
                "period_s",
                format!("{} s is outside 0.001..=10", self.period_s),
            ));
        }
        for (field, d) in [
            ("reply_timeout", self.reply_timeout),
            ("silence_timeout", self.silence_timeout),
            ("backoff_min", self.backoff_min),
        ] {
            if d.is_zero() {
                return Err(Error::invalid(field, "must be longer than 0"));
            }
        }
        if self.backoff_max < self.backoff_min {
            return Err(Error::invalid(
                "backoff_max",
                format!(
                    "{} ms is shorter than backoff_min {} ms",
                    self.backoff_max.as_millis(),
                    self.backoff_min.as_millis()
                ),
            ));
        }
        Ok(())
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::*;

    #[test]
    fn option_string() {
        let c =
            CyberGloveConfig::parse("/dev/ttyUSB1,sensors=18,mode=poll,timestamp,status").unwrap();
        assert_eq!(c.path, PathBuf::from("/dev/ttyUSB1"));
        assert_eq!(c.sensors, SensorCount::Eighteen);
        assert_eq!(c.mode, GloveMode::Poll);
        assert!(c.timestamp && c.status_byte);
        assert_eq!(c.record_format().record_len(), 1 + 18 + 5 + 1 + 1);
        let c = CyberGloveConfig::parse("/dev/x,period=0.04").unwrap();
        assert_eq!(c.period_s, 0.04);
        for (spec, field) in [
            ("", "`path`"),
            ("/dev/x,sensors=20", "`sensors`"),
            ("/dev/x,sensors=abc", "`sensors`"),
            ("/dev/x,mode=fast", "`mode`"),
            ("/dev/x,period=0", "`period`"),
            ("/dev/x,colour=red", "`option`"),
        ] {
            let e = CyberGloveConfig::parse(spec).unwrap_err().to_string();
            assert!(e.contains(field), "{spec}: {e}");
        }
        let e = CyberGloveConfig::parse("/dev/x,cal=/nonexistent.cal").unwrap_err();
        assert!(e.to_string().contains("/nonexistent.cal"), "{e}");
        // A bad calibration file is refused with its line and field.
        let dir = tempfile::tempdir().unwrap();
        let bad = dir.path().join("bad.cal");
        let mut text = "0:100 -1:200\n".repeat(22);
        text = text.replacen("0:100 -1:200", "0:100 -1:abc", 1);
        std::fs::write(&bad, text).unwrap();
        let e = CyberGloveConfig::parse(&format!("/dev/x,cal={}", bad.display()))
            .unwrap_err()
            .to_string();
        assert!(e.contains("bad.cal:1:4") && e.contains("raw value"), "{e}");
    }

    #[test]
    fn validation_names_fields() {
        let mut c = CyberGloveConfig::new("/dev/x");
        assert!(c.validate().is_ok());
        c.backoff_max = Duration::from_millis(1);
        assert!(
            c.validate()
                .unwrap_err()
                .to_string()
                .contains("backoff_max")
        );
        c = CyberGloveConfig::new("/dev/x");
        c.reply_timeout = Duration::ZERO;
        assert!(
            c.validate()
                .unwrap_err()
                .to_string()
                .contains("reply_timeout")
        );
    }
}
