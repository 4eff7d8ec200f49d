//! Running a lesson: one attempt per prompt, each a window of recognition cycles that ends
//! shortly after the target is recognized (to see what follows) or at a deadline.

use serde::{Deserialize, Serialize};

use crate::operator::live;
use crate::recognizer::CycleReport;
use crate::training::lessons::{Lesson, Prompt};
use crate::training::score::{AttemptScore, ScoreConfig, mean_score, score_attempt};
use tasklib::gesture::Gesture;
use tasklib::state::MasterState;

/// How long attempts last.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct AttemptConfig {
    /// Time allowed for the target itself (s).
    pub timeout_s: f64,
    /// Extra time per prerequisite gesture (formation, grasp …) (s).
    pub prerequisite_s: f64,
    /// How long the window stays open after the target is recognized (s).
    pub settle_s: f64,
    /// How the attempt is scored.
    pub score: ScoreConfig,
}

impl Default for AttemptConfig {
    fn default() -> Self {
        Self {
            timeout_s: 6.0,
            prerequisite_s: 2.5,
            settle_s: 0.6,
            score: ScoreConfig::default(),
        }
    }
}

/// The attempt in progress.
#[derive(Debug, Clone)]
struct Attempt {
    target: Gesture,
    expected: Vec<Gesture>,
    start_t: f64,
    deadline: f64,
    recognized_at: Option<f64>,
    cycles: Vec<CycleReport>,
}

/// A lesson being run (see the module doc).
#[derive(Debug, Clone)]
pub struct LessonRun {
    lesson: Lesson,
    cfg: AttemptConfig,
    index: usize,
    current: Option<Attempt>,
    results: Vec<AttemptScore>,
}

impl LessonRun {
    /// A run of `lesson`, at its first prompt, no attempt started.
    pub fn new(lesson: Lesson, cfg: AttemptConfig) -> Self {
        Self {
            lesson,
            cfg,
            index: 0,
            current: None,
            results: Vec::new(),
        }
    }

    /// The lesson.
    pub fn lesson(&self) -> &Lesson {
        &self.lesson
    }

    /// The settings.
    pub fn config(&self) -> &AttemptConfig {
        &self.cfg
    }

    /// The current prompt (`None` once every prompt was attempted).
    pub fn prompt(&self) -> Option<&Prompt> {
        self.lesson.prompts.get(self.index)
    }

    /// Index of the current prompt.
    pub fn prompt_index(&self) -> usize {
        self.index
    }

    /// Whether an attempt is in progress.
    pub fn in_attempt(&self) -> bool {
        self.current.is_some()
    }

    /// Whether every prompt has been attempted.
    pub fn is_finished(&self) -> bool {
        self.index >= self.lesson.prompts.len()
    }

    /// Starts the attempt at the current prompt at time `t` with the master in `state`.
    /// Returns what to perform, in order (the prerequisites, then the target) — what a
    /// synthetic operator is told to do, and what the trainee is shown — or `None` when the
    /// lesson is finished. Restarting an attempt in progress discards it.
    pub fn begin(&mut self, t: f64, state: MasterState) -> Option<Vec<Gesture>> {
        let target = self.prompt()?.target;
        let plan = live::plan(state, target);
        let expected: Vec<Gesture> = plan
            .iter()
            .copied()
            .take(plan.len().saturating_sub(1))
            .collect();
        let deadline = t + self.cfg.timeout_s + self.cfg.prerequisite_s * expected.len() as f64;
        self.current = Some(Attempt {
            target,
            expected,
            start_t: t,
            deadline,
            recognized_at: None,
            cycles: Vec::new(),
        });
        Some(plan)
    }

    /// Seconds left in the attempt at time `t` (`None` with no attempt).
    pub fn time_left(&self, t: f64) -> Option<f64> {
        self.current.as_ref().map(|a| (a.deadline - t).max(0.0))
    }

    /// Feeds one recognition cycle. When it ends the attempt (the target was recognized and
    /// `settle_s` passed, or the deadline), returns its score and moves to the next prompt.
    pub fn observe(&mut self, r: &CycleReport) -> Option<AttemptScore> {
        let a = self.current.as_mut()?;
        a.cycles.push(*r);
        let t = r.output.t;
        if a.recognized_at.is_none() && r.output.gesture == Some(a.target) && r.rejection.is_none()
        {
            a.recognized_at = Some(t);
        }
        let done = a
            .recognized_at
            .is_some_and(|t0| t - t0 >= self.cfg.settle_s)
            || t >= a.deadline;
        done.then(|| self.finish())
    }

    /// Lets time pass without a cycle (a source that paused or ended): at `t` past the
    /// deadline, or `settle_s` after the recognition, the attempt ends and is scored.
    pub fn tick(&mut self, t: f64) -> Option<AttemptScore> {
        let a = self.current.as_ref()?;
        let done = a
            .recognized_at
            .is_some_and(|t0| t - t0 >= self.cfg.settle_s)
            || t >= a.deadline;
        done.then(|| self.finish())
    }

    /// Ends the attempt in progress now and scores it (`None` with no attempt).
    pub fn finish_now(&mut self) -> Option<AttemptScore> {
        self.current.is_some().then(|| self.finish())
    }

    /// Skips the current prompt without scoring it.
    pub fn skip(&mut self) {
        self.current = None;
        self.index += 1;
    }

    fn finish(&mut self) -> AttemptScore {
        let s = match self.current.take() {
            Some(a) => score_attempt(a.target, &a.expected, &a.cycles, a.start_t, &self.cfg.score),
            None => score_attempt(Gesture::Standby, &[], &[], 0.0, &self.cfg.score),
        };
        self.results.push(s.clone());
        self.index += 1;
        s
    }

    /// The scores so far, in prompt order.
    pub fn results(&self) -> &[AttemptScore] {
        &self.results
    }

    /// The lesson score: the mean of the attempts so far (`None` before the first).
    pub fn score(&self) -> Option<f32> {
        mean_score(&self.results)
    }
}

/// The overall score over several lessons' results: the mean of their lesson scores.
pub fn overall_score(lessons: &[&[AttemptScore]]) -> Option<f32> {
    let scores: Vec<f32> = lessons
        .iter()
        .filter_map(|l| mean_score(l.iter()))
        .collect();
    (!scores.is_empty()).then(|| scores.iter().sum::<f32>() / scores.len() as f32)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::recognizer::CycleOutput;
    use crate::training::lessons;

    fn report(t: f64, g: Option<Gesture>, state: MasterState) -> CycleReport {
        CycleReport {
            output: CycleOutput {
                t,
                gesture: g,
                scores: [0.0; 12],
                threshold: 0.3,
                rates: [0.0; 10],
                dx: [0.0; 6],
                active: None,
                still: true,
            },
            state,
            rejection: None,
            released: false,
        }
    }

    #[test]
    fn attempts_end_after_settling_or_at_the_deadline() {
        let lesson = lessons::by_id("formations").unwrap_or_else(|| lessons::all()[0].clone());
        let mut run = LessonRun::new(lesson, AttemptConfig::default());
        let plan = run.begin(0.0, MasterState::Standby);
        assert_eq!(
            plan.map(|p| p.len()),
            Some(1),
            "FORM2 from standby needs nothing first"
        );
        let form2 = run.prompt().map(|p| p.target);
        assert!(
            run.observe(&report(1.0, form2, MasterState::Standby))
                .is_none()
        );
        let s = run.observe(&report(1.64, None, MasterState::Standby));
        assert!(s.is_some_and(|s| s.recognized));
        assert_eq!(run.prompt_index(), 1);
        // FORM3: never performed, ends at the deadline.
        run.begin(2.0, MasterState::Standby);
        assert!(
            run.observe(&report(3.0, None, MasterState::Standby))
                .is_none()
        );
        let s = run.observe(&report(8.0, None, MasterState::Standby));
        assert!(s.is_some_and(|s| !s.recognized && s.score < 50.0));
        assert!(run.is_finished());
        assert!(run.tick(100.0).is_none(), "no attempt, nothing to end");
        assert_eq!(run.results().len(), 2);
        let lesson = run.score().unwrap_or(0.0);
        assert!(lesson > 0.0 && lesson < 100.0);
        let overall = overall_score(&[run.results(), &run.results()[..1]]).unwrap_or(0.0);
        assert!(overall > lesson);
    }

    #[test]
    fn prerequisites_extend_the_deadline() {
        let lesson = lessons::by_id("manip3").unwrap_or_else(|| lessons::all()[0].clone());
        let mut run = LessonRun::new(lesson, AttemptConfig::default());
        let plan = run.begin(0.0, MasterState::Standby).unwrap_or_default();
        assert_eq!(
            plan.len(),
            3,
            "FORM3, GRASP3, then the manipulation: {plan:?}"
        );
        let left = run.time_left(0.0).unwrap_or(0.0);
        assert!((left - (6.0 + 2.0 * 2.5)).abs() < 1e-9, "{left}");
        assert!(run.tick(10.0).is_none());
        let s = run.tick(11.0);
        assert!(
            s.is_some_and(|s| !s.recognized),
            "the deadline passes without cycles"
        );
    }
}
