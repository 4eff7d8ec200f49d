#![allow(clippy::unwrap_used, clippy::expect_used)]
//! Training mode end to end, headless: whole lessons performed by seeded synthetic operators
//! (the live gesture picker) through HandyMan and the master, scored attempt by attempt. A
//! good operator scores high; a noisy one (a noisier `OperatorProfile`) lower.

use handyman::glove::source::{GloveSource, SourcePoll};
use handyman::operator::live::LiveOperator;
use handyman::operator::{OperatorProfile, SyntheticOperator};
use handyman::recognizer::{HandymanConfig, Pipeline};
use handyman::training::{AttemptConfig, LessonRun, lessons, overall_score};
use tasklib::state::MasterState;

/// Runs `lesson` with `op`: for each prompt the operator is asked to perform the target (it
/// plans its own prerequisites), time advances in 20 ms steps, every recognition cycle goes to
/// the lesson run until it scores the attempt.
fn run_lesson(id: &str, op: SyntheticOperator) -> LessonRun {
    let lesson = lessons::by_id(id).unwrap();
    let mut live = LiveOperator::with_operator(op, 100.0).unwrap();
    let mut pipe = Pipeline::new(HandymanConfig::default(), MasterState::Standby).unwrap();
    let mut run = LessonRun::new(lesson, AttemptConfig::default());
    let mut reports = Vec::new();
    let mut steps = 0;
    while !run.is_finished() {
        let target = run.prompt().unwrap().target;
        run.begin(live.clock(), pipe.master().state()).unwrap();
        live.perform(target).unwrap();
        'attempt: loop {
            steps += 1;
            assert!(steps < 100_000, "lesson {id} never finished");
            live.advance(0.02);
            while let SourcePoll::Sample(s) = live.poll().unwrap() {
                reports.clear();
                pipe.push(&s, &mut reports).unwrap();
                for r in &reports {
                    if run.observe(r).is_some() {
                        break 'attempt;
                    }
                }
            }
        }
    }
    run
}

fn print(run: &LessonRun, who: &str) {
    println!(
        "{who}: lesson {} score {:.1}",
        run.lesson().id,
        run.score().unwrap_or(0.0)
    );
    for a in run.results() {
        println!(
            "  {:8} {:5.1}  t={:?} false={} drift={:.1} steady={:.2}  {}",
            a.target.code(),
            a.score,
            a.time_to_recognition_s.map(|t| (t * 100.0).round() / 100.0),
            a.false_detections,
            a.drift,
            a.steadiness,
            a.feedback.join(" | ")
        );
    }
}

#[test]
fn a_good_operator_scores_high_and_a_noisy_one_lower() {
    for seed in [3, 11] {
        let good = run_lesson("manip3", SyntheticOperator::new(seed));
        let noisy = run_lesson(
            "manip3",
            SyntheticOperator::with_profile(OperatorProfile::noisy(seed), seed),
        );
        print(&good, "good");
        print(&noisy, "noisy");
        assert_eq!(good.results().len(), 12);
        assert_eq!(noisy.results().len(), 12);
        let (g, n) = (good.score().unwrap(), noisy.score().unwrap());
        assert!(g >= 80.0, "seed {seed}: good operator {g:.1}");
        assert!(g - n >= 10.0, "seed {seed}: good {g:.1} vs noisy {n:.1}");
        let recognized = good.results().iter().filter(|a| a.recognized).count();
        assert!(
            recognized >= 11,
            "seed {seed}: good operator recognized {recognized}/12"
        );
        assert!(good.results().iter().all(|a| !a.feedback.is_empty()));
    }
}

#[test]
fn every_lesson_runs_to_the_end_with_a_good_operator() {
    let mut all = Vec::new();
    for lesson in lessons::all() {
        let run = run_lesson(lesson.id, SyntheticOperator::new(5));
        print(&run, "good");
        assert_eq!(run.results().len(), lesson.prompts.len());
        assert!(
            run.score().unwrap() >= 70.0,
            "lesson {}: {:.1}",
            lesson.id,
            run.score().unwrap()
        );
        all.push(run);
    }
    let results: Vec<&[_]> = all.iter().map(LessonRun::results).collect();
    let overall = overall_score(&results).unwrap();
    println!("overall {overall:.1}");
    assert!(overall >= 80.0, "{overall}");
}
