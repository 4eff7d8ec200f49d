//! The grasp-and-hold benchmark scene (`taskman bench sim --scene grasp3`) on a workcell: the
//! hand's adapter closes the `mode` grasp on the box from its tray until the task frame
//! latches (at most [`GRASP_TIMEOUT`]), then the hand holds it under gravity — the tray away —
//! for the scene's seconds, timed. Slip is the object's motion relative to the palm (the hand
//! is fixed) over the last 4 s of the hold; dropped is what the tracker measured.

use engine::scenes::{GravityDir, Scene, SceneParams, SceneReport, StepTimer};
use tasklib::adapter::TaskInput;
use tasklib::state::SlaveState;

use crate::cell::{CONTROL_PERIOD, Gravity, Workcell, WorkcellConfig};
use crate::error::{Error, Result};
use crate::object::ObjectKind;

/// Longest the grasp may take to latch (s).
pub const GRASP_TIMEOUT: f64 = 3.0;
/// The window slip is measured over (s).
pub const SLIP_WINDOW: f64 = 4.0;

/// Runs the grasp-and-hold scene of `params` (its `scene` must be [`Scene::Grasp3`]) on the
/// workcell `config` describes (its object and gravity are the scene's: a box, `params`'
/// gravity direction).
pub fn grasp_hold(config: &WorkcellConfig, params: &SceneParams) -> Result<SceneReport> {
    if params.scene != Scene::Grasp3 {
        return Err(Error::Setting {
            field: "scene",
            message: "the workcell runs the grasp3 scene (the hand scene runs on a bare hand)"
                .into(),
        });
    }
    if !(params.seconds.is_finite() && params.seconds > 0.0 && params.seconds <= 3600.0) {
        return Err(Error::Setting {
            field: "seconds",
            message: format!("{} must be in (0, 3600]", params.seconds),
        });
    }
    let mut cell = Workcell::new(WorkcellConfig {
        object: ObjectKind::Box,
        gravity: match params.gravity {
            GravityDir::Down => Gravity::On,
            GravityDir::Sideways => Gravity::Sideways,
        },
        physics_dt: params.dt,
        ..config.clone()
    })?;
    let grasp = TaskInput {
        state: SlaveState::Grasp(config.mode),
        targets: [0.0; 6],
    };
    let cycles = |s: f64| (s / CONTROL_PERIOD).round() as usize;
    for _ in 0..cycles(GRASP_TIMEOUT) {
        cell.cycle(&grasp)?;
        if cell.task_frame().is_some() {
            break;
        }
    }
    if cell.task_frame().is_none() {
        return Err(Error::Setting {
            field: "grasp",
            message: format!(
                "the {} grasp did not latch within {GRASP_TIMEOUT} s",
                config.mode
            ),
        });
    }
    let steps = cell.steps_per_cycle() as u64;
    let mut timer = StepTimer::default();
    let hold = |cell: &mut Workcell, n: usize, timer: &mut StepTimer| -> Result<()> {
        let mut result = Ok(());
        timer.time(steps * n as u64, || {
            for _ in 0..n {
                if let Err(e) = cell.cycle(&grasp) {
                    result = Err(e);
                    return;
                }
            }
        });
        if let Some(sim) = cell.sim() {
            timer.note_coupling(sim.max_coupling_error());
        }
        result
    };
    let window = params.seconds.min(SLIP_WINDOW);
    hold(&mut cell, cycles(params.seconds - window), &mut timer)?;
    let before = cell.object_pose();
    hold(&mut cell, cycles(window), &mut timer)?;
    let after = cell.object_pose();
    let slip = match (before, after) {
        (Some(a), Some(b)) => f64::from((b.translation - a.translation).length()) * 1e3,
        _ => f64::NAN,
    };
    let dropped = cell.object().is_none_or(|o| o.drops > 0 || !o.held);
    let sim = cell.sim().ok_or(Error::NoSimulation("nothing to report"))?;
    let mut report = timer.report(
        Scene::Grasp3,
        sim,
        params.dt,
        params.gravity,
        Some((slip, dropped)),
    );
    report.hold = cell.object_id().and_then(|id| sim.hold_state(id));
    Ok(report)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_hand_scene_is_not_the_workcells() {
        let e = grasp_hold(
            &WorkcellConfig::default(),
            &SceneParams {
                scene: Scene::Hand,
                ..SceneParams::default()
            },
        )
        .unwrap_err();
        assert!(e.to_string().contains("grasp3"), "{e}");
    }
}
