//! Training mode inside the trainer's logic step: a lesson run fed with every recognition
//! cycle, the synthetic operator asked to perform each prompt (when it is the input and
//! "demonstrate" is on), and an animated reference hand — an ideal synthetic operator looping
//! the target gesture — for the prompt. Scored attempts queue up for the UI to store.

use handyman::operator::{OperatorProfile, SyntheticOperator};
use handyman::recognizer::CycleReport;
use handyman::training::{AttemptConfig, AttemptScore, Lesson, LessonRun, ObjectOutcome};
use tasklib::Gesture;
use tasklib::state::MasterState;

use crate::error::Result;

/// An ideal operator looping one gesture, for the prompt's reference hand.
#[derive(Debug, Clone)]
pub struct ReferenceHand {
    target: Gesture,
    frames: Vec<[f32; handyman::SENSORS]>,
    rate_hz: f64,
    clock: f64,
}

impl ReferenceHand {
    /// Frames per second of the animation.
    pub const RATE_HZ: f64 = 30.0;

    /// The reference animation of `target` (one performance with its natural return).
    pub fn new(target: Gesture) -> Result<Self> {
        let mut op = SyntheticOperator::with_profile(OperatorProfile::ideal(), 1);
        let (script, _) = op.gesture_script(target, 1)?;
        let trace = op.render(&script, Self::RATE_HZ)?;
        Ok(Self {
            target,
            frames: trace.samples.iter().map(|s| s.values).collect(),
            rate_hz: Self::RATE_HZ,
            clock: 0.0,
        })
    }

    /// The gesture shown.
    pub fn target(&self) -> Gesture {
        self.target
    }

    /// Lets `dt` seconds of animation pass (it loops).
    pub fn advance(&mut self, dt: f64) {
        if dt.is_finite() && dt > 0.0 {
            let len = self.frames.len() as f64 / self.rate_hz;
            self.clock = if len > 0.0 {
                (self.clock + dt) % len
            } else {
                0.0
            };
        }
    }

    /// The glove values (22 sensors, rad) of the current frame.
    pub fn values(&self) -> [f32; handyman::SENSORS] {
        let k = (self.clock * self.rate_hz) as usize;
        self.frames
            .get(k.min(self.frames.len().saturating_sub(1)))
            .copied()
            .unwrap_or([0.0; handyman::SENSORS])
    }
}

/// A lesson in progress in the trainer.
#[derive(Debug, Clone)]
pub struct Training {
    run: LessonRun,
    /// Whether the synthetic operator (when it is the input) performs each prompt.
    pub demonstrate: bool,
    reference: Option<ReferenceHand>,
    plan: Vec<Gesture>,
    last: Option<AttemptScore>,
    needs_begin: bool,
    scored: Vec<(usize, AttemptScore)>,
}

impl Training {
    /// A run of `lesson`; its first attempt starts at the next logic step.
    pub fn new(lesson: Lesson, cfg: AttemptConfig, demonstrate: bool) -> Result<Self> {
        let mut t = Self {
            run: LessonRun::new(lesson, cfg),
            demonstrate,
            reference: None,
            plan: Vec::new(),
            last: None,
            needs_begin: true,
            scored: Vec::new(),
        };
        t.refresh_reference()?;
        Ok(t)
    }

    fn refresh_reference(&mut self) -> Result<()> {
        let target = self.run.prompt().map(|p| p.target);
        if self.reference.as_ref().map(ReferenceHand::target) != target {
            self.reference = target.map(ReferenceHand::new).transpose()?;
        }
        Ok(())
    }

    /// The lesson run (prompt, results, lesson score).
    pub fn run(&self) -> &LessonRun {
        &self.run
    }

    /// The reference hand of the current prompt.
    pub fn reference(&self) -> Option<&ReferenceHand> {
        self.reference.as_ref()
    }

    /// What the trainee has to perform for this attempt, prerequisites first.
    pub fn plan(&self) -> &[Gesture] {
        &self.plan
    }

    /// The last scored attempt.
    pub fn last(&self) -> Option<&AttemptScore> {
        self.last.as_ref()
    }

    /// Whether every prompt has been attempted.
    pub fn is_finished(&self) -> bool {
        self.run.is_finished()
    }

    /// Starts the pending attempt at `t` with the master in `state`; returns the target when
    /// an attempt started (so the caller can have the synthetic operator perform it).
    pub fn begin_if_due(&mut self, t: f64, state: MasterState) -> Result<Option<Gesture>> {
        if !self.needs_begin || self.run.is_finished() {
            return Ok(None);
        }
        self.needs_begin = false;
        self.plan = self.run.begin(t, state).unwrap_or_default();
        self.refresh_reference()?;
        Ok(self.run.prompt().map(|p| p.target))
    }

    /// Restarts the current attempt (discarding it) at the next logic step.
    pub fn restart_attempt(&mut self) {
        self.needs_begin = true;
    }

    /// Ends the current attempt now and scores it.
    pub fn finish_attempt(&mut self) {
        let i = self.run.prompt_index();
        if let Some(s) = self.run.finish_now() {
            self.scored(i, s);
        }
    }

    /// Skips the current prompt.
    pub fn skip(&mut self) {
        self.run.skip();
        self.needs_begin = true;
    }

    fn scored(&mut self, i: usize, s: AttemptScore) {
        self.last = Some(s.clone());
        self.scored.push((i, s));
        self.needs_begin = true;
    }

    /// Feeds one recognition cycle and what the slave side measured of the object then
    /// (`None` when nothing measures it: no object, or a remote hand).
    pub fn observe(&mut self, r: &CycleReport, outcome: Option<&ObjectOutcome>) {
        let i = self.run.prompt_index();
        if let Some(s) = self.run.observe_with(r, outcome) {
            self.scored(i, s);
        }
    }

    /// Lets time `t` (the source's clock) pass without a cycle: ends a due attempt.
    pub fn tick(&mut self, t: f64) {
        let i = self.run.prompt_index();
        if let Some(s) = self.run.tick(t) {
            self.scored(i, s);
        }
    }

    /// Advances the reference animation.
    pub fn animate(&mut self, dt: f64) {
        if let Some(r) = &mut self.reference {
            r.advance(dt);
        }
    }

    /// Takes the attempts scored since the last call, with their prompt index.
    pub fn take_scored(&mut self) -> Vec<(usize, AttemptScore)> {
        std::mem::take(&mut self.scored)
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::*;

    #[test]
    fn the_reference_hand_moves_and_loops() {
        let mut r = ReferenceHand::new("3:XTP".parse().unwrap()).unwrap();
        let a = r.values();
        r.advance(0.7);
        let b = r.values();
        assert!(a.iter().zip(&b).any(|(x, y)| (x - y).abs() > 0.01));
        r.advance(1000.0);
        assert!(r.values().iter().all(|v| v.is_finite()));
    }
}
