#![allow(clippy::unwrap_used, clippy::expect_used)]
//! The window's session recording: the Input panel's Record button records the demo session
//! (the file shown while it records), and its Trace file field replays the recording, whose
//! glove channel drives HandyMan again (play/pause). Headless with egui_kittest.

use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use recording::{Reader, Topic};
use taskman::trainer::{LiveInput, Trainer, TrainerConfig};
use taskman::ui::{TrainerApp, UiCommand};

fn harness() -> Harness<'static, TrainerApp> {
    let app = TrainerApp::new(Trainer::new(TrainerConfig::default()).unwrap(), false);
    Harness::builder()
        .with_size(egui::vec2(1280.0, 720.0))
        .build_ui_state(|ui, app: &mut TrainerApp| app.show(ui), app)
}

#[test]
fn the_record_button_records_the_session_and_the_file_replays_in_the_window() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("window.mcap");
    let mut h = harness();
    h.run_steps(2);
    h.get_by_label("Record");
    h.state_mut().send(UiCommand::StartRecording(path.clone()));
    for _ in 0..200 {
        h.state_mut().logic_step(0.05);
    }
    h.run_steps(2);
    h.get_by_label_contains(&format!("Recording to {}", path.display()));
    h.get_by_label("Stop recording").click();
    h.run_steps(2);
    h.state_mut().logic_step(0.05);
    assert!(h.state().trainer().recorder().is_none(), "stopped");
    h.run_steps(1);
    h.get_by_label("Record");

    let r = Reader::open(&path).unwrap();
    assert!(r.damage().is_none(), "{:?}", r.damage());
    // 10 s of the demo at 100 Hz: glove samples, cycles, the local hand's joints and object.
    assert!(r.count(Topic::Glove) > 800, "{}", r.count(Topic::Glove));
    assert!(r.count(Topic::Cycle) > 200);
    assert!(r.count(Topic::JointStates) > 800);
    assert!(r.count(Topic::Wire) > 200);
    assert!(r.count(Topic::ObjectPose) > 800);

    // Replay it: the recording is the input, playing; its cycles reach the master.
    h.state_mut().send(UiCommand::OpenReplay(path));
    h.state_mut().logic_step(0.05);
    assert!(matches!(
        h.state().trainer().input(),
        Some(LiveInput::Recording(_))
    ));
    let before = h.state().trainer().cycles();
    for _ in 0..40 {
        h.state_mut().logic_step(0.05);
    }
    assert!(
        h.state().trainer().cycles() >= before + 40,
        "2 s of replay recognized"
    );
    h.run_steps(2);
    // What the recording holds beside the glove is shown at the replay's position.
    h.get_by_label_contains("Recorded: master");
    h.get_by_label("Pause replay").click();
    h.run_steps(1);
    h.state_mut().logic_step(0.05);
    let paused = h.state().trainer().cycles();
    for _ in 0..20 {
        h.state_mut().logic_step(0.05);
    }
    assert_eq!(
        h.state().trainer().cycles(),
        paused,
        "paused: no samples, no cycles"
    );
}

#[test]
fn a_recorded_lesson_holds_each_prompt_and_each_score_with_its_metrics() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("lesson.mcap");
    let app = TrainerApp::new(Trainer::new(TrainerConfig::default()).unwrap(), false)
        .with_history(dir.path().join("history.sqlite"));
    let mut h = Harness::builder()
        .with_size(egui::vec2(1280.0, 720.0))
        .build_ui_state(|ui, app: &mut TrainerApp| app.show(ui), app);
    h.state_mut().send(UiCommand::StartRecording(path.clone()));
    h.state_mut().logic_step(0.05);
    h.state_mut().send(UiCommand::StartLesson {
        lesson: "standby".into(),
        operator: "trainee".into(),
        demonstrate: true,
    });
    for _ in 0..400 {
        h.state_mut().logic_step(0.05);
        if h.state()
            .trainer()
            .training()
            .is_some_and(|t| t.is_finished())
        {
            break;
        }
    }
    h.state_mut().logic_step(0.05);
    h.state_mut().send(UiCommand::StopRecording);
    h.state_mut().logic_step(0.05);
    let r = Reader::open(&path).unwrap();
    let msgs: Vec<(u64, recording::TrainingMsg)> = r.decode(Topic::Training).unwrap();
    assert!(
        msgs.iter()
            .any(|(_, m)| m.kind == "prompt" && m.gesture == "STANDBY")
    );
    let scores: Vec<_> = msgs.iter().filter(|(_, m)| m.kind == "score").collect();
    assert_eq!(scores.len(), 1, "the lesson's one attempt");
    let m = &scores[0].1;
    let metrics = m.metrics.expect("a score carries its metrics");
    assert!(m.score.is_some_and(|s| s > 50.0), "{m:?}");
    assert!(
        metrics.completion_s.is_some() && metrics.glove_path > 0.0,
        "{metrics:?}"
    );
    assert_eq!(metrics.drops, Some(0), "the simulation measured the object");
    assert!(
        dir.path().join("history.sqlite").exists(),
        "the lesson's history is the test's own"
    );
}
