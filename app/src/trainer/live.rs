//! The trainer with a live input: sampling it through the guard, switching inputs,
//! operator-commanded standby, and the lesson in progress (`impl Trainer`, continued).

use handyman::glove::source::SourcePoll;
use handyman::recognizer::Pipeline;
use tasklib::slave::Slave;
use tasklib::state::MasterState;

use super::{InputLoss, LinkStats, LiveInput, SyncStatus, Trainer, Training, render_session};
use crate::error::Result;

impl Trainer {
    /// Samples from the live input up to its clock, each checked by the guard; a glove that
    /// stops sending or sends NaN or spikes sends the master to standby ([`Self::input_loss`]).
    pub(super) fn step_live(&mut self, dt: f64) -> Result<()> {
        if let Some(i) = &mut self.input {
            i.source_mut().advance(dt);
        }
        // Bounded per step, so a source that floods cannot stall the window.
        for _ in 0..20_000 {
            let Some(polled) = self.input.as_mut().map(|i| i.source_mut().poll()) else {
                break;
            };
            match polled {
                Ok(SourcePoll::Sample(s)) => match self.guard.check(&s, self.time) {
                    Ok(()) => {
                        if self.src_offset.is_none() {
                            self.src_offset = Some(self.time - s.t);
                        }
                        if let Err(e) = self.feed(&s) {
                            self.lose(format!("bad sample: {e}"));
                        }
                    }
                    Err(why) => self.lose(why),
                },
                Ok(SourcePoll::Pending | SourcePoll::Finished) => break,
                Err(e) => {
                    self.lose(format!("input error: {e}"));
                    break;
                }
            }
        }
        if let Some(i) = &self.input {
            let (health, device) = (i.health(), i.is_device());
            if let Some(why) = self.guard.idle(&health, device, self.time) {
                self.lose(why);
            }
        }
        Ok(())
    }

    fn lose(&mut self, reason: String) {
        self.pipeline.input_lost();
        self.loss = Some(InputLoss {
            t: self.time,
            reason,
        });
    }

    /// Replaces the input: `Some` a live source, `None` the looping demo session. The
    /// recognizer, master and slave start over in standby (a new source has its own clock).
    pub fn set_input(&mut self, input: Option<LiveInput>) -> Result<()> {
        let cfg = self.pipeline.recognizer().config().clone();
        self.pipeline = Pipeline::new(cfg, MasterState::Standby)?;
        self.slave = Slave::new();
        self.sync = SyncStatus::InSync;
        self.history.clear();
        self.link = LinkStats::default();
        self.last = None;
        self.truth.clear();
        self.loss = None;
        self.src_offset = None;
        self.guard.reset(self.time);
        if input.is_none() {
            let (samples, labels) = render_session(&mut self.operator, self.cfg.rate_hz, 0.0)?;
            self.samples = samples;
            self.labels = labels;
            self.next = 0;
            // The demo session's clock is the trainer's: shift it to now.
            for s in &mut self.samples {
                s.t += self.time;
            }
            self.session_start = self.time;
        }
        self.input = input;
        if let Some(t) = &mut self.training {
            t.restart_attempt();
        }
        Ok(())
    }

    /// The live input, if one replaces the demo session.
    pub fn input(&self) -> Option<&LiveInput> {
        self.input.as_ref()
    }

    /// The live input, mutably (gesture picker, replay controls).
    pub fn input_mut(&mut self) -> Option<&mut LiveInput> {
        self.input.as_mut()
    }

    /// Why the input was last declared lost (the master went to standby), if it was.
    pub fn input_loss(&self) -> Option<&InputLoss> {
        self.loss.as_ref()
    }

    /// Whether the input is lost right now (no good sample since the loss).
    pub fn input_lost_now(&self) -> bool {
        self.guard.is_lost()
    }

    /// Operator-commanded standby/release (the Esc key): the master goes to standby at once,
    /// releasing any object. Returns whether something was released.
    pub fn standby(&mut self) -> bool {
        self.pipeline.input_lost()
    }

    /// Starts training `lesson` (replacing any lesson in progress).
    pub fn start_training(
        &mut self,
        lesson: handyman::training::Lesson,
        demonstrate: bool,
    ) -> Result<()> {
        let cfg = handyman::training::AttemptConfig::default();
        self.training = Some(Training::new(lesson, cfg, demonstrate)?);
        Ok(())
    }

    /// Stops training.
    pub fn stop_training(&mut self) {
        self.training = None;
    }

    /// The lesson in progress.
    pub fn training(&self) -> Option<&Training> {
        self.training.as_ref()
    }

    /// The lesson in progress, mutably.
    pub fn training_mut(&mut self) -> Option<&mut Training> {
        self.training.as_mut()
    }
}
