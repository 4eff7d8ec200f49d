//! [`LimitedEffector`]: the same safety limits for a simulated and a real hand.
//!
//! In the manner of openrr's `JointPositionLimiter`, it wraps any [`EndEffector`] and, on every
//! [`EndEffector::command`]:
//! - rejects the whole command (sends nothing) if any value is NaN or infinite;
//! - clamps each position target into the joint's `[lower, upper]` (where finite);
//! - clamps stiffness into `[0, max_stiffness]` and damping into `[0, max_damping]`;
//! - caps the static effort: the target is moved no further than `τ_cap / k` from the measured
//!   position, so the spring never asks for more than `τ_cap = effort_fraction · max_effort`.

use super::{EndEffector, JointCommand, JointInfo, JointState, LinkContact};
use crate::error::{Error, Result};

/// Limits applied by [`LimitedEffector`] on top of each joint's own [`JointInfo`] limits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EffectorLimits {
    /// Largest stiffness accepted (N·m/rad or N/m).
    pub max_stiffness: f32,
    /// Largest damping accepted (N·m·s/rad or N·s/m).
    pub max_damping: f32,
    /// Fraction of each joint's `max_effort` the spring may demand (`None`: no effort cap).
    pub effort_fraction: Option<f32>,
}

impl Default for EffectorLimits {
    /// 20 N·m/rad, 1 N·m·s/rad, the full rated effort.
    fn default() -> Self {
        Self {
            max_stiffness: 20.0,
            max_damping: 1.0,
            effort_fraction: Some(1.0),
        }
    }
}

/// An [`EndEffector`] that enforces joint and gain limits before passing commands on.
#[derive(Debug)]
pub struct LimitedEffector<E: EndEffector> {
    inner: E,
    limits: EffectorLimits,
    state: Vec<JointState>,
    out: Vec<JointCommand>,
    clamped: u64,
}

impl<E: EndEffector> LimitedEffector<E> {
    /// Wraps `inner` with `limits`.
    pub fn new(inner: E, limits: EffectorLimits) -> Self {
        let n = inner.joints().len();
        Self {
            inner,
            limits,
            state: vec![JointState::default(); n],
            out: Vec::with_capacity(n),
            clamped: 0,
        }
    }

    /// The wrapped effector.
    pub fn inner(&self) -> &E {
        &self.inner
    }

    /// The wrapped effector, mutably (for stepping a simulation; commands sent through it
    /// bypass the limits).
    pub fn inner_mut(&mut self) -> &mut E {
        &mut self.inner
    }

    /// Unwraps the effector.
    pub fn into_inner(self) -> E {
        self.inner
    }

    /// The limits in force.
    pub fn limits(&self) -> EffectorLimits {
        self.limits
    }

    /// How many individual values were clamped so far.
    pub fn clamped(&self) -> u64 {
        self.clamped
    }

    /// Fills `self.out` with `commands` limited; the effort cap uses `self.state` when
    /// `measured`. Errors on non-finite values or a length mismatch (nothing is filled).
    fn limit(&mut self, commands: &[JointCommand], measured: bool) -> Result<()> {
        let joints = self.inner.joints();
        if commands.len() != joints.len() {
            return Err(Error::CountMismatch {
                what: "joint commands",
                got: commands.len(),
                joints: joints.len(),
            });
        }
        for (c, j) in commands.iter().zip(joints) {
            for (v, field) in [
                (c.position, "position"),
                (c.stiffness, "stiffness"),
                (c.damping, "damping"),
            ] {
                if !v.is_finite() {
                    return Err(Error::NonFinite {
                        joint: j.name.clone(),
                        field,
                    });
                }
            }
        }
        self.out.clear();
        let mut clamped = 0u64;
        for (i, (c, j)) in commands.iter().zip(joints).enumerate() {
            let mut n = 0u64;
            let mut clamp = |v: f32, lo: f32, hi: f32| {
                let r = v.clamp(lo, hi);
                if r != v {
                    n += 1;
                }
                r
            };
            let stiffness = clamp(c.stiffness, 0.0, self.limits.max_stiffness.max(0.0));
            let damping = clamp(c.damping, 0.0, self.limits.max_damping.max(0.0));
            let (lo, hi) = joint_range(j);
            let mut position = clamp(c.position, lo, hi);
            if let (Some(f), true) = (self.limits.effort_fraction, measured) {
                let cap = f.max(0.0) * j.max_effort;
                if cap > 0.0 && cap.is_finite() && stiffness > 0.0 {
                    let q = self.state.get(i).map_or(position, |s| s.position);
                    let reach = cap / stiffness;
                    position = clamp(position, q - reach, q + reach);
                    // A joint measured outside its limits must not drag the target out too.
                    position = position.clamp(lo, hi);
                }
            }
            clamped += n;
            self.out.push(JointCommand {
                position,
                stiffness,
                damping,
            });
        }
        self.clamped = self.clamped.saturating_add(clamped);
        Ok(())
    }
}

/// A joint's position range; an infinite or inverted range is open on that side.
fn joint_range(j: &JointInfo) -> (f32, f32) {
    let lo = if j.lower.is_finite() {
        j.lower
    } else {
        f32::MIN
    };
    let hi = if j.upper.is_finite() {
        j.upper
    } else {
        f32::MAX
    };
    if lo <= hi { (lo, hi) } else { (hi, lo) }
}

impl<E: EndEffector> EndEffector for LimitedEffector<E> {
    fn joints(&self) -> &[JointInfo] {
        self.inner.joints()
    }

    fn command(&mut self, commands: &[JointCommand]) -> Result<()> {
        let measured = self.limits.effort_fraction.is_some() && {
            let n = self.inner.joints().len();
            self.state.resize(n, JointState::default());
            self.inner.read_state(&mut self.state).is_ok()
        };
        self.limit(commands, measured)?;
        self.inner.command(&self.out)
    }

    fn read_state(&self, out: &mut [JointState]) -> Result<()> {
        self.inner.read_state(out)
    }

    fn contacts(&self) -> Vec<LinkContact> {
        self.inner.contacts()
    }

    fn time(&self) -> f64 {
        self.inner.time()
    }

    fn health(&self) -> super::EffectorHealth {
        self.inner.health()
    }

    fn object_pose(&self) -> Option<super::FramePose> {
        self.inner.object_pose()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::effector::DummyEffector;

    fn joint(name: &str) -> JointInfo {
        JointInfo {
            name: name.into(),
            lower: 0.0,
            upper: 1.0,
            max_effort: 0.5,
            max_velocity: 3.0,
        }
    }

    fn cmd(position: f32, stiffness: f32) -> JointCommand {
        JointCommand {
            position,
            stiffness,
            damping: 0.02,
        }
    }

    fn limited(limits: EffectorLimits) -> LimitedEffector<DummyEffector> {
        LimitedEffector::new(DummyEffector::new(vec![joint("a"), joint("b")]), limits)
    }

    #[test]
    fn positions_and_gains_are_clamped() {
        let limits = EffectorLimits {
            max_stiffness: 5.0,
            max_damping: 0.1,
            effort_fraction: None,
        };
        let mut e = limited(limits);
        let c = [
            cmd(1.7, 50.0),
            JointCommand {
                position: -0.3,
                stiffness: -1.0,
                damping: 3.0,
            },
        ];
        e.command(&c).unwrap();
        let sent = e.inner().commands();
        assert_eq!(sent[0], cmd(1.0, 5.0));
        assert_eq!(
            sent[1],
            JointCommand {
                position: 0.0,
                stiffness: 0.0,
                damping: 0.1
            }
        );
        assert_eq!(e.clamped(), 5);
    }

    #[test]
    fn effort_is_capped_around_the_measured_position() {
        let mut e = limited(EffectorLimits::default());
        // At q = 0 with k = 2 and 0.5 N·m rated, the target may be at most 0.25 rad away.
        e.command(&[cmd(1.0, 2.0), cmd(0.1, 2.0)]).unwrap();
        let sent = e.inner().commands();
        assert!((sent[0].position - 0.25).abs() < 1e-6, "{:?}", sent[0]);
        assert_eq!(sent[1].position, 0.1, "within the cap: unchanged");
        let half = EffectorLimits {
            effort_fraction: Some(0.5),
            ..EffectorLimits::default()
        };
        let mut e = limited(half);
        e.command(&[cmd(1.0, 2.0), cmd(1.0, 0.0)]).unwrap();
        let sent = e.inner().commands();
        assert!((sent[0].position - 0.125).abs() < 1e-6);
        assert_eq!(sent[1].position, 1.0, "zero stiffness exerts nothing");
    }

    #[test]
    fn non_finite_commands_are_rejected_and_nothing_is_sent() {
        let mut e = limited(EffectorLimits::default());
        e.command(&[cmd(0.2, 1.0), cmd(0.2, 1.0)]).unwrap();
        for bad in [
            cmd(f32::NAN, 1.0),
            cmd(0.1, f32::INFINITY),
            JointCommand {
                position: 0.1,
                stiffness: 1.0,
                damping: f32::NEG_INFINITY,
            },
        ] {
            let err = e.command(&[cmd(0.5, 1.0), bad]).unwrap_err();
            assert!(
                matches!(&err, Error::NonFinite { joint, .. } if joint == "b"),
                "{err}"
            );
            assert_eq!(
                e.inner().commands()[0].position,
                0.2,
                "previous command kept"
            );
        }
        let err = e.command(&[cmd(0.5, 1.0)]).unwrap_err();
        assert!(matches!(err, Error::CountMismatch { got: 1, .. }), "{err}");
    }
}
