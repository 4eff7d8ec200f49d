//! The panel of synthetic operators and the two ways they command the hand.

use handyman::operator::{OperatorProfile, SyntheticOperator};
use serde::Serialize;

/// Task space (TaskMan/HandyMan) or joint space (the conventional direct mapping).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
pub enum Space {
    /// HandyMan's task gestures → task commands → the adapter's task-space grasp.
    Task,
    /// The calibrated glove's joint angles → the robot's joints (Sec. V-B, ref. \[3\]).
    Joint,
}

impl Space {
    /// Both, in the tables' order.
    pub const ALL: [Space; 2] = [Space::Task, Space::Joint];

    /// The key in `summary.json` and the CSVs.
    pub const fn key(self) -> &'static str {
        match self {
            Space::Task => "task_space",
            Space::Joint => "joint_space",
        }
    }

    /// The tables' words.
    pub const fn words(self) -> &'static str {
        match self {
            Space::Task => "task space",
            Space::Joint => "joint space",
        }
    }
}

/// The operators of one run: `operators` of them, drawn from `seed`, each with the traits
/// [`OperatorProfile::random`] gives (hand size, sensor gains, stroke habits, thumb lead,
/// tremor, noise); every job makes its own operator from these seeds, so the order jobs run
/// in changes nothing.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct Panel {
    /// The run's seed.
    pub seed: u64,
    /// Each operator's seed.
    pub operators: Vec<u64>,
    /// Table III's attempts per DoF (the paper's 20).
    pub attempts: usize,
}

impl Panel {
    /// `n` operators (at least one) drawn from `seed`, the paper's 20 attempts per DoF.
    pub fn new(n: usize, seed: u64) -> Self {
        let n = n.max(1) as u64;
        Self {
            seed,
            attempts: super::table3::ATTEMPTS,
            operators: (0..n)
                .map(|i| seed.wrapping_mul(1000).wrapping_add(i + 1))
                .collect(),
        }
    }

    /// Operator `i` of the panel (wrapping), its per-stroke variation seeded by `job`.
    pub fn operator(&self, i: usize, job: u64) -> SyntheticOperator {
        let seed = self.operators[i % self.operators.len()];
        SyntheticOperator::with_profile(OperatorProfile::random(seed), seed ^ job.rotate_left(17))
    }

    /// The seed of operator `i` (wrapping).
    pub fn operator_seed(&self, i: usize) -> u64 {
        self.operators[i % self.operators.len()]
    }

    /// A seed for job `k` of experiment `tag`, fixed by the run's seed.
    pub fn job_seed(&self, tag: u64, k: u64) -> u64 {
        self.seed
            .wrapping_mul(0x9e37_79b9_7f4a_7c15)
            .wrapping_add(tag.wrapping_mul(1_000_003))
            .wrapping_add(k)
    }
}
