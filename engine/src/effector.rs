//! [`EndEffector`] for the simulated hand, so adapters never touch Rapier types.
//!
//! Commands keep each joint's torque limit (the URDF effort, or one set with
//! [`Sim::set_impedance`]); [`JointCommand`] carries target, stiffness and damping.

use tasklib::effector::{EndEffector, FramePose, JointCommand, JointInfo, JointState, LinkContact};

use crate::control::Impedance;
use crate::sim::Sim;
use crate::taskspace::to_frame_pose;

impl EndEffector for Sim {
    fn joints(&self) -> &[JointInfo] {
        self.dof_info()
    }

    fn command(&mut self, commands: &[JointCommand]) -> tasklib::error::Result<()> {
        let n = self.dof_info().len();
        if commands.len() != n {
            return Err(tasklib::error::Error::CountMismatch {
                what: "joint commands",
                got: commands.len(),
                joints: n,
            });
        }
        for (i, c) in commands.iter().enumerate() {
            let max_effort = self.impedance(i).map(|c| c.max_effort).unwrap_or(f32::MAX);
            let imp = Impedance {
                target: c.position,
                stiffness: c.stiffness,
                damping: c.damping,
                max_effort,
            };
            self.set_impedance(i, imp)
                .map_err(|e| tasklib::error::Error::Effector(e.to_string()))?;
        }
        Ok(())
    }

    fn read_state(&self, out: &mut [JointState]) -> tasklib::error::Result<()> {
        let n = self.dof_info().len();
        if out.len() != n {
            return Err(tasklib::error::Error::CountMismatch {
                what: "state slots",
                got: out.len(),
                joints: n,
            });
        }
        for (i, s) in out.iter_mut().enumerate() {
            *s = self.joint_state(i);
        }
        Ok(())
    }

    fn contacts(&self) -> Vec<LinkContact> {
        self.link_contacts()
    }

    fn time(&self) -> f64 {
        Sim::time(self)
    }

    /// The tracked object's pose ([`Sim::track_object`]) in the hand's root frame.
    fn object_pose(&self) -> Option<FramePose> {
        let world = Sim::object_pose(self, self.tracked_object()?).ok()?;
        let root = self.world.bodies.get(self.hand.palm)?.position();
        Some(to_frame_pose(root.inverse() * world))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hand::HandOptions;
    use crate::objects::ObjectSpec;
    use crate::sim::SimConfig;
    use crate::taskspace::from_frame_pose;
    use rapier3d::math::{Pose, Vec3};

    #[test]
    fn the_tracked_object_is_reported_in_the_hands_root_frame() -> crate::Result<()> {
        let m = crate::builtin::dlr_hit_hand()?;
        let mut sim = Sim::new(
            &m,
            &SimConfig {
                gravity: Vec3::ZERO,
                hand: HandOptions {
                    kinematic_mount: true,
                    ..HandOptions::default()
                },
                ..SimConfig::default()
            },
        )?;
        let at = Pose::from_translation(Vec3::new(0.3, 0.1, 0.2));
        let id = sim.add_object(&ObjectSpec::cube("box", 0.05, 0.1, at));
        assert_eq!(EndEffector::object_pose(&sim), None, "nothing tracked yet");
        assert!(sim.track_object(Some(crate::ObjectId(id.0 + 1))).is_err());
        sim.track_object(Some(id))?;
        let mount = Pose::from_translation(Vec3::new(0.0, 0.0, 0.05));
        sim.set_mount_pose(mount);
        sim.step_n(5, 0.001);
        let reported = EndEffector::object_pose(&sim).map(|p| from_frame_pose(&p));
        let expected = mount.inverse() * Sim::object_pose(&sim, id)?;
        let off = reported.map(|p| (p.translation - expected.translation).length());
        assert!(
            off.is_some_and(|d| d < 1e-4),
            "{reported:?} vs {expected:?}"
        );
        sim.track_object(None)?;
        assert_eq!(EndEffector::object_pose(&sim), None);
        Ok(())
    }
}
