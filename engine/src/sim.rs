//! The simulation world: a hand, objects, an optional table, gravity; stepping, snapshots,
//! run / pause / single-step.

use rapier3d::prelude::*;
use tasklib::effector::{JointInfo, JointState};

use crate::control::Impedance;
use crate::error::{Error, Result};
use crate::hand::{HandOptions, SimHand, build_hand};
use crate::kinematics::FollowerAtStop;
use crate::model::HandModel;
use crate::objects::{SimObject, TableSpec, add_table};
use crate::world::World;

/// Settings of a [`Sim`].
#[derive(Debug, Clone)]
pub struct SimConfig {
    /// Gravity (m/s²) in world coordinates.
    pub gravity: Vec3,
    /// How the hand is built and mounted.
    pub hand: HandOptions,
    /// Outer solver iterations (DESIGN.md: 1 held a grasp best).
    pub solver_iterations: usize,
    /// Internal PGS iterations per solver iteration (DESIGN.md: 4).
    pub pgs_iterations: usize,
    /// Optional table.
    pub table: Option<TableSpec>,
    /// Rapier's length unit (m): scales slop, prediction distance and contact recycling. Hands
    /// are ~0.1 m, so 0.1 keeps speculative contacts within 2 mm instead of 2 cm.
    pub length_unit: f32,
    /// Continuous collision detection. Off by default: at 1 ms steps fingers and hand-held
    /// objects move far less than their own size per step, and Rapier's fast-body checks cost
    /// ~2 % of a step.
    pub ccd: bool,
}

impl Default for SimConfig {
    fn default() -> Self {
        Self {
            gravity: Vec3::new(0.0, 0.0, -9.81),
            hand: HandOptions::default(),
            solver_iterations: 1,
            pgs_iterations: 4,
            table: None,
            length_unit: 0.1,
            ccd: false,
        }
    }
}

/// A saved simulation state; [`Sim::restore`] returns to it exactly.
#[derive(Clone)]
pub struct Snapshot {
    world: World,
    control: Vec<Impedance>,
    applied: Vec<Option<Impedance>>,
    time: f64,
    steps: u64,
    mount_pose: Pose,
}

/// Run / pause / single-step state for an interactive front end.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct RunControl {
    /// Whether the simulation advances with wall time.
    pub running: bool,
    /// Steps requested while paused (by [`Sim::single_step`]).
    pub pending_steps: u32,
    /// Wall time not yet simulated (s).
    pub backlog: f64,
}

/// The simulated world.
pub struct Sim {
    pub(crate) world: World,
    pipeline: PhysicsPipeline,
    params: IntegrationParameters,
    gravity: Vec3,
    pub(crate) hand: SimHand,
    pub(crate) objects: Vec<SimObject>,
    /// The object [`EndEffector::object_pose`](tasklib::effector::EndEffector::object_pose)
    /// reports, if any.
    pub(crate) tracked: Option<crate::objects::ObjectId>,
    time: f64,
    steps: u64,
    pub(crate) last_dt: f32,
    dof_info: Vec<JointInfo>,
    run: RunControl,
    /// Fixed step used by [`Sim::advance`].
    pub fixed_dt: f32,
    /// The hand's soft-finger contacts ([`HandOptions::torsional_friction`]).
    pub(crate) soft: crate::soft_contact::SoftContacts,
}

impl std::fmt::Debug for Sim {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Sim")
            .field("hand", &self.hand.model.name)
            .field("objects", &self.objects.len())
            .field("time", &self.time)
            .finish()
    }
}

impl Sim {
    /// Builds a simulation of `model` with `config`.
    pub fn new(model: &HandModel, config: &SimConfig) -> Result<Self> {
        let mut world = World::default();
        let hand = build_hand(&mut world, model, &config.hand)?;
        if let Some(t) = &config.table {
            add_table(&mut world, t);
        }
        let mut params = IntegrationParameters {
            num_solver_iterations: config.solver_iterations.max(1),
            num_internal_pgs_iterations: config.pgs_iterations.max(1),
            max_ccd_substeps: usize::from(config.ccd),
            ..IntegrationParameters::default()
        };
        if config.length_unit.is_finite() && config.length_unit > 0.0 {
            params.length_unit = config.length_unit;
        }
        let dof_info = hand
            .dofs
            .iter()
            .map(|&i| {
                let j = &model.joints[hand.joints[i].model_joint];
                JointInfo {
                    name: j.name.clone(),
                    lower: j.lower,
                    upper: j.upper,
                    max_effort: j.effort,
                    max_velocity: j.velocity,
                }
            })
            .collect();
        Ok(Self {
            world,
            pipeline: PhysicsPipeline::new(),
            params,
            gravity: config.gravity,
            hand,
            objects: Vec::new(),
            tracked: None,
            time: 0.0,
            steps: 0,
            last_dt: 0.001,
            dof_info,
            run: RunControl::default(),
            fixed_dt: 0.001,
            soft: crate::soft_contact::SoftContacts::new(config.hand.torsional_friction),
        })
    }

    /// The hand model being simulated.
    pub fn model(&self) -> &HandModel {
        &self.hand.model
    }

    /// Number of multibodies the hand was built from (one per independent finger chain).
    pub fn num_hand_multibodies(&self) -> usize {
        self.hand.num_multibodies
    }

    /// Advances the simulation by `dt` seconds (one step).
    pub fn step(&mut self, dt: f32) {
        let dt = if dt.is_finite() && dt > 0.0 {
            dt
        } else {
            self.fixed_dt
        };
        self.apply_control();
        crate::mimic_stops::update_stops(&mut self.world, &self.hand, dt);
        crate::joint_limits::update_limits(&mut self.world, &self.hand);
        crate::support::move_supports(&mut self.world, dt);
        self.params.dt = dt;
        self.pipeline.step(
            self.gravity,
            &self.params,
            &mut self.world.islands,
            &mut self.world.broad_phase,
            &mut self.world.narrow_phase,
            &mut self.world.bodies,
            &mut self.world.colliders,
            &mut self.world.impulse_joints,
            &mut self.world.multibody_joints,
            &mut self.world.soft_bodies,
            &mut self.world.ccd,
            &(),
            &(),
        );
        self.apply_torsional_friction();
        self.last_dt = dt;
        self.time += f64::from(dt);
        self.steps += 1;
    }

    /// Runs `n` steps of `dt`.
    pub fn step_n(&mut self, n: usize, dt: f32) {
        for _ in 0..n {
            self.step(dt);
        }
    }

    /// Simulated time (s).
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Steps taken.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// Gravity (m/s²).
    pub fn gravity(&self) -> Vec3 {
        self.gravity
    }

    /// Sets gravity (m/s²).
    pub fn set_gravity(&mut self, g: Vec3) {
        self.gravity = g;
    }

    /// Saves the complete state.
    pub fn snapshot(&self) -> Snapshot {
        Snapshot {
            world: self.world.clone(),
            control: self.hand.control.clone(),
            applied: self.hand.applied.clone(),
            time: self.time,
            steps: self.steps,
            mount_pose: self.hand.mount_pose,
        }
    }

    /// Returns to a state saved by [`Sim::snapshot`] of this same simulation.
    pub fn restore(&mut self, s: &Snapshot) {
        self.world = s.world.clone();
        self.hand.control.clone_from(&s.control);
        self.hand.applied.clone_from(&s.applied);
        self.time = s.time;
        self.steps = s.steps;
        self.hand.mount_pose = s.mount_pose;
    }

    // ----- run / pause / single step -----

    /// Starts advancing with wall time (see [`Sim::advance`]).
    pub fn play(&mut self) {
        self.run.running = true;
    }

    /// Stops advancing with wall time.
    pub fn pause(&mut self) {
        self.run.running = false;
        self.run.backlog = 0.0;
    }

    /// Whether the simulation is running.
    pub fn is_running(&self) -> bool {
        self.run.running
    }

    /// Requests one step of [`Sim::fixed_dt`] at the next [`Sim::advance`] (while paused).
    pub fn single_step(&mut self) {
        self.run.pending_steps = self.run.pending_steps.saturating_add(1);
    }

    /// Advances by `wall_dt` seconds of wall time when running (fixed steps, at most
    /// `max_steps`), or by the pending single steps when paused. Returns the steps taken.
    pub fn advance(&mut self, wall_dt: f64, max_steps: usize) -> usize {
        let dt = self.fixed_dt;
        let mut n = 0;
        if self.run.running {
            self.run.backlog += wall_dt.max(0.0);
            while self.run.backlog >= f64::from(dt) && n < max_steps {
                self.step(dt);
                self.run.backlog -= f64::from(dt);
                n += 1;
            }
            if n == max_steps {
                self.run.backlog = 0.0;
            }
        } else {
            while self.run.pending_steps > 0 && n < max_steps {
                self.step(dt);
                self.run.pending_steps -= 1;
                n += 1;
            }
        }
        n
    }

    // ----- hand mount -----

    /// Moves the palm mount. A kinematic palm moves there over the next step (so contacts see
    /// its velocity); a fixed one is teleported. The finger chains' mount bodies are placed
    /// directly (Rapier re-derives a multibody root from its body pose each step), so move the
    /// mount in small steps, once per simulation step, for smooth motion.
    pub fn set_mount_pose(&mut self, pose: Pose) {
        self.hand.mount_pose = pose;
        if let Some(b) = self.world.bodies.get_mut(self.hand.palm) {
            if b.is_kinematic() {
                b.set_next_kinematic_position(pose);
            } else {
                b.set_position(pose, true);
            }
        }
        for &h in &self.hand.mounts {
            if let Some(b) = self.world.bodies.get_mut(h) {
                b.set_position(pose, true);
                if b.is_kinematic() {
                    b.set_next_kinematic_position(pose);
                }
            }
        }
        for &h in &self.hand.link_body {
            if let Some(b) = self.world.bodies.get_mut(h)
                && b.is_dynamic()
            {
                b.wake_up(true);
            }
        }
    }

    /// The palm mount pose.
    pub fn mount_pose(&self) -> Pose {
        self.hand.mount_pose
    }

    // ----- joints -----

    /// The independent joints (command order).
    pub fn dof_info(&self) -> &[JointInfo] {
        &self.dof_info
    }

    /// Index (command order) of the DoF named `name`.
    pub fn dof_index(&self, name: &str) -> Result<usize> {
        self.dof_info
            .iter()
            .position(|j| j.name == name)
            .ok_or_else(|| Error::Unknown {
                kind: "joint",
                name: name.to_string(),
            })
    }

    /// Sets the impedance command of DoF `i` (takes effect from the next step).
    pub fn set_impedance(&mut self, i: usize, command: Impedance) -> Result<()> {
        let c = self.hand.control.get_mut(i).ok_or_else(|| Error::Unknown {
            kind: "joint index",
            name: i.to_string(),
        })?;
        *c = command.sanitized();
        Ok(())
    }

    /// The impedance command of DoF `i`.
    pub fn impedance(&self, i: usize) -> Option<Impedance> {
        self.hand.control.get(i).copied()
    }

    /// Sets all DoF targets at once (keeping gains and limits).
    pub fn set_targets(&mut self, targets: &[f32]) -> Result<()> {
        if targets.len() != self.hand.control.len() {
            return Err(Error::Invalid(format!(
                "{} targets for {} joints",
                targets.len(),
                self.hand.control.len()
            )));
        }
        for (c, &t) in self.hand.control.iter_mut().zip(targets) {
            c.target = if t.is_finite() { t } else { c.target };
        }
        Ok(())
    }

    /// Position and velocity of hand joint slot `slot` (independent or follower).
    fn joint_qv(&self, slot: usize) -> (f32, f32) {
        let Some(hj) = self.hand.joints.get(slot) else {
            return (0.0, 0.0);
        };
        let Some((mb, id)) = self.world.multibody_joints.get(hj.handle) else {
            return (0.0, 0.0);
        };
        let Some(link) = mb.link(id) else {
            return (0.0, 0.0);
        };
        let q = link.joint.coords()[hj.axis];
        let v = mb.joint_velocity(link).get(0).copied().unwrap_or(0.0);
        (q, v)
    }

    /// State of DoF `i`: position, velocity and the estimated joint torque.
    pub fn joint_state(&self, i: usize) -> JointState {
        let Some(&slot) = self.hand.dofs.get(i) else {
            return JointState::default();
        };
        let (q, v) = self.joint_qv(slot);
        let effort = self
            .hand
            .control
            .get(i)
            .map(|c| c.torque(q, v))
            .unwrap_or(0.0);
        JointState {
            position: q,
            velocity: v,
            effort,
        }
    }

    /// States of all DoF.
    pub fn joint_states(&self) -> Vec<JointState> {
        (0..self.hand.dofs.len())
            .map(|i| self.joint_state(i))
            .collect()
    }

    /// Positions of every movable joint (followers included) by model joint name.
    pub fn all_joint_positions(&self) -> Vec<(String, f32)> {
        (0..self.hand.joints.len())
            .map(|s| {
                let name = self.hand.model.joints[self.hand.joints[s].model_joint]
                    .name
                    .clone();
                (name, self.joint_qv(s).0)
            })
            .collect()
    }

    /// The mimic followers resting on a limit now where their coupling asks beyond it (by
    /// more than 1 mrad or 1 µm), measured: the Schunk SVH left model's `left_hand_j5` at 0
    /// while the thumb's opposition asks it up to 0.988. Empty for hands whose couplings keep
    /// inside their limits.
    pub fn followers_at_stops(&self) -> Vec<FollowerAtStop> {
        let model = &self.hand.model;
        self.hand
            .joints
            .iter()
            .enumerate()
            .filter_map(|(s, hj)| {
                let (l, c) = hj.coupling?;
                if !c.stops_inside_leader_range() {
                    return None;
                }
                let (q, _) = self.joint_qv(s);
                let (ql, _) = self.joint_qv(l);
                let asked = c.multiplier * ql + c.offset;
                let slack = if model.joints[hj.model_joint].is_prismatic() {
                    1e-6
                } else {
                    1e-3
                };
                let limit = c.position(ql);
                (c.rests(ql) && (asked - limit).abs() > slack).then(|| FollowerAtStop {
                    joint: model.joints[hj.model_joint].name.clone(),
                    leader: model.joints[c.leader].name.clone(),
                    multiplier: c.multiplier,
                    limit,
                    position: q,
                    asked,
                })
            })
            .collect()
    }

    /// Largest mimic coupling error now (rad or m): `|q_f − (m·q_l + o)|`, with the follower
    /// stopped at its limits ([`crate::kinematics::Coupling::position`]).
    pub fn max_coupling_error(&self) -> f32 {
        let mut e = 0.0f32;
        for (s, hj) in self.hand.joints.iter().enumerate() {
            if let Some((l, c)) = hj.coupling {
                let (qf, _) = self.joint_qv(s);
                let (ql, _) = self.joint_qv(l);
                e = e.max((qf - c.position(ql)).abs());
            }
        }
        e
    }

    /// Writes the controller into the multibody springs and dampers.
    fn apply_control(&mut self) {
        for (i, &slot) in self.hand.dofs.iter().enumerate() {
            let (q, _) = self.joint_qv(slot);
            let c = self.hand.control[i];
            let hj = &self.hand.joints[slot];
            if self.hand.applied[i] != Some(c) {
                self.hand.applied[i] = Some(c);
                let child = self.hand.model.joints[hj.model_joint].child;
                if let Some(b) = self.world.bodies.get_mut(self.hand.link_body[child]) {
                    b.wake_up(true);
                }
            }
            let Some((mb, id)) = self.world.multibody_joints.get_mut_internal(hj.handle) else {
                continue;
            };
            let Some(a) = mb.link(id).map(|l| l.assembly_id()) else {
                continue;
            };
            if let Some(d) = mb.damping_mut().get_mut(a) {
                *d = c.damping;
            }
            if let Some(link) = mb.link_mut(id) {
                link.joint
                    .set_spring(hj.axis, c.stiffness, c.spring_rest(q));
            }
        }
    }

    // ----- links -----

    /// World pose of every model link (index as in [`HandModel::links`]).
    pub fn link_poses(&self) -> Vec<Pose> {
        (0..self.hand.model.links.len())
            .map(|l| self.link_pose_index(l))
            .collect()
    }

    fn link_pose_index(&self, l: usize) -> Pose {
        let b = self.hand.link_body[l];
        let body = self
            .world
            .bodies
            .get(b)
            .map(|b| *b.position())
            .unwrap_or(Pose::IDENTITY);
        body * self.hand.link_in_body[l]
    }

    /// World pose of the link named `name`.
    pub fn link_pose(&self, name: &str) -> Result<Pose> {
        let l = self
            .hand
            .model
            .link_index(name)
            .ok_or_else(|| Error::Unknown {
                kind: "link",
                name: name.to_string(),
            })?;
        Ok(self.link_pose_index(l))
    }

    /// Whether any number in the hand's or objects' state is NaN or infinite.
    pub fn has_non_finite_state(&self) -> bool {
        self.world.bodies.iter().any(|(_, b)| {
            !b.position().is_finite() || !b.linvel().is_finite() || !b.angvel().is_finite()
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kinematic_mount_moves_fingers() -> Result<()> {
        let m = crate::builtin::dlr_hit_hand()?;
        let cfg = SimConfig {
            hand: HandOptions {
                kinematic_mount: true,
                ..HandOptions::default()
            },
            ..SimConfig::default()
        };
        let mut sim = Sim::new(&m, &cfg)?;
        sim.step_n(10, 0.001);
        let before = sim.link_pose("index_tip")?.translation;
        sim.set_mount_pose(Pose::from_translation(Vec3::new(0.0, 0.0, 0.02)));
        sim.step_n(5, 0.001);
        let palm = sim.link_pose("palm")?.translation;
        let root = sim
            .world
            .bodies
            .get(sim.hand.mounts[0])
            .map(|b| b.translation());
        let after = sim.link_pose("index_tip")?.translation;
        println!("palm {palm:?} root {root:?} tip {before:?} -> {after:?}");
        assert!((after.z - before.z - 0.02).abs() < 2e-3);
        Ok(())
    }
}
