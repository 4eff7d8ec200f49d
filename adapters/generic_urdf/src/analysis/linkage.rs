//! Closed linkages written as branches: a parallel gripper's side (Robotiq-style) is a
//! four-bar, which a URDF, having no loops, writes as two branches from the palm — knuckle →
//! finger → fingertip pad, and an inner knuckle that only follows the first through mimic
//! couplings and whose far end meets it. Such a follower branch is part of the finger it
//! meets, not a finger of its own.

use engine::clearance::HandShapes;
use engine::kinematics::{Coupling, expand_dofs, forward_kinematics};
use engine::model::HandModel;
use engine::{Pose, Vec3};

use super::closing::mid_pose;
use super::tips::tip_point;
use super::{Candidate, rest_pose};

/// A follower branch whose far end stays within this share of the other branch's length of
/// that branch's shapes, at rest and half way through the joint ranges, closes a linkage with
/// it (a four-bar keeps it at its coupler's length, ~10–20 %; a gripper's opposite jaw is a
/// whole opening away once open).
const LINKAGE_GAP_SHARE: f32 = 0.25;

/// The joint a movable joint follows (itself when it is no mimic follower).
fn leader(model: &HandModel, j: usize) -> usize {
    model.resolved_mimic(j).map_or(j, |(l, _, _)| l)
}

/// A problem per mimic follower that never moves: its coupling drives it out of its own
/// limits over its leader's whole range, so it rests on a limit
/// ([`engine::kinematics::Coupling`]; the Schunk SVH left model's `left_hand_j5`, whose
/// multiplier has the right hand's sign, keeps that hand's ring and little fingers' palm part
/// flat).
pub(crate) fn pinned_followers(model: &HandModel) -> Vec<String> {
    (0..model.joints.len())
        .filter_map(|j| {
            let c = Coupling::of(model, j)?;
            let (joint, lead) = (&model.joints[j], &model.joints[c.leader]);
            let (from, to) = c.leader_range;
            let span = lead.upper - lead.lower;
            let moving = to.min(lead.upper) - from.max(lead.lower);
            let moves = joint.is_movable() && lead.is_movable() && span.is_finite();
            if !moves || moving > Coupling::ROUNDING * span {
                return None;
            }
            Some(format!(
                "joint `{}` never moves: its mimic coupling ({} × `{}`) would drive it out of its \
                 limits [{}, {}] over the whole range [{}, {}] of `{}`, so it rests at {}",
                joint.name,
                c.multiplier,
                lead.name,
                joint.lower,
                joint.upper,
                lead.lower,
                lead.upper,
                lead.name,
                c.position(0.5 * (lead.lower + lead.upper))
            ))
        })
        .collect()
}

/// A branch's moving links (below its first movable joint).
fn moving_links(model: &HandModel, c: &Candidate) -> Vec<usize> {
    let first = c
        .path
        .iter()
        .position(|&j| model.joints[j].is_movable())
        .unwrap_or(c.path.len());
    c.path[first..]
        .iter()
        .map(|&j| model.joints[j].child)
        .collect()
}

/// A branch's base (its first movable joint) and far end at `poses`.
fn ends(model: &HandModel, poses: &[Pose], c: &Candidate) -> Option<(Vec3, Vec3)> {
    let &first = c.movable.first()?;
    let joint = &model.joints[first];
    let base = (poses[joint.parent] * joint.origin).translation;
    let tip =
        poses[c.leaf].transform_point(Vec3::from_array(tip_point(model, poses, c.leaf, &c.path)));
    Some((base, tip))
}

/// Drops from `candidates` each branch that closes a linkage with another (every movable joint
/// of it a mimic follower of that one's joints, its far end meeting that one's shapes at rest
/// and half way); returns, per kept candidate, the links of the branches merged into it.
pub(super) fn merge_linkages(
    model: &HandModel,
    candidates: &mut Vec<Candidate>,
) -> Vec<Vec<usize>> {
    let shapes = HandShapes::new(model);
    let poses: Vec<Vec<Pose>> = [rest_pose(model), mid_pose(model)]
        .iter()
        .map(|q| forward_kinematics(model, &expand_dofs(model, q), Pose::IDENTITY))
        .collect();
    let n = candidates.len();
    let mut into: Vec<Option<usize>> = vec![None; n];
    for a in 0..n {
        let ca = &candidates[a];
        let follows_only = ca
            .movable
            .iter()
            .all(|&j| model.resolved_mimic(j).is_some());
        if !follows_only {
            continue;
        }
        let target = (0..n).find(|&b| {
            let cb = &candidates[b];
            if b == a || into[b].is_some() {
                return false;
            }
            let leaders: Vec<usize> = cb.movable.iter().map(|&j| leader(model, j)).collect();
            if !ca
                .movable
                .iter()
                .all(|&j| leaders.contains(&leader(model, j)))
            {
                return false;
            }
            let links = moving_links(model, cb);
            poses.iter().all(|p| {
                let (Some((base_a, tip_a)), Some((base_b, tip_b))) =
                    (ends(model, p, ca), ends(model, p, cb))
                else {
                    return false;
                };
                let length_b = (tip_b - base_b).length();
                length_b >= (tip_a - base_a).length()
                    && shapes
                        .distance_to(p, tip_a, &links)
                        .is_some_and(|d| d <= LINKAGE_GAP_SHARE * length_b)
            })
        });
        into[a] = target;
    }
    let mut merged: Vec<Vec<usize>> = vec![Vec::new(); n];
    for a in 0..n {
        if let Some(b) = into[a] {
            let links = moving_links(model, &candidates[a]);
            merged[b].extend(links);
        }
    }
    let mut keep = into.iter().map(Option::is_none);
    let mut kept_merged = Vec::new();
    let mut i = 0;
    candidates.retain(|_| {
        let k = keep.next().unwrap_or(true);
        if k {
            kept_merged.push(std::mem::take(&mut merged[i]));
        }
        i += 1;
        k
    });
    kept_merged
}
