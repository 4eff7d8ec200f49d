//! Joint impedance control.
//!
//! Each independent joint follows `τ = clamp(k·(q* − q) − d·q̇, ±τ_max)`. The stiffness part is
//! realised as Rapier's implicit multibody joint spring (stable for stiff gains on light
//! links) and the damping part as the implicit per-DoF joint damping. When `|k·(q* − q)|`
//! exceeds the torque limit, the spring's rest point is moved to `q ± τ_max/k` so the spring
//! pushes with exactly the limit. Multibody joints report no torque, so the estimate is this
//! same law evaluated on the measured state ([`Impedance::torque`]).

use serde::{Deserialize, Serialize};

/// Impedance command of one joint.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Impedance {
    /// Position target (rad or m).
    pub target: f32,
    /// Stiffness (N·m/rad or N/m).
    pub stiffness: f32,
    /// Damping (N·m·s/rad or N·s/m).
    pub damping: f32,
    /// Torque (force) limit, > 0 (N·m or N).
    pub max_effort: f32,
}

/// Default stiffness of a held joint (N·m/rad).
pub const DEFAULT_STIFFNESS: f32 = 2.0;
/// Default damping of a held joint (N·m·s/rad).
pub const DEFAULT_DAMPING: f32 = 0.02;
/// Torque limit used when the URDF gives none (N·m).
pub const DEFAULT_MAX_EFFORT: f32 = 1.0;

impl Impedance {
    /// Holds `target` with the default gains and the given limit (0 → the default limit).
    pub fn hold(target: f32, max_effort: f32) -> Self {
        Self {
            target,
            stiffness: DEFAULT_STIFFNESS,
            damping: DEFAULT_DAMPING,
            max_effort: if max_effort > 0.0 {
                max_effort
            } else {
                DEFAULT_MAX_EFFORT
            },
        }
    }

    /// Returns a copy with non-finite or negative values replaced by safe ones.
    pub fn sanitized(self) -> Self {
        let pos = |x: f32, d: f32| if x.is_finite() && x >= 0.0 { x } else { d };
        Self {
            target: if self.target.is_finite() {
                self.target
            } else {
                0.0
            },
            stiffness: pos(self.stiffness, 0.0),
            damping: pos(self.damping, 0.0),
            max_effort: if self.max_effort.is_finite() && self.max_effort > 0.0 {
                self.max_effort
            } else {
                f32::MAX
            },
        }
    }

    /// The controller's torque at state `(q, qd)`: the joint torque estimate.
    pub fn torque(&self, q: f32, qd: f32) -> f32 {
        (self.stiffness * (self.target - q) - self.damping * qd)
            .clamp(-self.max_effort, self.max_effort)
    }

    /// The spring rest point that realises the torque-limited stiffness term at `q`.
    pub fn spring_rest(&self, q: f32) -> f32 {
        if self.stiffness <= 0.0 {
            return q;
        }
        let lim = self.max_effort / self.stiffness;
        self.target.clamp(q - lim, q + lim)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn torque_is_clamped_and_rest_moves_with_the_limit() {
        let c = Impedance {
            target: 1.0,
            stiffness: 10.0,
            damping: 0.0,
            max_effort: 2.0,
        };
        assert_eq!(c.torque(0.0, 0.0), 2.0);
        assert!((c.spring_rest(0.0) - 0.2).abs() < 1e-6);
        assert!((c.spring_rest(0.95) - 1.0).abs() < 1e-6);
        assert!((c.torque(0.9, 0.0) - 1.0).abs() < 1e-5);
        let bad = Impedance {
            target: f32::NAN,
            stiffness: -1.0,
            damping: f32::INFINITY,
            max_effort: 0.0,
        };
        let s = bad.sanitized();
        assert_eq!((s.target, s.stiffness, s.damping), (0.0, 0.0, 0.0));
    }
}
