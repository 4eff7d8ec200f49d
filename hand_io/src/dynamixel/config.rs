//! The joint ↔ servo map of a Dynamixel hand, in TOML.
//!
//! ```toml
//! baud = 1000000          # bus baud rate (default 1 000 000)
//! timeout_ms = 50         # a cycle without an answer counts as a lost bus (default 50)
//!
//! [[joint]]
//! name = "index_mcp"      # the hand model's joint, in command order
//! id = 1                  # servo id (0..=252)
//! zero = 2048             # ticks at 0 rad (default 2048)
//! ticks_per_rad = 651.9   # default 4096 / 2π (X series)
//! sign = 1                # +1 or −1: servo direction vs the joint's (default +1)
//! lower = -0.3            # joint limits, rad
//! upper = 1.6
//! current_limit = 300     # Goal Current, raw units (X series: 2.69 mA each); 1..=2047
//! max_effort = 0.5        # N·m, reported to the adapter (default 0.5)
//! max_velocity = 6.0      # rad/s (default 6)
//! ```

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

use serde::Deserialize;
use tasklib::effector::JointInfo;

use crate::error::{Error, Result};

/// The largest joint ↔ servo map read (bytes): 1 MiB; a map of a few dozen joints is a few KiB.
pub const MAX_MAP_BYTES: u64 = 1 << 20;

/// Ticks per radian of a 4096-tick-per-turn servo.
pub const X_SERIES_TICKS_PER_RAD: f64 = 4096.0 / std::f64::consts::TAU;

fn default_baud() -> u32 {
    1_000_000
}
fn default_timeout() -> u64 {
    50
}
fn default_zero() -> i32 {
    2048
}
fn default_tpr() -> f64 {
    X_SERIES_TICKS_PER_RAD
}
fn default_sign() -> i8 {
    1
}
fn default_effort() -> f32 {
    0.5
}
fn default_velocity() -> f32 {
    6.0
}

/// One joint driven by one servo.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ServoJoint {
    /// The hand model's joint name.
    pub name: String,
    /// Servo id.
    pub id: u8,
    /// Ticks at 0 rad.
    #[serde(default = "default_zero")]
    pub zero: i32,
    /// Ticks per radian.
    #[serde(default = "default_tpr")]
    pub ticks_per_rad: f64,
    /// +1 or −1.
    #[serde(default = "default_sign")]
    pub sign: i8,
    /// Lower limit (rad).
    pub lower: f32,
    /// Upper limit (rad).
    pub upper: f32,
    /// Goal Current in raw units.
    pub current_limit: u16,
    /// Largest torque (N·m).
    #[serde(default = "default_effort")]
    pub max_effort: f32,
    /// Largest speed (rad/s).
    #[serde(default = "default_velocity")]
    pub max_velocity: f32,
}

impl ServoJoint {
    /// Ticks for `rad` (rounded; not clamped).
    pub fn ticks(&self, rad: f32) -> i64 {
        (f64::from(self.zero) + f64::from(self.sign) * f64::from(rad) * self.ticks_per_rad).round()
            as i64
    }

    /// Radians for `ticks`.
    pub fn rad(&self, ticks: i32) -> f32 {
        ((f64::from(ticks) - f64::from(self.zero)) / self.ticks_per_rad * f64::from(self.sign))
            as f32
    }

    /// The tick range the limits allow (low, high).
    pub fn tick_range(&self) -> (i64, i64) {
        let (a, b) = (self.ticks(self.lower), self.ticks(self.upper));
        (a.min(b), a.max(b))
    }

    /// The joint as the adapter sees it.
    pub fn info(&self) -> JointInfo {
        JointInfo {
            name: self.name.clone(),
            lower: self.lower,
            upper: self.upper,
            max_effort: self.max_effort,
            max_velocity: self.max_velocity,
        }
    }
}

/// The whole map.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DynamixelConfig {
    /// Baud rate.
    #[serde(default = "default_baud")]
    pub baud: u32,
    /// Silence (ms) after which the bus counts as lost.
    #[serde(default = "default_timeout")]
    pub timeout_ms: u64,
    /// The joints in command order.
    #[serde(rename = "joint")]
    pub joints: Vec<ServoJoint>,
}

impl DynamixelConfig {
    /// Parses and checks `text` (from `path`, for messages).
    pub fn parse(text: &str, path: &Path) -> Result<Self> {
        let err = |message: String| Error::Config {
            path: PathBuf::from(path),
            message,
        };
        let c: Self = toml::from_str(text).map_err(|e| err(e.to_string()))?;
        if c.joints.is_empty() {
            return Err(err("no [[joint]] entries".into()));
        }
        if c.baud == 0 {
            return Err(err("baud: must be > 0".into()));
        }
        let mut ids = BTreeSet::new();
        for (i, j) in c.joints.iter().enumerate() {
            let at =
                |field: &str, why: &str| err(format!("joint[{i}] ({}): {field}: {why}", j.name));
            if j.id > 252 {
                return Err(at("id", "must be 0..=252 (253.. are reserved)"));
            }
            if !ids.insert(j.id) {
                return Err(at("id", "used twice"));
            }
            if j.sign != 1 && j.sign != -1 {
                return Err(at("sign", "must be 1 or -1"));
            }
            if !(j.ticks_per_rad.is_finite() && j.ticks_per_rad > 0.0) {
                return Err(at("ticks_per_rad", "must be finite and > 0"));
            }
            if !(j.lower.is_finite() && j.upper.is_finite() && j.lower < j.upper) {
                return Err(at("lower/upper", "must be finite with lower < upper"));
            }
            let (lo, hi) = j.tick_range();
            if lo < 0 || hi > i64::from(i32::MAX) {
                return Err(at("lower/upper", "map outside the servo's tick range"));
            }
            if j.current_limit == 0 || j.current_limit > 2047 {
                return Err(at("current_limit", "must be 1..=2047"));
            }
            if !(j.max_effort.is_finite() && j.max_effort >= 0.0) {
                return Err(at("max_effort", "must be finite and >= 0"));
            }
            if !(j.max_velocity.is_finite() && j.max_velocity >= 0.0) {
                return Err(at("max_velocity", "must be finite and >= 0"));
            }
        }
        Ok(c)
    }

    /// Reads and checks the map at `path` (at most [`MAX_MAP_BYTES`] of it).
    pub fn load(path: &Path) -> Result<Self> {
        let bytes = tasklib::file::read_bounded(path, MAX_MAP_BYTES).map_err(|e| match e {
            tasklib::file::BoundedReadError::Io(source) => Error::Io {
                what: format!("reading {}", path.display()),
                source,
            },
            tasklib::file::BoundedReadError::TooLarge => Error::FileTooLarge {
                path: path.to_path_buf(),
                what: "joint ↔ servo map",
                limit: tasklib::file::human_bytes(MAX_MAP_BYTES),
            },
        })?;
        let text = String::from_utf8(bytes).map_err(|e| Error::Config {
            path: path.to_path_buf(),
            message: format!(
                "not UTF-8 text (byte {} is not part of a character)",
                e.utf8_error().valid_up_to() + 1
            ),
        })?;
        Self::parse(&text, path)
    }

    /// The joints as the adapter sees them.
    pub fn infos(&self) -> Vec<JointInfo> {
        self.joints.iter().map(ServoJoint::info).collect()
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::*;

    #[test]
    fn a_map_that_is_no_map_is_refused_unread() {
        let e = DynamixelConfig::load(Path::new("/dev/zero"))
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("/dev/zero") && e.contains("larger than 1 MiB"),
            "{e}"
        );
    }

    const MAP: &str = r#"
        [[joint]]
        name = "a"
        id = 1
        lower = -0.5
        upper = 1.5
        current_limit = 300
        [[joint]]
        name = "b"
        id = 2
        sign = -1
        zero = 1000
        lower = 0.0
        upper = 1.0
        current_limit = 100
    "#;

    #[test]
    fn parses_and_converts() {
        let c = DynamixelConfig::parse(MAP, Path::new("m.toml")).unwrap();
        assert_eq!(c.baud, 1_000_000);
        let b = &c.joints[1];
        assert_eq!(b.ticks(0.0), 1000);
        assert_eq!(b.ticks(1.0), 1000 - 652);
        assert!((b.rad(348) - 1.0).abs() < 2e-3);
        assert_eq!(b.tick_range(), (348, 1000));
    }

    #[test]
    fn errors_name_the_field() {
        let bad = MAP.replace("id = 2", "id = 1");
        let e = DynamixelConfig::parse(&bad, Path::new("m.toml"))
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("m.toml") && e.contains("joint[1]") && e.contains("id"),
            "{e}"
        );
        let bad = MAP.replace("current_limit = 100", "current_limit = 0");
        let e = DynamixelConfig::parse(&bad, Path::new("m.toml"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("current_limit"), "{e}");
        let bad = MAP.replace("upper = 1.0", "upper = -1.0");
        let e = DynamixelConfig::parse(&bad, Path::new("m.toml"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("lower/upper"), "{e}");
        let e = DynamixelConfig::parse("[[joint]]\nname = 1", Path::new("m.toml"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("name"), "{e}");
    }
}
