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
fn a_still_hand_that_never_performs_scores_nothing_and_is_not_called_unsteady() {
    // Standby asked for after FORM3; the hand held still and nothing was recognized.
    let w: Vec<CycleReport> = (0..150)
        .map(|k| cycle(t(k), None, MasterState::Standby))
        .collect();
    let target = "STANDBY".parse().unwrap();
    let form3 = "FORM3".parse().unwrap();
    let s = score_attempt(target, &[form3], &w, 0.0, &ScoreConfig::default());
    assert!(!s.recognized);
    assert_eq!(s.score, 0.0, "{s:?}");
    assert!(
        !s.feedback.iter().any(|f| f.contains("not steady")),
        "{:?}",
        s.feedback
    );
    assert!(s.feedback.iter().any(|f| f.contains("not recognized")));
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

// Physical outcomes.

fn held_at(xt: f32) -> Option<ObjectOutcome> {
    let mut displacement = [0.0; 6];
    displacement[Dof::XT.index()] = xt;
    Some(ObjectOutcome {
        held: true,
        displacement,
        dropped: false,
        grip_force_n: None,
    })
}

fn loose() -> Option<ObjectOutcome> {
    Some(ObjectOutcome {
        held: false,
        displacement: [0.0; 6],
        dropped: false,
        grip_force_n: None,
    })
}

/// The clean 3:XTP attempt of `a_clean_attempt_scores_high` (GRASP3 at t(25), the target at
/// t(50)), with the object loose before the grasp and at `xt(k)` along XT from then on.
fn manipulation(xt: impl Fn(usize) -> f32) -> (Vec<CycleReport>, Vec<Option<ObjectOutcome>>) {
    let w = window(&[
        (t(25), Some("GRASP3")),
        (t(50), Some("3:XTP")),
        (t(51), Some("3:XTP")),
    ]);
    let o = (0..w.len())
        .map(|k| if k < 25 { loose() } else { held_at(xt(k)) })
        .collect();
    (w, o)
}

fn score_xtp(w: &[CycleReport], o: &[Option<ObjectOutcome>]) -> AttemptScore {
    score_attempt_with(
        "3:XTP".parse().unwrap(),
        &["GRASP3".parse().unwrap()],
        w,
        o,
        0.0,
        &ScoreConfig::default(),
    )
}

#[test]
fn a_manipulation_that_moves_the_object_is_achieved_at_full_score() {
    let (w, o) = manipulation(|k| k.saturating_sub(50) as f32 * 0.5);
    let s = score_xtp(&w, &o);
    let plain = score_xtp(&w, &[]);
    let v = s.outcome.unwrap();
    assert!(v.achieved && v.held && !v.dropped, "{v:?}");
    assert!((v.moved.unwrap() - 12.0).abs() < 1e-4, "{v:?}");
    assert_eq!(s.score, plain.score, "a met outcome costs nothing");
    assert!(s.feedback[0].starts_with("Well done"), "{:?}", s.feedback);
    assert!(
        s.feedback
            .contains(&"the object moved 12.0 mm along X-translate +".to_string()),
        "{:?}",
        s.feedback
    );
}

#[test]
fn a_return_stroke_does_not_undo_the_motion() {
    // +5 mm, then back to where it started.
    let (w, o) = manipulation(|k| match k {
        0..=50 => 0.0,
        51..=60 => (k - 50) as f32 * 0.5,
        _ => (5.0 - (k - 60) as f32 * 0.5).max(0.0),
    });
    let v = score_xtp(&w, &o).outcome.unwrap();
    assert!(v.achieved, "{v:?}");
    assert!((v.moved.unwrap() - 5.0).abs() < 1e-4, "{v:?}");
}

#[test]
fn recognized_but_not_held_is_capped_and_says_so() {
    let (w, _) = manipulation(|_| 0.0);
    let o = vec![loose(); w.len()];
    let s = score_xtp(&w, &o);
    let v = s.outcome.unwrap();
    assert!(s.recognized && !v.achieved && !v.held, "{v:?}");
    assert!(s.score <= 25.0, "{}", s.score);
    assert_eq!(
        s.feedback[0],
        "the gesture was recognized, but the hand did not hold the object"
    );
    assert!(
        !s.feedback.iter().any(|f| f.starts_with("Well done")),
        "{:?}",
        s.feedback
    );
}

#[test]
fn too_little_or_the_wrong_way_is_not_achieved_and_names_the_amount() {
    let (w, o) = manipulation(|k| k.saturating_sub(50) as f32 * 0.0125);
    let s = score_xtp(&w, &o);
    let v = s.outcome.unwrap();
    assert!(v.held && !v.achieved, "{v:?}");
    assert!((v.moved.unwrap() - 0.3).abs() < 1e-4, "{v:?}");
    assert!(s.score <= 25.0, "{}", s.score);
    assert_eq!(
        s.feedback[0],
        "the gesture was recognized, but the object did not move along X-translate + \
         (moved 0.3 mm)"
    );

    let (w, o) = manipulation(|k| k.saturating_sub(50) as f32 * -0.25);
    let s = score_xtp(&w, &o);
    let v = s.outcome.unwrap();
    assert!(
        !v.achieved && (v.moved.unwrap() + 6.0).abs() < 1e-4,
        "{v:?}"
    );
    assert!(s.score <= 25.0, "{}", s.score);
    assert_eq!(
        s.feedback[0],
        "the gesture was recognized, but the object did not move along X-translate + \
         (it moved 6.0 mm the other way)"
    );
}

#[test]
fn motion_counts_from_the_start_of_the_targets_window() {
    // 10 mm left over from earlier manipulations under the same grasp; this one adds 1 mm.
    let (w, o) = manipulation(|k| 10.0 + k.saturating_sub(50) as f32 * 0.04);
    let v = score_xtp(&w, &o).outcome.unwrap();
    assert!(
        !v.achieved && (v.moved.unwrap() - 0.96).abs() < 1e-4,
        "{v:?}"
    );
}

#[test]
fn a_drop_in_the_window_fails_the_attempt() {
    let (w, mut o) = manipulation(|k| k.saturating_sub(50) as f32 * 0.5);
    for x in o.iter_mut().skip(65).flatten() {
        x.held = false;
        x.dropped = true;
    }
    let s = score_xtp(&w, &o);
    let v = s.outcome.unwrap();
    assert!(v.dropped && !v.achieved, "{v:?}");
    assert!(s.score <= 25.0, "{}", s.score);
    assert_eq!(
        s.feedback[0],
        "the gesture was recognized, but the object was dropped"
    );

    // A prompt without a physical requirement fails on a drop too…
    let w = window(&[(t(30), Some("STANDBY"))]);
    let standby = |o: &[Option<ObjectOutcome>]| {
        score_attempt_with(Gesture::Standby, &[], &w, o, 0.0, &ScoreConfig::default())
    };
    let mut o: Vec<_> = (0..w.len()).map(|_| loose()).collect();
    assert!(standby(&o).outcome.unwrap().achieved);
    assert_eq!(standby(&o).score, standby(&[]).score);
    for x in o.iter_mut().skip(40).flatten() {
        x.dropped = true;
    }
    assert!(!standby(&o).outcome.unwrap().achieved);
    // …but not on an object already lost when the attempt began.
    for x in o.iter_mut().flatten() {
        x.dropped = true;
    }
    let s = standby(&o);
    assert!(s.outcome.unwrap().achieved && !s.outcome.unwrap().dropped);
}

#[test]
fn a_grasp_must_hold_the_object_at_the_end() {
    let w = window(&[(t(30), Some("GRASP3"))]);
    let grasp = |o: &[Option<ObjectOutcome>]| {
        score_attempt_with(
            "GRASP3".parse().unwrap(),
            &[],
            &w,
            o,
            0.0,
            &ScoreConfig::default(),
        )
    };
    let mut o: Vec<_> = (0..w.len())
        .map(|k| if k < 40 { loose() } else { held_at(0.0) })
        .collect();
    let s = grasp(&o);
    assert!(s.outcome.unwrap().achieved, "{s:?}");
    assert_eq!(s.score, grasp(&[]).score);
    assert!(
        s.feedback
            .contains(&"the hand holds the object".to_string())
    );
    // Held for a while, loose at the end (no drop reported): not achieved.
    if let Some(x) = o.last_mut().and_then(Option::as_mut) {
        x.held = false;
    }
    let s = grasp(&o);
    assert!(!s.outcome.unwrap().achieved && s.score <= 25.0, "{s:?}");
    assert_eq!(
        s.feedback[0],
        "the gesture was recognized, but the hand did not hold the object"
    );
}

#[test]
fn without_outcomes_scoring_is_unchanged() {
    let windows = [
        window(&[(t(25), Some("GRASP3")), (t(50), Some("3:XTP"))]),
        window(&[(t(40), Some("3:YRN")), (t(60), Some("3:XTP"))]),
        window(&[]),
    ];
    for w in &windows {
        let target = "3:XTP".parse().unwrap();
        let cfg = ScoreConfig::default();
        let plain = score_attempt(target, &[], w, 0.0, &cfg);
        let none = vec![None; w.len()];
        assert_eq!(score_attempt_with(target, &[], w, &none, 0.0, &cfg), plain);
        assert_eq!(score_attempt_with(target, &[], w, &[], 0.0, &cfg), plain);
        assert_eq!(plain.outcome, None);
    }
    // Unrecognized and not dropped: the outcome changes nothing.
    let w = &windows[2];
    let o = vec![loose(); w.len()];
    let target = "3:XTP".parse().unwrap();
    let cfg = ScoreConfig::default();
    let s = score_attempt_with(target, &[], w, &o, 0.0, &cfg);
    let plain = score_attempt(target, &[], w, 0.0, &cfg);
    assert_eq!(
        (s.score, &s.feedback),
        (plain.score, &plain.feedback),
        "{s:?}"
    );
}

#[test]
fn scores_round_trip_through_json_with_and_without_the_outcome() {
    let (w, o) = manipulation(|k| k.saturating_sub(50) as f32 * 0.5);
    for s in [score_xtp(&w, &o), score_xtp(&w, &[])] {
        let json = serde_json::to_string(&s).unwrap();
        let back: AttemptScore = serde_json::from_str(&json).unwrap();
        assert_eq!(back, s);
    }
    // JSON stored before outcomes existed still loads.
    let mut old = serde_json::to_value(score_xtp(&w, &[])).unwrap();
    old.as_object_mut().unwrap().remove("outcome");
    let back: AttemptScore = serde_json::from_value(old).unwrap();
    assert_eq!(back.outcome, None);
    // So does a score configuration without the new fields.
    let mut cfg = serde_json::to_value(ScoreConfig::default()).unwrap();
    let map = cfg.as_object_mut().unwrap();
    map.remove("min_motion");
    map.remove("unachieved_share");
    let back: ScoreConfig = serde_json::from_value(cfg).unwrap();
    assert_eq!(back, ScoreConfig::default());
}
