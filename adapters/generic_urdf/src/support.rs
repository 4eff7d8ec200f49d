//! Which slave tasks an analysed hand can do, from its fingers' DoF, and why not the others.
//!
//! - A grasp in finger mode 2 / 3 needs the thumb and 1 / 2 opposing fingers, each with a
//!   joint that closes it ([`assigned`] picks the opposing fingers nearest the thumb); the
//!   5-finger mode is the whole-hand grasp with every finger and needs at least four.
//! - Moving the grasped object in that mode needs every grasping finger to have ≥ 3 DoF (a
//!   fingertip must reach any nearby point) and the grasping fingers together ≥ 3 independent
//!   DoF; a 1-DoF parallel gripper (two fingers on one mimic-coupled joint) can grasp, but its
//!   object cannot move relative to the hand, so every manipulation is refused.
//! - The pistol grip and its trigger need five fingers and are not implemented yet here.

use engine::HandModel;
use tasklib::adapter::{TaskSupport, slave_tasks, supported_codes};
use tasklib::gesture::{FingerMode, Gesture, GraspKind};

pub use crate::findings::Refusal;
use crate::findings::{FingerAnalysis, HandAnalysis};

/// Most DoF a fingertip needs to reach any nearby point.
pub const MIN_MANIPULATION_DOF: usize = 3;

/// Opposing fingers a finger mode needs besides the thumb: a 5-finger grasp is five fingers
/// (a four-finger hand such as the Allegro has no 5-finger mode).
pub const fn opposing_needed(mode: FingerMode) -> usize {
    match mode {
        FingerMode::Two => 1,
        FingerMode::Three => 2,
        FingerMode::Five => 4,
    }
}

/// The fingers (indices into `fingers`) a mode grasps with: the thumb first, then the
/// opposing fingers whose bases are nearest the thumb's, those that share no DoF with the
/// thumb first (the Schunk SVH's ring and little fingers hang on the thumb's opposition
/// coupling, so they cannot press against it independently). `None` without a thumb or with
/// too few opposing fingers.
pub fn assigned(fingers: &[FingerAnalysis], mode: FingerMode) -> Option<Vec<usize>> {
    let thumb = fingers.iter().position(|f| f.is_thumb)?;
    let tb = engine::Vec3::from_array(fingers[thumb].base);
    let coupled = |i: usize| {
        fingers[i]
            .dof_joints
            .iter()
            .any(|j| fingers[thumb].dof_joints.contains(j))
    };
    let mut others: Vec<(bool, f32, usize)> = (0..fingers.len())
        .filter(|&i| i != thumb)
        .map(|i| {
            let d = engine::Vec3::from_array(fingers[i].base).distance(tb);
            (coupled(i), d, i)
        })
        .collect();
    let need = opposing_needed(mode);
    if others.len() < need {
        return None;
    }
    others.sort_by(|a, b| a.0.cmp(&b.0).then(a.1.total_cmp(&b.1)).then(a.2.cmp(&b.2)));
    let take = if mode == FingerMode::Five {
        others.len()
    } else {
        need
    };
    Some(
        std::iter::once(thumb)
            .chain(others.into_iter().take(take).map(|(_, _, i)| i))
            .collect(),
    )
}

fn grasp_refusal(fingers: &[FingerAnalysis], mode: FingerMode) -> Option<String> {
    if !fingers.iter().any(|f| f.is_thumb) {
        return Some(format!(
            "a {}-finger grasp needs an opposing thumb; none was found among {} finger(s)",
            mode.fingers(),
            fingers.len()
        ));
    }
    let Some(set) = assigned(fingers, mode) else {
        return Some(format!(
            "a {}-finger grasp needs the thumb and {} opposing fingers; this hand has {} \
             finger(s), {} of them opposing the thumb",
            mode.fingers(),
            opposing_needed(mode),
            fingers.len(),
            fingers.len().saturating_sub(1)
        ));
    };
    set.iter()
        .map(|&i| &fingers[i])
        .find(|f| f.closing.iter().all(|c| *c == 0.0))
        .map(|f| format!("finger `{}` has no joint that closes it", f.name))
}

fn manipulation_refusal(fingers: &[FingerAnalysis], mode: FingerMode) -> Option<String> {
    if let Some(r) = grasp_refusal(fingers, mode) {
        return Some(r);
    }
    let set = assigned(fingers, mode)?;
    let mut union: Vec<&str> = set
        .iter()
        .flat_map(|&i| fingers[i].dof_joints.iter().map(String::as_str))
        .collect();
    union.sort_unstable();
    union.dedup();
    if union.len() < MIN_MANIPULATION_DOF {
        return Some(format!(
            "the {} grasping fingers have {} independent DoF together ({}): the grasped object \
             cannot move relative to the hand",
            set.len(),
            union.len(),
            union.join(", ")
        ));
    }
    set.iter()
        .map(|&i| &fingers[i])
        .find(|f| f.dof < MIN_MANIPULATION_DOF)
        .map(|f| {
            format!(
                "finger `{}` has {} DoF; moving a grasped object needs ≥ {MIN_MANIPULATION_DOF} \
                 per grasping finger",
                f.name, f.dof
            )
        })
}

/// Every slave task with whether `fingers` can do it.
pub fn task_support(fingers: &[FingerAnalysis]) -> Vec<TaskSupport> {
    slave_tasks()
        .map(|t| {
            let refusal = match t {
                Gesture::Grasp(GraspKind::Pistol) | Gesture::Trigger(_) => {
                    Some(if fingers.len() < 5 {
                        format!(
                            "the pistol grip needs five fingers; this hand has {}",
                            fingers.len()
                        )
                    } else {
                        "the pistol grip is not implemented yet in the generic URDF adapter".into()
                    })
                }
                Gesture::Grasp(k) => k.mode().and_then(|m| grasp_refusal(fingers, m)),
                Gesture::Manipulate { mode, .. } => manipulation_refusal(fingers, mode),
                _ => Some("not a slave task".into()),
            };
            match refusal {
                Some(r) => TaskSupport::refused(t, r),
                None => TaskSupport::supported(t),
            }
        })
        .collect()
}

/// The refusals and supported codes of `fingers` (the model is for future per-joint checks).
pub fn declare(_model: &HandModel, fingers: &[FingerAnalysis]) -> (Vec<Refusal>, Vec<String>) {
    let s = task_support(fingers);
    let refused = s
        .iter()
        .filter_map(|t| {
            t.refusal.as_ref().map(|r| Refusal {
                task: t.code(),
                reason: r.clone(),
            })
        })
        .collect();
    (refused, supported_codes(&s))
}

/// Problems worth reporting about an analysed hand (beyond the refusals).
pub fn problems(a: &HandAnalysis) -> Vec<String> {
    let mut p = Vec::new();
    for f in &a.fingers {
        if f.dof < MIN_MANIPULATION_DOF {
            p.push(format!(
                "finger `{}` has {} DoF (< {MIN_MANIPULATION_DOF}): it can grasp but not move an \
                 object in task space",
                f.name, f.dof
            ));
        }
    }
    if a.supported_tasks.is_empty() {
        p.push("the hand supports no task".into());
    }
    p
}
