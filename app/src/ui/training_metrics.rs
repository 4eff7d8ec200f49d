//! The Training panel's operator metrics: an attempt's metrics in one line, the lesson's
//! metrics against the pass marks of a panel of good operators, and the metric the progress
//! chart follows over the sessions.

use egui_plot::{Line, LineStyle, Plot, PlotPoints, Points};
use handyman::training::{AttemptMetrics, LessonMetrics, Metric, PassMarks};

use crate::trainer::panel::{self, PanelMarks};
use crate::trainer::store::SessionSummary;
use crate::ui::panels;

/// The metrics the progress chart can follow, in the order its menu lists them.
pub const CHART_METRICS: [Metric; 9] = [
    Metric::Score,
    Metric::CompletionS,
    Metric::GlovePath,
    Metric::ObjectPath,
    Metric::Range,
    Metric::Drops,
    Metric::PeakForce,
    Metric::ExcessiveForceS,
    Metric::Smoothness,
];

/// The pass marks for lessons on `hand`: the shipped panel's, if they were set on this hand.
pub fn marks_for(hand: &str) -> Option<&'static PanelMarks> {
    panel::builtin().filter(|m| m.hand == hand)
}

fn or_unmeasured<T>(v: Option<T>, f: impl Fn(T) -> String) -> String {
    v.map_or_else(|| "not measured".to_string(), f)
}

/// One attempt's metrics as a line of words.
pub fn attempt_line(m: &AttemptMetrics) -> String {
    format!(
        "completion {} · glove travel {:.1} · object travel {} · range {} · drops {} · peak force {} · smoothness {}",
        m.completion_s
            .map_or_else(|| "not recognized".into(), |t| format!("{t:.2} s")),
        m.glove_path,
        or_unmeasured(m.object_path_mm_deg, |v| format!("{v:.1} mm+deg")),
        m.range.map_or_else(|| "–".into(), |v| format!("{v:.1}")),
        or_unmeasured(m.drops, |v| v.to_string()),
        or_unmeasured(m.peak_force_n, |v| format!("{v:.1} N")),
        m.smoothness
            .map_or_else(|| "–".into(), |v| format!("{v:.1}")),
    )
}

/// The lesson's metrics under a header that sums them up ("7 of 9 metrics at their pass
/// marks"), each against its pass mark where the panel set one.
pub fn lesson_table(ui: &mut egui::Ui, m: &LessonMetrics, marks: Option<&PassMarks>) {
    let summary = match marks {
        Some(p) => {
            let judged = p.judge(m);
            let passed = judged.iter().filter(|j| j.2).count();
            format!(
                "Lesson metrics: {passed} of {} at their pass marks",
                judged.len()
            )
        }
        None => "Lesson metrics (no pass marks)".to_string(),
    };
    egui::CollapsingHeader::new(summary)
        .id_salt("lesson-metrics")
        .show(ui, |ui| table(ui, m, marks));
}

fn table(ui: &mut egui::Ui, m: &LessonMetrics, marks: Option<&PassMarks>) {
    egui::Grid::new("lesson-metrics-grid")
        .striped(true)
        .num_columns(3)
        .show(ui, |ui| {
            ui.strong("metric");
            ui.strong("this lesson");
            ui.strong("pass mark");
            ui.end_row();
            for (metric, value) in m.values() {
                let Some(v) = value else { continue };
                ui.label(metric.label());
                let mark = marks.and_then(|p| p.marks.iter().find(|k| k.metric == metric));
                let text = format!("{v:.2}");
                match mark {
                    Some(k) => {
                        let (word, colour) = if k.passes(v) {
                            ("pass", panels::P_COLOR)
                        } else {
                            ("below the mark", panels::N_COLOR)
                        };
                        ui.colored_label(colour, format!("{text} ({word})"));
                        let side = if metric.lower_is_better() {
                            "≤"
                        } else {
                            "≥"
                        };
                        ui.label(format!("{side} {:.2}", k.mark()));
                    }
                    None => {
                        ui.label(text);
                        ui.label("–");
                    }
                }
                ui.end_row();
            }
        });
}

/// The value of `metric` in session `s`.
fn value(s: &SessionSummary, metric: Metric) -> Option<f64> {
    s.metrics
        .values()
        .into_iter()
        .find(|(k, _)| *k == metric)
        .and_then(|(_, v)| v)
}

/// The progress chart of `metric` over `sessions`, with each session's pass mark (its
/// lesson's, from `marks`) as a dashed line.
pub fn progress_plot(
    ui: &mut egui::Ui,
    sessions: &[SessionSummary],
    metric: Metric,
    marks: Option<&PanelMarks>,
) {
    let pts: Vec<[f64; 2]> = sessions
        .iter()
        .enumerate()
        .filter_map(|(i, s)| value(s, metric).map(|v| [(i + 1) as f64, v]))
        .collect();
    let mark_pts: Vec<[f64; 2]> = sessions
        .iter()
        .enumerate()
        .filter_map(|(i, s)| {
            let k = marks?
                .lesson(&s.lesson)?
                .marks
                .iter()
                .find(|k| k.metric == metric)?;
            Some([(i + 1) as f64, k.mark()])
        })
        .collect();
    let mut plot = Plot::new("progress")
        .height(120.0)
        .allow_drag(false)
        .allow_zoom(false)
        .allow_scroll(false)
        .include_x(0.5)
        .include_x((sessions.len().max(1)) as f64 + 0.5);
    if metric == Metric::Score {
        plot = plot.include_y(0.0).include_y(100.0);
    }
    plot.show(ui, |plot| {
        plot.line(Line::new(metric.label(), PlotPoints::from(pts.clone())).color(panels::P_COLOR));
        plot.points(Points::new("sessions", PlotPoints::from(pts)).radius(3.0));
        if !mark_pts.is_empty() {
            plot.line(
                Line::new("pass mark", PlotPoints::from(mark_pts))
                    .color(panels::Z_COLOR)
                    .style(LineStyle::dashed_loose()),
            );
        }
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_unmeasured_attempt_says_so() {
        let line = attempt_line(&AttemptMetrics::default());
        assert!(line.contains("not recognized"), "{line}");
        assert!(line.contains("drops not measured"), "{line}");
        assert!(line.contains("peak force not measured"), "{line}");
        let measured = AttemptMetrics {
            completion_s: Some(1.25),
            drops: Some(0),
            peak_force_n: Some(11.0),
            ..AttemptMetrics::default()
        };
        let line = attempt_line(&measured);
        assert!(
            line.contains("completion 1.25 s") && line.contains("drops 0"),
            "{line}"
        );
        assert!(line.contains("peak force 11.0 N"), "{line}");
    }

    #[test]
    fn marks_are_offered_only_for_the_hand_they_were_set_on() {
        assert!(marks_for(engine::builtin::DEFAULT_HAND).is_some());
        assert!(marks_for("/some/other/hand.urdf").is_none());
    }
}
