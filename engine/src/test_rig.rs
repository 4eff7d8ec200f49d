//! The rig the engine's unit tests share.

use crate::{Result, Sim, SimConfig, Vec3};

/// The built-in DLR/HIT Hand II simulated without gravity.
pub(crate) fn weightless_builtin() -> Result<Sim> {
    let m = crate::builtin::dlr_hit_hand()?;
    Sim::new(
        &m,
        &SimConfig {
            gravity: Vec3::ZERO,
            ..SimConfig::default()
        },
    )
}
