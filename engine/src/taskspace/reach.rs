//! Following the slave's targets inside the grasp's reach ([`TaskSpace::step`]): the rate
//! limit, the workspace's edge, and what happens to a command beyond it.

use rapier3d::math::Pose;

use super::{TaskSpace, frame, grasp};
use crate::error::Result;
use crate::taskspace::SolveReport;

/// Slowest a command turning back moves the object back while the excess stored up beyond
/// the edge bleeds off (share of the command's rate).
const MIN_RETURN_RATE: f32 = 0.25;

/// What [`TaskSpace::step`] remembers between cycles of one grasp.
#[derive(Debug, Clone)]
pub(super) struct Reach {
    /// The targets as far as they have been followed (rate-limited, per DoF).
    pub ramped: [f32; 6],
    /// The displacement solved for: `ramped`'s path, each change applied about the task
    /// frame's axes ([`frame::advance`]).
    pub moved: Pose,
    /// Per DoF, the command beyond the grasp's reach that is not followed.
    windup: [f32; 6],
    /// Per DoF, the side (+1 or −1) of the workspace's edge it was last stopped at, 0 when
    /// it has moved away from it since.
    edge: [f32; 6],
    /// The targets of the last cycle (to tell a command turning back).
    last: [f32; 6],
}

impl Default for Reach {
    fn default() -> Self {
        Self {
            ramped: [0.0; 6],
            moved: Pose::IDENTITY,
            windup: [0.0; 6],
            edge: [0.0; 6],
            last: [0.0; 6],
        }
    }
}

impl Reach {
    /// The displacement to move towards for `targets`: the targets less the excess beyond
    /// the edge. While a DoF's command turns back the excess bleeds off in proportion, so the
    /// object moves back at once and is back at the grasp's zero when the command is (the
    /// object turns back at `goal / target` of the command's rate, at least
    /// [`MIN_RETURN_RATE`]): an operator who went too far and comes back as far ends where
    /// they started, not at the opposite edge.
    fn goal(&mut self, targets: &[f32; 6]) -> [f32; 6] {
        let mut goal = *targets;
        for k in 0..6 {
            let t = targets[k];
            if !t.is_finite() {
                continue;
            }
            let (last, w) = (self.last[k], self.windup[k]);
            let back = t - last;
            if w * back < 0.0 {
                let rate = if last * w > 0.0 {
                    ((last - w) / last).clamp(MIN_RETURN_RATE, 1.0)
                } else {
                    MIN_RETURN_RATE
                };
                self.windup[k] = w - w.signum() * ((1.0 - rate) * back.abs()).min(w.abs());
            }
            self.last[k] = t;
            goal[k] = t - self.windup[k];
        }
        goal
    }

    /// Records that the DoFs of `to` that differ from `ramped` moved there; one whose command
    /// (`goal`) took it away from the edge it was stopped at is no longer at it (one that only
    /// gave way still is).
    fn moved_to(&mut self, to: [f32; 6], moved: Pose, goal: &[f32; 6]) {
        for k in 0..6 {
            let d = to[k] - self.ramped[k];
            if d * self.edge[k] < 0.0 && d * (goal[k] - self.ramped[k]) > 0.0 {
                self.edge[k] = 0.0;
            }
        }
        self.ramped = to;
        self.moved = moved;
    }
}

impl TaskSpace {
    /// One control cycle of a latched grasp: moves the displacement solved for towards
    /// `targets` by at most `max_step` per DoF (mm or deg, [`grasp::ramp`]: a jumping
    /// target moves the object at a bounded speed), each change about the task frame's own
    /// axes ([`frame::advance`]), and [`Self::solve`]s it into `q` (the warm start).
    ///
    /// When the IK misses by more than `tolerance` (m) the step is out of the grasp's reach:
    /// each moving DoF is then tried alone — and, if that misses too, with every DoF stopped
    /// at the workspace's edge giving way by one step towards the inside — and one that still
    /// cannot move stays where it is while the others go on. The command a DoF cannot follow
    /// is not stored up (anti-windup): once the object stands at the edge of the grasp's
    /// workspace, the command turning back moves it back at once, and the excess bleeds off
    /// in proportion on the way, so the object is back at the grasp's zero when the command
    /// is. While the measured object does not follow ([`Self::correct`]) no DoF moves further
    /// out; when it has not followed for long, the command beyond is dropped as at the edge —
    /// the edge of the grasp's workspace as the object measures it (its contacts can move it
    /// no further), reported as one. Returns the report and whether a DoF was out of reach.
    pub fn step(
        &mut self,
        targets: &[f32; 6],
        max_step: f32,
        tolerance: f32,
        q: &mut [f32],
    ) -> Result<(SolveReport, bool)> {
        self.q_before.clear();
        self.q_before.extend_from_slice(q);
        let goal = self.reach.goal(targets);
        let before = self.reach.ramped;
        let mut wanted = before;
        grasp::ramp(&mut wanted, &goal, max_step);
        let gave_up = std::mem::take(&mut self.tracking.gave_up);
        self.tracking.held = false;
        // Whether the object's edge stopped a DoF: it did not follow for long, and what the
        // command asked beyond is dropped — the grasp's workspace as the object measures it.
        let mut object_edge = false;
        if self.tracking.lagging || gave_up {
            // The object does not follow (it lags, it slips, it is held back): no DoF goes
            // further out until it does. Once it has not followed for long, what the command
            // asked meanwhile is dropped, as beyond the workspace's edge.
            for k in 0..6 {
                if wanted[k].abs() > before[k].abs() && targets[k].is_finite() {
                    if gave_up {
                        self.reach.windup[k] = targets[k] - before[k];
                        self.reach.edge[k] = (wanted[k] - before[k]).signum();
                        object_edge = true;
                    }
                    wanted[k] = before[k];
                    self.tracking.held = true;
                }
            }
        }
        let moved = frame::advance(self.reach.moved, &before, &wanted);
        let report = self.solve_displacement(moved, q)?;
        if report.max_error <= tolerance {
            self.reach.moved_to(wanted, moved, &goal);
            return Ok((report, object_edge));
        }
        // Out of reach together: one DoF at a time, from the last pose that was reached. A
        // step that misses by no more than that pose does (it may itself be marginal) is
        // taken: it does not go further out of reach.
        q.copy_from_slice(&self.q_before);
        let mut trial_q = std::mem::take(&mut self.q_trial);
        trial_q.clear();
        trial_q.extend_from_slice(q);
        let mut miss = self
            .solve_displacement(self.reach.moved, &mut trial_q)?
            .max_error;
        for k in 0..6 {
            let from = self.reach.ramped;
            if wanted[k] == from[k] {
                continue;
            }
            let mut trial = from;
            trial[k] = wanted[k];
            let mut accepted = false;
            for give_way in [false, true] {
                if give_way {
                    // The DoFs stopped at an edge step back inside, so this one can move.
                    let at_edge: Vec<usize> = (0..6)
                        .filter(|&j| j != k && self.reach.edge[j] != 0.0)
                        .collect();
                    if at_edge.is_empty() {
                        break;
                    }
                    for &j in &at_edge {
                        trial[j] = from[j] - self.reach.edge[j] * max_step;
                    }
                }
                trial_q.clear();
                trial_q.extend_from_slice(q);
                let trial_moved = frame::advance(self.reach.moved, &from, &trial);
                let e = self
                    .solve_displacement(trial_moved, &mut trial_q)?
                    .max_error;
                if e <= tolerance.max(miss) {
                    miss = e;
                    q.copy_from_slice(&trial_q);
                    for j in (0..6).filter(|&j| j != k && trial[j] != from[j]) {
                        if targets[j].is_finite() {
                            // It stays where it gave way to: the rest is beyond reach.
                            self.reach.windup[j] = targets[j] - trial[j];
                        }
                    }
                    self.reach.moved_to(trial, trial_moved, &goal);
                    accepted = true;
                    break;
                }
            }
            if !accepted && targets[k].is_finite() {
                self.reach.windup[k] = targets[k] - from[k];
                self.reach.edge[k] = (wanted[k] - from[k]).signum();
            }
        }
        self.q_trial = trial_q;
        Ok((report, true))
    }
}
