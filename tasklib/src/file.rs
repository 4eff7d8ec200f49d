//! Bounded file reads, one place for every crate: at most `limit + 1` bytes are read, so a
//! huge file, `/dev/zero` or a FIFO that never ends is refused at once instead of filling
//! memory. Each crate maps the outcome into its own error (naming the file and its limit).

use std::io::Read as _;
use std::path::Path;

use thiserror::Error;

/// Why a bounded read failed.
#[derive(Debug, Error)]
pub enum BoundedReadError {
    /// The file could not be opened or read.
    #[error(transparent)]
    Io(#[from] std::io::Error),
    /// It holds more than the limit.
    #[error("larger than the limit")]
    TooLarge,
}

/// The bytes of the file at `path`, or [`BoundedReadError::TooLarge`] when it holds more than
/// `limit` bytes (only `limit + 1` are ever read).
pub fn read_bounded(path: &Path, limit: u64) -> Result<Vec<u8>, BoundedReadError> {
    let file = std::fs::File::open(path)?;
    let mut bytes = Vec::new();
    file.take(limit.saturating_add(1)).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > limit {
        return Err(BoundedReadError::TooLarge);
    }
    Ok(bytes)
}

/// `n` bytes as a short text (`64 MiB`, `16 KiB`, `12 bytes`).
pub fn human_bytes(n: u64) -> String {
    if n >= 1 << 20 && n.is_multiple_of(1 << 20) {
        format!("{} MiB", n >> 20)
    } else if n >= 1 << 10 && n.is_multiple_of(1 << 10) {
        format!("{} KiB", n >> 10)
    } else {
        format!("{n} bytes")
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::*;

    #[test]
    fn reads_up_to_the_limit_and_refuses_more() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("f.txt");
        std::fs::write(&p, "0123456789").unwrap();
        assert_eq!(read_bounded(&p, 10).unwrap(), b"0123456789");
        assert!(matches!(
            read_bounded(&p, 9),
            Err(BoundedReadError::TooLarge)
        ));
        assert!(matches!(
            read_bounded(&dir.path().join("none"), 9),
            Err(BoundedReadError::Io(_))
        ));
        if Path::new("/dev/zero").exists() {
            assert!(matches!(
                read_bounded(Path::new("/dev/zero"), 1 << 16),
                Err(BoundedReadError::TooLarge)
            ));
        }
        assert_eq!(human_bytes(64 << 20), "64 MiB");
        assert_eq!(human_bytes(16 << 10), "16 KiB");
        assert_eq!(human_bytes(12), "12 bytes");
    }
}
