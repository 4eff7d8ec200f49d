//! Closing directions, open poses and the palm normal of analysed fingers.

use engine::kinematics::{expand_dofs, forward_kinematics};
use engine::model::HandModel;
use engine::taskspace::{Chain, MAX_CHAIN_DOF};
use engine::{Pose, Vec3};

use super::{FingerAnalysis, rest_pose};

/// The grasp centre: the mean of the thumb's tip and the others' mean tip (or of all tips).
fn grasp_centre(geometry: &[(Vec3, Vec3, Chain)], thumb: Option<usize>) -> Vec3 {
    let n = geometry.len().max(1) as f32;
    let all = geometry.iter().fold(Vec3::ZERO, |s, g| s + g.1) / n;
    match thumb {
        Some(t) if geometry.len() > 1 => {
            let others = (all * n - geometry[t].1) / (n - 1.0);
            (others + geometry[t].1) / 2.0
        }
        _ => all,
    }
}

pub(super) fn closing_directions(
    model: &HandModel,
    fingers: &mut [FingerAnalysis],
    geometry: &[(Vec3, Vec3, Chain)],
    thumb: Option<usize>,
    rest: &[f32],
) {
    closing_at(model, fingers, geometry, thumb, rest, None);
    // Fingers that meet at rest (a closed parallel gripper): look again half open.
    let stuck: Vec<usize> = (0..fingers.len())
        .filter(|&i| fingers[i].closing.iter().all(|c| *c == 0.0))
        .collect();
    if !stuck.is_empty() {
        closing_at(
            model,
            fingers,
            geometry,
            thumb,
            &mid_pose(model),
            Some(&stuck),
        );
    }
}

/// Fingertips nearer each other than this (m) at rest are closed on each other.
const TIPS_MEET: f32 = 0.01;

/// A DoF at the end of its range at rest closes into the range: were it to close beyond the
/// end, the finger could not close at all. Only fingers that rest closed on another (a
/// parallel gripper's jaws, touching at 0) close towards their rest value, and open from the
/// other end. Flips a closing direction read the other way (the Ability hand's index, whose
/// tip at rest moves away from the grasp centre as it starts to flex).
pub(super) fn into_the_range(
    model: &HandModel,
    fingers: &mut [FingerAnalysis],
    geometry: &[(Vec3, Vec3, Chain)],
    poses: &[Pose],
) {
    let dof_joints = model.dof_joints();
    let tips: Vec<Option<Vec3>> = fingers
        .iter()
        .map(|f| {
            let leaf = model.link_index(&f.tip_link)?;
            Some(poses[leaf].transform_point(Vec3::from_array(f.tip_point)))
        })
        .collect();
    for (i, (f, (_, _, chain))) in fingers.iter_mut().zip(geometry).enumerate() {
        let closed_on_another = tips.iter().enumerate().any(|(k, t)| {
            k != i && matches!((t, tips[i]), (Some(a), Some(b)) if (*a - b).length() < TIPS_MEET)
        });
        if closed_on_another {
            continue;
        }
        for (m, &k) in chain.dofs().iter().enumerate() {
            let j = &model.joints[dof_joints[k]];
            let rest = 0.0f32.max(j.lower).min(j.upper);
            let c = f.closing[m];
            let closed_end = if c > 0.0 { j.upper } else { j.lower };
            if c != 0.0 && (rest - closed_end).abs() < 1e-6 && j.upper > j.lower {
                f.closing[m] = -c;
                f.open[m] = rest;
            }
        }
    }
}

/// The DoF values half way through each range (the rest value where a range is unbounded).
pub(super) fn mid_pose(model: &HandModel) -> Vec<f32> {
    model
        .dof_joints()
        .iter()
        .zip(rest_pose(model))
        .map(|(&j, r)| {
            let (lo, hi) = (model.joints[j].lower, model.joints[j].upper);
            if lo.is_finite() && hi.is_finite() {
                (lo + hi) / 2.0
            } else {
                r
            }
        })
        .collect()
}

fn closing_at(
    model: &HandModel,
    fingers: &mut [FingerAnalysis],
    geometry: &[(Vec3, Vec3, Chain)],
    thumb: Option<usize>,
    q: &[f32],
    only: Option<&[usize]>,
) {
    let poses = forward_kinematics(model, &expand_dofs(model, q), Pose::IDENTITY);
    let moved: Vec<(Vec3, Vec3, Chain)> = geometry
        .iter()
        .map(|(_, _, c)| (c.base(q), c.tip(q, None), c.clone()))
        .collect();
    let centre = grasp_centre(&moved, thumb);
    let dof_joints = model.dof_joints();
    for (i, (f, (_, tip, chain))) in fingers.iter_mut().zip(&moved).enumerate() {
        if only.is_some_and(|o| !o.contains(&i)) {
            continue;
        }
        let mut cols = [Vec3::ZERO; MAX_CHAIN_DOF];
        chain.tip(q, Some(&mut cols));
        let towards = (centre - *tip).normalize_or_zero();
        // Flexion joints share one axis direction; abduction is across it.
        let axes: Vec<(Vec3, bool)> = chain
            .dofs()
            .iter()
            .map(|&k| {
                let j = &model.joints[dof_joints[k]];
                (
                    (poses[j.parent] * j.origin).rotation * j.axis,
                    j.is_prismatic(),
                )
            })
            .collect();
        let along = |m: usize| cols[m].dot(towards);
        let closes = |m: usize| along(m).abs() > 0.05 * cols[m].length();
        let members = |i: usize| -> Vec<usize> {
            (0..axes.len())
                .filter(|&m| axes[m].1 == axes[i].1 && axes[m].0.dot(axes[i].0).abs() > 0.9)
                .collect()
        };
        // The DoF nearest the tip flexes the finger (a spread or opposition DoF sits at its
        // base), so its axis names the flexion group; else the largest group that reaches most.
        let last = axes.len().checked_sub(1).filter(|&m| closes(m));
        let group = match last {
            Some(m) => members(m),
            None => (0..axes.len())
                .map(|i| {
                    let g = members(i);
                    let reach: f32 = g.iter().map(|&m| along(m).abs()).sum();
                    (g, reach)
                })
                .max_by(|a, b| a.0.len().cmp(&b.0.len()).then(a.1.total_cmp(&b.1)))
                .map(|g| g.0)
                .unwrap_or_default(),
        };
        for (m, c) in f.closing.iter_mut().enumerate() {
            let a = along(m);
            *c = if group.contains(&m) && closes(m) {
                a.signum()
            } else {
                0.0
            };
        }
        // Open: the rest value, unless that is where the joint closes to (then the far end).
        for (m, &k) in chain.dofs().iter().enumerate() {
            let j = &model.joints[dof_joints[k]];
            let r = 0.0f32.max(j.lower).min(j.upper);
            let c = f.closing[m];
            let closed_end = if c > 0.0 { j.upper } else { j.lower };
            f.open[m] = if c != 0.0 && (r - closed_end).abs() < 1e-6 {
                if c > 0.0 { j.lower } else { j.upper }
            } else {
                r
            };
        }
    }
}

pub(super) fn palm_normal(
    fingers: &[FingerAnalysis],
    geometry: &[(Vec3, Vec3, Chain)],
    thumb: Option<usize>,
    q: &[f32],
) -> Vec3 {
    let mut motion = Vec3::ZERO;
    let mut along = Vec3::ZERO;
    for (i, (f, (base, tip, chain))) in fingers.iter().zip(geometry).enumerate() {
        if Some(i) == thumb {
            continue;
        }
        let mut cols = [Vec3::ZERO; MAX_CHAIN_DOF];
        chain.tip(q, Some(&mut cols));
        for (c, col) in f.closing.iter().zip(&cols) {
            motion += *col * *c;
        }
        along += (*tip - *base).normalize_or_zero();
    }
    let along = along.normalize_or_zero();
    let n = motion - along * motion.dot(along);
    if n.length() > 1e-9 {
        n.normalize()
    } else if motion.length() > 1e-9 {
        motion.normalize()
    } else {
        Vec3::X
    }
}
