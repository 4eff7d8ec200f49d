//! The pistol grip: thumb, middle, ring and little close on the tool's grip with the same
//! contact-aware approach as a box grasp ([`FingerApproach`]) and hold it; the index rests
//! on the trigger and squeezes it by flexing (paper Table II: TRIGSQ/TRIGREL are index
//! flexion/extension), released again by extending to its rest pose.

use tasklib::adapter::Phase;
use tasklib::state::TriggerState;

use crate::config::{FINGERS, FingerPose, GraspConfig};
use crate::grasp::{CLOSING, FingerApproach, FingerReading};

/// The fingers that close on the handle (as [`FINGERS`]): thumb, middle, ring, little.
pub const GRIP_FINGERS: [usize; 4] = [0, 2, 3, 4];
/// The grip fingers that must touch before it holds: thumb, middle and ring (the little
/// finger reaches the grip's end only; it closes and holds where it stops either way).
pub const HOLDING_FINGERS: [usize; 3] = [0, 2, 3];
/// The trigger finger.
pub const TRIGGER_FINGER: usize = 1;
/// How much further the index flexes (MCP, PIP) to squeeze the trigger through its travel
/// (rad).
pub const SQUEEZE: [f32; 2] = [0.25, 0.3];

/// The pre-programmed pistol approach for the tool at [`pistol_pose`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PistolPlan {
    /// Every finger's pose before closing (as [`FINGERS`]).
    pub preshape: [FingerPose; 5],
    /// Closing targets of the grip fingers (beyond the grip).
    pub close: [FingerPose; 5],
    /// The index on the trigger, released.
    pub trigger_rest: FingerPose,
}

impl PistolPlan {
    /// The plan for the built-in hand: the thumb as in the box grasp, middle, ring and
    /// little wrapping the grip's front face, the index touching the trigger.
    pub fn builtin() -> Self {
        let c = crate::site::BOX_GRASP.contact;
        let open = |p: FingerPose| [p[0], (p[1] - 0.35).max(0.0), (p[2] - 0.35).max(0.0)];
        let index = [c[1][0], c[1][1] - 0.04, c[1][2] - 0.04];
        let preshape = [
            open(c[0]),
            open(index),
            [0.0, 0.0, 0.0],
            [0.1, 0.0, 0.0],
            [0.15, 0.0, 0.0],
        ];
        let mut close = preshape;
        close[0] = [c[0][0], c[0][1] + 0.3, c[0][2] + 0.3];
        for (f, abd) in [(2, 0.0), (3, 0.1), (4, 0.15)] {
            close[f] = [abd, 1.3, 1.1];
        }
        Self {
            preshape,
            close,
            trigger_rest: index,
        }
    }
}

/// Where the pistol-grip tool ([`engine::PistolSpec`]) sits for the built-in hand: its
/// trigger's front face just ahead of the index fingertip at [`PistolPlan::trigger_rest`],
/// facing it, and sliding the way that fingertip moves when the index flexes — so squeezing
/// pushes the trigger in; the grip below the trigger (towards the little finger) and behind
/// it, between the curling fingers and the palm.
pub fn pistol_pose() -> crate::Result<engine::Pose> {
    use engine::{Pose, Rotation, Vec3};
    let model = engine::builtin::dlr_hit_hand()?;
    let chain = engine::taskspace::Chain::new(
        &model,
        "index_tip",
        Vec3::from_array(crate::config::TIP_CONTACT),
    )?;
    let names: Vec<String> = model
        .dof_joints()
        .iter()
        .map(|&j| model.joints[j].name.clone())
        .collect();
    let dof = |n: &str| {
        names
            .iter()
            .position(|x| x == n)
            .ok_or_else(|| crate::Error::MissingJoint(n.into()))
    };
    let rest = PistolPlan::builtin().trigger_rest;
    let mut q = vec![0.0; names.len()];
    for (j, v) in ["index_abd", "index_mcp", "index_pip"].iter().zip(rest) {
        q[dof(j)?] = v;
    }
    let p0 = chain.tip(&q, None);
    q[dof("index_mcp")?] += SQUEEZE[0] * 0.05;
    q[dof("index_pip")?] += SQUEEZE[1] * 0.05;
    let d = (chain.tip(&q, None) - p0).normalize_or(Vec3::NEG_X);
    // Pistol axes: x against the squeeze (the trigger slides along −x), z along the
    // fingers' row from the little finger to the index (the grip hangs below the trigger).
    let x = -d;
    let row = Vec3::Y;
    let z = (row - x * row.dot(x)).normalize_or(Vec3::Z);
    let y = z.cross(x);
    let rotation = Rotation::from_mat3(&rapier3d::math::Matrix3::from_cols(x, y, z)).normalize();
    // The trigger's front face centre in the pistol frame, 1 mm clear of the fingertip cap.
    let face = Vec3::new(0.032, 0.0, 0.025);
    let touch = p0 + d * (crate::config::TIP_RADIUS + 0.001);
    Ok(Pose::from_parts(touch - rotation * face, rotation))
}

/// A pistol grip in progress.
#[derive(Debug, Clone)]
pub struct PistolGrip {
    plan: PistolPlan,
    phase: Phase,
    since: f64,
    approach: [FingerApproach; 5],
    hold: [FingerPose; 5],
}

impl PistolGrip {
    /// Starts from the preshape at time `now`.
    pub fn start(plan: PistolPlan, now: f64) -> Self {
        Self {
            plan,
            phase: Phase::Preshape,
            since: now,
            approach: plan.preshape.map(FingerApproach::start),
            hold: plan.preshape,
        }
    }

    /// The phase.
    pub const fn phase(&self) -> Phase {
        self.phase
    }

    /// One cycle: targets and stiffness for every finger, and how many of the
    /// [`HOLDING_FINGERS`] touch.
    pub fn cycle(
        &mut self,
        trigger: TriggerState,
        readings: &[FingerReading; 5],
        now: f64,
        dt: f32,
        cfg: &GraspConfig,
    ) -> ([FingerPose; 5], [f32; 5], u8) {
        let mut targets = self.plan.preshape;
        let mut stiffness = [cfg.free_stiffness; 5];
        if self.phase == Phase::Preshape {
            let done = (0..FINGERS.len()).all(|f| {
                readings[f]
                    .positions()
                    .iter()
                    .zip(&self.plan.preshape[f])
                    .all(|(q, t)| (q - t).abs() <= cfg.preshape_tolerance)
            });
            if done || now - self.since >= cfg.preshape_timeout {
                self.phase = Phase::Approach;
                self.since = now;
            }
        }
        if self.phase == Phase::Approach {
            for f in GRIP_FINGERS {
                let (t, k) = self.approach[f].update(&readings[f], &self.plan.close[f], dt, cfg);
                targets[f] = t;
                stiffness[f] = k;
            }
            if HOLDING_FINGERS
                .iter()
                .all(|&f| self.approach[f].is_touching())
            {
                for f in GRIP_FINGERS {
                    self.hold[f] = self.approach[f]
                        .hold_targets(&CLOSING, cfg)
                        .unwrap_or(self.plan.close[f]);
                }
                self.phase = Phase::Hold;
            }
        }
        if self.phase == Phase::Hold {
            for f in GRIP_FINGERS {
                targets[f] = self.hold[f];
                stiffness[f] = cfg.hold_stiffness;
            }
        }
        // The index: on the trigger once the grip holds, squeezing when told.
        let rest = self.plan.trigger_rest;
        targets[TRIGGER_FINGER] = match (self.phase, trigger) {
            (Phase::Hold, TriggerState::Squeezed) => {
                [rest[0], rest[1] + SQUEEZE[0], rest[2] + SQUEEZE[1]]
            }
            (Phase::Hold, TriggerState::Released) => rest,
            _ => self.plan.preshape[TRIGGER_FINGER],
        };
        // Squeezing is soft: the index pulls the trigger through its travel and then presses
        // no harder than the contact stiffness allows, so it never pushes the tool out of
        // the grip.
        stiffness[TRIGGER_FINGER] = match trigger {
            TriggerState::Squeezed => cfg.contact_stiffness,
            TriggerState::Released => cfg.hold_stiffness,
        };
        let touching = HOLDING_FINGERS
            .iter()
            .filter(|&&f| {
                if self.phase == Phase::Hold {
                    readings[f].link_contact
                } else {
                    self.approach[f].is_touching()
                }
            })
            .count();
        (targets, stiffness, touching as u8)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_plan_keeps_the_index_for_the_trigger() {
        let p = PistolPlan::builtin();
        assert!(!GRIP_FINGERS.contains(&TRIGGER_FINGER));
        assert_eq!(p.close[TRIGGER_FINGER], p.preshape[TRIGGER_FINGER]);
        for f in GRIP_FINGERS {
            assert!(p.close[f][1] > p.preshape[f][1], "finger {f} closes");
        }
    }
}
