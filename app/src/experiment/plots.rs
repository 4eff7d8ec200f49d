//! The report's plots with `plotters`, each as PNG and SVG: Table III's success per DoF (task
//! vs joint space, the paper's beside), Table IV's ranges against the paper's, Fig. 12's
//! X-translate and Y-rotate commands with both recognizers, and task space's confusion matrix
//! (recognized vs intended manipulation) as a heat map. Text is drawn in egui's own font
//! (Ubuntu Light), so no system font is needed.

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use handyman::recognizer::RecognizerKind;
use plotters::coord::Shift;
use plotters::prelude::*;
use tasklib::Dof;
use tasklib::gesture::Manipulation;

use super::fig12::{DriftRun, Fig12};
use super::table3::Table3;
use super::table4::Table4;
use super::{Results, Space, paper};
use crate::error::{Error, Result};

const FONT: &str = "sans-serif";
/// Task space measured, task space paper, joint space measured, joint space paper.
const BARS: [(RGBColor, &str); 4] = [
    (RGBColor(31, 119, 180), "task space"),
    (RGBColor(158, 198, 228), "task space (paper)"),
    (RGBColor(214, 96, 39), "joint space"),
    (RGBColor(244, 190, 160), "joint space (paper)"),
];

/// Registers the font once; false if it could not be read.
fn font_ready() -> bool {
    static READY: OnceLock<bool> = OnceLock::new();
    *READY.get_or_init(|| {
        plotters::style::register_font(FONT, FontStyle::Normal, epaint_default_fonts::UBUNTU_LIGHT)
            .is_ok()
    })
}

type Draw<'a> =
    dyn Fn(&DrawingArea<BitMapBackend<'_>, Shift>) -> std::result::Result<(), String> + 'a;
type DrawSvg<'a> =
    dyn Fn(&DrawingArea<SVGBackend<'_>, Shift>) -> std::result::Result<(), String> + 'a;

fn err(e: impl std::fmt::Display) -> String {
    e.to_string()
}

/// The label of an axis of `n` categories centred on 0, 1, …: `name(i)` at `i`, nothing
/// between.
fn category(v: f32, n: usize, name: &dyn Fn(usize) -> &'static str) -> String {
    let i = v.round();
    if (v - i).abs() < 0.01 && i >= 0.0 && (i as usize) < n {
        name(i as usize).to_string()
    } else {
        String::new()
    }
}

/// Grouped bars per DoF: `values[dof][bar]` for the four [`BARS`].
fn bars<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    y_label: &str,
    values: &[[f32; 4]; 6],
    y_max: f32,
) -> std::result::Result<(), String> {
    root.fill(&WHITE).map_err(err)?;
    let mut chart = ChartBuilder::on(root)
        .caption(title, (FONT, 22))
        .margin(12)
        .x_label_area_size(36)
        .y_label_area_size(56)
        .build_cartesian_2d(-0.5f32..5.5f32, 0f32..y_max)
        .map_err(err)?;
    chart
        .configure_mesh()
        .disable_x_mesh()
        .x_labels(6)
        .x_label_formatter(&|x| category(*x, 6, &|i| Dof::ALL[i].code()))
        .y_desc(y_label)
        .label_style((FONT, 15))
        .draw()
        .map_err(err)?;
    for (k, (color, name)) in BARS.iter().enumerate() {
        let rects = values.iter().enumerate().map(|(d, v)| {
            let x0 = d as f32 - 0.4 + 0.2 * k as f32;
            Rectangle::new([(x0, 0.0), (x0 + 0.18, v[k].max(0.0))], color.filled())
        });
        chart
            .draw_series(rects)
            .map_err(err)?
            .label(*name)
            .legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 12, y + 5)], color.filled()));
        let values_text = values.iter().enumerate().map(|(d, v)| {
            let x0 = d as f32 - 0.4 + 0.2 * k as f32;
            Text::new(
                format!("{:.0}", v[k]),
                (x0 + 0.02, v[k].max(0.0) + y_max * 0.035),
                (FONT, 12),
            )
        });
        chart.draw_series(values_text).map_err(err)?;
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font((FONT, 14))
        .position(SeriesLabelPosition::UpperRight)
        .draw()
        .map_err(err)?;
    root.present().map_err(err)
}

fn success_values(t3: &Table3) -> [[f32; 4]; 6] {
    Dof::ALL.map(|d| {
        [
            100.0 * t3.fractions(Space::Task, d)[0] as f32,
            paper::table3(Space::Task, d)[0],
            100.0 * t3.fractions(Space::Joint, d)[0] as f32,
            paper::table3(Space::Joint, d)[0],
        ]
    })
}

fn range_values(t4: &Table4) -> [[f32; 4]; 6] {
    Dof::ALL.map(|d| {
        [
            t4.max_range(Space::Task, d),
            paper::table4_range(Space::Task, d),
            t4.max_range(Space::Joint, d),
            paper::table4_range(Space::Joint, d),
        ]
    })
}

/// Fig. 12: one panel per recognizer, X-translate (mm) and Y-rotate (deg) over time, the
/// Y-rotate range dashed.
fn drift<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    runs: [&DriftRun; 2],
) -> std::result::Result<(), String> {
    root.fill(&WHITE).map_err(err)?;
    let panels = root.split_evenly((2, 1));
    let t_max = runs
        .iter()
        .filter_map(|r| r.t.last())
        .fold(1.0f64, |a, &b| a.max(b)) as f32;
    let y = runs
        .iter()
        .flat_map(|r| {
            r.dx.iter()
                .map(|d| d[Dof::XT.index()].abs().max(d[Dof::YR.index()].abs()))
        })
        .fold(runs[0].yr_range, f32::max)
        * 1.1;
    for (area, run) in panels.iter().zip(runs) {
        let title = format!(
            "{} recognizer, operator {}: worst Y-rotate {:.1} % of ±{}°",
            run.recognizer,
            run.operator,
            run.drift_pct(),
            run.yr_range
        );
        let mut chart = ChartBuilder::on(area)
            .caption(title, (FONT, 18))
            .margin(10)
            .x_label_area_size(30)
            .y_label_area_size(50)
            .build_cartesian_2d(0f32..t_max, -y..y)
            .map_err(err)?;
        chart
            .configure_mesh()
            .x_desc("time (s)")
            .y_desc("Δx (mm / deg)")
            .label_style((FONT, 13))
            .draw()
            .map_err(err)?;
        for (dof, color, name) in [
            (
                Dof::XT,
                RGBColor(31, 119, 180),
                "X-translate (mm), intended",
            ),
            (Dof::YR, RGBColor(214, 39, 40), "Y-rotate (deg), unintended"),
        ] {
            let pts = run
                .t
                .iter()
                .zip(&run.dx)
                .map(|(t, d)| (*t as f32, d[dof.index()]));
            chart
                .draw_series(LineSeries::new(pts, color.stroke_width(2)))
                .map_err(err)?
                .label(name)
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 14, y)], color));
        }
        for sign in [-1.0, 1.0] {
            let r = sign * run.yr_range;
            chart
                .draw_series(DashedLineSeries::new(
                    [(0.0, r), (t_max, r)],
                    6,
                    4,
                    RGBColor(214, 39, 40).mix(0.6).stroke_width(1),
                ))
                .map_err(err)?;
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font((FONT, 13))
            .position(SeriesLabelPosition::LowerLeft)
            .draw()
            .map_err(err)?;
    }
    root.present().map_err(err)
}

/// The confusion matrix as a heat map: rows intended, columns recognized (and none), each
/// cell shaded by its share of the row, with its count.
fn confusion<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    m: &[[u32; 13]; 12],
) -> std::result::Result<(), String> {
    root.fill(&WHITE).map_err(err)?;
    let mut chart = ChartBuilder::on(root)
        .caption(title, (FONT, 20))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(56)
        .build_cartesian_2d(-0.5f32..12.5f32, 11.5f32..-0.5f32)
        .map_err(err)?;
    let name = |i: usize| Manipulation::ALL.get(i).map_or("none", |m| m.code());
    let label = |v: &f32| category(*v, 13, &name);
    chart
        .configure_mesh()
        .disable_mesh()
        .x_labels(13)
        .y_labels(12)
        .x_label_formatter(&label)
        .y_label_formatter(&label)
        .x_desc("recognized")
        .y_desc("intended")
        .label_style((FONT, 13))
        .draw()
        .map_err(err)?;
    for (i, row) in m.iter().enumerate() {
        let total: u32 = row.iter().sum();
        for (j, &c) in row.iter().enumerate() {
            let share = if total == 0 {
                0.0
            } else {
                f64::from(c) / f64::from(total)
            };
            let shade = (255.0 * (1.0 - share)) as u8;
            let fill = RGBColor(shade, shade, 255);
            let (x, y) = (j as f32 - 0.5, i as f32 - 0.5);
            chart
                .draw_series([Rectangle::new([(x, y), (x + 1.0, y + 1.0)], fill.filled())])
                .map_err(err)?;
            if c > 0 {
                let color = if share > 0.5 { WHITE } else { BLACK };
                chart
                    .draw_series([Text::new(
                        c.to_string(),
                        (x + 0.38, y + 0.3),
                        (FONT, 15).into_font().color(&color),
                    )])
                    .map_err(err)?;
            }
        }
    }
    root.present().map_err(err)
}

/// Draws one plot as `dir/NAME.png` (1000×560) and `dir/NAME.svg`.
fn both(
    dir: &Path,
    name: &str,
    size: (u32, u32),
    png: &Draw<'_>,
    svg: &DrawSvg<'_>,
) -> Result<Vec<PathBuf>> {
    let png_path = dir.join(format!("{name}.png"));
    let svg_path = dir.join(format!("{name}.svg"));
    let fail = |path: &Path, message: String| Error::Plot {
        path: path.to_path_buf(),
        message,
    };
    {
        let root = BitMapBackend::new(&png_path, size).into_drawing_area();
        png(&root).map_err(|m| fail(&png_path, m))?;
    }
    {
        let root = SVGBackend::new(&svg_path, size).into_drawing_area();
        svg(&root).map_err(|m| fail(&svg_path, m))?;
    }
    Ok(vec![png_path, svg_path])
}

/// Writes the plots of what `results` holds into `dir`; returns their paths.
pub fn write(results: &Results, dir: &Path) -> Result<Vec<PathBuf>> {
    if !font_ready() {
        return Err(Error::Experiment(
            "the plots' font could not be read".into(),
        ));
    }
    let mut files = Vec::new();
    let size = (1000, 560);
    if let Some(t3) = &results.table3 {
        let v = success_values(t3);
        let title = "Table III: success per DoF";
        files.extend(both(
            dir,
            "table3_success",
            size,
            &|r| bars(r, title, "success (%)", &v, 140.0),
            &|r| bars(r, title, "success (%)", &v, 140.0),
        )?);
        for (kind, name, title) in [
            (
                RecognizerKind::Robust,
                "confusion",
                "Task space, robust recognizer: recognized vs intended",
            ),
            (
                RecognizerKind::Paper,
                "confusion_paper",
                "Same traces, the paper's Eq. 1: recognized vs intended",
            ),
        ] {
            let m = t3.confusion(kind);
            files.extend(both(
                dir,
                name,
                (900, 760),
                &|r| confusion(r, title, &m),
                &|r| confusion(r, title, &m),
            )?);
        }
    }
    if let Some(t4) = &results.table4 {
        let v = range_values(t4);
        let top = v.iter().flatten().fold(10.0f32, |a, &b| a.max(b)) * 1.5;
        let title = "Table IV: maximum attained range of motion";
        let y = "range (deg for rotations, mm for translations)";
        files.extend(both(
            dir,
            "table4_range",
            size,
            &|r| bars(r, title, y, &v, top),
            &|r| bars(r, title, y, &v, top),
        )?);
    }
    if let Some(f) = &results.fig12
        && let Some(worst) = Fig12::worst(&f.paper)
    {
        let robust = f
            .robust
            .iter()
            .find(|r| r.operator == worst.operator)
            .unwrap_or(worst);
        files.extend(both(
            dir,
            "fig12_drift",
            (1000, 760),
            &|r| drift(r, [worst, robust]),
            &|r| drift(r, [worst, robust]),
        )?);
    }
    Ok(files)
}
