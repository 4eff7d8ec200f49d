//! The simulation's objects: adding plain objects, the pistol-grip tool, the puck and tables
//! to a [`Sim`], and reading their poses, the trigger's travel and the puck's displacement.

use rapier3d::prelude::*;

use crate::error::{Error, Result};
use crate::objects::{
    ObjectId, ObjectKind, ObjectSpec, PistolSpec, PuckSpec, TableSpec, add_pistol, add_plain,
    add_puck, add_table,
};
use crate::sim::Sim;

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

    #[test]
    fn squeezed_trigger_travels_against_its_spring() -> Result<()> {
        let m = crate::builtin::dlr_hit_hand()?;
        let mut sim = Sim::new(
            &m,
            &SimConfig {
                gravity: Vec3::ZERO,
                ..SimConfig::default()
            },
        )?;
        let pose = Pose::from_translation(Vec3::new(0.4, 0.0, 0.0));
        let id = sim.add_pistol(&PistolSpec {
            pose,
            ..PistolSpec::default()
        })?;
        let (handle, trigger) = match sim.objects[id.0].kind {
            ObjectKind::Pistol { trigger } => {
                let (mb, lid) = sim
                    .world
                    .multibody_joints
                    .get(trigger)
                    .ok_or(Error::Invalid("mb".into()))?;
                let link = mb.link(lid).ok_or(Error::Invalid("link".into()))?;
                (sim.objects[id.0].body, link.rigid_body_handle())
            }
            _ => return Err(Error::Invalid("not a pistol".into())),
        };
        // Squeeze with 3 N (the grip takes the reaction): (3 − 1 N preload) / 500 N/m = 4 mm.
        for _ in 0..1500 {
            for (h, f) in [(trigger, -3.0f32), (handle, 3.0)] {
                if let Some(b) = sim.world.bodies.get_mut(h) {
                    b.reset_forces(false);
                    b.add_force(Vec3::X * f, true);
                }
            }
            sim.step(0.001);
        }
        let t = sim
            .trigger_travel(id)
            .ok_or(Error::Invalid("travel".into()))?;
        assert!((t - 0.004).abs() < 1e-3, "travel {t}");
        Ok(())
    }
}
