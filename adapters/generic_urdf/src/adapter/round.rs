//! The round grasp search: a ball the fingertips press at from around it, for hands whose
//! fingers cannot press square on a box (three equal fingers at 120°, a claw).
//!
//! As in [`super::site`], the assigned fingers close along straight lines in joint space and
//! the first finger's free DoF are searched. At each pose the ball touching every tip surface
//! has its centre on the line through the tips' circumcentre normal to their plane; the search
//! tries heights along that line and keeps the poses where each tip's closing motion points
//! at the centre (the worst cosine is the score). The ball must stay clear of every link but
//! the fingertips where they meet it and on the way there.
//!
//! Fingers that close as their joints' ranges say may meet the ball nearly straight, at the
//! end of their reach, where they hold it but cannot move it along their length. The search
//! therefore also tries curling them at their distal joints ([`BENDS`]) and keeps the
//! closure whose grasp the fingertips can follow the most small strokes from under inverse
//! kinematics ([`strokes_followed`]), the most natural closure first among equals. Every
//! pose must press the ball about as hard from each side ([`MAX_BALANCE`]), or the squeeze
//! itself pushes it out.

use engine::taskspace::{HandChains, IkParams};
use engine::{Rotation, Vec3};

use super::site::{self, CLOSURE_STEPS, Candidate, Clearance, DS, Found, PRESHAPE_STEPS, Touch};
use super::{FingerCtl, GraspSite};

/// Heights of the ball's centre above and below the tips' plane tried, as shares of the
/// circumradius.
const HEIGHTS: [f32; 7] = [-0.75, -0.5, -0.25, 0.0, 0.25, 0.5, 0.75];
/// The smallest ball, as a share of the fingers' mean length, and the size preferred among
/// the poses that press about as straight: smaller than a box's ([`site::MIN_GAP_SHARE`]),
/// since a ball the fingers hold from around it sits where they are still nearly straight,
/// and a smaller one leaves them room to move it (on the D'Claw, 80 mm at half the finger
/// length verified 2 strokes, 70 mm at a quarter 4).
const MIN_BALL_SHARE: f32 = 0.15;
const PREFERRED_BALL_SHARE: f32 = 0.25;
/// The worst pressing cosine a round grasp needs (0.6, about 53°): a tip pressing more obliquely
/// slides off the ball.
const MIN_SCORE: f32 = 0.6;

/// Closure profiles tried, as the share of its closing range each finger's first (proximal)
/// closing joint moves while its other closing joints move theirs: 1 closes the finger as its
/// ranges say, 0 curls it at its distal joints alone, less opens the proximal joint outwards
/// (a claw). The D'Claw's fingers meet the ball nearly straight at 1 and follow 2 of the 12
/// strokes there; its claw (-0.25) follows 8.
const BENDS: [f32; 4] = [1.0, 0.5, 0.0, -0.25];
/// The strokes a grasp's fingertips must follow kinematically ([`strokes_followed`]): this
/// far along and about each of three axes through the ball's centre (m, rad) — more than the
/// verification's 5 mm / 5°, so a grasp at the edge of its reach does not count.
const STROKE_M: f32 = 0.008;
const STROKE_RAD: f32 = 0.14;
/// The strokes [`strokes_followed`] tries: along and about each of three axes, both ways.
const STROKES: usize = 3 * 2 * 2;
/// A fingertip further than this from its stroke's target (m) does not follow it.
const FOLLOW_TOLERANCE: f32 = 0.0005;

/// The most the tips' pressing directions (each towards the ball's centre) may leave
/// unbalanced, as the length of their mean: the squeeze pushes the ball along their sum, and
/// friction at the tips must hold that share of it. Tips all above (or all below) the ball's
/// equator squeeze it out: on the D'Claw a claw with the tips 25 mm over the centre of a
/// 66 mm ball (0.63) dropped it in every stroke; 0.25–0.4 verify 7–8 of its 12 strokes.
const MAX_BALANCE: f32 = 0.3;

/// The centre of the circle through `a`, `b`, `c`, and the unit normal of their plane.
fn circumcentre(a: Vec3, b: Vec3, c: Vec3) -> Option<(Vec3, Vec3)> {
    let (u, v) = (b - a, c - a);
    let n = u.cross(v);
    let n2 = n.length_squared();
    if n2 < 1e-12 {
        return None;
    }
    let centre =
        a + (n.cross(u) * v.length_squared() + v.cross(n) * u.length_squared()) / (2.0 * n2);
    Some((centre, n / n2.sqrt()))
}

/// Searches a round grasp of exactly three `assigned` fingers from the open pose `open`.
pub(super) fn search(
    chains: &HandChains,
    fingers: &[FingerCtl],
    radii: &[f32],
    assigned: &[usize],
    open: &[f32],
    clearance: &Clearance<'_>,
) -> Option<Found> {
    let mut best: Option<(usize, Found)> = None;
    for bend in BENDS {
        let bent: Vec<FingerCtl> = fingers.iter().map(|f| f.bent(bend)).collect();
        let Some((found, s)) = search_bent(chains, &bent, radii, assigned, open, clearance, bend)
        else {
            continue;
        };
        let ctl: Vec<&FingerCtl> = assigned.iter().filter_map(|&f| bent.get(f)).collect();
        let mut q = open.to_vec();
        site::pose(&mut q, &ctl, &found.preshape, s, s);
        let followed = strokes_followed(chains, assigned, &q, &found.site);
        if best.as_ref().is_none_or(|(n, _)| followed > *n) {
            best = Some((followed, found));
        }
        if followed == STROKES {
            break;
        }
    }
    best.map(|(_, found)| found)
}

/// How many of the [`STROKES`] strokes (±[`STROKE_M`] along, ±[`STROKE_RAD`] about the site's grasp
/// axis, its spread and their normal, through the ball's centre) the `assigned` fingertips
/// follow from the DoF values `q` under inverse kinematics, each as if glued to the ball,
/// within [`FOLLOW_TOLERANCE`] and their joints' limits.
fn strokes_followed(chains: &HandChains, assigned: &[usize], q: &[f32], site: &GraspSite) -> usize {
    let centre = Vec3::from_array(site.centre);
    let axis = Vec3::from_array(site.axis);
    let spread = Vec3::from_array(site.spread);
    let axes = [axis, spread, axis.cross(spread).normalize_or_zero()];
    let tips: Vec<(usize, Vec3)> = assigned
        .iter()
        .filter_map(|&f| Some((f, chains.tip(f, q)?)))
        .collect();
    let params = IkParams::default();
    let mut trial = q.to_vec();
    let strokes = axes.into_iter().flat_map(|a| {
        [1.0f32, -1.0].into_iter().flat_map(move |sign| {
            [
                (a * sign * STROKE_M, Rotation::IDENTITY),
                (Vec3::ZERO, Rotation::from_axis_angle(a, sign * STROKE_RAD)),
            ]
        })
    });
    strokes
        .filter(|(shift, turn)| {
            trial.copy_from_slice(q);
            tips.iter().all(|&(f, p)| {
                let target = centre + *shift + *turn * (p - centre);
                chains.fingers().get(f).is_some_and(|finger| {
                    finger
                        .chain
                        .solve(target, &mut trial, &params)
                        .is_ok_and(|s| s.error <= FOLLOW_TOLERANCE)
                })
            })
        })
        .count()
}

/// The round grasp of the three `assigned` fingers closing as `fingers` say (each already
/// [`FingerCtl::bent`] by `bend`), and the closure where their tips meet the ball.
fn search_bent(
    chains: &HandChains,
    fingers: &[FingerCtl],
    radii: &[f32],
    assigned: &[usize],
    open: &[f32],
    clearance: &Clearance<'_>,
    bend: f32,
) -> Option<(Found, f32)> {
    let &[first, second, third] = assigned else {
        return None;
    };
    let ctl: Vec<&FingerCtl> = assigned
        .iter()
        .map(|&f| fingers.get(f))
        .collect::<Option<_>>()?;
    let radius = |f: usize| radii.get(f).copied().unwrap_or(0.0);
    let length = site::mean_length(chains, assigned, open);
    let (min_d, preferred) = (MIN_BALL_SHARE * length, PREFERRED_BALL_SHARE * length);
    let free = site::free_dofs(ctl[0]);
    let tip = |q: &[f32], f: usize| chains.tip(f, q).unwrap_or(Vec3::ZERO);
    let mut q = open.to_vec();
    let mut pre: Vec<(usize, f32)> = Vec::new();
    let mut candidates: Vec<Candidate> = Vec::new();
    for combo in 0..PRESHAPE_STEPS.pow(free.len() as u32) {
        site::preshape(combo, &free, &mut pre);
        // One closure for all three: equal fingers close alike.
        for a in 1..=CLOSURE_STEPS {
            let s = a as f32 / (CLOSURE_STEPS + 1) as f32;
            site::pose(&mut q, &ctl, &pre, s, s);
            let tips = [tip(&q, first), tip(&q, second), tip(&q, third)];
            site::pose(&mut q, &ctl, &pre, s + DS, s + DS);
            let moves = [
                tip(&q, first) - tips[0],
                tip(&q, second) - tips[1],
                tip(&q, third) - tips[2],
            ];
            let Some((cc, normal)) = circumcentre(tips[0], tips[1], tips[2]) else {
                continue;
            };
            let r_circle = (tips[0] - cc).length();
            for h in HEIGHTS {
                let centre = cc + normal * (h * r_circle);
                let score = tips
                    .iter()
                    .zip(&moves)
                    .map(|(p, m)| m.normalize_or_zero().dot((centre - *p).normalize_or_zero()))
                    .fold(f32::INFINITY, f32::min);
                let reach = (tips[0] - centre).length();
                let r_tip = assigned.iter().map(|&f| radius(f)).sum::<f32>() / 3.0;
                let diameter = 2.0 * (reach - r_tip);
                let balance = (tips
                    .iter()
                    .fold(Vec3::ZERO, |a, p| a + (centre - *p).normalize_or_zero())
                    / 3.0)
                    .length();
                if score < MIN_SCORE
                    || balance > MAX_BALANCE
                    || diameter < min_d
                    || !diameter.is_finite()
                {
                    continue;
                }
                let axis = (centre - tips[0]).normalize_or_zero();
                let across = tips[2] - tips[1];
                let spread = (across - axis * across.dot(axis)).normalize_or_zero();
                let found = Found {
                    site: GraspSite {
                        centre: centre.to_array(),
                        axis: axis.to_array(),
                        spread: spread.to_array(),
                        width: diameter,
                        round: true,
                    },
                    preshape: pre.clone(),
                    touch: Touch::Fingertips,
                    bend,
                };
                candidates.push((score, diameter, found, [s, s]));
            }
        }
    }
    candidates.sort_by(|a, b| b.0.total_cmp(&a.0));
    let mut q = open.to_vec();
    let clear = |c: &Candidate| {
        site::sweep_is_clear(&mut q, open, &ctl, assigned, chains, radii, &c.2)
            && site::approach_is_clear(
                &mut q,
                &ctl,
                &c.2,
                c.3,
                assigned,
                clearance,
                Touch::Fingertips,
            )
    };
    site::pick(&candidates, preferred, clear).map(|c| (c.2.clone(), c.3[0]))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn circumcentre_of_a_right_triangle_is_its_hypotenuse_midpoint() {
        let (c, n) = circumcentre(Vec3::ZERO, Vec3::X * 2.0, Vec3::Y * 2.0).unwrap_or_default();
        assert!((c - Vec3::new(1.0, 1.0, 0.0)).length() < 1e-6, "{c}");
        assert!((n - Vec3::Z).length() < 1e-6, "{n}");
        assert!(
            circumcentre(Vec3::ZERO, Vec3::X, Vec3::X * 2.0).is_none(),
            "collinear"
        );
    }
}
