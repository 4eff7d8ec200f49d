//! How a scenario's tasks are judged: one [`TaskResult`] per task, measured from the object
//! the workcell tracks — its motion in the task frame, whether the hand holds it, whether it
//! was dropped.
//!
//! The success rule ([`SUCCESS_RULE`] says it in words for `taskman scenario --help`):
//!
//! - a grasp succeeds when the hand holds the object (a latched task frame); a release when
//!   the hand is open again; a pistol task when the grip holds and the trigger is squeezed
//!   (or released);
//! - a manipulation succeeds when the object, still held, moved at least [`MIN_SHARE`] of the
//!   commanded amount the right way (`reached` = achieved / commanded), or — when the adapter
//!   reported that the command lay beyond the grasp's workspace (`workspace_limit`) — at
//!   least [`LIMITED_ENOUGH`] (or [`MIN_SHARE`] of the command, if less); and the motion in
//!   the other controlled DoF of its kind stays under [`MAX_UNINTENDED`] of the achieved
//!   motion or under [`NOISE_FLOOR`];
//! - `commanded` is what the command asked of the object ([`Asked`]); a manipulation of a
//!   glove trace is measured when the hold after it ends (`run_trace`);
//! - a drop fails any task.

use serde::Serialize;
use tasklib::gesture::{Dof, Manipulation};
use tasklib::state::SlaveState;
use tasklib::{FingerMode, Gesture};
use workcell::{ObjectKind, Workcell};

/// A manipulation succeeds when it moves at least this share of the commanded amount the
/// right way…
pub const MIN_SHARE: f32 = 0.8;
/// …and the largest motion in the other DoF is at most this share of it (or [`NOISE_FLOOR`]).
pub const MAX_UNINTENDED: f32 = 0.1;
/// Unintended motion below this (mm or deg) never fails a task.
pub const NOISE_FLOOR: f32 = 0.5;
/// A manipulation whose command lay beyond the grasp's workspace (the adapter reported the
/// limit) has done what the hand can when it moved this far the right way (mm or deg).
pub const LIMITED_ENOUGH: f32 = 3.0;

/// The success rule in words (`taskman scenario --help`, docs).
pub const SUCCESS_RULE: &str = "A grasp succeeds when the hand holds the object; a release \
    when the hand is open again; a pistol task when the grip holds and the trigger is squeezed \
    (or released). A manipulation succeeds when the object, still held, moved at least 80 % of \
    the command the right way (the `reached` column: achieved / commanded) — or, when the \
    adapter reported that the command lay beyond the grasp's workspace (`limit`), at least \
    3 mm or 3° — and the largest motion in the other DoF of its kind is under 10 % of the \
    achieved motion (or 0.5 mm / 0.5°). `commanded` is what the command asked of the object: \
    from where it was to the new target (the operator's stroke, less what an earlier stroke \
    asked beyond the grasp's reach; never more than the stroke); a manipulation recognized \
    from a glove is measured when the hold after it ends (the object is still on its way when \
    the stroke ends). A drop fails any task. Any failed task makes the command exit with \
    status 1.";

/// The outcome of one task.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TaskResult {
    /// The task's code (`3:XTP`, `GRASP3`, …).
    pub task: String,
    /// Whether it did what it asked.
    pub success: bool,
    /// Motion along/about the commanded DoF (mm or deg; 0 for other tasks).
    pub achieved: f32,
    /// The motion the command asked of the object (mm or deg; 0 for other tasks): from
    /// where the object was to the new target — the operator's stroke, less what an earlier
    /// stroke asked beyond what the grasp could reach (see `stroke`).
    pub commanded: f32,
    /// The operator's stroke: the change of the DoF's target (mm or deg).
    pub stroke: f32,
    /// `achieved / commanded` for a manipulation with a displacement commanded; `null`
    /// otherwise.
    pub reached: Option<f32>,
    /// Whether the adapter reported during the task that the command lay beyond the grasp's
    /// workspace (the fingers held the last reachable pose).
    pub workspace_limit: bool,
    /// Whether the adapter reported during the task that the object did not follow the
    /// fingertips and the displacement was held back (closed loop; no workspace limit, so it
    /// does not excuse a short move).
    pub object_held_back: bool,
    /// `mm`, `deg`, or empty.
    pub unit: &'static str,
    /// Largest motion in the other DoF of the same kind that the grasp controls (mm or deg).
    pub unintended: f32,
    /// Largest motion in the DoF of the other kind (deg during a translation, mm during a
    /// rotation).
    pub unintended_other: f32,
    /// Whether the object was dropped during the task (measured: it left a grasp that held
    /// it, or came to rest out of reach).
    pub dropped: bool,
    /// Whether the hand held the object at the end of the task; `null` when nothing tells
    /// (no simulated object).
    pub held: Option<bool>,
    /// Times the workcell re-placed a lost object before this task's grasp.
    pub replaced: u64,
    /// Whether the scene lets the task be done at all: a pistol task needs the pistol-grip
    /// tool as the object. A task that is not applicable is no success and no failure.
    pub applicable: bool,
    /// For a grasp: how many of its assigned fingers touched the object through the settle
    /// after it latched (the median count, as the adapter read its contacts); `null` for
    /// other tasks and where no adapter reported.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fingers_touching: Option<u8>,
    /// For a grasp: how many fingers the adapter assigned to it; `null` otherwise.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fingers_assigned: Option<u8>,
    /// Simulated time the task took (s).
    pub seconds: f32,
    /// Why it failed or what was special, if anything.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub note: Option<String>,
}

impl TaskResult {
    /// A result for `task`, not (yet) a success.
    pub fn new(task: Gesture) -> Self {
        Self {
            task: task.code(),
            success: false,
            achieved: 0.0,
            commanded: 0.0,
            stroke: 0.0,
            reached: None,
            workspace_limit: false,
            object_held_back: false,
            unit: "",
            unintended: 0.0,
            unintended_other: 0.0,
            dropped: false,
            held: None,
            replaced: 0,
            applicable: true,
            fingers_touching: None,
            fingers_assigned: None,
            seconds: 0.0,
            note: None,
        }
    }

    /// Marks the task as not applicable in `cell`'s scene, if it is not (see
    /// [`TaskResult::applicable`]); returns whether it is applicable.
    pub fn check_applicable(&mut self, state: SlaveState, cell: &Workcell) -> bool {
        let needs_tool = matches!(state, SlaveState::Pistol(_));
        if needs_tool && cell.sim().is_some() && cell.object_kind() != ObjectKind::Pistol {
            self.applicable = false;
            self.note = Some(format!(
                "not applicable: the scene has a {} and no pistol-grip tool (use --object pistol)",
                cell.object_kind()
            ));
        }
        self.applicable
    }
}

/// `share` as a whole percentage that never rounds up across a threshold (79.7 % is 79 %, so
/// "79 %, under 80 %" reads right), after rounding off float noise (0.1 %).
pub fn percent(share: f32) -> f32 {
    ((share * 1000.0).round() / 10.0).trunc()
}

/// Tasks succeeded, tasks applicable, in `results`.
pub fn tally(results: &[TaskResult]) -> (usize, usize) {
    let applicable = results.iter().filter(|r| r.applicable).count();
    let ok = results.iter().filter(|r| r.applicable && r.success).count();
    (ok, applicable)
}

/// What the object's tracker and the workcell counted when a task began, to tell what
/// happened during it.
#[derive(Debug, Clone, Copy, Default)]
pub struct Watch {
    drops: u64,
    replaced: u64,
    limited: u64,
    held_back: u64,
}

impl Watch {
    /// The tracker's and the workcell's counts in `cell` now.
    pub fn start(cell: &Workcell) -> Self {
        let (limited, held_back) = (cell.workspace_limited(), cell.held_back());
        cell.object().map_or(
            Self {
                limited,
                held_back,
                ..Self::default()
            },
            |o| Self {
                drops: o.drops,
                replaced: o.replaced,
                limited,
                held_back,
            },
        )
    }

    /// What the adapter reported since [`Watch::start`]: whether it hit the grasp's
    /// workspace limit, and whether it held the displacement back because the object did not
    /// follow.
    pub fn reported(&self, cell: &Workcell) -> Reported {
        Reported {
            workspace_limit: self.hit_workspace_limit(cell),
            held_back: cell.held_back() > self.held_back,
        }
    }

    /// Whether the adapter reported a target beyond the grasp's workspace since
    /// [`Watch::start`].
    pub fn hit_workspace_limit(&self, cell: &Workcell) -> bool {
        cell.workspace_limited() > self.limited
    }

    /// Fills `r`'s `dropped`, `held` and `replaced` from `cell` now; a drop fails the task.
    pub fn finish(&self, cell: &Workcell, r: &mut TaskResult) {
        let Some(o) = cell.object() else {
            return;
        };
        r.held = Some(o.held);
        r.replaced = o.replaced - self.replaced;
        if o.drops > self.drops {
            r.dropped = true;
            r.success = false;
            r.note
                .get_or_insert_with(|| "the object was dropped".into());
        }
    }
}

/// What a manipulation asked: the motion from where the object was to the new target, and the
/// operator's stroke (the target's change). They differ after a stroke the grasp could not
/// follow in full: the command turning back first takes up what it asked beyond.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Asked {
    /// From where the object was to the new target (mm or deg).
    pub commanded: f32,
    /// The target's change (mm or deg).
    pub stroke: f32,
}

impl Asked {
    /// A stroke from `target` (the DoF's target before) by `stroke`, with the object's
    /// displacement in that DoF at the start `object` (since the grasp latched; `None`: not
    /// measured, taken as at its target). What is asked is never more than the stroke, nor
    /// the other way: an object left short of the last target in the stroke's direction is
    /// asked only the rest, one left behind the other way is asked the stroke.
    pub fn new(target: f32, stroke: f32, object: Option<f32>) -> Self {
        let from = object.unwrap_or(target);
        let to_target = target + stroke - from;
        let commanded = if to_target * stroke > 0.0 {
            stroke.signum() * to_target.abs().min(stroke.abs())
        } else {
            stroke
        };
        Self { commanded, stroke }
    }
}

/// What the adapter reported during a task, besides its phase.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Reported {
    /// A displacement target lay beyond the grasp's workspace.
    pub workspace_limit: bool,
    /// The object did not follow the fingertips; the displacement was held back.
    pub held_back: bool,
}

/// Object motion `d` (the task frame's six DoF) of a `(mode, manip)` manipulation commanded
/// `commanded`, split as [`TaskResult`] reports it and judged by the rule in the module
/// docs. `held`: whether the hand still holds the object; `reported`: what the adapter
/// reported during the task (only a workspace limit excuses a short move).
pub fn manipulation(
    r: &mut TaskResult,
    (mode, manip): (FingerMode, Manipulation),
    Asked { commanded, stroke }: Asked,
    d: [f32; 6],
    held: Option<bool>,
    reported: Reported,
) {
    r.stroke = stroke;
    let limited = reported.workspace_limit;
    r.object_held_back = reported.held_back;
    let i = manip.dof.index();
    r.unit = manip.dof.unit();
    r.commanded = commanded;
    r.achieved = d[i];
    r.workspace_limit = limited;
    for dof in Dof::ALL.into_iter().filter(|&k| k != manip.dof) {
        let v = d[dof.index()].abs();
        if dof.is_rotation() != manip.dof.is_rotation() {
            r.unintended_other = r.unintended_other.max(v);
        } else if mode.allows(dof) {
            r.unintended = r.unintended.max(v);
        }
    }
    let holds = held != Some(false);
    if stroke.abs() < NOISE_FLOOR || commanded.abs() < NOISE_FLOOR {
        // Recognized for a moment, nothing commanded: the grasp only has to hold still.
        r.success = holds;
        r.note = Some(if holds {
            "no displacement commanded".into()
        } else {
            "the hand no longer holds the object".into()
        });
        return;
    }
    // Both signed by the direction: `reached` is negative when the object went the wrong way.
    let reached = r.achieved / commanded;
    r.reached = Some(reached);
    let share = MIN_SHARE * commanded.abs();
    let needed = if limited {
        LIMITED_ENOUGH.min(share)
    } else {
        share
    };
    let right_way = r.achieved * commanded.signum() >= needed.max(f32::EPSILON);
    let clean = r.unintended <= (MAX_UNINTENDED * r.achieved.abs()).max(NOISE_FLOOR);
    r.success = right_way && clean && holds;
    let of = format!(
        "reached {:.1} of {:.1} {} ({:.0} %)",
        r.achieved,
        commanded,
        r.unit,
        percent(reached)
    );
    if !holds {
        r.note = Some("the hand no longer holds the object".into());
    } else if !right_way && limited {
        r.note = Some(format!(
            "{of}: the grasp's workspace ended before {needed:.1} {}",
            r.unit
        ));
    } else if !right_way && reported.held_back {
        r.note = Some(format!(
            "{of}, under {:.0} %: the object did not follow the fingertips and the grasp \
             held the command back (no workspace limit reported)",
            MIN_SHARE * 100.0
        ));
    } else if !right_way {
        r.note = Some(format!(
            "{of}, under {:.0} %, and the adapter reported no workspace limit",
            MIN_SHARE * 100.0
        ));
    } else if !clean {
        r.note = Some(format!(
            "unintended motion {:.1} {} is over {:.0} % of {:.1}",
            r.unintended,
            r.unit,
            MAX_UNINTENDED * 100.0,
            r.achieved.abs()
        ));
    } else if reached < MIN_SHARE {
        r.note = Some(format!("{of}: the grasp's workspace ends there"));
    }
}

/// A manipulation commanded `commanded` that has no task frame to be measured in. `held`:
/// whether the hand holds the object. Held, the grasp was still settling (its frame is
/// latched once the hold settles): a blip with nothing commanded only had to hold still, and
/// does; anything more did not move. Not held, there was no grasp to manipulate.
pub fn without_frame(r: &mut TaskResult, commanded: f32, held: Option<bool>) {
    r.commanded = commanded;
    let note = match held {
        Some(true) if commanded.abs() < NOISE_FLOOR => {
            r.success = true;
            "no displacement commanded (the grasp was still settling)"
        }
        Some(true) => "the grasp was still settling: it had no task frame to move the object in",
        _ => "no grasp to manipulate",
    };
    r.note = Some(note.into());
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn what_a_stroke_asks_after_one_the_grasp_could_not_follow() {
        // The last +20 mm stroke stopped the object at +8 (its edge); turning back 15 mm asks
        // the object for 3 mm (to +5), not 15.
        let a = Asked::new(20.0, -15.0, Some(8.0));
        assert_eq!((a.commanded, a.stroke), (-3.0, -15.0), "{a:?}");
        let a = Asked::new(20.0, 5.0, Some(8.0));
        assert_eq!(a.commanded, 5.0, "never more than the stroke: {a:?}");
        let a = Asked::new(0.0, 10.0, Some(4.0));
        assert_eq!(a.commanded, 6.0, "the object already 4 mm along: {a:?}");
        let a = Asked::new(0.0, -10.0, Some(-14.0));
        assert_eq!(a.commanded, -10.0, "already beyond: the stroke");
        assert_eq!(Asked::new(3.0, 2.0, None).commanded, 2.0);
    }

    fn manipulation() -> TaskResult {
        TaskResult::new("2:YTN".parse::<Gesture>().unwrap())
    }

    #[test]
    fn a_blip_while_the_grasp_settles_holds_still_and_succeeds() {
        let mut r = manipulation();
        without_frame(&mut r, 0.0, Some(true));
        assert!(r.success, "{r:?}");
        assert!(r.note.as_deref().unwrap().contains("still settling"));
    }

    #[test]
    fn a_real_command_while_the_grasp_settles_fails_and_says_why() {
        let mut r = manipulation();
        without_frame(&mut r, -4.0, Some(true));
        assert!(!r.success);
        assert_eq!(r.commanded, -4.0);
        assert!(
            r.note.as_deref().unwrap().contains("no task frame"),
            "{r:?}"
        );
    }

    fn judged(achieved: f32, limited: bool) -> TaskResult {
        judged_with(
            achieved,
            Reported {
                workspace_limit: limited,
                held_back: false,
            },
        )
    }

    fn judged_with(achieved: f32, reported: Reported) -> TaskResult {
        let mut r = TaskResult::new("3:XTP".parse::<Gesture>().unwrap());
        let mut d = [0.0; 6];
        d[Dof::XT.index()] = achieved;
        let manip = "XTP".parse::<Manipulation>().unwrap();
        super::manipulation(
            &mut r,
            (FingerMode::Three, manip),
            Asked::new(0.0, 10.0, None),
            d,
            Some(true),
            reported,
        );
        r
    }

    #[test]
    fn an_object_held_back_is_told_but_excuses_nothing() {
        let r = judged_with(
            5.4,
            Reported {
                workspace_limit: false,
                held_back: true,
            },
        );
        assert!(!r.success && r.object_held_back, "{r:?}");
        assert!(r.note.unwrap().contains("did not follow the fingertips"));
    }

    #[test]
    fn reaching_under_80_percent_without_a_limit_fails_and_says_so() {
        let r = judged(5.4, false);
        assert!(!r.success, "{r:?}");
        assert_eq!(r.reached, Some(0.54));
        assert!(!r.workspace_limit);
        let note = r.note.unwrap();
        assert!(note.contains("reached 5.4 of 10.0 mm (54 %)"), "{note}");
        assert!(note.contains("no workspace limit"), "{note}");
        assert!(judged(8.1, false).success);
    }

    #[test]
    fn percentages_never_round_up_across_the_threshold() {
        assert_eq!(percent(0.797), 79.0);
        assert_eq!(percent(0.54), 54.0);
        assert_eq!(percent(0.8), 80.0);
        assert_eq!(percent(-0.354), -35.0);
        let r = judged(7.97, false);
        assert!(!r.success);
        assert!(r.note.unwrap().contains("(79 %), under 80 %"));
    }

    #[test]
    fn a_reported_workspace_limit_tells_a_short_move_from_a_failure() {
        let r = judged(5.4, true);
        assert!(r.success, "{r:?}");
        assert!(r.workspace_limit);
        assert!(r.note.unwrap().contains("workspace ends there"));
        let r = judged(1.0, true);
        assert!(!r.success, "1 mm is not a move: {r:?}");
        assert!(r.note.unwrap().contains("workspace ended before 3.0 mm"));
        let r = judged(-6.0, true);
        assert!(!r.success, "the wrong way never succeeds: {r:?}");
    }

    #[test]
    fn with_nothing_held_there_is_no_grasp_to_manipulate() {
        for held in [Some(false), None] {
            let mut r = manipulation();
            without_frame(&mut r, 0.0, held);
            assert!(!r.success);
            assert_eq!(r.note.as_deref(), Some("no grasp to manipulate"));
        }
    }
}
