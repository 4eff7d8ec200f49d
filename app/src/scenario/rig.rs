//! The simulated slave side of a scenario: slave state machine → the hand's adapter → limited
//! end effector → Rapier, with an object placed where the adapter's grasp closes.

use std::path::Path;
use std::str::FromStr;

use engine::taskspace::TaskFrame;
use engine::{HandModel, ObjectId, ObjectSpec, Pose, PuckSpec, Rotation, Sim, SimConfig, Vec3};
use tasklib::FingerMode;
use tasklib::adapter::{Adapter, CycleReport, Phase, TaskInput};
use tasklib::effector::{EffectorLimits, LimitedEffector};
use tasklib::slave::Slave;
use tasklib::wire::TaskCommand;

use crate::error::{Error, Result};

/// Control cycle of the slave (s): the adapter runs at 100 Hz.
pub const CONTROL_PERIOD: f32 = 0.01;
/// Physics steps per control cycle.
pub const SIM_STEPS: usize = 10;
/// Mass of the plain objects (kg).
pub const OBJECT_MASS: f32 = 0.1;

/// The pistol-grip tool of the built-in hand's scenarios: a light trigger (0.3 N preload,
/// 60 N/m: under 0.8 N at full travel) that the index pulls through; the tool is supported
/// (it stays in zero gravity) — the grip holds it against the trigger, not its weight.
pub const PISTOL: engine::PistolSpec = engine::PistolSpec {
    name: String::new(),
    pose: Pose::IDENTITY,
    mass: 0.3,
    friction: 1.0,
    travel: 0.008,
    spring: 60.0,
    preload: 0.3,
};

/// The object a scenario grasps.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ObjectChoice {
    /// A cube (5 cm for the built-in hand).
    Box,
    /// A cylinder along the fingers.
    Cylinder,
    /// A sphere.
    Sphere,
    /// The pistol-grip tool with its trigger.
    Pistol,
    /// A SpaceMouse-like puck held to the world by springs.
    SpaceMouse,
}

impl FromStr for ObjectChoice {
    type Err = Error;

    fn from_str(s: &str) -> Result<Self> {
        Ok(match s {
            "box" => Self::Box,
            "cylinder" => Self::Cylinder,
            "sphere" => Self::Sphere,
            "pistol" => Self::Pistol,
            "spacemouse" => Self::SpaceMouse,
            other => {
                return Err(Error::Invalid(format!(
                    "--object {other:?}: expected box, cylinder, sphere, pistol or spacemouse"
                )));
            }
        })
    }
}

/// Where the object goes and how big it is: the adapter's grasp site.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ObjectSite {
    /// The object's pose in the palm frame (its x axis from the thumb towards the fingers).
    pub pose: Pose,
    /// Object width between the thumb and the opposing fingers (m).
    pub width: f32,
}

/// The hand's adapter and where its grasp in `mode` closes.
fn load_adapter(
    hand: &str,
    hand_toml: Option<&Path>,
    mode: FingerMode,
) -> Result<(Box<dyn Adapter>, engine::HandModel, Option<ObjectSite>)> {
    let model = engine::builtin::load_hand(hand, &Default::default())?;
    let builtin = hand == engine::builtin::DEFAULT_HAND && hand_toml.is_none();
    let overrides = hand_toml
        .map(generic_urdf::Overrides::load)
        .transpose()
        .map_err(|e| Error::Invalid(e.to_string()))?;
    let (adapter, site) = adapter_for(&model, builtin, overrides.as_ref(), mode)?;
    Ok((adapter, model, site))
}

/// The adapter for `model` — the DLR/HIT Hand II's own when `builtin` (the built-in model),
/// the generic one with `overrides` otherwise — and where its `mode` grasp closes.
pub fn adapter_for(
    model: &HandModel,
    builtin: bool,
    overrides: Option<&generic_urdf::Overrides>,
    mode: FingerMode,
) -> Result<(Box<dyn Adapter>, Option<ObjectSite>)> {
    if builtin {
        let adapter = dlr_hit_hand::DlrHitHand::new()
            .map_err(|e| Error::Invalid(format!("DLR/HIT adapter: {e}")))?;
        let grasp = engine::builtin::DLR_BOX_GRASP;
        let site = ObjectSite {
            pose: grasp.pose(),
            width: grasp.size,
        };
        return Ok((Box::new(adapter), Some(site)));
    }
    let adapter = generic_urdf::GenericUrdf::new(model, overrides)
        .map_err(|e| Error::Invalid(format!("{}: {e}", model.name)))?;
    let site = adapter.grasp_site(mode).map(|s| ObjectSite {
        pose: Pose::from_parts(Vec3::from_array(s.centre), generic_orientation(&s)),
        // The grasp search sized the object: its faces are where the fingertip pads meet it.
        width: s.width,
    });
    Ok((Box::new(adapter), site))
}

/// A generic hand's object orientation: X along the grasp axis, Y along the opposing
/// fingertips' spread (when there are several), so a box face is centred under them.
fn generic_orientation(s: &generic_urdf::GraspSite) -> Rotation {
    let axis = Vec3::from_array(s.axis);
    let towards_axis = Rotation::from_rotation_arc(Vec3::X, axis);
    let spread = Vec3::from_array(s.spread);
    if spread.length() < 0.5 {
        return towards_axis;
    }
    Rotation::from_rotation_arc(towards_axis * Vec3::Y, spread) * towards_axis
}

/// Slave + adapter + simulated hand + object, advanced one control cycle at a time.
pub struct ScenarioRig {
    adapter: Box<dyn Adapter>,
    hand: LimitedEffector<Sim>,
    object: Option<ObjectId>,
    slave: Slave,
    gravity_on: bool,
    /// Whether the object starts weighing at the first hold (all but the supported pistol).
    weighs: bool,
    cycles: u64,
}

impl ScenarioRig {
    /// The rig for `hand` (`builtin:dlr_hit_hand` or a URDF path, with optional TOML
    /// overrides for the generic adapter) and `object`, placed where a `mode` grasp closes.
    /// The object floats (zero gravity) until the first hold, then weighs.
    pub fn new(
        hand: &str,
        hand_toml: Option<&Path>,
        object: ObjectChoice,
        mode: FingerMode,
    ) -> Result<Self> {
        let builtin = hand == engine::builtin::DEFAULT_HAND && hand_toml.is_none();
        let (adapter, model, site) = load_adapter(hand, hand_toml, mode)?;
        let config = SimConfig {
            gravity: Vec3::ZERO,
            ..SimConfig::default()
        };
        let mut sim = Sim::new(&model, &config)?;
        let site = site.ok_or_else(|| {
            Error::Invalid(format!(
                "{hand}: the {} adapter has no {mode}-finger grasp to place an object for",
                adapter.name()
            ))
        })?;
        let r = site.width / 2.0;
        let id = match object {
            ObjectChoice::Box => {
                sim.add_object(&ObjectSpec::cube("box", site.width, OBJECT_MASS, site.pose))
            }
            ObjectChoice::Cylinder => sim.add_object(&ObjectSpec {
                name: "cylinder".into(),
                shape: engine::ObjectShape::Cylinder {
                    radius: r,
                    length: site.width,
                },
                mass: OBJECT_MASS,
                friction: 1.0,
                pose: site.pose,
            }),
            ObjectChoice::Sphere => sim.add_object(&ObjectSpec {
                name: "sphere".into(),
                shape: engine::ObjectShape::Sphere { radius: r },
                mass: OBJECT_MASS,
                friction: 1.0,
                pose: site.pose,
            }),
            ObjectChoice::SpaceMouse => sim.add_puck(&PuckSpec {
                name: "spacemouse".into(),
                pose: site.pose,
                radius: r,
                height: site.width,
                ..PuckSpec::default()
            })?,
            ObjectChoice::Pistol if builtin => sim.add_pistol(&engine::PistolSpec {
                pose: dlr_hit_hand::pistol::pistol_pose()
                    .map_err(|e| Error::Invalid(format!("pistol placement: {e}")))?,
                ..PISTOL
            })?,
            ObjectChoice::Pistol => {
                return Err(Error::Invalid(format!(
                    "--object pistol: the {} adapter has no pistol placement",
                    adapter.name()
                )));
            }
        };
        Ok(Self {
            adapter,
            hand: LimitedEffector::new(sim, EffectorLimits::default()),
            object: Some(id),
            slave: Slave::new(),
            gravity_on: false,
            weighs: object != ObjectChoice::Pistol,
            cycles: 0,
        })
    }

    /// One control cycle: the slave takes `cmd` (a rejected transition is returned as an
    /// error and changes nothing), the adapter commands the hand, the simulation advances
    /// [`CONTROL_PERIOD`].
    pub fn cycle(&mut self, cmd: TaskCommand) -> Result<CycleReport> {
        self.slave
            .receive(cmd)
            .map_err(|e| Error::Invalid(format!("slave refused {:?}: {e:?}", cmd.state)))?;
        self.run_cycle()
    }

    /// One control cycle with the slave as it is.
    pub fn run_cycle(&mut self) -> Result<CycleReport> {
        self.cycles += 1;
        let input = TaskInput::from_slave(&self.slave);
        let report = self.adapter.cycle(&input, &mut self.hand);
        if let Ok(r) = &report
            && r.phase == Phase::Hold
            && !self.gravity_on
            && self.weighs
        {
            self.hand
                .inner_mut()
                .set_gravity(Vec3::new(0.0, 0.0, -9.81));
            self.gravity_on = true;
        }
        self.hand
            .inner_mut()
            .step_n(SIM_STEPS, CONTROL_PERIOD / SIM_STEPS as f32);
        Ok(report?)
    }

    /// The slave state machine (to feed it wire frames directly).
    pub fn slave_mut(&mut self) -> &mut Slave {
        &mut self.slave
    }

    /// The slave state machine.
    pub fn slave(&self) -> &Slave {
        &self.slave
    }

    /// The adapter.
    pub fn adapter(&self) -> &dyn Adapter {
        self.adapter.as_ref()
    }

    /// The object's pose in the palm frame.
    pub fn object_pose(&self) -> Option<Pose> {
        self.object
            .and_then(|o| self.hand.inner().object_pose(o).ok())
    }

    /// How far the pistol's trigger is pulled (m), with the pistol as the object.
    pub fn trigger_travel(&self) -> Option<f32> {
        self.object
            .and_then(|o| self.hand.inner().trigger_travel(o))
    }

    /// The latched task frame, if any.
    pub fn task_frame(&self) -> Option<TaskFrame> {
        self.adapter.task_frame_pose().map(|f| {
            TaskFrame::from_pose(Pose::from_parts(
                Vec3::from_array(f.origin),
                Rotation::from_array(f.rotation),
            ))
        })
    }

    /// The simulated hand.
    pub fn sim(&self) -> &Sim {
        self.hand.inner()
    }

    /// Control cycles run.
    pub const fn cycles(&self) -> u64 {
        self.cycles
    }
}
