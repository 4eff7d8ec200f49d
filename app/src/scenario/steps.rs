//! Task lists: `GRASP3,3:XTP:10mm,3:ZRN:15deg,STANDBY`.

use tasklib::gesture::{GraspKind, Manipulation, Trigger};
use tasklib::state::{SlaveState, TriggerState};
use tasklib::{FingerMode, Gesture};

use crate::error::{Error, Result};

/// Commanded amount of a manipulation step without one (mm or degrees).
pub const DEFAULT_AMOUNT: f32 = 10.0;

/// The largest amount one manipulation step may command (mm or degrees).
pub const MAX_AMOUNT: f32 = 3000.0;

/// One step of a scenario: a task code and, for a manipulation, the commanded displacement.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TaskStep {
    /// The task.
    pub task: Gesture,
    /// Commanded displacement along/about the manipulation's DoF, signed by its direction
    /// (mm or degrees); 0 for other tasks.
    pub amount: f32,
}

impl TaskStep {
    /// The slave state that performs this step.
    pub fn slave_state(&self) -> SlaveState {
        match self.task {
            Gesture::Standby | Gesture::Formation(_) => SlaveState::Standby,
            Gesture::Grasp(GraspKind::Pistol) | Gesture::Trigger(Trigger::Release) => {
                SlaveState::Pistol(TriggerState::Released)
            }
            Gesture::Trigger(Trigger::Squeeze) => SlaveState::Pistol(TriggerState::Squeezed),
            Gesture::Grasp(k) => SlaveState::Grasp(k.mode().unwrap_or(FingerMode::Three)),
            Gesture::Manipulate { mode, manip } => SlaveState::Manipulate { mode, manip },
        }
    }

    /// The manipulation, if this step is one.
    pub fn manipulation(&self) -> Option<Manipulation> {
        match self.task {
            Gesture::Manipulate { manip, .. } => Some(manip),
            _ => None,
        }
    }
}

/// Parses a comma-separated task list. A manipulation may carry its amount as a third field
/// (`3:XTP:10mm`, `3:ZRN:15deg`; the unit must match the DoF); without one it is
/// [`DEFAULT_AMOUNT`]. Errors name the step and what is wrong.
pub fn parse_tasks(list: &str) -> Result<Vec<TaskStep>> {
    let steps: Vec<TaskStep> = list
        .split(',')
        .map(str::trim)
        .filter(|s| !s.is_empty())
        .enumerate()
        .map(|(i, s)| {
            parse_step(s).map_err(|e| Error::Invalid(format!("--tasks step {} `{s}`: {e}", i + 1)))
        })
        .collect::<Result<_>>()?;
    if steps.is_empty() {
        return Err(Error::Invalid("--tasks: no tasks given".into()));
    }
    Ok(steps)
}

fn parse_step(s: &str) -> std::result::Result<TaskStep, String> {
    // `MODE:DOFDIR[:AMOUNT]` or `CODE[:AMOUNT]`.
    let parts: Vec<&str> = s.split(':').collect();
    let (code, amount) = match parts.as_slice() {
        [m, d, a] => (format!("{m}:{d}"), Some(*a)),
        [c, a] if c.parse::<u8>().is_err() => (c.to_string(), Some(*a)),
        _ => (s.to_string(), None),
    };
    // The step is named by the caller: only the reason.
    let task: Gesture = code.parse().map_err(|e: tasklib::ParseError| e.reason)?;
    let amount = match (task, amount) {
        (Gesture::Manipulate { manip, .. }, a) => {
            let magnitude = match a {
                Some(a) => parse_amount(a, manip)?,
                None => DEFAULT_AMOUNT,
            };
            manip.dir.sign() * magnitude
        }
        (_, None) => 0.0,
        (_, Some(_)) => return Err("only a manipulation takes an amount".into()),
    };
    Ok(TaskStep { task, amount })
}

fn parse_amount(a: &str, manip: Manipulation) -> std::result::Result<f32, String> {
    let unit = manip.dof.unit();
    let number = a
        .strip_suffix(unit)
        .ok_or_else(|| format!("amount `{a}` must end in `{unit}` for {}", manip.dof))?;
    let v: f32 = number
        .parse()
        .map_err(|_| format!("amount `{a}` is not a number of {unit}"))?;
    if !(v.is_finite() && v > 0.0) {
        return Err(format!(
            "amount `{a}` must be a positive size (the direction is in the code)"
        ));
    }
    if v > MAX_AMOUNT {
        return Err(format!(
            "amount `{a}` is more than a task list commands at once (at most {MAX_AMOUNT:.0} {unit})"
        ));
    }
    Ok(v)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_the_issue_example() {
        let s = parse_tasks("GRASP3,3:XTP:10mm,3:ZRN:15deg,STANDBY").unwrap();
        assert_eq!(s.len(), 4);
        assert_eq!(s[0].slave_state(), SlaveState::Grasp(FingerMode::Three));
        assert_eq!(s[1].amount, 10.0);
        assert_eq!(s[2].amount, -15.0, "negative direction signs the amount");
        assert_eq!(s[3].slave_state(), SlaveState::Standby);
        assert_eq!(parse_tasks("3:YTN").unwrap()[0].amount, -DEFAULT_AMOUNT);
    }

    #[test]
    fn bad_steps_name_the_step() {
        for (list, needle) in [
            ("GRASP3,3:XTP:10deg", "step 2"),
            ("3:XRP:5mm", "must end in `deg`"),
            ("GRASP3:4mm", "only a manipulation"),
            ("3:XTP:-4mm", "positive"),
            ("3:XTP:ymm", "not a number"),
            ("3:XTP:0mm", "positive"),
            ("3:XTP:9999mm", "at most 3000 mm"),
            ("GRASP4", "unknown grasp"),
            ("XTP", "needs a finger mode, e.g. 3:XTP"),
            ("9:XTP", "finger mode must be 2, 3 or 5"),
            ("WAVE", "step 1"),
            (" , ", "no tasks"),
        ] {
            let e = parse_tasks(list).unwrap_err().to_string();
            assert!(e.contains(needle), "{list}: {e}");
        }
    }

    #[test]
    fn pistol_steps_map_to_the_trigger_states() {
        let s = parse_tasks("GRASPPISTOL,TRIGSQ,TRIGREL,FORM3").unwrap();
        assert_eq!(
            s[0].slave_state(),
            SlaveState::Pistol(TriggerState::Released)
        );
        assert_eq!(
            s[1].slave_state(),
            SlaveState::Pistol(TriggerState::Squeezed)
        );
        assert_eq!(
            s[2].slave_state(),
            SlaveState::Pistol(TriggerState::Released)
        );
        assert_eq!(
            s[3].slave_state(),
            SlaveState::Standby,
            "formations are master-only"
        );
    }
}
