//! Table III's classes, one copy for the command and the tests: each attempt is a success, no
//! movement, a false movement (another manipulation recognized and moving the object, or
//! unintended motion over 10 %), or a drop.

use serde::Serialize;

use crate::scenario::TaskResult;

/// Motion (mm or deg) of another manipulation that counts as the object moving.
pub const MOVED: f32 = 1.0;

/// How one attempt of Table III ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
pub enum Outcome {
    /// The intended manipulation moved the object as asked.
    Success,
    /// Nothing moved the object (or not far enough), and nothing else did either.
    NoMovement,
    /// Another manipulation moved the object, or the intended one moved it in other DoF too.
    FalseMovement,
    /// The object was dropped.
    Drop,
}

impl Outcome {
    /// The four classes in Table III's column order.
    pub const ALL: [Outcome; 4] = [
        Outcome::Success,
        Outcome::NoMovement,
        Outcome::FalseMovement,
        Outcome::Drop,
    ];

    /// The key in `summary.json` and the CSVs.
    pub const fn key(self) -> &'static str {
        match self {
            Outcome::Success => "success",
            Outcome::NoMovement => "no_movement",
            Outcome::FalseMovement => "false_movement",
            Outcome::Drop => "drop",
        }
    }

    /// Table III's column heading.
    pub const fn heading(self) -> &'static str {
        match self {
            Outcome::Success => "success",
            Outcome::NoMovement => "no movement",
            Outcome::FalseMovement => "false movement",
            Outcome::Drop => "drop",
        }
    }

    /// Index in [`Outcome::ALL`].
    pub const fn index(self) -> usize {
        self as usize
    }
}

/// Classifies the tasks one attempt went through (`results`, as `run_trace` reports them) for
/// the intended manipulation `intended` (its code, `3:XTP`): a drop first, then a false
/// movement (another manipulation that moved the object at least [`MOVED`], or an intended
/// episode whose unintended motion failed it), then success if an intended episode succeeded.
pub fn classify(intended: &str, results: &[TaskResult]) -> Outcome {
    if results.iter().any(|r| r.dropped) {
        return Outcome::Drop;
    }
    let false_move = results
        .iter()
        .any(|r| r.task.contains(':') && r.task != intended && r.achieved.abs() >= MOVED);
    let episodes: Vec<&TaskResult> = results.iter().filter(|r| r.task == intended).collect();
    if false_move
        || episodes
            .iter()
            .any(|r| r.note.as_deref().is_some_and(|n| n.contains("unintended")))
    {
        return Outcome::FalseMovement;
    }
    if episodes.iter().any(|r| r.success) {
        Outcome::Success
    } else {
        Outcome::NoMovement
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use tasklib::Gesture;

    fn task(code: &str, achieved: f32, success: bool) -> TaskResult {
        let mut r = TaskResult::new(code.parse::<Gesture>().unwrap_or(Gesture::Standby));
        r.achieved = achieved;
        r.success = success;
        r
    }

    #[test]
    fn a_drop_outranks_everything_and_another_move_is_false() {
        let mut dropped = task("3:XTP", 10.0, true);
        dropped.dropped = true;
        assert_eq!(classify("3:XTP", &[dropped]), Outcome::Drop);
        let other = [task("3:XTP", 10.0, true), task("3:YRN", 2.0, false)];
        assert_eq!(classify("3:XTP", &other), Outcome::FalseMovement);
        let blip = [task("3:XTP", 10.0, true), task("3:YRN", 0.3, true)];
        assert_eq!(classify("3:XTP", &blip), Outcome::Success);
    }

    #[test]
    fn unintended_motion_is_false_and_nothing_is_no_movement() {
        let mut r = task("3:XTP", 10.0, false);
        r.note = Some("unintended motion 2.0 mm is over 10 % of 10.0".into());
        assert_eq!(classify("3:XTP", &[r]), Outcome::FalseMovement);
        assert_eq!(
            classify("3:XTP", &[task("GRASP3", 0.0, true)]),
            Outcome::NoMovement
        );
        assert_eq!(
            classify("3:XTP", &[task("3:XTP", 2.0, false)]),
            Outcome::NoMovement
        );
    }
}
