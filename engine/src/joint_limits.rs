//! Joint limits handed to Rapier only while they act.
//!
//! Rapier builds a constraint for every limited multibody joint every step, each with a solve
//! against the multibody's factored mass matrix, and the solver visits it every iteration; yet
//! the constraint's impulse bounds are `[0, 0]` (it does nothing) unless the joint is already
//! past a limit (`rapier3d`'s `unit_joint_limit_constraint`: `min_enabled = q < lower`,
//! `max_enabled = upper < q`). So before each step a joint strictly inside its limits gets its
//! Rapier limit switched off and one on or past a limit gets it switched on, with the same
//! bounds: the same test Rapier makes on the same coordinates, without the idle constraints (on
//! the built-in hand's grasp ~15 per step, most of them far from their stops).

use rapier3d::prelude::*;

use crate::hand::SimHand;
use crate::world::World;

/// Switches each limited joint's Rapier limit on where the joint is on or past a limit and off
/// where it is strictly inside (called before each step).
pub(crate) fn update_limits(world: &mut World, hand: &SimHand) {
    for hj in &hand.joints {
        let Some([lo, hi]) = hj.limits else {
            continue;
        };
        let Some((mb, id)) = world.multibody_joints.get_mut_internal(hj.handle) else {
            continue;
        };
        let Some(link) = mb.link_mut(id) else {
            continue;
        };
        let q = link.joint.coords()[hj.axis];
        let axis = if hj.axis == 0 {
            JointAxesMask::LIN_X
        } else {
            JointAxesMask::ANG_X
        };
        let data = &mut link.joint.data;
        let acting = !(lo < q && q < hi);
        if acting != data.limit_axes.contains(axis) {
            if acting {
                let jaxis = if hj.axis == 0 {
                    JointAxis::LinX
                } else {
                    JointAxis::AngX
                };
                data.set_limits(jaxis, [lo, hi]);
            } else {
                data.limit_axes.remove(axis);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use crate::{Impedance, Result};

    /// Rapier's limit constraints where they act, off elsewhere: a joint commanded past its
    /// upper limit stops there (its limit switched on), one commanded inside moves freely.
    #[test]
    fn a_joint_driven_past_its_limit_stops_there_and_inside_it_moves_freely() -> Result<()> {
        let mut sim = crate::test_rig::weightless_builtin()?;
        let mcp = sim.dof_index("index_mcp")?;
        let pip = sim.dof_index("middle_pip")?;
        let upper = sim.dof_info()[mcp].upper;
        let push = |target| Impedance {
            target,
            stiffness: 5.0,
            damping: 0.02,
            max_effort: 1.15,
        };
        sim.set_impedance(mcp, push(upper + 1.0))?;
        sim.set_impedance(pip, push(0.5))?;
        sim.step_n(1500, 0.001);
        let q = sim.joint_state(mcp).position;
        assert!(q <= upper + 0.01 && q > upper - 0.05, "{q} vs {upper}");
        let p = sim.joint_state(pip).position;
        assert!((p - 0.5).abs() < 0.02, "{p}");
        Ok(())
    }
}
