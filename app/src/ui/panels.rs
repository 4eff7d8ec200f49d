//! The side panels: sensor traces a–j coloured by rate sign (P/N/Z), the 12 f_w score bars with
//! the threshold, the recognized gesture and Δx, and link statistics. They only read the
//! [`Trainer`]; nothing here advances it.

use egui_plot::{Bar, BarChart, HLine, Line, Plot, PlotPoints};
use tasklib::gesture::Manipulation;

use crate::trainer::Trainer;

/// Colour of a positive rate (P).
pub const P_COLOR: egui::Color32 = egui::Color32::from_rgb(80, 200, 120);
/// Colour of a negative rate (N).
pub const N_COLOR: egui::Color32 = egui::Color32::from_rgb(230, 90, 80);
/// Colour of a rate inside the zero band (Z).
pub const Z_COLOR: egui::Color32 = egui::Color32::from_rgb(140, 140, 150);

/// The rate class of a normalized rate: +1 (P), −1 (N) or 0 (Z, |rate| within `zero_band`).
pub fn rate_class(rate: f32, zero_band: f32) -> i8 {
    if rate > zero_band {
        1
    } else if rate < -zero_band {
        -1
    } else {
        0
    }
}

fn class_color(c: i8) -> egui::Color32 {
    match c {
        1 => P_COLOR,
        -1 => N_COLOR,
        _ => Z_COLOR,
    }
}

/// Sensor names a–j.
pub const SENSOR_NAMES: [&str; 10] = ["a", "b", "c", "d", "e", "f", "g", "h", "i", "j"];

/// Live traces of the normalized rates of sensors a–j, one row each (a on top), every stretch
/// coloured by its rate class.
pub fn traces(ui: &mut egui::Ui, tr: &Trainer) {
    let zero_band = tr.handyman_config().zero_band;
    let points: Vec<_> = tr.cycle_log().points().copied().collect();
    let t_end = points.last().map_or(tr.time(), |p| p.t);
    ui.label(format!(
        "Sensor rates a–j (normalized; P green, N red, Z grey, |rate| ≤ {zero_band:.2})"
    ));
    Plot::new("rates")
        .height(ui.available_height().clamp(120.0, 260.0))
        .allow_drag(false)
        .allow_zoom(false)
        .allow_scroll(false)
        .show_y(false)
        .x_axis_label("t (s)")
        .x_axis_formatter(|m, _| format!("{:.0}", m.value))
        // One tick per sensor row, labelled with its letter.
        .y_grid_spacer(|_| {
            (0..10)
                .map(|k| egui_plot::GridMark {
                    value: f64::from(k),
                    step_size: 1.0,
                })
                .collect()
        })
        .include_y(-0.6)
        .include_y(9.6)
        .include_x(t_end - tr.config().log_s)
        .include_x(t_end)
        .y_axis_formatter(|m, _| {
            let k = 9 - m.value.round() as i64;
            if (m.value - m.value.round()).abs() < 1e-6 && (0..10).contains(&k) {
                SENSOR_NAMES[k as usize].to_string()
            } else {
                String::new()
            }
        })
        .show(ui, |plot| {
            for (s, name) in SENSOR_NAMES.iter().enumerate() {
                let base = (9 - s) as f64;
                let y = |r: f32| base + f64::from(r.clamp(-1.0, 1.0)) * 0.45;
                // Split the trace into runs of one class; consecutive runs share an end point.
                let mut run: Vec<[f64; 2]> = Vec::new();
                let mut class = None;
                for p in &points {
                    let c = rate_class(p.rates[s], zero_band);
                    let xy = [p.t, y(p.rates[s])];
                    if class.is_some_and(|k| k != c) {
                        let color = class.map_or(Z_COLOR, class_color);
                        let joint = run.last().copied().unwrap_or(xy);
                        let done = std::mem::replace(&mut run, vec![joint]);
                        plot.line(Line::new(*name, PlotPoints::from(done)).color(color));
                    }
                    class = Some(c);
                    run.push(xy);
                }
                if run.len() > 1 {
                    let color = class.map_or(Z_COLOR, class_color);
                    plot.line(Line::new(*name, PlotPoints::from(run)).color(color));
                }
            }
        });
    sensor_legend(ui);
}

/// What the rows a–j of the traces are: each letter with the joint it measures.
pub fn sensor_legend(ui: &mut egui::Ui) {
    let names = handyman::training::text::SENSOR_NAMES;
    egui::Grid::new("sensor legend")
        .num_columns(4)
        .min_col_width(0.0)
        .spacing([6.0, 1.0])
        .show(ui, |ui| {
            for row in 0..5 {
                for k in [row, row + 5] {
                    ui.monospace(egui::RichText::new(SENSOR_NAMES[k]).strong());
                    ui.label(names[k]);
                }
                ui.end_row();
            }
        });
}

/// The 12 manipulation scores of the last cycle as bars, with the threshold line.
pub fn scores(ui: &mut egui::Ui, tr: &Trainer) {
    let Some(last) = tr.cycle_log().last() else {
        ui.label("Scores: waiting for the first cycle");
        return;
    };
    let recognized = tr
        .last_cycle()
        .and_then(|r| r.output.gesture)
        .and_then(|g| g.manipulation());
    ui.label(format!("f_w scores (threshold {:.2})", last.threshold));
    let top = last
        .scores
        .iter()
        .copied()
        .filter(|v| v.is_finite())
        .fold(last.threshold * 1.5, f32::max)
        .max(0.1) as f64;
    let bars: Vec<Bar> = Manipulation::ALL
        .iter()
        .enumerate()
        .map(|(i, m)| {
            let v = f64::from(last.scores[i]);
            let color = if Some(*m) == recognized {
                egui::Color32::from_rgb(250, 200, 60)
            } else if last.scores[i] > last.threshold {
                P_COLOR
            } else {
                egui::Color32::from_rgb(90, 120, 170)
            };
            Bar::new(i as f64, if v.is_finite() { v } else { 0.0 })
                .name(m.code())
                .fill(color)
                .width(0.7)
        })
        .collect();
    Plot::new("scores")
        .height(150.0)
        .allow_drag(false)
        .allow_zoom(false)
        .allow_scroll(false)
        .include_y(0.0)
        .include_y(f64::from(last.threshold) * 1.5)
        .show_axes([false, true])
        .include_y(-0.12 * top)
        .show(ui, |plot| {
            plot.bar_chart(BarChart::new("f_w", bars));
            // Every bar labelled with its manipulation code, under the axis.
            for (i, m) in Manipulation::ALL.iter().enumerate() {
                plot.text(
                    egui_plot::Text::new(
                        m.code(),
                        egui_plot::PlotPoint::new(i as f64, -0.06 * top),
                        egui::RichText::new(m.code()).monospace().size(9.0),
                    )
                    .color(egui::Color32::from_gray(170)),
                );
            }
            plot.hline(
                HLine::new("threshold", f64::from(last.threshold))
                    .color(egui::Color32::from_rgb(250, 120, 40))
                    .width(1.5),
            );
        });
}

/// The recognized gesture, Δx and what the synthetic operator is doing.
pub fn recognition(ui: &mut egui::Ui, tr: &Trainer) {
    let (gesture, dx, unit) = tr.last_cycle().map_or(("–".to_string(), 0.0, ""), |r| {
        (
            r.output.gesture.map_or_else(|| "–".into(), |g| g.code()),
            r.output.active_dx(),
            r.output.active.map_or("", |d| d.unit()),
        )
    });
    egui::Grid::new("recognition")
        .num_columns(2)
        .show(ui, |ui| {
            ui.label("Recognized");
            ui.monospace(egui::RichText::new(gesture).size(18.0).strong());
            ui.end_row();
            ui.label("Δx");
            ui.monospace(format!("{dx:+.1} {unit}"));
            ui.end_row();
            ui.label("Operator does");
            let truth = tr.operator_truth();
            ui.monospace(if truth.is_empty() {
                "(transition)"
            } else {
                truth
            });
            ui.end_row();
        });
}

/// Link statistics: bytes/s, cycle period and compute time, frames, rejections, last frame.
pub fn link(ui: &mut egui::Ui, tr: &Trainer) {
    let l = tr.link();
    egui::Grid::new("link").num_columns(2).show(ui, |ui| {
        ui.label("Transport");
        ui.label(if tr.remote().is_some() {
            "UDP link to the remote slave + local mirror"
        } else {
            "in-process wire codec"
        });
        ui.end_row();
        ui.label("Payload");
        ui.monospace(format!("{:.0} bytes/s", l.bytes_per_s));
        ui.end_row();
        ui.label("Cycle");
        ui.monospace(format!(
            "{:.0} ms (compute {:.0} µs)",
            l.cycle_period_s * 1e3,
            l.cycle_compute_s * 1e6
        ));
        ui.end_row();
        ui.label("Frames");
        ui.monospace(format!("{} ({} bytes)", l.frames, l.bytes));
        ui.end_row();
        ui.label("Last frame");
        let f = l.last_frame;
        ui.monospace(format!("{:02x} {:02x} {:02x}", f[0], f[1], f[2]));
        ui.end_row();
        ui.label("Slave refused");
        ui.monospace(format!(
            "{} (decode errors {})",
            l.slave_rejections, l.decode_errors
        ));
        ui.end_row();
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rate_classes() {
        assert_eq!(rate_class(0.5, 0.1), 1);
        assert_eq!(rate_class(-0.5, 0.1), -1);
        assert_eq!(rate_class(0.05, 0.1), 0);
        assert_eq!(rate_class(f32::NAN, 0.1), 0);
    }
}
