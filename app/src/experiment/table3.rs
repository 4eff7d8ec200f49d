//! Table III: 20 attempts per DoF (alternately positive and negative, the panel's operators
//! in turn), in task space and joint space, each classified as success, no movement, false
//! movement or drop; and, in task space, which manipulation HandyMan recognized for which
//! intended one (the confusion matrix).

use serde::Serialize;
use tasklib::Gesture;
use tasklib::gesture::{Direction, Dof, Manipulation};

use super::classify::{Outcome, classify};
use super::panel::{Panel, Space};
use super::{joint, task};
use crate::error::Result;
use crate::scenario::TaskResult;
use crate::scenario::measure::NOISE_FLOOR;

/// Attempts per DoF in the paper (the default of [`Panel::attempts`]).
pub const ATTEMPTS: usize = 20;

/// One attempt, as the CSV lists it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Attempt {
    /// Task or joint space.
    pub space: Space,
    /// The intended manipulation (`XTP`).
    pub manip: &'static str,
    /// The operator's seed.
    pub operator: u64,
    /// The attempt's number within its DoF (0..20).
    pub attempt: usize,
    /// How it ended.
    pub outcome: Outcome,
    /// The manipulation HandyMan recognized with the largest stroke (`XTP`), `none`; joint
    /// space recognizes nothing (empty).
    pub recognized: String,
    /// The object's motion in the intended DoF (mm or deg, signed).
    pub achieved: f32,
    /// `mm` or `deg`.
    pub unit: &'static str,
    /// Why it failed, in words (empty on success).
    pub note: String,
}

/// Table III as measured.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Table3 {
    /// Every attempt, task space first, DoF in order.
    pub attempts: Vec<Attempt>,
}

/// The manipulation of attempt `a` of a DoF: positive on even attempts.
pub fn manipulation(dof: Dof, a: usize) -> Manipulation {
    let dir = if a.is_multiple_of(2) {
        Direction::Positive
    } else {
        Direction::Negative
    };
    Manipulation { dof, dir }
}

/// The manipulation with the largest stroke among a task-space attempt's tasks (its code
/// without the mode, `XTP`), or `none` when no stroke commanded anything.
pub fn recognized(results: &[TaskResult]) -> String {
    results
        .iter()
        .filter(|r| r.stroke.abs() >= NOISE_FLOOR)
        .filter_map(|r| {
            let g: Gesture = r.task.parse().ok()?;
            Some((g.manipulation()?, r.stroke.abs()))
        })
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .map_or_else(|| "none".into(), |(m, _)| m.code().to_string())
}

fn note_of(results: &[TaskResult], intended: &str) -> String {
    let mut notes: Vec<String> = results
        .iter()
        .filter(|r| r.dropped || (r.task.contains(':') && (!r.success || r.task != intended)))
        .map(|r| match &r.note {
            Some(n) => format!("{}: {n}", r.task),
            None => format!("{}: {:+.1} {}", r.task, r.achieved, r.unit),
        })
        .collect();
    notes.dedup();
    notes.join("; ")
}

/// One attempt of `space`: attempt `a` of `dof` by the panel's operator `a / 2` (wrapping).
fn one(panel: &Panel, space: Space, dof: Dof, a: usize) -> Result<Attempt> {
    let manip = manipulation(dof, a);
    let op_index = a / 2;
    let seed = panel.job_seed(3, (dof.index() * 1000 + a) as u64);
    let mut op = panel.operator(op_index, seed);
    let code = Gesture::Manipulate {
        mode: task::MODE,
        manip,
    }
    .code();
    let results = match space {
        Space::Task => task::attempt(&mut op, manip, seed)?,
        Space::Joint => vec![joint::attempt(&mut op, manip, seed)?],
    };
    let outcome = classify(&code, &results);
    let main = results.iter().find(|r| r.task == code);
    Ok(Attempt {
        space,
        manip: manip.code(),
        operator: panel.operator_seed(op_index),
        attempt: a,
        outcome,
        recognized: match space {
            Space::Task => recognized(&results),
            Space::Joint => String::new(),
        },
        achieved: main.map_or(0.0, |r| r.achieved),
        unit: dof.unit(),
        note: if outcome == Outcome::Success {
            String::new()
        } else {
            note_of(&results, &code)
        },
    })
}

/// Runs Table III with `panel` on up to `threads` threads; `progress(done, total)`.
pub fn run(
    panel: &Panel,
    threads: usize,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Table3> {
    let jobs: Vec<(Space, Dof, usize)> = Space::ALL
        .into_iter()
        .flat_map(|s| {
            Dof::ALL
                .into_iter()
                .flat_map(move |d| (0..panel.attempts).map(move |a| (s, d, a)))
        })
        .collect();
    let total = jobs.len();
    let attempts = super::parallel::map(&jobs, threads, &|&(s, d, a)| one(panel, s, d, a), &|n| {
        progress(n, total);
    });
    Ok(Table3 {
        attempts: attempts.into_iter().collect::<Result<_>>()?,
    })
}

impl Table3 {
    /// The attempts of one space and DoF.
    pub fn of(&self, space: Space, dof: Dof) -> impl Iterator<Item = &Attempt> {
        self.attempts
            .iter()
            .filter(move |a| a.space == space && a.manip.starts_with(dof.code()))
    }

    /// `[success, no movement, false movement, drop]` as fractions of the attempts (zeros if
    /// there were none).
    pub fn fractions(&self, space: Space, dof: Dof) -> [f64; 4] {
        let mut counts = [0usize; 4];
        for a in self.of(space, dof) {
            counts[a.outcome.index()] += 1;
        }
        let n: usize = counts.iter().sum();
        counts.map(|c| if n == 0 { 0.0 } else { c as f64 / n as f64 })
    }

    /// Task space's confusion matrix: `[intended][recognized]` counts, intended in
    /// [`Manipulation::ALL`] order, recognized the same plus a last column for none.
    pub fn confusion(&self) -> [[u32; 13]; 12] {
        let mut m = [[0u32; 13]; 12];
        for a in self.attempts.iter().filter(|a| a.space == Space::Task) {
            let Some(i) = Manipulation::ALL.iter().position(|m| m.code() == a.manip) else {
                continue;
            };
            let j = Manipulation::ALL
                .iter()
                .position(|m| m.code() == a.recognized)
                .unwrap_or(12);
            m[i][j] += 1;
        }
        m
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn attempts_alternate_directions_and_the_largest_stroke_is_recognized() {
        assert_eq!(manipulation(Dof::XT, 0).code(), "XTP");
        assert_eq!(manipulation(Dof::XT, 1).code(), "XTN");
        let mut a = TaskResult::new("3:XTP".parse().unwrap_or(Gesture::Standby));
        a.stroke = 9.0;
        let mut b = TaskResult::new("3:YRN".parse().unwrap_or(Gesture::Standby));
        b.stroke = -2.0;
        assert_eq!(recognized(&[b.clone(), a]), "XTP");
        b.stroke = 0.1;
        assert_eq!(recognized(&[b]), "none");
    }
}
