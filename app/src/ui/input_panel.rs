//! The input panel: the source selector (demo session, synthetic operator with its gesture
//! picker, file replay, CyberGlove serial, gamepad), each source's controls and status, and
//! why the master holds when the glove was lost. Only queues commands.

use handyman::glove::source::Connection;
use tasklib::Gesture;

use crate::trainer::{LiveInput, Trainer};
use crate::ui::commands::UiCommand;
use crate::ui::panels;

/// The panel's own fields (what the user typed).
#[derive(Debug, Clone)]
pub struct InputUi {
    /// The gesture picker's text ("3:XTP").
    pub gesture: String,
    /// The replay file path.
    pub replay_path: String,
    /// The CyberGlove option string.
    pub glove_spec: String,
    /// The file the Record button records to.
    pub record_path: String,
    /// Synthetic operator seed.
    pub seed: u64,
    /// The last error, shown until the next command.
    pub error: Option<String>,
}

impl Default for InputUi {
    fn default() -> Self {
        Self {
            gesture: "3:XTP".into(),
            replay_path: String::new(),
            glove_spec: "/dev/ttyUSB0,sensors=18,mode=poll".into(),
            record_path: "session.mcap".into(),
            seed: 1,
            error: None,
        }
    }
}

/// A labelled text field as wide as the panel allows (the whole path or option string
/// stays visible), `hint` shown while it is empty, and a button after it; whether the button
/// was clicked.
fn field_row(ui: &mut egui::Ui, label: &str, text: &mut String, hint: &str, button: &str) -> bool {
    ui.horizontal(|ui| {
        let l = ui.label(label);
        // Room for the button after the field.
        let width = (ui.available_width() - 80.0).max(120.0);
        ui.add(
            egui::TextEdit::singleline(text)
                .desired_width(width)
                .hint_text(hint),
        )
        .labelled_by(l.id)
        .on_hover_text(hint);
        ui.button(button).clicked()
    })
    .inner
}

/// Replays the file in the Trace-file field, or says to fill it in.
fn open_replay(st: &mut InputUi, cmds: &mut Vec<UiCommand>) {
    let path = st.replay_path.trim();
    if path.is_empty() {
        st.error = Some(
            "Type the path of a glove trace or a session recording (.mcap) in the Trace \
             file field first (`taskman synth --session --out session.csv` makes one)."
                .into(),
        );
    } else {
        cmds.push(UiCommand::OpenReplay(path.into()));
    }
}

/// The session recording: the file, Record / Stop recording, and what was written.
fn record_row(ui: &mut egui::Ui, tr: &Trainer, st: &mut InputUi, cmds: &mut Vec<UiCommand>) {
    match tr.recorder() {
        Some(r) => {
            ui.horizontal(|ui| {
                let (messages, bytes) = r.written();
                ui.label(format!(
                    "Recording to {}: {messages} messages, {}",
                    r.path().display(),
                    tasklib::file::human_bytes(bytes)
                ));
                if ui.button("Stop recording").clicked() {
                    cmds.push(UiCommand::StopRecording);
                }
            });
        }
        None => {
            if field_row(
                ui,
                "Record to",
                &mut st.record_path,
                "session.mcap (MCAP: Foxglove, the mcap CLI, File replay above)",
                "Record",
            ) {
                let path = st.record_path.trim();
                if path.is_empty() {
                    st.error =
                        Some("Type the file to record to in the Record to field first.".into());
                } else {
                    cmds.push(UiCommand::StartRecording(path.into()));
                }
            }
        }
    }
}

/// Which source the selector shows as chosen.
fn current(tr: &Trainer) -> &'static str {
    tr.input().map_or("demo", LiveInput::kind_name)
}

/// Draws the panel into `ui`, queueing commands into `cmds`.
pub fn show(ui: &mut egui::Ui, tr: &Trainer, st: &mut InputUi, cmds: &mut Vec<UiCommand>) {
    let cur = current(tr);
    ui.horizontal_wrapped(|ui| {
        ui.label("Source:");
        if ui.selectable_label(cur == "demo", "Demo session").clicked() && cur != "demo" {
            cmds.push(UiCommand::UseDemo);
        }
        if ui
            .selectable_label(cur == "synthetic", "Synthetic")
            .clicked()
            && cur != "synthetic"
        {
            cmds.push(UiCommand::UseSynthetic(st.seed));
        }
        if ui
            .selectable_label(cur == "replay", "File replay")
            .on_hover_text("replays the trace file below")
            .clicked()
        {
            open_replay(st, cmds);
        }
        if ui
            .selectable_label(cur == "cyberglove", "CyberGlove")
            .on_hover_text("connects to the glove below")
            .clicked()
        {
            cmds.push(UiCommand::OpenGlove(st.glove_spec.clone()));
        }
        let gamepad = ui.add_enabled(
            cfg!(feature = "gamepad"),
            egui::Button::selectable(cur == "gamepad", "Gamepad"),
        );
        let gamepad = if cfg!(feature = "gamepad") {
            gamepad
        } else {
            gamepad.on_disabled_hover_text("build with `--features gamepad` (needs libudev-dev)")
        };
        if gamepad.clicked() {
            cmds.push(UiCommand::OpenGamepad);
        }
    });
    match tr.input() {
        None => {
            ui.label(format!(
                "Demo: Synthetic operator (seed {}), {} Hz — session {}: {:.0} / {:.0} s",
                tr.config().seed,
                tr.config().rate_hz,
                tr.session(),
                tr.session_time(),
                tr.session_length()
            ));
        }
        Some(LiveInput::Synthetic(op)) => {
            ui.horizontal(|ui| {
                let l = ui.label("Perform");
                let ok = Gesture::parse_with_mode(&st.gesture, None).ok();
                ui.add(egui::TextEdit::singleline(&mut st.gesture).desired_width(90.0))
                    .labelled_by(l.id);
                if ui
                    .add_enabled(ok.is_some(), egui::Button::new("Perform"))
                    .clicked()
                    && let Some(g) = ok
                {
                    cmds.push(UiCommand::Perform(g));
                }
                if ui.button("Demo session").clicked() {
                    cmds.push(UiCommand::Demo);
                }
            });
            ui.label(format!(
                "Synthetic operator: {:.1} s queued, plans {}, doing {}",
                op.queued_s(),
                op.planned_state().label(),
                op.label()
            ));
        }
        Some(input @ (LiveInput::Replay(_) | LiveInput::Recording(_))) => {
            let Some(r) = input.replay() else {
                return;
            };
            ui.horizontal(|ui| {
                let label = if r.is_playing() {
                    "Pause replay"
                } else {
                    "Play replay"
                };
                if ui.button(label).clicked() {
                    cmds.push(UiCommand::ReplayToggle);
                }
                let mut speed = r.speed();
                if ui
                    .add(
                        egui::Slider::new(&mut speed, 0.25..=4.0)
                            .text("×")
                            .logarithmic(true),
                    )
                    .changed()
                {
                    cmds.push(UiCommand::ReplaySpeed(speed));
                }
            });
            // The slider runs from the first sample (a recording's times need not start at 0).
            let mut pos = r.position() - r.span().0;
            if ui
                .add(egui::Slider::new(&mut pos, 0.0..=r.duration().max(0.01)).text("s"))
                .changed()
            {
                cmds.push(UiCommand::ReplaySeek(pos));
            }
            if let LiveInput::Recording(rec) = input {
                ui.label(rec.1.describe_at(r.position()));
            }
        }
        Some(_) => {}
    }
    if field_row(
        ui,
        "Trace file",
        &mut st.replay_path,
        "session.csv or a recording, session.mcap",
        "Replay",
    ) {
        open_replay(st, cmds);
    }
    record_row(ui, tr, st, cmds);
    if field_row(
        ui,
        "Glove",
        &mut st.glove_spec,
        "PORT[,sensors=18|22][,mode=poll|stream][,cal=FILE] (docs/cyberglove.md)",
        "Connect",
    ) {
        cmds.push(UiCommand::OpenGlove(st.glove_spec.clone()));
    }
    if let Some(i) = tr.input() {
        let h = i.health();
        let color = match h.connection {
            Connection::Connected => panels::P_COLOR,
            Connection::Connecting => egui::Color32::from_rgb(230, 190, 90),
            Connection::Disconnected => panels::N_COLOR,
        };
        ui.horizontal_wrapped(|ui| {
            ui.label("Status:");
            ui.colored_label(
                color,
                format!("{}: {} ({} errors)", h.connection, h.detail, h.errors),
            );
        });
    }
    if let Some(loss) = tr.input_loss() {
        let now = if tr.input_lost_now() {
            ""
        } else {
            " — samples flow again; grasp anew"
        };
        ui.colored_label(
            panels::N_COLOR,
            format!(
                "Input lost at t = {:.1} s, the master holds (Esc releases): {}{now}",
                loss.t, loss.reason
            ),
        );
    }
    if let Some(e) = &st.error {
        ui.colored_label(panels::N_COLOR, e);
    }
}
