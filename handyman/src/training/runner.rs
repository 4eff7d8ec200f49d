//! Running a lesson: one attempt per prompt, each a window of recognition cycles that ends
//! shortly after the target is recognized (to see what follows) or at a deadline. Where the
//! slave side measures the object, each cycle may carry its [`ObjectOutcome`]; the window
//! then stays open a little longer for the hand to achieve the prompt physically.

use serde::{Deserialize, Serialize};

use crate::operator::live;
use crate::recognizer::CycleReport;
use crate::training::lessons::{Lesson, Prompt};
use crate::training::outcome::ObjectOutcome;
use crate::training::score::{
    AttemptScore, ScoreConfig, attempt_outcome, mean_score, score_attempt_with,
};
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
    /// With measured outcomes, how much longer than `settle_s` the window may stay open for
    /// the slave to achieve the prompt (close on, hold, move the object) (s).
    #[serde(default = "default_outcome_wait_s")]
    pub outcome_wait_s: f64,
    /// How the attempt is scored.
    pub score: ScoreConfig,
}

fn default_outcome_wait_s() -> f64 {
    1.0
}

impl Default for AttemptConfig {
    fn default() -> Self {
        Self {
            timeout_s: 6.0,
            prerequisite_s: 2.5,
            settle_s: 0.6,
            outcome_wait_s: default_outcome_wait_s(),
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
    /// The object's outcome per cycle (`outcomes[k]` with `cycles[k]`).
    outcomes: Vec<Option<ObjectOutcome>>,
    /// Whether any cycle carried an outcome.
    measured: bool,
}

impl Attempt {
    /// Whether the attempt is over at `t` (see [`LessonRun::observe_with`]).
    fn due(&self, t: f64, cfg: &AttemptConfig) -> bool {
        if t >= self.deadline {
            return true;
        }
        let Some(t0) = self.recognized_at else {
            return false;
        };
        let since = t - t0;
        if since < cfg.settle_s {
            return false;
        }
        if !self.measured || since >= cfg.settle_s + cfg.outcome_wait_s {
            return true;
        }
        // Wait for the physical outcome, unless it is already met or lost to a drop.
        attempt_outcome(
            self.target,
            &self.expected,
            &self.cycles,
            &self.outcomes,
            self.start_t,
            &cfg.score,
        )
        .is_none_or(|v| v.achieved || v.dropped)
    }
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
            outcomes: Vec::new(),
            measured: false,
        });
        Some(plan)
    }

    /// Seconds left in the attempt at time `t` (`None` with no attempt).
    pub fn time_left(&self, t: f64) -> Option<f64> {
        self.current.as_ref().map(|a| (a.deadline - t).max(0.0))
    }

    /// Feeds one recognition cycle without a measured object (a real hand): the attempt is
    /// scored by recognition alone. When it ends the attempt (the target was recognized and
    /// `settle_s` passed, or the deadline), returns its score and moves to the next prompt.
    pub fn observe(&mut self, r: &CycleReport) -> Option<AttemptScore> {
        self.observe_with(r, None)
    }

    /// Feeds one recognition cycle with what the slave measured about the object in it
    /// (`None` for a cycle without a measurement). Once any cycle of the attempt carried an
    /// outcome, the attempt is also scored on it (see
    /// [`score_attempt_with`]), and after the target's
    /// recognition and `settle_s` its window stays open up to `outcome_wait_s` longer until
    /// the prompt is achieved physically (or the object is dropped). Returns the score when
    /// the cycle ends the attempt, and moves to the next prompt.
    pub fn observe_with(
        &mut self,
        r: &CycleReport,
        outcome: Option<&ObjectOutcome>,
    ) -> Option<AttemptScore> {
        let a = self.current.as_mut()?;
        a.cycles.push(*r);
        a.outcomes.push(outcome.copied());
        a.measured |= outcome.is_some();
        let t = r.output.t;
        if a.recognized_at.is_none() && r.output.gesture == Some(a.target) && r.rejection.is_none()
        {
            a.recognized_at = Some(t);
        }
        a.due(t, &self.cfg).then(|| self.finish())
    }

    /// Lets time pass without a cycle (a source that paused or ended): at `t` past the
    /// deadline, or `settle_s` after the recognition (with measured outcomes: once the prompt
    /// is achieved, or `outcome_wait_s` later), the attempt ends and is scored.
    pub fn tick(&mut self, t: f64) -> Option<AttemptScore> {
        let a = self.current.as_ref()?;
        a.due(t, &self.cfg).then(|| self.finish())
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
            Some(a) => score_attempt_with(
                a.target,
                &a.expected,
                &a.cycles,
                &a.outcomes,
                a.start_t,
                &self.cfg.score,
            ),
            None => score_attempt_with(Gesture::Standby, &[], &[], &[], 0.0, &self.cfg.score),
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

    fn held_at(xt: f32) -> ObjectOutcome {
        let mut displacement = [0.0; 6];
        displacement[tasklib::gesture::Dof::XT.index()] = xt;
        ObjectOutcome {
            held: true,
            displacement,
            dropped: false,
            grip_force_n: None,
        }
    }

    /// A 3:XTP attempt with the master already grasped, recognized at t = 1.0.
    fn xtp_run() -> (LessonRun, Option<Gesture>, MasterState) {
        let lesson = lessons::by_id("manip3").unwrap_or_else(|| lessons::all()[0].clone());
        let mut run = LessonRun::new(lesson, AttemptConfig::default());
        let mut xtp = None;
        while let Some(p) = run.prompt() {
            if p.target.code() == "3:XTP" {
                xtp = Some(p.target);
                break;
            }
            run.skip();
        }
        let grasp = MasterState::Grasp(tasklib::gesture::FingerMode::Three);
        let plan = run.begin(0.0, grasp).unwrap_or_default();
        assert_eq!(plan, xtp.into_iter().collect::<Vec<_>>(), "nothing first");
        (run, xtp, grasp)
    }

    #[test]
    fn with_outcomes_the_window_waits_for_the_object_to_move() {
        let (mut run, xtp, grasp) = xtp_run();
        let o = held_at(0.0);
        assert!(
            run.observe_with(&report(1.0, xtp, grasp), Some(&o))
                .is_none()
        );
        assert!(
            run.observe_with(&report(1.64, None, grasp), Some(&o))
                .is_none(),
            "settled, but the object has not moved yet"
        );
        let moved = held_at(3.0);
        let s = run.observe_with(&report(1.9, None, grasp), Some(&moved));
        let v = s.as_ref().and_then(|s| s.outcome);
        assert!(v.is_some_and(|v| v.achieved), "{s:?}");
        assert!(s.is_some_and(|s| s.score > 90.0));
    }

    #[test]
    fn an_outcome_never_met_ends_the_window_after_the_wait_and_is_capped() {
        let (mut run, xtp, grasp) = xtp_run();
        let o = held_at(0.0);
        assert!(
            run.observe_with(&report(1.0, xtp, grasp), Some(&o))
                .is_none()
        );
        assert!(run.observe_with(&report(2.0, None, grasp), None).is_none());
        assert!(
            run.tick(2.5).is_none(),
            "settle_s + outcome_wait_s is 1.6 s"
        );
        let s = run.tick(2.6);
        assert!(
            s.as_ref()
                .is_some_and(|s| s.recognized && s.outcome.is_some_and(|v| !v.achieved)),
            "{s:?}"
        );
        assert!(s.is_some_and(|s| s.score <= 25.0 && s.feedback[0].contains("did not move")));
    }

    #[test]
    fn a_drop_ends_the_window_at_once() {
        let (mut run, xtp, grasp) = xtp_run();
        assert!(
            run.observe_with(&report(1.0, xtp, grasp), Some(&held_at(0.0)))
                .is_none()
        );
        let lost = ObjectOutcome {
            held: false,
            displacement: [0.0; 6],
            dropped: true,
            grip_force_n: None,
        };
        let s = run.observe_with(&report(1.64, None, grasp), Some(&lost));
        assert!(s.is_some_and(|s| s.outcome.is_some_and(|v| v.dropped && !v.achieved)));
    }

    #[test]
    fn without_outcomes_the_window_settles_as_before() {
        let (mut run, xtp, grasp) = xtp_run();
        assert!(run.observe(&report(1.0, xtp, grasp)).is_none());
        let s = run.observe(&report(1.64, None, grasp));
        assert!(s.is_some_and(|s| s.recognized && s.outcome.is_none()));
    }
}
