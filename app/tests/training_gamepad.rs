#![allow(clippy::unwrap_used, clippy::expect_used)]
//! The first lessons completed through the gamepad mapping (no device: the pure mapper feeds
//! HandyMan and the master), scored like any other input.

use handyman::recognizer::{CycleReport, HandymanConfig, Pipeline};
use handyman::training::{AttemptConfig, AttemptScore, LessonRun, lessons};
use inputs::gamepad::{Buttons, GamepadMapper, PadState};
use tasklib::state::MasterState;

const DT: f64 = 0.01;

struct Pad {
    mapper: GamepadMapper,
    pipeline: Pipeline,
    run: LessonRun,
    scored: Vec<AttemptScore>,
    t: f64,
}

impl Pad {
    fn new(lesson: &str) -> Self {
        Self {
            mapper: GamepadMapper::default(),
            pipeline: Pipeline::new(HandymanConfig::default(), MasterState::Standby).unwrap(),
            run: LessonRun::new(lessons::by_id(lesson).unwrap(), AttemptConfig::default()),
            scored: Vec::new(),
            t: 0.0,
        }
    }

    fn hold(&mut self, pad: PadState, secs: f64) {
        let mut reports: Vec<CycleReport> = Vec::new();
        for _ in 0..(secs / DT).round() as usize {
            let s = self.mapper.step(&pad, DT);
            self.t = s.t;
            reports.clear();
            self.pipeline.push(&s, &mut reports).unwrap();
            for r in &reports {
                if let Some(a) = self.run.observe(r) {
                    self.scored.push(a);
                }
            }
        }
    }

    fn tap(&mut self, f: impl FnOnce(&mut Buttons)) {
        let mut b = Buttons::default();
        f(&mut b);
        self.hold(
            PadState {
                buttons: b,
                ..PadState::default()
            },
            DT,
        );
        self.hold(PadState::default(), 2.0);
    }

    fn begin(&mut self) -> Vec<String> {
        let state = self.pipeline.master().state();
        let plan = self.run.begin(self.t, state).unwrap();
        plan.iter().map(|g| g.code()).collect()
    }
}

#[test]
fn the_standby_and_formation_lessons_through_the_gamepad() {
    let mut p = Pad::new("standby");
    p.hold(PadState::default(), 0.3);
    assert_eq!(p.begin(), ["FORM3", "STANDBY"]);
    p.tap(|b| b.west = true); // FORM3
    p.tap(|b| b.east = true); // STANDBY
    assert!(p.run.is_finished(), "{:?}", p.scored);
    let a = &p.scored[0];
    assert!(a.recognized && a.false_detections == 0, "{a:?}");
    assert!(p.run.score().unwrap() > 80.0, "{:?}", p.run.score());

    let mut p = Pad::new("formations");
    p.hold(PadState::default(), 0.3);
    assert_eq!(p.begin(), ["FORM2"]);
    p.tap(|b| b.north = true);
    assert_eq!(p.begin(), ["FORM3"], "FORM2 → FORM3 directly");
    p.tap(|b| b.west = true);
    assert!(p.run.is_finished());
    assert!(p.scored.iter().all(|a| a.recognized), "{:?}", p.scored);
    assert!(p.run.score().unwrap() > 80.0);
}
