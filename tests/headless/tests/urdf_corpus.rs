//! Every hand listed in `$TASKMAN_HAND_CORPUS/MANIFEST.json` loads with the manifest's counts,
//! holds a pose for 2 s under PD control with no NaN and a bounded joint error, and keeps its
//! mimic couplings exact.
//!
//! CI sets `TASKMAN_HAND_CORPUS=../shared/hands` (relative to the workspace root). Unset, the
//! test says so and passes: the corpus is third-party test data that is never copied here.

#![allow(clippy::unwrap_used, clippy::expect_used)] // test code: a panic is a failure report

use std::collections::BTreeMap;
use std::path::Path;

use engine::report::UrdfReport;
use engine::urdf::{LoadOptions, load_file};
use engine::{Impedance, Sim, SimConfig};

/// Joint position error allowed after 2 s of holding (rad for hinges, m for sliders).
const HOLD_BOUND_RAD: f32 = 0.05;
const HOLD_BOUND_M: f32 = 0.005;
/// Mimic coupling error allowed at any step (rad or m).
const MIMIC_BOUND: f32 = 1e-3;

use headless::corpus_dir;

fn manifest(dir: &Path) -> Vec<serde_json::Value> {
    let text = std::fs::read_to_string(dir.join("MANIFEST.json")).expect("MANIFEST.json");
    serde_json::from_str(&text).expect("manifest JSON")
}

fn counts(v: &serde_json::Value) -> BTreeMap<String, usize> {
    v.as_object()
        .map(|m| {
            m.iter()
                .map(|(k, v)| (k.clone(), v.as_u64().unwrap_or(0) as usize))
                .collect()
        })
        .unwrap_or_default()
}

#[test]
fn corpus_hands_load_with_manifest_counts_and_hold_a_pose() {
    let Some(dir) = corpus_dir() else {
        println!("skipped: TASKMAN_HAND_CORPUS is not set (CI sets it to ../shared/hands)");
        return;
    };
    let entries = manifest(&dir);
    assert!(!entries.is_empty(), "empty manifest in {}", dir.display());
    for e in &entries {
        let rel = e["urdf"].as_str().expect("urdf field");
        let path = dir.join(rel);
        let model =
            load_file(&path, &LoadOptions::default()).unwrap_or_else(|err| panic!("{rel}: {err}"));
        let r = UrdfReport::new(&model);
        assert_eq!(
            r.robot,
            e["robot"].as_str().unwrap_or(""),
            "{rel}: robot name"
        );
        assert_eq!(
            r.links as u64,
            e["links"].as_u64().unwrap_or(0),
            "{rel}: links"
        );
        assert_eq!(
            r.joints as u64,
            e["joints"].as_u64().unwrap_or(0),
            "{rel}: joints"
        );
        assert_eq!(
            r.joint_types,
            counts(&e["joint_types"]),
            "{rel}: joint types"
        );
        assert_eq!(
            r.dof as u64,
            e["dof_independent"].as_u64().unwrap_or(0),
            "{rel}: dof"
        );
        assert_eq!(r.visual, counts(&e["visual"]), "{rel}: visual shapes");
        assert_eq!(
            r.collision,
            counts(&e["collision"]),
            "{rel}: collision shapes"
        );
        let mimic: Vec<(String, String, f32, f32)> = e["mimic"]
            .as_array()
            .map(|a| {
                a.iter()
                    .map(|m| {
                        let num = |k: &str| {
                            m[k].as_str()
                                .and_then(|s| s.parse().ok())
                                .unwrap_or(f32::NAN)
                        };
                        (
                            m["joint"].as_str().unwrap_or("").to_string(),
                            m["leader"].as_str().unwrap_or("").to_string(),
                            num("multiplier"),
                            num("offset"),
                        )
                    })
                    .collect()
            })
            .unwrap_or_default();
        let mut got: Vec<_> = r
            .mimic
            .iter()
            .map(|m| (m.joint.clone(), m.leader.clone(), m.multiplier, m.offset))
            .collect();
        let mut want = mimic;
        got.sort_by(|a, b| a.0.cmp(&b.0));
        want.sort_by(|a, b| a.0.cmp(&b.0));
        assert_eq!(got, want, "{rel}: mimic couplings");
        let (hold, mimic) = hold_pose(rel, &model);
        println!(
            "{rel}: ok ({} links, {} DoF, {} mimic; worst hold error {hold:.2e}, mimic error {mimic:.2e})",
            r.links,
            r.dof,
            r.mimic.len()
        );
    }
}

/// Returns the worst joint error after the hold and the worst mimic error seen.
fn hold_pose(rel: &str, model: &engine::HandModel) -> (f32, f32) {
    let mut sim = Sim::new(model, &SimConfig::default()).unwrap_or_else(|e| panic!("{rel}: {e}"));
    let n = sim.dof_info().len();
    let mut targets = Vec::with_capacity(n);
    for i in 0..n {
        let j = sim.dof_info()[i].clone();
        let prismatic = model.joints[model.joint_index(&j.name).expect("joint")].is_prismatic();
        let target = if j.lower.is_finite() && j.upper.is_finite() {
            j.lower + 0.3 * (j.upper - j.lower)
        } else {
            0.3
        };
        let (k, d) = if prismatic {
            (2000.0, 20.0)
        } else {
            (20.0, 0.2)
        };
        sim.set_impedance(
            i,
            Impedance {
                target,
                stiffness: k,
                damping: d,
                max_effort: 1e3,
            },
        )
        .expect("command");
        targets.push((target, prismatic, j.name));
    }
    let mut worst_mimic = 0.0f32;
    for _ in 0..2000 {
        sim.step(0.001);
        worst_mimic = worst_mimic.max(sim.max_coupling_error());
    }
    assert!(!sim.has_non_finite_state(), "{rel}: NaN/inf in the state");
    let mut worst_hold = 0.0f32;
    for (i, (target, prismatic, name)) in targets.iter().enumerate() {
        let s = sim.joint_state(i);
        let bound = if *prismatic {
            HOLD_BOUND_M
        } else {
            HOLD_BOUND_RAD
        };
        worst_hold = worst_hold.max((s.position - target).abs());
        assert!(
            (s.position - target).abs() <= bound,
            "{rel}: joint {name} at {} for target {target} (bound {bound})",
            s.position
        );
        assert!(
            s.velocity.abs() < 1.0,
            "{rel}: joint {name} still moving ({})",
            s.velocity
        );
    }
    assert!(
        worst_mimic <= MIMIC_BOUND,
        "{rel}: mimic error {worst_mimic} > {MIMIC_BOUND}"
    );
    (worst_hold, worst_mimic)
}

/// World-frame bounding box of every link's visual meshes.
fn visual_boxes(model: &engine::HandModel) -> Vec<(String, [f32; 6])> {
    let mut out = Vec::new();
    for l in &model.links {
        let mut lo = [f32::MAX; 3];
        let mut hi = [f32::MIN; 3];
        for s in &l.visuals {
            if let engine::model::Geometry::Mesh(m) = &s.geometry {
                for v in m.all_vertices() {
                    let p = s.origin.transform_point(v);
                    for k in 0..3 {
                        lo[k] = lo[k].min(p[k]);
                        hi[k] = hi[k].max(p[k]);
                    }
                }
            }
        }
        if lo[0] <= hi[0] {
            out.push((l.name.clone(), [lo[0], lo[1], lo[2], hi[0], hi[1], hi[2]]));
        }
    }
    out
}

/// The `_glb` variants of a hand place their visual meshes where the OBJ variants do: GLB node
/// transforms and URDF `scale` are applied.
#[test]
fn glb_visuals_match_obj_visuals() {
    let Some(dir) = corpus_dir() else {
        println!("skipped: TASKMAN_HAND_CORPUS is not set (CI sets it to ../shared/hands)");
        return;
    };
    let mut pairs = 0;
    for e in manifest(&dir) {
        let rel = e["urdf"].as_str().unwrap_or("");
        let Some(stem) = rel.strip_suffix("_glb.urdf") else {
            continue;
        };
        let obj = dir.join(format!("{stem}.urdf"));
        if !obj.is_file() {
            continue;
        }
        let a = load_file(&obj, &LoadOptions::default()).expect("obj variant");
        let b = load_file(&dir.join(rel), &LoadOptions::default()).expect("glb variant");
        let (ba, bb) = (visual_boxes(&a), visual_boxes(&b));
        assert_eq!(ba.len(), bb.len(), "{rel}: meshed links");
        let mut worst = 0.0f32;
        for ((na, xa), (nb, xb)) in ba.iter().zip(&bb) {
            assert_eq!(na, nb);
            for k in 0..6 {
                worst = worst.max((xa[k] - xb[k]).abs());
            }
        }
        println!(
            "{rel}: {} meshed links, worst bounding-box difference {worst:.2e} m",
            ba.len()
        );
        assert!(
            worst < 1e-3,
            "{rel}: GLB visuals differ from OBJ visuals by {worst} m"
        );
        pairs += 1;
    }
    assert!(pairs > 0, "no OBJ/GLB pairs in the corpus");
}
