//! Forward kinematics and positional Jacobians of a [`HandModel`], independent of the
//! simulation (for adapters: grasp frames, IK).

use rapier3d::math::{Pose, Vec3};

use crate::model::{HandModel, JointKind};

/// Expands independent DoF values (in [`HandModel::dof_joints`] order) into one position per
/// model joint: followers from their mimic law, fixed joints 0, locked joints at their value.
pub fn expand_dofs(model: &HandModel, dofs: &[f32]) -> Vec<f32> {
    let mut q = vec![0.0f32; model.joints.len()];
    for (k, j) in model.dof_joints().into_iter().enumerate() {
        q[j] = dofs.get(k).copied().unwrap_or(0.0);
    }
    for (j, joint) in model.joints.iter().enumerate() {
        if joint.locked {
            q[j] = joint.lower;
        }
    }
    for j in 0..model.joints.len() {
        if let Some((l, m, o)) = model.resolved_mimic(j) {
            q[j] = m * q[l] + o;
        }
    }
    q
}

/// World pose of every link for joint positions `q` (one per model joint), the root at `base`.
pub fn forward_kinematics(model: &HandModel, q: &[f32], base: Pose) -> Vec<Pose> {
    let mut poses = vec![base; model.links.len()];
    for l in model.links_topological() {
        if let Some(j) = model.links[l].parent_joint {
            let joint = &model.joints[j];
            poses[l] = poses[joint.parent] * joint.child_pose(q.get(j).copied().unwrap_or(0.0));
        }
    }
    poses
}

/// Positional Jacobian of point `p_link` (in link `link`'s frame) with respect to the
/// independent DoF: column `k` is `∂p/∂q_k` in world coordinates (mimic chains included).
pub fn point_jacobian(
    model: &HandModel,
    dofs: &[f32],
    base: Pose,
    link: usize,
    p_link: Vec3,
) -> Vec<Vec3> {
    let q = expand_dofs(model, dofs);
    let poses = forward_kinematics(model, &q, base);
    let p = poses[link].transform_point(p_link);
    let dof_joints = model.dof_joints();
    let mut cols = vec![Vec3::ZERO; dof_joints.len()];
    // Walk up from the link; each joint contributes to its own DoF (or its leader's).
    let mut l = link;
    while let Some(j) = model.links[l].parent_joint {
        let joint = &model.joints[j];
        let (dof_joint, gain) = match model.resolved_mimic(j) {
            Some((leader, m, _)) => (leader, m),
            None => (j, 1.0),
        };
        if joint.is_movable()
            && let Some(k) = dof_joints.iter().position(|&d| d == dof_joint)
        {
            // The joint frame in the world at the current q: parent pose · origin.
            let frame = poses[joint.parent] * joint.origin;
            let axis = frame.rotation * joint.axis;
            let col = match joint.kind {
                JointKind::Prismatic => axis,
                _ => axis.cross(p - frame.translation),
            };
            cols[k] += col * gain;
        }
        l = joint.parent;
    }
    cols
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn jacobian_matches_finite_differences() -> crate::Result<()> {
        let m = crate::builtin::dlr_hit_hand()?;
        let tip = m.link_index("index_tip").unwrap_or(0);
        let n = m.dof_joints().len();
        let dofs: Vec<f32> = (0..n).map(|i| 0.1 + 0.03 * i as f32).collect();
        let jac = point_jacobian(&m, &dofs, Pose::IDENTITY, tip, Vec3::ZERO);
        let f = |d: &[f32]| {
            forward_kinematics(&m, &expand_dofs(&m, d), Pose::IDENTITY)[tip].translation
        };
        for k in 0..n {
            let mut d = dofs.clone();
            d[k] += 1e-3;
            let num = (f(&d) - f(&dofs)) / 1e-3;
            assert!(
                (num - jac[k]).length() < 2e-3,
                "dof {k}: {num:?} vs {:?}",
                jac[k]
            );
        }
        Ok(())
    }
}
