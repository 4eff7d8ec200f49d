//! Closing the grasp's loop on a measured object ([`TaskSpace::correct`]).
//!
//! The rigid-grasp model moves the contacts as if the object were glued to them. A real or
//! simulated object is not: point contacts roll and creep, a pinch twists under gravity, and
//! the object ends a few degrees or millimetres off its target in DoF nobody commanded —
//! stroke after stroke, the error adds up. Where the effector measures the object
//! ([`EndEffector::object_pose`](tasklib::effector::EndEffector::object_pose): the
//! simulation, or a real hand with an object tracker), the fingertips are aimed at the target
//! corrected by the integrated error, so the object itself ends where the targets say; and
//! while the object does not follow (it lags behind, or slips near the edge of what the grasp
//! can do), no DoF is moved further out; if it does not follow for long, its offset is taken
//! as its place in the grasp and what the command asked meanwhile is dropped, as beyond the
//! workspace's edge ([`TaskSpace::step`]). The
//! correction is bounded ([`Feedback`]): a grasp that slips further is not chased, and what is
//! left shows as the object's real motion. Without a measurement the grasp runs open loop, as
//! the paper's did.

use rapier3d::math::{Pose, Rotation};

use super::TaskSpace;

/// How a grasp corrects for the measured object (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Feedback {
    /// Share of the object's remaining error corrected per second (1/s; 0 = open loop): 2 is a
    /// half-second time constant.
    pub rate: f32,
    /// Largest translation the correction may add (m).
    pub max_shift: f32,
    /// Largest rotation the correction may add (rad).
    pub max_turn: f32,
    /// An object further than this from its target (m)…
    pub follow_shift: f32,
    /// …or turned further than this from it (rad) does not follow: no DoF is moved further out
    /// until it does…
    pub follow_turn: f32,
    /// …or until it has not followed for this long (s): the offset left is then accepted as
    /// where the object is in the grasp, what the command asked meanwhile is dropped, and the
    /// command moves it on from there.
    pub accept_after: f32,
}

impl Default for Feedback {
    fn default() -> Self {
        Self {
            rate: 2.0,
            max_shift: 0.003,
            max_turn: 4f32.to_radians(),
            follow_shift: 0.0005,
            follow_turn: 0.5f32.to_radians(),
            accept_after: 0.15,
        }
    }
}

/// An error this many times the correction's bounds is an object the grasp has lost hold of.
const LOST: f32 = 3.0;

/// What the object feedback remembers over one grasp.
#[derive(Debug, Clone, Copy)]
pub(super) struct Tracking {
    /// Applied before every displacement solved for (task frame, on the left).
    pub correction: Pose,
    /// Whether the object does not follow: [`TaskSpace::step`] moves no DoF further out.
    pub lagging: bool,
    /// Set when it did not follow for long: [`TaskSpace::step`] drops what the command asked
    /// meanwhile.
    pub gave_up: bool,
    /// Whether the last [`TaskSpace::step`] held a DoF back (or dropped what it asked)
    /// because the object did not follow.
    pub held: bool,
    /// How long it has not followed (s).
    lag_time: f32,
    /// The offset accepted as the object's place in the grasp (on the measurement's right).
    accepted: Pose,
}

impl Default for Tracking {
    fn default() -> Self {
        Self {
            correction: Pose::IDENTITY,
            lagging: false,
            gave_up: false,
            held: false,
            lag_time: 0.0,
            accepted: Pose::IDENTITY,
        }
    }
}

/// `p` with its rotation vector and translation scaled by `k`, then clamped to `max_turn`
/// (rad) and `max_shift` (m).
fn scaled(p: Pose, k: f32, max_shift: f32, max_turn: f32) -> Pose {
    let turn = (p.rotation.to_scaled_axis() * k).clamp_length_max(max_turn.max(0.0));
    let shift = (p.translation * k).clamp_length_max(max_shift.max(0.0));
    Pose::from_parts(shift, Rotation::from_scaled_axis(turn))
}

impl TaskSpace {
    /// One control cycle (`dt` s) of object feedback. `measured` is the object's displacement
    /// since the latch in the task frame (what [`Self::displacement`] is for the fingertips),
    /// or `None` when there is no trustworthy measurement this cycle (nothing tracked, a
    /// finger off the object, the grasp at its workspace's edge): the correction then stays
    /// as it is. Rotations about the task frame's axes flagged in `uncontrolled` (a pinch
    /// cannot hold a twist about its own axis) are left alone, and so is the motion they
    /// cause.
    ///
    /// The error is the motion that takes the object from where it is to its target; the
    /// correction moves on by `rate · dt` of it and stays within its bounds. An error of more
    /// than three times the bounds (the grasp lost hold of the object) fades the correction
    /// out instead. Nothing happens without a latched grasp or with a rate of 0.
    pub fn correct(
        &mut self,
        measured: Option<Pose>,
        uncontrolled: [bool; 3],
        feedback: &Feedback,
        dt: f32,
    ) {
        let gain = (feedback.rate * dt).clamp(0.0, 1.0);
        let t = &mut self.tracking;
        let Some(measured) = measured.filter(|_| self.grasp.is_some() && gain > 0.0) else {
            t.lagging = false;
            t.lag_time = 0.0;
            return;
        };
        let target = self.reach.moved;
        let at = measured * t.accepted;
        let mut turn = (target.rotation * at.rotation.inverse()).to_scaled_axis();
        for (k, free) in uncontrolled.into_iter().enumerate() {
            if free {
                turn[k] = 0.0;
            }
        }
        let turn_by = Rotation::from_scaled_axis(turn);
        // The error `E` with `E · at = target` for the rotation left in it.
        let shift = target.translation - turn_by * at.translation;
        let lagging =
            shift.length() > feedback.follow_shift || turn.length() > feedback.follow_turn;
        t.lag_time = if lagging { t.lag_time + dt } else { 0.0 };
        if t.lag_time > feedback.accept_after {
            // It has not followed for long: take the object as it sits in the grasp.
            t.accepted = measured.inverse() * target;
            t.lag_time = 0.0;
            t.gave_up = true;
        }
        t.lagging = t.lag_time > 0.0;
        let (max_shift, max_turn) = (feedback.max_shift, feedback.max_turn);
        let c = t.correction;
        t.correction = if shift.length() > LOST * max_shift || turn.length() > LOST * max_turn {
            // Not where any correction would bring it (slipped, knocked about): back to open
            // loop instead of chasing it.
            scaled(c, 1.0 - gain, max_shift, max_turn)
        } else {
            let step = scaled(Pose::from_parts(shift, turn_by), gain, f32::MAX, f32::MAX);
            scaled(c * step, 1.0, max_shift, max_turn)
        };
    }

    /// The correction [`Self::correct`] has built up (task frame; identity when open loop).
    pub fn correction(&self) -> Pose {
        self.tracking.correction
    }

    /// Whether the measured object does not follow the displacement (see [`Self::correct`]).
    pub fn lagging(&self) -> bool {
        self.tracking.lagging
    }

    /// Whether the last [`Self::step`] held a DoF back, or dropped the command beyond it,
    /// because the measured object did not follow the fingertips (closed loop only).
    pub fn held_back(&self) -> bool {
        self.tracking.held
    }
}
