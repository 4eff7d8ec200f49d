//! The contact-aware approach of one finger (paper Sec. III-A), shared by every adapter: close
//! at low stiffness, detect contact, lower the stiffness, and hold once every assigned finger
//! touches, with a capped squeeze.
//!
//! A finger has `N` commanded joints (3 for the DLR/HIT Hand II; any hand pads its fingers to a
//! common `N`). Which joints close the finger, and in which direction, is the reading's
//! `closing` vector: `+1`/`-1` for a joint that flexes towards the object with increasing /
//! decreasing position, `0` for one that does not (abduction, padding).

use tasklib::effector::JointState;

use super::feedback::Feedback;

/// Gains and thresholds of the contact-aware grasp.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GraspConfig {
    /// Stiffness for free motion: rest pose and preshape (N·m/rad).
    pub free_stiffness: f32,
    /// Low stiffness while closing on the object (N·m/rad).
    pub approach_stiffness: f32,
    /// Lower still once a finger touches, while the others close (N·m/rad).
    pub contact_stiffness: f32,
    /// Raised again to hold once every assigned finger touches (N·m/rad).
    pub hold_stiffness: f32,
    /// Joint damping (N·m·s/rad).
    pub damping: f32,
    /// Closing speed of the approach targets (rad/s, along the largest joint change).
    pub approach_speed: f32,
    /// Preshape is done when every joint is this close to its target (rad)…
    pub preshape_tolerance: f32,
    /// …or after this long (s).
    pub preshape_timeout: f64,
    /// A closing joint lagging its target by more than this counts as contact (rad).
    pub contact_lag: f32,
    /// A closing torque estimate above this counts as contact (N·m).
    pub contact_torque: f32,
    /// A link normal force above this counts as contact (N).
    pub contact_force: f32,
    /// How far beyond the contact pose the closing joints are commanded to hold (rad)…
    pub hold_squeeze: f32,
    /// …capped so `hold_stiffness · squeeze` never exceeds this torque (N·m): grip force cap.
    pub max_grip_torque: f32,
    /// Time holding before the task frame is latched (s).
    pub settle_time: f64,
    /// A fingertip target the IK misses by more than this is out of reach (m): the fingers
    /// stay at the last reachable pose.
    pub ik_tolerance: f32,
    /// Fastest the object is moved towards the commanded displacement (mm/s or deg/s per
    /// DoF, [`ramp`]): a target that jumps — a link resuming after a hold, a saturated
    /// command coming back into reach — moves the object at this speed, never at once.
    pub max_task_speed: f32,
    /// How a latched grasp corrects for the object where the effector measures it
    /// ([`TaskSpace::correct`](super::TaskSpace::correct)).
    pub feedback: Feedback,
}

/// Moves `current` towards `goal` by at most `max_step` per DoF (mm or deg): the displacement
/// the task space is actually asked for ([`GraspConfig::max_task_speed`]). Non-finite goals
/// leave their DoF where it is.
pub fn ramp(current: &mut [f32; 6], goal: &[f32; 6], max_step: f32) {
    let step = max_step.max(0.0);
    for (c, g) in current.iter_mut().zip(goal) {
        if g.is_finite() {
            *c += (g - *c).clamp(-step, step);
        }
    }
}

impl Default for GraspConfig {
    fn default() -> Self {
        Self {
            free_stiffness: 2.0,
            approach_stiffness: 0.8,
            contact_stiffness: 0.4,
            hold_stiffness: 10.0,
            damping: 0.02,
            approach_speed: 1.2,
            preshape_tolerance: 0.05,
            preshape_timeout: 0.5,
            contact_lag: 0.12,
            contact_torque: 0.1,
            contact_force: 0.05,
            hold_squeeze: 0.03,
            max_grip_torque: 0.3,
            settle_time: 0.2,
            ik_tolerance: 1e-3,
            max_task_speed: 60.0,
            feedback: Feedback::default(),
        }
    }
}

impl GraspConfig {
    /// The squeeze actually commanded beyond contact (rad): `hold_squeeze`, capped by the grip
    /// torque limit.
    pub fn squeeze(&self) -> f32 {
        if self.hold_stiffness > 0.0 {
            self.hold_squeeze
                .min(self.max_grip_torque / self.hold_stiffness)
                .max(0.0)
        } else {
            0.0
        }
    }
}

/// Where one assigned finger is in its approach.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FingerApproach<const N: usize = 3> {
    /// Closing; the current target on the way from preshape to the closing pose.
    Closing {
        /// Current joint targets.
        target: [f32; N],
    },
    /// Touching the object at the measured pose.
    Touching {
        /// The joint positions at contact.
        at: [f32; N],
    },
    /// Reached the closing pose without touching anything.
    Missed,
}

/// What a finger's sensors say this cycle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FingerReading<const N: usize = 3> {
    /// The finger's joint states (for the DLR/HIT Hand II: abduction, MCP, PIP).
    pub joints: [JointState; N],
    /// Closing direction of each joint: `+1`, `-1` or `0` (see the module docs).
    pub closing: [f32; N],
    /// Largest normal force on any of the finger's links (N), 0 when none touches.
    pub link_force: f32,
    /// Whether any of the finger's links reports contact.
    pub link_contact: bool,
}

impl<const N: usize> FingerReading<N> {
    /// The measured joint positions.
    pub fn positions(&self) -> [f32; N] {
        self.joints.map(|s| s.position)
    }
}

/// Whether the finger touches something: its contact readout, a closing joint lagging its
/// target, or a closing torque estimate above threshold.
pub fn touches<const N: usize>(
    reading: &FingerReading<N>,
    target: &[f32; N],
    cfg: &GraspConfig,
) -> bool {
    let readout = reading.link_contact && reading.link_force >= cfg.contact_force;
    let closing = || {
        reading
            .closing
            .iter()
            .zip(&reading.joints)
            .zip(target)
            .filter(|((c, _), _)| **c != 0.0)
    };
    let lag = closing().any(|((c, s), t)| c * (t - s.position) > cfg.contact_lag);
    let torque = closing().any(|((c, s), _)| c * s.effort > cfg.contact_torque);
    readout || lag || torque
}

impl<const N: usize> FingerApproach<N> {
    /// Starts closing from `preshape`.
    pub const fn start(preshape: [f32; N]) -> Self {
        FingerApproach::Closing { target: preshape }
    }

    /// Advances one cycle of `dt` seconds towards `close`; returns the joint targets and
    /// stiffness to command.
    pub fn update(
        &mut self,
        reading: &FingerReading<N>,
        close: &[f32; N],
        dt: f32,
        cfg: &GraspConfig,
    ) -> ([f32; N], f32) {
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

    /// Whether the finger closed all the way without touching anything.
    pub const fn is_missed(&self) -> bool {
        matches!(self, FingerApproach::Missed)
    }

    /// The hold targets once every finger touches: the contact pose with the closing joints
    /// (`closing`, as in [`FingerReading::closing`]) squeezed `cfg.squeeze()` further (capped
    /// grip torque); `None` unless touching.
    pub fn hold_targets(&self, closing: &[f32; N], cfg: &GraspConfig) -> Option<[f32; N]> {
        match *self {
            FingerApproach::Touching { at } => {
                let s = cfg.squeeze();
                let mut h = at;
                for (q, c) in h.iter_mut().zip(closing) {
                    *q += c * s;
                }
                Some(h)
            }
            _ => None,
        }
    }
}

/// Moves `from` towards `to` by at most `step` along the largest joint difference (straight
/// line in joint space); returns `to` when within reach.
pub fn step_towards<const N: usize>(from: [f32; N], to: &[f32; N], step: f32) -> [f32; N] {
    let biggest = from
        .iter()
        .zip(to)
        .fold(0.0f32, |m, (a, b)| m.max((b - a).abs()));
    if biggest <= step || biggest == 0.0 {
        return *to;
    }
    let f = step / biggest;
    let mut out = from;
    for (o, t) in out.iter_mut().zip(to) {
        *o += (t - *o) * f;
    }
    out
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;

    /// Abduction does not close; MCP and PIP close positively.
    const CLOSING: [f32; 3] = [0.0, 1.0, 1.0];

    fn reading(q: [f32; 3], effort: f32) -> FingerReading {
        FingerReading {
            joints: q.map(|position| JointState {
                position,
                velocity: 0.0,
                effort,
            }),
            closing: CLOSING,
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
        assert!(f.hold_targets(&CLOSING, &cfg).is_none());
        // The finger is blocked at 0.1 rad while the target runs ahead: lag → contact.
        let mut t = t;
        for _ in 0..3 {
            (t, _) = f.update(&reading([0.0, 0.1, 0.1], 0.0), &close, 0.1, &cfg);
        }
        assert!(f.is_touching(), "{f:?}");
        assert_eq!(t, [0.0, 0.1, 0.1], "holds where it touched");
        let h = f.hold_targets(&CLOSING, &cfg).unwrap();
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
    fn negative_closing_joints_lag_and_squeeze_the_other_way() {
        let cfg = GraspConfig::default();
        let mut r = reading([0.0, -0.1, 0.0], 0.0);
        r.closing = [0.0, -1.0, 0.0];
        assert!(touches(&r, &[0.0, -0.3, 0.0], &cfg));
        assert!(!touches(&r, &[0.0, 0.1, 0.0], &cfg));
        let f = FingerApproach::Touching {
            at: [0.0, -0.1, 0.0],
        };
        let h = f.hold_targets(&r.closing, &cfg).unwrap();
        assert!((h[1] - (-0.1 - cfg.squeeze())).abs() < 1e-6);
    }

    #[test]
    fn ramp_bounds_each_dof_step_and_ignores_nan() {
        let mut c = [0.0; 6];
        ramp(&mut c, &[10.0, -0.2, f32::NAN, 0.0, 3.0, -10.0], 0.5);
        assert_eq!(c, [0.5, -0.2, 0.0, 0.0, 0.5, -0.5]);
        for _ in 0..100 {
            ramp(&mut c, &[10.0; 6], 0.5);
        }
        assert_eq!(c, [10.0; 6]);
    }

    #[test]
    fn step_towards_moves_along_a_line_and_the_squeeze_is_capped() {
        let s = step_towards([0.0, 0.0, 0.0], &[0.0, 1.0, 0.5], 0.5);
        assert_eq!(s, [0.0, 0.5, 0.25]);
        assert_eq!(step_towards(s, &[0.0, 1.0, 0.5], 1.0), [0.0, 1.0, 0.5]);
        let c = GraspConfig {
            hold_squeeze: 0.5,
            max_grip_torque: 0.2,
            hold_stiffness: 2.0,
            ..GraspConfig::default()
        };
        assert!((c.squeeze() - 0.1).abs() < 1e-6);
    }
}
