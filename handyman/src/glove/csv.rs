//! The CSV trace format: reader and (atomic) writer.
//!
//! ```text
//! # comment lines start with '#'; blank lines are ignored too
//! t,thumb_rotate,thumb_mcp,…,wrist_pitch,wrist_yaw[,extra…][,label][,extra…]
//! 0,0.1,0.2,…
//! ```
//!
//! - The header is `t` followed by the 22 [`Sensor::NAMES`] in glove order, exactly (fields are
//!   trimmed of surrounding spaces). More columns may follow; their values are ignored, except the
//!   first one named `label`, which becomes [`Trace::labels`] (empty fields give `""`).
//! - `t` is in seconds from 0 to 86,400 (24 h), at any (even non-uniform) rate, and must
//!   increase by at least 1 µs from row to row ([`MIN_SAMPLE_STEP_S`]); values are canonical
//!   radians (see [`GloveSample`]). All numbers must be finite.
//! - At most [`MAX_COLUMNS`] (256) columns; every data row has exactly as many fields as the
//!   header (a missing or an extra field would shift the values after it, so either is an
//!   error naming the line).
//! - At least one data row; at most 10 million rows and 256 MiB (see [`crate::glove`]'s
//!   limits).
//! - Every problem is an error naming the file, the 1-based line and the 1-based column
//!   (field) where there is one ([`Error::Format`], [`Error::TooManySamples`],
//!   [`Error::TraceTooLong`], [`Error::NoSamples`]) — nothing is skipped silently.
//!
//! The writer prints numbers with Rust's shortest round-trip formatting, so reading a written
//! file gives back exactly the same `f64` times and `f32` values. Labels cannot contain `,` or
//! line breaks (they are replaced by `_` on writing) and lose surrounding spaces.

use std::fmt::Write as _;
use std::fs;
use std::io::Write as _;
use std::path::{Path, PathBuf};

use crate::error::{Error, Result};
use crate::glove::sample::{GloveSample, SENSORS, Sensor};
use crate::glove::{MIN_SAMPLE_STEP_S, Trace, TraceBudget, format_error, read_text, strip_bom};

/// Name of the optional label column.
pub const LABEL_COLUMN: &str = "label";

/// Number of mandatory columns: `t` and the 22 sensors.
const FIXED_COLUMNS: usize = 1 + SENSORS;

/// Most columns a header may have (the 23 fixed ones, `label` and extras).
pub const MAX_COLUMNS: usize = 256;

/// Parses CSV `text`; `origin` names the file in errors (use `<memory>` for in-memory input).
pub fn parse_csv(text: &str, origin: &Path) -> Result<Trace> {
    let mut lines = strip_bom(text)
        .split('\n')
        .enumerate()
        .map(|(i, l)| (i + 1, l.strip_suffix('\r').unwrap_or(l)))
        .filter(|(_, l)| !is_skippable(l));

    let Some((header_line, header)) = lines.next() else {
        return Err(format_error(
            origin,
            1,
            0,
            "no header line (expected `t,thumb_rotate,…`)",
        ));
    };
    let (label_col, columns) = parse_header(header, header_line, origin)?;

    let mut samples = Vec::new();
    let mut labels = label_col.map(|_| Vec::new());
    let mut prev_t: Option<f64> = None;
    let mut budget = TraceBudget::default();
    for (line_no, line) in lines {
        // At most one field past the header's: a line of a million commas costs nothing.
        let fields: Vec<&str> = line.split(',').take(columns + 1).map(str::trim).collect();
        if fields.len() < FIXED_COLUMNS {
            return Err(format_error(
                origin,
                line_no,
                fields.len() + 1,
                format!(
                    "row has {} field(s), expected at least {FIXED_COLUMNS} (t and 22 sensors)",
                    fields.len()
                ),
            ));
        }
        if fields.len() > columns {
            return Err(format_error(
                origin,
                line_no,
                columns + 1,
                format!(
                    "row has more fields than the header's {columns} columns; extra field `{}`",
                    fields[columns]
                ),
            ));
        }
        let t = parse_number::<f64>(fields[0], line_no, 1, "t", origin)?;
        check_time(t, prev_t, line_no, origin)?;
        budget.add(origin, line_no, t)?;
        prev_t = Some(t);
        let mut values = [0.0f32; SENSORS];
        for (i, v) in values.iter_mut().enumerate() {
            *v = parse_number::<f32>(fields[i + 1], line_no, i + 2, Sensor::NAMES[i], origin)?;
        }
        samples.push(GloveSample { t, values });
        if let (Some(col), Some(labels)) = (label_col, labels.as_mut()) {
            let Some(label) = fields.get(col) else {
                return Err(format_error(
                    origin,
                    line_no,
                    fields.len() + 1,
                    format!(
                        "row has {} field(s) but the `{LABEL_COLUMN}` column is column {}",
                        fields.len(),
                        col + 1
                    ),
                ));
            };
            labels.push((*label).to_string());
        }
        if fields.len() < columns {
            return Err(format_error(
                origin,
                line_no,
                fields.len() + 1,
                format!(
                    "row has {} fields but the header has {columns} columns",
                    fields.len()
                ),
            ));
        }
    }
    if samples.is_empty() {
        return Err(Error::NoSamples {
            path: origin.to_path_buf(),
            what: "a header but no data rows",
        });
    }
    Ok(Trace { samples, labels })
}

/// Checks that a row's `t` is not negative and lies at least [`MIN_SAMPLE_STEP_S`] after the
/// previous row's (allowing for the rounding of decimal times).
fn check_time(t: f64, prev: Option<f64>, line: usize, origin: &Path) -> Result<()> {
    if t < 0.0 {
        return Err(format_error(
            origin,
            line,
            1,
            format!("`t`: {t} s is negative; trace times run from 0"),
        ));
    }
    let Some(p) = prev else { return Ok(()) };
    let dt = t - p;
    // Two ulps of slack for decimal rounding (`1.000001 - 1.0` is 0.99999… µs).
    let slack = 4.0 * f64::EPSILON * t.abs().max(p.abs());
    if t <= p || dt + slack < MIN_SAMPLE_STEP_S {
        let what = if t < p {
            "smaller than".to_string()
        } else if t == p {
            "equal to".to_string()
        } else {
            format!("only {dt:.3e} s after")
        };
        return Err(format_error(
            origin,
            line,
            1,
            format!(
                "`t`: {t} is {what} the previous row's t = {p}; times must increase by at least \
                 1 µs from row to row"
            ),
        ));
    }
    Ok(())
}

/// Reads a CSV trace file (see the module doc for the format).
pub fn read_csv(path: &Path) -> Result<Trace> {
    parse_csv(&read_text(path)?, path)
}

/// Formats samples (and optional labels) as CSV text with a header. A missing label (labels
/// shorter than samples) is written empty; [`write_csv`] rejects such input instead.
pub fn to_csv_string(samples: &[GloveSample], labels: Option<&[String]>) -> String {
    let mut out = String::with_capacity(64 + samples.len() * 23 * 10);
    out.push('t');
    for name in Sensor::NAMES {
        out.push(',');
        out.push_str(name);
    }
    if labels.is_some() {
        out.push(',');
        out.push_str(LABEL_COLUMN);
    }
    out.push('\n');
    for (i, s) in samples.iter().enumerate() {
        // Writing into a String cannot fail.
        let _ = write!(out, "{}", s.t);
        for v in s.values {
            let _ = write!(out, ",{v}");
        }
        if let Some(labels) = labels {
            out.push(',');
            let label = labels.get(i).map_or("", String::as_str);
            out.extend(label.chars().map(|c| {
                if matches!(c, ',' | '\n' | '\r') {
                    '_'
                } else {
                    c
                }
            }));
        }
        out.push('\n');
    }
    out
}

/// Writes samples (and optional labels, one per sample) to `path` atomically: the text goes to
/// a temporary file in the same directory, which is flushed to disk and then renamed over
/// `path`, so readers never see a half-written file. Fails without touching `path` when a
/// value is not finite, `t` decreases or the label count differs from the sample count.
pub fn write_csv(path: &Path, samples: &[GloveSample], labels: Option<&[String]>) -> Result<()> {
    if let Some(labels) = labels
        && labels.len() != samples.len()
    {
        return Err(Error::LabelCount {
            path: path.to_path_buf(),
            labels: labels.len(),
            samples: samples.len(),
        });
    }
    for (i, s) in samples.iter().enumerate() {
        if !s.is_finite() {
            return Err(Error::NonFiniteSample {
                source_name: path.display().to_string(),
                number: i + 1,
                t: s.t,
            });
        }
        if i > 0 && s.t < samples[i - 1].t {
            return Err(Error::TimeGoesBack {
                source_name: format!("{}: sample {}", path.display(), i + 1),
                t: s.t,
                previous: samples[i - 1].t,
            });
        }
    }
    write_atomic(path, to_csv_string(samples, labels).as_bytes())
}

/// Writes `bytes` to `path` via a synced temporary file in the same directory and a rename.
pub(crate) fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let io_err = |p: &Path| {
        let p = p.to_path_buf();
        move |source| Error::Io { path: p, source }
    };
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let name = path.file_name().ok_or_else(|| Error::NotAFilePath {
        path: path.to_path_buf(),
    })?;
    let (tmp, mut file) = create_temp(&dir, &name.to_string_lossy())?;
    let result = file
        .write_all(bytes)
        .and_then(|()| file.sync_all())
        .map_err(io_err(&tmp))
        .and_then(|()| {
            drop(file);
            fs::rename(&tmp, path).map_err(io_err(path))
        });
    if result.is_err() {
        let _ = fs::remove_file(&tmp);
        return result;
    }
    // Make the rename itself durable where the platform allows syncing a directory.
    if let Ok(d) = fs::File::open(&dir) {
        let _ = d.sync_all();
    }
    Ok(())
}

/// Creates a fresh hidden temporary file next to the target.
fn create_temp(dir: &Path, name: &str) -> Result<(PathBuf, fs::File)> {
    use std::sync::atomic::{AtomicU64, Ordering};
    static COUNTER: AtomicU64 = AtomicU64::new(0);
    let mut last_err = None;
    for _ in 0..16 {
        let n = COUNTER.fetch_add(1, Ordering::Relaxed);
        let tmp = dir.join(format!(".{name}.{}.{n}.tmp", std::process::id()));
        match fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&tmp)
        {
            Ok(f) => return Ok((tmp, f)),
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => last_err = Some((tmp, e)),
            Err(source) => return Err(Error::Io { path: tmp, source }),
        }
    }
    match last_err {
        Some((path, source)) => Err(Error::Io { path, source }),
        None => Err(Error::NoTemporaryFile {
            dir: dir.to_path_buf(),
        }),
    }
}

/// Comment and blank lines.
fn is_skippable(line: &str) -> bool {
    let l = line.trim();
    l.is_empty() || l.starts_with('#')
}

/// Checks the header; returns the 0-based index of the `label` column, if any, and the
/// number of columns.
fn parse_header(line: &str, line_no: usize, origin: &Path) -> Result<(Option<usize>, usize)> {
    let fields: Vec<&str> = line
        .split(',')
        .take(MAX_COLUMNS + 1)
        .map(str::trim)
        .collect();
    if fields.len() > MAX_COLUMNS {
        return Err(format_error(
            origin,
            line_no,
            MAX_COLUMNS + 1,
            format!("header has more than {MAX_COLUMNS} columns"),
        ));
    }
    let expected = std::iter::once("t").chain(Sensor::NAMES);
    for (i, want) in expected.enumerate() {
        match fields.get(i) {
            Some(got) if *got == want => {}
            Some(got) => {
                return Err(format_error(
                    origin,
                    line_no,
                    i + 1,
                    format!("header column {} is `{got}`, expected `{want}`", i + 1),
                ));
            }
            None => {
                return Err(format_error(
                    origin,
                    line_no,
                    i + 1,
                    format!(
                        "header has {} column(s); missing `{want}` (expected t and the 22 sensor \
                         names)",
                        fields.len()
                    ),
                ));
            }
        }
    }
    let label = fields
        .iter()
        .skip(FIXED_COLUMNS)
        .position(|f| *f == LABEL_COLUMN)
        .map(|p| p + FIXED_COLUMNS);
    Ok((label, fields.len()))
}

/// Parses one finite number field.
fn parse_number<T>(field: &str, line: usize, column: usize, name: &str, origin: &Path) -> Result<T>
where
    T: std::str::FromStr + Into<f64> + Copy,
{
    let v: T = field.parse().map_err(|_| {
        format_error(
            origin,
            line,
            column,
            format!("`{name}`: `{field}` is not a number"),
        )
    })?;
    if !v.into().is_finite() {
        return Err(format_error(
            origin,
            line,
            column,
            format!("`{name}`: `{field}` is not a finite number"),
        ));
    }
    Ok(v)
}

#[cfg(test)]
#[path = "csv_tests.rs"]
mod tests;
