//! What the slave executes: the operator's tasks ([`Control::Task`], TaskMan) or the glove's
//! joint angles mapped directly onto the hand ([`Control::Joint`], the paper's joint-space
//! baseline, Sec. V-B), and the [`Ramp`] that makes a switch between them safe.
//!
//! The two paths command the hand very differently (a latched grasp against an open glove
//! pose, say), so at a switch every joint target is ramped from what the hand was last sent
//! to what the new path asks for, no faster than its whole range in [`RAMP_CYCLES`] control
//! cycles, until the new path's targets are reached; after that they pass unchanged.

use tasklib::effector::{EndEffector, FramePose, JointCommand, JointInfo, JointState, LinkContact};

/// How the slave drives the hand.
#[derive(
    Debug,
    Clone,
    Copy,
    PartialEq,
    Eq,
    Hash,
    Default,
    clap::ValueEnum,
    serde::Serialize,
    serde::Deserialize,
)]
#[serde(rename_all = "kebab-case")]
pub enum Control {
    /// Task space: TaskMan's tasks, executed by the adapter's grasp controller.
    #[default]
    Task,
    /// Joint space: the calibrated glove's joint angles mapped directly onto the hand's
    /// joints (the paper's baseline).
    Joint,
}

impl Control {
    /// `task space` or `joint space`, for sentences.
    pub const fn label(self) -> &'static str {
        match self {
            Control::Task => "task space",
            Control::Joint => "joint space",
        }
    }
}

impl std::fmt::Display for Control {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Control::Task => "task",
            Control::Joint => "joint",
        })
    }
}

/// Glove channels of the index finger's MCP and PIP flexion (CyberGlove order).
pub(crate) const INDEX_FLEXION: [usize; 2] = [4, 5];
/// Mean index flexion (rad) from which the operator is taken to grasp in joint space (the
/// open hand holds ~0.1, a precision grasp ~0.7, a formation keeps the index straight).
pub const GRIP_FLEXION: f32 = 0.4;
/// How far (rad) the index may open from its tightest flexion in a grasp before the grasp
/// ends: an operator opening the glove releases the object, which is then no drop.
pub const RELEASE_OPENING: f32 = 0.15;
/// Cycles at least two hand links must touch the object, the glove closed, before the tray
/// drops away from it (0.2 s: the fingers settle on it first).
pub const SETTLE_CYCLES: u32 = 20;

/// A ramp moves a joint through its whole range in no fewer control cycles than this (0.5 s).
pub const RAMP_CYCLES: f32 = 50.0;
/// The largest step per cycle (rad or m) of a joint whose range is not finite.
const UNBOUNDED_STEP: f32 = 0.02;

/// The rate limit on joint targets after a switch of [`Control`] (see the module docs).
#[derive(Debug, Clone, Default)]
pub struct Ramp {
    /// The targets last sent, per effector joint (empty before the first command).
    last: Vec<f32>,
    /// Whether a switch is being ramped.
    active: bool,
    /// Cycles ramped since the last switch.
    cycles: u64,
    /// The last commands the hand took (after the ramp), per effector joint.
    sent: Vec<JointCommand>,
}

impl Ramp {
    /// Starts ramping from the targets last sent.
    pub fn start(&mut self) {
        self.active = true;
        self.cycles = 0;
    }

    /// Whether a switch is still being ramped.
    pub const fn active(&self) -> bool {
        self.active
    }

    /// Cycles the last switch has been ramped so far.
    pub const fn cycles(&self) -> u64 {
        self.cycles
    }

    /// The joint targets last sent to the hand (effector order), after the ramp.
    pub fn targets(&self) -> &[f32] {
        &self.last
    }

    /// The last commands the hand took (effector order, after the ramp; empty before the
    /// first, and a command the hand refused is not one).
    pub fn sent(&self) -> &[JointCommand] {
        &self.sent
    }

    /// `effector` with this ramp in front of it, for one cycle's commands.
    pub fn wrap<'a>(&'a mut self, effector: &'a mut dyn EndEffector) -> Ramped<'a> {
        Ramped {
            inner: effector,
            ramp: self,
            out: Vec::new(),
        }
    }

    /// Limits `commands` in place (see the module docs) and remembers the targets.
    fn apply(&mut self, joints: &[JointInfo], measured: &[f32], commands: &mut [JointCommand]) {
        if self.last.len() != commands.len() {
            self.last = measured.to_vec();
            self.last.resize(commands.len(), 0.0);
        }
        if self.active {
            let mut caught_up = true;
            for ((c, last), j) in commands.iter_mut().zip(&self.last).zip(joints) {
                let range = j.upper - j.lower;
                let step = if range.is_finite() && range > 0.0 {
                    range / RAMP_CYCLES
                } else {
                    UNBOUNDED_STEP
                };
                let d = c.position - last;
                if d.abs() > step {
                    c.position = last + step.copysign(d);
                    caught_up = false;
                }
            }
            self.cycles += 1;
            self.active = !caught_up;
        }
        for (last, c) in self.last.iter_mut().zip(commands.iter()) {
            *last = c.position;
        }
    }
}

/// An effector behind a [`Ramp`] (see [`Ramp::wrap`]).
pub struct Ramped<'a> {
    inner: &'a mut dyn EndEffector,
    ramp: &'a mut Ramp,
    out: Vec<JointCommand>,
}

impl EndEffector for Ramped<'_> {
    fn joints(&self) -> &[JointInfo] {
        self.inner.joints()
    }

    fn command(&mut self, commands: &[JointCommand]) -> tasklib::Result<()> {
        self.out.clear();
        self.out.extend_from_slice(commands);
        let mut state = vec![JointState::default(); self.inner.joints().len()];
        self.inner.read_state(&mut state)?;
        let measured: Vec<f32> = state.iter().map(|s| s.position).collect();
        if commands.iter().all(|c| c.position.is_finite()) {
            self.ramp
                .apply(self.inner.joints(), &measured, &mut self.out);
        }
        self.inner.command(&self.out)?;
        self.ramp.sent.clone_from(&self.out);
        Ok(())
    }

    fn read_state(&self, out: &mut [JointState]) -> tasklib::Result<()> {
        self.inner.read_state(out)
    }

    fn contacts(&self) -> Vec<LinkContact> {
        self.inner.contacts()
    }

    fn time(&self) -> f64 {
        self.inner.time()
    }

    fn health(&self) -> tasklib::effector::EffectorHealth {
        self.inner.health()
    }

    fn object_pose(&self) -> Option<FramePose> {
        self.inner.object_pose()
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]

    use super::*;

    fn joint(lower: f32, upper: f32) -> JointInfo {
        JointInfo {
            name: "j".into(),
            lower,
            upper,
            max_effort: 1.0,
            max_velocity: 1.0,
        }
    }

    fn cmd(position: f32) -> JointCommand {
        JointCommand {
            position,
            stiffness: 1.0,
            damping: 0.1,
        }
    }

    #[test]
    fn a_switch_ramps_each_target_until_it_is_reached_then_passes_it() {
        let joints = [joint(0.0, 1.0), joint(f32::NEG_INFINITY, f32::INFINITY)];
        let mut ramp = Ramp::default();
        let mut c = [cmd(0.0), cmd(0.0)];
        ramp.apply(&joints, &[0.0, 0.0], &mut c);
        ramp.start();
        let mut steps = 0;
        while ramp.active() {
            let mut c = [cmd(1.0), cmd(-0.1)];
            let before = ramp.targets().to_vec();
            ramp.apply(&joints, &[0.0, 0.0], &mut c);
            assert!((c[0].position - before[0]).abs() <= 1.0 / RAMP_CYCLES + 1e-6);
            assert!((c[1].position - before[1]).abs() <= UNBOUNDED_STEP + 1e-6);
            steps += 1;
            assert!(steps <= 60, "the ramp ends");
        }
        assert!(
            (50..=52).contains(&steps),
            "a whole range in RAMP_CYCLES: {steps}"
        );
        let mut c = [cmd(0.0), cmd(0.3)];
        ramp.apply(&joints, &[0.0, 0.0], &mut c);
        assert_eq!(
            (c[0].position, c[1].position),
            (0.0, 0.3),
            "no ramp between switches"
        );
    }
}
