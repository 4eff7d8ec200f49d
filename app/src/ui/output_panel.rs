//! The Output panel: where the slave's commands go — the local simulated hand only, or also
//! a remote slave over UDP (`taskman slave` beside a real hand), the local hand then being its
//! mirror — switchable at run time, with the link's health; and what the slave executes:
//! task space or joint space (the paper's baseline), switchable at run time (the hand ramps).

use workcell::Control;

use crate::master_side::SlaveEndpoint as _;
use crate::trainer::Trainer;

use super::commands::UiCommand;

/// The panel's own state.
#[derive(Debug, Clone)]
pub struct OutputUi {
    /// The remote slave's address as typed.
    pub addr: String,
    /// Why the last switch failed.
    pub error: Option<String>,
}

impl Default for OutputUi {
    fn default() -> Self {
        Self {
            addr: "127.0.0.1:7700".into(),
            error: None,
        }
    }
}

/// Draws the panel; switches are queued as [`UiCommand::ConnectRemote`] /
/// [`UiCommand::LocalOnly`].
pub fn show(ui: &mut egui::Ui, tr: &Trainer, st: &mut OutputUi, out: &mut Vec<UiCommand>) {
    let control = tr.control();
    ui.horizontal(|ui| {
        ui.label("Control");
        for (c, label, hover) in [
            (
                Control::Task,
                "Task space",
                "TaskMan: the recognized tasks, executed by the adapter",
            ),
            (
                Control::Joint,
                "Joint space",
                "The paper's baseline: the glove's joint angles mapped directly onto the hand",
            ),
        ] {
            if ui
                .selectable_label(control == c, label)
                .on_hover_text(hover)
                .clicked()
                && control != c
            {
                out.push(UiCommand::SetControl(c));
            }
        }
        if tr.output_ramping() {
            ui.label("ramping");
        }
    });
    // A remote slave's control as its control ack reported it (a switch is asked over the
    // link and shown as switching until the slave acknowledges it).
    if let Some(remote) = tr.remote_control() {
        ui.label(format!("Remote slave: {remote}"));
    }
    match tr.remote() {
        None => {
            ui.label("Output: local simulated hand");
            ui.horizontal(|ui| {
                ui.label("Remote slave");
                ui.add(egui::TextEdit::singleline(&mut st.addr).desired_width(140.0))
                    .on_hover_text("ADDR:PORT of `taskman slave --listen …`");
                if ui.button("Connect").clicked() {
                    out.push(UiCommand::ConnectRemote(st.addr.trim().to_string()));
                }
            });
        }
        Some(r) => {
            let s = tr.link_stats();
            ui.label(format!(
                "Output: remote slave {} (the local hand mirrors it)",
                r.describe()
            ));
            let ms = |v: Option<f64>| v.map_or("–".into(), |v| format!("{:.2} ms", v * 1e3));
            ui.monospace(format!(
                "slave {}  rtt p50 {}  loss {:.0} %  acks {}{}",
                s.sync,
                ms(s.rtt_p50),
                s.loss * 100.0,
                s.acks,
                if s.slave_hold { "  HOLD" } else { "" }
            ));
            if ui.button("Local only").clicked() {
                out.push(UiCommand::LocalOnly);
            }
        }
    }
    if let Some(e) = &st.error {
        ui.colored_label(egui::Color32::from_rgb(230, 110, 90), e);
    }
}
