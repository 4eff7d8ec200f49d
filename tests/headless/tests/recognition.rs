//! HandyMan recognition accuracy over seeded synthetic operators (issue 2 acceptance):
//! every gesture, 20 operators, 60/90/100 Hz with jitter, 8-bit quantization, spikes and
//! ~20 % cross-finger leakage, in 2-, 3- and 5-finger modes.

#![allow(clippy::unwrap_used, clippy::expect_used)] // test code: a panic is a failure report

use handyman::operator::SyntheticOperator;
use handyman::recognizer::eval::{Evaluation, truths_at};
use handyman::recognizer::{HandymanConfig, Pipeline, RecognizerKind};
use tasklib::Gesture;

const SEEDS: u64 = 20;

fn evaluate(kind: RecognizerKind, rates: &[f64], seeds: u64) -> Evaluation {
    let mut eval = Evaluation::default();
    let cfg = HandymanConfig {
        recognizer: kind,
        ..HandymanConfig::default()
    };
    for seed in 0..seeds {
        for (gi, g) in Gesture::ALL.iter().enumerate() {
            for (ri, rate) in rates.iter().enumerate() {
                let mut op = SyntheticOperator::new(1000 + seed);
                // Vary per-stroke randomness per gesture and rate too.
                op = SyntheticOperator::with_profile(
                    op.profile.clone(),
                    seed * 1000 + gi as u64 * 10 + ri as u64,
                );
                let (script, start) = op.gesture_script(*g, 3).expect("valid gesture");
                let trace = op.render(&script, *rate).expect("render");
                let mut p = Pipeline::new(cfg.clone(), start).expect("pipeline");
                let reports = p.run(&trace.samples).expect("run");
                let times: Vec<f64> = trace.samples.iter().map(|s| s.t).collect();
                let labels = trace.labels.as_ref().expect("labels");
                let truths = truths_at(&reports, &times, labels);
                let mut one = Evaluation::default();
                one.add(&reports, &truths);
                if one.missed_events() > 0 {
                    println!(
                        "missed event: operator {seed}, {g} at {rate} Hz: {:?}",
                        one.events
                    );
                }
                eval.add(&reports, &truths);
            }
        }
    }
    eval
}

#[test]
fn robust_recognizer_meets_the_accuracy_targets() {
    let eval = evaluate(RecognizerKind::Robust, &[60.0, 90.0, 100.0], SEEDS);
    println!("{}", eval.table());
    let (worst, acc) = eval.worst_active();
    assert!(
        acc >= 0.98,
        "worst manipulation {worst}: {:.1}% of active cycles",
        100.0 * acc
    );
    assert_eq!(eval.missed_events(), 0, "static/trigger gestures missed");
    assert!(
        eval.still_quiet() >= 0.95,
        "still: {:.1}% quiet",
        100.0 * eval.still_quiet()
    );
    // Every one of the 43 gestures was performed and scored.
    assert_eq!(eval.active.len() + eval.events.len(), 43);
}
