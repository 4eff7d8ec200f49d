#![allow(clippy::unwrap_used, clippy::expect_used)]
//! The training flow in the trainer window, driven headless with egui_kittest: pick the
//! synthetic input, start a lesson, let the synthetic operator complete an attempt, see the
//! score — and the history after a restart. Also: Esc sends the master to standby, and a
//! glove that stops sending does too, with the reason on screen.

use std::path::Path;
use std::time::Duration;

use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use tasklib::state::MasterState;
use taskman::trainer::{LiveInput, Trainer, TrainerConfig};
use taskman::ui::{Mode, TrainerApp, UiCommand};

fn app(history: &Path) -> TrainerApp {
    TrainerApp::new(Trainer::new(TrainerConfig::default()).unwrap(), false)
        .with_history(history.to_path_buf())
        .with_mode(Mode::Training)
}

fn harness(app: TrainerApp) -> Harness<'static, TrainerApp> {
    Harness::builder()
        .with_size(egui::vec2(1280.0, 900.0))
        .build_ui_state(|ui, app: &mut TrainerApp| app.show(ui), app)
}

/// Logic steps of 50 ms until `done` or `seconds` of simulated time.
fn run_until(
    h: &mut Harness<'static, TrainerApp>,
    seconds: f64,
    done: impl Fn(&TrainerApp) -> bool,
) {
    let n = (seconds / 0.05) as usize;
    for _ in 0..n {
        h.state_mut().logic_step(0.05);
        if done(h.state()) {
            break;
        }
    }
    h.run_steps(2);
}

#[test]
fn a_lesson_attempt_is_scored_and_the_history_survives_a_restart() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("history.sqlite");
    let mut h = harness(app(&db));
    h.run_steps(2);
    h.get_by_label_contains("Keys: Space run/pause");
    h.get_by_label("Synthetic").click();
    h.run_steps(1);
    h.state_mut().logic_step(0.05);
    h.run_steps(2);
    assert!(matches!(
        h.state().trainer().input(),
        Some(LiveInput::Synthetic(_))
    ));
    h.get_by_label_contains("Synthetic operator:");
    // The first lesson (standby) for the default operator.
    h.get_by_label("Start lesson").click();
    h.run_steps(1);
    run_until(&mut h, 1.0, |a| {
        a.trainer().training().is_some_and(|t| !t.plan().is_empty())
    });
    h.get_by_label_contains("prompt 1/1:");
    h.get_by_label_contains("Fully open hand");
    h.get_by_label_contains("Perform: FORM3 > STANDBY");
    run_until(&mut h, 20.0, |a| {
        a.trainer().training().is_some_and(|t| t.last().is_some())
    });
    let score = {
        let t = h.state().trainer().training().unwrap();
        let a = t.last().unwrap();
        assert!(a.recognized, "{a:?}");
        a.score
    };
    assert!(score > 70.0, "{score}");
    h.get_by_label_contains("Attempt STANDBY:");
    // The attempt's metrics, measured by the simulation (drops and force known).
    h.get_by_label_contains("drops 0 · peak force");
    h.get_by_label_contains("Lesson score:");
    // The lesson's metrics against the built-in hand's pass marks, summed up, then opened.
    h.get_by_label_contains("Lesson metrics: ").click();
    h.run_steps(2);
    h.get_by_label("pass mark");
    h.get_by_label("completion time (s)");
    assert!(
        h.query_all_by_label_contains("(pass)").count() >= 2,
        "score and more pass"
    );
    h.get_by_label_contains("Lesson metrics: ").click();
    h.run_steps(2);
    h.get_by_label_contains("Lesson complete");
    h.get_by_label_contains("Progress of trainee: 1 sessions");
    let csv = dir.path().join("out.csv");
    h.state_mut().training_ui_mut().export_path = csv.display().to_string();
    h.get_by_label("Export CSV").click();
    h.run_steps(1);
    h.state_mut().logic_step(0.05);
    h.run_steps(1);
    let text = std::fs::read_to_string(&csv).unwrap();
    assert_eq!(text.lines().count(), 2, "{text}");
    assert!(text.lines().nth(1).unwrap().starts_with("trainee,"));
    assert!(
        text.lines()
            .next()
            .unwrap()
            .ends_with("excessive_force_s,smoothness")
    );
    drop(h);

    // A restart: a new window on the same history.
    let mut h = harness(app(&db));
    h.state_mut()
        .send(UiCommand::SelectOperator("trainee".into()));
    h.state_mut().logic_step(0.05);
    h.run_steps(2);
    let p = &h.state().history().progress;
    assert_eq!(p.len(), 1);
    assert!((p[0].score.unwrap() - f64::from(score)).abs() < 1e-3);
    assert!(p[0].metrics.completion_s.is_some() && p[0].metrics.drops == Some(0));
    h.get_by_label_contains("Progress of trainee: 1 sessions");
    h.get_by_label("showing");
}

#[test]
fn escape_sends_the_master_to_standby() {
    let dir = tempfile::tempdir().unwrap();
    let mut h = harness(app(&dir.path().join("h.sqlite")));
    h.state_mut().send(UiCommand::UseSynthetic(2));
    h.state_mut()
        .send(UiCommand::Perform("GRASP5".parse().unwrap()));
    run_until(&mut h, 10.0, |a| {
        matches!(a.trainer().master_state(), MasterState::Grasp(_))
    });
    assert!(matches!(
        h.state().trainer().master_state(),
        MasterState::Grasp(_)
    ));
    h.key_press(egui::Key::Escape);
    h.run_steps(1);
    h.state_mut().logic_step(0.01);
    assert_eq!(h.state().trainer().master_state(), MasterState::Standby);
}

#[test]
fn a_glove_that_stops_sending_makes_the_master_hold_and_the_ui_says_why() {
    use handyman::glove::calibration::Calibration;
    use inputs::emulator::synthetic_session;
    use inputs::{CyberGlove, CyberGloveConfig, EmulatorConfig, GloveEmulator, GloveMode};

    let dir = tempfile::tempdir().unwrap();
    let link = dir.path().join("glove");
    let mut emu = GloveEmulator::start(EmulatorConfig::new(
        &link,
        synthetic_session(4, 100.0, &Calibration::nominal_raw()).unwrap(),
    ))
    .unwrap();
    let mut cfg = CyberGloveConfig::new(&link);
    cfg.mode = GloveMode::Stream;
    cfg.period_s = 0.01;
    cfg.silence_timeout = Duration::from_secs(2);
    cfg.reply_timeout = Duration::from_secs(2);
    let glove = CyberGlove::open(cfg).unwrap();
    let mut h = harness(app(&dir.path().join("h.sqlite")));
    h.state_mut()
        .trainer_mut()
        .set_input(Some(LiveInput::CyberGlove(Box::new(glove))))
        .unwrap();
    // Real time passes with the device's: 20 ms logic steps.
    let real =
        |h: &mut Harness<'static, TrainerApp>, secs: f64, stop: &dyn Fn(&TrainerApp) -> bool| {
            for _ in 0..(secs / 0.02) as usize {
                std::thread::sleep(Duration::from_millis(20));
                h.state_mut().logic_step(0.02);
                if stop(h.state()) {
                    break;
                }
            }
        };
    real(&mut h, 10.0, &|a| a.trainer().cycles() > 10);
    assert!(h.state().trainer().cycles() > 10, "the glove streams");
    assert!(
        h.state().trainer().input_loss().is_none(),
        "{:?}",
        h.state().trainer().input_loss()
    );
    emu.set_muted(true).unwrap();
    real(&mut h, 10.0, &|a| a.trainer().input_loss().is_some());
    let why = h.state().trainer().input_loss().unwrap().reason.clone();
    assert!(
        why.contains("stopped sending") || why.contains("disconnected"),
        "{why}"
    );
    // The glove streamed a still hand: the master was in standby and stays there (a lost
    // glove changes nothing but a manipulation, which it stops).
    assert_eq!(h.state().trainer().master_state(), MasterState::Standby);
    h.run_steps(2);
    h.get_by_label_contains("Input lost at t =");
    h.get_by_label_contains("the master holds");
}

#[test]
fn the_first_lesson_from_a_replayed_file() {
    use handyman::operator::SyntheticOperator;

    let dir = tempfile::tempdir().unwrap();
    // A recording of someone forming FORM3 and opening to standby.
    let mut op = SyntheticOperator::new(6);
    let (script, _) = op.gesture_script("STANDBY".parse().unwrap(), 1).unwrap();
    let trace = op.render(&script, 100.0).unwrap();
    let file = dir.path().join("standby.csv");
    handyman::glove::csv::write_csv(&file, &trace.samples, trace.labels.as_deref()).unwrap();

    let mut h = harness(app(&dir.path().join("h.sqlite")));
    // The demo session ran for a while: the file has its own clock.
    run_until(&mut h, 10.0, |_| false);
    h.state_mut().send(UiCommand::OpenReplay(file));
    h.state_mut().send(UiCommand::StartLesson {
        lesson: "standby".into(),
        operator: "replayer".into(),
        demonstrate: false,
    });
    run_until(&mut h, 20.0, |a| {
        a.trainer().training().is_some_and(|t| t.last().is_some())
    });
    assert!(matches!(
        h.state().trainer().input(),
        Some(LiveInput::Replay(_))
    ));
    h.get_by_label("Pause replay");
    let a = h
        .state()
        .trainer()
        .training()
        .unwrap()
        .last()
        .unwrap()
        .clone();
    assert!(a.recognized, "{a:?}");
    h.get_by_label_contains("Attempt STANDBY:");
    assert_eq!(h.state().history().progress.len(), 1);
}

#[test]
fn a_lesson_started_on_the_demo_session_switches_to_the_synthetic_operator() {
    let dir = tempfile::tempdir().unwrap();
    let mut h = harness(app(&dir.path().join("h.sqlite")));
    run_until(&mut h, 2.0, |_| false);
    assert!(
        h.state().trainer().input().is_none(),
        "the demo session plays"
    );
    h.get_by_label("Start lesson").click();
    h.run_steps(1);
    run_until(&mut h, 20.0, |a| {
        a.trainer().training().is_some_and(|t| t.last().is_some())
    });
    assert!(matches!(
        h.state().trainer().input(),
        Some(LiveInput::Synthetic(_))
    ));
    assert!(
        h.state()
            .trainer()
            .training()
            .unwrap()
            .last()
            .unwrap()
            .recognized
    );
    assert_eq!(h.state().history().progress[0].source, "synthetic");
}

/// A paced source of given samples (any values, NaN included), on the caller's clock.
struct Scripted {
    samples: Vec<handyman::GloveSample>,
    next: usize,
    clock: f64,
}

impl handyman::glove::source::GloveSource for Scripted {
    fn describe(&self) -> String {
        "scripted glove".into()
    }

    fn poll(&mut self) -> handyman::Result<handyman::glove::source::SourcePoll> {
        use handyman::glove::source::SourcePoll;
        Ok(match self.samples.get(self.next) {
            Some(s) if s.t <= self.clock => {
                self.next += 1;
                SourcePoll::Sample(*s)
            }
            Some(_) => SourcePoll::Pending,
            None => SourcePoll::Finished,
        })
    }

    fn advance(&mut self, dt: f64) {
        self.clock += dt;
    }
}

/// A 5-finger grasp held, then `bad` applied to every sample after `at` seconds.
fn grasp_then(bad: impl Fn(usize, &mut handyman::GloveSample), at: f64) -> LiveInput {
    let mut op = handyman::operator::SyntheticOperator::new(8);
    let (script, _) = op.gesture_script("GRASP5".parse().unwrap(), 1).unwrap();
    let trace = op.render(&script, 100.0).unwrap();
    let mut samples = trace.samples;
    // Keep the grasp: cut before the return to standby, then hold the last pose.
    let labels = trace.labels.unwrap();
    let end = labels.iter().rposition(|l| l == "GRASP5").unwrap();
    samples.truncate(end + 1);
    let last = *samples.last().unwrap();
    for k in 1..300 {
        let mut s = last;
        s.t += f64::from(k) * 0.01;
        samples.push(s);
    }
    for (k, s) in samples.iter_mut().enumerate() {
        if s.t > at {
            bad(k, s);
        }
    }
    LiveInput::Other(Box::new(Scripted {
        samples,
        next: 0,
        clock: 0.0,
    }))
}

fn lost_after(input: LiveInput, at: f64) -> Harness<'static, TrainerApp> {
    let dir = tempfile::tempdir().unwrap();
    let mut h = harness(app(&dir.path().join("h.sqlite")));
    h.state_mut().trainer_mut().set_input(Some(input)).unwrap();
    let steps = (at / 0.02) as usize;
    for _ in 0..steps {
        h.state_mut().logic_step(0.02);
    }
    assert_eq!(
        h.state().trainer().master_state(),
        MasterState::Grasp(tasklib::FingerMode::Five),
        "grasped before the glove goes bad"
    );
    assert!(h.state().trainer().input_loss().is_none());
    for _ in 0..50 {
        h.state_mut().logic_step(0.02);
    }
    h.run_steps(2);
    h
}

#[test]
fn nan_from_the_glove_makes_the_master_hold_and_the_ui_says_why() {
    let at = 2.6;
    let h = lost_after(grasp_then(|_, s| s.values[4] = f32::NAN, at), at);
    // A lost glove releases nothing: the grasp holds until the operator releases it.
    assert_eq!(
        h.state().trainer().master_state(),
        MasterState::Grasp(tasklib::FingerMode::Five)
    );
    let why = &h.state().trainer().input_loss().unwrap().reason;
    assert!(why.contains("NaN on sensor 4"), "{why}");
    h.get_by_label_contains("NaN on sensor 4");
}

#[test]
fn spikes_from_the_glove_make_the_master_hold() {
    let at = 2.6;
    let spiky = |k: usize, s: &mut handyman::GloveSample| {
        if k.is_multiple_of(3) {
            s.values[7] += 0.9;
        }
    };
    let h = lost_after(grasp_then(spiky, at), at);
    assert_eq!(
        h.state().trainer().master_state(),
        MasterState::Grasp(tasklib::FingerMode::Five)
    );
    let why = &h.state().trainer().input_loss().unwrap().reason;
    assert!(why.contains("spikes"), "{why}");
    h.get_by_label_contains("the master holds");
}

#[test]
fn a_still_hand_without_the_synthetic_operator_raises_no_alarm_and_scores_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let mut h = harness(app(&dir.path().join("h.sqlite")));
    h.run_steps(2);
    // The trainee performs, not the synthetic operator: it holds the hand still.
    h.get_by_label_contains("synthetic operator performs each prompt")
        .click();
    h.run_steps(1);
    assert!(!h.state_mut().training_ui_mut().demonstrate);
    h.get_by_label("Start lesson").click();
    h.run_steps(1);
    run_until(&mut h, 30.0, |a| {
        a.trainer().training().is_some_and(|t| t.last().is_some())
    });
    let trainer = h.state().trainer();
    let a = trainer.training().unwrap().last().unwrap().clone();
    println!("{a:?}\nloss: {:?}", trainer.input_loss());
    assert!(
        trainer.input_loss().is_none(),
        "a still hand is no lost glove: {:?}",
        trainer.input_loss()
    );
    assert!(!a.recognized, "{a:?}");
    assert_eq!(
        a.score, 0.0,
        "an attempt that was not recognized earns nothing"
    );
    assert!(
        !a.feedback.iter().any(|f| f.contains("not steady")),
        "a still hand is steady: {:?}",
        a.feedback
    );
    h.run_steps(2);
    h.get_by_label_contains(&format!("Attempt {}: 0 / 100", a.target.code()));
}

#[test]
fn the_synthetic_operators_lone_glove_glitches_are_no_lost_glove() {
    // Operator 6's glove sends three one-sample spikes within 0.4 s at t ≈ 49.4–49.7 s while
    // its hand holds still: a recognizer matter (it filters them), not a lost glove.
    let dir = tempfile::tempdir().unwrap();
    let mut h = harness(app(&dir.path().join("h.sqlite")));
    h.state_mut().send(UiCommand::UseSynthetic(6));
    h.state_mut().send(UiCommand::StartLesson {
        lesson: "manip3".into(),
        operator: "still".into(),
        demonstrate: false,
    });
    run_until(&mut h, 60.0, |a| a.trainer().input_loss().is_some());
    assert!(h.state().trainer().time() > 55.0);
    assert!(
        h.state().trainer().input_loss().is_none(),
        "{:?}",
        h.state().trainer().input_loss()
    );
}
