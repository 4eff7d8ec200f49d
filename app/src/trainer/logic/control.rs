//! Task space or joint space in the window (the Output panel's switch): the master side
//! sends task commands or the glove's angles, the local slave side and a remote slave execute
//! them; the switch ramps the hand (no jump). A remote slave is switched over the link (a
//! control request it acknowledges) and the window shows the control it reported.

use workcell::Control;

use super::Trainer;
use crate::master_side::SlaveControl;

impl Trainer {
    /// Switches what the master sends and the local slave executes, at any time (the
    /// workcell ramps the joint targets across the switch). A remote slave is asked over the
    /// link ([`crate::master_side::MasterSide::request_control`]): until its control ack
    /// reports the switch, [`Self::remote_control`] says it is switching.
    pub fn set_control(&mut self, control: Control) {
        if self.output.remote().is_some() {
            self.master.request_control(control);
        } else {
            self.master.set_control(control);
        }
        self.output.local_mut().slave_mut().set_control(control);
    }

    /// What the window knows of the remote slave's control (`None` without a remote slave):
    /// what its control ack reported, or that a switch waits for it.
    pub fn remote_control(&self) -> Option<SlaveControl> {
        self.output.remote().map(|r| self.master.slave_control(r))
    }

    /// Whether the local hand is still ramping across a switch of control.
    pub fn output_ramping(&self) -> bool {
        self.output.local().cell().ramping()
    }

    /// What the window executes now.
    pub fn control(&self) -> Control {
        self.master.control()
    }
}

#[cfg(test)]
mod tests {
    use tasklib::adapter::Phase;
    use tasklib::effector::EndEffector;
    use tasklib::link::DropReason;

    use super::*;
    use crate::trainer::TrainerConfig;

    /// Steps `tr` for `seconds`; returns the largest joint-target step between two frames.
    fn run(tr: &mut Trainer, seconds: f64) -> f32 {
        let mut largest = 0.0f32;
        let mut before = tr.output.local().cell().joint_targets().to_vec();
        for _ in 0..(seconds / 0.02).round() as usize {
            tr.step(0.02).unwrap();
            let now = tr.output.local().cell().joint_targets();
            if now.len() == before.len() {
                let d = now
                    .iter()
                    .zip(&before)
                    .map(|(a, b)| (a - b).abs())
                    .fold(0.0, f32::max);
                largest = largest.max(d);
            }
            before = now.to_vec();
        }
        largest
    }

    #[test]
    fn the_window_switches_task_joint_task_without_a_jump() {
        let mut tr = Trainer::new(TrainerConfig::default()).unwrap();
        run(&mut tr, 4.0);
        assert_eq!(tr.control(), Control::Task);
        let cell = tr.output.local().cell();
        let bound = cell
            .sim()
            .unwrap()
            .joints()
            .iter()
            .map(|j| j.upper - j.lower)
            .fold(0.0, f32::max)
            / workcell::control::RAMP_CYCLES;
        tr.set_control(Control::Joint);
        // One frame of the window runs two control cycles (20 ms).
        let to_joint = run(&mut tr, 3.0);
        let slave = tr.output.local().slave();
        assert_eq!(slave.cell().control(), Control::Joint);
        assert!(slave.link().joint() && slave.link().angles().is_some());
        assert_eq!(
            slave.cell().report().map(|r| r.phase),
            Some(Phase::JointSpace)
        );
        tr.set_control(Control::Task);
        let to_task = run(&mut tr, 3.0);
        let slave = tr.output.local().slave();
        assert_ne!(
            slave.cell().report().map(|r| r.phase),
            Some(Phase::JointSpace)
        );
        let c = slave.link().counters();
        assert_eq!(
            c.dropped.get(DropReason::WrongControl),
            0,
            "no frame of the other kind"
        );
        assert_eq!(slave.cell().errors(), 0);
        println!("window switch: largest target step per frame {to_joint:.4} / {to_task:.4} rad");
        // Two ramped control cycles per frame at most; the demo's own motion may be faster
        // than a ramp in task space, so the bound is on the switch into joint space.
        assert!(to_joint <= 2.0 * bound + 1e-4, "{to_joint} > 2 × {bound}");
    }
}
