#![allow(clippy::unwrap_used, clippy::expect_used)]

use super::*;
use crate::recognizer::CycleOutput;
use tasklib::gesture::FingerMode;

fn cycle(t: f64, g: Option<&str>, state: MasterState) -> CycleReport {
    CycleReport {
        output: CycleOutput {
            t,
            gesture: g.map(|c| c.parse().unwrap()),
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

fn window(hits: &[(f64, Option<&str>)]) -> Vec<CycleReport> {
    let grasp = MasterState::Grasp(FingerMode::Three);
    let mut out = Vec::new();
    let mut k = 0;
    let mut t = 0.0;
    while t < 3.0 {
        let g = hits
            .iter()
            .find(|(ht, _)| (ht - t).abs() < 1e-6)
            .and_then(|h| h.1);
        let state = if t < 1.0 {
            MasterState::Formation(tasklib::gesture::Formation::Three)
        } else {
            grasp
        };
        out.push(cycle(t, g, state));
        k += 1;
        t = f64::from(k) * 0.04;
    }
    out
}

fn t(k: u32) -> f64 {
    f64::from(k) * 0.04
}

#[test]
fn a_clean_attempt_scores_high() {
    let w = window(&[
        (t(25), Some("GRASP3")),
        (t(50), Some("3:XTP")),
        (t(51), Some("3:XTP")),
    ]);
    let target = "3:XTP".parse().unwrap();
    let s = score_attempt(
        target,
        &["GRASP3".parse().unwrap()],
        &w,
        0.0,
        &ScoreConfig::default(),
    );
    assert!(s.recognized);
    assert!((s.time_to_recognition_s.unwrap() - 1.0).abs() < 1e-9);
    assert_eq!(s.false_detections, 0);
    assert!(s.score > 95.0, "{s:?}");
    assert!(s.feedback[0].starts_with("Well done"), "{:?}", s.feedback);
}

#[test]
fn a_wrong_gesture_is_explained_by_its_dominant_sensors() {
    let mut w = window(&[
        (t(40), Some("3:YRN")),
        (t(41), Some("3:YRN")),
        (t(60), Some("3:XTP")),
    ]);
    w[40].output.rates[3] = -1.2; // index knuckle straightened
    w[40].output.rates[0] = 0.6;
    let target = "3:XTP".parse().unwrap();
    let s = score_attempt(target, &[], &w, 0.0, &ScoreConfig::default());
    assert_eq!(
        s.false_detections, 1,
        "a run of one wrong gesture counts once"
    );
    assert_eq!(s.false_gestures, vec!["3:YRN".parse().unwrap()]);
    let f = &s.feedback[0];
    assert!(f.contains("index knuckle straightened"), "{f}");
    assert!(f.contains("reads as Y-rotate - (3:YRN)"), "{f}");
    assert!(s.score < 90.0);
}

#[test]
fn a_missed_gesture_says_which_sensor_lagged() {
    let mut w = window(&[]);
    for c in &mut w {
        // Every XTP sensor moves its way except the middle knuckle (f).
        c.output.rates = [0.8, -0.8, -0.8, 0.8, -0.8, 0.0, -0.8, -0.8, 0.0, 0.0];
    }
    let target = "3:XTP".parse().unwrap();
    let s = score_attempt(target, &[], &w, 0.0, &ScoreConfig::default());
    assert!(!s.recognized);
    assert!(s.score < 40.0, "{}", s.score);
    assert!(s.feedback[0].contains("not recognized"), "{:?}", s.feedback);
    assert!(s.feedback[0].contains("middle knuckle"), "{:?}", s.feedback);
}

#[test]
fn drift_of_another_dof_is_measured_and_reported() {
    let mut w = window(&[(t(50), Some("3:XTP"))]);
    for (k, c) in w.iter_mut().enumerate() {
        if k > 25 {
            c.output.dx[Dof::YR.index()] = (k - 25) as f32 * 0.2;
            c.output.dx[Dof::XT.index()] = (k - 25) as f32 * 1.0;
        }
    }
    let target = "3:XTP".parse().unwrap();
    let s = score_attempt(target, &[], &w, 0.0, &ScoreConfig::default());
    let (d, v) = s.worst_drift.unwrap();
    assert_eq!(d, Dof::YR);
    assert!(
        v > 5.0 && (s.drift - v).abs() < 1e-3,
        "the target's own DoF is not drift"
    );
    assert!(
        s.feedback.iter().any(|f| f.contains("Y-rotate drifted")),
        "{:?}",
        s.feedback
    );
}

#[test]
fn unsteady_hands_lose_steadiness() {
    let mut w = window(&[(t(30), Some("GRASP3"))]);
    let calm = score_attempt(
        "GRASP3".parse().unwrap(),
        &[],
        &w,
        0.0,
        &ScoreConfig::default(),
    );
    for (k, c) in w.iter_mut().enumerate() {
        c.output.rates[8] = if k % 2 == 0 { 1.0 } else { -1.0 };
    }
    let shaky = score_attempt(
        "GRASP3".parse().unwrap(),
        &[],
        &w,
        0.0,
        &ScoreConfig::default(),
    );
    assert!(calm.steadiness > 0.99);
    assert!(shaky.steadiness < 0.3, "{}", shaky.steadiness);
    assert_eq!(shaky.unsteady_sensor, Some(8));
    assert!(shaky.feedback.iter().any(|f| f.contains("wrist flexion")));
    assert!(shaky.score < calm.score);
}

#[test]
fn mean_of_scores() {
    assert_eq!(mean_score([]), None);
    let w = window(&[(t(50), Some("3:XTP"))]);
    let s = score_attempt(
        "3:XTP".parse().unwrap(),
        &[],
        &w,
        0.0,
        &ScoreConfig::default(),
    );
    let m = mean_score([&s, &s]).unwrap();
    assert!((m - s.score).abs() < 1e-4);
}

#[test]
fn a_missing_prerequisite_is_named() {
    let w = window(&[]);
    let s = score_attempt(
        "3:XTP".parse().unwrap(),
        &["FORM3".parse().unwrap(), "GRASP3".parse().unwrap()],
        &w,
        0.0,
        &ScoreConfig::default(),
    );
    assert!(
        s.feedback[0].contains("formation (FORM3) was never recognized"),
        "{:?}",
        s.feedback
    );
}
