//! Operator metrics as surgical simulators report them (the da Vinci Skills Simulator and
//! dV-Trainer: completion time, economy of motion, excessive force, drops, workspace range;
//! smoothness as in the JIGSAWS line of work), per attempt ([`AttemptMetrics`]) and per lesson
//! ([`LessonMetrics`]), with pass marks set from a panel of good operators ([`PassMarks`]).
//!
//! What the slave side did not measure (no object tracked, a real hand without a force
//! reading) stays `None`: the metric is unknown, not zero.

use serde::{Deserialize, Serialize};

use crate::recognizer::CycleReport;
use crate::training::outcome::ObjectOutcome;
use crate::training::score::{AttemptScore, mean_score};
use tasklib::gesture::Gesture;

/// A grip force above this (N) is excessive: about twice the peak a good operator's grasps
/// reach on the built-in hand (11.5–14 N, the pass marks of `taskman pass-marks`), where a
/// real hand would start to crush a plastic cup.
pub const EXCESSIVE_FORCE_N: f32 = 25.0;

/// The metrics of one attempt.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct AttemptMetrics {
    /// From the attempt's start to the target's recognition (s); `None`: never recognized.
    pub completion_s: Option<f64>,
    /// Economy of motion: the glove's travel over the attempt, the sum over sensors a–j of
    /// |normalized rate| × dt (the recognizer's rate units × s; less is more economical).
    pub glove_path: f32,
    /// The object's travel while held: summed |change| of its six displacement DoF between
    /// cycles it was held in (mm + degrees); `None` without a measurement.
    pub object_path_mm_deg: Option<f32>,
    /// Workspace range: the largest |displacement| the object reached along the target's DoF
    /// (mm or degrees; manipulations with a measured object only).
    pub range: Option<f32>,
    /// Drops during the attempt; `None` without a measurement.
    pub drops: Option<u32>,
    /// The largest grip force on the object (N); `None` where no force was measured.
    pub peak_force_n: Option<f32>,
    /// How long the grip force was above [`EXCESSIVE_FORCE_N`] (s); `None` where no force was
    /// measured.
    pub excessive_force_s: Option<f64>,
    /// Smoothness: the log dimensionless jerk of the commanded displacement along the target's
    /// DoF (manipulations that moved; higher, nearer 0, is smoother).
    pub smoothness: Option<f32>,
}

/// Measures an attempt at `target` from its recognition `cycles`, the object `outcomes`
/// measured with them (`outcomes[k]` with `cycles[k]`; shorter or `None`: unmeasured) and the
/// attempt's start `start_t` (s); `recognized_at` is the cycle index of the target's first
/// recognition.
pub fn measure(
    target: Gesture,
    cycles: &[CycleReport],
    outcomes: &[Option<ObjectOutcome>],
    start_t: f64,
    recognized_at: Option<usize>,
) -> AttemptMetrics {
    let completion_s = recognized_at
        .and_then(|k| cycles.get(k))
        .map(|c| (c.output.t - start_t).max(0.0));
    let glove_path = cycles
        .windows(2)
        .map(|w| {
            let dt = (w[1].output.t - w[0].output.t).max(0.0) as f32;
            w[1].output
                .rates
                .iter()
                .filter(|r| r.is_finite())
                .map(|r| r.abs())
                .sum::<f32>()
                * dt
        })
        .sum();
    let measured: Vec<(f64, &ObjectOutcome)> = cycles
        .iter()
        .zip(outcomes)
        .filter_map(|(c, o)| o.as_ref().map(|o| (c.output.t, o)))
        .collect();
    let any = !measured.is_empty();
    // Travel while held: a re-placed object, or a frame latched anew, is no motion.
    let object_path = measured
        .windows(2)
        .filter(|w| w[0].1.held && w[1].1.held)
        .map(|w| {
            (0..6)
                .map(|k| (w[1].1.displacement[k] - w[0].1.displacement[k]).abs())
                .filter(|v| v.is_finite())
                .fold(0.0, |a, b| a + b)
        })
        .fold(0.0, |a, b| a + b);
    let dof = target.manipulation().map(|m| m.dof);
    let range = dof.filter(|_| any).map(|d| {
        measured
            .iter()
            .map(|(_, o)| o.along(d).abs())
            .fold(0.0, f32::max)
    });
    let drops = measured
        .windows(2)
        .filter(|w| w[1].1.dropped && !w[0].1.dropped)
        .count() as u32;
    let forces: Vec<(f64, f32)> = measured
        .iter()
        .filter_map(|(t, o)| o.grip_force_n.filter(|f| f.is_finite()).map(|f| (*t, f)))
        .collect();
    let peak_force_n = (!forces.is_empty()).then(|| forces.iter().map(|f| f.1).fold(0.0, f32::max));
    let excessive_force_s = (!forces.is_empty()).then(|| {
        forces
            .windows(2)
            .filter(|w| w[0].1 > EXCESSIVE_FORCE_N)
            .map(|w| (w[1].0 - w[0].0).max(0.0))
            .fold(0.0, |a, b| a + b)
    });
    let smoothness = dof.and_then(|d| {
        let path: Vec<(f64, f32)> = cycles
            .iter()
            .map(|c| (c.output.t, c.output.dx[d.index()]))
            .filter(|(_, x)| x.is_finite())
            .collect();
        log_dimensionless_jerk(&path)
    });
    AttemptMetrics {
        completion_s,
        glove_path,
        object_path_mm_deg: any.then_some(object_path),
        range,
        drops: any.then_some(drops),
        peak_force_n,
        excessive_force_s,
        smoothness,
    }
}

/// The log dimensionless jerk of the path `(t, x)` (Balasubramanian et al. 2015, speed-based):
/// `−ln(T³ / v_peak² · ∫ |d²v/dt²|² dt)`; `None` for a path that does not move or has fewer
/// than 4 distinct times.
pub fn log_dimensionless_jerk(path: &[(f64, f32)]) -> Option<f32> {
    let pts: Vec<(f64, f64)> = path
        .windows(2)
        .filter(|w| w[1].0 > w[0].0)
        .map(|w| {
            let dt = w[1].0 - w[0].0;
            (0.5 * (w[0].0 + w[1].0), f64::from(w[1].1 - w[0].1) / dt)
        })
        .collect();
    if pts.len() < 3 {
        return None;
    }
    let v_peak = pts.iter().map(|p| p.1.abs()).fold(0.0, f64::max);
    if v_peak <= 1e-6 {
        return None;
    }
    // First and second differences of the speed.
    let acc: Vec<(f64, f64)> = pts
        .windows(2)
        .filter(|w| w[1].0 > w[0].0)
        .map(|w| {
            (
                0.5 * (w[0].0 + w[1].0),
                (w[1].1 - w[0].1) / (w[1].0 - w[0].0),
            )
        })
        .collect();
    let jerk_sq: f64 = acc
        .windows(2)
        .filter(|w| w[1].0 > w[0].0)
        .map(|w| {
            let dt = w[1].0 - w[0].0;
            let j = (w[1].1 - w[0].1) / dt;
            j * j * dt
        })
        .sum();
    let duration = path.last()?.0 - path.first()?.0;
    let dlj = duration.powi(3) / (v_peak * v_peak) * jerk_sq;
    (dlj > 0.0 && dlj.is_finite()).then(|| -(dlj.ln()) as f32)
}

/// A lesson's metrics: the mean of its attempts' (over those that have the metric) and the
/// drops summed.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct LessonMetrics {
    /// The lesson score: the mean attempt score (0..=100; `None` from metrics alone).
    pub score: Option<f32>,
    /// Mean completion time of the recognized attempts (s).
    pub completion_s: Option<f64>,
    /// Mean glove travel per attempt.
    pub glove_path: Option<f32>,
    /// Mean object travel per measured attempt (mm + degrees).
    pub object_path_mm_deg: Option<f32>,
    /// Mean workspace range of the measured manipulations (mm or degrees).
    pub range: Option<f32>,
    /// Drops over the lesson (`None`: no attempt measured the object).
    pub drops: Option<u32>,
    /// The largest grip force of the lesson (N).
    pub peak_force_n: Option<f32>,
    /// Time with excessive force over the lesson (s).
    pub excessive_force_s: Option<f64>,
    /// Mean smoothness of the manipulations.
    pub smoothness: Option<f32>,
}

fn mean<T: Into<f64> + Copy>(v: impl Iterator<Item = T>) -> Option<f64> {
    let (n, s) = v.fold((0usize, 0.0f64), |(n, s), x| (n + 1, s + x.into()));
    (n > 0).then(|| s / n as f64)
}

impl LessonMetrics {
    /// The metrics of a lesson whose attempts measured `attempts`.
    pub fn of(attempts: &[AttemptMetrics]) -> Self {
        let it = || attempts.iter();
        Self {
            score: None,
            completion_s: mean(it().filter_map(|a| a.completion_s)),
            glove_path: mean(it().map(|a| a.glove_path)).map(|v| v as f32),
            object_path_mm_deg: mean(it().filter_map(|a| a.object_path_mm_deg)).map(|v| v as f32),
            range: mean(it().filter_map(|a| a.range)).map(|v| v as f32),
            drops: it().filter_map(|a| a.drops).reduce(|a, b| a + b),
            peak_force_n: it().filter_map(|a| a.peak_force_n).reduce(f32::max),
            excessive_force_s: it()
                .filter_map(|a| a.excessive_force_s)
                .reduce(|a, b| a + b),
            smoothness: mean(it().filter_map(|a| a.smoothness)).map(|v| v as f32),
        }
    }

    /// The metrics and score of a lesson's scored `attempts`.
    pub fn of_attempts(attempts: &[AttemptScore]) -> Self {
        Self {
            score: mean_score(attempts),
            ..Self::of(&attempts.iter().map(|a| a.metrics).collect::<Vec<_>>())
        }
    }

    /// Each metric with its value (`None`: not measured).
    pub fn values(&self) -> [(Metric, Option<f64>); 9] {
        [
            (Metric::Score, self.score.map(f64::from)),
            (Metric::CompletionS, self.completion_s),
            (Metric::GlovePath, self.glove_path.map(f64::from)),
            (Metric::ObjectPath, self.object_path_mm_deg.map(f64::from)),
            (Metric::Range, self.range.map(f64::from)),
            (Metric::Drops, self.drops.map(f64::from)),
            (Metric::PeakForce, self.peak_force_n.map(f64::from)),
            (Metric::ExcessiveForceS, self.excessive_force_s),
            (Metric::Smoothness, self.smoothness.map(f64::from)),
        ]
    }
}

/// One lesson metric.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Metric {
    /// The lesson score (0..=100).
    Score,
    /// Mean completion time (s).
    CompletionS,
    /// Mean glove travel.
    GlovePath,
    /// Mean object travel (mm + degrees).
    ObjectPath,
    /// Mean workspace range (mm or degrees).
    Range,
    /// Drops.
    Drops,
    /// Peak grip force (N).
    PeakForce,
    /// Time with excessive force (s).
    ExcessiveForceS,
    /// Mean smoothness (log dimensionless jerk).
    Smoothness,
}

impl Metric {
    /// Whether a lower value is better (time, travel, drops, force); the score, range and
    /// smoothness are better higher.
    pub const fn lower_is_better(self) -> bool {
        !matches!(self, Self::Score | Self::Range | Self::Smoothness)
    }

    /// The metric in words, with its unit.
    pub const fn label(self) -> &'static str {
        match self {
            Self::Score => "score",
            Self::CompletionS => "completion time (s)",
            Self::GlovePath => "glove travel",
            Self::ObjectPath => "object travel (mm + deg)",
            Self::Range => "workspace range (mm or deg)",
            Self::Drops => "drops",
            Self::PeakForce => "peak grip force (N)",
            Self::ExcessiveForceS => "excessive force (s)",
            Self::Smoothness => "smoothness (log dimensionless jerk)",
        }
    }
}

/// A pass mark: the panel's mean and standard deviation, and the mark one SD on the worse
/// side of the mean (mean − SD where higher is better, mean + SD where lower is).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Mark {
    /// The metric.
    pub metric: Metric,
    /// The panel's mean.
    pub mean: f64,
    /// The panel's standard deviation (sample).
    pub sd: f64,
    /// Panel lessons it was measured over.
    pub n: usize,
}

impl Mark {
    /// The pass mark.
    pub fn mark(&self) -> f64 {
        if self.metric.lower_is_better() {
            self.mean + self.sd
        } else {
            self.mean - self.sd
        }
    }

    /// Whether `value` passes.
    pub fn passes(&self, value: f64) -> bool {
        if self.metric.lower_is_better() {
            value <= self.mark()
        } else {
            value >= self.mark()
        }
    }
}

/// A lesson's pass marks, from a panel of good operators.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct PassMarks {
    /// The lesson's identifier.
    pub lesson: String,
    /// One mark per metric the panel measured.
    pub marks: Vec<Mark>,
}

impl PassMarks {
    /// The marks of `lesson` from the panel's lesson metrics (one per panel operator).
    pub fn from_panel(lesson: &str, panel: &[LessonMetrics]) -> Self {
        let mut marks = Vec::new();
        for (i, (metric, _)) in LessonMetrics::default().values().into_iter().enumerate() {
            let vals: Vec<f64> = panel
                .iter()
                .filter_map(|m| m.values()[i].1)
                .filter(|v| v.is_finite())
                .collect();
            if vals.is_empty() {
                continue;
            }
            let n = vals.len();
            let mean = vals.iter().sum::<f64>() / n as f64;
            let sd = if n > 1 {
                (vals.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1) as f64).sqrt()
            } else {
                0.0
            };
            marks.push(Mark {
                metric,
                mean,
                sd,
                n,
            });
        }
        Self {
            lesson: lesson.to_string(),
            marks,
        }
    }

    /// Per metric of `m` that has a mark: the metric, its value and whether it passes.
    pub fn judge(&self, m: &LessonMetrics) -> Vec<(Mark, f64, bool)> {
        let values = m.values();
        self.marks
            .iter()
            .filter_map(|mark| {
                let v = values.iter().find(|(k, _)| *k == mark.metric)?.1?;
                Some((*mark, v, mark.passes(v)))
            })
            .collect()
    }
}

#[cfg(test)]
#[path = "metrics_tests.rs"]
mod tests;
