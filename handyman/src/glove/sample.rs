//! Glove samples in the CyberGlove 22-sensor order and the paper's sensors a–j.

use serde::{Deserialize, Serialize};

/// Number of channels of a 22-sensor CyberGlove.
pub const SENSORS: usize = 22;

/// The 22 CyberGlove sensors, in the glove's own order.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[allow(missing_docs)]
pub enum Sensor {
    ThumbRotate = 0,
    ThumbMcp,
    ThumbIp,
    ThumbIndexAbd,
    IndexMcp,
    IndexPip,
    IndexDip,
    MiddleMcp,
    MiddlePip,
    MiddleDip,
    MiddleIndexAbd,
    RingMcp,
    RingPip,
    RingDip,
    RingMiddleAbd,
    PinkieMcp,
    PinkiePip,
    PinkieDip,
    PinkieRingAbd,
    PalmArch,
    WristPitch,
    WristYaw,
}

impl Sensor {
    /// All sensors in glove order.
    pub const ALL: [Sensor; SENSORS] = [
        Sensor::ThumbRotate,
        Sensor::ThumbMcp,
        Sensor::ThumbIp,
        Sensor::ThumbIndexAbd,
        Sensor::IndexMcp,
        Sensor::IndexPip,
        Sensor::IndexDip,
        Sensor::MiddleMcp,
        Sensor::MiddlePip,
        Sensor::MiddleDip,
        Sensor::MiddleIndexAbd,
        Sensor::RingMcp,
        Sensor::RingPip,
        Sensor::RingDip,
        Sensor::RingMiddleAbd,
        Sensor::PinkieMcp,
        Sensor::PinkiePip,
        Sensor::PinkieDip,
        Sensor::PinkieRingAbd,
        Sensor::PalmArch,
        Sensor::WristPitch,
        Sensor::WristYaw,
    ];

    /// Column names used in CSV files, in glove order.
    pub const NAMES: [&'static str; SENSORS] = [
        "thumb_rotate",
        "thumb_mcp",
        "thumb_ip",
        "thumb_index_abd",
        "index_mcp",
        "index_pip",
        "index_dip",
        "middle_mcp",
        "middle_pip",
        "middle_dip",
        "middle_index_abd",
        "ring_mcp",
        "ring_pip",
        "ring_dip",
        "ring_middle_abd",
        "pinkie_mcp",
        "pinkie_pip",
        "pinkie_dip",
        "pinkie_ring_abd",
        "palm_arch",
        "wrist_pitch",
        "wrist_yaw",
    ];

    /// The four DIP sensors an 18-sensor glove lacks.
    pub const DIP: [Sensor; 4] = [
        Sensor::IndexDip,
        Sensor::MiddleDip,
        Sensor::RingDip,
        Sensor::PinkieDip,
    ];

    /// Index in the 22-channel order.
    pub const fn index(self) -> usize {
        self as usize
    }

    /// CSV column name.
    pub const fn name(self) -> &'static str {
        Self::NAMES[self as usize]
    }

    /// Sensors of an 18-sensor glove, in the order it sends them (the 22 order without DIPs).
    pub fn eighteen() -> impl Iterator<Item = Sensor> {
        Sensor::ALL.into_iter().filter(|s| !Sensor::DIP.contains(s))
    }
}

/// The ten sensors HandyMan uses (paper Fig. 9, a–j).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum PaperSensor {
    /// a: thumb rotation.
    A,
    /// b: thumb metacarpophalangeal.
    B,
    /// c: thumb interphalangeal.
    C,
    /// d: index metacarpophalangeal.
    D,
    /// e: index proximal interphalangeal.
    E,
    /// f: middle metacarpophalangeal.
    F,
    /// g: middle proximal interphalangeal.
    G,
    /// h: thumb–index abduction.
    H,
    /// i: wrist flexion.
    I,
    /// j: wrist abduction.
    J,
}

impl PaperSensor {
    /// a–j in order.
    pub const ALL: [PaperSensor; 10] = [
        PaperSensor::A,
        PaperSensor::B,
        PaperSensor::C,
        PaperSensor::D,
        PaperSensor::E,
        PaperSensor::F,
        PaperSensor::G,
        PaperSensor::H,
        PaperSensor::I,
        PaperSensor::J,
    ];

    /// The glove sensor behind this paper sensor.
    pub const fn sensor(self) -> Sensor {
        match self {
            PaperSensor::A => Sensor::ThumbRotate,
            PaperSensor::B => Sensor::ThumbMcp,
            PaperSensor::C => Sensor::ThumbIp,
            PaperSensor::D => Sensor::IndexMcp,
            PaperSensor::E => Sensor::IndexPip,
            PaperSensor::F => Sensor::MiddleMcp,
            PaperSensor::G => Sensor::MiddlePip,
            PaperSensor::H => Sensor::ThumbIndexAbd,
            PaperSensor::I => Sensor::WristPitch,
            PaperSensor::J => Sensor::WristYaw,
        }
    }

    /// Lower-case letter `a`–`j`.
    pub const fn letter(self) -> char {
        (b'a' + self as u8) as char
    }

    /// Index 0..10.
    pub const fn index(self) -> usize {
        self as usize
    }
}

/// One glove frame: time and 22 calibrated joint angles.
///
/// Convention: radians, 0 ≈ flat open hand, flexion positive, spreading (abduction) positive,
/// wrist flexion positive. Uncalibrated sources may deliver raw values instead; rate-based
/// recognition still works on them.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct GloveSample {
    /// Time in seconds (monotonic within a trace).
    pub t: f64,
    /// Sensor values in glove order.
    pub values: [f32; SENSORS],
}

impl GloveSample {
    /// A sample with every sensor at `value`.
    pub const fn uniform(t: f64, value: f32) -> Self {
        Self {
            t,
            values: [value; SENSORS],
        }
    }

    /// Value of a glove sensor.
    pub const fn get(&self, s: Sensor) -> f32 {
        self.values[s as usize]
    }

    /// Sets a glove sensor.
    pub fn set(&mut self, s: Sensor, v: f32) {
        self.values[s as usize] = v;
    }

    /// Value of a paper sensor (a–j).
    pub const fn paper(&self, s: PaperSensor) -> f32 {
        self.values[s.sensor() as usize]
    }

    /// The ten paper sensors a–j.
    pub fn paper_values(&self) -> [f32; 10] {
        PaperSensor::ALL.map(|p| self.paper(p))
    }

    /// Builds a 22-channel sample from an 18-sensor glove's values (no DIP sensors). The DIP
    /// channels are estimated as 2/3 of the PIP angle, the usual human coupling.
    pub fn from_eighteen(t: f64, v: &[f32; 18]) -> Self {
        let mut s = Self::uniform(t, 0.0);
        for (sensor, value) in Sensor::eighteen().zip(v.iter()) {
            s.values[sensor as usize] = *value;
        }
        s.set(Sensor::IndexDip, s.get(Sensor::IndexPip) * (2.0 / 3.0));
        s.set(Sensor::MiddleDip, s.get(Sensor::MiddlePip) * (2.0 / 3.0));
        s.set(Sensor::RingDip, s.get(Sensor::RingPip) * (2.0 / 3.0));
        s.set(Sensor::PinkieDip, s.get(Sensor::PinkiePip) * (2.0 / 3.0));
        s
    }

    /// Whether every value is finite.
    pub fn is_finite(&self) -> bool {
        self.t.is_finite() && self.values.iter().all(|v| v.is_finite())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_sensors_map_as_design_says() {
        let idx: Vec<usize> = PaperSensor::ALL
            .iter()
            .map(|p| p.sensor().index())
            .collect();
        assert_eq!(idx, vec![0, 1, 2, 4, 5, 7, 8, 3, 20, 21]);
        assert_eq!(PaperSensor::J.letter(), 'j');
    }

    #[test]
    fn eighteen_sensor_glove_maps_in() {
        let v: [f32; 18] = std::array::from_fn(|i| i as f32);
        let s = GloveSample::from_eighteen(0.5, &v);
        assert_eq!(s.get(Sensor::IndexMcp), 4.0);
        assert_eq!(s.get(Sensor::IndexPip), 5.0);
        assert_eq!(s.get(Sensor::MiddleMcp), 6.0);
        assert_eq!(s.get(Sensor::WristYaw), 17.0);
        assert!((s.get(Sensor::IndexDip) - 5.0 * 2.0 / 3.0).abs() < 1e-6);
        assert_eq!(Sensor::eighteen().count(), 18);
    }
}
