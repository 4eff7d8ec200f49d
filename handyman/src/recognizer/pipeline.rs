//! The master-side loop: glove samples → HandyMan → master TaskMan state machine, one
//! [`CycleReport`] per recognition cycle.

use serde::Serialize;

use crate::error::Result;
use crate::glove::sample::GloveSample;
use crate::recognizer::rates::CycleInput;
use crate::recognizer::{CycleOutput, HandymanConfig, Recognizer};
use tasklib::gesture::Gesture;
use tasklib::master::{Master, Rejection};
use tasklib::state::MasterState;

/// Everything that happened in one cycle.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CycleReport {
    /// What the recognizer saw and concluded.
    pub output: CycleOutput,
    /// Master state after the cycle.
    pub state: MasterState,
    /// The recognized gesture, if the master refused it.
    pub rejection: Option<Rejection>,
    /// Whether the object or tool was released this cycle.
    pub released: bool,
}

/// Recognizer + master state machine.
#[derive(Debug, Clone)]
pub struct Pipeline {
    recognizer: Recognizer,
    master: Master,
    scratch: Vec<CycleInput>,
}

impl Pipeline {
    /// A pipeline whose master starts in `start` (standby, or already grasped for isolated
    /// manipulation traces).
    pub fn new(cfg: HandymanConfig, start: MasterState) -> Result<Self> {
        let mut recognizer = Recognizer::new(cfg)?;
        recognizer.observe_state(start);
        Ok(Self {
            recognizer,
            master: Master::with_state(start)?,
            scratch: Vec::new(),
        })
    }

    /// The recognizer.
    pub fn recognizer(&self) -> &Recognizer {
        &self.recognizer
    }

    /// The master state machine.
    pub fn master(&self) -> &Master {
        &self.master
    }

    /// The master state machine, mutably (to feed slave acknowledgements).
    pub fn master_mut(&mut self) -> &mut Master {
        &mut self.master
    }

    /// Feeds one glove sample; appends a report for every cycle it completes. A bad sample
    /// (NaN, time going backwards) is an error and changes nothing.
    pub fn push(&mut self, s: &GloveSample, out: &mut Vec<CycleReport>) -> Result<()> {
        self.scratch.clear();
        let mut cycles = std::mem::take(&mut self.scratch);
        let r = self.recognizer.push(s, &mut cycles);
        for c in &cycles {
            out.push(self.run_cycle(c));
        }
        self.scratch = cycles;
        r
    }

    /// Runs one resampled cycle.
    pub fn run_cycle(&mut self, c: &CycleInput) -> CycleReport {
        let output = self.recognizer.cycle(c, self.master.state());
        let (rejection, released) = match self.master.step(output.gesture) {
            Ok(t) => (None, t.released),
            Err(r) => (Some(r), false),
        };
        self.recognizer.observe_state(self.master.state());
        CycleReport {
            output,
            state: self.master.state(),
            rejection,
            released,
        }
    }

    /// The glove stopped sending or sent garbage: a manipulation stops and the grasp holds —
    /// nothing is released, since the operator did not ask for it — and the input history is
    /// forgotten. Returns whether a manipulation was stopped.
    pub fn input_lost(&mut self) -> bool {
        self.recognizer.reset_input();
        let t = self.master.idle();
        self.recognizer.observe_state(self.master.state());
        t.changed()
    }

    /// The operator's explicit standby (a key, a button): the master goes to standby,
    /// releasing any object — also one the slave holds from another session. Returns whether
    /// something was released.
    pub fn standby(&mut self) -> bool {
        let inherited = self.master.inherited_grasp().is_some();
        let released = self
            .master
            .apply(Gesture::Standby)
            .is_ok_and(|t| t.released);
        self.recognizer.observe_state(self.master.state());
        released || inherited
    }

    /// Runs a whole trace, returning one report per cycle.
    pub fn run(&mut self, samples: &[GloveSample]) -> Result<Vec<CycleReport>> {
        let mut out = Vec::with_capacity(samples.len() / 2 + 1);
        for s in samples {
            self.push(s, &mut out)?;
        }
        Ok(out)
    }
}
