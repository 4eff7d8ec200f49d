//! Built-in hands, embedded in the binary, and `builtin:NAME` hand specs.

use std::path::{Path, PathBuf};

use crate::error::{Error, Result};
use crate::model::HandModel;
use crate::urdf::{LoadOptions, load_file, load_str};

/// The URDF text of our DLR/HIT Hand II model (authored from published kinematics).
pub const DLR_HIT_HAND_URDF: &str = include_str!("../../assets/dlr_hit_hand/dlr_hit_hand.urdf");

/// The spec of the default hand.
pub const DEFAULT_HAND: &str = "builtin:dlr_hit_hand";

/// Names of the built-in hands (use as `builtin:NAME`).
pub const BUILTIN_NAMES: &[&str] = &["dlr_hit_hand"];

/// Loads the built-in DLR/HIT Hand II model.
pub fn dlr_hit_hand() -> Result<HandModel> {
    builtin("dlr_hit_hand")
}

/// Loads the built-in hand `name`.
pub fn builtin(name: &str) -> Result<HandModel> {
    match name {
        "dlr_hit_hand" => load_str(
            DLR_HIT_HAND_URDF,
            Path::new("builtin:dlr_hit_hand"),
            Path::new("."),
            &LoadOptions::default(),
        ),
        other => Err(Error::UnknownBuiltin(other.to_string())),
    }
}

/// Loads a hand from a spec: `builtin:NAME` or a path to a URDF file.
pub fn load_hand(spec: &str, options: &LoadOptions) -> Result<HandModel> {
    match spec.strip_prefix("builtin:") {
        Some(name) => builtin(name),
        None => load_file(&PathBuf::from(spec), options),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn builtin_hand_has_15_dof_and_5_couplings() -> Result<()> {
        let m = dlr_hit_hand()?;
        assert_eq!(m.dof_joints().len(), 15);
        assert_eq!(m.joints.iter().filter(|j| j.mimic.is_some()).count(), 5);
        assert!(m.mass_fallbacks.is_empty(), "{:?}", m.mass_fallbacks);
        assert!(m.warnings.is_empty(), "{:?}", m.warnings);
        Ok(())
    }

    #[test]
    fn unknown_builtin_is_an_error() {
        assert!(matches!(
            load_hand("builtin:nope", &LoadOptions::default()),
            Err(Error::UnknownBuiltin(_))
        ));
    }
}
