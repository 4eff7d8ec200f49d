//! The object tracker: what the simulation says about the object every control cycle —
//! where it is, whether the hand holds it, whether it was dropped — measured, never assumed.
//!
//! - **held**: the hand touches it, nothing else carries it (not the tray, not the floor) and
//!   it is not falling (slower than [`FALL_SPEED`]);
//! - **dropped**: a grasp that held it steadily (with the tray all the way down) let go while
//!   the grasp was still commanded (for [`DROP_CYCLES`]), or it came to rest out of reach of
//!   the grasp site (knocked off the tray, on the floor); it stays dropped until the workcell
//!   re-places it;
//! - **in reach**: at rest on the tray (or, with no tray, anywhere off the floor) within
//!   [`REACH_SHARE`] of its width and [`REACH_ANGLE`] of where the tray holds it at the grasp
//!   site — where the next grasp, closing from its preshape, still takes it (a grasp that
//!   does not is re-grasped, see the crate's `recovery`); still moving but already farther
//!   than that, it is out of reach at once (a grasp that begins then re-places it);
//! - **missed**: the last grasp closed on it (reached its hold) but never held it steadily:
//!   the next grasp would close the same way, so the workcell re-places the object first.

use crate::object::ObjectKind;
use engine::taskspace::TaskFrame;
use engine::{ObjectContacts, Pose, Vec3};
use serde::Serialize;
use tasklib::gesture::Direction;
use tasklib::state::SlaveState;

/// Control cycles without a hold, while a grasp that held the object is still commanded, or
/// at rest out of reach, after which the object counts as dropped (0.1 s).
pub const DROP_CYCLES: u32 = 10;
/// How far from where it belongs (as a share of its width) the object may rest and still be
/// within the grasp's reach…
pub const REACH_SHARE: f32 = 0.6;
/// …and how far turned from its place (rad, 60°).
pub const REACH_ANGLE: f32 = 1.05;
/// Cycles a grasp may stay closed (the tray all the way down) without ever holding the
/// object before it counts as lost (0.5 s).
pub const MISS_CYCLES: u32 = 50;
/// Below this speed (m/s) the object is at rest.
pub const REST_SPEED: f32 = 0.01;
/// Above this speed (m/s) an object the hand touches is falling, not held.
pub const FALL_SPEED: f32 = 0.25;

/// The object's state, as the slave reports it and the tests read it.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct ObjectStatus {
    /// Position in the hand's root frame (mm).
    pub position_mm: [f32; 3],
    /// Displacement since the grasp latched, in the task frame (DoF order XR, XT, YR, YT,
    /// ZR, ZT: degrees and mm); zeros without a latched grasp.
    pub displacement: [f32; 6],
    /// Per DoF, the largest displacement reached while that DoF was commanded positive.
    pub peak_positive: [f32; 6],
    /// Per DoF, the smallest (most negative) displacement reached while that DoF was
    /// commanded negative.
    pub peak_negative: [f32; 6],
    /// Whether the hand holds it now (see the module docs).
    pub held: bool,
    /// Whether it rests on the tray.
    pub on_support: bool,
    /// Whether it is within the grasp's reach (see the module docs).
    pub in_reach: bool,
    /// Whether it is lost now: it left a grasp that held it, or lies out of reach; cleared
    /// when it is re-placed.
    pub dropped: bool,
    /// Times it was dropped in this session.
    pub drops: u64,
    /// Times it was re-placed at the grasp site.
    pub replaced: u64,
    /// Grasps that closed on it without ever holding it steadily.
    pub missed_grasps: u64,
    /// Times the slave re-grasped it after losing it while the grasp was still commanded
    /// (each also re-placed it).
    pub regrasps: u64,
    /// The hand's total normal force on it over the last step (N; 0 when untouched).
    pub grip_force_n: f32,
}

/// Follows the object cycle by cycle (see the module docs).
#[derive(Debug, Clone)]
pub struct Tracker {
    kind: ObjectKind,
    width: f32,
    status: ObjectStatus,
    /// The object's pose when the current grasp's task frame latched.
    grasp_start: Option<Pose>,
    /// Whether the current grasp held the object steadily (for [`DROP_CYCLES`] in a row).
    was_held: bool,
    /// Whether the current grasp closed (its adapter reported a hold).
    closed: bool,
    /// Whether the last grasp closed without ever holding the object steadily.
    missed: bool,
    held_for: u32,
    unheld: u32,
    /// Cycles the current grasp has been closed, alone, without ever holding the object.
    closed_empty: u32,
    /// Cycles in a row the object has rested out of reach.
    away: u32,
}

/// What one cycle's measurement needs.
#[derive(Debug, Clone, Copy)]
pub struct Observation {
    /// The object's pose.
    pub pose: Pose,
    /// Its speed (m/s).
    pub speed: f32,
    /// What it touches.
    pub contacts: ObjectContacts,
    /// Where it belongs now: the grasp site carried along by the tray (or the site itself).
    pub home: Pose,
    /// The latched task frame, if any.
    pub frame: Option<TaskFrame>,
    /// The slave's state this cycle.
    pub state: SlaveState,
    /// Whether nothing but the hand can carry the object: the tray (if any) is all the way
    /// down. Holds and drops are judged only then — while the tray drops away, the hand is
    /// still taking the object over.
    pub hand_alone: bool,
    /// Whether the adapter reports a closed grasp (its hold or a manipulation).
    pub closed: bool,
    /// Whether it rests where a tray can carry it (a tray exists).
    pub has_tray: bool,
    /// The hand's total normal force on it (N).
    pub grip_force_n: f32,
}

impl Tracker {
    /// A tracker for an object of `kind`, `width` across.
    pub fn new(kind: ObjectKind, width: f32) -> Self {
        Self {
            kind,
            width: width.max(0.01),
            status: ObjectStatus {
                in_reach: true,
                ..ObjectStatus::default()
            },
            grasp_start: None,
            was_held: false,
            closed: false,
            missed: false,
            held_for: 0,
            unheld: 0,
            closed_empty: 0,
            away: 0,
        }
    }

    /// The status as of the last cycle.
    pub fn status(&self) -> &ObjectStatus {
        &self.status
    }

    /// Whether the object must be re-placed before the next grasp: dropped, out of reach, or
    /// missed by the last grasp.
    pub fn needs_replacing(&self) -> bool {
        self.status.dropped || !self.status.in_reach || self.missed
    }

    /// Whether a grasp still commanded has lost the object: dropped it, or stayed closed for
    /// [`MISS_CYCLES`] without ever holding it.
    pub fn lost_in_grasp(&self) -> bool {
        self.status.dropped || self.closed_empty >= MISS_CYCLES
    }

    /// The object it follows.
    pub const fn kind(&self) -> ObjectKind {
        self.kind
    }

    /// Records a re-grasp (the re-placement that goes with it is [`Self::replaced`]).
    pub fn regrasped(&mut self) {
        self.status.regrasps += 1;
    }

    /// Carries the session's counts (drops, re-placements, missed grasps, re-grasps) over
    /// from `before`, the tracker of the object this one replaces.
    pub fn keep_counts(&mut self, before: &Tracker) {
        let b = &before.status;
        self.status.drops = b.drops;
        self.status.replaced = b.replaced;
        self.status.missed_grasps = b.missed_grasps;
        self.status.regrasps = b.regrasps;
    }

    /// Records a re-placement at the grasp site: no longer dropped, in reach.
    pub fn replaced(&mut self) {
        self.status.replaced += 1;
        self.status.dropped = false;
        self.status.in_reach = true;
        self.missed = false;
        self.closed = false;
        self.was_held = false;
        self.held_for = 0;
        self.unheld = 0;
        self.closed_empty = 0;
        self.grasp_start = None;
    }

    fn drop_now(&mut self) {
        if !self.status.dropped {
            self.status.dropped = true;
            self.status.drops += 1;
        }
    }

    /// Takes one cycle's measurement.
    pub fn update(&mut self, o: &Observation) {
        let s = &mut self.status;
        s.position_mm = (o.pose.translation * 1e3).to_array();
        s.grip_force_n = if o.grip_force_n.is_finite() {
            o.grip_force_n.max(0.0)
        } else {
            0.0
        };
        s.on_support = o.contacts.support;
        s.held = o.contacts.hand_links >= 1
            && !o.contacts.support
            && !o.contacts.environment
            && o.speed < FALL_SPEED;
        let away = (o.pose.translation - o.home.translation).length();
        let turned = self.kind.turned(o.home.rotation, o.pose.rotation);
        let grasping = o.state.is_grasping();
        // Reach is judged with the hand open and the object at rest (a held object is within
        // reach by definition).
        let at_rest = o.speed < REST_SPEED && !s.held && !grasping;
        let near = away <= REACH_SHARE * self.width;
        if s.held {
            s.in_reach = true;
        } else if at_rest {
            let carried = o.contacts.support || !o.has_tray;
            s.in_reach = carried && !o.contacts.environment && near && turned <= REACH_ANGLE;
        } else if !near && !grasping {
            // Knocked or flung away, still moving: wherever it comes to rest, the next grasp
            // does not find it at the site.
            s.in_reach = false;
        }
        match o.frame {
            Some(frame) => {
                let start = *self.grasp_start.get_or_insert(o.pose);
                let d = frame.displacement_of(o.pose * start.inverse());
                s.displacement = d;
                if let SlaveState::Manipulate { manip, .. } = o.state {
                    let i = manip.dof.index();
                    if manip.dir == Direction::Positive {
                        s.peak_positive[i] = s.peak_positive[i].max(d[i]);
                    } else {
                        s.peak_negative[i] = s.peak_negative[i].min(d[i]);
                    }
                }
            }
            None => {
                self.grasp_start = None;
                s.displacement = [0.0; 6];
            }
        }
        let held = s.held;
        let lost_at_rest = at_rest && !s.in_reach;
        if grasping {
            self.closed |= o.closed;
        } else if self.closed {
            // The grasp ended: did it ever hold the object?
            self.missed = !self.was_held;
            if self.missed {
                s.missed_grasps += 1;
            }
            self.closed = false;
        }
        let empty = grasping && o.hand_alone && o.closed && !held && !self.was_held;
        self.closed_empty = if empty { self.closed_empty + 1 } else { 0 };
        if grasping && o.hand_alone {
            if held {
                self.held_for += 1;
                self.was_held |= self.held_for >= DROP_CYCLES;
                self.unheld = 0;
            } else {
                self.held_for = 0;
                if self.was_held {
                    self.unheld += 1;
                    if self.unheld >= DROP_CYCLES {
                        self.drop_now();
                    }
                }
            }
        } else if !self.closed {
            self.was_held = false;
            self.held_for = 0;
            self.unheld = 0;
        }
        // Out of reach for a moment (a contact missed for a cycle while the tray comes up) is
        // not yet lost.
        self.away = if lost_at_rest { self.away + 1 } else { 0 };
        if self.away >= DROP_CYCLES {
            self.drop_now();
        }
    }
}

/// The pose `at` would have if `from` moved to `to` and took it along.
pub fn carried(at: Pose, from: Pose, to: Pose) -> Pose {
    to * from.inverse() * at
}

/// The unit vector of gravity `g`, or straight down when there is none.
pub fn down(g: Vec3) -> Vec3 {
    g.normalize_or(Vec3::NEG_Z)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn obs(pose: Pose, contacts: ObjectContacts, state: SlaveState) -> Observation {
        Observation {
            pose,
            speed: 0.0,
            contacts,
            home: Pose::IDENTITY,
            frame: None,
            state,
            hand_alone: true,
            closed: true,
            grip_force_n: 0.0,
            has_tray: true,
        }
    }

    const HELD: ObjectContacts = ObjectContacts {
        hand_links: 3,
        support: false,
        environment: false,
    };
    const RESTING: ObjectContacts = ObjectContacts {
        hand_links: 0,
        support: true,
        environment: false,
    };

    #[test]
    fn a_grasp_that_lets_go_is_a_drop_and_a_release_is_not() {
        let grasp = SlaveState::Grasp(tasklib::FingerMode::Three);
        let mut t = Tracker::new(ObjectKind::Box, 0.05);
        t.update(&obs(Pose::IDENTITY, HELD, grasp));
        assert!(t.status().held && !t.status().dropped);
        // Settling into the grasp (the tray still under it) is not a drop.
        for _ in 0..2 * DROP_CYCLES {
            t.update(&obs(Pose::IDENTITY, RESTING, grasp));
        }
        assert!(!t.status().dropped, "no steady hold yet");
        for _ in 0..DROP_CYCLES {
            t.update(&obs(Pose::IDENTITY, HELD, grasp));
        }
        for _ in 0..DROP_CYCLES {
            t.update(&obs(Pose::IDENTITY, RESTING, grasp));
        }
        assert!(t.status().dropped && t.status().drops == 1);
        t.replaced();
        t.update(&obs(Pose::IDENTITY, HELD, grasp));
        for _ in 0..3 * DROP_CYCLES {
            t.update(&obs(Pose::IDENTITY, RESTING, SlaveState::Standby));
        }
        let s = t.status();
        assert!(
            !s.dropped && s.drops == 1 && s.replaced == 1 && s.on_support,
            "{s:?}"
        );
    }

    #[test]
    fn out_of_reach_at_rest_is_a_drop() {
        let mut t = Tracker::new(ObjectKind::Box, 0.05);
        let far = Pose::from_translation(Vec3::new(0.0, 0.0, -0.2));
        let floor = ObjectContacts {
            environment: true,
            ..ObjectContacts::default()
        };
        let mut falling = obs(far, ObjectContacts::default(), SlaveState::Standby);
        falling.speed = 1.0;
        t.update(&falling);
        assert!(
            !t.status().dropped && !t.status().in_reach,
            "not dropped while it falls, but already out of reach"
        );
        t.update(&obs(far, floor, SlaveState::Standby));
        assert!(
            !t.status().dropped && !t.status().in_reach,
            "out of reach for a moment"
        );
        for _ in 1..DROP_CYCLES {
            t.update(&obs(far, floor, SlaveState::Standby));
        }
        assert!(t.status().dropped && !t.status().in_reach);
    }

    #[test]
    fn a_contact_missed_for_a_cycle_is_no_drop() {
        let mut t = Tracker::new(ObjectKind::Box, 0.05);
        let home = Pose::IDENTITY;
        for i in 0..3 * DROP_CYCLES {
            // Resting on the tray, its contact missed every few cycles.
            let c = if i % 3 == 0 {
                ObjectContacts::default()
            } else {
                RESTING
            };
            t.update(&obs(home, c, SlaveState::Standby));
        }
        assert!(
            !t.status().dropped && t.status().in_reach,
            "{:?}",
            t.status()
        );
    }
}
