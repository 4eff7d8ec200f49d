//! Reference hand poses of the static gestures, in calibrated radians (canonical convention).
//!
//! These are the poses a trained HandyMan operator holds (paper Figs. 4–6, 8). The synthetic
//! operator performs them and the recognizer's threshold triggers compare against features
//! derived from them, so both always agree on what e.g. `FORM3` looks like.

use crate::glove::sample::{SENSORS, Sensor};
use tasklib::gesture::{Formation, Gesture, GraspKind};
use tasklib::state::MasterState;

/// A full 22-channel hand pose.
pub type Pose = [f32; SENSORS];

/// Flexion of an extended finger (MCP, PIP, DIP).
const OPEN_FINGER: [f32; 3] = [0.10, 0.10, 0.07];
/// Flexion of a retracted finger curled into the palm.
const RETRACTED_FINGER: [f32; 3] = [1.30, 1.40, 0.90];
/// Flexion of a finger whose tip touches the thumb tip in a precision grasp.
const GRASP_FINGER: [f32; 3] = [0.75, 0.65, 0.45];
/// Flexion of a finger wrapped around a pistol-grip handle.
const WRAP_FINGER: [f32; 3] = [1.20, 1.30, 0.85];
/// Index finger resting on the pistol trigger.
const TRIGGER_FINGER: [f32; 3] = [0.55, 0.35, 0.25];

const INDEX: [Sensor; 3] = [Sensor::IndexMcp, Sensor::IndexPip, Sensor::IndexDip];
const MIDDLE: [Sensor; 3] = [Sensor::MiddleMcp, Sensor::MiddlePip, Sensor::MiddleDip];
const RING: [Sensor; 3] = [Sensor::RingMcp, Sensor::RingPip, Sensor::RingDip];
const PINKIE: [Sensor; 3] = [Sensor::PinkieMcp, Sensor::PinkiePip, Sensor::PinkieDip];

fn set_finger(p: &mut Pose, finger: [Sensor; 3], flex: [f32; 3]) {
    for (s, v) in finger.iter().zip(flex) {
        p[s.index()] = v;
    }
}

/// Thumb (rotate, MCP, IP, thumb–index abduction) for an open hand and for opposition.
fn set_thumb(p: &mut Pose, opposed: bool) {
    let v = if opposed {
        [0.70, 0.45, 0.35, 0.15]
    } else {
        [0.10, 0.10, 0.10, 0.50]
    };
    p[Sensor::ThumbRotate.index()] = v[0];
    p[Sensor::ThumbMcp.index()] = v[1];
    p[Sensor::ThumbIp.index()] = v[2];
    p[Sensor::ThumbIndexAbd.index()] = v[3];
}

/// The fully opened hand (standby, Fig. 4).
pub fn open_hand() -> Pose {
    let mut p = [0.0; SENSORS];
    set_thumb(&mut p, false);
    for f in [INDEX, MIDDLE, RING, PINKIE] {
        set_finger(&mut p, f, OPEN_FINGER);
    }
    p[Sensor::MiddleIndexAbd.index()] = 0.15;
    p[Sensor::RingMiddleAbd.index()] = 0.15;
    p[Sensor::PinkieRingAbd.index()] = 0.15;
    p[Sensor::PalmArch.index()] = 0.10;
    p
}

/// The pose an operator holds for a static gesture, or `None` for motion gestures.
pub fn pose_of(g: Gesture) -> Option<Pose> {
    let mut p = open_hand();
    match g {
        Gesture::Standby => {}
        Gesture::Formation(f) => {
            if f == Formation::Two {
                set_finger(&mut p, MIDDLE, RETRACTED_FINGER);
            }
            set_finger(&mut p, RING, RETRACTED_FINGER);
            set_finger(&mut p, PINKIE, RETRACTED_FINGER);
            p[Sensor::MiddleIndexAbd.index()] = 0.05;
        }
        Gesture::Grasp(kind) => return Some(grasp_pose(kind)),
        Gesture::Manipulate { .. } | Gesture::Trigger(_) => return None,
    }
    Some(p)
}

/// The pose at grasp completion for a grasp kind (where manipulation strokes start).
pub fn grasp_pose(kind: GraspKind) -> Pose {
    let mut p = open_hand();
    match kind {
        GraspKind::Two | GraspKind::Three | GraspKind::Five => {
            set_thumb(&mut p, true);
            set_finger(&mut p, INDEX, GRASP_FINGER);
            let middle = if kind == GraspKind::Two {
                RETRACTED_FINGER
            } else {
                GRASP_FINGER
            };
            let outer = if kind == GraspKind::Five {
                GRASP_FINGER
            } else {
                RETRACTED_FINGER
            };
            set_finger(&mut p, MIDDLE, middle);
            set_finger(&mut p, RING, outer);
            set_finger(&mut p, PINKIE, outer);
            p[Sensor::MiddleIndexAbd.index()] = 0.05;
        }
        GraspKind::Pistol => {
            p[Sensor::ThumbRotate.index()] = 0.90;
            p[Sensor::ThumbMcp.index()] = 0.70;
            p[Sensor::ThumbIp.index()] = 0.60;
            p[Sensor::ThumbIndexAbd.index()] = 0.10;
            set_finger(&mut p, INDEX, TRIGGER_FINGER);
            set_finger(&mut p, MIDDLE, WRAP_FINGER);
            set_finger(&mut p, RING, WRAP_FINGER);
            set_finger(&mut p, PINKIE, WRAP_FINGER);
            p[Sensor::MiddleIndexAbd.index()] = 0.0;
        }
    }
    p
}

/// The pose a master state is held in (formation, grasp, open hand).
pub fn pose_of_state(s: MasterState) -> Pose {
    match s {
        MasterState::Standby => open_hand(),
        MasterState::Formation(f) => pose_of(Gesture::Formation(f)).unwrap_or_else(open_hand),
        MasterState::Grasp(m) | MasterState::Manipulate { mode: m, .. } => grasp_pose(m.grasp()),
        MasterState::Pistol(_) => grasp_pose(GraspKind::Pistol),
    }
}

/// Number of posture features used by the static-gesture triggers.
pub const FEATURES: usize = 6;

/// Posture features: thumb opposition (rotate − abduction), thumb flexion (MCP + IP), and the
/// flexion (MCP + PIP) of index, middle, ring and little finger. Insensitive to the wrist.
pub fn features(v: &[f32; SENSORS]) -> [f32; FEATURES] {
    let g = |s: Sensor| v[s.index()];
    [
        g(Sensor::ThumbRotate) - g(Sensor::ThumbIndexAbd),
        g(Sensor::ThumbMcp) + g(Sensor::ThumbIp),
        g(Sensor::IndexMcp) + g(Sensor::IndexPip),
        g(Sensor::MiddleMcp) + g(Sensor::MiddlePip),
        g(Sensor::RingMcp) + g(Sensor::RingPip),
        g(Sensor::PinkieMcp) + g(Sensor::PinkiePip),
    ]
}

/// Euclidean distance between two feature vectors (rad).
pub fn feature_distance(a: &[f32; FEATURES], b: &[f32; FEATURES]) -> f32 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).powi(2))
        .sum::<f32>()
        .sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dist(a: &[f32; FEATURES], b: &[f32; FEATURES]) -> f32 {
        feature_distance(a, b)
    }

    #[test]
    fn static_poses_are_far_apart() {
        let statics: Vec<_> = Gesture::ALL.iter().filter(|g| g.is_static()).collect();
        assert_eq!(statics.len(), 7);
        for (i, a) in statics.iter().enumerate() {
            for b in &statics[i + 1..] {
                let fa = features(&pose_of(**a).unwrap());
                let fb = features(&pose_of(**b).unwrap());
                assert!(dist(&fa, &fb) > 0.8, "{a} vs {b}: {}", dist(&fa, &fb));
            }
        }
    }
}
