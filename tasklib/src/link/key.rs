//! The pairing key: HMAC-SHA256 tags truncated to [`TAG_LEN`] bytes, and the key file.
//!
//! **Key file format.** UTF-8 text holding the key as hexadecimal digits, 16 to 64 bytes
//! (32 to 128 digits; 32 bytes recommended). Whitespace (spaces, tabs, line breaks) between
//! digits is ignored, and so is everything from a `#` to the end of its line. Make one with
//! `head -c 32 /dev/urandom | od -An -tx1 > link.key`; give the same file to the master and
//! the slave. Loading reports the file and the line and column of anything wrong.

use std::fmt;
use std::path::{Path, PathBuf};

use hmac::{Hmac, Mac};
use sha2::Sha256;

use crate::error::{Error, Result};

/// Length of the truncated tag on keyed datagrams (HMAC-SHA256, first 8 bytes).
pub const TAG_LEN: usize = 8;

type HmacSha256 = Hmac<Sha256>;

/// A shared key for authenticating the link's datagrams. Its `Debug` never shows the key.
#[derive(Clone)]
pub struct LinkKey {
    mac: HmacSha256,
}

impl fmt::Debug for LinkKey {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("LinkKey(<redacted>)")
    }
}

impl LinkKey {
    /// Shortest accepted key, in bytes.
    pub const MIN_LEN: usize = 16;
    /// Longest accepted key, in bytes (one SHA-256 block).
    pub const MAX_LEN: usize = 64;

    /// A key from raw bytes ([`LinkKey::MIN_LEN`] to [`LinkKey::MAX_LEN`] of them).
    pub fn from_bytes(key: &[u8]) -> Result<Self> {
        if !(Self::MIN_LEN..=Self::MAX_LEN).contains(&key.len()) {
            return Err(Error::Invalid(format!(
                "link key of {} bytes; it must have {} to {} bytes",
                key.len(),
                Self::MIN_LEN,
                Self::MAX_LEN
            )));
        }
        let mac = HmacSha256::new_from_slice(key)
            .map_err(|e| Error::Invalid(format!("link key: {e}")))?;
        Ok(Self { mac })
    }

    /// Parses key file text (see the module doc); errors name `path`, line and column.
    pub fn parse(text: &str, path: &Path) -> Result<Self> {
        let err = |message: String| Error::Config {
            path: path.to_path_buf(),
            message,
        };
        let mut digits = Vec::new();
        for (ln, line) in text.lines().enumerate() {
            let line = line.split('#').next().unwrap_or("");
            for (col, c) in line.chars().enumerate() {
                if c.is_whitespace() || (ln == 0 && col == 0 && c == '\u{FEFF}') {
                    continue;
                }
                let d = c.to_digit(16).ok_or_else(|| {
                    err(format!(
                        "line {}, column {}: {c:?} is not a hexadecimal digit",
                        ln + 1,
                        col + 1
                    ))
                })?;
                digits.push(d as u8);
            }
        }
        if digits.is_empty() {
            return Err(err(
                "no key in the file (expected hexadecimal digits)".into()
            ));
        }
        if digits.len() % 2 != 0 {
            return Err(err(format!(
                "odd number of hexadecimal digits ({}): a byte is two digits",
                digits.len()
            )));
        }
        let bytes: Vec<u8> = digits.chunks(2).map(|p| (p[0] << 4) | p[1]).collect();
        Self::from_bytes(&bytes).map_err(|e| err(e.to_string()))
    }

    /// Loads a key file (see the module doc).
    pub fn load(path: impl AsRef<Path>) -> Result<Self> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|source| Error::Io {
            path: PathBuf::from(path),
            source,
        })?;
        Self::parse(&text, path)
    }

    /// The truncated HMAC-SHA256 tag of `data`.
    pub(crate) fn tag(&self, data: &[u8]) -> [u8; TAG_LEN] {
        let mut mac = self.mac.clone();
        mac.update(data);
        let full = mac.finalize().into_bytes();
        let mut tag = [0; TAG_LEN];
        tag.copy_from_slice(&full[..TAG_LEN]);
        tag
    }

    /// Whether `tag` is the truncated tag of `data` (constant-time comparison).
    pub(crate) fn verify(&self, data: &[u8], tag: &[u8]) -> bool {
        if tag.len() != TAG_LEN {
            return false;
        }
        let mut mac = self.mac.clone();
        mac.update(data);
        mac.verify_truncated_left(tag).is_ok()
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::*;

    const HEX: &str = "000102030405060708090a0b0c0d0e0f101112131415161718191a1b1c1d1e1f";

    #[test]
    fn tags_are_truncated_hmac_sha256() {
        let k = LinkKey::from_bytes(&[0x0b; 20]).unwrap();
        let tag = k.tag(b"Hi There");
        // RFC 4231 test case 1: key = 20 × 0x0b, data = "Hi There".
        assert_eq!(tag, [0xb0, 0x34, 0x4c, 0x61, 0xd8, 0xdb, 0x38, 0x53]);
        assert!(k.verify(b"Hi There", &tag));
        let mut bad = tag;
        bad[7] ^= 1;
        assert!(!k.verify(b"Hi There", &bad));
        assert!(!k.verify(b"Hi There", &tag[..7]));
        assert!(!k.verify(b"Hi there", &tag));
    }

    #[test]
    fn key_files_parse_with_clear_errors() {
        let p = Path::new("link.key");
        let k = LinkKey::parse(
            &format!("# pairing key\n{}\n{}  # tail\n", &HEX[..32], &HEX[32..]),
            p,
        )
        .unwrap();
        let direct = LinkKey::from_bytes(&(0u8..32).collect::<Vec<_>>()).unwrap();
        assert_eq!(k.tag(b"x"), direct.tag(b"x"));
        assert!(format!("{k:?}").contains("redacted"));
        let e = LinkKey::parse("00 11\n22 zz", p).unwrap_err().to_string();
        assert!(
            e.contains("link.key") && e.contains("line 2, column 4"),
            "{e}"
        );
        let e = LinkKey::parse("# nothing\n", p).unwrap_err().to_string();
        assert!(e.contains("no key"), "{e}");
        let e = LinkKey::parse("abc", p).unwrap_err().to_string();
        assert!(e.contains("odd number"), "{e}");
        let e = LinkKey::parse("0011", p).unwrap_err().to_string();
        assert!(e.contains("2 bytes") && e.contains("16 to 64"), "{e}");
        assert!(LinkKey::from_bytes(&[1; 65]).is_err());
        let e = LinkKey::load("/nonexistent/link.key")
            .unwrap_err()
            .to_string();
        assert!(e.contains("/nonexistent/link.key"), "{e}");
        let dir = tempfile::tempdir().unwrap();
        let f = dir.path().join("k.key");
        std::fs::write(&f, format!("\u{FEFF}{HEX}\r\n")).unwrap();
        let k = LinkKey::load(&f).unwrap();
        assert_eq!(k.tag(b"y"), direct.tag(b"y"));
    }
}
