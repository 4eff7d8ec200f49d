#![allow(clippy::unwrap_used, clippy::expect_used)]

use super::*;
use crate::recognizer::CycleOutput;
use tasklib::gesture::{Dof, FingerMode};
use tasklib::state::MasterState;

const DT: f64 = 0.04;

/// A 3:XTP attempt of `n` cycles at 25 Hz whose commanded XT follows `xt(t)` and whose
/// sensors move at `rate` each.
fn cycles(n: usize, rate: f32, xt: impl Fn(f64) -> f32) -> Vec<CycleReport> {
    (0..n)
        .map(|k| {
            let t = k as f64 * DT;
            let mut dx = [0.0; 6];
            dx[Dof::XT.index()] = xt(t);
            CycleReport {
                output: CycleOutput {
                    t,
                    gesture: (k == 10).then(|| "3:XTP".parse().unwrap()),
                    scores: [0.0; 12],
                    threshold: 0.3,
                    rates: [rate; 10],
                    dx,
                    active: Some(Dof::XT),
                    still: false,
                },
                state: MasterState::Grasp(FingerMode::Three),
                rejection: None,
                released: false,
            }
        })
        .collect()
}

fn held(xt: f32, force: Option<f32>, dropped: bool) -> Option<ObjectOutcome> {
    let mut displacement = [0.0; 6];
    displacement[Dof::XT.index()] = xt;
    Some(ObjectOutcome {
        held: !dropped,
        displacement,
        dropped,
        grip_force_n: force,
    })
}

fn target() -> Gesture {
    "3:XTP".parse().unwrap()
}

/// A minimum-jerk stroke of `a` over `T` s (the smoothest reach there is).
fn min_jerk(a: f32, span: f64) -> impl Fn(f64) -> f32 {
    move |t| {
        let s = (t / span).clamp(0.0, 1.0);
        a * (10.0 * s.powi(3) - 15.0 * s.powi(4) + 6.0 * s.powi(5)) as f32
    }
}

#[test]
fn time_and_glove_travel_are_measured_from_the_cycles() {
    let c = cycles(50, 0.5, |_| 0.0);
    let m = measure(target(), &c, &[], 0.1, Some(10));
    assert!((m.completion_s.unwrap() - (10.0 * DT - 0.1)).abs() < 1e-9);
    // 49 intervals × 10 sensors × 0.5 × 0.04 s.
    assert!(
        (m.glove_path - 49.0 * 10.0 * 0.5 * 0.04).abs() < 1e-3,
        "{}",
        m.glove_path
    );
    let twice = measure(target(), &cycles(50, 1.0, |_| 0.0), &[], 0.1, Some(10));
    assert!((twice.glove_path - 2.0 * m.glove_path).abs() < 1e-3);
    assert_eq!(measure(target(), &c, &[], 0.1, None).completion_s, None);
}

#[test]
fn what_was_not_measured_stays_unknown() {
    let c = cycles(30, 0.1, |_| 0.0);
    let m = measure(target(), &c, &[], 0.0, Some(10));
    assert_eq!(m.object_path_mm_deg, None);
    assert_eq!(m.range, None);
    assert_eq!(m.drops, None);
    assert_eq!(m.peak_force_n, None);
    assert_eq!(m.excessive_force_s, None);
    // The object measured, its force not (a real hand's tracker without force sensing).
    let o: Vec<_> = (0..30).map(|_| held(0.0, None, false)).collect();
    let m = measure(target(), &c, &o, 0.0, Some(10));
    assert_eq!(m.drops, Some(0));
    assert_eq!(m.peak_force_n, None);
}

#[test]
fn object_range_travel_drops_and_force_come_from_the_outcomes() {
    let c = cycles(40, 0.1, |_| 0.0);
    let o: Vec<_> = (0..40)
        .map(|k| {
            let xt = if k < 20 {
                k as f32 * 0.5
            } else {
                (40 - k) as f32 * 0.5
            };
            let force = if (10..15).contains(&k) { 30.0 } else { 4.0 };
            held(xt, Some(force), k >= 35)
        })
        .collect();
    let m = measure(target(), &c, &o, 0.0, Some(10));
    assert_eq!(m.range, Some(10.0));
    // Up 10 mm and back down 7 while held (to k = 34); the fall after the drop is no travel.
    assert!((m.object_path_mm_deg.unwrap() - 17.0).abs() < 1e-3, "{m:?}");
    assert_eq!(m.drops, Some(1));
    assert_eq!(m.peak_force_n, Some(30.0));
    assert!(
        (m.excessive_force_s.unwrap() - 5.0 * DT).abs() < 1e-9,
        "{m:?}"
    );
}

#[test]
fn a_minimum_jerk_stroke_is_smoother_than_a_jerky_one() {
    let smooth = measure(
        target(),
        &cycles(50, 0.1, min_jerk(10.0, 1.6)),
        &[],
        0.0,
        None,
    );
    let jerky = measure(
        target(),
        &cycles(50, 0.1, |t| {
            10.0 * ((t / 0.4).floor() as f32 * 0.25).min(1.0)
        }),
        &[],
        0.0,
        None,
    );
    let (s, j) = (smooth.smoothness.unwrap(), jerky.smoothness.unwrap());
    assert!(s > j + 1.0, "smooth {s} jerky {j}");
    // Nothing moved: no smoothness to tell.
    assert_eq!(
        measure(target(), &cycles(50, 0.1, |_| 3.0), &[], 0.0, None).smoothness,
        None
    );
    // Not a manipulation: no DoF to judge.
    let grasp = "GRASP3".parse().unwrap();
    assert_eq!(
        measure(grasp, &cycles(50, 0.1, min_jerk(10.0, 1.6)), &[], 0.0, None).smoothness,
        None
    );
}

#[test]
fn pass_marks_sit_one_sd_on_the_worse_side_of_the_panel() {
    let lesson = |t: f64, s: f32| LessonMetrics {
        completion_s: Some(t),
        smoothness: Some(s),
        ..LessonMetrics::default()
    };
    let panel = [lesson(1.0, -6.0), lesson(2.0, -5.0), lesson(3.0, -4.0)];
    let marks = PassMarks::from_panel("l1", &panel);
    assert_eq!(marks.marks.len(), 2, "only the metrics the panel measured");
    let time = marks
        .marks
        .iter()
        .find(|m| m.metric == Metric::CompletionS)
        .unwrap();
    assert!((time.mean - 2.0).abs() < 1e-9 && (time.sd - 1.0).abs() < 1e-9);
    assert!(
        (time.mark() - 3.0).abs() < 1e-9,
        "lower is better: mean + SD"
    );
    let smooth = marks
        .marks
        .iter()
        .find(|m| m.metric == Metric::Smoothness)
        .unwrap();
    assert!(
        (smooth.mark() - -6.0).abs() < 1e-6,
        "higher is better: mean − SD"
    );
    let judged = marks.judge(&lesson(3.5, -5.5));
    assert_eq!(judged.len(), 2);
    assert!(
        judged
            .iter()
            .any(|(m, _, ok)| m.metric == Metric::CompletionS && !ok)
    );
    assert!(
        judged
            .iter()
            .any(|(m, _, ok)| m.metric == Metric::Smoothness && *ok)
    );
}

#[test]
fn a_lesson_averages_its_attempts_and_sums_its_drops() {
    let a = AttemptMetrics {
        completion_s: Some(1.0),
        glove_path: 2.0,
        drops: Some(1),
        peak_force_n: Some(5.0),
        ..AttemptMetrics::default()
    };
    let b = AttemptMetrics {
        completion_s: None,
        glove_path: 4.0,
        drops: Some(2),
        peak_force_n: Some(9.0),
        ..AttemptMetrics::default()
    };
    let l = LessonMetrics::of(&[a, b]);
    assert_eq!(
        l.completion_s,
        Some(1.0),
        "only recognized attempts have a time"
    );
    assert_eq!(l.glove_path, Some(3.0));
    assert_eq!(l.drops, Some(3));
    assert_eq!(l.peak_force_n, Some(9.0));
    assert_eq!(l.range, None);
}
