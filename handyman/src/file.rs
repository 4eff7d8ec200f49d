//! Bounded file reads: every file HandyMan reads (traces, configuration, calibration) goes
//! through [`read_text`], which reads at most `limit + 1` bytes, so a huge file, `/dev/zero`
//! or a FIFO that never ends is refused quickly instead of filling memory.

use std::path::Path;

use tasklib::file::BoundedReadError;

use crate::error::{Error, Result};

/// Largest configuration file (`handyman.toml`, a glove calibration) read: 1 MiB.
pub const MAX_CONFIG_BYTES: u64 = 1 << 20;

/// Reads the UTF-8 text file at `path`, refusing it with [`Error::FileTooLarge`] when it holds
/// more than `limit` bytes (only `limit + 1` bytes are ever read).
pub fn read_text(path: &Path, limit: u64) -> Result<String> {
    let bytes = tasklib::file::read_bounded(path, limit).map_err(|e| match e {
        BoundedReadError::Io(source) => Error::Io {
            path: path.to_path_buf(),
            source,
        },
        BoundedReadError::TooLarge => Error::FileTooLarge {
            path: path.to_path_buf(),
            limit,
        },
    })?;
    String::from_utf8(bytes).map_err(|e| Error::NotUtf8 {
        path: path.to_path_buf(),
        offset: e.utf8_error().valid_up_to(),
    })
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
        assert_eq!(read_text(&p, 10).unwrap(), "0123456789");
        let e = read_text(&p, 9).unwrap_err();
        assert!(matches!(e, Error::FileTooLarge { limit: 9, .. }), "{e:?}");
        assert!(e.to_string().contains("f.txt"), "{e}");
        std::fs::write(&p, b"ab\xffcd").unwrap();
        let e = read_text(&p, 10).unwrap_err();
        assert!(matches!(e, Error::NotUtf8 { offset: 2, .. }), "{e:?}");
    }

    #[test]
    fn dev_zero_is_refused_quickly() {
        let p = Path::new("/dev/zero");
        if p.exists() {
            let e = read_text(p, 1 << 16).unwrap_err();
            assert!(matches!(e, Error::FileTooLarge { .. }), "{e:?}");
        }
    }
}
