//! Shared helpers for the end-to-end tests in `tests/headless/tests/`.

use std::path::{Path, PathBuf};

use engine::{HandModel, ObjectId, ObjectSpec, Sim, SimConfig, Vec3};

/// The shared URDF hand corpus from `TASKMAN_HAND_CORPUS`, if set. A relative value is relative
/// to the workspace root (cargo runs integration tests in the crate's own directory).
pub fn corpus_dir() -> Option<PathBuf> {
    let p = PathBuf::from(std::env::var_os("TASKMAN_HAND_CORPUS")?);
    if p.is_absolute() {
        return Some(p);
    }
    Some(Path::new(env!("CARGO_MANIFEST_DIR")).join("../..").join(p))
}

/// The built-in DLR/HIT hand in zero gravity with the 5 cm, 0.1 kg box where its thumb, index
/// and middle close on it ([`engine::builtin::DLR_BOX_GRASP`]): the scene the adapter tests
/// grasp in.
pub fn builtin_box_scene() -> engine::Result<(HandModel, Sim, ObjectId)> {
    let model = engine::builtin::dlr_hit_hand()?;
    let config = SimConfig {
        gravity: Vec3::ZERO,
        ..SimConfig::default()
    };
    let mut sim = Sim::new(&model, &config)?;
    let grasp = engine::builtin::DLR_BOX_GRASP;
    let object = sim.add_object(&ObjectSpec::cube("box", grasp.size, 0.1, grasp.pose()));
    Ok((model, sim, object))
}
