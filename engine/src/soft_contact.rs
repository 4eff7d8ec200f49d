//! Soft-finger contact: torsional friction at the hand's contacts with objects.
//!
//! Rapier's contacts are points, and a point resists no spin about its own normal, so a box
//! pinched between two fingertips turns freely about the pinch axis — any small torque from
//! gravity or the fingers' motion spins it. Real fingertips are soft: each contact is a small
//! patch whose friction resists that spin with a torque of up to `torsional_friction` (a
//! length, m) times its normal force (the soft-finger model of Mason & Salisbury). After every
//! step each hand–object contact gets that torque, bounded so it only slows the relative spin
//! and never reverses it (dry friction, not a spring). The reaction on the finger is left out:
//! finger joints are position controlled and the torque is a few mN·m.

use rapier3d::prelude::*;

use crate::sim::Sim;
use crate::world::{TAG_MASK, TAG_OBJECT};

/// The soft-finger contact model of a simulation: its torsional friction length and the
/// contacts of the step being processed (kept to reuse their allocation every step).
#[derive(Default)]
pub(crate) struct SoftContacts {
    /// Torsional friction length (m; [`crate::HandOptions::torsional_friction`]).
    pub length: f32,
    patches: Vec<Patch>,
}

impl SoftContacts {
    /// The model with torsional friction length `length` (m).
    pub fn new(length: f32) -> Self {
        Self {
            length,
            patches: Vec::new(),
        }
    }
}

/// One contact's spin resistance: the object's body, the hand link's body, the contact
/// normal (world) and the normal impulse it carried over the last step (N·s).
struct Patch {
    object: RigidBodyHandle,
    link: RigidBodyHandle,
    normal: Vec3,
    impulse: f32,
}

impl Sim {
    /// Applies the soft-finger torsional friction of the last step's hand–object contacts.
    pub(crate) fn apply_torsional_friction(&mut self) {
        let length = self.soft.length;
        if !(length.is_finite() && length > 0.0) {
            return;
        }
        let mut patches = std::mem::take(&mut self.soft.patches);
        patches.clear();
        for (pair, _, second) in self.hand_contact_pairs() {
            let (hand, other) = if second {
                (pair.collider2, pair.collider1)
            } else {
                (pair.collider1, pair.collider2)
            };
            let (Some(hand), Some(other)) = (
                self.world.colliders.get(hand),
                self.world.colliders.get(other),
            ) else {
                continue;
            };
            if other.user_data & TAG_MASK != TAG_OBJECT {
                continue;
            }
            let (Some(link), Some(object)) = (hand.parent(), other.parent()) else {
                continue;
            };
            for m in pair.manifolds() {
                let impulse: f32 = m.points.iter().map(|p| p.data.impulse).sum();
                if impulse > 0.0 && m.data.normal.is_finite() {
                    patches.push(Patch {
                        object,
                        link,
                        normal: m.data.normal,
                        impulse,
                    });
                }
            }
        }
        for p in &patches {
            let link_spin = self
                .world
                .bodies
                .get(p.link)
                .map_or(0.0, |b| b.angvel().dot(p.normal));
            let Some(body) = self.world.bodies.get_mut(p.object) else {
                continue;
            };
            if !body.is_dynamic() {
                continue;
            }
            let spin = body.angvel().dot(p.normal) - link_spin;
            let inv_inertia = p
                .normal
                .dot(body.mass_properties().effective_world_inv_inertia * p.normal);
            if !(inv_inertia.is_finite() && inv_inertia > 0.0) {
                continue;
            }
            let bound = length * p.impulse;
            let resist = (spin / inv_inertia).clamp(-bound, bound);
            body.apply_torque_impulse(-resist * p.normal, true);
        }
        self.soft.patches = patches;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::objects::{ObjectShape, ObjectSpec};
    use crate::urdf::load::load_test_str;
    use crate::{HandOptions, SimConfig};

    /// A ball spinning at 10 rad/s about the vertical, resting on a flat fixed palm: its one
    /// contact point is all that can slow the spin. Returns its spin after 0.3 s and how far
    /// it rolled.
    fn spin_after(torsional_friction: f32) -> crate::Result<(f32, f32)> {
        let urdf = r#"<robot name="flat"><link name="palm"><inertial><mass value="1"/>
            <inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial>
            <collision><geometry><box size="0.2 0.2 0.02"/></geometry></collision></link></robot>"#;
        let model = load_test_str(urdf, "flat.urdf")?;
        let mut sim = Sim::new(
            &model,
            &SimConfig {
                hand: HandOptions {
                    torsional_friction,
                    ..HandOptions::default()
                },
                ..SimConfig::default()
            },
        )?;
        let start = Vec3::new(0.0, 0.0, 0.01 + 0.02);
        let ball = sim.add_object(&ObjectSpec {
            name: "ball".into(),
            shape: ObjectShape::Sphere { radius: 0.02 },
            mass: 0.1,
            friction: 1.0,
            pose: Pose::from_translation(start),
        });
        sim.step_n(50, 0.001);
        let body = sim.objects[ball.0].body;
        if let Some(b) = sim.world.bodies.get_mut(body) {
            b.set_angvel(Vec3::new(0.0, 0.0, 10.0), true);
        }
        sim.step_n(300, 0.001);
        let spin = sim
            .world
            .bodies
            .get(body)
            .map_or(f32::NAN, |b| b.angvel().z);
        let rolled = (sim.object_pose(ball)?.translation - start).length();
        Ok((spin, rolled))
    }

    #[test]
    fn a_soft_contact_stops_a_spin_a_point_contact_cannot() -> crate::Result<()> {
        let (free, _) = spin_after(0.0)?;
        assert!(
            free > 9.0,
            "a point contact does not resist spin: {free} rad/s"
        );
        // 1 mm × 0.98 N ≈ 1 mN·m on 16 g·cm²: stopped within ~0.02 s, and never reversed.
        let (soft, rolled) = spin_after(0.001)?;
        assert!(
            (0.0..0.05).contains(&soft),
            "soft contact leaves {soft} rad/s"
        );
        assert!(rolled < 1e-3, "the ball stays where it is: {rolled} m");
        Ok(())
    }
}
