//! What a step has to simulate right now: awake hand bodies and multibodies, contact pairs and
//! points — the counts a step's cost follows (`taskman bench sim` reports them beside its
//! timings), and the hold a benchmark ends in, for replaying it in another simulator.

use serde::Serialize;

use crate::objects::ObjectId;
use crate::sim::Sim;
use crate::world::{TAG_HAND, TAG_MASK};

/// The work of the next step, counted.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize)]
pub struct StepLoad {
    /// Dynamic hand bodies that are awake (a multibody's links sleep together).
    pub awake_hand_bodies: usize,
    /// Dynamic hand bodies in all.
    pub hand_bodies: usize,
    /// Hand multibodies with an awake link: each costs a mass matrix, its factorization and
    /// forward kinematics per step, the bulk of a step on a hand.
    pub awake_multibodies: usize,
    /// Collider pairs with at least one active contact.
    pub contact_pairs: usize,
    /// Active contact points over those pairs (each one a solver constraint).
    pub contact_points: usize,
}

/// One DoF of a held grasp: where it is and what holds it there.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct HeldJoint {
    /// The joint's name.
    pub name: String,
    /// Its position (rad or m).
    pub position: f32,
    /// Its impedance command: target (rad or m), stiffness, damping, torque limit.
    pub command: crate::control::Impedance,
}

/// A held grasp as it stands: the object's pose in the palm frame, every DoF's position and
/// command — enough to rebuild the same hold in another simulator (the MuJoCo anchor of
/// `bench/mujoco/grasp3.py`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct HoldState {
    /// The object's position in the palm frame (m).
    pub object_position: [f32; 3],
    /// The object's orientation in the palm frame (quaternion x, y, z, w).
    pub object_rotation: [f32; 4],
    /// The object's mass (kg).
    pub object_mass: f32,
    /// The object's half extents (m) if it is a box.
    pub object_half_extents: Option<[f32; 3]>,
    /// The independent DoF in command order.
    pub joints: Vec<HeldJoint>,
}

impl Sim {
    /// What the next step has to simulate.
    pub fn step_load(&self) -> StepLoad {
        let w = &self.world;
        let hand_dynamic = |b: &rapier3d::dynamics::RigidBody| {
            b.is_dynamic() && b.user_data & TAG_MASK == TAG_HAND
        };
        let mut load = StepLoad::default();
        for (_, b) in w.bodies.iter() {
            if hand_dynamic(b) {
                load.hand_bodies += 1;
                load.awake_hand_bodies += usize::from(!b.is_sleeping());
            }
        }
        load.awake_multibodies = w
            .multibody_joints
            .multibodies()
            .filter(|mb| {
                mb.links()
                    .filter_map(|l| w.bodies.get(l.rigid_body_handle()))
                    .any(|b| hand_dynamic(b) && !b.is_sleeping())
            })
            .count();
        for pair in w.narrow_phase.contact_pairs() {
            if pair.has_any_active_contact() {
                load.contact_pairs += 1;
                load.contact_points += pair
                    .solver_manifolds()
                    .iter()
                    .map(|m| m.data.solver_contacts.len())
                    .sum::<usize>();
            }
        }
        load
    }

    /// The hold as it stands on `object`: its pose relative to the palm, every DoF's position
    /// and command. `None` if there is no such object.
    pub fn hold_state(&self, object: ObjectId) -> Option<HoldState> {
        let body = self.world.bodies.get(self.objects.get(object.0)?.body)?;
        let pose = *body.position();
        let half = body
            .colliders()
            .iter()
            .filter_map(|&c| self.world.colliders.get(c))
            .find_map(|c| c.shape().as_cuboid().map(|b| b.half_extents))
            .map(|h| [h.x, h.y, h.z]);
        let palm = self
            .world
            .bodies
            .get(self.hand.palm)
            .map(|b| *b.position())?;
        let rel = palm.inverse() * pose;
        let t = rel.translation;
        let r = rel.rotation;
        let joints = self
            .dof_info()
            .iter()
            .enumerate()
            .map(|(i, j)| {
                Some(HeldJoint {
                    name: j.name.clone(),
                    position: self.joint_state(i).position,
                    command: self.impedance(i)?,
                })
            })
            .collect::<Option<Vec<_>>>()?;
        Some(HoldState {
            object_position: [t.x, t.y, t.z],
            object_rotation: [r.x, r.y, r.z, r.w],
            object_mass: body.mass(),
            object_half_extents: half,
            joints,
        })
    }
}

#[cfg(test)]
mod tests {
    use crate::objects::ObjectSpec;
    use crate::{Pose, Result, Vec3};

    #[test]
    fn an_idle_hand_falls_asleep_and_a_resting_object_is_one_contact_pair() -> Result<()> {
        let mut sim = crate::test_rig::weightless_builtin()?;
        let load = sim.step_load();
        assert_eq!(load.hand_bodies, 20, "{load:?}"); // 5 fingers x 4 moving links
        assert_eq!(load.contact_pairs, 0);
        sim.step_n(3000, 0.001);
        let idle = sim.step_load();
        assert_eq!(
            (idle.awake_hand_bodies, idle.awake_multibodies),
            (0, 0),
            "{idle:?}"
        );
        // A box in the open hand's way, touching the index fingertip, wakes that finger only.
        let tip = sim.link_pose("index_tip")?.translation;
        let at = Pose::from_translation(tip + Vec3::new(0.0, 0.0, 0.0095));
        let id = sim.add_object(&ObjectSpec::cube("box", 0.02, 0.05, at));
        sim.step_n(5, 0.001);
        let touched = sim.step_load();
        assert!(
            touched.contact_pairs >= 1 && touched.contact_points >= 1,
            "{touched:?}"
        );
        assert_eq!(touched.awake_multibodies, 1, "{touched:?}");
        let hold = sim.hold_state(id).ok_or(crate::Error::Unknown {
            kind: "object",
            name: "box".into(),
        })?;
        assert_eq!(hold.joints.len(), 15);
        assert!(
            (hold.object_position[2] - (tip.z + 0.0095)).abs() < 0.01,
            "{hold:?}"
        );
        assert_eq!(hold.object_half_extents, Some([0.01; 3]));
        assert!((hold.object_mass - 0.05).abs() < 1e-6, "{hold:?}");
        Ok(())
    }
}
