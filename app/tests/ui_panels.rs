#![allow(clippy::unwrap_used, clippy::expect_used)]
//! The trainer window's panels, driven headless with egui_kittest (no GPU: the viewport shows
//! its placeholder). The simulation advances only through `logic_step`, as in the window.

use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use taskman::trainer::{Trainer, TrainerConfig};
use taskman::ui::TrainerApp;

fn app_after(seconds: f64) -> TrainerApp {
    let mut app = TrainerApp::new(Trainer::new(TrainerConfig::default()).unwrap(), false);
    let n = (seconds / 0.05).round() as usize;
    for _ in 0..n {
        app.logic_step(0.05);
    }
    app
}

fn harness(app: TrainerApp) -> Harness<'static, TrainerApp> {
    Harness::builder()
        .with_size(egui::vec2(1280.0, 720.0))
        .build_ui_state(|ui, app: &mut TrainerApp| app.show(ui), app)
}

#[test]
fn main_panels_show_the_chain() {
    let mut h = harness(app_after(20.0));
    h.run_steps(3);
    for label in [
        "Input",
        "Recognition",
        "Recognized",
        "Δx",
        "Slave:",
        "Link",
        "Payload",
    ] {
        h.get_by_label(label);
    }
    h.get_by_label_contains("Synthetic operator (seed 1)");
    h.get_by_label_contains("Sensor rates a–j");
    h.get_by_label_contains("f_w scores (threshold");
    h.get_by_label_contains("Master  ");
    h.get_by_label_contains("Slave  ");
    h.get_by_label_contains("bytes/s");
    h.get_by_label_contains("dlr_hit_hand adapter:");
    assert!(h.state().trainer().cycles() > 400);
}

#[test]
fn pause_and_step_drive_simulated_time() {
    let mut h = harness(app_after(1.0));
    h.run_steps(2);
    assert!(h.state().is_running());
    h.get_by_label("Pause").click();
    h.run_steps(2);
    assert!(!h.state().is_running());
    let t0 = h.state().trainer().time();
    // Drawing never advances the simulation.
    h.run_steps(5);
    assert_eq!(h.state().trainer().time(), t0);
    h.get_by_label("Step").click();
    h.run_steps(2);
    h.state_mut().logic_step(0.02);
    let t1 = h.state().trainer().time();
    assert!((t1 - t0 - TrainerApp::STEP_S).abs() < 1e-9, "{t0} → {t1}");
    h.get_by_label("Run").click();
    h.run_steps(2);
    assert!(h.state().is_running());
}

#[test]
fn the_hand_panel_opens_a_urdf_and_shows_its_findings() {
    let mut h = harness(app_after(0.5));
    h.get_by_label("Hand").click();
    h.run_steps(2);
    h.get_by_label_contains("dlr_hit_hand: palm palm, 5 fingers");
    h.get_by_label_contains("thumb (thumb):");
    h.get_by_label_contains("declared tasks (");
    // Verifying runs every declared task in the workcell, off the window's thread.
    h.get_by_label("Verify tasks").click();
    h.run_steps(1);
    h.state_mut().wait_for_verification();
    h.run_steps(2);
    h.get_by_label_contains("verified 40 of 40 declared");
    h.get_by_label("3:XTP");
    // A bad path: the error is shown and the hand stays.
    h.state_mut().send(taskman::ui::UiCommand::OpenHand(
        "/nonexistent/hand.urdf".into(),
    ));
    h.state_mut().logic_step(0.02);
    h.run_steps(2);
    h.get_by_label_contains("/nonexistent/hand.urdf");
    assert!(
        h.state()
            .trainer()
            .adapter_status()
            .starts_with("dlr_hit_hand")
    );
    // Any URDF from the corpus gets the generic adapter.
    let Some(dir) = std::env::var_os("TASKMAN_HAND_CORPUS") else {
        println!("skipped the corpus hand: TASKMAN_HAND_CORPUS is not set");
        return;
    };
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("..")
        .join(dir);
    let urdf = dir.join("allegro_hand/allegro_hand_right.urdf");
    h.state_mut().send(taskman::ui::UiCommand::OpenHand(
        urdf.to_string_lossy().into_owned(),
    ));
    for _ in 0..10 {
        h.state_mut().logic_step(0.05);
    }
    h.run_steps(2);
    h.get_by_label_contains("allegro_right: palm");
    h.get_by_label_contains("(thumb)");
    assert!(
        h.state()
            .trainer()
            .adapter_status()
            .starts_with("allegro_right adapter")
    );
}

#[test]
fn the_traces_have_a_legend_and_the_key_hints_are_readable() {
    let mut h = harness(app_after(2.0));
    h.run_steps(2);
    // Every row a–j is named by the joint it measures.
    for name in handyman::training::text::SENSOR_NAMES {
        h.get_by_label(name);
    }
    for letter in ["a", "j"] {
        assert!(h.query_all_by_label(letter).count() >= 1, "{letter}");
    }
    let keys = h.get_by_label_contains("Keys: Space run/pause").rect();
    assert!(keys.height() >= 14.0, "key hints {} px high", keys.height());
}

#[test]
fn the_input_fields_are_wide_and_no_file_is_assumed() {
    let mut h = harness(app_after(0.5));
    h.run_steps(2);
    // The default option string fits its field.
    let field = h
        .query_all_by_value("/dev/ttyUSB0,sensors=18,mode=poll")
        .next()
        .expect("the glove field")
        .rect();
    assert!(
        field.width() >= 250.0,
        "glove field {} px wide",
        field.width()
    );
    // The trace field starts empty: replaying nothing says what to type.
    assert_eq!(h.query_all_by_value("session.csv").count(), 0);
    h.get_by_label("Replay").click();
    h.run_steps(2);
    h.get_by_label_contains("Type the path of a glove trace");
    h.state_mut().logic_step(0.05);
    assert!(h.state().trainer().input().is_none(), "the demo plays on");
}

#[test]
fn the_left_panel_scrolls_in_a_720_px_window() {
    let mut h = harness(app_after(0.5).with_mode(taskman::ui::Mode::Training));
    h.run_steps(2);
    let last = "f_w scores";
    let before = h.get_by_label_contains(last).rect();
    assert!(
        before.bottom() > 720.0,
        "the panel is taller than the window"
    );
    for _ in 0..20 {
        h.get_by_label("Input").scroll_down();
        h.run_steps(1);
    }
    let after = h.get_by_label_contains(last).rect();
    assert!(
        after.bottom() <= 720.0,
        "scrolled into view: {before:?} → {after:?}"
    );
}

#[test]
fn the_training_texts_read_right() {
    let mut h = harness(app_after(0.5).with_mode(taskman::ui::Mode::Training));
    h.run_steps(2);
    // An operator is typed in: the progress line names them, not "choose an operator".
    h.get_by_label_contains("Progress of trainee:");
    assert_eq!(
        h.query_all_by_label_contains("choose an operator").count(),
        0
    );
    assert_eq!(taskman::ui::training_panel::prompts(1), "1 prompt");
    assert_eq!(taskman::ui::training_panel::prompts(5), "5 prompts");
    let lessons = handyman::training::lessons::all();
    let one = lessons.iter().find(|l| l.prompts.len() == 1).unwrap();
    h.get_by_role_and_label(egui::accesskit::Role::ComboBox, "Lesson")
        .click();
    h.run_steps(2);
    h.get_by_label(&format!("{} (1 prompt)", one.title));
}
