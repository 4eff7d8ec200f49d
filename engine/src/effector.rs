//! [`EndEffector`] for the simulated hand, so adapters never touch Rapier types.
//!
//! Commands keep each joint's torque limit (the URDF effort, or one set with
//! [`Sim::set_impedance`]); [`JointCommand`] carries target, stiffness and damping.

use tasklib::effector::{EndEffector, JointCommand, JointInfo, JointState, LinkContact};

use crate::control::Impedance;
use crate::sim::Sim;

impl EndEffector for Sim {
    fn joints(&self) -> &[JointInfo] {
        self.dof_info()
    }

    fn command(&mut self, commands: &[JointCommand]) -> tasklib::error::Result<()> {
        let n = self.dof_info().len();
        if commands.len() != n {
            return Err(tasklib::error::Error::Invalid(format!(
                "{} joint commands for {n} joints",
                commands.len()
            )));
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
            return Err(tasklib::error::Error::Invalid(format!(
                "state buffer of {} for {n} joints",
                out.len()
            )));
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
}
