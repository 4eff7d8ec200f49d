#![allow(clippy::unwrap_used, clippy::expect_used)]
//! The trainer window says where the slave stands in words (#12 item 8: no "sync InSync"),
//! driven headless with egui_kittest as the window draws it.

use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use taskman::trainer::{Trainer, TrainerConfig};
use taskman::ui::TrainerApp;

#[test]
fn the_slave_status_is_a_phrase_not_a_rust_value() {
    let mut app = TrainerApp::new(Trainer::new(TrainerConfig::default()).unwrap(), false);
    for _ in 0..100 {
        app.logic_step(0.05);
    }
    let mut h = Harness::builder()
        .with_size(egui::vec2(1280.0, 720.0))
        .build_ui_state(|ui, app: &mut TrainerApp| app.show(ui), app);
    h.run_steps(3);
    h.get_by_label("Slave:");
    h.get_by_label("in sync");
    for debug in ["InSync", "OutOfSync", "NoSlave", "Lost {"] {
        assert!(
            h.query_by_label_contains(debug).is_none(),
            "`{debug}` is shown"
        );
    }
}
