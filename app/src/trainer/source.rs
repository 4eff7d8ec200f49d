//! Where the trainer's glove samples come from, behind the input guard: the looping demo (the
//! synthetic operator performing its whole session again and again) or a live input — every
//! sample checked the same way ([`InputGuard`]), on the source's own clock mapped onto the
//! trainer's.

use handyman::GloveSample;
use handyman::glove::source::SourcePoll;
use handyman::operator::live::LiveOperator;

use super::input::{InputGuard, InputLoss, LiveInput};
use crate::error::Result;

/// Most samples taken from a source in one step (a source that floods cannot stall the
/// window).
const MAX_SAMPLES_PER_STEP: usize = 20_000;
/// Seconds of demo still queued when the next session is queued behind it.
const DEMO_LOOKAHEAD_S: f64 = 1.0;

/// The demo: the synthetic operator's session, queued again before it runs out.
#[derive(Debug)]
struct Demo {
    op: Box<LiveOperator>,
    /// The sessions queued last — number, start (source time) and length (s) — at most two.
    sessions: std::collections::VecDeque<(u32, f64, f64)>,
}

impl Demo {
    fn new(seed: u64, rate_hz: f64) -> Result<Self> {
        let mut d = Self {
            op: Box::new(LiveOperator::new(seed, rate_hz)?),
            sessions: std::collections::VecDeque::new(),
        };
        d.queue_session()?;
        Ok(d)
    }

    fn queue_session(&mut self) -> Result<()> {
        let before = self.op.queued_s();
        self.op.demo()?;
        let number = self.sessions.back().map_or(1, |s| s.0 + 1);
        let start = self.op.clock() + before;
        self.sessions
            .push_back((number, start, self.op.queued_s() - before));
        if self.sessions.len() > 2 {
            self.sessions.pop_front();
        }
        Ok(())
    }

    /// The session playing now: number, seconds into it, length.
    fn current(&self) -> (u32, f64, f64) {
        let clock = self.op.clock();
        self.sessions
            .iter()
            .rev()
            .find(|s| s.1 <= clock)
            .or(self.sessions.front())
            .map_or((1, 0.0, 0.0), |&(n, start, len)| {
                (n, (clock - start).max(0.0), len)
            })
    }
}

/// What the source has.
#[derive(Debug)]
enum Feed {
    Demo(Demo),
    Live(Box<LiveInput>),
}

/// One step's next sample.
#[derive(Debug, Clone, PartialEq)]
pub enum Next {
    /// A good sample, with the trainer time it belongs to.
    Sample(GloveSample, f64),
    /// The input counts as lost, for this reason.
    Lost(String),
    /// Nothing due now.
    Pending,
}

/// The guarded source (see the module docs).
#[derive(Debug)]
pub struct GuardedSource {
    feed: Feed,
    guard: InputGuard,
    loss: Option<InputLoss>,
    /// Trainer time minus the source's sample time, from its first sample.
    offset: Option<f64>,
    taken: usize,
}

impl GuardedSource {
    /// The looping demo of operator `seed` at `rate_hz`, starting at trainer time `now`. Its
    /// clock is the trainer's (it starts at 0 and advances with every step), so a run does not
    /// depend on the window's frame rate.
    pub fn demo(seed: u64, rate_hz: f64, now: f64) -> Result<Self> {
        let mut s = Self::with(Feed::Demo(Demo::new(seed, rate_hz)?), now);
        s.offset = Some(now);
        Ok(s)
    }

    /// A live input, starting at trainer time `now`.
    pub fn live(input: LiveInput, now: f64) -> Self {
        Self::with(Feed::Live(Box::new(input)), now)
    }

    fn with(feed: Feed, now: f64) -> Self {
        let mut guard = InputGuard::default();
        guard.reset(now);
        Self {
            feed,
            guard,
            loss: None,
            offset: None,
            taken: 0,
        }
    }

    fn source_mut(&mut self) -> &mut dyn handyman::glove::source::GloveSource {
        match &mut self.feed {
            Feed::Demo(d) => d.op.as_mut(),
            Feed::Live(l) => l.source_mut(),
        }
    }

    /// The raw reading behind the sample [`Self::next`] last returned, where the source has
    /// one ([`handyman::glove::source::GloveSource::last_raw`]: a CyberGlove's bytes).
    pub fn last_raw(&self) -> Option<&[u8]> {
        match &self.feed {
            Feed::Demo(_) => None,
            Feed::Live(l) => l.source().last_raw(),
        }
    }

    /// Lets `dt` seconds pass on the source's clock (paced sources release samples by it).
    pub fn advance(&mut self, dt: f64) -> Result<()> {
        self.taken = 0;
        if let Feed::Demo(d) = &mut self.feed
            && d.op.queued_s() < DEMO_LOOKAHEAD_S
        {
            d.queue_session()?;
        }
        self.source_mut().advance(dt);
        Ok(())
    }

    /// The next checked sample due by now (trainer time `now`), a loss, or nothing.
    pub fn next(&mut self, now: f64) -> Next {
        if self.taken >= MAX_SAMPLES_PER_STEP {
            return Next::Pending;
        }
        self.taken += 1;
        match self.source_mut().poll() {
            Ok(SourcePoll::Sample(s)) => match self.guard.check(&s, now) {
                Ok(()) => {
                    let offset = *self.offset.get_or_insert(now - s.t);
                    Next::Sample(s, (s.t + offset).min(now))
                }
                Err(why) => self.lose(why, now),
            },
            Ok(SourcePoll::Pending | SourcePoll::Finished) => Next::Pending,
            Err(e) => self.lose(format!("input error: {e}"), now),
        }
    }

    /// Between samples at trainer time `now`: a device that disconnected or fell silent is
    /// a loss (said once).
    pub fn check_idle(&mut self, now: f64) -> Option<String> {
        let Feed::Live(i) = &self.feed else {
            return None;
        };
        let (health, device) = (i.health(), i.is_device());
        let why = self.guard.idle(&health, device, now)?;
        self.loss = Some(InputLoss {
            t: now,
            reason: why.clone(),
        });
        Some(why)
    }

    fn lose(&mut self, reason: String, now: f64) -> Next {
        self.loss = Some(InputLoss {
            t: now,
            reason: reason.clone(),
        });
        Next::Lost(reason)
    }

    /// Why the input was last declared lost, if it was.
    pub fn loss(&self) -> Option<&InputLoss> {
        self.loss.as_ref()
    }

    /// Whether the input is lost right now (no good sample since the loss).
    pub fn is_lost(&self) -> bool {
        self.guard.is_lost()
    }

    /// The source's clock now, on the trainer's (`None` until its first sample).
    pub fn offset(&self) -> Option<f64> {
        self.offset
    }

    /// The live input, if this is one (not the demo).
    pub fn live_input(&self) -> Option<&LiveInput> {
        match &self.feed {
            Feed::Live(l) => Some(l.as_ref()),
            Feed::Demo(_) => None,
        }
    }

    /// The live input, mutably.
    pub fn live_input_mut(&mut self) -> Option<&mut LiveInput> {
        match &mut self.feed {
            Feed::Live(l) => Some(l.as_mut()),
            Feed::Demo(_) => None,
        }
    }

    /// The synthetic operator, when it is the source (the demo or the live picker).
    pub fn operator_mut(&mut self) -> Option<&mut LiveOperator> {
        match &mut self.feed {
            Feed::Demo(d) => Some(d.op.as_mut()),
            Feed::Live(l) => match l.as_mut() {
                LiveInput::Synthetic(op) => Some(op.as_mut()),
                _ => None,
            },
        }
    }

    /// What the synthetic operator is doing now (its ground-truth label), if it is the source.
    pub fn truth(&self) -> &str {
        match &self.feed {
            Feed::Demo(d) => d.op.label(),
            Feed::Live(l) => match l.as_ref() {
                LiveInput::Synthetic(op) => op.label(),
                _ => "",
            },
        }
    }

    /// The demo's session number (1-based), seconds into it, and its length; `None` for a
    /// live input.
    pub fn demo_session(&self) -> Option<(u32, f64, f64)> {
        match &self.feed {
            Feed::Demo(d) => Some(d.current()),
            Feed::Live(_) => None,
        }
    }
}
