//! The simulation's objects: adding plain objects, the pistol-grip tool, the puck and tables
//! to a [`Sim`], and reading their poses, the trigger's travel and the puck's displacement.

use rapier3d::prelude::*;

use crate::error::{Error, Result};
use crate::objects::{
    ObjectId, ObjectKind, ObjectSpec, PistolSpec, PuckSpec, TableSpec, add_pistol, add_plain,
    add_puck, add_table,
};
use crate::sim::Sim;
use crate::support::{SupportId, SupportSpec, add_support};
use crate::world::{TAG_ENV, TAG_HAND, TAG_MASK, TAG_OBJECT, TAG_SUPPORT};

/// What an object touches (as of the last step).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct ObjectContacts {
    /// Distinct hand links touching it.
    pub hand_links: u32,
    /// Whether it rests on (touches) a support.
    pub support: bool,
    /// Whether it touches the environment (a table or the floor).
    pub environment: bool,
}

impl Sim {
    /// Adds a plain object.
    pub fn add_object(&mut self, spec: &ObjectSpec) -> ObjectId {
        let id = self.objects.len();
        let o = add_plain(&mut self.world, spec, id);
        self.objects.push(o);
        ObjectId(id)
    }

    /// Adds a pistol-grip tool.
    pub fn add_pistol(&mut self, spec: &PistolSpec) -> Result<ObjectId> {
        let id = self.objects.len();
        let o = add_pistol(&mut self.world, spec, id)
            .ok_or_else(|| Error::Invalid("could not build the pistol tool".into()))?;
        self.objects.push(o);
        Ok(ObjectId(id))
    }

    /// Adds a SpaceMouse-like puck.
    pub fn add_puck(&mut self, spec: &PuckSpec) -> Result<ObjectId> {
        let id = self.objects.len();
        let o = add_puck(&mut self.world, spec, id)
            .ok_or_else(|| Error::Invalid("could not build the puck".into()))?;
        self.objects.push(o);
        Ok(ObjectId(id))
    }

    /// Adds a table.
    pub fn add_table(&mut self, spec: &TableSpec) {
        add_table(&mut self.world, spec);
    }

    /// Adds a support (a kinematic tray that carries objects; hands pass through it).
    pub fn add_support(&mut self, spec: &SupportSpec) -> SupportId {
        let id = self.world.supports.len();
        let s = add_support(&mut self.world, spec, id);
        self.world.supports.push(s);
        SupportId(id)
    }

    /// Sends a support towards `pose`, its translation at `speed` m/s from the next step on
    /// (turning on the way). An unknown support is an error.
    pub fn move_support(&mut self, id: SupportId, pose: Pose, speed: f32) -> Result<()> {
        let s = self
            .world
            .supports
            .get_mut(id.0)
            .ok_or_else(|| Error::Unknown {
                kind: "support",
                name: id.0.to_string(),
            })?;
        s.target = pose;
        s.speed = if speed.is_finite() {
            speed.max(0.0)
        } else {
            0.0
        };
        Ok(())
    }

    /// Puts a support at `pose` at once (and stops it there).
    pub fn place_support(&mut self, id: SupportId, pose: Pose) -> Result<()> {
        self.move_support(id, pose, 0.0)?;
        let h = self.world.supports[id.0].body;
        if let Some(b) = self.world.bodies.get_mut(h) {
            b.set_position(pose, true);
            b.set_next_kinematic_position(pose);
        }
        Ok(())
    }

    /// A support's pose now.
    pub fn support_pose(&self, id: SupportId) -> Result<Pose> {
        self.world
            .supports
            .get(id.0)
            .and_then(|s| self.world.bodies.get(s.body))
            .map(|b| *b.position())
            .ok_or_else(|| Error::Unknown {
                kind: "support",
                name: id.0.to_string(),
            })
    }

    /// Every support's parts as `(support name, world pose, box size)`, for drawing.
    pub fn support_boxes(&self) -> Vec<(String, Pose, Vec3)> {
        let mut out = Vec::new();
        for (_, c) in self.world.colliders.iter() {
            let tag = c.user_data & TAG_MASK;
            if tag != TAG_SUPPORT && tag != TAG_ENV {
                continue;
            }
            let Some(b) = c.shape().as_cuboid() else {
                continue;
            };
            let name = if tag == TAG_SUPPORT {
                self.world
                    .supports
                    .get((c.user_data & 0xffff_ffff) as usize)
                    .map_or_else(|| "support".to_string(), |s| s.name.clone())
            } else {
                "table".to_string()
            };
            out.push((name, *c.position(), b.half_extents * 2.0));
        }
        out
    }

    /// What object `id` touches now: hand links, a support, the environment.
    pub fn object_contacts(&self, id: ObjectId) -> ObjectContacts {
        let want = TAG_OBJECT | id.0 as u128;
        let tag = |h| {
            self.world
                .colliders
                .get(h)
                .map(|c| c.user_data)
                .unwrap_or(0)
        };
        let mut out = ObjectContacts::default();
        let mut links: Vec<u128> = Vec::new();
        for pair in self.world.narrow_phase.contact_pairs() {
            if !pair.has_any_active_contact() {
                continue;
            }
            let (a, b) = (tag(pair.collider1), tag(pair.collider2));
            let other = if a == want {
                b
            } else if b == want {
                a
            } else {
                continue;
            };
            let touching = pair
                .find_deepest_contact()
                .is_some_and(|(_, c)| c.dist <= crate::sensing::CONTACT_DIST)
                || pair.total_impulse_magnitude() > 0.0;
            if !touching {
                continue;
            }
            match other & TAG_MASK {
                TAG_HAND if !links.contains(&other) => links.push(other),
                TAG_SUPPORT => out.support = true,
                TAG_ENV => out.environment = true,
                _ => {}
            }
        }
        out.hand_links = links.len() as u32;
        out
    }

    /// Number of objects.
    pub fn num_objects(&self) -> usize {
        self.objects.len()
    }

    /// Name of an object.
    pub fn object_name(&self, id: ObjectId) -> Option<&str> {
        self.objects.get(id.0).map(|o| o.name.as_str())
    }

    fn object_body(&self, id: ObjectId) -> Result<&RigidBody> {
        self.objects
            .get(id.0)
            .and_then(|o| self.world.bodies.get(o.body))
            .ok_or_else(|| Error::Unknown {
                kind: "object",
                name: id.0.to_string(),
            })
    }

    /// Makes `id` the object the simulated hand measures for its adapter
    /// ([`EndEffector::object_pose`](tasklib::effector::EndEffector::object_pose)), or none.
    /// Errors on an unknown id.
    pub fn track_object(&mut self, id: Option<ObjectId>) -> Result<()> {
        if let Some(id) = id {
            self.object_body(id)?;
        }
        self.tracked = id;
        Ok(())
    }

    /// The object [`Self::track_object`] chose, if any.
    pub fn tracked_object(&self) -> Option<ObjectId> {
        self.tracked
    }

    /// World pose of an object.
    pub fn object_pose(&self, id: ObjectId) -> Result<Pose> {
        Ok(*self.object_body(id)?.position())
    }

    /// Linear velocity of an object (m/s).
    pub fn object_velocity(&self, id: ObjectId) -> Result<Vec3> {
        Ok(self.object_body(id)?.linvel())
    }

    /// Teleports an object (velocity zeroed).
    pub fn set_object_pose(&mut self, id: ObjectId, pose: Pose) -> Result<()> {
        let h = self.objects.get(id.0).map(|o| o.body);
        let b = h
            .and_then(|h| self.world.bodies.get_mut(h))
            .ok_or_else(|| Error::Unknown {
                kind: "object",
                name: id.0.to_string(),
            })?;
        b.set_position(pose, true);
        b.set_linvel(Vec3::ZERO, true);
        b.set_angvel(Vec3::ZERO, true);
        Ok(())
    }

    /// Scales the gravity object `id` feels (0: weightless; the pistol's trigger too).
    pub fn set_object_gravity_scale(&mut self, id: ObjectId, scale: f32) -> Result<()> {
        let o = self.objects.get(id.0).ok_or_else(|| Error::Unknown {
            kind: "object",
            name: id.0.to_string(),
        })?;
        let mut bodies = vec![o.body];
        if let ObjectKind::Pistol { trigger } = o.kind
            && let Some((mb, lid)) = self.world.multibody_joints.get(trigger)
            && let Some(link) = mb.link(lid)
        {
            bodies.push(link.rigid_body_handle());
        }
        for h in bodies {
            if let Some(b) = self.world.bodies.get_mut(h) {
                b.set_gravity_scale(scale, true);
            }
        }
        Ok(())
    }

    /// Trigger travel of a pistol tool (m, 0 = released), `None` for other objects.
    pub fn trigger_travel(&self, id: ObjectId) -> Option<f32> {
        let o = self.objects.get(id.0)?;
        let ObjectKind::Pistol { trigger } = o.kind else {
            return None;
        };
        let (mb, lid) = self.world.multibody_joints.get(trigger)?;
        Some(mb.link(lid)?.joint.coords()[0])
    }

    /// 6-DoF displacement of a puck from its rest pose, `[x, y, z, rx, ry, rz]` (m and a
    /// rotation vector in rad, in the rest frame), `None` for other objects.
    pub fn puck_displacement(&self, id: ObjectId) -> Option<[f32; 6]> {
        let o = self.objects.get(id.0)?;
        let ObjectKind::Puck { rest } = o.kind else {
            return None;
        };
        let pose = self.world.bodies.get(o.body)?.position();
        let rel = rest.inverse() * *pose;
        let r = rel.rotation.to_scaled_axis();
        let t = rel.translation;
        Some([t.x, t.y, t.z, r.x, r.y, r.z])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::SimConfig;

    /// A tray told to turn to a rotation written as the negated quaternion (the same
    /// rotation) carries the box resting on it there without flinging it.
    #[test]
    fn a_support_turning_to_a_negated_quaternion_carries_what_rests_on_it() -> Result<()> {
        let m = crate::builtin::dlr_hit_hand()?;
        let mut sim = Sim::new(&m, &SimConfig::default())?;
        let at = Pose::from_translation(Vec3::new(0.5, 0.0, 0.0));
        let tray = sim.add_support(&crate::SupportSpec {
            name: "tray".into(),
            pose: at,
            // A floor and four walls around the box, 2 mm clear of it.
            parts: [
                (Vec3::new(0.0, 0.0, -0.03), Vec3::new(0.035, 0.035, 0.005)),
                (Vec3::new(0.03, 0.0, -0.015), Vec3::new(0.003, 0.035, 0.01)),
                (Vec3::new(-0.03, 0.0, -0.015), Vec3::new(0.003, 0.035, 0.01)),
                (Vec3::new(0.0, 0.03, -0.015), Vec3::new(0.035, 0.003, 0.01)),
                (Vec3::new(0.0, -0.03, -0.015), Vec3::new(0.035, 0.003, 0.01)),
            ]
            .map(|(c, h)| crate::SupportPart {
                pose: Pose::from_translation(c),
                half_extents: h,
            })
            .to_vec(),
            friction: 1.0,
        });
        let id = sim.add_object(&ObjectSpec::cube("box", 0.05, 0.1, at));
        for _ in 0..300 {
            sim.step(0.001);
        }
        let turned = Rotation::from_rotation_z(0.2);
        sim.move_support(tray, Pose::from_parts(at.translation, -turned), 0.05)?;
        let mut fastest = 0.0f32;
        for _ in 0..600 {
            sim.step(0.001);
            fastest = fastest.max(sim.object_velocity(id)?.length());
        }
        let now = sim.support_pose(tray)?;
        assert!(now.rotation.angle_between(turned) < 1e-3);
        assert!(fastest < 0.1, "the box was flung at {fastest} m/s");
        Ok(())
    }

    #[test]
    fn squeezed_trigger_travels_against_its_spring() -> Result<()> {
        let mut sim = crate::test_rig::weightless_builtin()?;
        let pose = Pose::from_translation(Vec3::new(0.4, 0.0, 0.0));
        let id = sim.add_pistol(&PistolSpec {
            pose,
            ..PistolSpec::default()
        })?;
        let trigger = match sim.objects[id.0].kind {
            ObjectKind::Pistol { trigger } => {
                let (mb, lid) = sim
                    .world
                    .multibody_joints
                    .get(trigger)
                    .ok_or(Error::Invalid("mb".into()))?;
                let link = mb.link(lid).ok_or(Error::Invalid("link".into()))?;
                link.rigid_body_handle()
            }
            _ => return Err(Error::Invalid("not a pistol".into())),
        };
        // Squeeze with 5 N along the trigger's slide while the grip is held in place:
        // (5 − 3 N preload) / 400 N/m = 5 mm.
        for _ in 0..1500 {
            if let Some(b) = sim.world.bodies.get_mut(trigger) {
                b.reset_forces(false);
                let axis = b.rotation() * Vec3::X;
                b.add_force(axis * -5.0, true);
            }
            sim.step(0.001);
            sim.set_object_pose(id, pose)?;
        }
        let t = sim
            .trigger_travel(id)
            .ok_or(Error::Invalid("travel".into()))?;
        assert!((t - 0.005).abs() < 1e-3, "travel {t}");
        Ok(())
    }
}
