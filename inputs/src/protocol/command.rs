//! Host → glove commands: encoding for the driver, decoding for the emulator.

use crate::error::{Error, Result};
use crate::protocol::{BAUD, STOP};

/// A command to the glove.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Command {
    /// `G`: send one record.
    Poll,
    /// `S`: stream records at the sample period.
    Stream,
    /// 0x03: stop streaming.
    Stop,
    /// `D 0|1`: timestamp off/on.
    Timestamp(bool),
    /// `U 0|1`: status byte off/on.
    StatusByte(bool),
    /// `t W1 W2\r`: sample period W1·W2/115200 s.
    Period(u16, u16),
}

impl std::fmt::Display for Command {
    /// The command as the glove's manual names it: "`G` (poll)", "`t 1 96` (sample period)".
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match *self {
            Command::Poll => f.write_str("`G` (poll)"),
            Command::Stream => f.write_str("`S` (stream)"),
            Command::Stop => f.write_str("^C (stop streaming)"),
            Command::Timestamp(on) => write!(f, "`D {}` (timestamp)", u8::from(on)),
            Command::StatusByte(on) => write!(f, "`U {}` (status byte)", u8::from(on)),
            Command::Period(w1, w2) => write!(f, "`t {w1} {w2}` (sample period)"),
        }
    }
}

impl Command {
    /// The bytes sent for this command.
    pub fn encode(self) -> Vec<u8> {
        match self {
            Command::Poll => vec![b'G'],
            Command::Stream => vec![b'S'],
            Command::Stop => vec![STOP],
            Command::Timestamp(on) => vec![b'D', u8::from(on)],
            Command::StatusByte(on) => vec![b'U', u8::from(on)],
            Command::Period(w1, w2) => format!("t {w1} {w2}\r").into_bytes(),
        }
    }

    /// Whether the glove answers it with a reply ending in 0x00 (configuration commands).
    pub const fn has_reply(self) -> bool {
        matches!(
            self,
            Command::Timestamp(_) | Command::StatusByte(_) | Command::Period(..)
        )
    }
}

/// The `t W1 W2` words for a sample period (W2 as small as possible); an
/// [`Error::Invalid`] for `period` outside 1/115200 s … about 37 hours.
pub fn period_words(period_s: f64) -> Result<(u16, u16)> {
    let counts = (period_s * f64::from(BAUD)).round();
    if !counts.is_finite() || counts < 1.0 || counts > f64::from(u16::MAX) * f64::from(u16::MAX) {
        return Err(Error::invalid(
            "period",
            format!("{period_s} s cannot be written as W1·W2/115200 with 16-bit words"),
        ));
    }
    let counts = counts as u64;
    let w2 = counts.div_ceil(u64::from(u16::MAX)).max(1);
    let w1 = (counts / w2).max(1);
    Ok((
        u16::try_from(w1).unwrap_or(u16::MAX),
        u16::try_from(w2).unwrap_or(u16::MAX),
    ))
}

/// The sample period of `t W1 W2` in seconds.
pub fn period_seconds(w1: u16, w2: u16) -> f64 {
    f64::from(w1) * f64::from(w2) / f64::from(BAUD)
}

/// The glove's side of the protocol: turns the bytes a host sends into [`Command`]s (for the
/// emulator). Unknown bytes are skipped; a malformed `t` line is dropped.
#[derive(Debug, Clone, Default)]
pub struct CommandDecoder {
    buf: Vec<u8>,
}

impl CommandDecoder {
    /// A decoder with nothing buffered.
    pub fn new() -> Self {
        Self::default()
    }

    /// Feeds received bytes; appends every complete command to `out`.
    pub fn push(&mut self, bytes: &[u8], out: &mut Vec<Command>) {
        self.buf.extend_from_slice(bytes);
        let mut at = 0;
        while at < self.buf.len() {
            let rest = &self.buf[at..];
            match rest[0] {
                b'G' => {
                    out.push(Command::Poll);
                    at += 1;
                }
                b'S' => {
                    out.push(Command::Stream);
                    at += 1;
                }
                STOP => {
                    out.push(Command::Stop);
                    at += 1;
                }
                c @ (b'D' | b'U') => {
                    let Some(&v) = rest.get(1) else { break };
                    let on = v != 0 && v != b'0';
                    out.push(if c == b'D' {
                        Command::Timestamp(on)
                    } else {
                        Command::StatusByte(on)
                    });
                    at += 2;
                }
                b't' => {
                    let Some(end) = rest.iter().position(|&b| b == b'\r') else {
                        if rest.len() > 32 {
                            at += 1; // not a period command after all
                            continue;
                        }
                        break;
                    };
                    let line = String::from_utf8_lossy(&rest[1..end]).into_owned();
                    let words: Vec<Option<u16>> =
                        line.split_whitespace().map(|w| w.parse().ok()).collect();
                    if let [Some(w1), Some(w2)] = words[..] {
                        out.push(Command::Period(w1, w2));
                    }
                    at += end + 1;
                }
                _ => at += 1,
            }
        }
        self.buf.drain(..at);
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::*;

    #[test]
    fn commands_and_periods() {
        assert_eq!(Command::Period(4608, 1).encode(), b"t 4608 1\r");
        assert_eq!(Command::Timestamp(true).encode(), vec![b'D', 1]);
        assert_eq!(Command::StatusByte(false).encode(), vec![b'U', 0]);
        assert_eq!(Command::Stop.encode(), vec![3]);
        assert_eq!(period_words(0.040).unwrap(), (4608, 1));
        let (w1, w2) = period_words(2.0).unwrap();
        assert!((period_seconds(w1, w2) - 2.0).abs() < 1e-4, "{w1} {w2}");
        assert!(period_words(0.0).is_err());
        assert!(period_words(f64::NAN).is_err());
    }

    #[test]
    fn glove_side_decodes_commands() {
        let mut d = CommandDecoder::new();
        let mut out = Vec::new();
        let mut bytes = Vec::new();
        for c in [
            Command::Stop,
            Command::Timestamp(true),
            Command::StatusByte(false),
            Command::Period(1152, 1),
            Command::Stream,
            Command::Poll,
        ] {
            bytes.extend(c.encode());
        }
        bytes.extend_from_slice(b"xt 1 \r");
        for b in &bytes {
            d.push(std::slice::from_ref(b), &mut out);
        }
        assert_eq!(
            out,
            vec![
                Command::Stop,
                Command::Timestamp(true),
                Command::StatusByte(false),
                Command::Period(1152, 1),
                Command::Stream,
                Command::Poll,
            ]
        );
    }
}
