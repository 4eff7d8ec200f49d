//! Bounded file reads and the input limits of the engine: every URDF, mesh and `package.xml`
//! the engine reads goes through [`read_bounded`], which reads at most `limit + 1` bytes, so a
//! huge file, `/dev/zero` or a FIFO that never ends is refused quickly instead of filling
//! memory.
//!
//! | input | limit |
//! |---|---|
//! | URDF file | [`MAX_URDF_BYTES`] (64 MiB) |
//! | links, joints | [`MAX_LINKS`], [`MAX_JOINTS`] (10,000 each) |
//! | XML elements nested in one another | [`MAX_XML_DEPTH`] (256) |
//! | XML nodes (elements, text, comments) | [`MAX_XML_NODES`] (500,000; a real hand has a few thousand) |
//! | mesh file (and a glTF's buffer) | [`MAX_MESH_BYTES`] (256 MiB) |
//! | `package.xml` | [`MAX_PACKAGE_XML_BYTES`] (1 MiB) |
//! | hand TOML (the generic adapter's overrides) | [`MAX_CONFIG_BYTES`] (1 MiB) |
//! | movable joints in one multibody (a chain off the palm) | [`crate::hand::MAX_MULTIBODY_DOFS`] |
//! | mimic joints following each other | [`MAX_MIMIC_DEPTH`] (32) |
//! | origin coordinates | ±[`MAX_COORDINATE_M`] (1000 m) |

use std::path::Path;

use tasklib::file::BoundedReadError;

use crate::error::{Error, Result};

/// Largest URDF file read (bytes): 64 MiB.
pub const MAX_URDF_BYTES: u64 = 64 << 20;
/// Largest mesh file (or glTF buffer) read (bytes): 256 MiB.
pub const MAX_MESH_BYTES: u64 = 256 << 20;
/// Largest `package.xml` read while resolving `package://` URIs (bytes): 1 MiB.
pub const MAX_PACKAGE_XML_BYTES: u64 = 1 << 20;
/// Largest configuration file (a hand TOML) read (bytes): 1 MiB.
pub const MAX_CONFIG_BYTES: u64 = 1 << 20;
/// Most `<link>` elements a URDF may have.
pub const MAX_LINKS: usize = 10_000;
/// Most `<joint>` elements a URDF may have.
pub const MAX_JOINTS: usize = 10_000;
/// Deepest nesting of XML elements in a URDF (a real one nests 5–6 deep).
pub const MAX_XML_DEPTH: usize = 256;
/// Most XML nodes (elements, text, comments) in a URDF.
pub const MAX_XML_NODES: u32 = 500_000;
/// Longest chain of mimic joints following mimic joints.
pub const MAX_MIMIC_DEPTH: usize = 32;
/// Largest magnitude of an origin coordinate (m).
pub const MAX_COORDINATE_M: f64 = 1000.0;

/// Reads the file at `path` (`what` names the kind in errors, e.g. `URDF`), refusing it with
/// [`Error::FileTooLarge`] when it holds more than `limit` bytes; only `limit + 1` bytes are
/// ever read.
pub fn read_bounded(path: &Path, what: &'static str, limit: u64) -> Result<Vec<u8>> {
    tasklib::file::read_bounded(path, limit).map_err(|e| match e {
        BoundedReadError::Io(source) => Error::Io {
            path: path.to_path_buf(),
            source,
        },
        BoundedReadError::TooLarge => Error::FileTooLarge {
            path: path.to_path_buf(),
            what,
            limit,
        },
    })
}

/// [`read_bounded`] for a UTF-8 text file.
pub fn read_text_bounded(path: &Path, what: &'static str, limit: u64) -> Result<String> {
    String::from_utf8(read_bounded(path, what, limit)?).map_err(|e| Error::NotUtf8 {
        path: path.to_path_buf(),
        what,
        offset: e.utf8_error().valid_up_to(),
    })
}

pub(crate) use tasklib::file::human_bytes;

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::*;

    #[test]
    fn reads_up_to_the_limit_and_refuses_more() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("x.urdf");
        std::fs::write(&p, "<robot/>").unwrap();
        assert_eq!(read_text_bounded(&p, "URDF", 8).unwrap(), "<robot/>");
        let e = read_text_bounded(&p, "URDF", 7).unwrap_err();
        assert!(matches!(e, Error::FileTooLarge { limit: 7, .. }), "{e:?}");
        assert!(e.to_string().contains("x.urdf"), "{e}");
        std::fs::write(&p, b"<r\xff/>").unwrap();
        let e = read_text_bounded(&p, "URDF", 100).unwrap_err();
        assert!(matches!(e, Error::NotUtf8 { offset: 2, .. }), "{e:?}");
        let p = Path::new("/dev/zero");
        if p.exists() {
            let e = read_bounded(p, "mesh", 1 << 16).unwrap_err();
            assert!(e.to_string().contains("larger than 64 KiB"), "{e}");
        }
    }
}
