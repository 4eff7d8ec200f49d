//! Mimic followers at their stops in the simulation: a follower that its coupling drives past
//! its own limits somewhere in its leader's range is coupled as `q_f = m·q_l + o` while its
//! leader is inside [`Coupling::leader_range`] and as `q_f = limit` beyond ([`update_stops`],
//! before each step), so it rests on its stop while the leader goes on (see
//! [`crate::kinematics`] on why the leader is not stopped).

use rapier3d::prelude::*;

use crate::hand::SimHand;
use crate::kinematics::Coupling;
use crate::world::World;

/// The Rapier coupling `(coeff, offset)` of follower law `c` with its leader at `q_leader`:
/// the coupling itself while the follower moves, `q_f = limit` where it rests on a stop. A
/// leader exactly at the end of [`Coupling::leader_range`] rests the follower too (the same
/// position), so a leader that starts there and moves out does not drag it past its stop.
pub(crate) fn rapier_law(c: &Coupling, q_leader: f32) -> (f32, f32) {
    let (from, to) = c.leader_range;
    if from < q_leader && q_leader < to {
        (c.multiplier, c.offset)
    } else {
        (0.0, c.position(q_leader))
    }
}

/// Switches each follower that can reach a stop between following its leader and resting on
/// its limit, for where its leader will be after a step of `dt` at its velocity now (called
/// before each step, so a follower does not overshoot its stop by the step's motion).
/// Followers that their coupling keeps inside their limits are left alone.
pub(crate) fn update_stops(world: &mut World, hand: &SimHand, dt: f32) {
    for hj in &hand.joints {
        let Some((li, c)) = hj.coupling else {
            continue;
        };
        if !c.stops_inside_leader_range() {
            continue;
        }
        let Some(leader) = hand.joints.get(li) else {
            continue;
        };
        let Some((mb, lid)) = world.multibody_joints.get(leader.handle) else {
            continue;
        };
        let Some(q) = mb.link(lid).map(|l| {
            let v = mb.joint_velocity(l).get(0).copied().unwrap_or(0.0);
            l.joint.coords()[leader.axis] + v * dt
        }) else {
            continue;
        };
        let Some(fid) = world.multibody_joints.get(hj.handle).map(|(_, id)| id) else {
            continue;
        };
        let Some((mb, _)) = world.multibody_joints.get_mut_internal(hj.handle) else {
            continue;
        };
        let (coeff, offset) = rapier_law(&c, q);
        let Some(at) = mb.couplings().iter().position(|k| k.link2 == fid) else {
            continue;
        };
        let now = mb.couplings()[at];
        if (now.coeff, now.offset) != (coeff, offset) {
            // Rewritten in place (Rapier has no mutable access): the solver meets the
            // couplings in the same order whatever the switches before.
            let mut all = mb.couplings().to_vec();
            all[at] = MultibodyDofCoupling {
                coeff,
                offset,
                ..now
            };
            mb.clear_dof_couplings();
            for k in all {
                mb.add_dof_coupling(k);
            }
        }
    }
}
