//! Per-sensor linear calibration of raw CyberGlove bytes: `radians = gain · raw + offset`, in
//! the 22-sensor order and the canonical convention of [`GloveSample`].
//!
//! # Files
//!
//! [`Calibration::load`] reads either format: `.cal` files are two-point files, `.toml` files
//! gain/offset files; any other extension is decided by content (a first non-comment line with
//! `=` or `[` is TOML, otherwise two-point).
//!
//! **TOML** (our own, canonical convention, 22-sensor order):
//! ```toml
//! gain = [0.01, 0.01, …]      # 22 numbers, rad per raw count
//! offset = [-0.64, -0.64, …]  # 22 numbers, rad
//! ```
//!
//! **Two-point `.cal`** (`../shared/glove/asr_GloveCalibrationRight.cal`): 22 lines
//! `rad1:raw1 rad2:raw2`, each two calibration points of one sensor. It is the format of the
//! ASR CyberGlove driver (github.com/asr-ros/asr_cyberglove_lib, which ships the very same file as
//! `cfg/GloveCalibrationRight.cal`). There, `src/gloveServer_impl.cc` (`loadCalibFile`) reads
//! the lines with `fscanf("%lf:%lf %lf:%lf")` into per-line fulcrum arrays, and `getRadian(i,
//! v)` interpolates line `i` linearly — but line `i` is applied to `v_perm[i]`, the raw
//! glove values **permuted "according to the inventor model"** by
//! `GLOVERAW_MAP2_GLOVEINVENTOR_DEFAULT` in `include/gloveConstants.h`
//! (`v_perm[i] = raw[MAP[i]]`, `JOINT_NAME` gives the names). So the file's line order is the
//! driver's hand-model order, not the glove's:
//!
//! | line | ASR joint | glove sensor | | line | ASR joint | glove sensor |
//! |---|---|---|---|---|---|---|
//! | 1 | wrist left/right | 21 wrist yaw | | 12 | palm (ignored) | 19 palm arch |
//! | 2 | wrist up/down | 20 wrist pitch | | 13 | middle middle | 8 middle PIP |
//! | 3 | thumb abduction | 3 thumb–index abd | | 14 | middle top | 9 middle DIP |
//! | 4 | thumb root | 0 thumb rotate | | 15 | ring root | 11 ring MCP |
//! | 5 | thumb middle | 1 thumb MCP | | 16 | ring abduction | 14 ring–middle abd |
//! | 6 | thumb top | 2 thumb IP | | 17 | ring middle | 12 ring PIP |
//! | 7 | index root | 4 index MCP | | 18 | ring top | 13 ring DIP |
//! | 8 | index abduction | 10 middle–index abd | | 19 | pinky root | 15 pinkie MCP |
//! | 9 | index middle | 5 index PIP | | 20 | pinky abduction | 18 pinkie–ring abd |
//! | 10 | index top | 6 index DIP | | 21 | pinky middle | 16 pinkie PIP |
//! | 11 | middle root | 7 middle MCP | | 22 | pinky top | 17 pinkie DIP |
//!
//! The file's values confirm it: with this order every MCP line reads 0 → −1.5 rad, every PIP
//! 0 → −1.7, every DIP 0 → −1.3, the wrist lines span ±0.4 and ±0.8 rad, the ignored palm line
//! 0 → 0; in the glove's order they would give, e.g., a palm arch and a wrist pitch of −1.7 rad.
//!
//! **Signs.** The driver's `RADSIGN` table is all `1` and not effectively used, so the file's
//! angles are that driver's hand-model angles as they are: flexion negative (flat 0, flexed
//! −1.5), and abduction about one axis per the model, the pair sensor belonging to the radial
//! finger for the index ("index abduction" = middle–index sensor) and to the ulnar finger for
//! ring and pinkie. The raw slopes show the sign: the middle–index line falls with raw while
//! ring–middle and pinkie–ring rise (physically identical sensors), and the rising ones span
//! the anatomically plausible spreading ranges 0…0.27 and −0.2…0.5 rad, so raw grows with
//! spreading and those two are already spread-positive; the thumb abduction (−0.2 → −0.5 for
//! raw 79 → 216, raw growing with thumb abduction as in other CyberGlove calibrations) is
//! spread-negative. Conversion to canonical therefore negates the file's angles for every
//! sensor except ring–middle abduction, pinkie–ring abduction and palm arch
//! ([`ASR_TO_CANONICAL`]). Only the finger and thumb flexion signs are unambiguous; the
//! abduction signs are inferred as above, and the wrist signs (pitch negative = flexion, yaw
//! negative = radial) are assumed to follow the same hand model as the VirtualHand SDK (see
//! [`crate::glove::virtualhand`]) — no documentation states them.
//!
//! Raw values of calibration points must lie in 1..=254 (a glove never sends 0), the two raw
//! values of a line must differ, and every problem is an [`Error::Format`] naming the line and
//! the field (1 `rad1`, 2 `raw1`, 3 `rad2`, 4 `raw2`). Blank lines and `#` comments are skipped.

use std::path::Path;

use serde::Deserialize;

use crate::error::{Error, Result};
use crate::file::{MAX_CONFIG_BYTES, read_text};
use crate::glove::format_error;
use crate::glove::sample::{GloveSample, SENSORS, Sensor};

/// Glove sensor calibrated by each line of an ASR two-point `.cal` file (see module doc).
#[rustfmt::skip]
pub const ASR_LINE_ORDER: [Sensor; SENSORS] = [
    Sensor::WristYaw, Sensor::WristPitch,
    Sensor::ThumbIndexAbd, Sensor::ThumbRotate, Sensor::ThumbMcp, Sensor::ThumbIp,
    Sensor::IndexMcp, Sensor::MiddleIndexAbd, Sensor::IndexPip, Sensor::IndexDip,
    Sensor::MiddleMcp, Sensor::PalmArch, Sensor::MiddlePip, Sensor::MiddleDip,
    Sensor::RingMcp, Sensor::RingMiddleAbd, Sensor::RingPip, Sensor::RingDip,
    Sensor::PinkieMcp, Sensor::PinkieRingAbd, Sensor::PinkiePip, Sensor::PinkieDip,
];

/// Factor from the ASR driver's angle convention to canonical, per glove sensor (22 order).
pub const ASR_TO_CANONICAL: [f32; SENSORS] = {
    let mut s = [-1.0f32; SENSORS];
    s[Sensor::RingMiddleAbd as usize] = 1.0;
    s[Sensor::PinkieRingAbd as usize] = 1.0;
    s[Sensor::PalmArch as usize] = 1.0;
    s
};

/// Linear per-sensor calibration: `radians = gain · raw + offset` (22-sensor order, canonical).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Calibration {
    /// Radians per raw count.
    pub gain: [f32; SENSORS],
    /// Radians at raw 0.
    pub offset: [f32; SENSORS],
}

/// The TOML form of a calibration.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct TomlCalibration {
    gain: Vec<f64>,
    offset: Vec<f64>,
}

impl Calibration {
    /// Passes values through unchanged (gain 1, offset 0).
    pub fn identity() -> Self {
        Self {
            gain: [1.0; SENSORS],
            offset: [0.0; SENSORS],
        }
    }

    /// A generic mapping of raw bytes to plausible radians for gloves without a calibration
    /// file. It assumes raw grows with flexion (as in the ASR and Shadow Robot calibrations of
    /// real CyberGloves) and with spreading (as the ASR file implies, see the module doc);
    /// gloves and hands differ, so expect errors of a few tenths of a radian — enough for
    /// rate-based recognition.
    ///
    /// | sensors | raw at 0 rad | gain (rad/count) | raw 1 … 254 |
    /// |---|---|---|---|
    /// | thumb MCP/IP, finger MCP/PIP/DIP | 64 | 0.010 | −0.63 … 1.90 |
    /// | thumb rotate | 64 | 0.008 | −0.50 … 1.52 |
    /// | thumb–index, finger–finger abduction, palm arch | 64 | 0.004 | −0.25 … 0.76 |
    /// | wrist pitch | 128 | 0.010 | −1.27 … 1.26 |
    /// | wrist yaw | 128 | 0.005 | −0.64 … 0.63 |
    pub fn nominal_raw() -> Self {
        let mut gain = [0.010f32; SENSORS];
        let mut zero = [64.0f32; SENSORS];
        gain[Sensor::ThumbRotate as usize] = 0.008;
        for s in [
            Sensor::ThumbIndexAbd,
            Sensor::MiddleIndexAbd,
            Sensor::RingMiddleAbd,
            Sensor::PinkieRingAbd,
            Sensor::PalmArch,
        ] {
            gain[s as usize] = 0.004;
        }
        zero[Sensor::WristPitch as usize] = 128.0;
        zero[Sensor::WristYaw as usize] = 128.0;
        gain[Sensor::WristYaw as usize] = 0.005;
        let offset = std::array::from_fn(|i| -gain[i] * zero[i]);
        Self { gain, offset }
    }

    /// Reads an ASR two-point `.cal` file (see the module doc; at most
    /// [`MAX_CONFIG_BYTES`]).
    pub fn from_two_point_file(path: &Path) -> Result<Self> {
        Self::parse_two_point(&read_text(path, MAX_CONFIG_BYTES)?, path)
    }

    /// Parses two-point text (`rad1:raw1 rad2:raw2` per line, ASR line order and angle
    /// convention) into a canonical calibration; `origin` names the file in errors.
    pub fn parse_two_point(text: &str, origin: &Path) -> Result<Self> {
        let mut cal = Self::identity();
        let mut count = 0;
        let mut last_line = 0;
        for (i, raw_line) in crate::glove::strip_bom(text).split('\n').enumerate() {
            let line_no = i + 1;
            last_line = line_no;
            let line = raw_line.trim();
            if line.is_empty() || line.starts_with('#') {
                continue;
            }
            if count == SENSORS {
                return Err(format_error(
                    origin,
                    line_no,
                    0,
                    format!("more than {SENSORS} calibration lines"),
                ));
            }
            let [(rad1, raw1), (rad2, raw2)] = parse_two_point_line(line, line_no, origin)?;
            let sensor = ASR_LINE_ORDER[count];
            let slope = (rad2 - rad1) / (raw2 - raw1);
            let sign = f64::from(ASR_TO_CANONICAL[sensor as usize]);
            cal.gain[sensor as usize] = (sign * slope) as f32;
            cal.offset[sensor as usize] = (sign * (rad1 - slope * raw1)) as f32 + 0.0;
            count += 1;
        }
        if count < SENSORS {
            return Err(format_error(
                origin,
                last_line,
                0,
                format!(
                    "only {count} calibration line(s), expected {SENSORS} (`rad1:raw1 rad2:raw2`)"
                ),
            ));
        }
        Ok(cal)
    }

    /// Loads a calibration file: two-point (`.cal`) or TOML gain/offset (`.toml`); other
    /// extensions are decided by content (see the module doc). At most [`MAX_CONFIG_BYTES`]
    /// are read.
    pub fn load(path: &Path) -> Result<Self> {
        let text = read_text(path, MAX_CONFIG_BYTES)?;
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase);
        let is_toml = match ext.as_deref() {
            Some("toml") => true,
            Some("cal") => false,
            _ => text
                .lines()
                .map(str::trim)
                .find(|l| !l.is_empty() && !l.starts_with('#'))
                .is_some_and(|l| l.contains('=') || l.starts_with('[')),
        };
        if is_toml {
            Self::parse_toml(&text, path)
        } else {
            Self::parse_two_point(&text, path)
        }
    }

    /// Parses the TOML gain/offset form; `origin` names the file in errors.
    pub fn parse_toml(text: &str, origin: &Path) -> Result<Self> {
        let config = |message: String| Error::Config {
            path: origin.to_path_buf(),
            message,
        };
        let t: TomlCalibration = toml::from_str(text).map_err(|e| config(e.to_string()))?;
        let to_array = |name: &str, v: &[f64]| -> Result<[f32; SENSORS]> {
            if v.len() != SENSORS {
                return Err(config(format!(
                    "`{name}` has {} values, expected {SENSORS}",
                    v.len()
                )));
            }
            let mut out = [0.0f32; SENSORS];
            for (i, (o, x)) in out.iter_mut().zip(v).enumerate() {
                *o = *x as f32;
                if !o.is_finite() {
                    return Err(config(format!(
                        "`{name}[{i}]` ({}) is not a finite number",
                        Sensor::NAMES[i]
                    )));
                }
            }
            Ok(out)
        };
        Ok(Self {
            gain: to_array("gain", &t.gain)?,
            offset: to_array("offset", &t.offset)?,
        })
    }

    /// The TOML form read by [`Calibration::load`] (values round-trip exactly).
    pub fn to_toml(&self) -> String {
        let list = |v: &[f32; SENSORS]| {
            let items: Vec<String> = v.iter().map(|x| format!("{}", f64::from(*x))).collect();
            format!("[{}]", items.join(", "))
        };
        format!(
            "# radians = gain * raw + offset; order: {}\ngain = {}\noffset = {}\n",
            Sensor::NAMES.join(", "),
            list(&self.gain),
            list(&self.offset)
        )
    }

    /// Calibrates 22 raw values.
    pub fn apply(&self, raw: &[f32; SENSORS]) -> [f32; SENSORS] {
        std::array::from_fn(|i| self.gain[i] * raw[i] + self.offset[i])
    }

    /// Calibrates one glove record of 22 raw bytes, or of 18 (a glove without DIP sensors, in
    /// [`Sensor::eighteen`] order; the DIPs are then estimated as in
    /// [`GloveSample::from_eighteen`]). A 0 byte is invalid (a glove never sends it) and gives
    /// an [`Error::Format`] for `<glove record>` with line 1 and the 1-based byte position as
    /// column; other lengths give [`Error::RecordLength`].
    pub fn apply_bytes(&self, t: f64, raw: &[u8]) -> Result<GloveSample> {
        if raw.len() != SENSORS && raw.len() != 18 {
            return Err(Error::RecordLength {
                expected: SENSORS,
                got: raw.len(),
            });
        }
        let full = raw.len() == SENSORS;
        if let Some(pos) = raw.iter().position(|&b| b == 0) {
            let sensor = if full {
                Some(Sensor::ALL[pos])
            } else {
                Sensor::eighteen().nth(pos)
            };
            return Err(format_error(
                Path::new("<glove record>"),
                1,
                pos + 1,
                format!(
                    "sensor byte {} ({}) is 0; a glove sends 1..=254, never 0",
                    pos + 1,
                    sensor.map_or("?", Sensor::name)
                ),
            ));
        }
        let value =
            |s: Sensor, b: u8| self.gain[s as usize] * f32::from(b) + self.offset[s as usize];
        if full {
            let values = std::array::from_fn(|i| value(Sensor::ALL[i], raw[i]));
            Ok(GloveSample { t, values })
        } else {
            let mut v = [0.0f32; 18];
            for ((o, s), &b) in v.iter_mut().zip(Sensor::eighteen()).zip(raw) {
                *o = value(s, b);
            }
            Ok(GloveSample::from_eighteen(t, &v))
        }
    }
}

/// Parses `rad1:raw1 rad2:raw2` into two `(rad, raw)` points.
fn parse_two_point_line(line: &str, line_no: usize, origin: &Path) -> Result<[(f64, f64); 2]> {
    let pairs: Vec<&str> = line.split_whitespace().collect();
    if pairs.len() != 2 {
        let column = if pairs.len() < 2 {
            2 * pairs.len() + 1
        } else {
            5
        };
        return Err(format_error(
            origin,
            line_no,
            column,
            format!(
                "{} point(s), expected two: `rad1:raw1 rad2:raw2`",
                pairs.len()
            ),
        ));
    }
    let mut points = [(0.0, 0.0); 2];
    for (k, pair) in pairs.iter().enumerate() {
        let col = 2 * k + 1;
        let Some((rad, raw)) = pair.split_once(':') else {
            return Err(format_error(
                origin,
                line_no,
                col,
                format!("`{pair}` is not `rad:raw` (expected `rad1:raw1 rad2:raw2`)"),
            ));
        };
        let num = |s: &str, column: usize, what: &str| -> Result<f64> {
            match s.parse::<f64>() {
                Ok(v) if v.is_finite() => Ok(v),
                _ => Err(format_error(
                    origin,
                    line_no,
                    column,
                    format!("{what} `{s}` is not a finite number"),
                )),
            }
        };
        let rad = num(rad, col, "angle")?;
        let raw = num(raw, col + 1, "raw value")?;
        if !(1.0..=254.0).contains(&raw) {
            return Err(format_error(
                origin,
                line_no,
                col + 1,
                format!("raw value {raw} is outside 1..=254 (a glove never sends 0)"),
            ));
        }
        points[k] = (rad, raw);
    }
    if points[0].1 == points[1].1 {
        return Err(format_error(
            origin,
            line_no,
            4,
            format!(
                "both points have raw value {}; they must differ",
                points[0].1
            ),
        ));
    }
    Ok(points)
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::*;
    use crate::glove::{expect_format, shared_glove_dir};

    fn mem() -> &'static Path {
        Path::new("<memory>")
    }

    /// A valid two-point text with 22 identical lines, with `line` (1-based) replaced.
    fn cal_text(replace: Option<(usize, &str)>) -> String {
        (1..=SENSORS)
            .map(|i| match replace {
                Some((n, l)) if n == i => l.to_string(),
                _ => "0.000000:100.000000 -1.000000:200.000000".to_string(),
            })
            .collect::<Vec<_>>()
            .join("\n")
    }

    #[test]
    fn line_order_is_a_permutation() {
        let mut seen = [false; SENSORS];
        for s in ASR_LINE_ORDER {
            assert!(!seen[s.index()], "{s:?} twice");
            seen[s.index()] = true;
        }
        assert!(seen.iter().all(|&b| b));
    }

    #[test]
    fn two_point_maps_lines_and_signs() {
        // Line 9 is index PIP in the ASR order: 0 rad at raw 69, −1.7 rad (ASR) at raw 198.
        let text = cal_text(Some((9, "0.000000:69.000000 -1.700000:198.000000")));
        let cal = Calibration::parse_two_point(&text, mem()).unwrap();
        let pip = Sensor::IndexPip.index();
        assert!((cal.gain[pip] * 69.0 + cal.offset[pip]).abs() < 1e-6);
        assert!((cal.gain[pip] * 198.0 + cal.offset[pip] - 1.7).abs() < 1e-5);
        // Ring–middle abduction keeps the file's sign: 1 rad → 1 rad.
        let text = cal_text(Some((16, "0:50 1:200")));
        let cal = Calibration::parse_two_point(&text, mem()).unwrap();
        let r = cal.apply(&[200.0; SENSORS]);
        assert!((r[Sensor::RingMiddleAbd.index()] - 1.0).abs() < 1e-6);
        assert!(
            (r[Sensor::MiddleIndexAbd.index()] - 1.0).abs() < 1e-6,
            "negated −1 → 1"
        );
    }

    #[test]
    fn real_cal_file_gives_plausible_radians() {
        let Some(dir) = shared_glove_dir() else {
            eprintln!("skipping: ../shared/glove not found");
            return;
        };
        let path = dir.join("asr_GloveCalibrationRight.cal");
        let cal = Calibration::from_two_point_file(&path).unwrap();
        assert_eq!(Calibration::load(&path).unwrap(), cal);
        let at = |s: Sensor, raw: f32| cal.gain[s.index()] * raw + cal.offset[s.index()];
        let close = |a: f32, b: f32| (a - b).abs() < 1e-5;
        // Flexion: flat 0, flexed positive (file lines 7, 9, 13, 21 and 2).
        assert!(close(at(Sensor::IndexMcp, 117.0), 0.0) && close(at(Sensor::IndexMcp, 185.0), 1.5));
        assert!(close(at(Sensor::IndexPip, 198.0), 1.7));
        assert!(close(at(Sensor::MiddlePip, 199.0), 1.7));
        assert!(close(at(Sensor::PinkiePip, 209.0), 1.7));
        assert!(
            close(at(Sensor::WristPitch, 73.0), -0.9) && close(at(Sensor::WristPitch, 181.0), 0.7)
        );
        // Abduction spreads positive; the ignored palm line has gain 0.
        assert!(close(at(Sensor::ThumbIndexAbd, 216.0), 0.5));
        assert!(close(at(Sensor::RingMiddleAbd, 134.0), 0.27));
        assert!(close(at(Sensor::PinkieRingAbd, 139.0), 0.5));
        assert_eq!(cal.gain[Sensor::PalmArch.index()], 0.0);
        // Every flexion sensor rises with raw. Between its two points a sensor stays between
        // their angles; beyond them the line extrapolates (DIPs have short spans), unclamped.
        for s in Sensor::ALL {
            let name = s.name();
            if name.ends_with("_mcp") || name.ends_with("_pip") || name.ends_with("_dip") {
                assert!(cal.gain[s.index()] > 0.005, "{name}");
            }
        }
        let flat: [u8; SENSORS] = [
            74, 111, 90, 79, 117, 69, 66, 93, 62, 93, 172, 108, 58, 73, 134, 101, 46, 91, 139, 60,
            73, 46,
        ];
        let v = cal.apply_bytes(0.0, &flat).unwrap();
        assert!(v.values.iter().all(|x| x.abs() < 0.95), "{v:?}");
        for b in 1..=254u8 {
            let sample = cal.apply_bytes(0.0, &[b; SENSORS]).unwrap();
            assert!(
                sample
                    .values
                    .iter()
                    .all(|v| v.abs() < std::f32::consts::TAU),
                "raw {b}"
            );
        }
    }

    #[test]
    fn apply_bytes_22_and_18() {
        let cal = Calibration::nominal_raw();
        let s = cal.apply_bytes(1.5, &[64; SENSORS]).unwrap();
        assert_eq!(s.t, 1.5);
        assert!(s.get(Sensor::IndexPip).abs() < 1e-6);
        assert!((s.get(Sensor::WristPitch) + 0.64).abs() < 1e-5);
        let mut raw = [64u8; 18];
        raw[5] = 164; // index PIP, the sixth sensor of an 18-sensor glove
        let s = cal.apply_bytes(0.0, &raw).unwrap();
        assert!((s.get(Sensor::IndexPip) - 1.0).abs() < 1e-5);
        assert!((s.get(Sensor::IndexDip) - 2.0 / 3.0).abs() < 1e-5);
        assert!(matches!(
            cal.apply_bytes(0.0, &[1; 5]),
            Err(Error::RecordLength { .. })
        ));
        for b in 1..=254u8 {
            let v = cal.apply_bytes(0.0, &[b; SENSORS]).unwrap().values;
            assert!(v.iter().all(|x| (-1.5..=2.0).contains(x)), "raw {b}");
        }
        assert_eq!(
            Calibration::identity().apply(&[3.0; SENSORS]),
            [3.0; SENSORS]
        );
    }

    #[test]
    fn zero_raw_byte_is_rejected() {
        let cal = Calibration::nominal_raw();
        let mut raw = [100u8; SENSORS];
        raw[5] = 0;
        let e = cal.apply_bytes(0.0, &raw);
        expect_format(e, 1, 6, "index_pip");
        let mut raw18 = [100u8; 18];
        raw18[17] = 0;
        expect_format(cal.apply_bytes(0.0, &raw18), 1, 18, "wrist_yaw");
        // A calibration point at raw 0 is impossible too.
        let text = cal_text(Some((3, "0.1:0 0.5:200")));
        expect_format(
            Calibration::parse_two_point(&text, mem()),
            3,
            2,
            "never sends 0",
        );
    }

    #[test]
    fn bad_two_point_lines() {
        let p = |l: usize, s: &str| Calibration::parse_two_point(&cal_text(Some((l, s))), mem());
        expect_format(p(4, "0.1;46 -0.5:164"), 4, 1, "not `rad:raw`");
        expect_format(p(5, "0.1:46 -0.5,164"), 5, 3, "not `rad:raw`");
        expect_format(p(6, "0.1:46"), 6, 3, "expected two");
        expect_format(p(7, "0.1:46 0.2:50 0.3:60"), 7, 5, "expected two");
        expect_format(p(8, "abc:46 0.2:50"), 8, 1, "angle");
        expect_format(p(9, "0.1:46 0.2:NaN"), 9, 4, "raw value");
        expect_format(p(10, "0.1:46 0.2:46"), 10, 4, "must differ");
        let short: String = cal_text(None)
            .lines()
            .take(21)
            .collect::<Vec<_>>()
            .join("\n");
        expect_format(
            Calibration::parse_two_point(&short, mem()),
            21,
            0,
            "only 21",
        );
        let long = format!("{}\n0:1 1:2\n", cal_text(None));
        expect_format(
            Calibration::parse_two_point(&long, mem()),
            23,
            0,
            "more than 22",
        );
        // Comments and blank lines are fine.
        let commented = format!("# asr\n\n{}\n\n", cal_text(None));
        assert!(Calibration::parse_two_point(&commented, mem()).is_ok());
    }

    #[test]
    fn toml_round_trip_and_load_by_content() {
        let dir = tempfile::tempdir().unwrap();
        let cal = Calibration::nominal_raw();
        let p = dir.path().join("glove.toml");
        std::fs::write(&p, cal.to_toml()).unwrap();
        assert_eq!(Calibration::load(&p).unwrap(), cal);
        let q = dir.path().join("glove.calib");
        std::fs::write(&q, cal.to_toml()).unwrap();
        assert_eq!(Calibration::load(&q).unwrap(), cal);
        let r = dir.path().join("glove.txt");
        std::fs::write(&r, cal_text(None)).unwrap();
        assert!(Calibration::load(&r).is_ok());
        let bad = Calibration::parse_toml("gain = [1.0]\noffset = [0.0]\n", mem()).unwrap_err();
        assert!(matches!(&bad, Error::Config { message, .. } if message.contains("`gain` has 1")));
        let bad = Calibration::parse_toml("gain = 3\n", mem()).unwrap_err();
        assert!(matches!(bad, Error::Config { .. }));
        let bad = Calibration::parse_toml("gains = []\n", mem()).unwrap_err();
        assert!(matches!(bad, Error::Config { .. }));
        assert!(matches!(
            Calibration::load(&dir.path().join("x.cal")),
            Err(Error::Io { .. })
        ));
    }
}
