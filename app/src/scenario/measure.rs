//! How a scenario's tasks are judged: one [`TaskResult`] per task, measured from the object
//! the workcell tracks — its motion in the task frame, whether the hand holds it, whether it
//! was dropped.

use serde::Serialize;
use tasklib::gesture::{Dof, Manipulation};
use tasklib::state::SlaveState;
use tasklib::{FingerMode, Gesture};
use workcell::{ObjectKind, Workcell};

/// A manipulation succeeds when it moves at least this share of the commanded amount the
/// right way…
pub const MIN_SHARE: f32 = 0.5;
/// …and the largest motion in the other DoF is at most this share of it (or [`NOISE_FLOOR`]).
pub const MAX_UNINTENDED: f32 = 0.1;
/// Unintended motion below this (mm or deg) never fails a task.
pub const NOISE_FLOOR: f32 = 0.5;
/// In a glove-driven run the operator may command more than the grasp can reach: a
/// manipulation episode that moves this far the right way (mm or deg) has done its job.
pub const MOVED_ENOUGH: f32 = 3.0;

/// The outcome of one task.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TaskResult {
    /// The task's code (`3:XTP`, `GRASP3`, …).
    pub task: String,
    /// Whether it did what it asked.
    pub success: bool,
    /// Motion along/about the commanded DoF (mm or deg; 0 for other tasks).
    pub achieved: f32,
    /// The commanded displacement (mm or deg; 0 for other tasks).
    pub commanded: f32,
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
            unit: "",
            unintended: 0.0,
            unintended_other: 0.0,
            dropped: false,
            held: None,
            replaced: 0,
            applicable: true,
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

/// Tasks succeeded, tasks applicable, in `results`.
pub fn tally(results: &[TaskResult]) -> (usize, usize) {
    let applicable = results.iter().filter(|r| r.applicable).count();
    let ok = results.iter().filter(|r| r.applicable && r.success).count();
    (ok, applicable)
}

/// What the object's tracker counted when a task began, to tell what happened during it.
#[derive(Debug, Clone, Copy, Default)]
pub struct Watch {
    drops: u64,
    replaced: u64,
}

impl Watch {
    /// The tracker's counts in `cell` now.
    pub fn start(cell: &Workcell) -> Self {
        cell.object().map_or_else(Self::default, |o| Self {
            drops: o.drops,
            replaced: o.replaced,
        })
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

/// Object motion `d` (the task frame's six DoF) of a `(mode, manip)` manipulation commanded
/// `commanded`, split as [`TaskResult`] reports it; `enough` (mm or deg) is success even when
/// under [`MIN_SHARE`] of the command. `held`: whether the hand still holds the object.
pub fn manipulation(
    r: &mut TaskResult,
    (mode, manip): (FingerMode, Manipulation),
    commanded: f32,
    enough: Option<f32>,
    d: [f32; 6],
    held: Option<bool>,
) {
    let i = manip.dof.index();
    r.unit = manip.dof.unit();
    r.commanded = commanded;
    r.achieved = d[i];
    for dof in Dof::ALL.into_iter().filter(|&k| k != manip.dof) {
        let v = d[dof.index()].abs();
        if dof.is_rotation() != manip.dof.is_rotation() {
            r.unintended_other = r.unintended_other.max(v);
        } else if mode.allows(dof) {
            r.unintended = r.unintended.max(v);
        }
    }
    let holds = held != Some(false);
    if commanded.abs() < NOISE_FLOOR {
        // Recognized for a moment, nothing commanded: the grasp only has to hold still.
        r.success = holds;
        r.note = Some(if holds {
            "no displacement commanded".into()
        } else {
            "the hand no longer holds the object".into()
        });
        return;
    }
    let share = MIN_SHARE * commanded.abs();
    let needed = enough.map_or(share, |e| e.min(share)).max(f32::EPSILON);
    let right_way = r.achieved * manip.dir.sign() >= needed;
    let clean = r.unintended <= (MAX_UNINTENDED * r.achieved.abs()).max(NOISE_FLOOR);
    r.success = right_way && clean && holds;
    if !holds {
        r.note = Some("the hand no longer holds the object".into());
    } else if !right_way {
        r.note = Some(format!(
            "moved {:.1} {} of the {:.1} commanded",
            r.achieved, r.unit, commanded
        ));
    } else if !clean {
        r.note = Some(format!(
            "unintended motion {:.1} {} is over {:.0} % of {:.1}",
            r.unintended,
            r.unit,
            MAX_UNINTENDED * 100.0,
            r.achieved.abs()
        ));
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
