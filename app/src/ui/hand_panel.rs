//! The Hand panel: open any URDF hand (it gets the generic adapter; the built-in hand its own)
//! and see what the analysis found — fingers, thumb, declared and refused tasks — and verify
//! the declared tasks in the simulated workcell (`taskman check-urdf --verify`, on its own
//! thread), so a researcher can prototype a new hand's task library.

use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::mpsc;

use tasklib::adapter::supported_codes;

use crate::scenario::{Verification, verify};
use crate::trainer::Trainer;

use super::commands::UiCommand;

/// A verification running on its own thread.
#[derive(Debug)]
pub struct VerifyJob {
    hand: String,
    done: Arc<AtomicUsize>,
    total: Arc<AtomicUsize>,
    result: mpsc::Receiver<Result<Verification, String>>,
}

impl VerifyJob {
    /// Starts verifying what the trainer's hand declares.
    fn start(tr: &Trainer) -> Self {
        let cell = tr.workcell();
        let (model, config) = (cell.model().clone(), cell.config().clone());
        let declared = cell.adapter().supported_tasks();
        let done = Arc::new(AtomicUsize::new(0));
        let total = Arc::new(AtomicUsize::new(0));
        let (tx, result) = mpsc::channel();
        let (d, t) = (done.clone(), total.clone());
        std::thread::spawn(move || {
            let r = verify(&model, &config, &declared, &mut |n, of, _| {
                d.store(n, Ordering::Relaxed);
                t.store(of, Ordering::Relaxed);
            });
            // The window may have closed meanwhile: nobody to tell.
            let _ = tx.send(r.map_err(|e| e.to_string()));
        });
        Self {
            hand: tr.hand().to_string(),
            done,
            total,
            result,
        }
    }
}

/// The panel's own state.
#[derive(Debug)]
pub struct HandUi {
    /// The hand spec typed in.
    pub path: String,
    /// Why the last open (or verification) failed.
    pub error: Option<String>,
    /// A verification under way.
    job: Option<VerifyJob>,
    /// The last verification's hand and results.
    verified: Option<(String, Verification)>,
}

impl Default for HandUi {
    fn default() -> Self {
        Self {
            path: engine::builtin::DEFAULT_HAND.into(),
            error: None,
            job: None,
            verified: None,
        }
    }
}

impl HandUi {
    /// Blocks until a verification under way has finished (scripted runs and tests); its
    /// result shows on the next frame.
    pub fn wait_for_verification(&mut self) {
        if let Some(job) = self.job.take() {
            match job.result.recv() {
                Ok(Ok(v)) => self.verified = Some((job.hand, v)),
                Ok(Err(e)) => self.error = Some(format!("verification failed: {e}")),
                Err(_) => self.error = Some("verification stopped without a result".into()),
            }
        }
    }
}

/// The verification part of the panel: the button, the progress, the table.
fn show_verification(ui: &mut egui::Ui, tr: &Trainer, st: &mut HandUi) {
    if let Some(job) = &st.job {
        match job.result.try_recv() {
            Ok(Ok(v)) => {
                st.verified = Some((job.hand.clone(), v));
                st.job = None;
            }
            Ok(Err(e)) => {
                st.error = Some(format!("verification failed: {e}"));
                st.job = None;
            }
            Err(mpsc::TryRecvError::Empty) => {}
            Err(mpsc::TryRecvError::Disconnected) => {
                st.error = Some("verification stopped without a result".into());
                st.job = None;
            }
        }
    }
    match &st.job {
        Some(job) => {
            let (n, of) = (
                job.done.load(Ordering::Relaxed),
                job.total.load(Ordering::Relaxed).max(1),
            );
            ui.add(
                egui::ProgressBar::new(n as f32 / of as f32).text(format!("verifying {n} of {of}")),
            );
            ui.ctx().request_repaint();
        }
        None => {
            if ui
                .button("Verify tasks")
                .on_hover_text(
                    "run every declared task in the simulated workcell: a fresh grasp, then \
                     5 mm / 5° each way",
                )
                .clicked()
            {
                st.job = Some(VerifyJob::start(tr));
            }
        }
    }
    let Some((hand, v)) = &st.verified else {
        return;
    };
    if hand != tr.hand() {
        return;
    }
    let ok = v.verdicts.values().filter(|d| d.ok).count();
    egui::CollapsingHeader::new(format!("verified {ok} of {} declared", v.verdicts.len()))
        .id_salt("verified tasks")
        .default_open(true)
        .show(ui, |ui| {
            egui::Grid::new("verification")
                .striped(true)
                .show(ui, |ui| {
                    for (code, d) in &v.verdicts {
                        ui.label(code);
                        if d.ok {
                            ui.colored_label(egui::Color32::from_rgb(110, 200, 120), "verified");
                        } else {
                            ui.colored_label(egui::Color32::from_rgb(230, 110, 90), "refused");
                        }
                        if d.unit.is_empty() {
                            ui.label("");
                        } else {
                            ui.label(format!("{:.1} {}", d.achieved, d.unit));
                        }
                        ui.label(&d.note);
                        ui.end_row();
                    }
                });
        });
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
    // What the slave's adapter declares for this hand (the built-in hand's own adapter).
    let declared = tr.workcell().adapter().supported_tasks();
    let supported = supported_codes(&declared);
    ui.label(format!("declared tasks ({})", supported.len()))
        .on_hover_text(supported.join(" "));
    let refused: Vec<_> = declared.iter().filter(|d| !d.is_supported()).collect();
    egui::CollapsingHeader::new(format!("refused ({})", refused.len()))
        .id_salt("refused tasks")
        .show(ui, |ui| {
            for r in refused {
                ui.label(format!(
                    "{}: {}",
                    r.code(),
                    r.refusal.as_deref().unwrap_or("")
                ));
            }
        });
    show_verification(ui, tr, st);
    for p in &h.problems {
        ui.colored_label(egui::Color32::from_rgb(230, 190, 90), p);
    }
}
