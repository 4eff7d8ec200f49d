//! The paper's weakness (Fig. 12): bursts of false recognition during X-translate strokes
//! drive the coupled Y-rotate command out of range. The paper-faithful recognizer shows it;
//! the robust default removes it.

#![allow(clippy::unwrap_used, clippy::expect_used)] // test code: a panic is a failure report

use handyman::recognizer::RecognizerKind;
use taskman::experiment::fig12;

/// Over 10 full-range XT cycles (`taskman experiment fig12`'s run): largest |Y-rotate
/// command|, the Y-rotate range, largest |X-translate command| and the X-translate command at
/// the end.
fn run(kind: RecognizerKind, seed: u64) -> (f32, f32, f32, f32) {
    let r = fig12::run(kind, seed).expect("run");
    (r.max_yr, r.yr_range, r.max_xt, r.end_xt)
}

#[test]
fn robust_mode_keeps_y_rotate_still_during_x_translate_cycles() {
    for seed in 1..=10 {
        let (paper_yr, range, _, paper_end) = run(RecognizerKind::Paper, seed);
        let (robust_yr, _, robust_xt, robust_end) = run(RecognizerKind::Robust, seed);
        println!(
            "operator {seed}: max |YR| paper {paper_yr:.2}° ({:.1} % of ±{range}°), robust {robust_yr:.2}° ({:.2} %); XT reached {robust_xt:.1} mm, back to {robust_end:.1} mm (paper {paper_end:.1} mm)",
            100.0 * paper_yr / range,
            100.0 * robust_yr / range
        );
        assert!(
            robust_end.abs() <= 10.0,
            "robust X-translate ends {robust_end} mm from the start after 10 out-and-back cycles"
        );
        assert!(
            robust_yr < 0.02 * range,
            "robust YR drift {robust_yr}° for operator {seed}"
        );
        assert!(
            robust_xt > 10.0,
            "X-translate must still be commanded: {robust_xt} mm"
        );
    }
}

#[test]
fn paper_mode_drifts_in_y_rotate() {
    let drifted = (1..=10)
        .filter(|seed| {
            let (yr, range, _, _) = run(RecognizerKind::Paper, *seed);
            yr > 0.2 * range
        })
        .count();
    assert!(
        drifted >= 5,
        "paper mode drifted past 20 % of range for only {drifted} of 10 operators"
    );
}
