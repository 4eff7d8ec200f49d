//! The generic joint map on the built-in DLR/HIT Hand II model, analysed as any URDF.
#![allow(clippy::unwrap_used)]

use super::*;
use crate::analysis::rest_pose;

fn map() -> (HandModel, JointMap, Vec<f32>) {
    let model = engine::builtin::dlr_hit_hand().unwrap();
    let analysis = crate::analysis::require_fingers(&model, None).unwrap();
    let open = rest_pose(&model);
    let map = JointMap::new(&model, &analysis.fingers, &open);
    (model, map, open)
}

fn dof(model: &HandModel, name: &str) -> usize {
    let dofs = model.dof_joints();
    dofs.iter()
        .position(|&j| model.joints[j].name == name)
        .unwrap()
}

#[test]
fn flexion_maps_one_to_one_and_is_clamped() {
    let (model, map, open) = map();
    let mut angles = [0.0f32; 22];
    angles[glove::INDEX_MCP] = 0.7;
    angles[glove::INDEX_MCP + 1] = 0.4;
    angles[glove::MIDDLE_MCP] = 9.0;
    angles[glove::THUMB_MCP] = f32::NAN;
    let q = map.targets(&angles, &open);
    assert!((q[dof(&model, "index_mcp")] - 0.7).abs() < 1e-6);
    assert!((q[dof(&model, "index_pip")] - 0.4).abs() < 1e-6);
    let mcp = &model.joints[model.joint_index("middle_mcp").unwrap()];
    assert_eq!(q[dof(&model, "middle_mcp")], mcp.upper, "clamped");
    assert_eq!(q[dof(&model, "thumb_mcp")], open[dof(&model, "thumb_mcp")]);
    assert_eq!(
        map.targets(&[0.0; 22], &open),
        open,
        "a flat glove is the open hand"
    );
}

#[test]
fn spread_turns_the_index_and_little_finger_away_from_the_middle() {
    let (model, map, open) = map();
    let mut angles = [0.0f32; 22];
    angles[glove::MIDDLE_INDEX_ABD] = 0.2;
    angles[glove::RING_MIDDLE_ABD] = 0.2;
    angles[glove::PINKIE_RING_ABD] = 0.2;
    let q = map.targets(&angles, &open);
    // The DLR/HIT Hand II's abduction turns a finger towards the little finger when positive.
    assert!((q[dof(&model, "index_abd")] + 0.1).abs() < 1e-5, "{q:?}");
    assert!((q[dof(&model, "ring_abd")] - 0.1).abs() < 1e-5);
    assert!((q[dof(&model, "little_abd")] - 0.2).abs() < 1e-5);
    assert_eq!(
        q[dof(&model, "middle_abd")],
        0.0,
        "the middle finger does not spread"
    );
}

#[test]
fn fingers_take_the_glove_digits_by_name_or_from_the_thumb_outwards() {
    let (model, _, _) = map();
    let analysis = crate::analysis::require_fingers(&model, None).unwrap();
    let d = digits(&analysis.fingers);
    let named: Vec<(String, Option<usize>)> = analysis
        .fingers
        .iter()
        .map(|f| f.name.clone())
        .zip(d)
        .collect();
    for (name, digit) in &named {
        let want = ["thumb", "index", "middle", "ring", "little"]
            .iter()
            .position(|n| name.contains(n));
        assert_eq!(*digit, want, "{named:?}");
    }
    // Unnamed and without a thumb: the first finger takes the glove's thumb.
    let mut anon = analysis.fingers;
    for (i, f) in anon.iter_mut().enumerate() {
        f.name = format!("f{i}");
        f.is_thumb = false;
    }
    anon.truncate(3);
    assert_eq!(digits(&anon), vec![Some(0), Some(1), Some(2)]);
}
