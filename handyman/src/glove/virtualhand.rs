//! Reader for VirtualHand recordings (`../shared/glove/virtualhandsharp_mock.txt`).
//!
//! # Format
//!
//! The emulation records of VirtualHandSharp, the C# wrapper of the CyberGlove VirtualHand SDK
//! (github.com/leweit/VirtualHandSharp: `Emulator/Recorder.cs` writes them, `HandData.cs`
//! defines the column order and `inputfiles/mock.txt` is the recording we ship). One frame per
//! line, 22 calibrated joint angles in radians in the CyberGlove 22-sensor order
//! ([`Sensor`]), separated by ` : `, written with the Windows culture's decimal comma
//! (`-0,527772`), CRLF line ends, optionally a UTF-8 byte order mark. Frames are 1/24 s apart
//! ([`VIRTUALHAND_FPS`]); there are no timestamps, so frame `i` (0-based) gets `t = i / 24`.
//! The reader also accepts `.` decimals, LF line ends and trailing empty lines; anything else
//! (missing or extra values, non-numbers, `*` wildcards, empty lines inside) is an
//! [`Error::Format`] naming line and column (the 1-based value index). An empty recording is an
//! error, and so is one over the trace limits of [`crate::glove`] (256 MiB; 24 h, i.e.
//! 2,073,601 frames).
//!
//! # Sign convention
//!
//! The angles come from `vhtCyberGlove::getAngle` / `getData` of the VirtualHand SDK (see
//! VirtualHandSharp's `VirtualHandBridge/Hand.cpp`), i.e. in the SDK's hand-model convention,
//! which is not ours. What the recording shows (300 frames of a right hand: open hand, fist,
//! "scissors", grasp and release; compare the ROCK/PAPER/SCISSORS poses in VirtualHandSharp's
//! `inputfiles/positions.txt`):
//!
//! - Finger flexion is negative: in the fist every MCP/PIP/DIP goes to −0.7…−2.3 rad, while the
//!   open hand sits near 0 (MCPs slightly positive = hyperextension). The thumb MCP and IP move
//!   with the fingers in the same direction (correlation +0.5 / +0.7 with the finger PIPs) and
//!   the thumb roll becomes more negative as the thumb crosses the palm: the SDK applies the
//!   same "flexion negative" rule to the thumb.
//! - Abduction reads as a rotation about one palm-normal axis, positive towards the ulnar
//!   (pinkie) side, belonging to the more ulnar finger of each pair: the SDK's `middle`, `ring` and
//!   `pinky` abduction angles are the middle–index, ring–middle and pinkie–ring sensors
//!   (`getData(11/15/19)`), so spreading makes them positive (ring–middle 0.07…0.73,
//!   pinkie–ring up to 0.79 in the recording). The thumb's abduction is measured against the
//!   index, on the radial side, so spreading the thumb is negative (−0.62 in the open PAPER
//!   pose, −0.31 with the thumb against the fist).
//! - Palm arch rises (−0.6 → −0.3) as the hand closes into a fist, i.e. arching is already
//!   positive.
//! - Wrist pitch follows the flexion rule (negative = flexion; the recording's fist comes with
//!   the usual slight extension, pitch going up). Wrist yaw follows the abduction axis
//!   (positive = ulnar), so radial deviation — anatomical wrist abduction — is negative.
//!
//! Conversion to the canonical convention (0 ≈ flat open hand, flexion positive,
//! spreading/abduction positive, wrist flexion and radial abduction positive) therefore negates
//! every channel except the three finger–finger abductions and the palm arch:
//!
//! | channels | VirtualHand → canonical |
//! |---|---|
//! | thumb rotate, thumb MCP, thumb IP, thumb–index abduction | negate |
//! | index/middle/ring/pinkie MCP, PIP, DIP | negate |
//! | middle–index, ring–middle, pinkie–ring abduction | keep |
//! | palm arch | keep |
//! | wrist pitch, wrist yaw | negate |
//!
//! Clear from the data: finger and thumb flexion, thumb abduction and the direction of the palm
//! arch. Inferred: the finger–finger abductions (their ranges fit spreading-positive, but in
//! this recording they mostly show flexion cross-talk, and middle–index is constant ≈ 0, as
//! index PIP/DIP are exactly 0 — sensors unused by that calibration) and both wrist signs (the
//! wrist barely moves). The VirtualHand SDK's own offsets remain: the "open" hand is not
//! exactly 0 (thumb roll ≈ 0.4, palm arch ≈ −0.6).

use std::path::Path;

use crate::error::{Error, Result};
use crate::glove::sample::{GloveSample, SENSORS, Sensor};
use crate::glove::{TraceBudget, format_error, read_text, strip_bom};

/// Frame rate of VirtualHandSharp recordings (frames per second).
pub const VIRTUALHAND_FPS: f64 = 24.0;

/// Per-channel factor from VirtualHand SDK angles to the canonical convention (see module doc).
pub const VIRTUALHAND_TO_CANONICAL: [f32; SENSORS] = {
    let mut s = [-1.0f32; SENSORS];
    s[Sensor::MiddleIndexAbd as usize] = 1.0;
    s[Sensor::RingMiddleAbd as usize] = 1.0;
    s[Sensor::PinkieRingAbd as usize] = 1.0;
    s[Sensor::PalmArch as usize] = 1.0;
    s
};

/// Converts one frame of VirtualHand SDK angles to canonical radians.
pub fn to_canonical(vh: &[f32; SENSORS]) -> [f32; SENSORS] {
    // `+ 0.0` turns a negated 0 into +0 so files show `0`, not `-0`.
    std::array::from_fn(|i| vh[i] * VIRTUALHAND_TO_CANONICAL[i] + 0.0)
}

/// Parses a VirtualHand recording; `origin` names the file in errors. Returns canonical samples
/// with `t = frame / 24`.
pub fn parse_virtualhand(text: &str, origin: &Path) -> Result<Vec<GloveSample>> {
    let body = strip_bom(text);
    let lines = body.split('\n').map(|l| l.strip_suffix('\r').unwrap_or(l));
    let mut samples = Vec::new();
    let mut budget = TraceBudget::default();
    // Trailing empty lines (the final line end) are fine; empty lines inside are not, so an
    // empty line is an error once a frame follows it.
    let mut empty_since: Option<usize> = None;
    for (i, line) in lines.enumerate() {
        let line_no = i + 1;
        if line.trim().is_empty() {
            empty_since.get_or_insert(line_no);
            continue;
        }
        if let Some(empty) = empty_since {
            return Err(format_error(
                origin,
                empty,
                0,
                "empty line inside the recording",
            ));
        }
        budget.add(origin, line_no, i as f64 / VIRTUALHAND_FPS)?;
        let mut raw = [0.0f32; SENSORS];
        let mut count = 0;
        for (j, field) in line.split(':').enumerate() {
            let column = j + 1;
            if j >= SENSORS {
                return Err(format_error(
                    origin,
                    line_no,
                    column,
                    format!(
                        "more than {SENSORS} values (fields are separated by ` : `); \
                         extra value `{}`",
                        field.trim()
                    ),
                ));
            }
            raw[j] = parse_value(field, origin, line_no, column)?;
            count = j + 1;
        }
        if count < SENSORS {
            return Err(format_error(
                origin,
                line_no,
                count + 1,
                format!(
                    "{count} value(s), expected {SENSORS} separated by ` : `; missing `{}`",
                    Sensor::NAMES[count]
                ),
            ));
        }
        samples.push(GloveSample {
            t: i as f64 / VIRTUALHAND_FPS,
            values: to_canonical(&raw),
        });
    }
    if samples.is_empty() {
        return Err(Error::NoSamples {
            path: origin.to_path_buf(),
            what: "an empty recording",
        });
    }
    Ok(samples)
}

/// Reads a VirtualHand recording file (see the module doc).
pub fn read_virtualhand(path: &Path) -> Result<Vec<GloveSample>> {
    parse_virtualhand(&read_text(path)?, path)
}

/// Parses one value with a decimal comma (or point).
fn parse_value(field: &str, origin: &Path, line: usize, column: usize) -> Result<f32> {
    let f = field.trim();
    let bad = |why: &str| -> Error {
        format_error(
            origin,
            line,
            column,
            format!("`{}` value `{f}` {why}", Sensor::NAMES[column - 1]),
        )
    };
    if f.is_empty() {
        return Err(bad("is empty (fields are separated by ` : `)"));
    }
    let v: f64 = f
        .replace(',', ".")
        .parse()
        .map_err(|_| bad("is not a number (decimal comma, fields separated by ` : `)"))?;
    let v = v as f32;
    if !v.is_finite() {
        return Err(bad("is not a finite number"));
    }
    Ok(v)
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::*;
    use crate::glove::{expect_format, shared_glove_dir};

    fn mem() -> &'static Path {
        Path::new("<memory>")
    }

    fn line(values: &[&str]) -> String {
        values.join(" : ")
    }

    fn frame(v: f32) -> String {
        let s = format!("{v}").replace('.', ",");
        line(&[s.as_str(); SENSORS])
    }

    #[test]
    fn parses_bom_crlf_decimal_comma() {
        let text = format!("\u{feff}{}\r\n{}\r\n\r\n", frame(-0.5), frame(0.25));
        let s = parse_virtualhand(&text, mem()).unwrap();
        assert_eq!(s.len(), 2);
        assert_eq!(s[1].t, 1.0 / 24.0);
        assert_eq!(s[0].get(Sensor::MiddlePip), 0.5);
        assert_eq!(s[0].get(Sensor::RingMiddleAbd), -0.5);
        assert_eq!(s[1].get(Sensor::WristPitch), -0.25);
        // Point decimals and LF are accepted too.
        let s = parse_virtualhand(&frame(1.5).replace(',', "."), mem()).unwrap();
        assert_eq!(s[0].get(Sensor::IndexMcp), -1.5);
    }

    #[test]
    fn a_file_of_line_ends_is_refused_without_a_line_table() {
        // 10 million empty lines: no samples (and no 160 MB table of lines on the way).
        let e = parse_virtualhand(&"\n".repeat(10_000_000), mem()).unwrap_err();
        assert!(matches!(e, Error::NoSamples { .. }), "{e:?}");
    }

    #[test]
    fn sign_table_matches_doc() {
        let flip: Vec<&str> = Sensor::ALL
            .iter()
            .filter(|s| VIRTUALHAND_TO_CANONICAL[s.index()] < 0.0)
            .map(|s| s.name())
            .collect();
        assert_eq!(flip.len(), 18);
        for keep in [
            "middle_index_abd",
            "ring_middle_abd",
            "pinkie_ring_abd",
            "palm_arch",
        ] {
            assert!(!flip.contains(&keep));
        }
        let z = to_canonical(&[0.0; SENSORS]);
        assert!(z.iter().all(|v| v.to_bits() == 0), "no negative zeros");
    }

    #[test]
    fn real_recording_parses_to_canonical() {
        let Some(dir) = shared_glove_dir() else {
            eprintln!("skipping: ../shared/glove not found");
            return;
        };
        let s = read_virtualhand(&dir.join("virtualhandsharp_mock.txt")).unwrap();
        assert_eq!(s.len(), 300);
        assert_eq!(s[0].t, 0.0);
        assert!((s[299].t - 299.0 / 24.0).abs() < 1e-12);
        assert!(s.windows(2).all(|w| w[1].t > w[0].t));
        assert!(s.iter().all(GloveSample::is_finite));
        // First frame: -0,527772 : -0,072995 : 0,257238 : … : -0,54681 (middle PIP) …
        assert_eq!(s[0].get(Sensor::ThumbRotate), 0.527772);
        assert_eq!(s[0].get(Sensor::MiddlePip), 0.54681);
        assert!((s[0].get(Sensor::RingMiddleAbd) - 0.197_337_79).abs() < 1e-7);
        // Index PIP/DIP are constant 0 in this recording.
        assert!(
            s.iter()
                .all(|x| x.get(Sensor::IndexPip) == 0.0 && x.get(Sensor::IndexDip) == 0.0)
        );

        let flexion = |x: &GloveSample| {
            let f = [Sensor::MiddlePip, Sensor::RingPip, Sensor::PinkiePip];
            f.iter().map(|&k| x.get(k)).sum::<f32>() / 3.0
        };
        // Frame 24 (line 25) is the fist, frame 45 (line 46) the open hand.
        let (fist, open) = (&s[24], &s[45]);
        assert!(
            flexion(fist) > 1.4,
            "fist PIPs flex positive: {}",
            flexion(fist)
        );
        assert!(flexion(open) < 0.2, "open hand near 0: {}", flexion(open));
        for k in [
            Sensor::MiddleMcp,
            Sensor::RingMcp,
            Sensor::PinkieMcp,
            Sensor::RingDip,
        ] {
            assert!(fist.get(k) > 0.3 && fist.get(k) > open.get(k), "{k:?}");
        }
        assert!(fist.get(Sensor::ThumbIp) > open.get(Sensor::ThumbIp));
        // The thumb is spread in the open hand and against the fist: spreading is positive.
        assert!(open.get(Sensor::ThumbIndexAbd) > fist.get(Sensor::ThumbIndexAbd));
        assert!(s.iter().all(|x| x.get(Sensor::ThumbIndexAbd) > 0.0));
        assert!(s.iter().all(|x| x.get(Sensor::RingMiddleAbd) > 0.0));
        // Over the whole take, PIP flexion stays in a human range.
        for x in &s {
            for k in [Sensor::MiddlePip, Sensor::RingPip, Sensor::PinkiePip] {
                assert!((-0.4..=2.4).contains(&x.get(k)), "{k:?} = {}", x.get(k));
            }
        }
    }

    #[test]
    fn bad_separator() {
        let good = frame(0.5);
        let bad = good.replacen(" : ", " ; ", 2);
        let text = format!("{good}\r\n{bad}\r\n");
        expect_format(parse_virtualhand(&text, mem()), 2, 1, "separated by ` : `");
        let bad = good.replacen(" : ", "  ", 1).replacen(" : ", " :: ", 3);
        expect_format(parse_virtualhand(&bad, mem()), 1, 1, "not a number");
        let bad = format!("{} : ", good);
        expect_format(parse_virtualhand(&bad, mem()), 1, 23, "more than 22");
    }

    #[test]
    fn bad_values_and_lines() {
        let good = frame(0.5);
        let short = good.rsplit_once(" : ").unwrap().0.to_string();
        expect_format(
            parse_virtualhand(&short, mem()),
            1,
            22,
            "missing `wrist_yaw`",
        );
        let star = good.replacen("0,5", "*", 5);
        expect_format(parse_virtualhand(&star, mem()), 1, 1, "not a number");
        let nan = good.replacen("0,5", "NaN", 4).replacen("NaN", "0,5", 3);
        expect_format(parse_virtualhand(&nan, mem()), 1, 4, "finite");
        let text = format!("{good}\n\n{good}\n");
        expect_format(parse_virtualhand(&text, mem()), 2, 0, "empty line");
        let empty_field = good.replacen("0,5", "", 1);
        expect_format(parse_virtualhand(&empty_field, mem()), 1, 1, "empty");
        for empty in ["", "\r\n\n", "\u{feff}"] {
            let e = parse_virtualhand(empty, mem()).unwrap_err();
            assert!(matches!(e, Error::NoSamples { .. }), "{e:?}");
            assert!(e.to_string().contains("no samples"), "{e}");
        }
    }
}
