//! The joint-space path of the [`Workcell`] ([`Control::Joint`]): the glove's joint angles
//! through the adapter's direct map ([`tasklib::adapter::Adapter::joint_cycle`]), the same
//! tray, simulation and object tracker as the task path, and the switch between the two.

use tasklib::adapter::{CycleReport, GLOVE_ANGLES, TaskInput};
use tasklib::state::SlaveState;

use super::{Hand, PLACE_CYCLES, Workcell};
use crate::control::{Control, GRIP_FLEXION, INDEX_FLEXION, RELEASE_OPENING, SETTLE_CYCLES};
use crate::error::{Error, Result};
use crate::recovery::Recovery;

impl Workcell {
    /// What the slave executes now.
    pub const fn control(&self) -> Control {
        self.control
    }

    /// Switches what the slave executes. Safe at any cycle: the adapter forgets its grasp,
    /// and every joint target is ramped from what the hand was last sent to what the new path
    /// asks for ([`crate::control`]), so the hand does not jump.
    pub fn set_control(&mut self, control: Control) {
        if control == self.control {
            return;
        }
        self.control = control;
        self.ramp.start();
        self.adapter.reset();
        self.recovery = Recovery::None;
        self.held_input = None;
        self.placing = 0;
        self.approaching = 0;
        self.joint_touch = 0;
        self.joint_peak = 0.0;
        self.joint_armed = true;
    }

    /// Whether the hand is in a grasp: a task-space grasp commanded, or the glove closed in
    /// joint space.
    pub const fn is_grasping(&self) -> bool {
        self.grasping
    }

    /// Whether a switch of control is still being ramped.
    pub const fn ramping(&self) -> bool {
        self.ramp.active()
    }

    /// The joint targets last sent to the hand (its driver's joint order), after the ramp.
    pub fn joint_targets(&self) -> &[f32] {
        self.ramp.targets()
    }

    /// One joint-space control cycle: `angles`, the calibrated glove's joint angles (rad,
    /// `handyman::glove::sample::Sensor` order), drive the hand through the adapter's direct
    /// map. The operator grasps while the glove's index is flexed past [`crate::control::GRIP_FLEXION`]: the
    /// object is re-placed at its grasp site if lost when such a grasp begins, the tray drops
    /// away once the fingers have touched it for [`crate::control::SETTLE_CYCLES`] (and comes back up under it at a
    /// release), and the tracker measures
    /// holds and drops as for a task-space grasp. Refused with [`Error::WrongControl`] unless
    /// the control is [`Control::Joint`]. The grasp ends when the glove opens by
    /// [`crate::control::RELEASE_OPENING`] from its tightest: an object that falls then is released, one that
    /// falls while the glove stays closed is dropped.
    pub fn joint_cycle(&mut self, angles: &[f32; GLOVE_ANGLES]) -> Result<CycleReport> {
        self.expect_control(Control::Joint)?;
        let flexion = INDEX_FLEXION
            .iter()
            .map(|&i| angles[i])
            .filter(|v| v.is_finite())
            .sum::<f32>()
            / INDEX_FLEXION.len() as f32;
        // A grasp begins at GRIP_FLEXION and ends when the glove opens: below it, or more than
        // RELEASE_OPENING below the grasp's tightest flexion (a release, not a drop).
        let peak = if self.grasping {
            self.joint_peak.max(flexion)
        } else {
            flexion
        };
        let grasping = if self.grasping {
            flexion >= GRIP_FLEXION && flexion > peak - RELEASE_OPENING
        } else {
            // After a release the glove opens below GRIP_FLEXION before the next grasp.
            self.joint_armed && flexion >= GRIP_FLEXION
        };
        self.joint_peak = if grasping { peak } else { 0.0 };
        self.joint_armed = flexion < GRIP_FLEXION;
        if grasping && !self.grasping {
            self.replace_if_lost()?;
        }
        self.grasping = grasping;
        self.cycles += 1;
        let result = match &mut self.hand {
            Hand::Sim { hand, .. } => self
                .adapter
                .joint_cycle(angles, &mut self.ramp.wrap(hand.as_mut())),
            Hand::Real(hand) => self
                .adapter
                .joint_cycle(angles, &mut self.ramp.wrap(hand.as_mut())),
        };
        match &result {
            Ok(r) => {
                self.last = Some(*r);
                self.error = None;
            }
            Err(e) => {
                self.errors += 1;
                self.error = Some(e.to_string());
            }
        }
        let touching = match &self.hand {
            Hand::Sim {
                hand,
                object: Some(p),
                ..
            } => hand.inner().object_contacts(p.id).hand_links >= 2,
            _ => false,
        };
        self.joint_touch = if grasping && touching {
            self.joint_touch + 1
        } else {
            0
        };
        let settled = self.joint_touch >= SETTLE_CYCLES;
        // A release while the hand holds the object above its tray brings the tray up under
        // it, as a task-space release sets it down (here the glove opens the fingers at once).
        let held = self.object().is_some_and(|o| o.held);
        self.placing = if !grasping && (held || self.placing > 0) && self.placing < PLACE_CYCLES {
            self.placing + 1
        } else {
            0
        };
        let mode = self.config.mode;
        let intent = TaskInput {
            state: if grasping {
                SlaveState::Grasp(mode)
            } else {
                SlaveState::Standby
            },
            targets: [0.0; 6],
        };
        self.advance(settled, grasping && touching, &intent)?;
        Ok(result?)
    }

    /// Refuses a cycle of the path `asked` while the workcell executes the other.
    pub(super) fn expect_control(&mut self, asked: Control) -> Result<()> {
        if self.control == asked {
            return Ok(());
        }
        self.errors += 1;
        let e = Error::WrongControl {
            control: self.control,
            asked,
        };
        self.error = Some(e.to_string());
        Err(e)
    }
}
