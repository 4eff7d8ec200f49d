//! The optional hand TOML: overrides of the automatic analysis ([`crate::analysis`]).
//!
//! Every key is optional; what is given replaces what the analysis would find:
//!
//! ```toml
//! palm = "right_palm_link"          # the palm link (reported; the task space uses the root)
//! palm_normal = [1.0, 0.0, 0.0]     # out of the palm, in the root frame
//! thumb = "thumb"                   # which finger opposes the others (a finger name)
//!
//! [[finger]]                         # when any is given, these are the fingers
//! name = "thumb"
//! tip_link = "right_thumb_distal_link"
//! tip_point = [0.0, 0.0, 0.03]      # contact point in the tip link's frame (m), optional
//! ```
//!
//! Errors name the file and the field ([`crate::Error::Override`]).

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};

/// One finger given in the TOML.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FingerOverride {
    /// The finger's name (unique).
    pub name: String,
    /// Its tip link; the chain runs from the root to it.
    pub tip_link: String,
    /// Contact point in the tip link's frame (m); automatic when absent.
    #[serde(default)]
    pub tip_point: Option<[f32; 3]>,
}

/// The hand TOML's content.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Overrides {
    /// Where the overrides came from (for error messages); not part of the TOML.
    #[serde(skip)]
    pub file: PathBuf,
    /// The palm link.
    #[serde(default)]
    pub palm: Option<String>,
    /// The palm normal in the root frame.
    #[serde(default)]
    pub palm_normal: Option<[f32; 3]>,
    /// The thumb's finger name.
    #[serde(default)]
    pub thumb: Option<String>,
    /// The fingers (replacing the automatic ones when non-empty).
    #[serde(default, rename = "finger")]
    pub fingers: Vec<FingerOverride>,
}

impl Overrides {
    /// Parses TOML text; `file` names its origin in errors.
    pub fn parse(text: &str, file: &Path) -> Result<Self> {
        let mut o: Overrides = toml::from_str(text).map_err(|e| Error::Toml {
            file: file.to_path_buf(),
            message: e.to_string(),
        })?;
        o.file = file.to_path_buf();
        if let Some(n) = o.palm_normal
            && (n.iter().any(|v| !v.is_finite()) || n.iter().all(|v| *v == 0.0))
        {
            return Err(o.error("palm_normal", "must be a finite, non-zero vector"));
        }
        for (i, f) in o.fingers.iter().enumerate() {
            if f.name.trim().is_empty() {
                return Err(o.error(&format!("finger[{i}].name"), "must not be empty"));
            }
            if o.fingers[..i].iter().any(|g| g.name == f.name) {
                return Err(o.error(
                    &format!("finger[{i}].name"),
                    &format!("`{}` is given twice", f.name),
                ));
            }
            if f.tip_point
                .is_some_and(|p| p.iter().any(|v| !v.is_finite()))
            {
                return Err(o.error(&format!("finger[{i}].tip_point"), "must be finite"));
            }
        }
        Ok(o)
    }

    /// Reads (at most [`engine::file::MAX_CONFIG_BYTES`], so `/dev/zero` is refused at once)
    /// and parses the TOML file at `path`.
    pub fn load(path: &Path) -> Result<Self> {
        let text =
            engine::file::read_text_bounded(path, "hand TOML", engine::file::MAX_CONFIG_BYTES)?;
        Self::parse(&text, path)
    }

    /// An [`Error::Override`] naming this file and `field`.
    pub fn error(&self, field: &str, message: &str) -> Error {
        Error::Override {
            file: self.file.clone(),
            field: field.to_string(),
            message: message.to_string(),
        }
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;

    #[test]
    fn parses_every_key_and_names_file_and_field_in_errors() {
        let text = "palm = \"palm\"\nthumb = \"t\"\npalm_normal = [1.0, 0.0, 0.0]\n\
                    [[finger]]\nname = \"t\"\ntip_link = \"thumb_tip\"\ntip_point = [0.0, 0.0, 0.01]\n";
        let o = Overrides::parse(text, Path::new("hand.toml")).unwrap();
        assert_eq!(o.fingers.len(), 1);
        assert_eq!(o.thumb.as_deref(), Some("t"));
        let e = Overrides::parse("thum = 1", Path::new("hand.toml")).unwrap_err();
        assert!(e.to_string().contains("hand.toml"), "{e}");
        let dup = "[[finger]]\nname = \"a\"\ntip_link = \"x\"\n[[finger]]\nname = \"a\"\ntip_link = \"y\"\n";
        let e = Overrides::parse(dup, Path::new("h.toml")).unwrap_err();
        let s = e.to_string();
        assert!(s.contains("h.toml") && s.contains("finger[1].name"), "{s}");
        let e = Overrides::parse("palm_normal = [0.0, 0.0, 0.0]", Path::new("h.toml")).unwrap_err();
        assert!(e.to_string().contains("palm_normal"), "{e}");
    }
}
