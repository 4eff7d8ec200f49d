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
        return Err(Error::Invalid(format!(
            "{}: {} label(s) for {} sample(s)",
            path.display(),
            labels.len(),
            samples.len()
        )));
    }
    for (i, s) in samples.iter().enumerate() {
        if !s.is_finite() {
            return Err(Error::Invalid(format!(
                "{}: sample {i} (t = {}) has a non-finite value",
                path.display(),
                s.t
            )));
        }
        if i > 0 && s.t < samples[i - 1].t {
            return Err(Error::Invalid(format!(
                "{}: sample {i} has t = {} < previous t = {}",
                path.display(),
                s.t,
                samples[i - 1].t
            )));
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
    let name = path.file_name().ok_or_else(|| {
        Error::Invalid(format!(
            "{}: not a file path (no file name)",
            path.display()
        ))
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
        None => Err(Error::Invalid(format!(
            "{}: cannot create a temporary file",
            dir.display()
        ))),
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
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::*;

    fn mem() -> &'static Path {
        Path::new("<memory>")
    }

    fn header() -> String {
        to_csv_string(&[], None).trim_end().to_string()
    }

    fn row(t: &str) -> String {
        let mut r = t.to_string();
        for i in 0..SENSORS {
            r.push_str(&format!(",{}.{}", i / 10, i % 10));
        }
        r
    }

    fn expect_format(r: Result<Trace>, line: usize, column: usize, needle: &str) {
        match r {
            Err(Error::Format {
                line: l,
                column: c,
                message,
                path,
            }) => {
                assert_eq!((l, c), (line, column), "{message}");
                assert!(message.contains(needle), "`{message}` lacks `{needle}`");
                assert_eq!(path, mem());
                let shown = Error::Format {
                    path,
                    line: l,
                    column: c,
                    message,
                }
                .to_string();
                assert!(
                    shown.starts_with(&format!("<memory>:{line}:{column}:")),
                    "{shown}"
                );
            }
            other => panic!("expected a format error, got {other:?}"),
        }
    }

    fn samples() -> Vec<GloveSample> {
        (0..50)
            .map(|i| {
                let mut s = GloveSample::uniform(i as f64 / 97.0 + (i % 3) as f64 * 1e-3, 0.0);
                for (j, v) in s.values.iter_mut().enumerate() {
                    *v = ((i * 31 + j * 7) as f32).sin() * 1.7 + 1e-7 * j as f32;
                }
                s
            })
            .collect()
    }

    #[test]
    fn round_trip_exact() {
        let s = samples();
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("trace.csv");
        write_csv(&p, &s, None).unwrap();
        let back = read_csv(&p).unwrap();
        assert_eq!(back.samples, s);
        assert_eq!(back.labels, None);
        // Overwriting works and leaves no temporary files behind.
        let labels: Vec<String> = (0..s.len()).map(|i| format!("g{}", i % 4)).collect();
        write_csv(&p, &s, Some(&labels)).unwrap();
        let back = read_csv(&p).unwrap();
        assert_eq!(back.samples, s);
        assert_eq!(back.labels.as_deref(), Some(labels.as_slice()));
        let names: Vec<_> = fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names, vec![std::ffi::OsString::from("trace.csv")]);
    }

    #[test]
    fn writer_rejects_bad_input_without_touching_file() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("x.csv");
        let mut s = samples();
        s[3].values[2] = f32::NAN;
        assert!(matches!(write_csv(&p, &s, None), Err(Error::Invalid(_))));
        let s = samples();
        assert!(write_csv(&p, &s, Some(&["a".to_string()])).is_err());
        let mut r = samples();
        r.swap(1, 2);
        assert!(write_csv(&p, &r, None).is_err());
        assert!(!p.exists());
        let e = write_csv(&dir.path().join("no/such/dir/x.csv"), &s, None).unwrap_err();
        assert!(matches!(e, Error::Io { .. }), "{e}");
    }

    #[test]
    fn comments_extra_columns_labels_crlf() {
        let text = format!(
            "\u{feff}# recorded by hand\r\n\r\n{},extra,label,more\r\n{},x,fist,y\r\n# mid\r\n{},x,,y\r\n",
            header(),
            row("0"),
            row("0.5")
        );
        let tr = parse_csv(&text, mem()).unwrap();
        assert_eq!(tr.samples.len(), 2);
        assert_eq!(tr.samples[1].t, 0.5);
        assert!((tr.samples[0].get(Sensor::WristYaw) - 2.1).abs() < 1e-6);
        assert_eq!(tr.labels, Some(vec!["fist".to_string(), String::new()]));
        // Extra columns without a label column are just ignored.
        let text = format!("{},note\n{},a\n{},b\n", header(), row("1"), row("1.5"));
        let tr = parse_csv(&text, mem()).unwrap();
        assert_eq!((tr.samples.len(), tr.labels), (2, None));
        // Only a header: no samples is an error, not an empty trace.
        let e = parse_csv(&header(), mem()).unwrap_err();
        assert!(matches!(e, Error::NoSamples { .. }), "{e:?}");
        assert!(e.to_string().contains("no samples"), "{e}");
        // Labels with separators are sanitised on writing.
        let s = to_csv_string(&samples()[..1], Some(&["a,b\nc".to_string()]));
        assert_eq!(
            parse_csv(&s, mem()).unwrap().labels,
            Some(vec!["a_b_c".to_string()])
        );
    }

    #[test]
    fn wrong_header_column_is_named() {
        let h = header().replace("index_pip", "index_pp");
        expect_format(
            parse_csv(&format!("# c\n{h}\n{}\n", row("0")), mem()),
            2,
            7,
            "index_pp",
        );
        let h = header().replacen('t', "time", 1);
        expect_format(parse_csv(&h, mem()), 1, 1, "expected `t`");
        let short = Sensor::NAMES[..5].join(",");
        expect_format(
            parse_csv(&format!("t,{short}\n"), mem()),
            1,
            7,
            "missing `index_pip`",
        );
        expect_format(parse_csv("# only comments\n\n", mem()), 1, 0, "no header");
    }

    #[test]
    fn short_row() {
        let r = row("0");
        let cut = &r[..r.rfind(',').unwrap()];
        expect_format(
            parse_csv(&format!("{}\n{cut}\n", header()), mem()),
            2,
            23,
            "22 field",
        );
        let text = format!("{},label\n{}\n", header(), row("0"));
        expect_format(parse_csv(&text, mem()), 2, 24, "label");
    }

    #[test]
    fn non_number_nan_and_infinity() {
        let bad = row("0").replacen(",0.3", ",abc", 1);
        expect_format(
            parse_csv(&format!("{}\n{bad}\n", header()), mem()),
            2,
            5,
            "not a number",
        );
        let bad = row("0").replacen(",0.3", ",NaN", 1);
        expect_format(
            parse_csv(&format!("{}\n{bad}\n", header()), mem()),
            2,
            5,
            "finite",
        );
        let bad = row("0").replacen(",0.3", ",1e40", 1);
        expect_format(
            parse_csv(&format!("{}\n{bad}\n", header()), mem()),
            2,
            5,
            "finite",
        );
        let text = format!("{}\n{}\n", header(), row("inf"));
        expect_format(parse_csv(&text, mem()), 2, 1, "finite");
        let text = format!("{}\n{}\n", header(), row(""));
        expect_format(parse_csv(&text, mem()), 2, 1, "not a number");
    }

    #[test]
    fn decreasing_t() {
        let text = format!("{}\n{}\n# c\n{}\n", header(), row("0.2"), row("0.1"));
        expect_format(parse_csv(&text, mem()), 4, 1, "smaller than");
    }

    #[test]
    fn equal_or_nanosecond_apart_times_are_refused() {
        let text = format!("{}\n{}\n{}\n", header(), row("0.5"), row("0.5"));
        expect_format(parse_csv(&text, mem()), 3, 1, "equal to");
        let text = format!("{}\n{}\n{}\n", header(), row("0.5"), row("0.500000001"));
        expect_format(parse_csv(&text, mem()), 3, 1, "at least 1 µs");
        // Exactly 1 µs apart is fine, also where decimal rounding makes it 0.99999… µs.
        let text = format!("{}\n{}\n{}\n", header(), row("1"), row("1.000001"));
        assert_eq!(parse_csv(&text, mem()).unwrap().samples.len(), 2);
        let text = format!(
            "{}\n{}\n{}\n",
            header(),
            row("86399.000001"),
            row("86399.000002")
        );
        assert_eq!(parse_csv(&text, mem()).unwrap().samples.len(), 2);
    }

    #[test]
    fn huge_and_negative_times_are_refused() {
        let text = format!("{}\n{}\n", header(), row("1e15"));
        let e = parse_csv(&text, mem()).unwrap_err();
        assert!(matches!(e, Error::TraceTooLong { line: 2, .. }), "{e:?}");
        assert!(e.to_string().starts_with("<memory>:2: field `t`"), "{e}");
        let text = format!("{}\n{}\n{}\n", header(), row("0"), row("86400.5"));
        let e = parse_csv(&text, mem()).unwrap_err();
        assert!(matches!(e, Error::TraceTooLong { line: 3, .. }), "{e:?}");
        let text = format!("{}\n{}\n{}\n", header(), row("0"), row("86400"));
        assert!(parse_csv(&text, mem()).is_ok());
        let text = format!("{}\n{}\n", header(), row("-0.5"));
        expect_format(parse_csv(&text, mem()), 2, 1, "negative");
    }

    #[test]
    fn extra_fields_are_refused() {
        let text = format!("{}\n{},0.7\n", header(), row("0"));
        expect_format(parse_csv(&text, mem()), 2, 24, "extra field `0.7`");
        // A trailing comma is an extra (empty) field too.
        let text = format!("{}\n{},\n", header(), row("0"));
        expect_format(parse_csv(&text, mem()), 2, 24, "extra field");
        // With extra header columns, rows need them all, and no more.
        let text = format!("{},label,note\n{},a\n", header(), row("0"));
        expect_format(parse_csv(&text, mem()), 2, 25, "header has 25 columns");
        let text = format!("{},label,note\n{},a,b,c\n", header(), row("0"));
        expect_format(parse_csv(&text, mem()), 2, 26, "extra field `c`");
        // A row of a million commas is refused without splitting it all.
        let text = format!("{}\n{}\n", header(), ",".repeat(1_000_000));
        expect_format(parse_csv(&text, mem()), 2, 24, "extra field");
        let text = format!("{}{}\n", header(), ",x".repeat(300));
        expect_format(parse_csv(&text, mem()), 1, 257, "more than 256 columns");
    }

    #[test]
    fn file_limits() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("t.csv");
        fs::write(&p, format!("{}\n", header())).unwrap();
        let e = read_csv(&p).unwrap_err();
        assert!(matches!(e, Error::NoSamples { .. }), "{e:?}");
        assert!(e.to_string().contains("t.csv"), "{e}");
        if Path::new("/dev/zero").exists() {
            let e = read_csv(Path::new("/dev/zero")).unwrap_err();
            assert!(matches!(e, Error::FileTooLarge { .. }), "{e:?}");
            assert!(e.to_string().contains("256 MiB"), "{e}");
        }
    }

    #[test]
    fn missing_file_is_io_error() {
        let e = read_csv(Path::new("/nonexistent/dir/x.csv")).unwrap_err();
        assert!(matches!(e, Error::Io { .. }));
        assert!(e.to_string().contains("/nonexistent/dir/x.csv"));
    }
}
