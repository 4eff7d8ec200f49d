//! Which adapter drives a hand: the DLR/HIT Hand II's own for the built-in model, the generic
//! one (with optional TOML overrides) for any other URDF.

use std::path::Path;

use engine::HandModel;
use tasklib::adapter::Adapter;

use crate::error::{Error, Result};

/// The adapter for the hand `spec` names (`builtin:dlr_hit_hand` or a URDF path), whose model
/// is `model`. Overrides (`hand_toml`) always mean the generic adapter.
pub fn adapter_for(
    spec: &str,
    model: &HandModel,
    hand_toml: Option<&Path>,
) -> Result<Box<dyn Adapter>> {
    if spec == engine::builtin::DEFAULT_HAND && hand_toml.is_none() {
        let a = dlr_hit_hand::DlrHitHand::new().map_err(|e| Error::Adapter {
            hand: spec.to_string(),
            message: e.to_string(),
        })?;
        return Ok(Box::new(a));
    }
    let overrides = hand_toml
        .map(generic_urdf::Overrides::load)
        .transpose()
        .map_err(|e| Error::Adapter {
            hand: spec.to_string(),
            message: e.to_string(),
        })?;
    let a =
        generic_urdf::GenericUrdf::new(model, overrides.as_ref()).map_err(|e| Error::Adapter {
            hand: spec.to_string(),
            message: e.to_string(),
        })?;
    Ok(Box::new(a))
}
