//! Verifying what a hand declares (`taskman check-urdf --verify`, the Hand panel): every task
//! the hand's adapter declares is run in a fresh workcell — a grasp is closed, released and
//! closed again; a manipulation is a fresh grasp, then a small command ([`PROBE_MM`] /
//! [`PROBE_DEG`]), back, and the command once more; the pistol grip squeezes and releases the
//! trigger of the tool — and kept only when it measurably did what it asked every time.

use std::collections::BTreeMap;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::mpsc;

use engine::HandModel;
use serde::Serialize;
use tasklib::adapter::TaskSupport;
use tasklib::gesture::{GraspKind, Trigger};
use tasklib::{FingerMode, Gesture};
use workcell::{ObjectKind, Workcell, WorkcellConfig};

use super::direct::DirectSlave;
use super::measure::TaskResult;
use super::run::run_steps;
use super::steps::TaskStep;
use crate::error::Result;

/// The translation a manipulation is verified with (mm).
pub const PROBE_MM: f32 = 5.0;
/// The rotation a manipulation is verified with (degrees).
pub const PROBE_DEG: f32 = 5.0;

/// What running one declared task measured.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Verdict {
    /// Whether the task did what it asked.
    pub ok: bool,
    /// Motion along/about the commanded DoF (mm or deg), the trigger's travel (mm) for a
    /// pistol task, 0 for a grasp.
    pub achieved: f32,
    /// `mm`, `deg`, or empty.
    pub unit: &'static str,
    /// `achieved / commanded` for a manipulation; `null` otherwise.
    pub reached: Option<f32>,
    /// Whether the adapter reported the grasp's workspace limit during the task.
    pub workspace_limit: bool,
    /// Largest motion in the other controlled DoF of the same kind (mm or deg).
    pub unintended: f32,
    /// What happened, in words.
    pub note: String,
}

/// The hand's declaration and what verifying it found.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Verification {
    /// Per declared task code, the verdict.
    pub verdicts: BTreeMap<String, Verdict>,
}

impl Verification {
    /// The declared tasks that were verified, in `declared` order.
    pub fn verified<'a>(
        &'a self,
        declared: &'a [TaskSupport],
    ) -> impl Iterator<Item = String> + 'a {
        declared
            .iter()
            .filter(|s| s.is_supported())
            .map(TaskSupport::code)
            .filter(|c| self.verdicts.get(c).is_some_and(|v| v.ok))
    }

    /// The declared tasks that failed verification, with the measured reason.
    pub fn failed(&self) -> impl Iterator<Item = (&String, &Verdict)> {
        self.verdicts.iter().filter(|(_, v)| !v.ok)
    }
}

/// One run of steps in a fresh workcell: the config for it and the tasks it verifies.
struct Probe {
    mode: FingerMode,
    object: ObjectKind,
    steps: Vec<TaskStep>,
    /// Index into `steps` of each task this probe verifies, and its code.
    judged: Vec<(usize, String)>,
}

/// The probes that verify `declared` (grasps first, so a manipulation whose grasp fails is
/// told so without running).
fn probes(declared: &[TaskSupport]) -> Vec<Probe> {
    let step = |task: Gesture, amount: f32| TaskStep { task, amount };
    let supported: Vec<Gesture> = declared
        .iter()
        .filter(|s| s.is_supported())
        .map(|s| s.task)
        .collect();
    let mut out = Vec::new();
    for g in &supported {
        match *g {
            Gesture::Grasp(GraspKind::Pistol) => {
                let squeeze = Gesture::Trigger(Trigger::Squeeze);
                let release = Gesture::Trigger(Trigger::Release);
                let mut judged = vec![(0, g.code())];
                for (i, t) in [(1, squeeze), (2, release)] {
                    if supported.contains(&t) {
                        judged.push((i, t.code()));
                    }
                }
                out.push(Probe {
                    mode: FingerMode::Five,
                    object: ObjectKind::Pistol,
                    steps: vec![step(*g, 0.0), step(squeeze, 0.0), step(release, 0.0)],
                    judged,
                });
            }
            Gesture::Grasp(k) => {
                let Some(mode) = k.mode() else { continue };
                // Closed, released and closed again: a grasp that works once only is no use.
                out.push(Probe {
                    mode,
                    object: ObjectKind::Auto,
                    steps: vec![
                        step(*g, 0.0),
                        step(Gesture::Standby, 0.0),
                        step(*g, 0.0),
                        step(Gesture::Standby, 0.0),
                    ],
                    judged: vec![(0, g.code())],
                });
            }
            _ => {}
        }
    }
    for g in &supported {
        if let Gesture::Manipulate { mode, manip } = *g {
            let amount = if manip.dof.is_rotation() {
                PROBE_DEG
            } else {
                PROBE_MM
            } * manip.dir.sign();
            // Out, back and out again: a task that works only once is no use to an operator.
            let back = Gesture::Manipulate {
                mode,
                manip: manip.opposite(),
            };
            out.push(Probe {
                mode,
                object: ObjectKind::Auto,
                steps: vec![
                    step(Gesture::Grasp(mode.grasp()), 0.0),
                    step(*g, amount),
                    step(back, -amount),
                    step(*g, amount),
                ],
                judged: vec![(1, g.code()), (3, g.code())],
            });
        }
    }
    out
}

fn verdict(r: &TaskResult) -> Verdict {
    let note = r.note.clone().unwrap_or_else(|| {
        if r.unit.is_empty() {
            "done".into()
        } else {
            format!(
                "moved {:.1} {} of {:.1}, unintended {:.1}",
                r.achieved, r.unit, r.commanded, r.unintended
            )
        }
    });
    // A grasp held by fewer than all of its fingers but one is not the grasp its mode names
    // (the thumb and two fingers of a five-finger hand are a 3-finger grasp).
    if let (true, Some(t), Some(n)) = (r.success, r.fingers_touching, r.fingers_assigned)
        && t + 1 < n
    {
        return Verdict {
            ok: false,
            achieved: r.achieved,
            unit: r.unit,
            reached: r.reached,
            workspace_limit: r.workspace_limit,
            unintended: r.unintended,
            note: format!(
                "held by only {t} of its {n} fingers, and a grasp in this mode needs all of them \
                 on the object but one ({note})"
            ),
        };
    }
    Verdict {
        ok: r.success && r.applicable,
        achieved: r.achieved,
        unit: r.unit,
        reached: r.reached,
        workspace_limit: r.workspace_limit,
        unintended: r.unintended,
        note,
    }
}

/// Records every task `p` verifies as failed, without running it, for `why`.
fn refuse(verdicts: &mut BTreeMap<String, Verdict>, p: &Probe, why: &str) {
    for (_, code) in &p.judged {
        verdicts.insert(
            code.clone(),
            Verdict {
                ok: false,
                achieved: 0.0,
                unit: "",
                reached: None,
                workspace_limit: false,
                unintended: 0.0,
                note: why.to_string(),
            },
        );
    }
}

/// One probe's run in its own fresh workcell: the results of its steps, or why there was no
/// scene for it.
fn run_probe(
    model: &HandModel,
    base: &WorkcellConfig,
    p: &Probe,
) -> std::result::Result<Vec<TaskResult>, String> {
    let config = WorkcellConfig {
        object: p.object,
        mode: p.mode,
        ..base.clone()
    };
    let cell = Workcell::with_model(model.clone(), config).map_err(|e| e.to_string())?;
    Ok(run_steps(&mut DirectSlave::new(cell), &p.steps))
}

/// Runs `probes` on every core (each in its own workcell: they are independent and each is
/// deterministic), calling `progress(finished, task)` as they finish; the results in probe
/// order.
fn run_all(
    model: &HandModel,
    base: &WorkcellConfig,
    probes: &[&Probe],
    progress: &mut dyn FnMut(usize, &str),
) -> Vec<std::result::Result<Vec<TaskResult>, String>> {
    let workers = std::thread::available_parallelism()
        .map_or(1, std::num::NonZeroUsize::get)
        .min(probes.len())
        .max(1);
    let next = AtomicUsize::new(0);
    let mut out: Vec<Option<std::result::Result<Vec<TaskResult>, String>>> =
        (0..probes.len()).map(|_| None).collect();
    std::thread::scope(|scope| {
        let (tx, rx) = mpsc::channel();
        for _ in 0..workers {
            let (tx, next) = (tx.clone(), &next);
            scope.spawn(move || {
                loop {
                    let i = next.fetch_add(1, Ordering::Relaxed);
                    let Some(p) = probes.get(i) else { break };
                    if tx.send((i, run_probe(model, base, p))).is_err() {
                        break;
                    }
                }
            });
        }
        drop(tx);
        for (finished, (i, r)) in rx.into_iter().enumerate() {
            let name = probes[i].judged.first().map_or("", |(_, c)| c.as_str());
            progress(finished + 1, name);
            out[i] = Some(r);
        }
    });
    out.into_iter()
        .map(|r| r.unwrap_or_else(|| Err("the probe did not run".into())))
        .collect()
}

/// Turns probe `p`'s `results` into verdicts for the tasks it verifies.
fn judge(verdicts: &mut BTreeMap<String, Verdict>, p: &Probe, results: &[TaskResult]) {
    for (i, code) in &p.judged {
        let mut v = verdict(&results[*i]);
        if *i == 0 {
            // A grasp moves nothing: what its task measured (a pistol's trigger) is not its.
            v.achieved = 0.0;
            v.unit = "";
        }
        // A grasp is verified by the whole close–release–close cycle.
        if *i == 0
            && p.object.is_plain()
            && let Some(bad) = results.iter().find(|r| !r.success)
            && v.ok
        {
            v.ok = false;
            v.note = format!(
                "{} in the grasp–release–grasp cycle failed: {}",
                bad.task,
                bad.note.as_deref().unwrap_or("no reason given")
            );
        }
        // A manipulation needs its grasp to have held first.
        if *i > 0
            && let Some(g) = results.first().filter(|g| !g.success)
        {
            v.ok = false;
            v.note = format!(
                "its grasp {} does not hold: {}",
                g.task,
                g.note.as_deref().unwrap_or("no reason given")
            );
        }
        // A task judged twice in its sequence must pass both times: the first failure
        // stands.
        if verdicts.get(code).is_some_and(|d: &Verdict| !d.ok) {
            continue;
        }
        if *i > 1 && !v.ok {
            v.note = format!("the second time, after going back: {}", v.note);
        }
        verdicts.insert(code.clone(), v);
    }
}

/// Runs every task `declared` supports on `model`, the hand of `base` (its object and mode
/// are set per probe), each probe in a fresh workcell, on every core — the grasps first, so a
/// manipulation whose grasp failed is told so without running — calling `progress(done,
/// total, task)` as probes finish.
pub fn verify(
    model: &HandModel,
    base: &WorkcellConfig,
    declared: &[TaskSupport],
    progress: &mut dyn FnMut(usize, usize, &str),
) -> Result<Verification> {
    let probes = probes(declared);
    let total = probes.len();
    let mut verdicts = BTreeMap::new();
    let mut done = 0;
    progress(0, total, "");
    let (grasps, manipulations): (Vec<&Probe>, Vec<&Probe>) = probes
        .iter()
        .partition(|p| p.judged.iter().any(|(i, _)| *i == 0));
    for phase in [grasps, manipulations] {
        let mut todo = Vec::with_capacity(phase.len());
        for p in phase {
            // A manipulation starts from its grasp: if that grasp failed, say so and skip it.
            let grasp = Gesture::Grasp(p.mode.grasp()).code();
            let failed = p
                .judged
                .iter()
                .all(|(i, _)| *i > 0)
                .then(|| {
                    verdicts
                        .get(&grasp)
                        .filter(|v: &&Verdict| !v.ok)
                        .map(|v| v.note.clone())
                })
                .flatten();
            match failed {
                Some(why) => {
                    refuse(
                        &mut verdicts,
                        p,
                        &format!("its grasp {grasp} does not hold: {why}"),
                    );
                    done += 1;
                }
                None => todo.push(p),
            }
        }
        let results = run_all(model, base, &todo, &mut |n, task| {
            progress(done + n, total, task);
        });
        for (p, r) in todo.iter().zip(results) {
            match r {
                Ok(results) => judge(&mut verdicts, p, &results),
                Err(e) => refuse(&mut verdicts, p, &format!("no scene for it: {e}")),
            }
        }
        done += todo.len();
    }
    progress(total, total, "");
    Ok(Verification { verdicts })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn support(codes: &[&str]) -> Vec<TaskSupport> {
        tasklib::adapter::slave_tasks()
            .map(|t| {
                if codes.contains(&t.code().as_str()) {
                    TaskSupport::supported(t)
                } else {
                    TaskSupport::refused(t, "not this hand")
                }
            })
            .collect()
    }

    #[test]
    fn each_declared_task_gets_one_probe_grasps_first() {
        let p = probes(&support(&[
            "GRASP3",
            "3:XTN",
            "3:ZRP",
            "GRASPPISTOL",
            "TRIGSQ",
        ]));
        let judged: Vec<&str> = p
            .iter()
            .flat_map(|p| p.judged.iter().map(|(_, c)| c.as_str()))
            .collect();
        assert_eq!(
            judged,
            [
                "GRASP3",
                "GRASPPISTOL",
                "TRIGSQ",
                "3:XTN",
                "3:XTN",
                "3:ZRP",
                "3:ZRP"
            ]
        );
        // A grasp closes, lets go and closes again; a manipulation is a small command from a
        // fresh grasp, signed by its direction, back and again; the pistol runs with the tool.
        assert_eq!(p[0].steps.len(), 4);
        assert_eq!(p[1].object, ObjectKind::Pistol);
        assert_eq!(p[2].steps[1].amount, -PROBE_MM);
        assert_eq!(p[2].steps[2].amount, PROBE_MM, "back the other way");
        assert_eq!(p[2].judged, [(1, "3:XTN".into()), (3, "3:XTN".into())]);
        assert_eq!(p[3].steps[1].amount, PROBE_DEG);
        assert!(
            probes(&support(&[])).is_empty(),
            "nothing declared, nothing run"
        );
    }
}
