//! HandyMan recognition accuracy over seeded synthetic operators (issue 2 acceptance):
//! every gesture, 20 operators, 60/90/100 Hz with jitter, 8-bit quantization, spikes and
//! ~20 % cross-finger leakage, in 2-, 3- and 5-finger modes; and (issue 14 §3) every
//! manipulation on the widened population of `handyman::operator::population` — operators
//! unlike ours, with the default configuration and no calibration of their own.

#![allow(clippy::unwrap_used, clippy::expect_used)] // test code: a panic is a failure report

use handyman::operator::{Population, SyntheticOperator};
use handyman::recognizer::eval::{Evaluation, population_mode, truths_at};
use handyman::recognizer::{HandymanConfig, Pipeline, RecognizerKind};
use tasklib::{FingerMode, Gesture};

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

/// Operators of the widened population run per finger mode (each performs every manipulation
/// of the mode three times out and back).
const WIDE_OPERATORS: u64 = 12;

/// One mode's run on the widened population, all its operators merged.
fn wide_run(kind: RecognizerKind, mode: FingerMode, operators: u64) -> Evaluation {
    let cfg = HandymanConfig {
        recognizer: kind,
        ..HandymanConfig::default()
    };
    let mut all = Evaluation::default();
    for e in population_mode(&Population::new(1), 0..operators, mode, 3, &cfg).expect("run") {
        all.merge(&e);
    }
    all
}

#[test]
fn robust_recognizer_holds_on_operators_unlike_ours() {
    for mode in [FingerMode::Two, FingerMode::Three, FingerMode::Five] {
        let eval = wide_run(RecognizerKind::Robust, mode, WIDE_OPERATORS);
        let (worst, worst_acc) = eval.worst_active();
        println!(
            "{}-finger mode: accuracy {:.3}, worst {worst} {:.3}, wrong {:.2} %, false moves {:.2} %",
            mode.fingers(),
            eval.accuracy(),
            worst_acc,
            100.0 * eval.wrong_fraction(),
            100.0 * eval.false_move_fraction()
        );
        let n = Population::manipulations(mode).count();
        assert_eq!(
            eval.active.len(),
            n,
            "every manipulation of the mode scored"
        );
        assert!(
            eval.accuracy() >= 0.95,
            "{}\n{}",
            eval.accuracy(),
            eval.table()
        );
        assert!(worst_acc >= 0.85, "{worst} {worst_acc}\n{}", eval.table());
        assert!(eval.wrong_fraction() <= 0.02, "{}", eval.table());
        assert!(eval.false_move_fraction() <= 0.05, "{}", eval.table());
    }
    // The bar is one the paper's Eq. 1 does not clear on the same operators (it moves the
    // object on a still hand in about a third of the cycles).
    let paper = wide_run(RecognizerKind::Paper, FingerMode::Three, 3);
    assert!(
        paper.false_move_fraction() > 0.05 && paper.accuracy() < 0.95,
        "{}",
        paper.table()
    );
}
