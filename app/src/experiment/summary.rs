//! `summary.json`, for scripts: exactly
//! `table3.{task_space,joint_space}.<DoF>.{success,no_movement,false_movement,drop}`
//! (fractions of the attempts), `table4.{task_space,joint_space}.<DoF>.range` (deg or mm, the
//! panel's maximum) and `fig12.{paper,robust}.max_drift_pct` (the worst unintended Y-rotate
//! command as % of its range) — for the experiments that ran.

use std::path::{Path, PathBuf};

use serde_json::{Map, Value, json};
use tasklib::Dof;

use super::fig12::Fig12;
use super::{Outcome, Results, Space};
use crate::error::{Error, Result};

/// `x` rounded to `digits` decimals, as JSON (a non-finite value is 0).
fn num(x: f64, digits: i32) -> Value {
    let k = 10f64.powi(digits);
    let x = if x.is_finite() {
        (x * k).round() / k
    } else {
        0.0
    };
    json!(x)
}

/// The summary of `results` as JSON (see the module docs).
pub fn to_json(results: &Results) -> Value {
    let mut top = Map::new();
    if let Some(t3) = &results.table3 {
        let mut spaces = Map::new();
        for space in Space::ALL {
            let mut dofs = Map::new();
            for dof in Dof::ALL {
                let f = t3.fractions(space, dof);
                let classes: Map<String, Value> = Outcome::ALL
                    .iter()
                    .map(|o| (o.key().to_string(), num(f[o.index()], 4)))
                    .collect();
                dofs.insert(dof.code().into(), Value::Object(classes));
            }
            spaces.insert(space.key().into(), Value::Object(dofs));
        }
        top.insert("table3".into(), Value::Object(spaces));
    }
    if let Some(t4) = &results.table4 {
        let mut spaces = Map::new();
        for space in Space::ALL {
            let dofs: Map<String, Value> = Dof::ALL
                .iter()
                .map(|&d| {
                    let range = f64::from(t4.max_range(space, d));
                    (d.code().to_string(), json!({ "range": num(range, 2) }))
                })
                .collect();
            spaces.insert(space.key().into(), Value::Object(dofs));
        }
        top.insert("table4".into(), Value::Object(spaces));
    }
    if let Some(f) = &results.fig12 {
        let drift =
            |runs| json!({ "max_drift_pct": num(f64::from(Fig12::max_drift_pct(runs)), 2) });
        top.insert(
            "fig12".into(),
            json!({ "paper": drift(&f.paper), "robust": drift(&f.robust) }),
        );
    }
    Value::Object(top)
}

/// Writes `dir/summary.json`; returns its path.
pub fn write(results: &Results, dir: &Path) -> Result<PathBuf> {
    let path = dir.join("summary.json");
    let text = serde_json::to_string_pretty(&to_json(results))
        .map_err(|e| Error::Experiment(format!("the summary could not be encoded: {e}")))?;
    std::fs::write(&path, text + "\n").map_err(|source| Error::Io {
        path: path.clone(),
        source,
    })?;
    Ok(path)
}
