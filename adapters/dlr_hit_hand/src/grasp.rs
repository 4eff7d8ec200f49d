//! The contact-aware approach of one finger (paper Sec. III-A): close at low stiffness, detect
//! contact, lower the stiffness, and hold once every assigned finger touches.

use tasklib::effector::JointState;

use crate::config::{FingerPose, GraspConfig};

/// Where one assigned finger is in its approach.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FingerApproach {
    /// Closing; the current target on the way from preshape to the closing pose.
    Closing {
        /// Current joint targets.
        target: FingerPose,
    },
    /// Touching the object at the measured pose.
    Touching {
        /// The joint positions at contact.
        at: FingerPose,
    },
    /// Reached the closing pose without touching anything.
    Missed,
}

/// What a finger's sensors say this cycle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FingerReading {
    /// The three joint states (abduction, MCP, PIP).
    pub joints: [JointState; 3],
    /// Largest normal force on any of the finger's links (N), 0 when none touches.
    pub link_force: f32,
    /// Whether any of the finger's links reports contact.
    pub link_contact: bool,
}

impl FingerReading {
    /// The measured joint positions.
    pub fn positions(&self) -> FingerPose {
        self.joints.map(|s| s.position)
    }
}

/// Whether the finger touches something: its contact readout, a flexion joint lagging its
/// target, or a flexion torque estimate above threshold.
pub fn touches(reading: &FingerReading, target: &FingerPose, cfg: &GraspConfig) -> bool {
    let readout = reading.link_contact && reading.link_force >= cfg.contact_force;
    let flexion = [1, 2];
    let lag = flexion
        .iter()
        .any(|&j| target[j] - reading.joints[j].position > cfg.contact_lag);
    let torque = flexion
        .iter()
        .any(|&j| reading.joints[j].effort > cfg.contact_torque);
    readout || lag || torque
}

impl FingerApproach {
    /// Starts closing from `preshape`.
    pub const fn start(preshape: FingerPose) -> Self {
        FingerApproach::Closing { target: preshape }
    }

    /// Advances one cycle of `dt` seconds towards `close`; returns the joint targets and
    /// stiffness to command.
    pub fn update(
        &mut self,
        reading: &FingerReading,
        close: &FingerPose,
        dt: f32,
        cfg: &GraspConfig,
    ) -> (FingerPose, f32) {
        match *self {
            FingerApproach::Closing { target } => {
                if touches(reading, &target, cfg) {
                    let at = reading.positions();
                    *self = FingerApproach::Touching { at };
                    return (at, cfg.contact_stiffness);
                }
                let next = step_towards(target, close, cfg.approach_speed * dt.max(0.0));
                *self = if next == *close {
                    FingerApproach::Missed
                } else {
                    FingerApproach::Closing { target: next }
                };
                (next, cfg.approach_stiffness)
            }
            FingerApproach::Touching { at } => (at, cfg.contact_stiffness),
            FingerApproach::Missed => (*close, cfg.approach_stiffness),
        }
    }

    /// Whether the finger touches the object.
    pub const fn is_touching(&self) -> bool {
        matches!(self, FingerApproach::Touching { .. })
    }

    /// The hold targets once every finger touches: the contact pose with the flexion joints
    /// squeezed `cfg.squeeze()` further (capped grip torque); `None` unless touching.
    pub fn hold_targets(&self, cfg: &GraspConfig) -> Option<FingerPose> {
        match *self {
            FingerApproach::Touching { at } => {
                let s = cfg.squeeze();
                Some([at[0], at[1] + s, at[2] + s])
            }
            _ => None,
        }
    }
}

/// Moves `from` towards `to` by at most `step` along the largest joint difference (straight
/// line in joint space); returns `to` when within reach.
pub fn step_towards(from: FingerPose, to: &FingerPose, step: f32) -> FingerPose {
    let biggest = from
        .iter()
        .zip(to)
        .fold(0.0f32, |m, (a, b)| m.max((b - a).abs()));
    if biggest <= step || biggest == 0.0 {
        return *to;
    }
    let f = step / biggest;
    [0, 1, 2].map(|j| from[j] + (to[j] - from[j]) * f)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn reading(q: FingerPose, effort: f32) -> FingerReading {
        FingerReading {
            joints: q.map(|position| JointState {
                position,
                velocity: 0.0,
                effort,
            }),
            link_force: 0.0,
            link_contact: false,
        }
    }

    #[test]
    fn closes_until_contact_then_softens_and_squeezes() {
        let cfg = GraspConfig::default();
        let close = [0.0, 1.0, 1.0];
        let mut f = FingerApproach::start([0.0; 3]);
        let (t, k) = f.update(&reading([0.0; 3], 0.0), &close, 0.1, &cfg);
        assert!(
            (t[1] - 0.12).abs() < 1e-6 && k == cfg.approach_stiffness,
            "{t:?}"
        );
        assert!(f.hold_targets(&cfg).is_none());
        // The finger is blocked at 0.1 rad while the target runs ahead: lag → contact.
        let mut t = t;
        for _ in 0..3 {
            (t, _) = f.update(&reading([0.0, 0.1, 0.1], 0.0), &close, 0.1, &cfg);
        }
        assert!(f.is_touching(), "{f:?}");
        assert_eq!(t, [0.0, 0.1, 0.1], "holds where it touched");
        let h = f.hold_targets(&cfg).unwrap();
        assert!((h[1] - (0.1 + cfg.squeeze())).abs() < 1e-6);
        assert_eq!(h[0], 0.0, "no squeeze on abduction");
    }

    #[test]
    fn torque_or_readout_also_detect_contact_and_a_miss_is_reported() {
        let cfg = GraspConfig::default();
        let target = [0.0, 0.2, 0.2];
        assert!(touches(&reading(target, 0.5), &target, &cfg));
        let mut r = reading(target, 0.0);
        r.link_contact = true;
        r.link_force = 1.0;
        assert!(touches(&r, &target, &cfg));
        r.link_force = 0.0;
        assert!(
            !touches(&r, &target, &cfg),
            "a zero-force touch is not contact"
        );
        let mut f = FingerApproach::start([0.0; 3]);
        for i in 0..20 {
            let q = [0.0, 0.12 * i as f32, 0.12 * i as f32].map(|v: f32| v.min(0.6));
            f.update(&reading(q, 0.0), &[0.0, 0.6, 0.6], 0.1, &cfg);
        }
        assert_eq!(f, FingerApproach::Missed);
    }

    #[test]
    fn step_towards_moves_along_a_line() {
        let s = step_towards([0.0, 0.0, 0.0], &[0.0, 1.0, 0.5], 0.5);
        assert_eq!(s, [0.0, 0.5, 0.25]);
        assert_eq!(step_towards(s, &[0.0, 1.0, 0.5], 1.0), [0.0, 1.0, 0.5]);
    }
}
