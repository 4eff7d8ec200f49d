//! Every hand of `$TASKMAN_HAND_CORPUS/MANIFEST.json` through `check-urdf --verify`'s
//! verification: each kept task passes again as the scenario a user would run for it
//! (`taskman scenario --tasks "GRASP3,3:XTP:5mm"`: a fresh grasp, then the task; a grasp
//! after a grasp–release), and the verification of all 17 hands runs without error. The
//! re-run repeats the verification's first stroke in a workcell built the way the scenario
//! builds its own, so it checks that the two agree (same scene, same judgement, deterministic
//! on every core), not that the task works more widely. That harder measure — how many kept
//! manipulations still pass a third round out and back, one more than the verification runs —
//! is printed with the hand × task-family table, not asserted (all of them: the right Allegro
//! 22 of 22, the left 21 of 21, the D'Claw 12 of 12).
//!
//! Unset, the test says so and passes (the corpus is third-party data, never copied here).

#![allow(clippy::unwrap_used, clippy::expect_used)] // test code: a panic is a failure report

use std::collections::BTreeMap;
use std::time::Instant;

use headless::corpus_dir;
use tasklib::adapter::TaskSupport;
use tasklib::gesture::GraspKind;
use tasklib::{FingerMode, Gesture};
use taskman::scenario::verify::PROBE_MM;
use taskman::scenario::{DirectSlave, TaskStep, run_steps, verify};
use workcell::{ObjectKind, Workcell, WorkcellConfig};

/// The family a task belongs to in the table.
fn family(task: Gesture) -> Option<&'static str> {
    Some(match task {
        Gesture::Grasp(k) => match k.mode() {
            Some(FingerMode::Two) => "grasp2",
            Some(FingerMode::Three) => "grasp3",
            Some(FingerMode::Five) => "grasp5",
            None => "pistol",
        },
        Gesture::Manipulate { mode, .. } => match mode {
            FingerMode::Two => "manip2",
            FingerMode::Three => "manip3",
            FingerMode::Five => "manip5",
        },
        Gesture::Trigger(_) => "pistol",
        _ => return None,
    })
}

const FAMILIES: [&str; 7] = [
    "grasp2", "grasp3", "grasp5", "manip2", "manip3", "manip5", "pistol",
];

fn step(task: Gesture, amount: f32) -> TaskStep {
    TaskStep { task, amount }
}

/// The sequence that runs `task` once more (last), and the scene it needs: after its grasp
/// (`rounds` = 0), or after `rounds` times out and back.
fn sequence(task: Gesture, rounds: usize) -> Option<(FingerMode, ObjectKind, Vec<TaskStep>)> {
    let pistol = Gesture::Grasp(GraspKind::Pistol);
    Some(match task {
        Gesture::Manipulate { mode, manip } => {
            let amount = PROBE_MM * manip.dir.sign();
            let back = Gesture::Manipulate {
                mode,
                manip: manip.opposite(),
            };
            let mut steps = vec![step(Gesture::Grasp(mode.grasp()), 0.0)];
            for _ in 0..rounds {
                steps.push(step(task, amount));
                steps.push(step(back, -amount));
            }
            steps.push(step(task, amount));
            (mode, ObjectKind::Auto, steps)
        }
        Gesture::Grasp(k) => match k.mode() {
            Some(mode) => {
                let grasp = step(task, 0.0);
                let release = step(Gesture::Standby, 0.0);
                (mode, ObjectKind::Auto, vec![grasp, release, grasp])
            }
            None => (FingerMode::Five, ObjectKind::Pistol, vec![step(task, 0.0)]),
        },
        Gesture::Trigger(_) => (
            FingerMode::Five,
            ObjectKind::Pistol,
            vec![step(pistol, 0.0), step(task, 0.0)],
        ),
        _ => return None,
    })
}

/// Runs [`sequence`]`(task, rounds)` in a fresh workcell; the last step must succeed.
fn passes_again(
    model: &engine::HandModel,
    hand: &str,
    task: Gesture,
    rounds: usize,
) -> Result<(), String> {
    let Some((mode, object, steps)) = sequence(task, rounds) else {
        return Ok(());
    };
    let config = WorkcellConfig {
        hand: hand.to_string(),
        object,
        mode,
        ..WorkcellConfig::default()
    };
    let cell = Workcell::with_model(model.clone(), config).map_err(|e| e.to_string())?;
    let results = run_steps(&mut DirectSlave::new(cell), &steps);
    // Every grasp that holds was assigned its mode's fingers.
    for (r, s) in results.iter().zip(&steps) {
        if let (true, Gesture::Grasp(_)) = (r.success, s.task)
            && r.fingers_assigned != Some(mode.fingers())
        {
            return Err(format!(
                "{}: {} fingers assigned for a {mode}-finger grasp",
                r.task,
                r.fingers_assigned.unwrap_or(0)
            ));
        }
    }
    let (last, before) = results.split_last().ok_or("no steps ran")?;
    if last.success {
        return Ok(());
    }
    let before: Vec<String> = before
        .iter()
        .map(|r| format!("{} {}", r.task, if r.success { "ok" } else { "failed" }))
        .collect();
    Err(format!(
        "{} (after {}): {}",
        last.task,
        before.join(", "),
        last.note.as_deref().unwrap_or("failed")
    ))
}

#[test]
fn what_verification_keeps_works_again_on_every_corpus_hand() {
    let Some(dir) = corpus_dir() else {
        println!("skipped: TASKMAN_HAND_CORPUS is not set (CI sets it to ../shared/hands)");
        return;
    };
    let text = std::fs::read_to_string(dir.join("MANIFEST.json")).expect("MANIFEST.json");
    let entries: Vec<serde_json::Value> = serde_json::from_str(&text).expect("manifest JSON");
    let mut table = Vec::new();
    let mut failures = Vec::new();
    for e in &entries {
        let rel = e["urdf"].as_str().expect("urdf field");
        let hand = dir.join(rel).to_string_lossy().into_owned();
        let model = engine::builtin::load_hand(&hand, &Default::default()).expect(rel);
        let adapter = workcell::hand::adapter_for(&hand, &model, None).expect(rel);
        let declared: Vec<TaskSupport> = adapter.supported_tasks();
        let base = WorkcellConfig {
            hand: hand.clone(),
            ..WorkcellConfig::default()
        };
        let t0 = Instant::now();
        let v = verify(&model, &base, &declared, &mut |_, _, _| {}).expect(rel);
        let seconds = t0.elapsed().as_secs_f64();
        let mut row: BTreeMap<&str, (usize, usize)> = BTreeMap::new();
        let (mut kept, mut third_round) = (0, 0);
        for s in &declared {
            let Some(f) = family(s.task) else { continue };
            let cell = row.entry(f).or_default();
            if v.verdicts.get(&s.code()).is_some_and(|d| d.ok) {
                cell.0 += 1;
                if let Err(why) = passes_again(&model, &hand, s.task, 0) {
                    failures.push(format!("{rel}: {} verified, then failed: {why}", s.code()));
                }
                if matches!(s.task, Gesture::Manipulate { .. }) {
                    kept += 1;
                    third_round += usize::from(passes_again(&model, &hand, s.task, 2).is_ok());
                }
            } else {
                cell.1 += 1;
            }
        }
        table.push((rel.to_string(), row, seconds, (third_round, kept)));
    }
    println!(
        "hand × task family: verified/refused (verification wall time; kept manipulations \
         that pass a third round)"
    );
    println!(
        "{:<48}{}",
        "hand",
        FAMILIES.map(|f| format!("{f:>8}")).join("")
    );
    for (rel, row, seconds, (third, kept)) in &table {
        let cells: Vec<String> = FAMILIES
            .iter()
            .map(|f| {
                let (ok, no) = row.get(f).copied().unwrap_or_default();
                format!("{:>8}", format!("{ok}/{no}"))
            })
            .collect();
        println!(
            "{rel:<48}{}  ({seconds:.1} s; {third} of {kept})",
            cells.join("")
        );
    }
    assert!(failures.is_empty(), "{failures:#?}");
}
