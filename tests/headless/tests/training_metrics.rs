#![allow(clippy::unwrap_used, clippy::expect_used)]
//! Operator metrics through the trainer's whole chain (synthetic glove → HandyMan → master →
//! link → slave workcell, physics in the loop), the way a trainer's session produces them:
//! whole lessons, several prompts in a row, on the built-in hand and on a URDF hand; and pass
//! marks from a panel of good operators that a noisy operator falls short of.

use handyman::operator::{OperatorProfile, SyntheticOperator};
use handyman::training::{LessonMetrics, Metric, lessons};
use headless::corpus_hand;
use taskman::trainer::panel::{pass_marks, run_lesson};

const BUILTIN: &str = engine::builtin::DEFAULT_HAND;

/// Runs the grasps lesson on `hand` and checks what each attempt measured.
fn grasps_are_measured_on(hand: &str) {
    let lesson = lessons::by_id("grasps").unwrap();
    let attempts = run_lesson(hand, None, &lesson, SyntheticOperator::new(4)).unwrap();
    assert_eq!(attempts.len(), lesson.prompts.len());
    for a in &attempts {
        let m = &a.metrics;
        println!("{hand} {}: {m:?}", a.target.code());
        assert!(
            m.drops.is_some(),
            "{}: the simulation tracks the object",
            a.target.code()
        );
        assert!(
            m.peak_force_n.is_some(),
            "{}: and measures its force",
            a.target.code()
        );
        assert!(m.glove_path > 0.0, "{}: the glove moved", a.target.code());
        assert_eq!(
            m.completion_s.is_some(),
            a.recognized,
            "{}",
            a.target.code()
        );
        if a.outcome.is_some_and(|o| o.achieved) {
            let f = m.peak_force_n.unwrap();
            assert!(
                f > 0.5,
                "{}: a grasp that holds squeezes ({f} N)",
                a.target.code()
            );
            assert!(m.object_path_mm_deg.is_some());
        }
    }
    let held = attempts
        .iter()
        .filter(|a| a.outcome.is_some_and(|o| o.achieved))
        .count();
    assert!(held >= 2, "{hand}: {held} grasps held");
}

#[test]
fn every_attempt_of_a_lesson_measures_time_travel_drops_and_force_on_two_hands() {
    grasps_are_measured_on(BUILTIN);
    if let Some(allegro) = corpus_hand("allegro_hand/allegro_hand_right.urdf") {
        grasps_are_measured_on(&allegro);
    }
}

#[test]
fn a_noisy_operator_falls_short_of_the_good_panels_marks() {
    let lesson = lessons::by_id("manip3").unwrap();
    let marks = pass_marks(BUILTIN, None, &lesson, 3, 21, || {}).unwrap();
    for metric in [
        Metric::Score,
        Metric::CompletionS,
        Metric::GlovePath,
        Metric::Smoothness,
    ] {
        assert!(
            marks.marks.iter().any(|m| m.metric == metric && m.n == 3),
            "{metric:?}"
        );
    }
    let noisy = SyntheticOperator::with_profile(OperatorProfile::noisy(9), 9);
    let attempts = run_lesson(BUILTIN, None, &lesson, noisy).unwrap();
    let judged = marks.judge(&LessonMetrics::of_attempts(&attempts));
    for (m, v, ok) in &judged {
        println!(
            "{:30} {v:9.2}  mark {:9.2}  {}",
            m.metric.label(),
            m.mark(),
            if *ok { "pass" } else { "fail" }
        );
    }
    let failed: Vec<Metric> = judged.iter().filter(|j| !j.2).map(|j| j.0.metric).collect();
    assert!(
        failed.contains(&Metric::Score),
        "the noisy operator's score: {failed:?}"
    );
    assert!(
        failed.len() >= 2,
        "more than the score falls short: {failed:?}"
    );
    // A good operator outside the panel passes the score's mark.
    let good = run_lesson(BUILTIN, None, &lesson, SyntheticOperator::new(40)).unwrap();
    let judged = marks.judge(&LessonMetrics::of_attempts(&good));
    assert!(
        judged
            .iter()
            .any(|(m, _, ok)| m.metric == Metric::Score && *ok),
        "{judged:?}"
    );
}
