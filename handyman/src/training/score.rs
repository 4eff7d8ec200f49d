//! Scoring one attempt from the recognizer/master outputs over its window: recognized or not,
//! time to recognition, false detections, unintended-DoF drift, steadiness — and feedback that
//! says what went wrong, derived from what was recognized instead and which sensors dominated.
//! When the slave side measured the object ([`ObjectOutcome`]), the attempt is also judged on
//! its physical outcome: one recognized that did not hold, move or keep the object is capped
//! well below a pass.

use serde::{Deserialize, Serialize};

use crate::recognizer::CycleReport;
use crate::recognizer::table;
use crate::training::metrics::{self, AttemptMetrics};
use crate::training::outcome::{self, ObjectOutcome, OutcomeVerdict};
use crate::training::text::{self, SENSOR_NAMES};
use tasklib::gesture::{Dof, Gesture};
use tasklib::state::MasterState;

/// Weights and scales of the score (the weights add up to 100).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ScoreConfig {
    /// Points for recognizing the target at all.
    pub w_recognized: f32,
    /// Points for speed (full at `good_time_s`, none at `max_time_s`).
    pub w_time: f32,
    /// Points for no false detections (halved by each one).
    pub w_false: f32,
    /// Points for no unintended-DoF drift.
    pub w_drift: f32,
    /// Points for a steady hand.
    pub w_steady: f32,
    /// Time to recognition that still earns every speed point (s).
    pub good_time_s: f64,
    /// Time to recognition that earns none (s).
    pub max_time_s: f64,
    /// Drift (mm or degrees, summed over unintended DoF) that halves the drift points.
    pub drift_scale: f32,
    /// RMS off-pattern normalized rate that halves the steadiness.
    pub steady_scale: f32,
    /// The motion along the commanded DoF a manipulation must give the object to achieve
    /// its prompt (mm or degrees; with measured outcomes only).
    #[serde(default = "default_min_motion")]
    pub min_motion: f32,
    /// The most an attempt that failed its physical outcome (recognized but not achieved,
    /// or dropped) can score, as a share of `w_recognized`.
    #[serde(default = "default_unachieved_share")]
    pub unachieved_share: f32,
}

fn default_min_motion() -> f32 {
    2.0
}

fn default_unachieved_share() -> f32 {
    0.5
}

impl Default for ScoreConfig {
    fn default() -> Self {
        Self {
            w_recognized: 50.0,
            w_time: 20.0,
            w_false: 15.0,
            w_drift: 10.0,
            w_steady: 5.0,
            good_time_s: 1.6,
            max_time_s: 5.0,
            drift_scale: 4.0,
            steady_scale: 0.5,
            min_motion: default_min_motion(),
            unachieved_share: default_unachieved_share(),
        }
    }
}

/// The score of one attempt.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AttemptScore {
    /// The gesture asked for.
    pub target: Gesture,
    /// Whether it was recognized in the window.
    pub recognized: bool,
    /// From when the target could be performed (after its prerequisites) to its recognition.
    pub time_to_recognition_s: Option<f64>,
    /// Recognitions of gestures that were neither the target nor its prerequisites.
    pub false_detections: u32,
    /// The distinct falsely recognized gestures, in order of first occurrence.
    pub false_gestures: Vec<Gesture>,
    /// Unintended-DoF drift: summed absolute change of the displacement of every DoF other
    /// than the target's while grasped (mm + degrees).
    pub drift: f32,
    /// The DoF that drifted most and by how much.
    pub worst_drift: Option<(Dof, f32)>,
    /// Steadiness 0..=1 (1: no motion outside the gesture's pattern).
    pub steadiness: f32,
    /// The sensor (a–j index) with the most off-pattern motion.
    pub unsteady_sensor: Option<usize>,
    /// The score, 0..=100.
    pub score: f32,
    /// What went well or wrong, in the trainee's words.
    pub feedback: Vec<String>,
    /// The physical outcome, when the slave side measured the object (`None`: scored by
    /// recognition alone).
    #[serde(default)]
    pub outcome: Option<OutcomeVerdict>,
    /// The operator metrics of the attempt (completion time, economy of motion, force, drops,
    /// range, smoothness).
    #[serde(default)]
    pub metrics: AttemptMetrics,
}

/// Which sensors a–j belong to the target's pattern (moving them is intended).
fn pattern_mask(target: Gesture) -> [bool; 10] {
    match target {
        Gesture::Manipulate { manip, .. } => table::pattern(manip).map(|t| t != 0),
        // The trigger is the index finger.
        Gesture::Trigger(_) => std::array::from_fn(|i| i == 3 || i == 4),
        _ => [false; 10],
    }
}

fn grasp_mode(s: MasterState) -> Option<tasklib::gesture::FingerMode> {
    s.grasp_mode()
}

/// The `n` sensors with the largest |rate| in `rates`, with their sign.
fn dominant(rates: &[f32; 10], n: usize) -> Vec<(usize, f32)> {
    let mut v: Vec<(usize, f32)> = rates.iter().copied().enumerate().collect();
    v.sort_by(|a, b| b.1.abs().total_cmp(&a.1.abs()));
    v.truncate(n);
    v.retain(|&(_, r)| r.abs() > 0.05);
    v
}

fn moved(i: usize, r: f32) -> String {
    let name = SENSOR_NAMES.get(i).copied().unwrap_or("a sensor");
    let verb = if r > 0.0 { "bent" } else { "straightened" };
    format!("your {name} {verb}")
}

/// What the recognizer made of a wrong gesture: "your index knuckle bent: that reads as
/// X-translate + (3:XTP)".
pub fn explain_false(g: Gesture, rates: &[f32; 10]) -> String {
    let what = if g.is_static() {
        "your hand held a pose".to_string()
    } else {
        let parts: Vec<String> = dominant(rates, 2)
            .into_iter()
            .map(|(i, r)| moved(i, r))
            .collect();
        if parts.is_empty() {
            "you moved".to_string()
        } else {
            parts.join(" and ")
        }
    };
    format!("{what}: that reads as {}", text::gesture_name(g))
}

/// The target's pattern sensor that moved least in its direction, over `cycles`.
fn weakest_pattern_sensor(target: Gesture, cycles: &[CycleReport]) -> Option<(usize, i8)> {
    let manip = target.manipulation()?;
    let row = table::pattern(manip);
    let n = cycles.len().max(1) as f32;
    (0..10)
        .filter(|&i| row[i] != 0)
        .map(|i| {
            let along: f32 = cycles
                .iter()
                .map(|c| (f32::from(row[i]) * c.output.rates[i]).max(0.0))
                .sum::<f32>()
                / n;
            (i, row[i], along)
        })
        .min_by(|a, b| a.2.total_cmp(&b.2))
        .map(|(i, t, _)| (i, t))
}

/// The first cycle that recognized `target` (unrejected), and when the target became
/// performable: the last recognition of a prerequisite before it, or `start_t`.
fn first_hit_and_ready(
    target: Gesture,
    expected: &[Gesture],
    cycles: &[CycleReport],
    start_t: f64,
) -> (Option<usize>, f64) {
    let first_hit = cycles
        .iter()
        .position(|c| c.output.gesture == Some(target) && c.rejection.is_none());
    let before = first_hit.map_or(cycles, |k| &cycles[..k]);
    let ready_t = before
        .iter()
        .filter(|c| {
            c.output.gesture.is_some_and(|g| expected.contains(&g)) && c.rejection.is_none()
        })
        .map(|c| c.output.t)
        .fold(start_t, f64::max);
    (first_hit, ready_t)
}

/// The physical verdict of an attempt (see [`score_attempt_with`]); `None` without outcomes.
pub(crate) fn attempt_outcome(
    target: Gesture,
    expected: &[Gesture],
    cycles: &[CycleReport],
    outcomes: &[Option<ObjectOutcome>],
    start_t: f64,
    cfg: &ScoreConfig,
) -> Option<OutcomeVerdict> {
    let (first_hit, ready_t) = first_hit_and_ready(target, expected, cycles, start_t);
    verdict(target, first_hit.is_some(), cycles, outcomes, ready_t, cfg)
}

fn verdict(
    target: Gesture,
    recognized: bool,
    cycles: &[CycleReport],
    outcomes: &[Option<ObjectOutcome>],
    ready_t: f64,
    cfg: &ScoreConfig,
) -> Option<OutcomeVerdict> {
    let n = outcomes.len().min(cycles.len());
    let from = cycles[..n]
        .iter()
        .position(|c| c.output.t >= ready_t)
        .unwrap_or(n);
    outcome::judge(target, recognized, &outcomes[..n], from, cfg.min_motion)
}

/// Scores an attempt at `target` over `cycles` (every cycle of the attempt window, in order)
/// by recognition alone. `expected` are the prerequisites performed first (not false
/// detections); `start_t` is when the prompt was shown.
pub fn score_attempt(
    target: Gesture,
    expected: &[Gesture],
    cycles: &[CycleReport],
    start_t: f64,
    cfg: &ScoreConfig,
) -> AttemptScore {
    score_attempt_with(target, expected, cycles, &[], start_t, cfg)
}

/// [`score_attempt`] that also judges the physical outcome: `outcomes[k]` is what the slave
/// measured about the object in `cycles[k]` (`None` for a cycle without one; a shorter slice
/// leaves the rest unmeasured; empty, or `None` everywhere: recognition alone, as
/// [`score_attempt`]).
///
/// With outcomes, a grasp must hold the object at the end; a manipulation must hold it and
/// move it along the commanded DoF, the commanded way, by at least `cfg.min_motion` from the
/// start of the target's window (after its prerequisites); standby, formations and the
/// trigger have no requirement; a drop fails any prompt. An attempt that fails this — while
/// recognized, or by a drop — scores at most `cfg.unachieved_share × cfg.w_recognized`, and its
/// feedback says why.
pub fn score_attempt_with(
    target: Gesture,
    expected: &[Gesture],
    cycles: &[CycleReport],
    outcomes: &[Option<ObjectOutcome>],
    start_t: f64,
    cfg: &ScoreConfig,
) -> AttemptScore {
    // When the target became performable: after the last prerequisite was recognized.
    let (first_hit, ready_t) = first_hit_and_ready(target, expected, cycles, start_t);
    let recognized = first_hit.is_some();
    let time = first_hit
        .and_then(|k| cycles.get(k))
        .map(|c| (c.output.t - ready_t).max(0.0));

    // False detections: runs of one wrong gesture count once.
    let mut false_detections = 0u32;
    let mut false_gestures: Vec<Gesture> = Vec::new();
    let mut first_false: Option<(Gesture, [f32; 10])> = None;
    let mut prev: Option<Gesture> = None;
    let opposite = target.manipulation().and_then(|m| match target {
        Gesture::Manipulate { mode, .. } => Gesture::manipulate(mode, m.opposite()),
        _ => None,
    });
    for (k, c) in cycles.iter().enumerate() {
        let g = c.output.gesture;
        if let Some(g) = g
            && g != target
            && !expected.contains(&g)
            && prev != Some(g)
        {
            // Returning after the target (the opposite stroke) is natural.
            let is_return = first_hit.is_some_and(|h| k > h) && Some(g) == opposite;
            if !is_return {
                false_detections += 1;
                if !false_gestures.contains(&g) {
                    false_gestures.push(g);
                }
                if first_false.is_none() {
                    first_false = Some((g, c.output.rates));
                }
            }
        }
        prev = g;
    }

    // Drift of the unintended DoF while the same grasp holds.
    let target_dof = target.manipulation().map(|m| m.dof);
    let mut per_dof = [0.0f32; 6];
    for w in cycles.windows(2) {
        let (a, b) = (&w[0], &w[1]);
        let same_grasp =
            grasp_mode(a.state).is_some() && grasp_mode(a.state) == grasp_mode(b.state);
        if !same_grasp || b.released {
            continue;
        }
        for d in Dof::ALL {
            if Some(d) != target_dof {
                let inc = (b.output.dx[d.index()] - a.output.dx[d.index()]).abs();
                if inc.is_finite() {
                    per_dof[d.index()] += inc;
                }
            }
        }
    }
    let drift: f32 = per_dof.iter().sum();
    let worst_drift = Dof::ALL
        .into_iter()
        .map(|d| (d, per_dof[d.index()]))
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .filter(|&(_, v)| v > 0.0);

    // Steadiness: RMS rate of the sensors outside the pattern. Static targets are judged on
    // the hold after recognition; the rest on the whole window after the prerequisites.
    let mask = pattern_mask(target);
    let judged: &[CycleReport] = match (target.is_static(), first_hit) {
        (true, Some(k)) => &cycles[k..],
        (true, None) => &[],
        _ => {
            let from = cycles
                .iter()
                .position(|c| c.output.t > ready_t)
                .unwrap_or(cycles.len());
            &cycles[from..]
        }
    };
    let mut sq = [0.0f32; 10];
    for c in judged {
        for i in 0..10 {
            if !mask[i] && c.output.rates[i].is_finite() {
                sq[i] += c.output.rates[i] * c.output.rates[i];
            }
        }
    }
    // The shakiest off-pattern sensor decides (averaging would hide one restless finger).
    let n = judged.len().max(1) as f32;
    let rms = (sq.iter().copied().fold(0.0f32, f32::max) / n).sqrt();
    // Nothing judged (a static target never recognized): no sign of an unsteady hand.
    let steadiness = if judged.is_empty() {
        1.0
    } else {
        1.0 / (1.0 + (rms / cfg.steady_scale).powi(2))
    };
    let unsteady_sensor = (0..10)
        .filter(|&i| !mask[i])
        .max_by(|&a, &b| sq[a].total_cmp(&sq[b]))
        .filter(|&i| sq[i] > 0.0);

    // Points.
    let time_part = time.map_or(0.0, |t| {
        let span = (cfg.max_time_s - cfg.good_time_s).max(1e-6);
        (1.0 - ((t - cfg.good_time_s) / span)).clamp(0.0, 1.0) as f32
    });
    // How well a gesture was performed counts only for a gesture that was recognized: an
    // attempt that never got there earns nothing for its other qualities.
    let score = if recognized {
        cfg.w_recognized
            + cfg.w_time * time_part
            + cfg.w_false * 0.5f32.powi(false_detections.min(30) as i32)
            + cfg.w_drift / (1.0 + drift / cfg.drift_scale)
            + cfg.w_steady * steadiness
    } else {
        0.0
    };
    let verdict = verdict(target, recognized, cycles, outcomes, ready_t, cfg);
    let failed = verdict.is_some_and(|v| !v.achieved && (recognized || v.dropped));
    let score = if failed {
        score.min(cfg.unachieved_share * cfg.w_recognized)
    } else {
        score
    };
    let score = score.clamp(0.0, 100.0);

    let mut s = AttemptScore {
        target,
        recognized,
        time_to_recognition_s: time,
        false_detections,
        false_gestures,
        drift,
        worst_drift,
        steadiness,
        unsteady_sensor,
        score,
        feedback: Vec::new(),
        outcome: verdict,
        metrics: metrics::measure(target, cycles, outcomes, start_t, first_hit),
    };
    let missing = expected.iter().copied().find(|g| {
        !cycles
            .iter()
            .any(|c| c.output.gesture == Some(*g) && c.rejection.is_none())
    });
    s.feedback = feedback(&s, first_false, missing, cycles, cfg);
    s
}

fn feedback(
    s: &AttemptScore,
    first_false: Option<(Gesture, [f32; 10])>,
    missing: Option<Gesture>,
    cycles: &[CycleReport],
    cfg: &ScoreConfig,
) -> Vec<String> {
    let name = text::gesture_name(s.target);
    let mut out = Vec::new();
    let said = s
        .outcome
        .and_then(|v| outcome::feedback(s.target, s.recognized, &v));
    let achieved = s.outcome.is_none_or(|v| v.achieved);
    if !achieved && let Some(f) = &said {
        out.push(f.clone());
    }
    if let (Some(m), false) = (missing, s.recognized) {
        out.push(format!(
            "{} was never recognized, so {} could not follow: {}",
            text::gesture_name(m),
            s.target.code(),
            text::describe(m)
        ));
    }
    if let Some((g, rates)) = first_false {
        out.push(explain_false(g, &rates));
    }
    match s.time_to_recognition_s {
        None => out.push(match s.target {
            Gesture::Manipulate { .. } => match weakest_pattern_sensor(s.target, cycles) {
                Some((i, t)) => format!(
                    "{name} was not recognized: your {} hardly {} — it should {} with the \
                     others, from the first instant",
                    SENSOR_NAMES.get(i).copied().unwrap_or("sensor"),
                    "moved",
                    if t > 0 { "bend" } else { "straighten" }
                ),
                None => format!("{name} was not recognized"),
            },
            Gesture::Trigger(_) => {
                format!("{name} was not recognized: move the index finger briskly (> 0.5 rad/s)")
            }
            _ => format!(
                "{name} was not recognized: hold the pose still near the reference for at \
                 least 120 ms"
            ),
        }),
        Some(t) if t > cfg.good_time_s => out.push(format!(
            "{name} recognized after {t:.1} s: make the motion more decisive"
        )),
        Some(t) => {
            if s.false_detections == 0 && achieved {
                out.push(format!("Well done: {name} recognized in {t:.1} s"));
            } else {
                out.push(format!("{name} recognized in {t:.1} s"));
            }
        }
    }
    if achieved && let Some(f) = said {
        out.push(f);
    }
    if let Some((d, v)) = s.worst_drift
        && v > 1.0
    {
        out.push(format!(
            "{} drifted by {v:.1} {} while you performed {}: keep the sensors of other DoF still",
            text::dof_name(d),
            d.unit(),
            s.target.code()
        ));
    }
    if s.steadiness < 0.6 {
        let on = s
            .unsteady_sensor
            .and_then(|i| SENSOR_NAMES.get(i))
            .map_or(String::new(), |n| format!(", most on your {n}"));
        out.push(format!("your hand was not steady{on}"));
    }
    out
}

/// The mean score of a set of attempts (a lesson, or all of them); `None` when empty.
pub fn mean_score<'a>(attempts: impl IntoIterator<Item = &'a AttemptScore>) -> Option<f32> {
    let (sum, n) = attempts
        .into_iter()
        .fold((0.0f32, 0usize), |(s, n), a| (s + a.score, n + 1));
    (n > 0).then(|| sum / n as f32)
}

#[cfg(test)]
#[path = "score_tests.rs"]
mod tests;
