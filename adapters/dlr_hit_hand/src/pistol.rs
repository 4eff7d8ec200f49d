//! The pistol grip, as a hand holds a drill: the handle lies across the palm, resting on the
//! thumb's mount (the thenar) and pressed into the palm by middle, ring and little, which close
//! over it with the same contact-aware approach as a box grasp ([`FingerApproach`]); the thumb
//! closes on its front beside the trigger, opposite the palm. Once they touch they squeeze
//! harder than a box grasp
//! ([`GRIP_SQUEEZE`]): the handle is held against its weight and the trigger's push. The index
//! rests on the trigger and squeezes it by flexing its PIP (paper Table II: TRIGSQ/TRIGREL are
//! index flexion/extension), stiff enough to pull a power tool's trigger through its travel
//! ([`TRIGGER_STIFFNESS`]), released again by extending to its rest pose.

use tasklib::adapter::Phase;
use tasklib::state::TriggerState;

use crate::config::{FINGERS, FingerPose, GraspConfig};
use crate::grasp::{CLOSING, FingerApproach, FingerReading};

/// The fingers that close on the handle (as [`FINGERS`]): thumb, middle, ring, little.
pub const GRIP_FINGERS: [usize; 4] = [0, 2, 3, 4];
/// The grip fingers that must touch before it holds: thumb, middle and ring (the little
/// finger reaches the grip's end only; it closes and holds where it stops either way).
pub const HOLDING_FINGERS: [usize; 3] = [0, 2, 3];
/// The grip finger that only rests where it touched, softly: the little finger reaches the
/// handle's end, and pressing there would push the handle along its axis.
pub const RESTING_FINGER: usize = 4;
/// The trigger finger.
pub const TRIGGER_FINGER: usize = 1;
/// How much further than [`PistolPlan::trigger_rest`] the index flexes (MCP, PIP) to squeeze
/// the trigger through its travel and press it against its stop (rad).
pub const SQUEEZE: [f32; 2] = [0.0, 0.68];
/// The index's stiffness while it squeezes (N·m/rad): short of its [`SQUEEZE`] target at the
/// trigger's stop, the PIP presses with its full 0.6 N·m, over 10 N at the fingertip — more
/// than a power tool trigger's full-travel force.
pub const TRIGGER_STIFFNESS: f32 = 10.0;
/// How far beyond the touching pose the grip fingers are commanded to hold (rad), at
/// [`GraspConfig::hold_stiffness`]: up to 1 N·m at the flexion joints (their torque limits
/// cap the PIP's), several newtons of normal force on the handle per finger and tens of
/// newtons from the palm.
pub const GRIP_SQUEEZE: f32 = 0.1;

/// The thumb's abduction in the grip (rad): turned this way its proximal phalanx bears on
/// the handle's front, not on the trigger's slide.
pub const THUMB_ABD: f32 = -0.2;

/// Where the handle's centre sits for the built-in hand (palm frame, m): its back face 2 mm
/// in front of the palm's face (x = 15 mm), its lower face 1.5 mm above the thumb's mount
/// (z = 75 mm), the trigger under the index fingertip.
pub const GRIP_CENTRE: [f32; 3] = [0.032, 0.0118, 0.0915];

/// The pre-programmed pistol approach for the tool at [`pistol_pose`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PistolPlan {
    /// Every finger's pose before closing (as [`FINGERS`]).
    pub preshape: [FingerPose; 5],
    /// Closing targets of the grip fingers (beyond the grip).
    pub close: [FingerPose; 5],
    /// The index by the trigger, released: MCP as when its fingertip cap touches the
    /// trigger's face at PIP ≈ 0.78 rad (a kinematic search), the PIP backed off to 0.45 rad
    /// so that the trigger's spring returns it all the way.
    pub trigger_rest: FingerPose,
}

impl PistolPlan {
    /// The plan for the built-in hand: the thumb opens out of the handle's way and closes over
    /// its front; middle, ring and little start extended (clear of the handle's back face) and
    /// curl over it to full flexion; the index waits above the trigger.
    pub fn builtin() -> Self {
        let index = [0.0, 1.108, 0.45];
        let preshape = [
            [THUMB_ABD, 0.3, 0.3],
            [0.0, index[1] - 0.4, index[2] - 0.3],
            [0.0, 0.0, 0.0],
            [0.0, 0.0, 0.0],
            [0.0, 0.0, 0.0],
        ];
        let mut close = preshape;
        close[0] = [THUMB_ABD, 1.48, 1.13];
        for f in [2, 3, 4] {
            close[f] = [0.0, 1.48, 1.13];
        }
        Self {
            preshape,
            close,
            trigger_rest: index,
        }
    }
}

/// Where the pistol-grip tool ([`engine::PistolSpec`]) sits for the built-in hand: its
/// handle at [`GRIP_CENTRE`] along the palm's width (tool z towards the index), the trigger
/// facing away from the palm (tool x = the palm normal), so the index's flexion pushes it in
/// and the palm takes the push.
pub fn pistol_pose() -> crate::Result<engine::Pose> {
    use engine::{Matrix3, Pose, Rotation, Vec3};
    let rotation = Rotation::from_mat3(&Matrix3::from_cols(Vec3::X, Vec3::NEG_Z, Vec3::Y));
    Ok(Pose::from_parts(Vec3::from_array(GRIP_CENTRE), rotation))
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
                let grip = GraspConfig {
                    hold_squeeze: GRIP_SQUEEZE,
                    max_grip_torque: GRIP_SQUEEZE * cfg.hold_stiffness,
                    ..*cfg
                };
                let rest = GraspConfig {
                    hold_squeeze: 0.0,
                    ..*cfg
                };
                for f in GRIP_FINGERS {
                    let squeeze = if f == RESTING_FINGER { &rest } else { &grip };
                    self.hold[f] = self.approach[f]
                        .hold_targets(&CLOSING, squeeze)
                        .unwrap_or(self.plan.preshape[f]);
                }
                self.phase = Phase::Hold;
            }
        }
        if self.phase == Phase::Hold {
            for f in GRIP_FINGERS {
                targets[f] = self.hold[f];
                stiffness[f] = if f == RESTING_FINGER {
                    cfg.contact_stiffness
                } else {
                    cfg.hold_stiffness
                };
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
        // The index pulls the trigger through its travel against its spring and holds it at
        // its stop; the palm takes the push.
        stiffness[TRIGGER_FINGER] = match (self.phase, trigger) {
            (Phase::Hold, TriggerState::Squeezed) => TRIGGER_STIFFNESS,
            (Phase::Hold, TriggerState::Released) => cfg.hold_stiffness,
            _ => cfg.free_stiffness,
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

    /// The handle lies across the palm: its back face 2 mm in front of the palm's face, its
    /// lower face just above the thumb's mount, its axis along the row of fingers, and the
    /// trigger before the index fingertip when the index flexes.
    #[test]
    fn the_handle_lies_against_the_palm_above_the_thumb_mount() -> crate::Result<()> {
        use engine::Vec3;
        let pose = pistol_pose()?;
        let world = |p: Vec3| pose.translation + pose.rotation * p;
        let [(grip, h), ..] = engine::objects::PISTOL_PARTS;
        assert!((world(grip - Vec3::X * h.x).x - 0.017).abs() < 1e-4);
        assert!((world(grip + Vec3::Y * h.y).z - 0.0765).abs() < 1e-4);
        assert!((pose.rotation * Vec3::Z - Vec3::Y).length() < 1e-5);
        // The index's fingertip cap at the trigger's face when the PIP has flexed 0.33 rad
        // from rest (the search's touching pose).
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
        let mut q = vec![0.0; names.len()];
        let rest = PistolPlan::builtin().trigger_rest;
        for (j, v) in ["index_abd", "index_mcp", "index_pip"].iter().zip(rest) {
            let i = names.iter().position(|n| n == j);
            q[i.ok_or_else(|| crate::Error::MissingJoint((*j).into()))?] = v;
        }
        let pip = names.iter().position(|n| n == "index_pip").unwrap_or(0);
        q[pip] += 0.33;
        let tip = chain.tip(&q, None);
        let (t, th) = engine::objects::PISTOL_PARTS[3];
        let face = world(t + Vec3::X * th.x);
        assert!(
            (tip.x - crate::config::TIP_RADIUS - face.x).abs() < 0.002,
            "{tip} {face}"
        );
        assert!((tip.z - face.z).abs() < th.y, "{tip} {face}");
        Ok(())
    }
}
