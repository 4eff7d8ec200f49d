//! Where a finger touches: its tip point (the far end of its last shapes, or a flat tip's
//! leading face), the sphere cap of a round tip, and the links and shape points this uses.

use engine::model::{Geometry, HandModel};
use engine::taskspace::{Chain, MAX_CHAIN_DOF};
use engine::{Pose, Vec3};

use super::{FingerAnalysis, cap};

/// Far end of the finger's last shapes along its direction, in the leaf's frame.
pub(super) fn tip_point(
    model: &HandModel,
    poses: &[Pose],
    leaf: usize,
    path: &[usize],
) -> [f32; 3] {
    let Some(last_moving) = path.iter().rposition(|&j| model.joints[j].is_movable()) else {
        return [0.0; 3];
    };
    let first = path
        .iter()
        .position(|&j| model.joints[j].is_movable())
        .unwrap_or(0);
    let base =
        (poses[model.joints[path[first]].parent] * model.joints[path[first]].origin).translation;
    let links: Vec<usize> = path[last_moving..]
        .iter()
        .map(|&j| model.joints[j].child)
        .collect();
    // Along the finger: base → tip link; where the tip link's frame sits at the base (a
    // parallel gripper's jaw on its slide), base → the jaw's farthest shape point.
    let mut dir = poses[leaf].translation - base;
    if dir.length() < MIN_FINGER_LENGTH {
        dir = finger_points(model, poses, &links)
            .map(|w| w - base)
            .max_by(|a, b| a.length().total_cmp(&b.length()))
            .unwrap_or(Vec3::ZERO);
    }
    let dir = dir.normalize_or_zero();
    let mut best: Option<(f32, Vec3)> = None;
    for visual in [false, true] {
        for &l in &links {
            let shapes = if visual {
                &model.links[l].visuals
            } else {
                &model.links[l].collisions
            };
            for s in shapes {
                let pose = poses[l] * s.origin;
                for p in shape_points(&s.geometry) {
                    let w = pose.transform_point(p);
                    let d = w.dot(dir);
                    if best.is_none_or(|(b, _)| d > b) {
                        best = Some((d, w));
                    }
                }
            }
        }
        if best.is_some() {
            break;
        }
    }
    match best {
        Some((_, w)) if dir != Vec3::ZERO => poses[leaf].inverse_transform_point(w).to_array(),
        _ => [0.0; 3],
    }
}

/// A flat fingertip (a jaw, a pad) touches with its inner face, not its far corner: moves
/// `f`'s tip point to the centre of the face of its distal links that its closing motion
/// leads with.
pub(super) fn pad_point(
    model: &HandModel,
    poses: &[Pose],
    f: &mut FingerAnalysis,
    g: &(Vec3, Vec3, Chain),
    q: &[f32],
) {
    let (base, tip, chain) = g;
    let Some(leaf) = model.link_index(&f.tip_link) else {
        return;
    };
    let mut cols = [Vec3::ZERO; MAX_CHAIN_DOF];
    chain.tip(q, Some(&mut cols));
    let motion = f
        .closing
        .iter()
        .zip(&cols)
        .fold(Vec3::ZERO, |m, (c, col)| m + *col * *c)
        .normalize_or_zero();
    if motion == Vec3::ZERO || (*tip - *base).length() < MIN_FINGER_LENGTH {
        return;
    }
    let links = fingertip_links(model, leaf);
    let outer: Vec<Vec3> = finger_points(model, poses, &links).collect();
    let lead = outer.iter().map(|p| p.dot(motion)).fold(f32::MIN, f32::max);
    let face: Vec<Vec3> = outer
        .into_iter()
        .filter(|p| p.dot(motion) >= lead - PAD_BAND)
        .collect();
    if face.is_empty() {
        return;
    }
    let centre = face.iter().fold(Vec3::ZERO, |s, p| s + *p) / face.len() as f32;
    f.tip_point = poses[leaf].inverse_transform_point(centre).to_array();
    f.tip_centre = f.tip_point;
}

/// Points within this (m) of a pad's leading face belong to it.
const PAD_BAND: f32 = 0.001;

/// The links of a finger from its last moving joint down to `tip` (its distal phalanx and the
/// fixed links on it).
pub(crate) fn fingertip_links(model: &HandModel, tip: usize) -> Vec<usize> {
    let mut links = Vec::new();
    let mut l = tip;
    loop {
        links.push(l);
        let Some(j) = model.links[l].parent_joint else {
            break;
        };
        if model.joints[j].is_movable() || links.len() > model.links.len() {
            break;
        }
        l = model.joints[j].parent;
    }
    links
}

/// A finger whose tip link's frame is nearer its base than this (m) has its direction taken
/// from its shapes.
const MIN_FINGER_LENGTH: f32 = 0.002;

/// The collision shapes' points of `links` in the root frame (their visuals' if they have no
/// collision shapes).
fn finger_points<'a>(
    model: &'a HandModel,
    poses: &'a [Pose],
    links: &'a [usize],
) -> impl Iterator<Item = Vec3> + 'a {
    let collide = links.iter().any(|&l| !model.links[l].collisions.is_empty());
    links.iter().flat_map(move |&l| {
        let shapes = if collide {
            &model.links[l].collisions
        } else {
            &model.links[l].visuals
        };
        shapes.iter().flat_map(move |s| {
            let pose = poses[l] * s.origin;
            shape_points(&s.geometry)
                .into_iter()
                .map(move |p| pose.transform_point(p))
        })
    })
}

/// The sphere cap at a finger's tip point, if its shape there is round.
pub(super) fn tip_cap_of(
    model: &HandModel,
    poses: &[Pose],
    leaf: usize,
    path: &[usize],
    tip_point: [f32; 3],
) -> Option<cap::Cap> {
    let last_moving = path.iter().rposition(|&j| model.joints[j].is_movable())?;
    let joint = &model.joints[path[last_moving]];
    // Along the last phalanx: from its joint to the tip point.
    let base = (poses[joint.parent] * joint.origin).translation;
    let tip = poses[leaf].transform_point(Vec3::from_array(tip_point));
    let dir = (tip - base).normalize_or_zero();
    let links: Vec<usize> = path[last_moving..]
        .iter()
        .map(|&j| model.joints[j].child)
        .collect();
    cap::tip_cap(model, poses, &links, tip, dir)
}

/// Extreme points of a shape in its own frame (hull vertices; sampled for round shapes).
fn shape_points(g: &Geometry) -> Vec<Vec3> {
    let ring = |r: f32, z: f32| {
        (0..8).map(move |i| {
            let a = i as f32 * std::f32::consts::FRAC_PI_4;
            Vec3::new(r * a.cos(), r * a.sin(), z)
        })
    };
    match g {
        Geometry::Box { half_extents: h } => (0..8)
            .map(|i| {
                let s = |b: usize| if i & b == 0 { -1.0 } else { 1.0 };
                Vec3::new(h.x * s(1), h.y * s(2), h.z * s(4))
            })
            .collect(),
        Geometry::Cylinder { radius, length } => ring(*radius, length / 2.0)
            .chain(ring(*radius, -length / 2.0))
            .collect(),
        Geometry::Capsule { radius, length } => ring(*radius, length / 2.0)
            .chain(ring(*radius, -length / 2.0))
            .chain([
                Vec3::new(0.0, 0.0, length / 2.0 + radius),
                Vec3::new(0.0, 0.0, -length / 2.0 - radius),
            ])
            .collect(),
        Geometry::Sphere { radius } => [
            Vec3::X,
            Vec3::NEG_X,
            Vec3::Y,
            Vec3::NEG_Y,
            Vec3::Z,
            Vec3::NEG_Z,
        ]
        .map(|v| v * *radius)
        .to_vec(),
        Geometry::Mesh(m) => m.all_vertices().collect(),
    }
}
