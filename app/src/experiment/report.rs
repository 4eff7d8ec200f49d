//! `report.md` and its HTML twin `report.html`, made from one list of blocks: each table as
//! measured beside the paper's numbers, the plots, and what the protocol was.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use handyman::recognizer::RecognizerKind;
use tasklib::Dof;

use super::fig12::{self, Fig12};
use super::{Outcome, Results, Space, joint, paper, task};
use crate::error::{Error, Result};

/// One piece of the report.
enum Block {
    Heading(String),
    Para(String),
    Table {
        head: Vec<String>,
        rows: Vec<Vec<String>>,
    },
    Image {
        file: String,
        alt: String,
    },
}

fn pct(x: f64) -> String {
    format!("{:.0} %", 100.0 * x)
}

fn blocks(r: &Results) -> Vec<Block> {
    let mut b = vec![
        Block::Heading("TaskMan experiments (the paper's Sec. V, in simulation)".into()),
        Block::Para(format!(
            "The DLR/HIT Hand II in simulation, 3-finger mode, a box on its tray; a panel of {} \
             synthetic operators (seeds {}; each with its own hand size, sensor gains, stroke \
             habits, thumb lead, tremor and noise), run seed {}. Task space runs the whole chain \
             (glove → HandyMan → master TaskMan → link datagrams → slave → the adapter's \
             task-space grasp); joint space maps the operator's calibrated glove angles directly \
             onto the hand's joints (the paper's ref. [3]).",
            r.panel.operators.len(),
            r.panel
                .operators
                .iter()
                .map(u64::to_string)
                .collect::<Vec<_>>()
                .join(", "),
            r.panel.seed
        )),
    ];
    if let Some(t3) = &r.table3 {
        b.push(Block::Heading(
            "Table III: success and failure rates".into(),
        ));
        b.push(Block::Para(format!(
            "{} attempts per DoF and space, alternately positive and negative, the operators in \
             turn; each a fresh grasp and one stroke of {:.0} % of a full one, then holding \
             still. Task space: a success moved the object at least 80 % of the command the right \
             way with the other DoF of its kind under 10 %; a false movement is another \
             manipulation moving the object (≥ 1 mm or 1°) or unintended motion over 10 %. Joint \
             space commands no amount: a success moved the object at least {} mm or ° the intended \
             way, cleanly; the wrong way is a false movement. Measured (paper).",
            r.panel.attempts,
            task::STROKE * 100.0,
            joint::JOINT_MOVED
        )));
        let mut head = vec!["DoF".to_string(), "space".to_string()];
        head.extend(Outcome::ALL.iter().map(|o| o.heading().to_string()));
        let mut rows = Vec::new();
        for dof in Dof::ALL {
            for space in Space::ALL {
                let f = t3.fractions(space, dof);
                let p = paper::table3(space, dof);
                let mut row = vec![dof.code().to_string(), space.words().to_string()];
                row.extend((0..4).map(|i| format!("{} ({:.0} %)", pct(f[i]), p[i])));
                rows.push(row);
            }
        }
        b.push(Block::Table { head, rows });
        b.push(Block::Image {
            file: "table3_success.png".into(),
            alt: "Success per DoF, task vs joint space, beside the paper's".into(),
        });
        b.push(Block::Para(format!(
            "Which manipulation HandyMan recognized (the one with the largest stroke) for each \
             intended one, task space; `none`: no stroke commanded anything. The robust \
             recognizer through the whole chain recognized the intended one in {}; the paper's \
             Eq. 1 on the same glove traces (HandyMan and the master alone, the DoF whose \
             command peaked highest) in {}.",
            pct(t3.recognition_rate(RecognizerKind::Robust)),
            pct(t3.recognition_rate(RecognizerKind::Paper)),
        )));
        b.push(Block::Image {
            file: "confusion.png".into(),
            alt: "Confusion matrix, robust recognizer: recognized vs intended manipulation".into(),
        });
        b.push(Block::Image {
            file: "confusion_paper.png".into(),
            alt: "Confusion matrix, the paper's Eq. 1 on the same traces".into(),
        });
    }
    if let Some(t4) = &r.table4 {
        b.push(Block::Heading(
            "Table IV: maximum attained range of motion".into(),
        ));
        b.push(Block::Para(format!(
            "Each operator pushes the grasped object as far as it goes one way ({} full \
             strokes), then from a fresh grasp the other way; the range is the span between the \
             two furthest displacements while held, the table's the largest over the panel. The \
             subjective difficulty is the paper's (not measured).",
            task::RANGE_STROKES
        )));
        let head = [
            "DoF",
            "space",
            "max range",
            "panel mean",
            "paper",
            "paper's difficulty",
        ]
        .map(String::from)
        .to_vec();
        let mut rows = Vec::new();
        for dof in Dof::ALL {
            for space in Space::ALL {
                let u = dof.unit();
                rows.push(vec![
                    dof.code().to_string(),
                    space.words().to_string(),
                    format!("{:.1} {u}", t4.max_range(space, dof)),
                    format!("{:.1} {u}", t4.mean_range(space, dof)),
                    format!("{} {u}", paper::table4_range(space, dof)),
                    paper::table4_difficulty(space, dof).to_string(),
                ]);
            }
        }
        b.push(Block::Table { head, rows });
        b.push(Block::Image {
            file: "table4_range.png".into(),
            alt: "Range per DoF, task vs joint space, beside Table IV".into(),
        });
    }
    if let Some(f) = &r.fig12 {
        fig12_blocks(f, &mut b);
    }
    b
}

fn fig12_blocks(f: &Fig12, b: &mut Vec<Block>) {
    b.push(Block::Heading(
        "Fig. 12: drift over ten X-translate cycles".into(),
    ));
    b.push(Block::Para(format!(
        "Each operator performs {} full-range 3-finger X-translate cycles (out and back) through \
         HandyMan; the drift is the largest |Y-rotate| command as a share of its range. The \
         paper: {}.",
        fig12::CYCLES,
        paper::FIG12
    )));
    let head = [
        "recognizer",
        "worst drift",
        "panel mean",
        "largest X-translate",
        "paper",
    ]
    .map(String::from)
    .to_vec();
    let mean = |runs: &[fig12::DriftRun]| {
        runs.iter().map(fig12::DriftRun::drift_pct).sum::<f32>() / runs.len().max(1) as f32
    };
    let xt = |runs: &[fig12::DriftRun]| runs.iter().map(|r| r.max_xt).fold(0.0, f32::max);
    let rows = vec![
        vec![
            "paper (Eq. 1)".to_string(),
            format!("{:.1} %", Fig12::max_drift_pct(&f.paper)),
            format!("{:.1} %", mean(&f.paper)),
            format!("{:.1} mm", xt(&f.paper)),
            format!("{:.0} %", paper::FIG12_PAPER_DRIFT_PCT),
        ],
        vec![
            "robust".to_string(),
            format!("{:.1} %", Fig12::max_drift_pct(&f.robust)),
            format!("{:.1} %", mean(&f.robust)),
            format!("{:.1} mm", xt(&f.robust)),
            "—".to_string(),
        ],
    ];
    b.push(Block::Table { head, rows });
    b.push(Block::Image {
        file: "fig12_drift.png".into(),
        alt: "X-translate and Y-rotate commands over ten cycles, both recognizers".into(),
    });
}

fn markdown(blocks: &[Block], files: &[String]) -> String {
    let mut s = String::new();
    for (i, b) in blocks.iter().enumerate() {
        match b {
            Block::Heading(h) => {
                let _ = writeln!(s, "{} {h}\n", if i == 0 { "#" } else { "##" });
            }
            Block::Para(p) => {
                let _ = writeln!(s, "{p}\n");
            }
            Block::Table { head, rows } => {
                let _ = writeln!(s, "| {} |", head.join(" | "));
                let _ = writeln!(s, "|{}", "---|".repeat(head.len()));
                for r in rows {
                    let _ = writeln!(s, "| {} |", r.join(" | "));
                }
                s.push('\n');
            }
            Block::Image { file, alt } => {
                let svg = file.replace(".png", ".svg");
                let _ = writeln!(s, "![{alt}]({file}) ([SVG]({svg}))\n");
            }
        }
    }
    let _ = writeln!(s, "## Files\n");
    for f in files {
        let _ = writeln!(s, "- [{f}]({f})");
    }
    s
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

fn html(blocks: &[Block], files: &[String]) -> String {
    let mut s = String::from(
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\
         <title>TaskMan experiments</title><style>body{font-family:sans-serif;max-width:60em;\
         margin:auto;padding:1em}table{border-collapse:collapse}td,th{border:1px solid #bbb;\
         padding:.2em .6em;text-align:right}td:first-child,td:nth-child(2){text-align:left}\
         img{max-width:100%}</style></head><body>\n",
    );
    for (i, b) in blocks.iter().enumerate() {
        match b {
            Block::Heading(h) => {
                let tag = if i == 0 { "h1" } else { "h2" };
                let _ = writeln!(s, "<{tag}>{}</{tag}>", esc(h));
            }
            Block::Para(p) => {
                let _ = writeln!(s, "<p>{}</p>", esc(p));
            }
            Block::Table { head, rows } => {
                s.push_str("<table><tr>");
                for h in head {
                    let _ = write!(s, "<th>{}</th>", esc(h));
                }
                s.push_str("</tr>\n");
                for r in rows {
                    s.push_str("<tr>");
                    for c in r {
                        let _ = write!(s, "<td>{}</td>", esc(c));
                    }
                    s.push_str("</tr>\n");
                }
                s.push_str("</table>\n");
            }
            Block::Image { file, alt } => {
                let svg = file.replace(".png", ".svg");
                let _ = writeln!(
                    s,
                    "<p><img src=\"{}\" alt=\"{}\"> (<a href=\"{}\">SVG</a>)</p>",
                    esc(file),
                    esc(alt),
                    esc(&svg)
                );
            }
        }
    }
    s.push_str("<h2>Files</h2><ul>\n");
    for f in files {
        let _ = writeln!(s, "<li><a href=\"{0}\">{0}</a></li>", esc(f));
    }
    s.push_str("</ul></body></html>\n");
    s
}

/// Writes `dir/report.md` and `dir/report.html` (listing `files`, the other outputs);
/// returns their paths.
pub fn write(results: &Results, dir: &Path, files: &[PathBuf]) -> Result<Vec<PathBuf>> {
    let names: Vec<String> = files
        .iter()
        .filter_map(|p| p.file_name())
        .map(|n| n.to_string_lossy().into_owned())
        .collect();
    let b = blocks(results);
    let mut out = Vec::new();
    for (name, text) in [
        ("report.md", markdown(&b, &names)),
        ("report.html", html(&b, &names)),
    ] {
        let path = dir.join(name);
        std::fs::write(&path, text).map_err(|source| Error::Io {
            path: path.clone(),
            source,
        })?;
        out.push(path);
    }
    Ok(out)
}
