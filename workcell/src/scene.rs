//! The simulated scene of a workcell: the simulation with gravity (the hand's own weight
//! compensated), the object at the adapter's site on its tray, a floor where something can
//! fall — and the tracker's measurement of the object every cycle.

use engine::taskspace::{TaskFrame, from_frame_pose};
use engine::{HandModel, HandOptions, ObjectId, Pose, Sim, SimConfig, SupportId, TableSpec, Vec3};
use tasklib::adapter::{Adapter, TaskInput};

use crate::cell::{Gravity, WorkcellConfig};
use crate::error::{Error, Result};
use crate::object::{self, ObjectKind};
use crate::support::{self, Tray};
use crate::tracker::{Observation, Tracker, carried, down};

/// Standard gravity (m/s²), along the world's −z.
pub const GRAVITY: f32 = 9.81;

/// The object in the simulation and where it belongs.
#[derive(Debug, Clone)]
pub(crate) struct Placed {
    pub(crate) id: ObjectId,
    pub(crate) site: Pose,
    pub(crate) tray: Option<(SupportId, Tray)>,
    pub(crate) tracker: Tracker,
    /// Where the tray comes up to while the hand sets the object down (chosen when setting
    /// down begins).
    pub(crate) set_down: Option<SetDown>,
}

/// The tray's way up under an object the hand is about to let go of: first beneath it, at
/// the tray's waiting depth along its own axis (however the object is turned in the hand),
/// then straight up its axis into place — fitted around the object where the hand holds it,
/// so the object is set down into its socket, not onto a wall.
#[derive(Debug, Clone, Copy)]
pub(crate) struct SetDown {
    /// Beneath the object, the socket lined up with it.
    pub(crate) beneath: Pose,
    /// Around the object.
    pub(crate) at: Pose,
    /// Whether the tray has been beneath it.
    pub(crate) lined_up: bool,
}

/// One cycle's measurement of the object.
pub(crate) fn observe(
    sim: &Sim,
    p: &mut Placed,
    frame: Option<TaskFrame>,
    input: &TaskInput,
    closed: bool,
) -> Result<()> {
    let pose = sim.object_pose(p.id)?;
    let (home, hand_alone) = match &p.tray {
        Some((id, tray)) => {
            let at = sim.support_pose(*id)?;
            let down = (at.translation - tray.down.translation).length() < 1e-4;
            (carried(p.site, tray.up, at), down)
        }
        None => (p.site, true),
    };
    p.tracker.update(&Observation {
        pose,
        speed: sim.object_velocity(p.id)?.length(),
        contacts: sim.object_contacts(p.id),
        home,
        frame,
        state: input.state,
        hand_alone,
        closed,
        has_tray: p.tray.is_some(),
    });
    Ok(())
}

/// The simulation of `model` for `config`: gravity (the hand's own weight compensated), a
/// floor well below the hand, the object at the adapter's site on its tray.
pub(crate) fn build(
    model: &HandModel,
    adapter: &dyn Adapter,
    config: &WorkcellConfig,
) -> Result<(Sim, Option<Box<Placed>>)> {
    let g = match config.gravity {
        Gravity::On | Gravity::OnGrasp => Vec3::new(0.0, 0.0, -GRAVITY),
        Gravity::Sideways => Vec3::new(0.0, -GRAVITY, 0.0),
        Gravity::Off => Vec3::ZERO,
    };
    let mut sim = Sim::new(
        model,
        &SimConfig {
            gravity: g,
            hand: HandOptions {
                gravity_compensated: true,
                torsional_friction: config.torsional_friction,
                ..HandOptions::default()
            },
            ..SimConfig::default()
        },
    )?;
    let placement = |what: String, object: &str| Error::NoPlacement {
        hand: config.hand.clone(),
        adapter: adapter.name().to_string(),
        what,
        object: object.to_string(),
    };
    let (site, width) = match config.object {
        ObjectKind::None => return Ok((sim, None)),
        ObjectKind::Pistol => {
            let pose = adapter
                .tool_site()
                .ok_or_else(|| placement("pistol grip".into(), "the pistol"))?;
            (from_frame_pose(&pose), 0.05)
        }
        kind => {
            let s = adapter.grasp_site(config.mode).ok_or_else(|| {
                placement(
                    format!("{}-finger grasp", config.mode),
                    &format!("a {kind}"),
                )
            })?;
            (from_frame_pose(&s.pose), s.width)
        }
    };
    // A floor only where something can fall: the pistol is held weightless, and without
    // gravity nothing falls.
    if g.length() > 0.0 && config.object != ObjectKind::Pistol {
        add_floor(&mut sim, site);
    }
    let id = match config.object {
        ObjectKind::Pistol => {
            let id = sim.add_pistol(&object::pistol_spec(site))?;
            // Known limitation: the grip holds the tool against the trigger, not its weight.
            sim.set_object_gravity_scale(id, 0.0)?;
            id
        }
        ObjectKind::Spacemouse => sim.add_puck(&object::puck_spec(site, width))?,
        kind => {
            let spec = object::plain_spec(kind, site, width).ok_or(Error::Setting {
                field: "object",
                message: format!("{kind} is not a plain object"),
            })?;
            sim.add_object(&spec)
        }
    };
    if config.object_feedback {
        sim.track_object(Some(id))?;
    }
    // Without gravity nothing needs carrying.
    let weighs = g.length() > 0.0;
    let tray = support::tray(config.object, site, width, down(g))
        .filter(|_| weighs)
        .map(|t| {
            let id = sim.add_support(&t.spec);
            (id, t)
        });
    Ok((
        sim,
        Some(Box::new(Placed {
            id,
            site,
            tray,
            tracker: Tracker::new(config.object, width),
            set_down: None,
        })),
    ))
}

/// A floor under the site, below every link of the hand at rest: where a knocked-off object
/// lands (out of reach).
fn add_floor(sim: &mut Sim, site: Pose) {
    let lowest = sim
        .link_poses()
        .iter()
        .map(|p| p.translation.z)
        .fold(site.translation.z, f32::min);
    let top = Vec3::new(site.translation.x, site.translation.y, lowest - 0.1);
    sim.add_table(&TableSpec {
        top,
        size: Vec3::new(0.6, 0.6, 0.02),
        friction: 1.0,
    });
}
