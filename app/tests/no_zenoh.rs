#![cfg_attr(feature = "zenoh", allow(missing_docs))]
#![cfg(not(feature = "zenoh"))]
//! A taskman built without the `zenoh` feature (the default): asking for the lab network
//! says so in one sentence, with how to build it, and exits with status 1 — `taskman master
//! --transport zenoh`, `taskman slave --transport zenoh`, `taskman lab`, `taskman bench lab`.
//! (A build with the feature compiles this file to nothing; run it with
//! `cargo test -p taskman --test no_zenoh`, or `--workspace --features taskman/gamepad`.)

use std::process::Command;

#[test]
fn the_lab_network_in_a_build_without_it_is_a_clear_error_and_exit_status_1() {
    let home = tempfile::tempdir().expect("a temporary directory");
    for args in [
        &[
            "master",
            "--transport",
            "zenoh",
            "--cell",
            "c1",
            "--insecure",
        ][..],
        &[
            "master",
            "--transport",
            "zenoh",
            "--input",
            "synthetic:3",
            "--script",
            "FORM3,STANDBY",
            "--insecure",
        ],
        &["slave", "--transport", "zenoh", "--insecure"],
        &["lab", "--duration", "1"],
        &["bench", "lab", "--cells", "1"],
    ] {
        let out = Command::new(env!("CARGO_BIN_EXE_taskman"))
            .args(args)
            .env("XDG_CONFIG_HOME", home.path())
            .output()
            .expect("run taskman");
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{args:?}: {err}");
        assert!(
            err.contains(
                "taskman: error: this taskman was built without the `zenoh` feature, so it has \
                 no lab network: build it with `cargo build --release -p taskman --features \
                 zenoh` (or use --transport udp)"
            ),
            "{args:?}: {err}"
        );
        assert!(!err.contains('{'), "a sentence, not a debug dump: {err}");
    }
}

/// The window's Output panel in such a build: Zenoh shown, disabled, saying the build lacks
/// it; a cell asked for anyway (a script) is refused with the same sentence.
#[test]
fn the_output_panel_without_the_feature_says_the_build_lacks_zenoh() {
    use egui_kittest::kittest::Queryable;
    use taskman::trainer::{Trainer, TrainerConfig};
    use taskman::ui::{TrainerApp, UiCommand};

    let tr = Trainer::new(TrainerConfig::default()).expect("a trainer");
    let mut h = egui_kittest::Harness::builder()
        .with_size(egui::vec2(1600.0, 1600.0))
        .build_ui_state(
            |ui, app: &mut TrainerApp| app.show(ui),
            TrainerApp::new(tr, false),
        );
    h.run_steps(2);
    h.get_by_label_contains("Zenoh: this build lacks the `zenoh` feature.");
    h.state_mut()
        .send(UiCommand::ConnectCell(taskman::carrier::CellTarget {
            lab: "lab1".into(),
            connect: vec!["tcp/127.0.0.1:7447".into()],
            cell: "c1".into(),
            operator: "ann".into(),
            take_over: false,
        }));
    h.state_mut().logic_step(0.02);
    h.run_steps(2);
    assert!(h.state().trainer().remote().is_none());
    let err = h.state().output_ui().error.clone().unwrap_or_default();
    assert!(
        err.starts_with("this taskman was built without the `zenoh` feature"),
        "{err}"
    );
    h.get_by_label_contains("so it has no lab network");
}
