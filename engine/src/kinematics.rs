//! Forward kinematics and positional Jacobians of a [`HandModel`], independent of the
//! simulation (for adapters: grasp frames, IK), and the mimic law they share with it
//! ([`Coupling`]).
//!
//! **A mimic follower stops at its own limits; its leader does not.** A URDF `<mimic>` is read
//! as a coupled drive (one motor moving several joints; Gazebo's mimic-joint plugins drive the
//! follower toward `m·q_leader + o` and nothing pulls back on the leader, so the follower's
//! own limits stop it alone): where the coupling would drive the follower past a limit, the
//! follower rests on that limit while the leader goes on through its own range, and the
//! follower follows again once the coupling comes back inside. Stopping the leader instead (a
//! rigid linkage) would take a DoF's commanded range from a limit written on another joint:
//! the Schunk SVH left model's `left_hand_j5` follows the thumb opposition with the right
//! hand's sign, so its limits `[−0.988, 0]` would hold the opposition at 0 for good, where as a
//! drive the opposition moves and `j5` stays at 0. A hand whose linkage does stop its leader
//! says so with the leader's own limits. Forward kinematics, the Jacobians, the task-space
//! chains, the clearance queries placed by them and the simulation ([`crate::Sim`]) all follow
//! this law. A follower whose coupling leaves its limits by less than [`Coupling::ROUNDING`]
//! of the leader's range (a file's rounding: the SVH right model's `j5` stops 4·10⁻⁵ rad before
//! its leader does) follows exactly.

use rapier3d::math::{Pose, Vec3};

use crate::model::{HandModel, JointKind};

/// A mimic follower's law resolved to its independent leader: `multiplier · q + offset` with
/// the leader's position `q` clamped into [`Coupling::leader_range`], the leader positions
/// over which the follower (and every follower between it and the leader) stays inside its
/// own limits. See the [module](self) on why the leader is not stopped.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Coupling {
    /// Model index of the independent leader.
    pub leader: usize,
    /// `∂q_follower/∂q_leader` while the follower moves.
    pub multiplier: f32,
    /// The follower's position when the leader is at 0 (as the coupling says).
    pub offset: f32,
    /// The leader positions `[from, to]` over which the follower moves; beyond them it rests
    /// on a limit. Unbounded on a side where the follower keeps inside its limits over the
    /// leader's own range.
    pub leader_range: (f32, f32),
    /// The follower's own limits.
    pub limits: (f32, f32),
}

impl Coupling {
    /// Share of the leader's range by which a follower may leave its limits and still follow
    /// exactly (a file's rounding).
    pub const ROUNDING: f32 = 1e-3;

    /// The law of model joint `joint`, `None` unless it is a mimic follower.
    pub fn of(model: &HandModel, joint: usize) -> Option<Self> {
        let (leader, multiplier, offset) = model.resolved_mimic(joint)?;
        let lead = model.joints.get(leader)?;
        let (mut from, mut to) = (f32::NEG_INFINITY, f32::INFINITY);
        // The follower and each follower between it and the leader bound the leader's range.
        let mut stage = joint;
        for _ in 0..model.joints.len() {
            let Some((_, m, o)) = model.resolved_mimic(stage) else {
                break;
            };
            let j = &model.joints[stage];
            let (a, b) = preimage(j.lower, j.upper, m, o);
            from = from.max(a);
            to = to.min(b);
            match j.mimic {
                Some(next) if next.leader != leader => stage = next.leader,
                _ => break,
            }
        }
        // Stops the leader never reaches, or reaches within a file's rounding, are no stops.
        let span = lead.upper - lead.lower;
        let slack = if span.is_finite() {
            Self::ROUNDING * span
        } else {
            0.0
        };
        if from <= lead.lower + slack {
            from = f32::NEG_INFINITY;
        }
        if to >= lead.upper - slack {
            to = f32::INFINITY;
        }
        if from > to {
            to = from; // no leader position keeps it inside: it rests at one end
        }
        let f = &model.joints[joint];
        Some(Self {
            leader,
            multiplier,
            offset,
            leader_range: (from, to),
            limits: (f.lower, f.upper),
        })
    }

    /// The follower's position for its leader at `q_leader`.
    pub fn position(&self, q_leader: f32) -> f32 {
        if !self.stops_inside_leader_range() {
            return self.multiplier * q_leader + self.offset;
        }
        let (from, to) = self.leader_range;
        let q = self.multiplier * q_leader.max(from).min(to) + self.offset;
        q.max(self.limits.0).min(self.limits.1)
    }

    /// `∂q_follower/∂q_leader` at `q_leader`: the multiplier, 0 where the follower rests on a
    /// limit.
    pub fn gain(&self, q_leader: f32) -> f32 {
        if self.rests(q_leader) {
            0.0
        } else {
            self.multiplier
        }
    }

    /// Whether the follower rests on a limit with its leader at `q_leader`.
    pub fn rests(&self, q_leader: f32) -> bool {
        let (from, to) = self.leader_range;
        !(from..=to).contains(&q_leader) || from == to
    }

    /// Whether the follower rests on a limit somewhere in its leader's range (the coupling
    /// drives it past its limits there).
    pub fn stops_inside_leader_range(&self) -> bool {
        self.leader_range.0.is_finite() || self.leader_range.1.is_finite()
    }
}

/// A mimic follower resting on its limit where its coupling asks beyond
/// ([`crate::Sim::followers_at_stops`]).
#[derive(Debug, Clone, PartialEq)]
pub struct FollowerAtStop {
    /// The follower joint's name.
    pub joint: String,
    /// Its independent leader's name.
    pub leader: String,
    /// The coupling's multiplier (to the independent leader).
    pub multiplier: f32,
    /// The limit it rests on (rad or m).
    pub limit: f32,
    /// Where the follower is (its limit, within the solver's error; rad or m).
    pub position: f32,
    /// Where the coupling asks it to be (rad or m).
    pub asked: f32,
}

impl std::fmt::Display for FollowerAtStop {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "joint `{}` rests on its limit {} where its mimic coupling ({} × `{}`) asks {:.3}",
            self.joint, self.limit, self.multiplier, self.leader, self.asked
        )
    }
}

/// The leader positions for which `m·q + o` lies in `[lower, upper]`.
fn preimage(lower: f32, upper: f32, m: f32, o: f32) -> (f32, f32) {
    if m == 0.0 {
        return if (lower..=upper).contains(&o) {
            (f32::NEG_INFINITY, f32::INFINITY)
        } else {
            (0.0, 0.0)
        };
    }
    let (a, b) = ((lower - o) / m, (upper - o) / m);
    let (a, b) = if m > 0.0 { (a, b) } else { (b, a) };
    // A continuous follower's infinite limits give NaN only for an infinite offset.
    (
        if a.is_nan() { f32::NEG_INFINITY } else { a },
        if b.is_nan() { f32::INFINITY } else { b },
    )
}

/// Expands independent DoF values (in [`HandModel::dof_joints`] order) into one position per
/// model joint: followers from their mimic law ([`Coupling`], stopped at their limits), fixed
/// joints 0, locked joints at their value.
pub fn expand_dofs(model: &HandModel, dofs: &[f32]) -> Vec<f32> {
    let mut q = vec![0.0f32; model.joints.len()];
    for (k, j) in model.dof_joints().into_iter().enumerate() {
        q[j] = dofs.get(k).copied().unwrap_or(0.0);
    }
    for (j, joint) in model.joints.iter().enumerate() {
        if joint.locked {
            q[j] = joint.lower;
        }
    }
    for j in 0..model.joints.len() {
        if let Some(c) = Coupling::of(model, j) {
            q[j] = c.position(q[c.leader]);
        }
    }
    q
}

/// World pose of every link for joint positions `q` (one per model joint), the root at `base`.
pub fn forward_kinematics(model: &HandModel, q: &[f32], base: Pose) -> Vec<Pose> {
    let mut poses = vec![base; model.links.len()];
    for l in model.links_topological() {
        if let Some(j) = model.links[l].parent_joint {
            let joint = &model.joints[j];
            poses[l] = poses[joint.parent] * joint.child_pose(q.get(j).copied().unwrap_or(0.0));
        }
    }
    poses
}

/// Positional Jacobian of point `p_link` (in link `link`'s frame) with respect to the
/// independent DoF: column `k` is `∂p/∂q_k` in world coordinates (mimic chains included; a
/// follower resting on its limit adds nothing).
pub fn point_jacobian(
    model: &HandModel,
    dofs: &[f32],
    base: Pose,
    link: usize,
    p_link: Vec3,
) -> Vec<Vec3> {
    let q = expand_dofs(model, dofs);
    let poses = forward_kinematics(model, &q, base);
    let p = poses[link].transform_point(p_link);
    let dof_joints = model.dof_joints();
    let mut cols = vec![Vec3::ZERO; dof_joints.len()];
    // Walk up from the link; each joint contributes to its own DoF (or its leader's).
    let mut l = link;
    while let Some(j) = model.links[l].parent_joint {
        let joint = &model.joints[j];
        let (dof_joint, gain) = match Coupling::of(model, j) {
            Some(c) => (c.leader, c.gain(q[c.leader])),
            None => (j, 1.0),
        };
        if joint.is_movable()
            && let Some(k) = dof_joints.iter().position(|&d| d == dof_joint)
        {
            // The joint frame in the world at the current q: parent pose · origin.
            let frame = poses[joint.parent] * joint.origin;
            let axis = frame.rotation * joint.axis;
            let col = match joint.kind {
                JointKind::Prismatic => axis,
                _ => axis.cross(p - frame.translation),
            };
            cols[k] += col * gain;
        }
        l = joint.parent;
    }
    cols
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::taskspace::Chain;
    use crate::urdf::load::load_test_str;

    /// `opp` (0..1) turns link `a` about z; `j5` on it follows `opp` × 1 within its own limits
    /// `[-1, 0.3]` (the SVH left model's mistake, made milder so the follower moves at first);
    /// `j6` follows `j5` × 2 within `[0, 0.4]`, so it stops first, at `opp` = 0.2.
    const STOPS: &str = r#"<robot name="k">
      <link name="base"/><link name="a"/><link name="b"/><link name="c"/>
      <joint name="opp" type="revolute"><parent link="base"/><child link="a"/>
        <axis xyz="0 0 1"/><limit lower="0" upper="1" effort="1" velocity="1"/></joint>
      <joint name="j5" type="revolute"><parent link="a"/><child link="b"/>
        <origin xyz="0.05 0 0"/><axis xyz="0 0 1"/><limit lower="-1" upper="0.3" effort="1" velocity="1"/>
        <mimic joint="opp"/></joint>
      <joint name="j6" type="revolute"><parent link="a"/><child link="c"/>
        <origin xyz="0 0.05 0"/><axis xyz="1 0 0"/><limit lower="0" upper="0.4" effort="1" velocity="1"/>
        <mimic joint="j5" multiplier="2"/></joint>
    </robot>"#;

    #[test]
    fn mimic_followers_stop_at_their_limits_in_kinematics() -> crate::Result<()> {
        let m = load_test_str(STOPS, "stops.urdf")?;
        let (j5, j6) = (
            m.joint_index("j5").unwrap_or(0),
            m.joint_index("j6").unwrap_or(0),
        );
        let c5 = Coupling::of(&m, j5).ok_or(crate::Error::Invalid("j5".into()))?;
        assert_eq!(c5.leader_range, (f32::NEG_INFINITY, 0.3));
        let c6 = Coupling::of(&m, j6).ok_or(crate::Error::Invalid("j6".into()))?;
        assert_eq!((c6.leader, c6.multiplier), (c5.leader, 2.0));
        assert!((c6.leader_range.1 - 0.2).abs() < 1e-6, "{c6:?}");
        for (opp, want5, want6) in [
            (0.1, 0.1, 0.2),
            (0.25, 0.25, 0.4),
            (0.6, 0.3, 0.4),
            (1.0, 0.3, 0.4),
        ] {
            let q = expand_dofs(&m, &[opp]);
            assert!(
                (q[j5] - want5).abs() < 1e-6 && (q[j6] - want6).abs() < 1e-6,
                "{opp}: {q:?}"
            );
        }
        // The tip on `b` turns with `opp` and `j5` together, then with `opp` alone.
        let tip = m.link_index("b").unwrap_or(0);
        let p = Vec3::new(0.02, 0.0, 0.0);
        let chain = Chain::new(&m, "b", p)?;
        for opp in [0.1f32, 0.6] {
            let poses = forward_kinematics(&m, &expand_dofs(&m, &[opp]), Pose::IDENTITY);
            let fk = poses[tip].transform_point(p);
            let turned = opp + opp.min(0.3);
            let want = Vec3::new(0.05 * opp.cos(), 0.05 * opp.sin(), 0.0)
                + Vec3::new(0.02 * turned.cos(), 0.02 * turned.sin(), 0.0);
            assert!((fk - want).length() < 1e-6, "{opp}: {fk:?} vs {want:?}");
            let mut cols = [Vec3::ZERO; crate::taskspace::MAX_CHAIN_DOF];
            assert!((chain.tip(&[opp], Some(&mut cols)) - fk).length() < 1e-6);
            let jac = point_jacobian(&m, &[opp], Pose::IDENTITY, tip, p);
            // ∂tip/∂opp: the whole arm about the base, plus the tip about `b` while j5 follows.
            let gain5 = if opp < 0.3 { 1.0 } else { 0.0 };
            let arm = Vec3::Z.cross(fk);
            let bend = Vec3::Z.cross(fk - poses[tip].translation) * gain5;
            assert!(
                (jac[0] - (arm + bend)).length() < 1e-5,
                "{opp}: {:?}",
                jac[0]
            );
            assert!(
                (cols[0] - jac[0]).length() < 1e-5,
                "{opp}: chain {:?}",
                cols[0]
            );
        }
        Ok(())
    }

    #[test]
    fn jacobian_matches_finite_differences() -> crate::Result<()> {
        let m = crate::builtin::dlr_hit_hand()?;
        let tip = m.link_index("index_tip").unwrap_or(0);
        let n = m.dof_joints().len();
        let dofs: Vec<f32> = (0..n).map(|i| 0.1 + 0.03 * i as f32).collect();
        let jac = point_jacobian(&m, &dofs, Pose::IDENTITY, tip, Vec3::ZERO);
        let f = |d: &[f32]| {
            forward_kinematics(&m, &expand_dofs(&m, d), Pose::IDENTITY)[tip].translation
        };
        for k in 0..n {
            let mut d = dofs.clone();
            d[k] += 1e-3;
            let num = (f(&d) - f(&dofs)) / 1e-3;
            assert!(
                (num - jac[k]).length() < 2e-3,
                "dof {k}: {num:?} vs {:?}",
                jac[k]
            );
        }
        Ok(())
    }
}
