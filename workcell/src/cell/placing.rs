//! The object's life cycle in the workcell: re-placing it when it is lost, placing it for a
//! grasp in another finger mode, and starting over with a fresh simulation.

use engine::taskspace::from_frame_pose;
use tasklib::effector::{EffectorLimits, LimitedEffector};
use tasklib::gesture::FingerMode;

use super::{Hand, Workcell};
use crate::error::{Error, Result};
use crate::object::ObjectKind;
use crate::recovery::Recovery;
use crate::scene::build;

/// A grasp site this far (m) from the object's, or an object this much wider or narrower,
/// is another place: the object is placed for it ([`Workcell::place_for`])…
const SITE_MOVES: f32 = 0.005;
/// …or one turned this much (rad).
const SITE_TURNS: f32 = 0.2;

impl Workcell {
    /// Re-places the object at its grasp site (the tray up beneath it) if it is lost, out of
    /// reach or was missed by the last grasp; counted in [`crate::tracker::ObjectStatus::replaced`]. Returns
    /// whether it did.
    pub fn replace_if_lost(&mut self) -> Result<bool> {
        let lost = matches!(
            &self.hand,
            Hand::Sim { object: Some(p), .. } if p.tracker.needs_replacing()
        );
        if lost {
            self.replace()?;
        }
        Ok(lost)
    }

    /// A grasp begun in another finger mode than the object was placed for: where that mode's
    /// grasp site is elsewhere or sized otherwise (beyond [`SITE_MOVES`]: a URDF hand's pinch
    /// and whole-hand grasps meet in different places, and so do the built-in hand's), the
    /// object is placed and sized for it afresh on its tray, the hand open, the session's
    /// counts kept. Returns whether it was. Called as a grasp begins, or while one is
    /// commanded with no hold to keep: an object still in the opening fingers, or still being
    /// set down, is placed too — the new grasp would otherwise close where the object is not.
    pub(super) fn place_for(&mut self, mode: FingerMode) -> Result<bool> {
        if mode == self.config.mode || !self.config.object.is_plain() {
            return Ok(false);
        }
        let (Some(now), Some(next)) = (
            self.adapter.grasp_site(self.config.mode),
            self.adapter.grasp_site(mode),
        ) else {
            return Ok(false);
        };
        let (a, b) = (from_frame_pose(&now.pose), from_frame_pose(&next.pose));
        let moves = (a.translation - b.translation).length() > SITE_MOVES
            || (now.width - next.width).abs() > SITE_MOVES
            || a.rotation.angle_between(b.rotation) > SITE_TURNS;
        if !moves {
            return Ok(false);
        }
        let before = match &mut self.hand {
            Hand::Sim {
                object: Some(p), ..
            } => p.tracker.clone(),
            _ => return Ok(false),
        };
        self.config.mode = mode;
        self.rebuild(self.config.object)?;
        if let Hand::Sim {
            object: Some(p), ..
        } = &mut self.hand
        {
            p.tracker.keep_counts(&before);
            p.tracker.replaced();
        }
        Ok(true)
    }

    /// Re-places the object at its grasp site now, at rest, the tray up beneath it (the
    /// window's "Re-place object"); counted in [`crate::tracker::ObjectStatus::replaced`].
    pub fn replace(&mut self) -> Result<()> {
        let Hand::Sim { hand, object, .. } = &mut self.hand else {
            return Err(Error::NoSimulation("nothing to re-place"));
        };
        let Some(p) = object else {
            return Ok(());
        };
        let sim = hand.inner_mut();
        if let Some((id, tray)) = &p.tray {
            sim.place_support(*id, tray.up)?;
        }
        sim.set_object_pose(p.id, p.site)?;
        p.tracker.replaced();
        Ok(())
    }

    /// Starts over: a fresh simulation (the hand open at rest, the object at its site, the
    /// tracker's counts at zero) on the same clock; the adapter forgets its grasp.
    pub fn reset(&mut self) -> Result<()> {
        self.rebuild(self.config.object)
    }

    /// Starts over with another object (see [`Workcell::reset`]).
    pub fn replace_object(&mut self, kind: ObjectKind) -> Result<()> {
        self.rebuild(kind)
    }

    pub(super) fn rebuild(&mut self, kind: ObjectKind) -> Result<()> {
        let Hand::Sim { hand, offset, .. } = &self.hand else {
            return Err(Error::NoSimulation("nothing to rebuild"));
        };
        let now = hand.inner().time() + *offset;
        let mut config = self.config.clone();
        config.object = kind;
        let (sim, object) = build(&self.model, self.adapter.as_ref(), &config)?;
        self.adapter.reset();
        self.hand = Hand::Sim {
            hand: Box::new(LimitedEffector::new(sim, EffectorLimits::default())),
            object,
            offset: now,
        };
        self.config = config;
        self.grasping = false;
        self.recovery = Recovery::None;
        self.approaching = 0;
        self.held_input = None;
        self.placing = 0;
        self.last = None;
        self.error = None;
        Ok(())
    }
}
