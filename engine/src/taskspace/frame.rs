//! The manipulation task frame (paper Fig. 10) and the rigid-grasp model.
//!
//! The frame is fixed to the hand (expressed in the root/palm frame) and latched once, at
//! grasp completion:
//! - origin: the centroid of the initial grasp contacts;
//! - X: the bisector of the angle between the thumb and the opposing finger, each finger's
//!   direction taken from its base to its contact (with several opposing fingers, their mean);
//! - Z: the palm normal made orthogonal to X (the grasp approach direction);
//! - Y = Z × X (right-handed).
//!
//! A commanded displacement `d` (the slave's six targets: XR, XT, YR, YT, ZR, ZT in degrees and
//! millimetres, [`tasklib::gesture::Dof::index`] order) is the object's motion in the task
//! frame: `D = translate(t) · rotate(r)`, rotation about the frame origin. Under a rigid grasp
//! every contact moves with the object: `p' = F·D·F⁻¹·p`.

use rapier3d::math::{Pose, Rotation, Vec3};
use tasklib::gesture::Axis;

use crate::error::{Error, Result};

/// A finger's base (first moving joint) and contact point, in the root frame (m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FingerPoint {
    /// The finger's base.
    pub base: Vec3,
    /// Where it touches the object.
    pub contact: Vec3,
}

/// The task frame: fixed to the hand, latched at grasp completion.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TaskFrame {
    pose: Pose,
}

/// Smallest length treated as a direction (m or unitless).
const EPS: f32 = 1e-6;

fn unit(v: Vec3) -> Option<Vec3> {
    let l = v.length();
    (l.is_finite() && l > EPS).then(|| v / l)
}

/// The unit vector of `v` orthogonal to `x` (unit), if `v` is not (nearly) parallel to it.
fn orthogonal(v: Vec3, x: Vec3) -> Option<Vec3> {
    unit(v - x * v.dot(x)).filter(|_| v.length() > EPS)
}

impl TaskFrame {
    /// The frame of a grasp by `thumb` against `opposing` fingers; `palm_normal` (root frame,
    /// pointing out of the palm) fixes Z. Errors on no opposing finger or non-finite input;
    /// degenerate directions fall back to the finger bases' direction towards the centroid
    /// (for X) and the thumb–finger grasp axis (for Z).
    pub fn from_grasp(
        thumb: FingerPoint,
        opposing: &[FingerPoint],
        palm_normal: Vec3,
    ) -> Result<Self> {
        if opposing.is_empty() {
            return Err(Error::Invalid(
                "a task frame needs a finger opposing the thumb".into(),
            ));
        }
        let all = || std::iter::once(&thumb).chain(opposing);
        if all().any(|f| !f.base.is_finite() || !f.contact.is_finite()) || !palm_normal.is_finite()
        {
            return Err(Error::Invalid("non-finite grasp contact".into()));
        }
        let n = (opposing.len() + 1) as f32;
        let origin = all().fold(Vec3::ZERO, |s, f| s + f.contact) / n;
        let bases = all().fold(Vec3::ZERO, |s, f| s + f.base) / n;
        let opp_contact = opposing.iter().fold(Vec3::ZERO, |s, f| s + f.contact) / (n - 1.0);
        let d_thumb = unit(thumb.contact - thumb.base);
        let d_opp = opposing
            .iter()
            .filter_map(|f| unit(f.contact - f.base))
            .fold(Vec3::ZERO, |s, d| s + d);
        let x = match (d_thumb, unit(d_opp)) {
            (Some(t), Some(o)) => unit(t + o),
            _ => None,
        }
        .or_else(|| unit(origin - bases))
        .unwrap_or(Vec3::Z);
        let grasp_axis = opp_contact - thumb.contact;
        let z = orthogonal(palm_normal, x)
            .or_else(|| orthogonal(grasp_axis, x))
            .or_else(|| orthogonal(Vec3::X, x))
            .unwrap_or(Vec3::Y);
        let y = z.cross(x);
        let rotation = Rotation::from_mat3(&rapier3d::math::Matrix3::from_cols(x, y, z));
        Ok(Self {
            pose: Pose::from_parts(origin, rotation.normalize()),
        })
    }

    /// A frame with a given pose in the root frame.
    pub fn from_pose(pose: Pose) -> Self {
        Self { pose }
    }

    /// The frame's pose in the root frame.
    pub fn pose(&self) -> Pose {
        self.pose
    }

    /// The pose as [`tasklib::adapter::Adapter::task_frame_pose`] reports it.
    pub fn frame_pose(&self) -> tasklib::adapter::FramePose {
        to_frame_pose(self.pose)
    }

    /// The frame's origin in the root frame (m).
    pub fn origin(&self) -> Vec3 {
        self.pose.translation
    }

    /// One of the frame's unit axes in the root frame.
    pub fn axis(&self, axis: Axis) -> Vec3 {
        let local = match axis {
            Axis::X => Vec3::X,
            Axis::Y => Vec3::Y,
            Axis::Z => Vec3::Z,
        };
        self.pose.rotation * local
    }

    /// The object's motion in the root frame for slave targets `targets` (degrees and
    /// millimetres, Dof order): `F·D·F⁻¹` with `D` from [`displacement_pose`].
    pub fn object_motion(&self, targets: &[f32; 6]) -> Pose {
        self.motion(displacement_pose(targets))
    }

    /// The root-frame motion `F·D·F⁻¹` of a displacement `d` in the task frame.
    pub fn motion(&self, d: Pose) -> Pose {
        self.pose * d * self.pose.inverse()
    }

    /// The inverse of [`TaskFrame::motion`]: a root-frame motion as a displacement in the task
    /// frame, `F⁻¹·M·F`.
    pub fn in_frame(&self, motion: Pose) -> Pose {
        self.pose.inverse() * motion * self.pose
    }

    /// The inverse of [`TaskFrame::object_motion`]: the six displacements (degrees and
    /// millimetres, Dof order) of a root-frame motion, e.g. an object's measured pose change.
    pub fn displacement_of(&self, motion: Pose) -> [f32; 6] {
        let d = self.in_frame(motion);
        let r = d.rotation.to_scaled_axis() * (180.0 / std::f32::consts::PI);
        let t = d.translation * 1e3;
        [r.x, t.x, r.y, t.y, r.z, t.z]
    }
}

/// The displacement `D = translate(t) · rotate(r)` of six targets (degrees and millimetres,
/// Dof order) taken as one rotation vector and one translation. Non-finite targets count as 0.
pub fn displacement_pose(targets: &[f32; 6]) -> Pose {
    advance(Pose::IDENTITY, &[0.0; 6], targets)
}

/// Displacement `d` moved on by the change of the slave's targets from `from` to `to`
/// (degrees and millimetres, Dof order): the translation by the change along the task
/// frame's axes, the rotation by the change about them, applied after what `d` has turned
/// already. A rotation gesture thus always turns the object about the frame's own axis —
/// however far the other rotations have gone — where one rotation vector of all three
/// targets would turn it about a tilted axis. Non-finite targets change nothing.
pub fn advance(d: Pose, from: &[f32; 6], to: &[f32; 6]) -> Pose {
    let delta = |i: usize| {
        let v = to[i] - from[i];
        if v.is_finite() { v } else { 0.0 }
    };
    let r = Vec3::new(delta(0), delta(2), delta(4)) * (std::f32::consts::PI / 180.0);
    let t = Vec3::new(delta(1), delta(3), delta(5)) * 1e-3;
    Pose::from_parts(
        d.translation + t,
        (Rotation::from_scaled_axis(r) * d.rotation).normalize(),
    )
}

/// The rigid-grasp model: initial contacts that move with the object.
#[derive(Debug, Clone, PartialEq)]
pub struct RigidGrasp {
    frame: TaskFrame,
    contacts: Vec<Vec3>,
}

impl RigidGrasp {
    /// A grasp with task frame `frame` and initial contacts (root frame, m).
    pub fn new(frame: TaskFrame, contacts: Vec<Vec3>) -> Self {
        Self { frame, contacts }
    }

    /// The task frame.
    pub fn frame(&self) -> &TaskFrame {
        &self.frame
    }

    /// The initial contacts.
    pub fn contacts(&self) -> &[Vec3] {
        &self.contacts
    }

    /// Where each contact must go for displacement `targets`; writes one point per contact
    /// into `out` (extra entries of `out` are left alone).
    pub fn contact_targets(&self, targets: &[f32; 6], out: &mut [Vec3]) {
        self.contacts_moved(displacement_pose(targets), out);
    }

    /// Where each contact must go for displacement `d` in the task frame; writes one point
    /// per contact into `out` (extra entries of `out` are left alone).
    pub fn contacts_moved(&self, d: Pose, out: &mut [Vec3]) {
        let m = self.frame.motion(d);
        for (o, p) in out.iter_mut().zip(&self.contacts) {
            *o = m.transform_point(*p);
        }
    }
}

/// An engine pose as the adapter interface carries it (plain arrays, no physics types).
pub fn to_frame_pose(pose: Pose) -> tasklib::adapter::FramePose {
    tasklib::adapter::FramePose {
        origin: pose.translation.to_array(),
        rotation: pose.rotation.to_array(),
    }
}

/// The engine pose of an adapter-interface pose (its rotation normalised).
pub fn from_frame_pose(pose: &tasklib::adapter::FramePose) -> Pose {
    Pose::from_parts(
        Vec3::from_array(pose.origin),
        Rotation::from_array(pose.rotation).normalize(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: Vec3, b: Vec3) -> bool {
        (a - b).length() < 1e-5
    }

    #[test]
    fn frame_axes_follow_the_bisector_and_palm_normal() {
        // Thumb and finger both pointing up (+z) and towards each other along x.
        let thumb = FingerPoint {
            base: Vec3::new(0.06, 0.0, 0.0),
            contact: Vec3::new(0.02, 0.0, 0.1),
        };
        let finger = FingerPoint {
            base: Vec3::new(-0.06, 0.0, 0.0),
            contact: Vec3::new(-0.02, 0.0, 0.1),
        };
        let f = TaskFrame::from_grasp(thumb, &[finger], Vec3::X).unwrap();
        assert!(
            close(f.origin(), Vec3::new(0.0, 0.0, 0.1)),
            "{:?}",
            f.origin()
        );
        let x = f.axis(Axis::X);
        assert!(
            close(x, Vec3::Z),
            "symmetric pinch: X is the bisector: {x:?}"
        );
        assert!(f.axis(Axis::Z).dot(x).abs() < 1e-6);
        assert!(f.axis(Axis::Z).dot(Vec3::X) > 0.9);
        assert!(close(
            f.axis(Axis::X).cross(f.axis(Axis::Y)),
            f.axis(Axis::Z)
        ));
        assert!(TaskFrame::from_grasp(thumb, &[], Vec3::X).is_err());
        let bad = FingerPoint {
            base: Vec3::NAN,
            contact: Vec3::ZERO,
        };
        assert!(TaskFrame::from_grasp(bad, &[finger], Vec3::X).is_err());
    }

    #[test]
    fn degenerate_directions_still_give_an_orthonormal_frame() {
        let p = FingerPoint {
            base: Vec3::ZERO,
            contact: Vec3::ZERO,
        };
        let f = TaskFrame::from_grasp(p, &[p], Vec3::ZERO).unwrap();
        let (x, y, z) = (f.axis(Axis::X), f.axis(Axis::Y), f.axis(Axis::Z));
        assert!((x.length() - 1.0).abs() < 1e-5 && x.dot(y).abs() < 1e-5 && z.dot(x).abs() < 1e-5);
    }

    #[test]
    fn motion_round_trips_and_moves_contacts_rigidly() {
        let pose = Pose::from_parts(
            Vec3::new(0.03, 0.02, 0.18),
            Rotation::from_scaled_axis(Vec3::new(0.3, -0.2, 0.5)),
        );
        let f = TaskFrame::from_pose(pose);
        let targets = [5.0, 10.0, -3.0, 2.0, 8.0, -4.0];
        let m = f.object_motion(&targets);
        let back = f.displacement_of(m);
        for (a, b) in targets.iter().zip(back) {
            assert!((a - b).abs() < 1e-3, "{targets:?} vs {back:?}");
        }
        let d = displacement_pose(&targets);
        let again = f.in_frame(f.motion(d));
        assert!(
            close(again.translation, d.translation),
            "{again:?} vs {d:?}"
        );
        assert!(again.rotation.angle_between(d.rotation) < 1e-3, "{again:?}");
        // Pure XT moves every contact by 10 mm along the frame's X.
        let g = RigidGrasp::new(
            f,
            vec![Vec3::new(0.05, 0.0, 0.2), Vec3::new(0.0, 0.03, 0.17)],
        );
        let mut out = [Vec3::ZERO; 2];
        g.contact_targets(&[0.0, 10.0, 0.0, 0.0, 0.0, 0.0], &mut out);
        for (o, c) in out.iter().zip(g.contacts()) {
            assert!(close(*o - *c, f.axis(Axis::X) * 0.01), "{o:?}");
        }
        // Rotation about Z keeps distances to the origin and between contacts.
        g.contact_targets(&[0.0, 0.0, 0.0, 0.0, 30.0, 0.0], &mut out);
        let c = g.contacts();
        assert!(((out[0] - out[1]).length() - (c[0] - c[1]).length()).abs() < 1e-6);
        assert!(((out[0] - f.origin()).length() - (c[0] - f.origin()).length()).abs() < 1e-6);
    }

    #[test]
    fn a_rotation_turns_about_the_frames_own_axis_however_far_the_others_went() {
        let f = TaskFrame::from_pose(Pose::from_parts(
            Vec3::new(0.01, 0.0, 0.15),
            Rotation::from_scaled_axis(Vec3::new(0.2, 0.4, -0.1)),
        ));
        let turned = [0.0, 5.0, 30.0, 0.0, -20.0, 0.0];
        let start = advance(Pose::IDENTITY, &[0.0; 6], &turned);
        let mut more = turned;
        more[0] = 15.0;
        let end = advance(start, &turned, &more);
        let d = f.displacement_of(f.motion(end) * f.motion(start).inverse());
        assert!((d[0] - 15.0).abs() < 1e-3, "{d:?}");
        assert!(
            d[2].abs() < 1e-3 && d[4].abs() < 1e-3,
            "only X turned: {d:?}"
        );
        // One rotation vector of all three targets would have turned it about a tilted axis.
        let tilted = f.displacement_of(f.object_motion(&more) * f.object_motion(&turned).inverse());
        assert!(tilted[2].abs().max(tilted[4].abs()) > 1.0, "{tilted:?}");
        // Translation adds along the frame's axes; non-finite targets change nothing.
        let mut nan = more;
        nan[3] = f32::NAN;
        let same = advance(end, &more, &nan);
        assert!(same.translation.abs_diff_eq(end.translation, 1e-7));
        assert!(same.rotation.abs_diff_eq(end.rotation, 1e-6));
    }
}
