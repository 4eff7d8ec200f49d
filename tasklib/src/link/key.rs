//! The pairing key: HMAC-SHA256 tags truncated to [`TAG_LEN`] bytes, the key file, and the
//! public key of `--insecure` links.
//!
//! **Key file format.** UTF-8 text holding the key as hexadecimal digits, 16 to 64 bytes
//! (32 to 128 digits; 32 bytes recommended). Whitespace (spaces, tabs, line breaks) between
//! digits is ignored, and so is everything from a `#` to the end of its line. `taskman pair`
//! writes one (mode 0600); give the same file to the master and the slave. Loading reports the
//! file and the line and column of anything wrong, refuses files over [`MAX_KEY_FILE`] bytes
//! and names what makes a key weak ([`KeyWarning`]).
//!
//! The pairing key never tags task traffic itself: it authenticates the handshake, and each
//! session's keys are derived from it and both ends' nonces ([`super::session`]).

use std::fmt;
use std::io::Write;
use std::path::{Path, PathBuf};

use hmac::{Hmac, Mac};
use sha2::Sha256;

use crate::error::{Error, Result};

/// Length of the truncated tag on every datagram (HMAC-SHA256, first 8 bytes).
pub const TAG_LEN: usize = 8;

/// The largest key file read, bytes (a 64-byte key with comments fits many times over).
pub const MAX_KEY_FILE: u64 = 16 * 1024;

/// The public "key" of `--insecure` links: their tags detect corruption as well as a keyed
/// link's (a 64-bit check, not CRC-16) but authenticate nothing, since anyone knows it.
const INSECURE_KEY: &[u8; 32] = b"taskman insecure link: no secret";

type HmacSha256 = Hmac<Sha256>;

/// What makes a loaded key file weak (the key is still used; callers print a warning).
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum KeyWarning {
    /// Other users may read the file (`mode` is its permission bits).
    ReadableByOthers {
        /// The file.
        path: PathBuf,
        /// Its permission bits.
        mode: u32,
    },
    /// Every byte of the key is the same (all zero, all 0xFF, …): anyone can guess it.
    Trivial {
        /// The file.
        path: PathBuf,
    },
}

impl fmt::Display for KeyWarning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            KeyWarning::ReadableByOthers { path, mode } => write!(
                f,
                "the key file {} can be read by other users (mode {:o}); run `chmod 600 {}`",
                path.display(),
                mode & 0o777,
                path.display()
            ),
            KeyWarning::Trivial { path } => write!(
                f,
                "the key in {} is one byte repeated, which anyone can guess; make a new one with `taskman pair`",
                path.display()
            ),
        }
    }
}

/// A shared key for authenticating the link. Its `Debug` never shows the key.
#[derive(Clone)]
pub struct LinkKey {
    bytes: Vec<u8>,
    mac: HmacSha256,
    insecure: bool,
}

impl fmt::Debug for LinkKey {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.insecure {
            f.write_str("LinkKey(<insecure public key>)")
        } else {
            f.write_str("LinkKey(<redacted>)")
        }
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
            return Err(Error::KeyLength { len: key.len() });
        }
        Self::raw(key, false)
    }

    fn raw(key: &[u8], insecure: bool) -> Result<Self> {
        // HMAC takes keys of any length (it never fails).
        let mac =
            HmacSha256::new_from_slice(key).map_err(|_| Error::KeyLength { len: key.len() })?;
        Ok(Self {
            bytes: key.to_vec(),
            mac,
            insecure,
        })
    }

    /// A session key (derived; its `insecure` mark follows the pairing key's).
    pub(crate) fn session(key: &[u8], insecure: bool) -> Result<Self> {
        Self::raw(key, insecure)
    }

    /// The public key of `--insecure` links (corruption detection, no authentication).
    pub fn insecure() -> Self {
        match Self::raw(INSECURE_KEY, true) {
            Ok(k) => k,
            // HMAC takes a key of any length, and this one is a constant.
            Err(_) => unreachable!("HMAC-SHA256 accepts a 32-byte key"),
        }
    }

    /// A fresh random 32-byte key from the operating system.
    pub fn generate() -> Result<Self> {
        let mut bytes = [0u8; 32];
        getrandom::fill(&mut bytes).map_err(|e| Error::NoRandomness(e.to_string()))?;
        Self::from_bytes(&bytes)
    }

    /// Whether this is the public key of `--insecure` links.
    pub const fn is_insecure(&self) -> bool {
        self.insecure
    }

    /// The key bytes (the input of the session key derivation).
    pub(crate) fn bytes(&self) -> &[u8] {
        &self.bytes
    }

    /// Whether every byte of the key is the same.
    pub fn is_trivial(&self) -> bool {
        self.bytes.windows(2).all(|w| w[0] == w[1])
    }

    /// The key file text of this key (see the module doc).
    pub fn file_text(&self) -> String {
        let hex: String = self.bytes.iter().map(|b| format!("{b:02x}")).collect();
        format!(
            "# TaskMan link pairing key: give this same file to the master and the slave (--key).\n\
             # Keep it private (mode 0600). Made by `taskman pair`.\n{hex}\n"
        )
    }

    /// Writes `self` as a new key file at `path`, readable by its owner only (0600), creating
    /// its directory (0700) if needed. Never overwrites: an existing file is an error. The
    /// file appears whole or not at all.
    pub fn write_new(&self, path: &Path) -> Result<()> {
        let io = |source| Error::Io {
            path: path.to_path_buf(),
            source,
        };
        if path.exists() {
            return Err(Error::KeyFileExists {
                path: path.to_path_buf(),
            });
        }
        let dir = path
            .parent()
            .filter(|d| !d.as_os_str().is_empty())
            .unwrap_or(Path::new("."));
        if !dir.exists() {
            let mut b = std::fs::DirBuilder::new();
            b.recursive(true);
            #[cfg(unix)]
            std::os::unix::fs::DirBuilderExt::mode(&mut b, 0o700);
            b.create(dir).map_err(io)?;
        }
        let name = path
            .file_name()
            .map_or_else(|| "link.key".into(), |n| n.to_string_lossy().into_owned());
        let tmp = dir.join(format!(".{name}.{}.tmp", std::process::id()));
        let mut opts = std::fs::OpenOptions::new();
        opts.write(true).create_new(true);
        #[cfg(unix)]
        std::os::unix::fs::OpenOptionsExt::mode(&mut opts, 0o600);
        let written = opts.open(&tmp).and_then(|mut f| {
            f.write_all(self.file_text().as_bytes())?;
            f.sync_all()
        });
        // `hard_link` fails if `path` appeared meanwhile, so nothing is ever overwritten.
        let placed = written.and_then(|()| std::fs::hard_link(&tmp, path));
        let _ = std::fs::remove_file(&tmp);
        placed.map_err(|e| {
            if e.kind() == std::io::ErrorKind::AlreadyExists {
                Error::KeyFileExists {
                    path: path.to_path_buf(),
                }
            } else {
                io(e)
            }
        })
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
        Self::load_checked(path).map(|(k, _)| k)
    }

    /// Loads a key file and says what makes it weak: readable by others, a trivial key.
    pub fn load_checked(path: impl AsRef<Path>) -> Result<(Self, Vec<KeyWarning>)> {
        let path = path.as_ref();
        let io = |source| Error::Io {
            path: PathBuf::from(path),
            source,
        };
        let meta = std::fs::metadata(path).map_err(io)?;
        let bytes = crate::file::read_bounded(path, MAX_KEY_FILE).map_err(|e| match e {
            crate::file::BoundedReadError::Io(source) => io(source),
            crate::file::BoundedReadError::TooLarge => Error::KeyFileTooLarge {
                path: path.to_path_buf(),
                limit: MAX_KEY_FILE,
            },
        })?;
        let text = String::from_utf8(bytes).map_err(|e| Error::Config {
            path: path.to_path_buf(),
            message: format!(
                "not UTF-8 text (byte {} is not part of a character)",
                e.utf8_error().valid_up_to() + 1
            ),
        })?;
        let key = Self::parse(&text, path)?;
        let mut warnings = Vec::new();
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            let mode = meta.permissions().mode();
            if mode & 0o077 != 0 {
                warnings.push(KeyWarning::ReadableByOthers {
                    path: path.to_path_buf(),
                    mode,
                });
            }
        }
        #[cfg(not(unix))]
        let _ = meta;
        if key.is_trivial() {
            warnings.push(KeyWarning::Trivial {
                path: path.to_path_buf(),
            });
        }
        Ok((key, warnings))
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
        assert!(matches!(
            LinkKey::from_bytes(&[0; 3]),
            Err(Error::KeyLength { len: 3 })
        ));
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

    #[test]
    fn new_key_files_are_private_whole_and_never_overwrite() {
        let dir = tempfile::tempdir().unwrap();
        let f = dir.path().join("sub/dir/link.key");
        let k = LinkKey::generate().unwrap();
        k.write_new(&f).unwrap();
        let (back, warnings) = LinkKey::load_checked(&f).unwrap();
        assert!(warnings.is_empty(), "{warnings:?}");
        assert_eq!(back.tag(b"z"), k.tag(b"z"));
        assert_ne!(
            LinkKey::generate().unwrap().tag(b"z"),
            k.tag(b"z"),
            "fresh keys"
        );
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            let mode = std::fs::metadata(&f).unwrap().permissions().mode();
            assert_eq!(mode & 0o777, 0o600);
            let d = std::fs::metadata(f.parent().unwrap())
                .unwrap()
                .permissions()
                .mode();
            assert_eq!(d & 0o777, 0o700);
        }
        let e = LinkKey::generate().unwrap().write_new(&f).unwrap_err();
        assert!(matches!(e, Error::KeyFileExists { .. }), "{e}");
        assert_eq!(LinkKey::load(&f).unwrap().tag(b"z"), k.tag(b"z"), "kept");
        let names: Vec<_> = std::fs::read_dir(f.parent().unwrap())
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names.len(), 1, "no temporary file left: {names:?}");
    }

    #[test]
    fn weak_and_hostile_key_files_are_named() {
        let dir = tempfile::tempdir().unwrap();
        let f = dir.path().join("zero.key");
        std::fs::write(&f, "00".repeat(32)).unwrap();
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            std::fs::set_permissions(&f, std::fs::Permissions::from_mode(0o644)).unwrap();
        }
        let (_, w) = LinkKey::load_checked(&f).unwrap();
        let text: Vec<String> = w.iter().map(ToString::to_string).collect();
        assert!(
            text.iter().any(|t| t.contains("one byte repeated")),
            "{text:?}"
        );
        #[cfg(unix)]
        assert!(
            text.iter()
                .any(|t| t.contains("other users") && t.contains("chmod 600")),
            "{text:?}"
        );
        let big = dir.path().join("big.key");
        std::fs::write(&big, "0".repeat(MAX_KEY_FILE as usize + 10)).unwrap();
        let e = LinkKey::load(&big).unwrap_err();
        assert!(matches!(e, Error::KeyFileTooLarge { .. }), "{e}");
        #[cfg(unix)]
        {
            let e = LinkKey::load("/dev/zero").unwrap_err().to_string();
            assert!(e.contains("/dev/zero") && e.contains("larger than"), "{e}");
        }
        let bin = dir.path().join("bin.key");
        std::fs::write(&bin, [0xff, 0xfe, 0x00]).unwrap();
        let e = LinkKey::load(&bin).unwrap_err().to_string();
        assert!(e.contains("not UTF-8"), "{e}");
        assert!(format!("{:?}", LinkKey::insecure()).contains("insecure"));
    }
}
