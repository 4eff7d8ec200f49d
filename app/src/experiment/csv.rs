//! The experiments' CSVs: `table3.csv` (fractions per space and DoF, the paper's beside),
//! `table3_attempts.csv` (every attempt), `confusion.csv` (the robust recognizer through the
//! whole chain) and `confusion_paper.csv` (Eq. 1 on the same traces), `table4.csv` (the panel's
//! maximum and mean range, the paper's beside), `table4_operators.csv`, `fig12.csv` (each
//! run's drift) and `fig12_curves.csv` (the Δx commands over time).

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use handyman::recognizer::RecognizerKind;
use tasklib::Dof;
use tasklib::gesture::Manipulation;

use super::fig12::Fig12;
use super::{Outcome, Results, Space, paper};
use crate::error::{Error, Result};

/// A CSV field: quoted when it holds a comma, a quote or a line break.
fn field(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

fn put(dir: &Path, name: &str, text: &str, files: &mut Vec<PathBuf>) -> Result<()> {
    let path = dir.join(name);
    std::fs::write(&path, text).map_err(|source| Error::Io {
        path: path.clone(),
        source,
    })?;
    files.push(path);
    Ok(())
}

/// Writes the CSVs of what `results` holds into `dir`; returns their paths.
pub fn write(results: &Results, dir: &Path) -> Result<Vec<PathBuf>> {
    let mut files = Vec::new();
    if let Some(t3) = &results.table3 {
        let mut s = String::from("space,dof");
        for o in Outcome::ALL {
            let _ = write!(s, ",{}", o.key());
        }
        for o in Outcome::ALL {
            let _ = write!(s, ",paper_{}", o.key());
        }
        s.push('\n');
        for space in Space::ALL {
            for dof in Dof::ALL {
                let _ = write!(s, "{},{}", space.key(), dof.code());
                for f in t3.fractions(space, dof) {
                    let _ = write!(s, ",{f:.3}");
                }
                for p in paper::table3(space, dof) {
                    let _ = write!(s, ",{:.3}", p / 100.0);
                }
                s.push('\n');
            }
        }
        put(dir, "table3.csv", &s, &mut files)?;
        let mut s = String::from(
            "space,manipulation,operator,attempt,outcome,recognized,recognized_paper,achieved,unit,\
             note\n",
        );
        for a in &t3.attempts {
            let _ = writeln!(
                s,
                "{},{},{},{},{},{},{},{:.2},{},{}",
                a.space.key(),
                a.manip,
                a.operator,
                a.attempt,
                a.outcome.key(),
                a.recognized,
                a.recognized_paper,
                a.achieved,
                a.unit,
                field(&a.note)
            );
        }
        put(dir, "table3_attempts.csv", &s, &mut files)?;
        for (kind, name) in [
            (RecognizerKind::Robust, "confusion.csv"),
            (RecognizerKind::Paper, "confusion_paper.csv"),
        ] {
            let mut s = String::from("intended");
            for m in Manipulation::ALL {
                let _ = write!(s, ",{}", m.code());
            }
            s.push_str(",none\n");
            for (m, row) in Manipulation::ALL.iter().zip(t3.confusion(kind)) {
                s.push_str(m.code());
                for c in row {
                    let _ = write!(s, ",{c}");
                }
                s.push('\n');
            }
            put(dir, name, &s, &mut files)?;
        }
    }
    if let Some(t4) = &results.table4 {
        let mut s =
            String::from("space,dof,unit,max_range,mean_range,paper_range,paper_difficulty\n");
        for space in Space::ALL {
            for dof in Dof::ALL {
                let _ = writeln!(
                    s,
                    "{},{},{},{:.2},{:.2},{},{}",
                    space.key(),
                    dof.code(),
                    dof.unit(),
                    t4.max_range(space, dof),
                    t4.mean_range(space, dof),
                    paper::table4_range(space, dof),
                    paper::table4_difficulty(space, dof)
                );
            }
        }
        put(dir, "table4.csv", &s, &mut files)?;
        let mut s = String::from("space,dof,operator,positive,negative,span,unit\n");
        for r in &t4.ranges {
            let _ = writeln!(
                s,
                "{},{},{},{:.2},{:.2},{:.2},{}",
                r.space.key(),
                r.dof,
                r.operator,
                r.positive,
                r.negative,
                r.span(),
                r.unit
            );
        }
        put(dir, "table4_operators.csv", &s, &mut files)?;
    }
    if let Some(f) = &results.fig12 {
        write_fig12(f, dir, &mut files)?;
    }
    Ok(files)
}

fn write_fig12(f: &Fig12, dir: &Path, files: &mut Vec<PathBuf>) -> Result<()> {
    let runs = || f.paper.iter().chain(&f.robust);
    let mut s =
        String::from("recognizer,operator,max_yr_deg,yr_range_deg,drift_pct,max_xt_mm,end_xt_mm\n");
    for r in runs() {
        let _ = writeln!(
            s,
            "{},{},{:.3},{},{:.2},{:.2},{:.2}",
            r.recognizer,
            r.operator,
            r.max_yr,
            r.yr_range,
            r.drift_pct(),
            r.max_xt,
            r.end_xt
        );
    }
    put(dir, "fig12.csv", &s, files)?;
    let mut s = String::from("recognizer,operator,t");
    for d in Dof::ALL {
        let _ = write!(s, ",{}", d.code());
    }
    s.push('\n');
    for r in runs() {
        for (t, dx) in r.t.iter().zip(&r.dx) {
            let _ = write!(s, "{},{},{t:.3}", r.recognizer, r.operator);
            for v in dx {
                let _ = write!(s, ",{v:.3}");
            }
            s.push('\n');
        }
    }
    put(dir, "fig12_curves.csv", &s, files)
}
