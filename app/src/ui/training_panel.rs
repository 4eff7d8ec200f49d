//! The Training panel: operator and lesson, the prompt with the target gesture's text and an
//! animated reference hand, each attempt's score and feedback, the lesson score, the
//! operator's progress chart from the history, and CSV export. Only queues commands.

use handyman::training::{LessonMetrics, Metric, lessons};

use crate::trainer::Trainer;
use crate::ui::commands::{HistoryState, UiCommand};
use crate::ui::panels;
use crate::ui::training_metrics::{self, CHART_METRICS, marks_for};

/// The panel's own fields.
#[derive(Debug, Clone)]
pub struct TrainingUi {
    /// The operator's name.
    pub operator: String,
    /// Index of the chosen lesson in [`lessons::all`].
    pub lesson: usize,
    /// Whether the synthetic operator demonstrates each prompt.
    pub demonstrate: bool,
    /// Where CSV export writes.
    pub export_path: String,
    /// What the progress chart follows.
    pub chart_metric: Metric,
}

impl Default for TrainingUi {
    fn default() -> Self {
        Self {
            operator: "trainee".into(),
            lesson: 0,
            demonstrate: true,
            export_path: "training-history.csv".into(),
            chart_metric: Metric::Score,
        }
    }
}

/// Draws a schematic hand (palm view) from 22 glove values: fingers shorten and darken as
/// they flex, spread with abduction; the thumb swings with its rotation and spread; the
/// wrist tilts the hand.
pub fn reference_hand(ui: &mut egui::Ui, v: &[f32; handyman::SENSORS], size: egui::Vec2) {
    let (rect, _) = ui.allocate_exact_size(size, egui::Sense::hover());
    let p = ui.painter_at(rect);
    p.rect_filled(rect, 6.0, egui::Color32::from_gray(28));
    let s = rect.height() / 8.6;
    let yaw = -v[21] * 0.8;
    let origin = rect.center_bottom() + egui::vec2(0.3 * s, -0.5 * s - v[20] * 0.8 * s);
    let rot = |d: egui::Vec2| {
        let (sn, cs) = yaw.sin_cos();
        egui::vec2(d.x * cs - d.y * sn, d.x * sn + d.y * cs)
    };
    let at = |d: egui::Vec2| origin + rot(d * s);
    let skin = egui::Color32::from_rgb(225, 190, 160);
    // Palm.
    let palm = [
        at(egui::vec2(-1.7, 0.0)),
        at(egui::vec2(1.7, 0.0)),
        at(egui::vec2(1.9, -3.4)),
        at(egui::vec2(-1.9, -3.4)),
    ];
    p.add(egui::Shape::convex_polygon(
        palm.to_vec(),
        skin.gamma_multiply(0.8),
        egui::Stroke::NONE,
    ));
    // Fingers: (base x, MCP, PIP, DIP, abduction sensor or none, lengths).
    let fingers: [(f32, usize, usize, usize, Option<usize>, f32); 4] = [
        (-1.4, 4, 5, 6, None, 1.0),
        (-0.45, 7, 8, 9, Some(10), 1.1),
        (0.5, 11, 12, 13, Some(14), 1.0),
        (1.4, 15, 16, 17, Some(18), 0.8),
    ];
    for (k, (x, mcp, pip, dip, abd, len)) in fingers.into_iter().enumerate() {
        let spread = abd.map_or(-0.15, |a| v[a] * 0.6) * if k == 0 { -1.0 } else { 1.0 };
        let dir = egui::vec2((0.12 * (k as f32 - 1.5) + spread).sin(), -1.0);
        let mut pt = egui::vec2(x, -3.4);
        let mut flex = 0.0f32;
        for (seg, (sensor, l)) in [(mcp, 1.5), (pip, 1.0), (dip, 0.8)].into_iter().enumerate() {
            flex += v[sensor];
            let vis = flex.cos().max(-0.3) * l * len;
            let next = pt + dir * vis;
            let shade = (0.55 + 0.45 * flex.cos().clamp(0.0, 1.0)).clamp(0.3, 1.0);
            let width = s * (0.55 - 0.08 * seg as f32);
            p.line_segment(
                [at(pt), at(next)],
                egui::Stroke::new(width, skin.gamma_multiply(shade)),
            );
            pt = next;
        }
    }
    // Thumb: swings across the palm with its rotation, out with the thumb–index spread.
    let swing = 0.9 - v[0] * 1.1 - (0.5 - v[3]) * 0.6;
    let mut pt = egui::vec2(-1.6, -0.8);
    let mut flex = 0.0f32;
    for (sensor, l) in [(1usize, 1.3f32), (2, 1.0)] {
        flex += v[sensor];
        let a = -std::f32::consts::FRAC_PI_2 - swing - flex * 0.6;
        let next = pt + egui::vec2(a.cos(), a.sin()) * l * (0.6 + 0.4 * flex.cos());
        p.line_segment(
            [at(pt), at(next)],
            egui::Stroke::new(s * 0.6, skin.gamma_multiply(0.9)),
        );
        pt = next;
    }
}

/// Draws the panel.
pub fn show(
    ui: &mut egui::Ui,
    tr: &Trainer,
    st: &mut TrainingUi,
    hist: &HistoryState,
    cmds: &mut Vec<UiCommand>,
) {
    let all = lessons::all();
    ui.horizontal(|ui| {
        let l = ui.label("Operator");
        ui.add(egui::TextEdit::singleline(&mut st.operator).desired_width(120.0))
            .labelled_by(l.id);
        if ui.button("Show progress").clicked() {
            cmds.push(UiCommand::SelectOperator(st.operator.clone()));
        }
    });
    ui.horizontal(|ui| {
        let label = ui.label("Lesson");
        let title = all.get(st.lesson).map_or("", |l| l.title);
        let combo = egui::ComboBox::from_id_salt("lesson")
            .selected_text(title)
            .show_ui(ui, |ui| {
                for (i, l) in all.iter().enumerate() {
                    let label = format!("{} ({})", l.title, prompts(l.prompts.len()));
                    ui.selectable_value(&mut st.lesson, i, label);
                }
            });
        combo.response.labelled_by(label.id);
    });
    ui.checkbox(
        &mut st.demonstrate,
        "synthetic operator performs each prompt (Synthetic input)",
    );
    ui.horizontal(|ui| {
        if ui.button("Start lesson").clicked()
            && let Some(l) = all.get(st.lesson)
        {
            cmds.push(UiCommand::StartLesson {
                lesson: l.id.to_string(),
                operator: st.operator.clone(),
                demonstrate: st.demonstrate,
            });
        }
        if tr.training().is_some() && ui.button("Stop lesson").clicked() {
            cmds.push(UiCommand::StopLesson);
        }
    });
    if let Some(t) = tr.training() {
        let run = t.run();
        ui.separator();
        match run.prompt() {
            Some(p) => {
                ui.horizontal(|ui| {
                    ui.label(format!(
                        "{} — prompt {}/{}:",
                        run.lesson().title,
                        run.prompt_index() + 1,
                        run.lesson().prompts.len()
                    ));
                    ui.label(egui::RichText::new(p.target.code()).size(20.0).strong());
                });
                ui.label(&p.text);
                if t.plan().len() > 1 {
                    let plan: Vec<String> = t.plan().iter().map(|g| g.code()).collect();
                    ui.label(format!("Perform: {}", plan.join(" > ")));
                }
                let now = tr.last_cycle().map_or(tr.time(), |r| r.output.t);
                if let Some(left) = run.time_left(now) {
                    ui.label(format!("{left:.1} s left in this attempt"));
                }
                ui.horizontal(|ui| {
                    if let Some(r) = t.reference() {
                        reference_hand(ui, &r.values(), egui::vec2(170.0, 170.0));
                    }
                    ui.vertical(|ui| {
                        ui.label("reference: an ideal operator");
                        if ui.button("Restart attempt (R)").clicked() {
                            cmds.push(UiCommand::RestartAttempt);
                        }
                        if ui.button("Skip prompt (N)").clicked() {
                            cmds.push(UiCommand::SkipPrompt);
                        }
                    });
                });
            }
            None => {
                ui.label(egui::RichText::new("Lesson complete").size(18.0).strong());
            }
        }
        if let Some(a) = t.last() {
            ui.separator();
            ui.label(
                egui::RichText::new(format!("Attempt {}: {:.0} / 100", a.target.code(), a.score))
                    .size(16.0)
                    .color(if a.score >= 70.0 {
                        panels::P_COLOR
                    } else {
                        panels::N_COLOR
                    }),
            );
            ui.monospace(format!(
                "recognized {}  time {}  false {}  drift {:.1}  steadiness {:.2}",
                if a.recognized { "yes" } else { "no" },
                a.time_to_recognition_s
                    .map_or("–".to_string(), |t| format!("{t:.2} s")),
                a.false_detections,
                a.drift,
                a.steadiness
            ));
            ui.label(training_metrics::attempt_line(&a.metrics));
            for f in &a.feedback {
                ui.label(format!("• {f}"));
            }
        }
        if let Some(s) = run.score() {
            ui.label(
                egui::RichText::new(format!(
                    "Lesson score: {s:.0} / 100 ({} attempts)",
                    run.results().len()
                ))
                .strong(),
            );
            let marks = marks_for(tr.hand()).and_then(|m| m.lesson(run.lesson().id));
            if marks.is_none() {
                ui.label(
                    "No pass marks for this lesson on this hand (taskman pass-marks sets them).",
                );
            }
            training_metrics::lesson_table(ui, &LessonMetrics::of_attempts(run.results()), marks);
        }
    }
    ui.separator();
    progress_chart(ui, tr, hist, st);
    ui.horizontal(|ui| {
        let l = ui.label("CSV");
        ui.add(egui::TextEdit::singleline(&mut st.export_path).desired_width(170.0))
            .labelled_by(l.id);
        if ui.button("Export CSV").clicked() {
            cmds.push(UiCommand::ExportCsv {
                path: st.export_path.clone().into(),
                operator: Some(st.operator.clone()),
            });
        }
    });
    ui.label(format!("History: {}", hist.path.display()));
    if let Some(m) = &hist.message {
        ui.label(m);
    }
}

/// "1 prompt", "5 prompts".
pub fn prompts(n: usize) -> String {
    if n == 1 {
        "1 prompt".into()
    } else {
        format!("{n} prompts")
    }
}

/// What the progress chart says while it shows no history: the operator typed in `typed`
/// is not loaded yet (or none is typed).
pub fn progress_hint(typed: &str) -> String {
    let typed = typed.trim();
    if typed.is_empty() {
        "Progress: type an operator's name above".into()
    } else {
        format!("Progress of {typed}: press Show progress (or start a lesson) to load it")
    }
}

/// The operator's progress over their sessions: the chosen metric per session and its pass
/// mark (the Operator field names whose progress is loaded).
fn progress_chart(ui: &mut egui::Ui, tr: &Trainer, hist: &HistoryState, st: &mut TrainingUi) {
    let typed = st.operator.as_str();
    let Some((_, name)) = hist.operator.as_ref().filter(|(_, n)| n == typed.trim()) else {
        ui.label(progress_hint(typed));
        return;
    };
    ui.horizontal(|ui| {
        ui.label(format!(
            "Progress of {name}: {} sessions,",
            hist.progress.len()
        ));
        let label = ui.label("showing");
        egui::ComboBox::from_id_salt("progress-metric")
            .selected_text(st.chart_metric.label())
            .show_ui(ui, |ui| {
                for m in CHART_METRICS {
                    ui.selectable_value(&mut st.chart_metric, m, m.label());
                }
            })
            .response
            .labelled_by(label.id);
    });
    training_metrics::progress_plot(ui, &hist.progress, st.chart_metric, marks_for(tr.hand()));
}
