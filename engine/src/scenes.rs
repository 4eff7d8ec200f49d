//! Benchmark and test scenes shared by `taskman bench sim` and the end-to-end tests.
//!
//! - [`Scene::Hand`]: every joint follows a periodic pattern inside its limits.
//! - [`Scene::Grasp3`]: thumb, index and middle close on a 5 cm, 0.1 kg box (friction 1)
//!   with gravity off, then hold it under gravity; reports the slip of the box relative to
//!   the index fingertip over the last 4 s of the hold.
//!
//! World frame = palm frame at rest: fingers along +z, palmar side +x, index side +y.
//! Gravity "down" is −z (along the fingers, towards the wrist); "sideways" is −y (across them).

use std::time::Instant;

use serde::Serialize;

use crate::control::Impedance;
use crate::error::{Error, Result};
use crate::model::HandModel;
use crate::objects::ObjectSpec;
use crate::sim::{Sim, SimConfig};
use rapier3d::math::Vec3;

/// Which scene to run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Scene {
    /// All joints through a periodic pattern, no objects.
    Hand,
    /// Three-finger grasp and hold of a 5 cm box.
    Grasp3,
}

/// Gravity direction of a scene.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum GravityDir {
    /// −z, along the fingers.
    Down,
    /// −y, across the fingers.
    Sideways,
}

impl GravityDir {
    /// The gravity vector (m/s²).
    pub fn vector(self) -> Vec3 {
        match self {
            GravityDir::Down => Vec3::new(0.0, 0.0, -9.81),
            GravityDir::Sideways => Vec3::new(0.0, -9.81, 0.0),
        }
    }
}

/// Parameters of a scene run.
#[derive(Debug, Clone)]
pub struct SceneParams {
    /// The scene.
    pub scene: Scene,
    /// Duration: the hold time for `grasp3`, the whole run for `hand` (s).
    pub seconds: f64,
    /// Time step (s).
    pub dt: f32,
    /// Gravity direction.
    pub gravity: GravityDir,
}

impl Default for SceneParams {
    fn default() -> Self {
        Self {
            scene: Scene::Grasp3,
            seconds: 5.0,
            dt: 0.001,
            gravity: GravityDir::Down,
        }
    }
}

/// Result of a scene run (the JSON of `taskman bench sim`).
#[derive(Debug, Clone, Serialize)]
pub struct SceneReport {
    /// Scene name.
    pub scene: Scene,
    /// Hand (robot) name.
    pub hand: String,
    /// Time step (s).
    pub dt: f32,
    /// Gravity direction.
    pub gravity: GravityDir,
    /// Steps simulated.
    pub steps: u64,
    /// Simulated seconds.
    pub sim_seconds: f64,
    /// Wall-clock seconds spent stepping.
    pub wall_seconds: f64,
    /// Steps per wall-clock second.
    pub steps_per_s: f64,
    /// Simulated time per wall-clock time.
    pub real_time_factor: f64,
    /// Steps per second of this thread's CPU time (Linux; `null` elsewhere): unlike
    /// `steps_per_s`, unaffected by other processes competing for the cores.
    pub steps_per_cpu_s: Option<f64>,
    /// Box motion relative to the index fingertip over the last 4 s of the hold (mm); `null`
    /// for scenes without an object.
    pub slip_mm: Option<f64>,
    /// Whether the box was dropped; `null` for scenes without an object.
    pub object_dropped: Option<bool>,
    /// Largest mimic coupling error seen over the run (rad).
    pub max_coupling_error_rad: f64,
    /// Whether any state became NaN/inf.
    pub non_finite: bool,
    /// Independent DoF of the hand.
    pub dof: usize,
    /// Multibodies the hand was built from.
    pub multibodies: usize,
}

struct Timer {
    wall: f64,
    cpu: Option<f64>,
    steps: u64,
    max_coupling: f32,
}

/// CPU time of the calling thread (s) from Linux's `/proc/thread-self/schedstat`, if readable.
fn thread_cpu_seconds() -> Option<f64> {
    let s = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    let ns: f64 = s.split_whitespace().next()?.parse().ok()?;
    Some(ns * 1e-9)
}

impl Timer {
    fn run(&mut self, sim: &mut Sim, n: usize, dt: f32) {
        let c0 = thread_cpu_seconds();
        let t0 = Instant::now();
        for _ in 0..n {
            sim.step(dt);
            self.max_coupling = self.max_coupling.max(sim.max_coupling_error());
        }
        self.wall += t0.elapsed().as_secs_f64();
        if let (Some(a), Some(b)) = (c0, thread_cpu_seconds()) {
            self.cpu = Some(self.cpu.unwrap_or(0.0) + (b - a));
        }
        self.steps += n as u64;
    }
}

fn finger_dof(sim: &Sim, finger: &str) -> Vec<usize> {
    sim.dof_info()
        .iter()
        .enumerate()
        .filter(|(_, j)| j.name.starts_with(finger))
        .map(|(i, _)| i)
        .collect()
}

/// How far beyond the contact configuration the grasp targets lie, `[abduction, MCP, PIP]`
/// (rad), so each finger presses with `stiffness · overshoot`.
const GRASP_OVERSHOOT: [f32; 3] = [0.0, 0.3, 0.15];
/// Grasp stiffness (N·m/rad) and torque cap (N·m).
const GRASP_STIFFNESS: f32 = 2.0;
const GRASP_MAX_EFFORT: f32 = 0.6;
/// Grasp damping (N·m·s/rad): slows the approach so the impact on the box does not strain the
/// PIP/DIP coupling (0.02 gave 0.86 mrad of coupling error during closing, 0.1 gives 0.14).
const GRASP_DAMPING: f32 = 0.1;
/// Box centre at the start of `grasp3` (world = palm frame, metres): where the built-in hand's
/// thumb, index and middle caps touch it ([`crate::builtin::DLR_BOX_GRASP`]).
pub const GRASP3_BOX: [f32; 3] = crate::builtin::DLR_BOX_GRASP.centre;

/// Runs a scene on `model`.
pub fn run_scene(model: &HandModel, params: &SceneParams) -> Result<SceneReport> {
    if !(params.dt.is_finite() && params.dt > 0.0 && params.dt <= 0.05) {
        return Err(Error::Invalid(format!(
            "dt {} outside (0, 0.05] s",
            params.dt
        )));
    }
    if !(params.seconds.is_finite() && params.seconds > 0.0) {
        return Err(Error::Invalid(format!(
            "seconds {} must be positive",
            params.seconds
        )));
    }
    let dt = params.dt;
    let steps = |s: f64| (s / f64::from(dt)).round() as usize;
    let mut timer = Timer {
        wall: 0.0,
        cpu: None,
        steps: 0,
        max_coupling: 0.0,
    };
    let (mut sim, slip, dropped) = match params.scene {
        Scene::Hand => {
            let mut sim = Sim::new(
                model,
                &SimConfig {
                    gravity: params.gravity.vector(),
                    ..SimConfig::default()
                },
            )?;
            let n = sim.dof_info().len();
            let total = steps(params.seconds);
            let chunk = steps(0.04).max(1); // a 40 ms command cycle
            let mut done = 0;
            while done < total {
                let t = sim.time() as f32;
                for i in 0..n {
                    let j = &sim.dof_info()[i];
                    let (lo, hi) = if j.lower.is_finite() && j.upper.is_finite() {
                        (j.lower, j.upper)
                    } else {
                        (-1.0, 1.0)
                    };
                    let phase = i as f32 * 0.7;
                    let s = 0.5 + 0.45 * (std::f32::consts::TAU * 0.5 * t + phase).sin();
                    let mut c = sim.impedance(i).unwrap_or(Impedance::hold(0.0, 1.0));
                    c.target = lo + (hi - lo) * s;
                    sim.set_impedance(i, c)?;
                }
                let k = chunk.min(total - done);
                timer.run(&mut sim, k, dt);
                done += k;
            }
            (sim, None, None)
        }
        Scene::Grasp3 => {
            let (sim, slip, dropped) = grasp3(model, params, &mut timer)?;
            (sim, Some(slip), Some(dropped))
        }
    };
    let non_finite = sim.has_non_finite_state();
    let sim_seconds = timer.steps as f64 * f64::from(dt);
    let wall = timer.wall.max(1e-9);
    sim.pause();
    Ok(SceneReport {
        scene: params.scene,
        hand: model.name.clone(),
        dt,
        gravity: params.gravity,
        steps: timer.steps,
        sim_seconds,
        wall_seconds: timer.wall,
        steps_per_s: timer.steps as f64 / wall,
        real_time_factor: sim_seconds / wall,
        steps_per_cpu_s: timer.cpu.map(|c| timer.steps as f64 / c.max(1e-9)),
        slip_mm: slip,
        object_dropped: dropped,
        max_coupling_error_rad: f64::from(timer.max_coupling),
        non_finite,
        dof: sim.dof_info().len(),
        multibodies: sim.num_hand_multibodies(),
    })
}

fn grasp3(model: &HandModel, params: &SceneParams, timer: &mut Timer) -> Result<(Sim, f64, bool)> {
    let dt = params.dt;
    let steps = |s: f64| (s / f64::from(dt)).round() as usize;
    let mut sim = Sim::new(
        model,
        &SimConfig {
            gravity: Vec3::ZERO,
            ..SimConfig::default()
        },
    )?;
    let fingers = ["thumb", "index", "middle"];
    for f in fingers {
        if finger_dof(&sim, f).is_empty() {
            return Err(Error::Invalid(format!(
                "grasp3 needs joints named {f}_* (the built-in hand's naming); `{}` has none",
                model.name
            )));
        }
    }
    let index_tip = model
        .link_index("index_tip")
        .or_else(|| model.link_index("index_distal"))
        .ok_or_else(|| Error::Unknown {
            kind: "link",
            name: "index_tip".into(),
        })?;
    let index_tip_name = model.links[index_tip].name.clone();
    let grasp = crate::builtin::DLR_BOX_GRASP;
    let box_pose = grasp.pose();
    let obj = sim.add_object(&ObjectSpec::cube("box", grasp.size, 0.1, box_pose));
    for (f, contact) in fingers.iter().zip(grasp.contact) {
        for i in finger_dof(&sim, f) {
            let name = sim.dof_info()[i].name.clone();
            let target = ["_abd", "_mcp", "_pip"]
                .iter()
                .position(|s| name.ends_with(s))
                .map_or(0.0, |j| contact[j] + GRASP_OVERSHOOT[j]);
            let max_effort = sim.dof_info()[i].max_effort.clamp(0.05, GRASP_MAX_EFFORT);
            sim.set_impedance(
                i,
                Impedance {
                    target,
                    stiffness: GRASP_STIFFNESS,
                    damping: GRASP_DAMPING,
                    max_effort,
                },
            )?;
        }
    }
    // Close with gravity off.
    timer.run(&mut sim, steps(0.6), dt);
    // Hold under gravity.
    sim.set_gravity(params.gravity.vector());
    let hold = params.seconds;
    let window = hold.min(4.0);
    let start_box = sim.object_pose(obj)?.translation;
    timer.run(&mut sim, steps(hold - window), dt);
    let rel = |sim: &Sim| -> Result<Vec3> {
        let tip = sim.link_pose(&index_tip_name)?;
        Ok(tip.inverse_transform_point(sim.object_pose(obj)?.translation))
    };
    let r0 = rel(&sim)?;
    timer.run(&mut sim, steps(window), dt);
    let r1 = rel(&sim)?;
    let slip_mm = f64::from((r1 - r0).length()) * 1000.0;
    let end_box = sim.object_pose(obj)?.translation;
    let touching = sim.link_contacts().iter().filter(|c| c.in_contact).count();
    let dropped = (end_box - start_box).length() > 0.02 || touching < 2 || !end_box.is_finite();
    Ok((sim, slip_mm, dropped))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grasp3_short_run_reports() -> Result<()> {
        let m = crate::builtin::dlr_hit_hand()?;
        let r = run_scene(
            &m,
            &SceneParams {
                seconds: 1.0,
                ..SceneParams::default()
            },
        )?;
        println!("{r:?}");
        assert!(r.slip_mm.is_some() && !r.non_finite);
        Ok(())
    }
}
