#![allow(clippy::unwrap_used, clippy::expect_used)]
//! Every one of the 43 gestures, performed through the gamepad mapping, is recognized by
//! HandyMan and accepted by the master state machine.

use handyman::recognizer::{CycleReport, HandymanConfig, Pipeline};
use inputs::gamepad::{Buttons, GamepadMapper, PadState};
use tasklib::gesture::{
    Direction, Dof, FingerMode, Formation, Gesture, GraspKind, Manipulation, Trigger,
};
use tasklib::state::MasterState;

const DT: f64 = 0.01;

struct Run {
    mapper: GamepadMapper,
    pipeline: Pipeline,
    reports: Vec<CycleReport>,
}

impl Run {
    fn new() -> Self {
        Self {
            mapper: GamepadMapper::default(),
            pipeline: Pipeline::new(HandymanConfig::default(), MasterState::Standby).unwrap(),
            reports: Vec::new(),
        }
    }

    /// Holds `pad` for `secs`; returns the reports of that stretch.
    fn hold(&mut self, pad: PadState, secs: f64) -> Vec<CycleReport> {
        let start = self.reports.len();
        for _ in 0..(secs / DT).round() as usize {
            let s = self.mapper.step(&pad, DT);
            self.pipeline.push(&s, &mut self.reports).unwrap();
        }
        self.reports[start..].to_vec()
    }

    /// Taps a button (one sample pressed), then waits `secs` with the pad idle.
    fn tap(&mut self, b: Buttons, secs: f64) -> Vec<CycleReport> {
        let mut r = self.hold(
            PadState {
                buttons: b,
                ..PadState::default()
            },
            DT,
        );
        r.extend(self.hold(PadState::default(), secs));
        r
    }

    fn state(&self) -> MasterState {
        self.pipeline.master().state()
    }
}

fn recognized(reports: &[CycleReport]) -> Vec<Gesture> {
    let mut out: Vec<Gesture> = Vec::new();
    for r in reports {
        if let Some(g) = r.output.gesture
            && r.rejection.is_none()
            && out.last() != Some(&g)
        {
            out.push(g);
        }
    }
    out
}

fn button(f: impl FnOnce(&mut Buttons)) -> Buttons {
    let mut b = Buttons::default();
    f(&mut b);
    b
}

/// The pad deflection that performs `m` (full deflection of its control).
fn deflect(m: Manipulation) -> PadState {
    let s = m.dir.sign();
    let mut p = PadState::default();
    match m.dof {
        d if d == Dof::XR => p.right_y = s,
        d if d == Dof::XT => p.right_x = s,
        d if d == Dof::YR => {
            p.buttons.dpad_right = s > 0.0;
            p.buttons.dpad_left = s < 0.0;
        }
        d if d == Dof::YT => p.left_x = s,
        d if d == Dof::ZR => {
            if s > 0.0 {
                p.right_trigger = 1.0;
            } else {
                p.left_trigger = 1.0;
            }
        }
        _ => p.left_y = s,
    }
    p
}

/// From standby: formation (if any) and grasp for `mode`; asserts each is recognized.
fn grasp(run: &mut Run, mode: FingerMode) {
    let formation = match mode {
        FingerMode::Two => Some((Formation::Two, button(|b| b.north = true))),
        FingerMode::Three => Some((Formation::Three, button(|b| b.west = true))),
        FingerMode::Five => None,
    };
    if let Some((f, b)) = formation {
        let r = run.tap(b, 1.0);
        assert!(
            recognized(&r).contains(&Gesture::Formation(f)),
            "{f:?}: {:?}",
            recognized(&r)
        );
    }
    let r = run.tap(button(|b| b.south = true), 1.0);
    let g = Gesture::Grasp(mode.grasp());
    assert!(recognized(&r).contains(&g), "{g}: {:?}", recognized(&r));
    assert_eq!(run.state(), MasterState::Grasp(mode));
}

#[test]
fn every_manipulation_is_recognized_through_the_mapping() {
    let mut failures = Vec::new();
    for mode in FingerMode::ALL {
        for m in Manipulation::ALL.into_iter().filter(|m| mode.allows(m.dof)) {
            let mut run = Run::new();
            run.hold(PadState::default(), 0.3);
            grasp(&mut run, mode);
            let mut r = run.hold(deflect(m), 0.6);
            r.extend(run.hold(PadState::default(), 0.3));
            let want = Gesture::Manipulate { mode, manip: m };
            let got = recognized(&r);
            let last = r.last().unwrap().output.dx[m.dof.index()];
            if got != vec![want] || last * m.dir.sign() < 5.0 {
                failures.push(format!("{want}: recognized {got:?}, Δx {last:.1}"));
            }
            // Release with standby.
            let r = run.tap(button(|b| b.east = true), 1.0);
            assert!(
                recognized(&r).contains(&Gesture::Standby),
                "{want}: no standby"
            );
            assert_eq!(run.state(), MasterState::Standby);
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn statics_and_the_pistol_trigger() {
    let mut run = Run::new();
    run.hold(PadState::default(), 0.3);
    // FORM2 ⇄ FORM3, then standby.
    let r = run.tap(button(|b| b.north = true), 1.0);
    assert_eq!(recognized(&r), vec![Gesture::Formation(Formation::Two)]);
    let r = run.tap(button(|b| b.west = true), 1.0);
    assert_eq!(recognized(&r), vec![Gesture::Formation(Formation::Three)]);
    let r = run.tap(button(|b| b.east = true), 1.0);
    assert_eq!(recognized(&r), vec![Gesture::Standby]);
    // Pistol grip, squeeze, release, standby.
    let r = run.tap(button(|b| b.left_shoulder = true), 1.0);
    assert_eq!(recognized(&r), vec![Gesture::Grasp(GraspKind::Pistol)]);
    let pull = PadState {
        right_trigger: 1.0,
        ..PadState::default()
    };
    let r = run.hold(pull, 0.6);
    assert_eq!(recognized(&r), vec![Gesture::Trigger(Trigger::Squeeze)]);
    let r = run.hold(PadState::default(), 0.6);
    assert_eq!(recognized(&r), vec![Gesture::Trigger(Trigger::Release)]);
    let r = run.tap(button(|b| b.east = true), 1.0);
    assert_eq!(recognized(&r), vec![Gesture::Standby]);
    // 5-finger grasp straight from standby.
    grasp(&mut run, FingerMode::Five);
}

#[test]
fn all_43_gestures_are_reachable() {
    // The union of what the two tests above perform.
    let mut covered = vec![
        Gesture::Standby,
        Gesture::Formation(Formation::Two),
        Gesture::Formation(Formation::Three),
        Gesture::Trigger(Trigger::Squeeze),
        Gesture::Trigger(Trigger::Release),
    ];
    covered.extend(GraspKind::ALL.map(Gesture::Grasp));
    for mode in FingerMode::ALL {
        for m in Manipulation::ALL.into_iter().filter(|m| mode.allows(m.dof)) {
            covered.push(Gesture::Manipulate { mode, manip: m });
        }
    }
    covered.sort();
    covered.dedup();
    assert_eq!(covered.len(), Gesture::COUNT);
    assert!(Gesture::ALL.iter().all(|g| covered.contains(g)));
}

#[test]
fn z_rotate_does_nothing_with_two_fingers() {
    let mut run = Run::new();
    run.hold(PadState::default(), 0.3);
    grasp(&mut run, FingerMode::Two);
    let r = run.hold(
        deflect(Manipulation {
            dof: Dof::ZR,
            dir: Direction::Positive,
        }),
        0.6,
    );
    assert_eq!(recognized(&r), vec![]);
    assert_eq!(run.state(), MasterState::Grasp(FingerMode::Two));
}
