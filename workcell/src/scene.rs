//! The simulated scene of a workcell: the simulation with gravity (the hand's own weight
//! compensated), the object at the adapter's site on its tray (the pistol in its cradle), a floor where something can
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

/// The tray's way up under an object the hand is about to let go of: first beneath it, where
/// it waits while the hand holds the object (turned with the object), then up into place —
/// fitted around the object where the hand holds it, so the object is set down into its
/// socket, not onto a wall. The tray follows the object's turn in the hand as the one of the
/// object's looks ([`ObjectKind::looks_like`]) nearest its place: a cube turned over in a
/// pinch is set down in a tray tilted no more than its symmetry needs, never upside down.
#[derive(Debug, Clone, Copy)]
pub(crate) struct SetDown {
    /// Beneath the object, the socket lined up with it.
    pub(crate) beneath: Pose,
    /// Around the object.
    pub(crate) at: Pose,
    /// Whether the tray has been beneath it.
    pub(crate) lined_up: bool,
}

impl SetDown {
    /// The way up under `kind`, held at `at`, for `tray` fitted around it at `site`.
    pub(crate) fn new(kind: ObjectKind, tray: &Tray, site: Pose, at: Pose) -> Self {
        let look = kind.looks_like(at.rotation, site.rotation).normalize();
        let held = Pose::from_parts(at.translation, look);
        Self {
            beneath: carried(tray.down, site, held),
            at: carried(tray.up, site, held),
            lined_up: false,
        }
    }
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
        grip_force_n: sim.hand_object_force(p.id),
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
                start: adapter.open_pose().unwrap_or_default(),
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
    let mut kind = config.object;
    let (site, width) = match config.object {
        ObjectKind::None => return Ok((sim, None)),
        ObjectKind::Pistol => {
            let pose = adapter
                .tool_site()
                .ok_or_else(|| placement("pistol grip".into(), "the pistol"))?;
            (from_frame_pose(&pose), 0.05)
        }
        asked => {
            let s = adapter.grasp_site(config.mode).ok_or_else(|| {
                // `auto` picks the object the site asks for: there is no site to ask.
                let object = match asked {
                    ObjectKind::Auto => "an object".to_string(),
                    kind => format!("a {kind}"),
                };
                placement(format!("{}-finger grasp", config.mode), &object)
            })?;
            kind = asked.for_site(s.round);
            (from_frame_pose(&s.pose), s.width)
        }
    };
    // A floor only where something can fall: without gravity nothing falls.
    if g.length() > 0.0 {
        add_floor(&mut sim, site);
    }
    let id = match kind {
        ObjectKind::Pistol => sim.add_pistol(&object::pistol_spec(site))?,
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
    let tray = support::tray(kind, site, width, down(g))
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
            tracker: Tracker::new(kind, width),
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

#[cfg(test)]
mod tests {
    use super::*;
    use engine::Rotation;

    /// However a cube has turned in the hand — half a turn about a pinch axis included — the
    /// tray comes up fitted around it and tilted no more than the cube's own symmetry needs.
    #[test]
    fn a_cube_turned_over_in_the_hand_is_set_down_into_a_tray_still_upright() {
        let site = Pose::from_parts(Vec3::new(0.08, 0.02, 0.16), Rotation::from_rotation_y(0.47));
        let Some(tray) = support::tray(ObjectKind::Box, site, 0.05, Vec3::NEG_Z) else {
            panic!("a box rests on a tray");
        };
        let axis = tray.up.rotation * Vec3::Z;
        for (turn_axis, angle) in [
            (Vec3::X, 0.3),
            (Vec3::new(0.2, 1.0, 0.1), 2.8),
            (Vec3::new(1.0, 0.3, 0.2), 3.0),
            (Vec3::Z, -2.6),
        ] {
            let turned = Rotation::from_axis_angle(turn_axis.normalize(), angle);
            let at = Pose::from_parts(
                site.translation + Vec3::new(0.003, -0.002, -0.006),
                turned * site.rotation,
            );
            let s = SetDown::new(ObjectKind::Box, &tray, site, at);
            // Fitted around the cube where the hand holds it…
            let fitted = s.at * tray.up.inverse() * site;
            assert!((fitted.translation - at.translation).length() < 1e-5);
            assert!(ObjectKind::Box.turned(at.rotation, fitted.rotation) < 1e-3);
            // …never turned over (a cube is never more than 63° from one of its looks)…
            let tilt = (s.at.rotation * Vec3::Z).angle_between(axis);
            assert!(
                tilt < 1.1,
                "{angle} rad about {turn_axis}: tray tilted {tilt} rad"
            );
            // …and coming up from beneath the way it drops at the site, turned with the cube.
            let rise = s.at.translation - s.beneath.translation;
            let drop = tray.up.translation - tray.down.translation;
            let relative = fitted.rotation * site.rotation.inverse();
            assert!((rise - relative * drop).length() < 1e-5);
        }
    }
}
