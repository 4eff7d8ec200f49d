//! Automatic analysis of a hand model: finger chains, tips, the opposing thumb, the palm.
//!
//! - **Palm**: from the root, down through single fixed (or locked) joints to the first link
//!   that branches or moves.
//! - **Fingers**: one per leaf link below the palm whose path holds a movable joint; fixed links
//!   are merged into the finger, and a leaf whose movable joints are a subset of another's
//!   (a sensor frame on a phalanx) is not a finger of its own, nor is a branch that only
//!   follows another through mimic couplings and closes a linkage with it
//!   (`analysis/linkage.rs`: a four-bar gripper side's inner knuckle).
//! - **Tip point** (`analysis/tips.rs`): the far end, along the finger, of the collision
//!   shapes (else visuals) of the last moving link and the fixed links below it, expressed in
//!   the leaf (tip) link's frame; a round tip's cap centre; a flat tip's (a jaw's) leading face
//!   centre.
//! - **Thumb**: a finger named so, else the finger whose rest direction (base → tip) deviates
//!   most from the others'.
//! - **Closing directions**: each DoF of a finger closes it positively or negatively when it
//!   moves the tip towards the grasp centre (thumb tip and the others' tips), or not at all
//!   (abduction).
//! - **Palm normal**: the direction the opposing fingers' tips move when closing, across the
//!   fingers' length.
//!
//! [`crate::overrides::Overrides`] replaces any of these.

use engine::kinematics::{expand_dofs, forward_kinematics};
use engine::model::HandModel;
use engine::taskspace::Chain;
use engine::{Pose, Vec3};

use crate::error::{Error, Result};
use crate::overrides::Overrides;
use crate::support::declare;

pub use crate::findings::{FingerAnalysis, HandAnalysis};

use closing::{closing_directions, into_the_range, palm_normal};
pub(crate) use tips::fingertip_links;
use tips::{pad_point, tip_cap_of, tip_point};

/// Names recognised in link and joint names, and the finger name they give.
const FINGER_WORDS: [(&str, &str); 6] = [
    ("thumb", "thumb"),
    ("index", "index"),
    ("middle", "middle"),
    ("ring", "ring"),
    ("pinky", "little"),
    ("little", "little"),
];

/// Analyses `model` automatically.
pub fn analyse(model: &HandModel) -> HandAnalysis {
    match analyse_hand(model, None) {
        Ok(a) => a,
        Err(e) => failed(model, e.to_string()),
    }
}

fn failed(model: &HandModel, problem: String) -> HandAnalysis {
    let (refused, supported_tasks) = declare(model, &[]);
    HandAnalysis {
        robot: model.name.clone(),
        palm: model.links[model.root].name.clone(),
        palm_normal: [1.0, 0.0, 0.0],
        fingers: Vec::new(),
        thumb: None,
        supported_tasks,
        refused,
        problems: vec![problem],
    }
}

/// The analysis `taskman check-urdf` prints: `model` with the overrides of the TOML file at
/// `toml`, if given (errors name the file and field); without one, never fails (what the
/// analysis cannot do becomes a problem).
pub fn analyse_with_toml(
    model: &HandModel,
    toml: Option<&std::path::Path>,
) -> Result<HandAnalysis> {
    match toml {
        Some(path) => analyse_hand(model, Some(&Overrides::load(path)?)),
        None => Ok(analyse(model)),
    }
}

/// The DoF values of the rest pose: each DoF at the point of its range closest to 0.
pub fn rest_pose(model: &HandModel) -> Vec<f32> {
    model
        .dof_joints()
        .iter()
        .map(|&j| {
            let (lo, hi) = (model.joints[j].lower, model.joints[j].upper);
            0.0f32.max(lo).min(hi)
        })
        .collect()
}

/// A finger before its chain is built: name, leaf link, given tip point, joints root → leaf,
/// and the links of linkage branches merged into it ([`linkage`]).
type RawFinger = (String, usize, Option<[f32; 3]>, Vec<usize>, Vec<usize>);

/// A leaf chain candidate.
struct Candidate {
    leaf: usize,
    /// Joints palm → leaf.
    path: Vec<usize>,
    movable: Vec<usize>,
}

/// Analyses `model`, applying `overrides` where given. Errors only on overrides that do not
/// fit the model (naming the file and field); everything else becomes a problem.
pub fn analyse_hand(model: &HandModel, overrides: Option<&Overrides>) -> Result<HandAnalysis> {
    let mut problems = Vec::new();
    let palm = match overrides.and_then(|o| o.palm.as_ref().map(|p| (o, p))) {
        Some((o, name)) => model
            .link_index(name)
            .ok_or_else(|| o.error("palm", &format!("the hand has no link `{name}`")))?,
        None => auto_palm(model),
    };
    let q = rest_pose(model);
    let poses = forward_kinematics(model, &expand_dofs(model, &q), Pose::IDENTITY);
    let mut raw: Vec<RawFinger> = Vec::new();
    match overrides.filter(|o| !o.fingers.is_empty()) {
        Some(o) => {
            for (i, f) in o.fingers.iter().enumerate() {
                let leaf = model.link_index(&f.tip_link).ok_or_else(|| {
                    o.error(
                        &format!("finger[{i}].tip_link"),
                        &format!("the hand has no link `{}`", f.tip_link),
                    )
                })?;
                let path = path_from(model, model.root, leaf);
                raw.push((f.name.clone(), leaf, f.tip_point, path, Vec::new()));
            }
        }
        None => {
            let mut found = candidates(model, palm);
            let merged = linkage::merge_linkages(model, &mut found);
            for (c, extra) in found.into_iter().zip(merged) {
                raw.push((finger_name(model, &c), c.leaf, None, c.path, extra));
            }
        }
    }
    let mut fingers: Vec<FingerAnalysis> = Vec::new();
    let mut geometry: Vec<(Vec3, Vec3, Chain)> = Vec::new();
    // Per finger: whether its tip point was given.
    let mut given: Vec<bool> = Vec::new();
    for (name, leaf, point, path, extra) in raw {
        let tip_point = point.unwrap_or_else(|| tip_point(model, &poses, leaf, &path));
        let cap = point
            .is_none()
            .then(|| tip_cap_of(model, &poses, leaf, &path, tip_point))
            .flatten();
        let (tip_radius, tip_centre) = cap.map_or((0.0, tip_point), |c| {
            (
                c.radius,
                poses[leaf].inverse_transform_point(c.centre).to_array(),
            )
        });
        let leaf_name = model.links[leaf].name.clone();
        let chain = match Chain::new(model, &leaf_name, Vec3::from_array(tip_point)) {
            Ok(c) => c,
            Err(e) => {
                problems.push(format!("finger `{name}` is not usable: {e}"));
                continue;
            }
        };
        let mut name = name;
        if fingers.iter().any(|f| f.name == name) {
            name = format!("{name}_{leaf_name}");
        }
        let dof_joints = model.dof_joints();
        let first = path.iter().position(|&j| model.joints[j].is_movable());
        let mut links: Vec<String> = first.map_or_else(Vec::new, |i| {
            path[i..]
                .iter()
                .map(|&j| model.links[model.joints[j].child].name.clone())
                .collect()
        });
        links.extend(extra.iter().map(|&l| model.links[l].name.clone()));
        let base = chain.base(&q);
        let tip = chain.tip(&q, None);
        fingers.push(FingerAnalysis {
            name,
            links,
            joints: path
                .iter()
                .filter(|&&j| model.joints[j].is_movable())
                .map(|&j| model.joints[j].name.clone())
                .collect(),
            is_thumb: false,
            tip_link: leaf_name,
            tip_point,
            tip_radius,
            tip_centre,
            dof: chain.dofs().len(),
            dof_joints: chain
                .dofs()
                .iter()
                .map(|&k| model.joints[dof_joints[k]].name.clone())
                .collect(),
            closing: vec![0.0; chain.dofs().len()],
            base: base.to_array(),
            open: vec![0.0; chain.dofs().len()],
        });
        geometry.push((base, tip, chain));
        given.push(point.is_some());
    }
    if fingers.is_empty() {
        problems.push("no finger chain found (no leaf link below a movable joint)".into());
    }
    problems.extend(linkage::pinned_followers(model));
    let thumb = pick_thumb(&fingers, &geometry, overrides)?;
    if let Some(t) = thumb {
        fingers[t].is_thumb = true;
    } else if fingers.len() >= 2 {
        problems.push("no thumb detected".into());
    }
    closing_directions(model, &mut fingers, &geometry, thumb, &q);
    for ((f, g), given) in fingers.iter_mut().zip(&geometry).zip(given) {
        if !given && f.tip_radius == 0.0 {
            pad_point(model, &poses, f, g, &q);
        }
    }
    into_the_range(model, &mut fingers, &geometry, &poses);
    for f in &fingers {
        if f.closing.iter().all(|c| *c == 0.0) {
            problems.push(format!(
                "finger `{}`: no joint closes it towards the others",
                f.name
            ));
        }
    }
    let normal = match overrides.and_then(|o| o.palm_normal) {
        Some(n) => Vec3::from_array(n).normalize(),
        None => palm_normal(&fingers, &geometry, thumb, &q),
    };
    let (refused, supported_tasks) = declare(model, &fingers);
    let mut a = HandAnalysis {
        robot: model.name.clone(),
        palm: model.links[palm].name.clone(),
        palm_normal: normal.to_array(),
        thumb: thumb.map(|t| fingers[t].name.clone()),
        fingers,
        supported_tasks,
        refused,
        problems,
    };
    a.problems.extend(crate::support::problems(&a));
    Ok(a)
}

fn auto_palm(model: &HandModel) -> usize {
    let mut l = model.root;
    for _ in 0..model.links.len() {
        match model.links[l].child_joints.as_slice() {
            [j] if !model.joints[*j].is_movable() => l = model.joints[*j].child,
            _ => break,
        }
    }
    l
}

/// Joints from `from` down to `to` (empty if `to` is not below `from`).
fn path_from(model: &HandModel, from: usize, to: usize) -> Vec<usize> {
    let mut path = Vec::new();
    let mut l = to;
    while l != from {
        let Some(j) = model.links[l].parent_joint else {
            return Vec::new();
        };
        path.push(j);
        l = model.joints[j].parent;
        if path.len() > model.joints.len() {
            return Vec::new();
        }
    }
    path.reverse();
    path
}

fn candidates(model: &HandModel, palm: usize) -> Vec<Candidate> {
    let mut all: Vec<Candidate> = (0..model.links.len())
        .filter(|&l| model.links[l].child_joints.is_empty() && l != palm)
        .filter_map(|leaf| {
            let path = path_from(model, palm, leaf);
            let movable: Vec<usize> = path
                .iter()
                .copied()
                .filter(|&j| model.joints[j].is_movable())
                .collect();
            (!movable.is_empty()).then_some(Candidate {
                leaf,
                path,
                movable,
            })
        })
        .collect();
    let n = all.len();
    let mut keep = vec![true; n];
    for a in 0..n {
        for b in 0..n {
            if a == b || !keep[b] {
                continue;
            }
            let subset = all[a].movable.iter().all(|j| all[b].movable.contains(j));
            let same = all[a].movable.len() == all[b].movable.len();
            let longer = all[b].path.len() > all[a].path.len()
                || (all[b].path.len() == all[a].path.len() && b < a);
            if subset && (!same || longer) {
                keep[a] = false;
                break;
            }
        }
    }
    let mut i = 0;
    all.retain(|_| {
        i += 1;
        keep[i - 1]
    });
    all
}

fn finger_name(model: &HandModel, c: &Candidate) -> String {
    let names = c.path.iter().flat_map(|&j| {
        [
            &model.joints[j].name,
            &model.links[model.joints[j].child].name,
        ]
    });
    let mut counts = [0usize; FINGER_WORDS.len()];
    for n in names {
        let lower = n.to_lowercase();
        for (i, (w, _)) in FINGER_WORDS.iter().enumerate() {
            if lower.contains(w) {
                counts[i] += 1;
            }
        }
    }
    let best = (0..counts.len()).max_by_key(|&i| (counts[i], usize::MAX - i));
    match best {
        Some(i) if counts[i] > 0 => FINGER_WORDS[i].1.to_string(),
        _ => model.links[c.leaf].name.clone(),
    }
}

fn pick_thumb(
    fingers: &[FingerAnalysis],
    geometry: &[(Vec3, Vec3, Chain)],
    overrides: Option<&Overrides>,
) -> Result<Option<usize>> {
    if let Some((o, name)) = overrides.and_then(|o| o.thumb.as_ref().map(|t| (o, t))) {
        return fingers
            .iter()
            .position(|f| f.name == *name)
            .map(Some)
            .ok_or_else(|| {
                let known: Vec<&str> = fingers.iter().map(|f| f.name.as_str()).collect();
                o.error(
                    "thumb",
                    &format!("no finger `{name}` (fingers: {})", known.join(", ")),
                )
            });
    }
    if fingers.len() < 2 {
        return Ok(None);
    }
    let named: Vec<usize> = (0..fingers.len())
        .filter(|&i| fingers[i].name == "thumb")
        .collect();
    if let [t] = named.as_slice() {
        return Ok(Some(*t));
    }
    let dirs: Vec<Vec3> = geometry
        .iter()
        .map(|(b, t, _)| (*t - *b).normalize_or_zero())
        .collect();
    let score = |i: usize| {
        let others = dirs
            .iter()
            .enumerate()
            .filter(|(k, _)| *k != i)
            .fold(Vec3::ZERO, |s, (_, d)| s + *d)
            .normalize_or_zero();
        dirs[i].dot(others).clamp(-1.0, 1.0).acos()
    };
    let best = (0..fingers.len()).fold(None, |best: Option<(usize, f32)>, i| {
        let s = score(i);
        match best {
            Some((_, b)) if b >= s - 1e-4 => best,
            _ => Some((i, s)),
        }
    });
    Ok(best.map(|(i, _)| i))
}

/// The analysis of `model` with `overrides`, or [`Error::NoFingers`] when nothing is usable.
pub fn require_fingers(model: &HandModel, overrides: Option<&Overrides>) -> Result<HandAnalysis> {
    let a = analyse_hand(model, overrides)?;
    if a.fingers.is_empty() {
        return Err(Error::NoFingers(model.name.clone()));
    }
    Ok(a)
}

mod cap;
mod closing;
mod linkage;
mod tips;

#[cfg(test)]
mod tests;
