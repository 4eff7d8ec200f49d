//! Round fingertips: whether the collision shape at a finger's tip point is a sphere cap, and
//! if so its centre and radius, so the task space can let the tip roll on the object
//! ([`engine::taskspace::FingerSpec::rolling_radius`]).
//!
//! A sphere, or a capsule's end, is read off the geometry. A mesh (or any other shape) counts
//! as a cap when every vertex beyond the would-be centre (along the finger) lies on one sphere
//! through the tip point, within [`FIT_TOLERANCE`] of its radius, and the cap is sampled by
//! at least [`MIN_CAP_VERTICES`] vertices.

use engine::model::{Geometry, HandModel};
use engine::{Pose, Vec3};

/// Relative tolerance of a vertex's distance from the cap centre.
const FIT_TOLERANCE: f32 = 0.06;
/// Fewer cap vertices than this is no evidence of a round tip.
const MIN_CAP_VERTICES: usize = 12;
/// Radii outside this range (m) are not fingertip caps.
const RADIUS_RANGE: (f32, f32) = (0.002, 0.04);

/// A fingertip's sphere cap, in the world frame of the analysis pose.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Cap {
    /// Centre (m).
    pub centre: Vec3,
    /// Radius (m).
    pub radius: f32,
}

/// The cap of `links`' collision shapes that reaches furthest along `dir` to the tip point
/// `tip` (world frame, `poses` of the analysis pose); `None` when that shape is not round.
pub(super) fn tip_cap(
    model: &HandModel,
    poses: &[Pose],
    links: &[usize],
    tip: Vec3,
    dir: Vec3,
) -> Option<Cap> {
    if dir == Vec3::ZERO {
        return None;
    }
    // The shape holding the tip point: the one reaching furthest along `dir`.
    let mut best: Option<(f32, Pose, &Geometry)> = None;
    for &l in links {
        for s in &model.links.get(l)?.collisions {
            let pose = poses.get(l).copied()? * s.origin;
            let reach = reach_along(&s.geometry, pose, dir);
            if best.is_none_or(|(b, _, _)| reach > b) {
                best = Some((reach, pose, &s.geometry));
            }
        }
    }
    let (_, pose, geometry) = best?;
    let cap = match geometry {
        Geometry::Sphere { radius } => Some(Cap {
            centre: pose.translation,
            radius: *radius,
        }),
        Geometry::Capsule { radius, length } => {
            let axis = pose.rotation * Vec3::Z;
            let end = if axis.dot(dir) >= 0.0 { 0.5 } else { -0.5 };
            Some(Cap {
                centre: pose.translation + axis * (end * length),
                radius: *radius,
            })
        }
        Geometry::Mesh(m) => {
            let vertices: Vec<Vec3> = m.all_vertices().map(|v| pose.transform_point(v)).collect();
            fit_cap(&vertices, tip, dir)
        }
        Geometry::Box { .. } | Geometry::Cylinder { .. } => None,
    }?;
    let ok = cap.radius >= RADIUS_RANGE.0
        && cap.radius <= RADIUS_RANGE.1
        && ((tip - cap.centre).length() - cap.radius).abs() <= FIT_TOLERANCE * cap.radius;
    ok.then_some(cap)
}

/// How far a shape reaches along `dir` (world frame).
fn reach_along(g: &Geometry, pose: Pose, dir: Vec3) -> f32 {
    let c = pose.translation.dot(dir);
    match g {
        Geometry::Sphere { radius } => c + radius,
        Geometry::Capsule { radius, length } => {
            c + (pose.rotation * Vec3::Z).dot(dir).abs() * length / 2.0 + radius
        }
        Geometry::Box { half_extents } => {
            let local = pose.rotation.inverse() * dir;
            c + local.abs().dot(*half_extents)
        }
        Geometry::Cylinder { radius, length } => {
            let a = (pose.rotation * Vec3::Z).dot(dir);
            c + a.abs() * length / 2.0 + radius * (1.0 - a * a).max(0.0).sqrt()
        }
        Geometry::Mesh(m) => m
            .all_vertices()
            .map(|v| pose.transform_point(v).dot(dir))
            .fold(f32::NEG_INFINITY, f32::max),
    }
}

/// A sphere cap at `tip` (the mesh's furthest point along `dir`) fitting `vertices`: a
/// least-squares sphere through the vertices near the tip, accepted when every vertex of the
/// cap (beyond its centre along `dir`) lies on it.
fn fit_cap(vertices: &[Vec3], tip: Vec3, dir: Vec3) -> Option<Cap> {
    let depth = |v: Vec3| (tip - v).dot(dir);
    let perp = |v: Vec3| {
        let d = v - tip;
        (d - dir * d.dot(dir)).length()
    };
    let extent = vertices.iter().map(|&v| depth(v)).fold(0.0f32, f32::max);
    // A first guess of the radius: the widest section within half the shape's length of the
    // tip (a little more than the radius when the tip point is off the cap's axis).
    let guess = vertices
        .iter()
        .filter(|&&v| depth(v) <= extent / 2.0)
        .map(|&v| perp(v))
        .fold(0.0f32, f32::max);
    if guess <= 0.0 || !guess.is_finite() {
        return None;
    }
    let near: Vec<Vec3> = vertices
        .iter()
        .copied()
        .filter(|&v| depth(v) <= guess)
        .collect();
    let (centre, radius) = fit_sphere(&near)?;
    let cap: Vec<Vec3> = vertices
        .iter()
        .copied()
        .filter(|&v| (v - centre).dot(dir) > 0.05 * radius)
        .collect();
    let round = cap
        .iter()
        .all(|&v| ((v - centre).length() - radius).abs() <= FIT_TOLERANCE * radius);
    (round && cap.len() >= MIN_CAP_VERTICES).then_some(Cap { centre, radius })
}

/// The least-squares sphere through `points` (algebraic fit: `|p|² = 2 c·p + d`, solved by
/// SVD), as centre and radius; `None` when the points do not span a sphere.
fn fit_sphere(points: &[Vec3]) -> Option<(Vec3, f32)> {
    if points.len() < 4 {
        return None;
    }
    // Relative to the mean, in f64, for conditioning.
    let mean = points.iter().fold(Vec3::ZERO, |s, p| s + *p) / points.len() as f32;
    let n = points.len();
    let mut a = nalgebra::DMatrix::<f64>::zeros(n, 4);
    let mut b = nalgebra::DVector::<f64>::zeros(n);
    for (i, p) in points.iter().enumerate() {
        let v = (*p - mean).as_dvec3();
        a.set_row(
            i,
            &nalgebra::RowVector4::new(2.0 * v.x, 2.0 * v.y, 2.0 * v.z, 1.0),
        );
        b[i] = v.length_squared();
    }
    let svd = a.svd(true, true);
    // Points on a plane or a line do not span a sphere: a vanishing singular value.
    let (lo, hi) = svd
        .singular_values
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(lo, hi), s| {
            (lo.min(*s), hi.max(*s))
        });
    if !(hi > 0.0 && lo > hi * 1e-9) {
        return None;
    }
    let x = svd.solve(&b, 0.0).ok()?;
    let c = Vec3::new(x[0] as f32, x[1] as f32, x[2] as f32);
    let r2 = x[3] + (x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
    (r2 > 0.0 && r2.is_finite()).then(|| (mean + c, r2.sqrt() as f32))
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;

    /// A hemisphere of radius `r` on a cylinder, the cap towards +z, as vertices.
    fn capped_cylinder(r: f32) -> Vec<Vec3> {
        let mut v = Vec::new();
        for i in 0..16 {
            let a = i as f32 * std::f32::consts::TAU / 16.0;
            for k in 0..5 {
                let e = k as f32 * std::f32::consts::FRAC_PI_2 / 5.0;
                v.push(Vec3::new(
                    r * e.cos() * a.cos(),
                    r * e.cos() * a.sin(),
                    r * e.sin(),
                ));
            }
            v.push(Vec3::new(r * a.cos(), r * a.sin(), -0.02));
        }
        v.push(Vec3::new(0.0, 0.0, r));
        v
    }

    #[test]
    fn a_hemispherical_mesh_tip_is_a_cap_and_a_box_is_not() {
        let v = capped_cylinder(0.012);
        let cap = fit_cap(&v, Vec3::new(0.0, 0.0, 0.012), Vec3::Z).unwrap();
        assert!((cap.radius - 0.012).abs() < 1e-4, "{cap:?}");
        assert!(cap.centre.length() < 1e-4, "{cap:?}");
        let cube: Vec<Vec3> = (0..8)
            .map(|i| {
                let s = |b: usize| if i & b == 0 { -0.01 } else { 0.01 };
                Vec3::new(s(1), s(2), s(4))
            })
            .collect();
        assert!(fit_cap(&cube, Vec3::new(0.01, 0.01, 0.01), Vec3::Z).is_none());
    }

    #[test]
    fn an_off_axis_tip_point_still_finds_the_cap() {
        let v = capped_cylinder(0.012);
        let dir = Vec3::new(0.1, 0.0, 1.0).normalize();
        let tip = dir * 0.012;
        let cap = fit_cap(&v, tip, dir).unwrap();
        assert!((cap.radius - 0.012).abs() < 3e-4, "{cap:?}");
        assert!(cap.centre.length() < 5e-4, "{cap:?}");
    }
}
