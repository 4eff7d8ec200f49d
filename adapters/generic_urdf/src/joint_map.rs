//! The joint-space baseline on any analysed hand: the calibrated glove's joint angles mapped
//! directly onto the detected fingers' joints (the paper's comparison, Sec. V-B).
//!
//! - The glove's thumb drives the detected thumb, its index, middle, ring and little fingers
//!   the other fingers — matched by name where the URDF names them, else nearest the thumb
//!   first (a hand without a thumb gives its first finger the glove's thumb, so a three- or
//!   four-finger claw closes with the operator's thumb, index and middle fingers).
//! - A finger's closing DoF (palm to tip) take the glove finger's MCP, PIP and DIP flexion (a
//!   one-joint finger the mean of MCP and PIP; the thumb's rotation first when it has three or
//!   more), one to one in radians along the closing direction from the open pose; a
//!   prismatic DoF moves the same share of its stroke as the flexion is of a full 90°.
//! - A finger's non-closing DoF is its spread: the glove's between-finger abduction, split as
//!   the DLR/HIT Hand II's map splits it (index half the index–middle spread, ring half the
//!   ring–middle, little half of both), turned away from the other fingers; each of the
//!   thumb's takes the glove's thumb rotation, turned towards them.
//! - A DoF shared by several fingers is driven by the first that maps it (the thumb first);
//!   every target is clamped into its joint's limits; unmapped DoF stay open.

use engine::kinematics::{expand_dofs, forward_kinematics};
use engine::{HandModel, Pose, Vec3};

use crate::findings::FingerAnalysis;

/// Glove channel indices (CyberGlove order, `handyman::glove::sample::Sensor`).
mod glove {
    pub const THUMB_ROTATE: usize = 0;
    pub const THUMB_MCP: usize = 1;
    pub const THUMB_IP: usize = 2;
    pub const INDEX_MCP: usize = 4;
    pub const MIDDLE_MCP: usize = 7;
    pub const MIDDLE_INDEX_ABD: usize = 10;
    pub const RING_MCP: usize = 11;
    pub const RING_MIDDLE_ABD: usize = 14;
    pub const PINKIE_MCP: usize = 15;
    pub const PINKIE_RING_ABD: usize = 18;
}

/// Flexion (rad) that moves a prismatic DoF through its whole stroke.
const FULL_FLEXION: f32 = std::f32::consts::FRAC_PI_2;
/// Trial step (rad or m) to find which way a spread DoF turns a fingertip.
const PROBE: f32 = 0.05;

/// One model DoF's source: `open + sign · gain · Σ weight·glove`, clamped to `[lower, upper]`.
#[derive(Debug, Clone, PartialEq)]
pub struct DofSource {
    /// Model DoF index (command order).
    pub dof: usize,
    /// Glove channels and their weights.
    pub glove: Vec<(usize, f32)>,
    /// The DoF's open value.
    pub open: f32,
    /// +1 or −1: the direction a positive glove angle moves it.
    pub sign: f32,
    /// Target per radian of glove angle (1 for a revolute joint).
    pub gain: f32,
    /// Joint limits.
    pub lower: f32,
    /// Joint limits.
    pub upper: f32,
}

/// A glove-to-joint map for one hand (see the module docs).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct JointMap {
    /// One source per mapped DoF.
    pub sources: Vec<DofSource>,
}

/// The glove digit of a finger: 0 thumb, 1 index, 2 middle, 3 ring, 4 little.
fn digit_by_name(name: &str) -> Option<usize> {
    let n = name.to_ascii_lowercase();
    [
        (1, "index"),
        (1, "first"),
        (1, "fore"),
        (2, "middle"),
        (3, "ring"),
        (4, "little"),
        (4, "pinky"),
        (4, "pinkie"),
    ]
    .into_iter()
    .find(|(_, w)| n.contains(w))
    .map(|(d, _)| d)
}

/// Assigns each finger (analysis order) a glove digit (see the module docs).
fn digits(fingers: &[FingerAnalysis]) -> Vec<Option<usize>> {
    let mut out = vec![None; fingers.len()];
    let thumb = fingers.iter().position(|f| f.is_thumb);
    if let Some(t) = thumb {
        out[t] = Some(0);
    }
    let others: Vec<usize> = (0..fingers.len()).filter(|&i| Some(i) != thumb).collect();
    let named: Vec<Option<usize>> = others
        .iter()
        .map(|&i| digit_by_name(&fingers[i].name))
        .collect();
    let distinct = {
        let mut d: Vec<usize> = named.iter().flatten().copied().collect();
        d.sort_unstable();
        d.dedup();
        d.len() == others.len()
    };
    if distinct {
        for (&i, d) in others.iter().zip(&named) {
            out[i] = *d;
        }
        return out;
    }
    let mut order = others;
    if let Some(t) = thumb {
        let base = Vec3::from_array(fingers[t].base);
        order.sort_by(|&a, &b| {
            let da = Vec3::from_array(fingers[a].base).distance(base);
            let db = Vec3::from_array(fingers[b].base).distance(base);
            da.total_cmp(&db)
        });
    }
    let first = if thumb.is_some() { 1 } else { 0 };
    for (k, &i) in order.iter().enumerate() {
        out[i] = Some(first + k).filter(|&d| d <= 4);
    }
    out
}

/// The glove flexion channels for the `i`-th of `count` closing DoF of `digit`.
fn flexion(digit: usize, i: usize, count: usize) -> Vec<(usize, f32)> {
    if digit == 0 {
        let chain = if count >= 3 {
            vec![glove::THUMB_ROTATE, glove::THUMB_MCP, glove::THUMB_IP]
        } else {
            vec![glove::THUMB_MCP, glove::THUMB_IP]
        };
        return if count == 1 {
            vec![(glove::THUMB_MCP, 0.5), (glove::THUMB_IP, 0.5)]
        } else {
            vec![(chain[i.min(chain.len() - 1)], 1.0)]
        };
    }
    let mcp = [
        glove::INDEX_MCP,
        glove::MIDDLE_MCP,
        glove::RING_MCP,
        glove::PINKIE_MCP,
    ][digit - 1];
    if count == 1 {
        vec![(mcp, 0.5), (mcp + 1, 0.5)]
    } else {
        vec![(mcp + i.min(2), 1.0)]
    }
}

/// The glove spread channels of `digit` (see the module docs).
fn spread(digit: usize) -> Vec<(usize, f32)> {
    match digit {
        0 => vec![(glove::THUMB_ROTATE, 1.0)],
        1 => vec![(glove::MIDDLE_INDEX_ABD, 0.5)],
        3 => vec![(glove::RING_MIDDLE_ABD, 0.5)],
        4 => vec![(glove::RING_MIDDLE_ABD, 0.5), (glove::PINKIE_RING_ABD, 0.5)],
        _ => Vec::new(),
    }
}

impl JointMap {
    /// The map for `model` with `fingers` detected; `open` is the open pose per model DoF.
    pub fn new(model: &HandModel, fingers: &[FingerAnalysis], open: &[f32]) -> Self {
        let dof_joints = model.dof_joints();
        let tip = |f: &FingerAnalysis, q: &[f32]| -> Option<Vec3> {
            let l = model.link_index(&f.tip_link)?;
            let poses = forward_kinematics(model, &expand_dofs(model, q), Pose::IDENTITY);
            Some(poses[l] * Vec3::from_array(f.tip_point))
        };
        let tips: Vec<Option<Vec3>> = fingers.iter().map(|f| tip(f, open)).collect();
        let digits = digits(fingers);
        let mut order: Vec<usize> = (0..fingers.len())
            .filter(|&i| digits[i].is_some())
            .collect();
        order.sort_by_key(|&i| digits[i]);
        let mut sources: Vec<DofSource> = Vec::new();
        for i in order {
            let (f, Some(digit)) = (&fingers[i], digits[i]) else {
                continue;
            };
            // The other fingers' tips, which a spread turns away from (a thumb towards).
            let others: Vec<Vec3> = (0..fingers.len())
                .filter(|&j| j != i && !fingers[j].is_thumb)
                .filter_map(|j| tips[j])
                .collect();
            let centre = (!others.is_empty())
                .then(|| others.iter().copied().sum::<Vec3>() / others.len() as f32);
            let closing: Vec<usize> = (0..f.dof_joints.len())
                .filter(|&k| f.closing.get(k).is_some_and(|c| *c != 0.0))
                .collect();
            let mut spread_done = false;
            for (k, name) in f.dof_joints.iter().enumerate() {
                let Some(dof) = dof_joints
                    .iter()
                    .position(|&j| model.joints[j].name == *name)
                else {
                    continue;
                };
                if sources.iter().any(|s| s.dof == dof) {
                    continue;
                }
                let joint = &model.joints[dof_joints[dof]];
                let start = open.get(dof).copied().unwrap_or(0.0);
                let (glove, sign) = match closing.iter().position(|&c| c == k) {
                    Some(n) => (flexion(digit, n, closing.len()), f.closing[k].signum()),
                    // A finger's first free DoF spreads it; every free DoF of the thumb
                    // turns it (its abduction and its rotation alike) towards the fingers.
                    None if !spread_done || digit == 0 => {
                        spread_done = true;
                        let mut q = open.to_vec();
                        q[dof] = start + PROBE;
                        let outward = match (centre, tips[i], tip(f, &q)) {
                            (Some(c), Some(a), Some(b)) => b.distance(c) > a.distance(c),
                            _ => true,
                        };
                        // A finger spreads away from the others, the thumb rotates towards.
                        let sign = if outward == (digit != 0) { 1.0 } else { -1.0 };
                        (spread(digit), sign)
                    }
                    None => (Vec::new(), 1.0),
                };
                if glove.is_empty() {
                    continue;
                }
                let gain = if joint.is_prismatic() {
                    let end = if sign > 0.0 { joint.upper } else { joint.lower };
                    if end.is_finite() {
                        (end - start).abs() / FULL_FLEXION
                    } else {
                        0.0
                    }
                } else {
                    1.0
                };
                sources.push(DofSource {
                    dof,
                    glove,
                    open: start,
                    sign,
                    gain,
                    lower: joint.lower,
                    upper: joint.upper,
                });
            }
        }
        Self { sources }
    }

    /// Joint targets for `angles` (glove order, rad; non-finite count as 0): `open` with every
    /// mapped DoF set from the glove.
    pub fn targets(&self, angles: &[f32], open: &[f32]) -> Vec<f32> {
        let mut q = open.to_vec();
        for s in &self.sources {
            let sum: f32 = s
                .glove
                .iter()
                .map(|&(c, w)| {
                    w * angles
                        .get(c)
                        .copied()
                        .filter(|v| v.is_finite())
                        .unwrap_or(0.0)
                })
                .sum();
            let mut v = s.open + s.sign * s.gain * sum;
            if s.lower <= s.upper {
                v = v.clamp(s.lower, s.upper);
            }
            if let Some(t) = q.get_mut(s.dof) {
                *t = v;
            }
        }
        q
    }

    /// Whether any DoF is mapped.
    pub fn is_empty(&self) -> bool {
        self.sources.is_empty()
    }
}

#[cfg(test)]
#[path = "joint_map_tests.rs"]
mod tests;
