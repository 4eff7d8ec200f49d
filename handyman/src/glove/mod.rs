//! Glove input: samples, calibration, file formats and the [`source::GloveSource`] trait.
//!
//! Trace files come in two formats, chosen by extension or explicitly ([`TraceFormat`]):
//! - [`csv`]: our own format, `t` in seconds plus the 22 sensors in canonical radians, with an
//!   optional `label` column; read and written.
//! - [`virtualhand`]: recordings of the VirtualHandSharp emulator (VirtualHand SDK angles),
//!   converted to the canonical convention on reading.
//!
//! [`load_trace`] reads either into a [`Trace`].
//!
//! # Limits
//!
//! Both readers refuse, with an error naming the file (and the line and field where there is
//! one), what no real recording needs and what would make the recognizer misbehave:
//! - files over [`MAX_TRACE_BYTES`] (256 MiB; only that much + 1 byte is read, so `/dev/zero`
//!   or a FIFO is refused at once);
//! - more than [`MAX_TRACE_SAMPLES`] samples (10 million);
//! - times outside 0 ≤ `t` ≤ [`MAX_TRACE_TIME_S`] (24 h): traces are replayed in real (or
//!   simulated) time from `t` = 0, so a trace starting at a Unix time would wait for decades,
//!   and one at 1e15 s cannot even resolve a recognition cycle;
//! - times that do not increase by at least [`MIN_SAMPLE_STEP_S`] (1 µs) from one row to the
//!   next (equal or nearly equal times would collapse into one recognition cycle);
//! - traces without samples.

pub mod calibration;
pub mod csv;
pub mod replay;
pub mod sample;
pub mod source;
pub mod virtualhand;

use std::fmt;
use std::path::Path;
use std::str::FromStr;

use crate::error::{Error, Result};
use crate::glove::sample::GloveSample;
use tasklib::ParseError;

/// Largest trace file read (bytes): 256 MiB.
pub const MAX_TRACE_BYTES: u64 = 256 << 20;
/// Most samples a trace may hold: 10 million (about 14 h at 200 Hz).
pub const MAX_TRACE_SAMPLES: usize = 10_000_000;
/// Latest sample time in a trace (s): 24 h (times run from 0).
pub const MAX_TRACE_TIME_S: f64 = 86_400.0;
/// Smallest step between consecutive sample times (s): 1 µs (a 1 MHz glove).
pub const MIN_SAMPLE_STEP_S: f64 = 1e-6;
/// Largest magnitude of a sample time the recognizer takes from a live source (s): 1e10
/// (≈ 317 years, so Unix times fit), where an `f64` still resolves 2 µs; beyond it the 40 ms
/// recognition clock would stop advancing.
pub const MAX_ABS_TIME_S: f64 = 1e10;

/// Counts samples as a reader adds them and enforces [`MAX_TRACE_SAMPLES`] and
/// [`MAX_TRACE_TIME_S`].
#[derive(Debug, Default)]
pub(crate) struct TraceBudget {
    count: usize,
}

impl TraceBudget {
    /// Accounts for one more sample at time `t` (not negative: the reader checks), read from
    /// `line` of `origin`.
    pub(crate) fn add(&mut self, origin: &Path, line: usize, t: f64) -> Result<()> {
        if self.count >= MAX_TRACE_SAMPLES {
            return Err(Error::TooManySamples {
                path: origin.to_path_buf(),
                line,
                limit: MAX_TRACE_SAMPLES,
            });
        }
        self.count += 1;
        if t > MAX_TRACE_TIME_S {
            return Err(Error::TraceTooLong {
                path: origin.to_path_buf(),
                line,
                t,
                limit_s: MAX_TRACE_TIME_S,
            });
        }
        Ok(())
    }
}

/// A loaded glove trace: samples in canonical radians with strictly increasing `t` (see the
/// limits in the module doc).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Trace {
    /// The samples, in file order.
    pub samples: Vec<GloveSample>,
    /// The optional `label` column of a CSV file, one entry per sample (`""` when empty).
    pub labels: Option<Vec<String>>,
}

/// A glove trace file format.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum TraceFormat {
    /// Our CSV format (see [`csv`]).
    Csv,
    /// The VirtualHandSharp recording format (see [`virtualhand`]).
    VirtualHand,
}

impl TraceFormat {
    /// All formats, for help texts.
    pub const ALL: [TraceFormat; 2] = [TraceFormat::Csv, TraceFormat::VirtualHand];

    /// The name used on the command line (`csv`, `virtualhand`).
    pub const fn name(self) -> &'static str {
        match self {
            TraceFormat::Csv => "csv",
            TraceFormat::VirtualHand => "virtualhand",
        }
    }

    /// Guesses the format from the extension (case-insensitive): `.csv` is [`TraceFormat::Csv`],
    /// `.txt` and `.vh` are [`TraceFormat::VirtualHand`]. Anything else is an error that
    /// names the known extensions (a command with a format option adds its own hint).
    pub fn from_path(path: &Path) -> Result<TraceFormat> {
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase);
        match ext.as_deref() {
            Some("csv") => Ok(TraceFormat::Csv),
            Some("txt" | "vh") => Ok(TraceFormat::VirtualHand),
            other => {
                let what = match other {
                    Some(e) => format!("extension `.{e}`"),
                    None => "a file without extension".to_string(),
                };
                Err(Error::UnknownTraceFormat {
                    path: path.to_path_buf(),
                    found: what,
                })
            }
        }
    }
}

impl fmt::Display for TraceFormat {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for TraceFormat {
    type Err = ParseError;

    /// Parses `csv` or `virtualhand` (also `vh`), case-insensitive.
    fn from_str(s: &str) -> Result<Self, ParseError> {
        match s.trim().to_ascii_lowercase().as_str() {
            "csv" => Ok(TraceFormat::Csv),
            "virtualhand" | "vh" => Ok(TraceFormat::VirtualHand),
            _ => Err(ParseError::new(
                s,
                "unknown trace format; expected `csv` or `virtualhand`",
            )),
        }
    }
}

/// Reads a trace file in `format`, or in the format its extension implies when `None`
/// (see [`TraceFormat::from_path`]). VirtualHand files carry no labels.
pub fn load_trace(path: &Path, format: Option<TraceFormat>) -> Result<Trace> {
    let format = match format {
        Some(f) => f,
        None => TraceFormat::from_path(path)?,
    };
    match format {
        TraceFormat::Csv => csv::read_csv(path),
        TraceFormat::VirtualHand => Ok(Trace {
            samples: virtualhand::read_virtualhand(path)?,
            labels: None,
        }),
    }
}

/// Reads a whole trace file of at most [`MAX_TRACE_BYTES`] ([`crate::file::read_text`]).
pub(crate) fn read_text(path: &Path) -> Result<String> {
    crate::file::read_text(path, MAX_TRACE_BYTES)
}

/// Builds an [`Error::Format`] for `origin` at a 1-based `line` and `column`.
pub(crate) fn format_error(
    origin: &Path,
    line: usize,
    column: usize,
    message: impl Into<String>,
) -> Error {
    Error::Format {
        path: origin.to_path_buf(),
        line,
        column,
        message: message.into(),
    }
}

/// Strips a leading UTF-8 byte order mark.
pub(crate) fn strip_bom(text: &str) -> &str {
    text.strip_prefix('\u{feff}').unwrap_or(text)
}

/// Where the shared glove files (`../shared/glove`) live, if present (tests only).
#[cfg(test)]
pub(crate) fn shared_glove_dir() -> Option<std::path::PathBuf> {
    let manifest = Path::new(env!("CARGO_MANIFEST_DIR"));
    [
        manifest.join("../../shared/glove"),
        manifest.join("../shared/glove"),
    ]
    .into_iter()
    .find(|p| p.is_dir())
}

/// Asserts that `r` is a format error at `line`:`column` whose message contains `needle`
/// (tests only; shared by the format readers' tests).
#[cfg(test)]
#[track_caller]
pub(crate) fn expect_format<T: std::fmt::Debug>(
    r: Result<T>,
    line: usize,
    column: usize,
    needle: &str,
) {
    match r {
        Err(Error::Format {
            line: l,
            column: c,
            message,
            ..
        }) => {
            assert_eq!((l, c), (line, column), "{message}");
            assert!(message.contains(needle), "`{message}` lacks `{needle}`");
        }
        other => panic!("expected a format error, got {other:?}"),
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::*;

    #[test]
    fn budget_counts_samples_and_time() {
        let p = Path::new("x.csv");
        let mut b = TraceBudget {
            count: MAX_TRACE_SAMPLES - 1,
        };
        b.add(p, 7, 1.0).unwrap();
        let e = b.add(p, 8, 2.0).unwrap_err();
        assert!(matches!(e, Error::TooManySamples { line: 8, .. }), "{e:?}");
        assert!(e.to_string().starts_with("x.csv:8: "), "{e}");
        let mut b = TraceBudget::default();
        b.add(p, 1, MAX_TRACE_TIME_S).unwrap();
        let e = b.add(p, 3, 1e15).unwrap_err();
        assert!(matches!(e, Error::TraceTooLong { line: 3, .. }), "{e:?}");
        assert!(e.to_string().starts_with("x.csv:3: field `t`"), "{e}");
    }

    #[test]
    fn format_names_round_trip() {
        for f in TraceFormat::ALL {
            assert_eq!(f.to_string().parse::<TraceFormat>().unwrap(), f);
        }
        assert_eq!(
            "VH".parse::<TraceFormat>().unwrap(),
            TraceFormat::VirtualHand
        );
        assert!("json".parse::<TraceFormat>().is_err());
    }

    #[test]
    fn format_from_extension() {
        assert_eq!(
            TraceFormat::from_path(Path::new("a/b.CSV")).unwrap(),
            TraceFormat::Csv
        );
        assert_eq!(
            TraceFormat::from_path(Path::new("x.txt")).unwrap(),
            TraceFormat::VirtualHand
        );
        assert_eq!(
            TraceFormat::from_path(Path::new("x.vh")).unwrap(),
            TraceFormat::VirtualHand
        );
        let e = TraceFormat::from_path(Path::new("x.dat"))
            .unwrap_err()
            .to_string();
        assert!(e.contains(".dat") && e.contains(".csv → csv"), "{e}");
        assert!(!e.contains("--"), "names no command-line flag: {e}");
        let e = TraceFormat::from_path(Path::new("noext"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("without extension"), "{e}");
    }

    #[test]
    fn real_recording_loads_by_extension_and_survives_csv() {
        let Some(dir) = shared_glove_dir() else {
            eprintln!("skipping: ../shared/glove not found");
            return;
        };
        let trace = load_trace(&dir.join("virtualhandsharp_mock.txt"), None).unwrap();
        assert_eq!((trace.samples.len(), trace.labels.as_ref()), (300, None));
        let tmp = tempfile::tempdir().unwrap();
        let p = tmp.path().join("vh.csv");
        csv::write_csv(&p, &trace.samples, None).unwrap();
        assert_eq!(load_trace(&p, None).unwrap(), trace);
    }

    #[test]
    fn load_trace_dispatches() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("t.csv");
        let s = vec![
            GloveSample::uniform(0.0, 0.25),
            GloveSample::uniform(0.1, 0.5),
        ];
        csv::write_csv(&p, &s, None).unwrap();
        assert_eq!(load_trace(&p, None).unwrap().samples, s);
        let q = dir.path().join("t.data");
        std::fs::copy(&p, &q).unwrap();
        assert!(load_trace(&q, None).is_err());
        assert_eq!(load_trace(&q, Some(TraceFormat::Csv)).unwrap().samples, s);
        let missing = load_trace(&dir.path().join("none.csv"), None).unwrap_err();
        assert!(matches!(missing, Error::Io { .. }));
    }
}
