#![allow(clippy::unwrap_used, clippy::expect_used)]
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
    assert!(matches!(
        write_csv(&p, &s, None),
        Err(Error::NonFiniteSample { number: 4, .. })
    ));
    let s = samples();
    assert!(matches!(
        write_csv(&p, &s, Some(&["a".to_string()])),
        Err(Error::LabelCount { labels: 1, .. })
    ));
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
