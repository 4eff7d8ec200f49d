//! Table III: 20 attempts per DoF (alternately positive and negative, the panel's operators
//! in turn), in task space and joint space, each classified as success, no movement, false
//! movement or drop; and, in task space, which manipulation HandyMan recognized for which
//! intended one (the confusion matrix), by the robust recognizer through the whole chain and by
//! the paper's literal Eq. 1 recognizer on the same glove trace.

use handyman::glove::Trace;
use handyman::recognizer::{HandymanConfig, Pipeline, RecognizerKind};
use serde::Serialize;
use tasklib::Gesture;
use tasklib::gesture::{Direction, Dof, Manipulation};
use tasklib::state::MasterState;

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
    /// The manipulation the paper's Eq. 1 recognizer commands most on the same glove trace
    /// by itself (HandyMan and the master, no slave): `XTP`, `none`; empty in joint space.
    pub recognized_paper: String,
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

/// The manipulation that HandyMan with recognizer `kind` commands most on `trace` by itself
/// (recognizer and master state machine, no slave): the DoF whose commanded |Δx| peaks
/// highest, in the direction of that peak (its code, `XTP`), or `none` when no command
/// reaches the noise floor.
pub fn recognized_alone(kind: RecognizerKind, trace: &Trace) -> Result<String> {
    let cfg = HandymanConfig {
        recognizer: kind,
        ..HandymanConfig::default()
    };
    let reports = Pipeline::new(cfg, MasterState::Standby)?.run(&trace.samples)?;
    let mut peak = [0.0f32; 6];
    for r in &reports {
        for (p, &dx) in peak.iter_mut().zip(&r.output.dx) {
            if dx.abs() > p.abs() {
                *p = dx;
            }
        }
    }
    let best = Dof::ALL
        .into_iter()
        .map(|d| (d, peak[d.index()]))
        .filter(|(_, v)| v.abs() >= NOISE_FLOOR)
        .max_by(|a, b| a.1.abs().total_cmp(&b.1.abs()));
    Ok(best.map_or_else(
        || "none".into(),
        |(dof, v)| {
            let dir = if v > 0.0 {
                Direction::Positive
            } else {
                Direction::Negative
            };
            Manipulation { dof, dir }.code().to_string()
        },
    ))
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
    let (results, recognized_paper) = match space {
        Space::Task => {
            let trace = task::attempt_trace(&mut op, manip, seed)?;
            let paper = recognized_alone(RecognizerKind::Paper, &trace)?;
            (task::run_attempt(&trace)?, paper)
        }
        Space::Joint => (vec![joint::attempt(&mut op, manip, seed)?], String::new()),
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
        recognized_paper,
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

    /// Task space's confusion matrix by recognizer `kind` (robust: through the whole chain;
    /// paper: Eq. 1 on the same traces): `[intended][recognized]` counts, intended in
    /// [`Manipulation::ALL`] order, recognized the same plus a last column for none.
    pub fn confusion(&self, kind: RecognizerKind) -> [[u32; 13]; 12] {
        let mut m = [[0u32; 13]; 12];
        for a in self.attempts.iter().filter(|a| a.space == Space::Task) {
            let Some(i) = Manipulation::ALL.iter().position(|m| m.code() == a.manip) else {
                continue;
            };
            let recognized = match kind {
                RecognizerKind::Robust => &a.recognized,
                RecognizerKind::Paper => &a.recognized_paper,
            };
            let j = Manipulation::ALL
                .iter()
                .position(|m| m.code() == recognized)
                .unwrap_or(12);
            m[i][j] += 1;
        }
        m
    }

    /// The share of task-space attempts whose recognized manipulation (by `kind`, as in
    /// [`Table3::confusion`]) is the intended one: the matrix's diagonal over its total.
    pub fn recognition_rate(&self, kind: RecognizerKind) -> f64 {
        let m = self.confusion(kind);
        let total: u32 = m.iter().flatten().sum();
        let diagonal: u32 = (0..12).map(|i| m[i][i]).sum();
        if total == 0 {
            0.0
        } else {
            f64::from(diagonal) / f64::from(total)
        }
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

    #[test]
    fn handyman_alone_names_the_stroke_it_commanded() {
        // The robust recognizer alone on an attempt's trace: the intended manipulation, as the
        // whole chain recognizes it; a trace with no stroke (form and grasp only): none.
        for (dof, a) in [(Dof::XT, 0), (Dof::ZR, 1), (Dof::YT, 2)] {
            let manip = manipulation(dof, a);
            let mut op = handyman::operator::SyntheticOperator::new(11);
            let trace = task::attempt_trace(&mut op, manip, 3).expect("a trace");
            let got = recognized_alone(RecognizerKind::Robust, &trace).expect("recognition");
            assert_eq!(
                got,
                manip.code(),
                "robust recognizer on a {} trace",
                manip.code()
            );
            let paper = recognized_alone(RecognizerKind::Paper, &trace).expect("recognition");
            assert!(
                paper == "none" || Manipulation::ALL.iter().any(|m| m.code() == paper),
                "the paper's recognizer names a manipulation or none, not {paper:?}"
            );
        }
        let still = Trace {
            samples: Vec::new(),
            labels: None,
        };
        assert_eq!(
            recognized_alone(RecognizerKind::Robust, &still).expect("recognition"),
            "none"
        );
    }
}
