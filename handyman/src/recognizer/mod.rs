//! HandyMan: task-gesture recognition from glove sensor *rates* (paper Sec. III-B).
//!
//! Per recognition cycle (default 40 ms, any input rate resampled to it):
//! 1. [`rates::Resampler`] filters spikes and fits each sensor's position and rate;
//! 2. [`statics`] threshold triggers recognize standby, formations and grasps (a still hand
//!    near a reference pose) and the pistol trigger;
//! 3. a manipulation classifier — [`robust`] (default) or the paper-faithful [`paper`] Eq. 1 —
//!    picks one of the manipulations the current finger mode allows;
//! 4. the displacement Δx of the recognized DoF integrates (Eq. 2): each cycle in which DoF d
//!    is recognized adds `k_gain[d]` × its sensor change, so with one DoF commanded it equals
//!    `k_gain · (x_current − x_0)` with `x_0` latched at grasp completion. Only the recognized
//!    DoF integrates; everything resets on release. The robust mode also credits the motion
//!    since the stroke began (its slow onset, before the DoF was certain) to the DoF it turns
//!    out to be, so out-and-back strokes return to where they started.
//!
//! [`Pipeline`] bundles the recognizer with the master state machine.

pub mod config;
pub mod eval;
pub mod paper;
pub mod pipeline;

pub mod rates;
pub mod robust;
pub mod statics;
pub mod table;

pub use config::{HandymanConfig, RecognizerKind};
pub use pipeline::{CycleReport, Pipeline};

use serde::Serialize;

use crate::error::{Error, Result};
use crate::glove::MAX_ABS_TIME_S;
use crate::glove::sample::{GloveSample, PaperSensor, Sensor};
use rates::{CycleInput, Resampler};
use robust::{Decision, Robust};
use statics::StaticTrigger;
use tasklib::gesture::{Dof, FingerMode, Gesture, Manipulation};
use tasklib::state::MasterState;

/// What the recognizer concluded in one cycle.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CycleOutput {
    /// Cycle time (s).
    pub t: f64,
    /// Gesture recognized this cycle, if any cleared its threshold.
    pub gesture: Option<Gesture>,
    /// Per-manipulation scores (Table I order): Eq. 1 `f_w` in paper mode, cosine × projected
    /// rate in robust mode.
    pub scores: [f32; 12],
    /// The score a manipulation must exceed (for display next to `scores`).
    pub threshold: f32,
    /// Normalized rates of sensors a–j.
    pub rates: [f32; 10],
    /// Commanded displacement per DoF since the grasp (mm or degrees).
    pub dx: [f32; 6],
    /// The DoF commanded this cycle.
    pub active: Option<Dof>,
    /// Whether the fingers are held still.
    pub still: bool,
}

impl CycleOutput {
    /// Displacement of the DoF commanded this cycle (0 when none).
    pub fn active_dx(&self) -> f32 {
        self.active.map_or(0.0, |d| self.dx[d.index()])
    }
}

/// The HandyMan recognizer: feed samples, then run each completed cycle against the master
/// state (see [`Pipeline`] for the loop that does both).
#[derive(Debug, Clone)]
pub struct Recognizer {
    cfg: HandymanConfig,
    resampler: Resampler,
    statics: StaticTrigger,
    robust: Robust,
    prev_pos: Option<[f32; 10]>,
    /// Robust mode: per-DoF displacement of the motion since it began, not yet credited.
    onset: [f32; 6],
    dx: [f32; 6],
    grasping: bool,
    axes: [[f32; 10]; 6],
}

fn allowed(mode: FingerMode) -> &'static [Manipulation] {
    const ALL: [Manipulation; 12] = Manipulation::ALL;
    const TWO: [Manipulation; 10] = {
        let mut out = [Manipulation::ALL[0]; 10];
        let mut i = 0;
        let mut n = 0;
        while i < 12 {
            if i / 2 != 4 {
                out[n] = Manipulation::ALL[i];
                n += 1;
            }
            i += 1;
        }
        out
    };
    match mode {
        FingerMode::Two => &TWO,
        _ => &ALL,
    }
}

impl Recognizer {
    /// A recognizer with a validated configuration.
    pub fn new(cfg: HandymanConfig) -> Result<Self> {
        cfg.validate().map_err(|message| Error::Config {
            path: "<config>".into(),
            message,
        })?;
        Ok(Self {
            resampler: Resampler::new(cfg.cycle_s, cfg.rate_window_s, cfg.spike_jump),
            cfg,
            statics: StaticTrigger::default(),
            robust: Robust::default(),
            prev_pos: None,
            onset: [0.0; 6],
            dx: [0.0; 6],
            grasping: false,
            axes: Dof::ALL.map(table::dof_axis),
        })
    }

    /// The configuration in use.
    pub fn config(&self) -> &HandymanConfig {
        &self.cfg
    }

    /// Spike values filtered so far.
    pub fn spikes_filtered(&self) -> u64 {
        self.resampler.spikes_filtered()
    }

    /// Validates and resamples one glove sample, appending completed cycles to `out`.
    /// A non-finite value, a time beyond ±[`MAX_ABS_TIME_S`] or a timestamp going backwards is
    /// an error and changes nothing.
    pub fn push(&mut self, s: &GloveSample, out: &mut Vec<CycleInput>) -> Result<()> {
        if !s.t.is_finite() {
            return Err(Error::NonFiniteTime { t: s.t });
        }
        if s.t.abs() > MAX_ABS_TIME_S {
            return Err(Error::TimeOutOfRange {
                t: s.t,
                limit: MAX_ABS_TIME_S,
            });
        }
        if let Some((i, v)) = s.values.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(Error::NonFiniteSensor {
                t: s.t,
                sensor: Sensor::ALL[i].name(),
                value: *v,
            });
        }
        if let Some(last) = self.resampler.last_time() {
            if s.t < last {
                return Err(Error::TimeGoesBack {
                    source_name: "glove input".into(),
                    t: s.t,
                    previous: last,
                });
            }
            if s.t - last > self.cfg.input_timeout_s {
                self.resampler.reset();
                self.prev_pos = None;
            }
        }
        self.resampler.push(*s, out);
        Ok(())
    }

    /// Seconds since the last accepted sample, at time `now`.
    pub fn input_age(&self, now: f64) -> Option<f64> {
        self.resampler.last_time().map(|t| now - t)
    }

    /// Forgets input history (after an outage).
    pub fn reset_input(&mut self) {
        self.resampler.reset();
        self.statics.reset();
        self.robust.reset();
        self.prev_pos = None;
        self.onset = [0.0; 6];
    }

    /// Tells the recognizer the master's state after a cycle: entering a grasp latches `x_0`
    /// (displacements start at 0); leaving it releases and resets all drift.
    pub fn observe_state(&mut self, state: MasterState) {
        let grasping = state.grasp_mode().is_some();
        if grasping != self.grasping {
            self.dx = [0.0; 6];
            self.robust.reset();
            self.onset = [0.0; 6];
        }
        self.grasping = grasping;
    }

    /// Runs one cycle against the master state in force before it.
    pub fn cycle(&mut self, c: &CycleInput, state: MasterState) -> CycleOutput {
        let rates: [f32; 10] = std::array::from_fn(|i| {
            c.rate[PaperSensor::ALL[i].sensor().index()] / self.cfg.sensor_scale[i]
        });
        let pos: [f32; 10] = std::array::from_fn(|i| c.pos[PaperSensor::ALL[i].sensor().index()]);
        let inc = match self.prev_pos {
            Some(p) => std::array::from_fn(|i| pos[i] - p[i]),
            None => [0.0; 10],
        };
        self.prev_pos = Some(pos);
        let still = statics::finger_motion(&c.rate, &self.cfg) < self.cfg.still_rate;

        let mut out = CycleOutput {
            t: c.t,
            gesture: None,
            scores: [0.0; 12],
            threshold: self.cfg.rate_threshold,
            rates,
            dx: self.dx,
            active: None,
            still,
        };
        let robust_match = robust::matches(&rates, self.cfg.zero_band);
        out.scores = match self.cfg.recognizer {
            RecognizerKind::Paper => paper::scores(&rates, self.cfg.zero_band),
            RecognizerKind::Robust => std::array::from_fn(|w| {
                robust_match.cosine[w].max(0.0) * robust_match.projection[w]
            }),
        };

        if let Some(g) = self.statics.step(state, &c.pos, still, &self.cfg) {
            self.robust.reset();
            self.onset = [0.0; 6];
            out.gesture = Some(g);
            return out;
        }
        if let Some(g) = statics::trigger(state, &c.rate, &self.cfg) {
            out.gesture = Some(g);
            return out;
        }
        let Some(mode) = state.grasp_mode() else {
            return out;
        };
        let allowed = allowed(mode);
        let manip = match self.cfg.recognizer {
            RecognizerKind::Paper => {
                let m = paper::classify(&out.scores, allowed.iter().copied(), &self.cfg);
                if let Some(m) = m {
                    let s = table::table_ii_sensor(m.dof).index();
                    let d = self.cfg.gains[m.dof.index()] * table::table_ii_sign(m.dof) * inc[s];
                    self.add(m.dof, d);
                }
                m
            }
            RecognizerKind::Robust => {
                let incs: [f32; 6] = Dof::ALL.map(|d| self.robust_increment(d, &inc));
                let shaped = robust::dead_band(&rates, self.cfg.zero_band);
                let moving = shaped.iter().map(|x| x * x).sum::<f32>().sqrt()
                    > 0.5 * self.cfg.rate_threshold;
                match self.robust.step(&robust_match, allowed, &self.cfg) {
                    Decision::None | Decision::Pending(_) => {
                        // Motion not (yet) classified: remember how far it went along every
                        // DoF, so the DoF it turns out to be gets the whole stroke.
                        if moving {
                            for (o, i) in self.onset.iter_mut().zip(incs) {
                                *o += i;
                            }
                        } else {
                            self.onset = [0.0; 6];
                        }
                        None
                    }
                    Decision::Emit { manip, newly } => {
                        let k = manip.dof.index();
                        let mut d = incs[k];
                        if newly {
                            d += self.onset[k];
                            self.onset = [0.0; 6];
                        }
                        self.add(manip.dof, d);
                        Some(manip)
                    }
                }
            }
        };
        if let Some(m) = manip {
            out.gesture = Some(Gesture::Manipulate { mode, manip: m });
            out.active = Some(m.dof);
        }
        out.dx = self.dx;
        out
    }

    /// Displacement increment of `dof` from the sensor changes, projected on its Table I axis.
    fn robust_increment(&self, dof: Dof, inc: &[f32; 10]) -> f32 {
        let a = &self.axes[dof.index()];
        let (mut num, mut den) = (0.0, 0.0);
        for i in 0..10 {
            num += a[i] * inc[i];
            den += a[i] * a[i];
        }
        if den > 0.0 {
            self.cfg.gains[dof.index()] * num / den
        } else {
            0.0
        }
    }

    fn add(&mut self, dof: Dof, d: f32) {
        let r = self.cfg.range[dof.index()];
        let v = &mut self.dx[dof.index()];
        *v = (*v + d).clamp(-r, r);
    }
}
