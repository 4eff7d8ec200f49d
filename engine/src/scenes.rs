//! Benchmark scenes of `taskman bench sim`, and what they report.
//!
//! - [`Scene::Hand`] ([`run_hand`]): every joint follows a periodic pattern inside its limits.
//! - [`Scene::Grasp3`]: a grasp holding its object under gravity runs on a workcell (its
//!   adapter closes the hand), in `workcell::bench`; it reports through the same
//!   [`SceneReport`] and times its steps with the same [`StepTimer`].
//!
//! World frame = palm frame at rest: fingers along +z, palmar side +x, index side +y.
//! Gravity "down" is −z (along the fingers, towards the wrist); "sideways" is −y (across them).

use std::time::Instant;

use serde::Serialize;

use crate::control::Impedance;
use crate::error::{Error, Result};
use crate::model::HandModel;
use crate::sim::{Sim, SimConfig};
use crate::step_load::{HoldState, StepLoad};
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
    /// Motion of the held object relative to the (fixed) palm over the last 4 s of the hold
    /// (mm); `null` for scenes without an object.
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
    /// What the last step had to simulate (awake bodies, contacts): what a step costs follows.
    pub load: StepLoad,
    /// `grasp3`: the hold at its end (object pose in the palm frame, every DoF's position and
    /// command), for rebuilding the same hold elsewhere (`bench/mujoco/grasp3.py`); `null`
    /// for scenes without an object.
    pub hold: Option<HoldState>,
}

/// Times physics steps: wall and thread CPU time, steps taken, largest mimic coupling error.
#[derive(Debug, Clone, Default)]
pub struct StepTimer {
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

impl StepTimer {
    /// Runs `n` steps of `dt` on `sim`, timed.
    pub fn run(&mut self, sim: &mut Sim, n: usize, dt: f32) {
        self.time(n as u64, || {
            for _ in 0..n {
                sim.step(dt);
            }
        });
        self.max_coupling = self.max_coupling.max(sim.max_coupling_error());
    }

    /// Times `f`, which runs `steps` physics steps (and whatever drives them).
    pub fn time(&mut self, steps: u64, f: impl FnOnce()) {
        let c0 = thread_cpu_seconds();
        let t0 = Instant::now();
        f();
        self.wall += t0.elapsed().as_secs_f64();
        if let (Some(a), Some(b)) = (c0, thread_cpu_seconds()) {
            self.cpu = Some(self.cpu.unwrap_or(0.0) + (b - a));
        }
        self.steps += steps;
    }

    /// Notes a coupling error seen between timed runs.
    pub fn note_coupling(&mut self, err: f32) {
        self.max_coupling = self.max_coupling.max(err);
    }

    /// The report of a run of `scene` on `sim` with steps of `dt` under `gravity`.
    pub fn report(
        &self,
        scene: Scene,
        sim: &Sim,
        dt: f32,
        gravity: GravityDir,
        object: Option<(f64, bool)>,
    ) -> SceneReport {
        let sim_seconds = self.steps as f64 * f64::from(dt);
        let wall = self.wall.max(1e-9);
        SceneReport {
            scene,
            hand: sim.model().name.clone(),
            dt,
            gravity,
            steps: self.steps,
            sim_seconds,
            wall_seconds: self.wall,
            steps_per_s: self.steps as f64 / wall,
            real_time_factor: sim_seconds / wall,
            steps_per_cpu_s: self.cpu.map(|c| self.steps as f64 / c.max(1e-9)),
            slip_mm: object.map(|o| o.0),
            object_dropped: object.map(|o| o.1),
            max_coupling_error_rad: f64::from(self.max_coupling),
            non_finite: sim.has_non_finite_state(),
            dof: sim.dof_info().len(),
            multibodies: sim.num_hand_multibodies(),
            load: sim.step_load(),
            hold: None,
        }
    }
}

/// Runs the hand scene ([`Scene::Hand`]) on `model`: every joint through a periodic pattern
/// inside its limits, commands changing every 40 ms. Any other scene is an error naming where
/// it runs.
pub fn run_hand(model: &HandModel, params: &SceneParams) -> Result<SceneReport> {
    if params.scene != Scene::Hand {
        return Err(Error::Invalid(
            "the grasp3 scene runs on a workcell (workcell::bench), not on a bare hand".into(),
        ));
    }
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
    let mut timer = StepTimer::default();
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
    sim.pause();
    Ok(timer.report(Scene::Hand, &sim, dt, params.gravity, None))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_hand_scene_reports_and_grasp3_is_sent_to_the_workcell() -> Result<()> {
        let m = crate::builtin::dlr_hit_hand()?;
        let params = SceneParams {
            scene: Scene::Hand,
            seconds: 0.5,
            ..SceneParams::default()
        };
        let r = run_hand(&m, &params)?;
        assert_eq!(r.steps, 500);
        assert!(r.slip_mm.is_none() && !r.non_finite);
        let e = run_hand(&m, &SceneParams::default()).unwrap_err();
        assert!(e.to_string().contains("workcell"), "{e}");
        Ok(())
    }
}
