//! The synthetic operator as a live [`GloveSource`]: a gesture picker ("perform 3:XTP") and a
//! scripted demo session, on the caller's clock.
//!
//! [`LiveOperator::perform`] plans what the operator has to do from where its hand is — for
//! `3:XTP` from standby: `FORM3`, `GRASP3`, then one X-translate stroke — renders it through
//! the operator's hand and glove, and queues the samples after those already queued;
//! [`LiveOperator::demo`] queues a whole session (all 43 gestures). Between performances the
//! hand holds still (with the operator's tremor and sensor noise). [`LiveOperator::advance`]
//! lets wall or simulated time pass; [`GloveSource::poll`] hands out the samples up to it.

use std::collections::VecDeque;

use crate::error::{Error, Result};
use crate::glove::sample::{GloveSample, SENSORS};
use crate::glove::source::{GloveSource, SourcePoll};
use crate::operator::script::{Builder, Script, Truth};
use crate::operator::{QUANT_RANGE, SyntheticOperator};
use crate::poses::{self, Pose};
use tasklib::gesture::{Formation, Gesture, GraspKind, Trigger};
use tasklib::state::{MasterState, TriggerState};

/// Seconds of stillness rendered at a time while idle.
const IDLE_CHUNK_S: f64 = 0.5;

/// A synthetic operator performing on request (see the module doc).
#[derive(Debug, Clone)]
pub struct LiveOperator {
    op: SyntheticOperator,
    rate_hz: f64,
    /// Where the operator believes the master is after everything queued.
    state: MasterState,
    /// The hand's pose after everything queued.
    pose: Pose,
    queue: VecDeque<(GloveSample, String)>,
    /// Time of the last queued sample.
    end: f64,
    clock: f64,
    label: String,
    /// Tremor phase per sensor.
    phase: [f32; SENSORS],
}

impl LiveOperator {
    /// Operator `seed` ([`SyntheticOperator::new`]) sampled at `rate_hz`, holding the open
    /// hand at time 0.
    pub fn new(seed: u64, rate_hz: f64) -> Result<Self> {
        Self::with_operator(SyntheticOperator::new(seed), rate_hz)
    }

    /// A given operator sampled at `rate_hz` (1..=1000).
    pub fn with_operator(op: SyntheticOperator, rate_hz: f64) -> Result<Self> {
        if !(rate_hz.is_finite() && (1.0..=1000.0).contains(&rate_hz)) {
            return Err(Error::OutOfRange {
                what: "live operator: sample rate (Hz)",
                value: rate_hz,
                min: 1.0,
                max: 1000.0,
            });
        }
        Ok(Self {
            op,
            rate_hz,
            state: MasterState::Standby,
            pose: poses::open_hand(),
            queue: VecDeque::new(),
            end: -1.0 / rate_hz,
            clock: 0.0,
            label: String::new(),
            phase: std::array::from_fn(|i| i as f32 * 2.399),
        })
    }

    /// The state the operator will have brought the master to once everything queued is
    /// performed.
    pub fn planned_state(&self) -> MasterState {
        self.state
    }

    /// Seconds of performance queued beyond the clock.
    pub fn queued_s(&self) -> f64 {
        (self.end - self.clock).max(0.0)
    }

    /// The ground-truth label of the last sample handed out (`""`, `still` or a gesture code).
    pub fn label(&self) -> &str {
        &self.label
    }

    /// The clock (s).
    pub fn clock(&self) -> f64 {
        self.clock
    }

    /// Lets `dt` seconds pass (ignored unless finite and positive).
    pub fn advance(&mut self, dt: f64) {
        if dt.is_finite() && dt > 0.0 {
            self.clock += dt;
        }
    }

    /// Queues `g`, preceded by whatever static gestures it needs (see the module doc). A
    /// manipulation is one stroke (the hand stays displaced, as a real operator's would); a
    /// gesture outside the 43 is an error.
    pub fn perform(&mut self, g: Gesture) -> Result<()> {
        if !g.is_valid() {
            return Err(Error::NotAGesture {
                gesture: g.to_string(),
            });
        }
        let plan = plan(self.state, g);
        self.queue_script(|b| {
            for step in &plan {
                match *step {
                    Gesture::Manipulate { mode, manip } => {
                        b.manipulate(mode, manip, 1.0);
                        b.pause(Truth::Still);
                    }
                    Gesture::Trigger(t) => {
                        b.trigger(t);
                        b.pause(Truth::Still);
                    }
                    s => b.pose(s),
                }
            }
        })?;
        self.state = plan.last().map_or(self.state, |g| after(*g));
        Ok(())
    }

    /// Queues a whole demo session (standby first if needed; all 43 gestures).
    pub fn demo(&mut self) -> Result<()> {
        if self.state != MasterState::Standby || self.pose != poses::open_hand() {
            self.perform(Gesture::Standby)?;
        }
        let script = self.op.session_script();
        self.queue_rendered(&script)?;
        self.state = MasterState::Standby;
        self.pose = script.current();
        Ok(())
    }

    /// Builds a script from the current pose with `f`, renders and queues it.
    fn queue_script(&mut self, f: impl FnOnce(&mut Builder<'_>)) -> Result<()> {
        let profile = self.op.profile.clone();
        let mut b = Builder::new(&profile, &mut self.op.rng, self.state);
        b.script = Script::new(self.pose);
        b.pause(Truth::Still);
        f(&mut b);
        let script = b.script;
        self.queue_rendered(&script)?;
        self.pose = script.current();
        Ok(())
    }

    /// Renders `script` and queues it after what is queued. The tremor and the glove's drift
    /// are added here, on the absolute time with phases fixed per operator, so they run on
    /// smoothly across pieces
    /// (each render would draw new phases: a jump that reads as motion).
    fn queue_rendered(&mut self, script: &Script) -> Result<()> {
        let (amp, freq) = self.op.profile.tremor;
        let quantize = self.op.profile.quantize_8bit;
        let drift = self.op.profile.glove_drift.0;
        self.op.profile.tremor.0 = 0.0;
        self.op.profile.quantize_8bit = false;
        self.op.profile.glove_drift.0 = 0.0;
        let rendered = self.op.render(script, self.rate_hz);
        self.op.profile.tremor.0 = amp;
        self.op.profile.quantize_8bit = quantize;
        self.op.profile.glove_drift.0 = drift;
        let trace = rendered?;
        let start = self.end.max(self.clock - 1.0 / self.rate_hz) + 1.0 / self.rate_hz;
        let labels = trace.labels.unwrap_or_default();
        let (lo, hi) = QUANT_RANGE;
        let step = (hi - lo) / 253.0;
        for (i, mut s) in trace.samples.into_iter().enumerate() {
            s.t += start;
            let tf = s.t as f32;
            for (k, v) in s.values.iter_mut().enumerate() {
                *v += amp * (std::f32::consts::TAU * freq * tf + self.phase[k]).sin()
                    + self.op.glove_drift(k, s.t);
                if quantize {
                    *v = lo + ((*v - lo) / step).round().clamp(0.0, 253.0) * step;
                }
            }
            self.end = s.t;
            self.queue
                .push_back((s, labels.get(i).cloned().unwrap_or_default()));
        }
        Ok(())
    }
}

/// The gestures to perform, in order, so that `g` is legal and performed from `state` (the
/// prerequisites, then `g` itself; the trainer's lessons score the prerequisites as expected).
pub fn plan(state: MasterState, g: Gesture) -> Vec<Gesture> {
    let mut out = Vec::new();
    let mut s = state;
    let go = |out: &mut Vec<Gesture>, s: &mut MasterState, g: Gesture| {
        out.push(g);
        *s = after(g);
    };
    // Reach the state `g` must be performed from.
    match g {
        Gesture::Standby => {
            if s == MasterState::Standby {
                go(&mut out, &mut s, Gesture::Formation(Formation::Three));
            }
        }
        Gesture::Formation(f) => {
            let ok = matches!(s, MasterState::Standby)
                || matches!(s, MasterState::Formation(o) if o != f);
            if !ok {
                go(&mut out, &mut s, Gesture::Standby);
            }
        }
        Gesture::Grasp(kind) => {
            let from = kind
                .formation()
                .map_or(MasterState::Standby, MasterState::Formation);
            if s != from {
                if s != MasterState::Standby {
                    go(&mut out, &mut s, Gesture::Standby);
                }
                if let Some(f) = kind.formation() {
                    go(&mut out, &mut s, Gesture::Formation(f));
                }
            }
        }
        Gesture::Manipulate { mode, .. } => {
            if s.grasp_mode() != Some(mode) {
                out.extend(plan(s, Gesture::Grasp(mode.grasp())));
            }
        }
        Gesture::Trigger(t) => {
            if !matches!(s, MasterState::Pistol(_)) {
                out.extend(plan(s, Gesture::Grasp(GraspKind::Pistol)));
                s = MasterState::Pistol(TriggerState::Released);
            }
            let needs = match t {
                Trigger::Squeeze => TriggerState::Released,
                Trigger::Release => TriggerState::Squeezed,
            };
            if s != MasterState::Pistol(needs) {
                let other = match t {
                    Trigger::Squeeze => Trigger::Release,
                    Trigger::Release => Trigger::Squeeze,
                };
                go(&mut out, &mut s, Gesture::Trigger(other));
            }
        }
    }
    out.push(g);
    out
}

/// The master state after `g` succeeds (manipulations leave the grasp's mode in place).
fn after(g: Gesture) -> MasterState {
    match g {
        Gesture::Standby => MasterState::Standby,
        Gesture::Formation(f) => MasterState::Formation(f),
        Gesture::Grasp(GraspKind::Pistol) => MasterState::Pistol(TriggerState::Released),
        Gesture::Grasp(k) => k.mode().map_or(MasterState::Standby, MasterState::Grasp),
        Gesture::Manipulate { mode, .. } => MasterState::Grasp(mode),
        Gesture::Trigger(Trigger::Squeeze) => MasterState::Pistol(TriggerState::Squeezed),
        Gesture::Trigger(Trigger::Release) => MasterState::Pistol(TriggerState::Released),
    }
}

impl GloveSource for LiveOperator {
    fn advance(&mut self, dt: f64) {
        LiveOperator::advance(self, dt);
    }

    fn describe(&self) -> String {
        format!(
            "synthetic operator ({} Hz, {:.1} s queued)",
            self.rate_hz,
            self.queued_s()
        )
    }

    /// The next sample up to the clock; while nothing is queued the hand holds still. Never
    /// finishes.
    fn poll(&mut self) -> Result<SourcePoll> {
        if self.queue.is_empty() && self.end < self.clock {
            self.queue_script(|b| b.script.hold(IDLE_CHUNK_S, Truth::Still))?;
        }
        match self.queue.front() {
            Some((s, _)) if s.t <= self.clock => {}
            _ => return Ok(SourcePoll::Pending),
        }
        match self.queue.pop_front() {
            Some((s, label)) => {
                self.label = label;
                Ok(SourcePoll::Sample(s))
            }
            None => Ok(SourcePoll::Pending),
        }
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::*;
    use crate::recognizer::{HandymanConfig, Pipeline};
    use tasklib::gesture::FingerMode;

    fn run(op: &mut LiveOperator, secs: f64) -> Vec<GloveSample> {
        let mut out = Vec::new();
        let steps = (secs / 0.02).round() as usize;
        for _ in 0..steps {
            op.advance(0.02);
            while let SourcePoll::Sample(s) = op.poll().unwrap() {
                out.push(s);
            }
        }
        out
    }

    fn recognized(samples: &[GloveSample]) -> Vec<Gesture> {
        let mut p = Pipeline::new(HandymanConfig::default(), MasterState::Standby).unwrap();
        let mut out: Vec<Gesture> = Vec::new();
        for r in p.run(samples).unwrap() {
            if let Some(g) = r.output.gesture
                && r.rejection.is_none()
                && out.last() != Some(&g)
            {
                out.push(g);
            }
        }
        out
    }

    #[test]
    fn plans_reach_every_gesture() {
        let g = |s: &str| s.parse::<Gesture>().unwrap();
        assert_eq!(
            plan(MasterState::Standby, g("3:XTP")),
            vec![g("FORM3"), g("GRASP3"), g("3:XTP")]
        );
        assert_eq!(
            plan(MasterState::Grasp(FingerMode::Two), g("5:ZTN")),
            vec![g("STANDBY"), g("GRASP5"), g("5:ZTN")]
        );
        assert_eq!(
            plan(MasterState::Standby, g("TRIGREL")),
            vec![g("GRASPPISTOL"), g("TRIGSQ"), g("TRIGREL")]
        );
        assert_eq!(
            plan(MasterState::Formation(Formation::Two), g("GRASP3")),
            vec![g("STANDBY"), g("FORM3"), g("GRASP3")]
        );
        assert_eq!(
            plan(MasterState::Standby, g("STANDBY")),
            vec![g("FORM3"), g("STANDBY")]
        );
        for gesture in Gesture::ALL {
            let p = plan(MasterState::Pistol(TriggerState::Squeezed), gesture);
            assert_eq!(p.last(), Some(&gesture));
        }
    }

    #[test]
    fn picked_gesture_is_recognized_and_time_is_continuous() {
        // A calm operator (a realistic one's quantization noise on the wrist alone can read
        // as a Y-translate burst — a recognizer matter, not this source's), with tremor and
        // 8-bit quantization, which this source renders across pieces.
        let mut profile = crate::operator::OperatorProfile::ideal();
        profile.tremor = (0.004, 9.0);
        profile.quantize_8bit = true;
        let mut op =
            LiveOperator::with_operator(SyntheticOperator::with_profile(profile, 4), 100.0)
                .unwrap();
        let idle = run(&mut op, 0.5);
        assert!(!idle.is_empty());
        op.perform("3:XTP".parse().unwrap()).unwrap();
        assert_eq!(op.planned_state(), MasterState::Grasp(FingerMode::Three));
        let secs = op.queued_s() + 0.5;
        let mut all = idle;
        all.extend(run(&mut op, secs));
        assert!(all.windows(2).all(|w| w[1].t > w[0].t));
        let steps: Vec<f64> = all.windows(2).map(|w| w[1].t - w[0].t).collect();
        assert!(steps.iter().all(|d| *d < 0.05), "no gaps");
        let got = recognized(&all);
        let want: Vec<Gesture> = ["FORM3", "GRASP3", "3:XTP"]
            .iter()
            .map(|s| s.parse().unwrap())
            .collect();
        assert_eq!(got, want);
        // Then release: standby is recognized from wherever the hand is.
        op.perform(Gesture::Standby).unwrap();
        let secs = op.queued_s() + 0.5;
        all.extend(run(&mut op, secs));
        assert_eq!(recognized(&all).last(), Some(&Gesture::Standby));
    }

    #[test]
    fn demo_queues_a_session_and_errors_name_the_rate() {
        let mut op = LiveOperator::new(2, 50.0).unwrap();
        op.demo().unwrap();
        assert!(op.queued_s() > 40.0, "{}", op.queued_s());
        let e = LiveOperator::new(1, 0.0).unwrap_err().to_string();
        assert!(e.contains("sample rate"), "{e}");
        assert!(op.describe().contains("synthetic operator"));
    }
}
