//! Pass marks from a panel of good operators: each lesson performed by several seeded
//! synthetic operators through the trainer's whole chain (glove → HandyMan → master → slave →
//! workcell, in simulated time), their lesson metrics, and the marks one standard deviation on
//! the worse side of the panel's mean ([`PassMarks`]).
//!
//! The trainer ships the built-in hand's marks ([`builtin`], `assets/training/pass_marks.json`,
//! written by `taskman pass-marks`); a lesson without marks is shown without them.

use std::path::Path;
use std::sync::OnceLock;

use handyman::operator::SyntheticOperator;
use handyman::operator::live::LiveOperator;
use handyman::training::{AttemptScore, Lesson, LessonMetrics, PassMarks};
use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::trainer::{LiveInput, Trainer, TrainerConfig};

/// The trainer's step in the panel's runs (s), as the window's frames step it.
const STEP_S: f64 = 0.02;

/// The marks of a panel: which hand and operators they come from, and each lesson's marks.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PanelMarks {
    /// The hand the panel ran on.
    pub hand: String,
    /// Panel operators per lesson.
    pub operators: usize,
    /// The first operator's seed (the others follow it).
    pub seed: u64,
    /// Per lesson, its marks.
    pub lessons: Vec<PassMarks>,
}

impl PanelMarks {
    /// The marks of lesson `id`, if the panel ran it.
    pub fn lesson(&self, id: &str) -> Option<&PassMarks> {
        self.lessons.iter().find(|m| m.lesson == id)
    }

    /// Reads panel marks from the JSON `text` of `file` (named in errors).
    pub fn parse(file: &str, text: &str) -> Result<Self> {
        serde_json::from_str(text)
            .map_err(|e| Error::Invalid(format!("{file}: not a pass-marks file: {e}")))
    }

    /// Reads panel marks from `path`.
    pub fn read(path: &Path) -> Result<Self> {
        let bytes = tasklib::file::read_bounded(path, 1 << 20)
            .map_err(|e| Error::Invalid(format!("{}: {e}", path.display())))?;
        let text = String::from_utf8(bytes)
            .map_err(|_| Error::Invalid(format!("{}: not UTF-8 text", path.display())))?;
        Self::parse(&path.display().to_string(), &text)
    }
}

/// The built-in hand's pass marks, shipped with the trainer (`None` if the shipped file does
/// not parse, which a test rules out).
pub fn builtin() -> Option<&'static PanelMarks> {
    static MARKS: OnceLock<Option<PanelMarks>> = OnceLock::new();
    MARKS
        .get_or_init(|| {
            PanelMarks::parse(
                "assets/training/pass_marks.json",
                include_str!("../../../assets/training/pass_marks.json"),
            )
            .ok()
        })
        .as_ref()
}

/// Runs `lesson` once on `hand` (with its TOML overrides `hand_toml`) with the synthetic
/// operator `op`, through the trainer's whole chain in simulated time (the operator performs
/// each prompt); returns its scored attempts. Errors when the lesson does not finish in twice
/// its attempts' time.
pub fn run_lesson(
    hand: &str,
    hand_toml: Option<&Path>,
    lesson: &Lesson,
    op: SyntheticOperator,
) -> Result<Vec<AttemptScore>> {
    let cfg = TrainerConfig {
        hand_toml: hand_toml.map(Path::to_path_buf),
        ..TrainerConfig::default()
    };
    let rate = cfg.rate_hz;
    let mut tr = Trainer::with_hand(hand, cfg)?;
    let live = LiveOperator::with_operator(op, rate)?;
    tr.set_input(Some(LiveInput::Synthetic(Box::new(live))))?;
    tr.start_training(lesson.clone(), true)?;
    let attempt = handyman::training::AttemptConfig::default();
    let per_prompt = attempt.timeout_s + 4.0 * attempt.prerequisite_s + attempt.outcome_wait_s;
    let budget = 2.0 * per_prompt * lesson.prompts.len() as f64;
    while !tr.training().is_some_and(|t| t.is_finished()) {
        if tr.time() > budget {
            return Err(Error::Invalid(format!(
                "lesson {} did not finish in {budget:.0} s of simulated time",
                lesson.id
            )));
        }
        tr.step(STEP_S)?;
    }
    Ok(tr
        .training()
        .map(|t| t.run().results().to_vec())
        .unwrap_or_default())
}

/// The pass marks of `lesson` on `hand` (`hand_toml` as in [`run_lesson`]) from `operators` good synthetic operators (seeds
/// `seed`, `seed + 1`, …); `done` is told after each operator.
pub fn pass_marks(
    hand: &str,
    hand_toml: Option<&Path>,
    lesson: &Lesson,
    operators: usize,
    seed: u64,
    mut done: impl FnMut(),
) -> Result<PassMarks> {
    let mut panel = Vec::with_capacity(operators);
    for k in 0..operators as u64 {
        let attempts = run_lesson(hand, hand_toml, lesson, SyntheticOperator::new(seed + k))?;
        panel.push(LessonMetrics::of_attempts(&attempts));
        done();
    }
    Ok(PassMarks::from_panel(lesson.id, &panel))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_shipped_marks_cover_every_lesson_on_the_built_in_hand() {
        let Some(marks) = builtin() else {
            panic!("assets/training/pass_marks.json does not parse");
        };
        assert_eq!(marks.hand, engine::builtin::DEFAULT_HAND);
        assert!(marks.operators >= 5, "{} operators", marks.operators);
        for l in handyman::training::lessons::all() {
            let m = marks.lesson(l.id);
            assert!(m.is_some_and(|m| !m.marks.is_empty()), "lesson {}", l.id);
        }
    }

    #[test]
    fn the_shipped_marks_are_what_this_build_measures() {
        let Some(shipped) = builtin() else {
            panic!("assets/training/pass_marks.json does not parse");
        };
        let lesson = handyman::training::lessons::by_id("standby");
        let Some(lesson) = lesson else {
            panic!("no standby lesson");
        };
        let now = pass_marks(
            &shipped.hand,
            None,
            &lesson,
            shipped.operators,
            shipped.seed,
            || {},
        );
        assert_eq!(
            now.ok().as_ref(),
            shipped.lesson("standby"),
            "regenerate: taskman pass-marks --out assets/training/pass_marks.json"
        );
    }

    #[test]
    fn a_broken_marks_file_is_named_in_its_error() {
        let e = PanelMarks::parse("marks.json", "{\"hand\": 3}").err();
        assert!(e.is_some_and(|e| e.to_string().contains("marks.json")));
    }
}
