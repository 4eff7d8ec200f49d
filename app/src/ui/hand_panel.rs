//! The Hand panel: open any URDF hand (it gets the generic adapter; the built-in hand its own)
//! and see what the analysis found — fingers, thumb, supported and refused tasks — so a
//! researcher can prototype a new hand's task library.

use crate::trainer::Trainer;

use super::commands::UiCommand;

/// The panel's own state.
#[derive(Debug, Clone)]
pub struct HandUi {
    /// The hand spec typed in.
    pub path: String,
    /// Why the last open failed.
    pub error: Option<String>,
}

impl Default for HandUi {
    fn default() -> Self {
        Self {
            path: engine::builtin::DEFAULT_HAND.into(),
            error: None,
        }
    }
}

/// Draws the panel; an open request is queued as [`UiCommand::OpenHand`].
pub fn show(ui: &mut egui::Ui, tr: &Trainer, st: &mut HandUi, out: &mut Vec<UiCommand>) {
    ui.horizontal(|ui| {
        ui.label("URDF");
        ui.add(egui::TextEdit::singleline(&mut st.path).desired_width(220.0))
            .on_hover_text("builtin:dlr_hit_hand or a path to a .urdf file");
        if ui.button("Open").clicked() {
            out.push(UiCommand::OpenHand(st.path.trim().to_string()));
        }
    });
    if let Some(e) = &st.error {
        ui.colored_label(egui::Color32::from_rgb(230, 110, 90), e);
    }
    let Some(h) = tr.hand_findings() else {
        return;
    };
    ui.label(format!(
        "{}: palm {}, {} fingers",
        h.robot,
        h.palm,
        h.fingers.len()
    ));
    for f in &h.fingers {
        let thumb = if f.is_thumb { " (thumb)" } else { "" };
        ui.label(format!(
            "  {}{thumb}: {} joints, tip {}",
            f.name,
            f.joints.len(),
            f.tip_link
        ));
    }
    ui.label(format!("supported tasks ({})", h.supported_tasks.len()))
        .on_hover_text(h.supported_tasks.join(" "));
    egui::CollapsingHeader::new(format!("refused ({})", h.refused.len()))
        .id_salt("refused tasks")
        .show(ui, |ui| {
            for r in &h.refused {
                ui.label(format!("{}: {}", r.task, r.reason));
            }
        });
    for p in &h.problems {
        ui.colored_label(egui::Color32::from_rgb(230, 190, 90), p);
    }
}
