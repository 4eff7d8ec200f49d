//! Threshold triggers for the static gestures (standby, formations, grasps) and the pistol
//! trigger. A static gesture fires when the hand is held still near its reference pose for
//! `dwell_cycles` cycles and that pose is nearer than the pose of the current state.

use crate::glove::sample::{PaperSensor, SENSORS, Sensor};
use crate::poses;
use crate::recognizer::config::HandymanConfig;
use tasklib::gesture::{Formation, Gesture, GraspKind, Trigger};
use tasklib::state::{MasterState, TriggerState};

/// Static gestures that may follow a master state (the state machine's legal targets).
pub fn candidates(state: MasterState) -> &'static [Gesture] {
    use Gesture as G;
    match state {
        MasterState::Standby => &[
            G::Formation(Formation::Two),
            G::Formation(Formation::Three),
            G::Grasp(GraspKind::Five),
            G::Grasp(GraspKind::Pistol),
        ],
        MasterState::Formation(Formation::Two) => &[
            G::Standby,
            G::Formation(Formation::Three),
            G::Grasp(GraspKind::Two),
        ],
        MasterState::Formation(Formation::Three) => &[
            G::Standby,
            G::Formation(Formation::Two),
            G::Grasp(GraspKind::Three),
        ],
        MasterState::Grasp(m) | MasterState::Manipulate { mode: m, .. } => match m.fingers() {
            2 => &[G::Standby, G::Formation(Formation::Two)],
            3 => &[G::Standby, G::Formation(Formation::Three)],
            _ => &[G::Standby],
        },
        MasterState::Pistol(_) => &[G::Standby],
    }
}

/// Stateful static-gesture trigger (dwell counting).
#[derive(Debug, Clone, Default)]
pub struct StaticTrigger {
    dwell: Option<(Gesture, u32)>,
}

impl StaticTrigger {
    /// Forgets any dwell in progress.
    pub fn reset(&mut self) {
        self.dwell = None;
    }

    /// Distance of the current pose to each candidate and to the current state's own pose.
    pub fn nearest(state: MasterState, pos: &[f32; SENSORS]) -> (Option<Gesture>, f32) {
        let f = poses::features(pos);
        let stay = poses::feature_distance(&f, &poses::features(&poses::pose_of_state(state)));
        let mut best = (None, stay);
        for g in candidates(state) {
            if let Some(p) = poses::pose_of(*g) {
                let d = poses::feature_distance(&f, &poses::features(&p));
                if d < best.1 {
                    best = (Some(*g), d);
                }
            }
        }
        best
    }

    /// Feeds one cycle; returns a static gesture when it fires.
    pub fn step(
        &mut self,
        state: MasterState,
        pos: &[f32; SENSORS],
        still: bool,
        cfg: &HandymanConfig,
    ) -> Option<Gesture> {
        let (g, d) = Self::nearest(state, pos);
        let near = g.filter(|_| d < cfg.pose_tolerance);
        let n = match (near, self.dwell) {
            // Counting continues while the pose is held; a moving cycle pauses it (sensor noise
            // on a slow glove can make a held hand look briefly unsteady).
            (Some(t), Some((p, n))) if p == t => {
                if still {
                    n + 1
                } else {
                    n.saturating_sub(1)
                }
            }
            (Some(_), _) => u32::from(still),
            (None, _) => {
                self.dwell = None;
                return None;
            }
        };
        let target = near?;
        if n >= cfg.dwell_cycles.max(1) {
            self.dwell = None;
            Some(target)
        } else {
            self.dwell = Some((target, n));
            None
        }
    }
}

/// Normalized rate norm over the finger and thumb sensors (wrist excluded) — "holding still".
pub fn finger_motion(rate: &[f32; SENSORS], cfg: &HandymanConfig) -> f32 {
    let scale = cfg.sensor_scale[PaperSensor::D.index()];
    let sensors = [
        Sensor::ThumbRotate,
        Sensor::ThumbMcp,
        Sensor::ThumbIp,
        Sensor::ThumbIndexAbd,
        Sensor::IndexMcp,
        Sensor::IndexPip,
        Sensor::MiddleMcp,
        Sensor::MiddlePip,
        Sensor::RingMcp,
        Sensor::RingPip,
        Sensor::PinkieMcp,
        Sensor::PinkiePip,
    ];
    sensors
        .iter()
        .map(|s| (rate[s.index()] / scale).powi(2))
        .sum::<f32>()
        .sqrt()
}

/// Pistol trigger from the index-PIP rate (Table II): squeeze on flexion, release on extension.
pub fn trigger(state: MasterState, rate: &[f32; SENSORS], cfg: &HandymanConfig) -> Option<Gesture> {
    let r = rate[Sensor::IndexPip.index()];
    match state {
        MasterState::Pistol(TriggerState::Released) if r > cfg.trigger_rate => {
            Some(Gesture::Trigger(Trigger::Squeeze))
        }
        MasterState::Pistol(TriggerState::Squeezed) if r < -cfg.trigger_rate => {
            Some(Gesture::Trigger(Trigger::Release))
        }
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn held_formation_fires_after_dwell() {
        let cfg = HandymanConfig::default();
        let pose = poses::pose_of(Gesture::Formation(Formation::Three)).unwrap();
        let mut t = StaticTrigger::default();
        let mut fired = None;
        for _ in 0..cfg.dwell_cycles {
            fired = t.step(MasterState::Standby, &pose, true, &cfg);
        }
        assert_eq!(fired, Some(Gesture::Formation(Formation::Three)));
    }

    #[test]
    fn moving_hand_never_fires() {
        let cfg = HandymanConfig::default();
        let pose = poses::pose_of(Gesture::Formation(Formation::Two)).unwrap();
        let mut t = StaticTrigger::default();
        for _ in 0..10 {
            assert_eq!(t.step(MasterState::Standby, &pose, false, &cfg), None);
        }
    }

    #[test]
    fn current_state_pose_does_not_fire() {
        let cfg = HandymanConfig::default();
        let pose = poses::grasp_pose(GraspKind::Three);
        let mut t = StaticTrigger::default();
        let s = MasterState::Grasp(tasklib::gesture::FingerMode::Three);
        for _ in 0..10 {
            assert_eq!(t.step(s, &pose, true, &cfg), None);
        }
    }
}
