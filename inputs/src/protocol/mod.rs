//! The CyberGlove serial protocol, as far as the driver and the emulator use it (sans-IO).
//!
//! - The line runs at 115200 baud, 8 data bits, no parity, 1 stop bit ([`BAUD`]).
//! - `G` polls one record; `S` starts streaming records; 0x03 (^C, [`STOP`]) stops streaming.
//! - A **record** is the echoed command letter (`G` or `S`), one byte per sensor (18 or 22, each
//!   1..=254, never 0), an optional 5-byte timestamp, an optional status byte, then 0x00.
//! - Timestamp and status byte are switched with the binary commands `D` and `U`, each followed by
//!   one byte 0 (off) or 1 (on) ([`Command::Timestamp`], [`Command::StatusByte`]).
//! - The sample period is set with the ASCII command `t W1 W2\r`: period = W1·W2/115200 s
//!   (`t 4608 1` = 40 ms) ([`Command::Period`], [`period_words`]).
//! - A command the glove cannot serve is answered with an **error reply**, `e` followed by `s`
//!   (a sampling error) or `g` (the glove is not plugged into its interface unit)
//!   ([`ErrorReply`]); it may stand in place of a record.
//!
//! [`Decoder`] turns received bytes into [`Frame`]s and resynchronises on garbage: it only
//! accepts a record whose sensor bytes are all non-zero and whose last byte is 0x00, and
//! otherwise drops one byte and looks for the next record start. [`encode_record`] builds
//! records (for the emulator and tests). CyberGlove III 16-bit mode is not supported.

mod command;

pub use command::{Command, CommandDecoder, period_seconds, period_words};

use handyman::glove::sample::Sensor;

use crate::error::{Error, Result};

/// Serial line speed of the CyberGlove (8N1).
pub const BAUD: u32 = 115_200;
/// Stops streaming (^C).
pub const STOP: u8 = 0x03;
/// Length of the optional timestamp of a record.
pub const TIMESTAMP_BYTES: usize = 5;
/// Terminator of records and command replies.
pub const NUL: u8 = 0x00;

/// Number of sensors a glove sends.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum SensorCount {
    /// An 18-sensor glove (no DIP sensors).
    Eighteen,
    /// A 22-sensor glove.
    #[default]
    TwentyTwo,
}

impl SensorCount {
    /// 18 or 22.
    pub const fn count(self) -> usize {
        match self {
            SensorCount::Eighteen => 18,
            SensorCount::TwentyTwo => 22,
        }
    }

    /// Parses 18 or 22; anything else is an [`Error::Invalid`] for `sensors`.
    pub fn from_count(n: usize) -> Result<Self> {
        match n {
            18 => Ok(SensorCount::Eighteen),
            22 => Ok(SensorCount::TwentyTwo),
            _ => Err(Error::invalid(
                "sensors",
                format!("{n}: a CyberGlove has 18 or 22 sensors"),
            )),
        }
    }
}

/// Layout of one record.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct RecordFormat {
    /// Sensor bytes per record.
    pub sensors: SensorCount,
    /// Whether a 5-byte timestamp follows the sensor bytes.
    pub timestamp: bool,
    /// Whether a status byte follows (after the timestamp, if any).
    pub status: bool,
}

impl RecordFormat {
    /// Bytes in one record, letter and terminator included.
    pub const fn record_len(&self) -> usize {
        1 + self.sensors.count()
            + if self.timestamp { TIMESTAMP_BYTES } else { 0 }
            + if self.status { 1 } else { 0 }
            + 1
    }
}

/// One decoded record.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Record {
    /// The echoed command letter (`G` for a polled record, `S` for a streamed one).
    pub lead: u8,
    /// Raw sensor bytes (18 or 22, glove order).
    pub raw: Vec<u8>,
    /// The timestamp bytes, when enabled.
    pub timestamp: Option<[u8; TIMESTAMP_BYTES]>,
    /// The status byte, when enabled.
    pub status: Option<u8>,
}

/// An error reply of the glove.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ErrorReply {
    /// `e s`: the unit could not sample.
    Sampling,
    /// `e g`: the glove is not plugged into its interface unit.
    GloveUnplugged,
}

impl ErrorReply {
    /// The second byte of the reply (`s` or `g`).
    pub const fn code(self) -> u8 {
        match self {
            ErrorReply::Sampling => b's',
            ErrorReply::GloveUnplugged => b'g',
        }
    }

    /// The two bytes the glove sends.
    pub const fn bytes(self) -> [u8; 2] {
        [b'e', self.code()]
    }

    /// A short explanation for status lines.
    pub const fn describe(self) -> &'static str {
        match self {
            ErrorReply::Sampling => "`e s`: the glove unit reported a sampling error",
            ErrorReply::GloveUnplugged => "`e g`: glove not plugged into its interface unit",
        }
    }
}

/// What the decoder found in the byte stream.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Frame {
    /// A well-formed record.
    Record(Record),
    /// An error reply.
    Error(ErrorReply),
}

/// Builds a record: `lead`, the sensor bytes (clamped to 1..=254), the timestamp and status
/// byte when `format` has them, then 0x00. `raw` must hold `format.sensors` bytes.
pub fn encode_record(
    format: &RecordFormat,
    lead: u8,
    raw: &[u8],
    timestamp: u64,
    status: u8,
) -> Result<Vec<u8>> {
    if raw.len() != format.sensors.count() {
        return Err(Error::invalid(
            "raw",
            format!(
                "{} sensor bytes for a {}-sensor record",
                raw.len(),
                format.sensors.count()
            ),
        ));
    }
    let mut out = Vec::with_capacity(format.record_len());
    out.push(lead);
    out.extend(raw.iter().map(|b| (*b).clamp(1, 254)));
    if format.timestamp {
        out.extend_from_slice(&timestamp.to_be_bytes()[8 - TIMESTAMP_BYTES..]);
    }
    if format.status {
        out.push(status);
    }
    out.push(NUL);
    Ok(out)
}

/// Incremental decoder of the glove's byte stream with resynchronisation.
#[derive(Debug, Clone)]
pub struct Decoder {
    format: RecordFormat,
    buf: Vec<u8>,
    garbage: u64,
    malformed: u64,
    last_malformed: Option<String>,
}

impl Decoder {
    /// A decoder for records of `format`.
    pub fn new(format: RecordFormat) -> Self {
        Self {
            format,
            buf: Vec::new(),
            garbage: 0,
            malformed: 0,
            last_malformed: None,
        }
    }

    /// The record layout expected.
    pub fn format(&self) -> RecordFormat {
        self.format
    }

    /// Bytes skipped so far because they fit no frame (stray 0x00 padding is not counted).
    pub fn garbage(&self) -> u64 {
        self.garbage
    }

    /// Records rejected although framed correctly (letter … 0x00) because a sensor byte was
    /// 0x00; their bytes also count as garbage.
    pub fn malformed(&self) -> u64 {
        self.malformed
    }

    /// Why the last malformed record was rejected, naming the sensor byte.
    pub fn last_malformed(&self) -> Option<&str> {
        self.last_malformed.as_deref()
    }

    /// Forgets buffered bytes (after a reconnect).
    pub fn clear(&mut self) {
        self.buf.clear();
    }

    /// Feeds received bytes; appends every complete frame to `out`.
    pub fn push(&mut self, bytes: &[u8], out: &mut Vec<Frame>) {
        self.buf.extend_from_slice(bytes);
        let len = self.format.record_len();
        let n = self.format.sensors.count();
        let mut at = 0;
        while at < self.buf.len() {
            let rest = &self.buf[at..];
            match rest[0] {
                b'G' | b'S' => {
                    if rest.len() < len {
                        break;
                    }
                    let rec = &rest[..len];
                    let zero = rec[1..=n].iter().position(|&b| b == NUL);
                    let terminated = rec[len - 1] == NUL;
                    if zero.is_none() && terminated {
                        out.push(Frame::Record(self.record(rec)));
                        at += len;
                        continue;
                    }
                    if let (Some(pos), true) = (zero, terminated) {
                        let sensor = match self.format.sensors {
                            SensorCount::TwentyTwo => Sensor::ALL.get(pos).copied(),
                            SensorCount::Eighteen => Sensor::eighteen().nth(pos),
                        };
                        self.malformed += 1;
                        self.last_malformed = Some(format!(
                            "malformed record: sensor byte {} ({}) is 0x00; a glove sends \
                             1..=254",
                            pos + 1,
                            sensor.map_or("?", Sensor::name)
                        ));
                    }
                    self.garbage += 1;
                    at += 1;
                }
                b'e' => {
                    if rest.len() < 2 {
                        break;
                    }
                    let reply = match rest[1] {
                        b's' => Some(ErrorReply::Sampling),
                        b'g' => Some(ErrorReply::GloveUnplugged),
                        _ => None,
                    };
                    match reply {
                        Some(r) => {
                            out.push(Frame::Error(r));
                            at += 2;
                        }
                        None => {
                            self.garbage += 1;
                            at += 1;
                        }
                    }
                }
                NUL => at += 1,
                _ => {
                    self.garbage += 1;
                    at += 1;
                }
            }
        }
        self.buf.drain(..at);
    }

    fn record(&self, rec: &[u8]) -> Record {
        let n = self.format.sensors.count();
        let mut pos = 1 + n;
        let timestamp = if self.format.timestamp {
            let mut ts = [0u8; TIMESTAMP_BYTES];
            ts.copy_from_slice(&rec[pos..pos + TIMESTAMP_BYTES]);
            pos += TIMESTAMP_BYTES;
            Some(ts)
        } else {
            None
        };
        let status = self.format.status.then(|| rec[pos]);
        Record {
            lead: rec[0],
            raw: rec[1..=n].to_vec(),
            timestamp,
            status,
        }
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::*;

    fn fmt(sensors: SensorCount, timestamp: bool, status: bool) -> RecordFormat {
        RecordFormat {
            sensors,
            timestamp,
            status,
        }
    }

    fn raw(n: usize, seed: u8) -> Vec<u8> {
        (0..n).map(|i| 1 + ((i as u8 * 11 + seed) % 254)).collect()
    }

    fn decode(d: &mut Decoder, bytes: &[u8]) -> Vec<Frame> {
        let mut out = Vec::new();
        d.push(bytes, &mut out);
        out
    }

    #[test]
    fn records_round_trip_in_every_layout() {
        for sensors in [SensorCount::Eighteen, SensorCount::TwentyTwo] {
            for (ts, st) in [(false, false), (true, false), (false, true), (true, true)] {
                let f = fmt(sensors, ts, st);
                let r = raw(sensors.count(), 3);
                let bytes = encode_record(&f, b'S', &r, 0x01_0203_0405, 7).unwrap();
                assert_eq!(bytes.len(), f.record_len());
                let mut d = Decoder::new(f);
                // Byte by byte, to exercise partial frames.
                let mut frames = Vec::new();
                for b in &bytes {
                    d.push(std::slice::from_ref(b), &mut frames);
                }
                let Frame::Record(rec) = &frames[0] else {
                    panic!("{frames:?}")
                };
                assert_eq!(rec.raw, r);
                assert_eq!(rec.lead, b'S');
                assert_eq!(rec.timestamp, ts.then_some([1, 2, 3, 4, 5]));
                assert_eq!(rec.status, st.then_some(7));
                assert_eq!(d.garbage(), 0);
            }
        }
    }

    #[test]
    fn garbage_is_skipped_and_counted() {
        let f = fmt(SensorCount::TwentyTwo, false, true);
        let a = encode_record(&f, b'S', &raw(22, 1), 0, 1).unwrap();
        let b = encode_record(&f, b'S', &raw(22, 2), 0, 1).unwrap();
        let mut bytes = a.clone();
        // Garbage that contains record letters and a truncated record.
        bytes.extend_from_slice(b"\xffGS\x47junk");
        bytes.extend_from_slice(&a[..10]);
        bytes.extend_from_slice(&b);
        bytes.extend_from_slice(&a);
        let mut d = Decoder::new(f);
        let frames = decode(&mut d, &bytes);
        let raws: Vec<Vec<u8>> = frames
            .iter()
            .map(|f| match f {
                Frame::Record(r) => r.raw.clone(),
                Frame::Error(e) => panic!("{e:?}"),
            })
            .collect();
        assert_eq!(raws, vec![raw(22, 1), raw(22, 2), raw(22, 1)]);
        assert!(d.garbage() >= 8 + 10, "{}", d.garbage());
    }

    #[test]
    fn zero_sensor_byte_is_not_a_record() {
        let f = fmt(SensorCount::Eighteen, false, false);
        let mut bad = encode_record(&f, b'G', &raw(18, 0), 0, 0).unwrap();
        bad[4] = 0;
        let good = encode_record(&f, b'G', &raw(18, 9), 0, 0).unwrap();
        let mut d = Decoder::new(f);
        let frames = decode(&mut d, &[bad, good].concat());
        assert_eq!(frames.len(), 1);
        assert!(matches!(&frames[0], Frame::Record(r) if r.raw == raw(18, 9)));
        assert_eq!(d.malformed(), 1);
        let why = d.last_malformed().unwrap();
        assert!(why.contains("sensor byte 4 (thumb_index_abd)"), "{why}");
    }

    #[test]
    fn error_replies_between_records() {
        let f = fmt(SensorCount::TwentyTwo, true, false);
        let rec = encode_record(&f, b'G', &raw(22, 5), 9, 0).unwrap();
        let mut bytes = ErrorReply::GloveUnplugged.bytes().to_vec();
        bytes.extend_from_slice(&rec);
        bytes.extend_from_slice(&ErrorReply::Sampling.bytes());
        bytes.push(NUL);
        bytes.extend_from_slice(b"ex");
        let mut d = Decoder::new(f);
        let frames = decode(&mut d, &bytes);
        assert_eq!(frames[0], Frame::Error(ErrorReply::GloveUnplugged));
        assert!(matches!(frames[1], Frame::Record(_)));
        assert_eq!(frames[2], Frame::Error(ErrorReply::Sampling));
        assert_eq!(frames.len(), 3);
        assert_eq!(d.garbage(), 2, "`ex` is garbage, the NUL is not");
    }

    #[test]
    fn sensor_counts() {
        let e = SensorCount::from_count(20).unwrap_err().to_string();
        assert!(e.contains("`sensors`"), "{e}");
        assert_eq!(SensorCount::from_count(18).unwrap().count(), 18);
    }

    #[test]
    fn wrong_raw_length_names_the_field() {
        let e = encode_record(&RecordFormat::default(), b'G', &[1; 5], 0, 0).unwrap_err();
        assert!(e.to_string().contains("`raw`"), "{e}");
    }
}
