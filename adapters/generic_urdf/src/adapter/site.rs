//! The grasp pose search: where a grasp's fingertips meet an object, found kinematically.
//!
//! The assigned fingers close along straight lines in joint space from their open pose to
//! their closed one (as the approach moves them); the thumb's non-closing DoF (opposition,
//! rotation) are free preshape values. Over a grid of those values and of the thumb's and the
//! opposing fingers' closure, the search picks the pose where the tips press straight at each
//! other — the thumb tip's closing motion along the grasp axis, each opposing tip's against
//! it — with at least [`MIN_GAP_SHARE`] of a finger's length between the tip surfaces. The
//! object of that width, centred between the tips, is touched by the tip pads when the fingers
//! get there; the thumb's preshape sweep (its free DoF moving from open to their values, the
//! thumb still open) must keep its tip clear of the object, so placing the object before the
//! grasp starts is safe. The object must also stay clear of every other link — the palm, the
//! fingers' inner phalanges, the fingers left at rest — both where the tips meet it and on the
//! way there ([`Clearance`]): an object wedged against a palm or a proximal phalanx is held
//! there, and the fingertips cannot move it. Every assigned finger must also reach the object
//! as it closes on ([`reached`]): the tips meet it on average, and a finger off to the side
//! of the others can close past its edge.

use engine::clearance::HandShapes;
use engine::kinematics::{expand_dofs, forward_kinematics};
use engine::taskspace::HandChains;
use engine::{HandModel, Pose, Vec3};

use super::{FingerCtl, GraspSite, N};

/// The smallest object the search places, as a share of the opposing fingers' mean length…
pub(super) const MIN_GAP_SHARE: f32 = 0.25;
/// …and the size it prefers among the poses that press about as straight
/// ([`SCORE_SLACK`]): a larger object keeps the round tips away from its edges while they
/// roll (on the Allegro, 35 % put the index and middle caps ~5 mm from the box's edges and
/// rotations leaked ~1° into the other axes).
const PREFERRED_GAP_SHARE: f32 = 0.5;
/// Poses whose pressing directions are within this (cosine) of the best count as as good.
const SCORE_SLACK: f32 = 0.05;
/// Points checked along the preshape sweep.
const SWEEP_STEPS: usize = 8;
/// Closure steps (share of the way from open to closed) the search tries.
pub(super) const CLOSURE_STEPS: usize = 18;
/// Values tried per free thumb DoF across its range.
pub(super) const PRESHAPE_STEPS: usize = 7;
/// At most this many non-closing thumb DoF are searched (the rest stay open).
const MAX_FREE_DOF: usize = 2;
/// Closure step for the tips' closing directions.
pub(super) const DS: f32 = 0.02;
/// How far (m) every link but the grasping fingertips stays from the object.
const CLEARANCE: f32 = 0.002;
/// Points checked along the approach, from open to where the tips meet the object.
const APPROACH_STEPS: usize = 4;
/// Points checked from where the tips meet the object to the fingers' closed pose, for
/// every finger reaching it ([`reached`]).
const REACH_STEPS: usize = 8;

/// At most this many candidates (best pressing first) are tested for clearance before the
/// search gives up on a kind of grasp.
const MAX_CHECKED: usize = 400;

/// Which links of the grasping fingers a found grasp lets touch its object.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Touch {
    /// Only the fingertips (the distal phalanges): a precision grasp, which can move the
    /// object in task space.
    Fingertips,
    /// Any link of the grasping fingers, the palm and the other fingers still clear: a grasp
    /// that holds the object with inner phalanges too.
    Fingers,
}

/// The hand's shapes for the clearance test, and which of its links belong to each finger.
pub(super) struct Clearance<'a> {
    /// The hand model.
    pub model: &'a HandModel,
    /// Its collision shapes.
    pub shapes: &'a HandShapes,
    /// Per finger, its fingertip links (from its last moving joint to its tip).
    pub tips: &'a [Vec<usize>],
    /// Per finger, all its links.
    pub links: &'a [Vec<usize>],
}

impl Clearance<'_> {
    /// The links that overlap the object of `site` at the model DoF values `q`, other than
    /// those of the `assigned` fingers that `touch` allows.
    pub(super) fn touching(
        &self,
        q: &[f32],
        site: &GraspSite,
        assigned: &[usize],
        touch: Touch,
    ) -> Vec<usize> {
        let skip: Vec<usize> = assigned
            .iter()
            .filter_map(|&f| self.allowed(touch).get(f))
            .flatten()
            .copied()
            .collect();
        self.overlapping(q, site, &skip)
    }

    /// Per finger, the links `touch` lets touch the object.
    fn allowed(&self, touch: Touch) -> &[Vec<usize>] {
        match touch {
            Touch::Fingertips => self.tips,
            Touch::Fingers => self.links,
        }
    }

    /// The links other than `skip` that overlap the object of `site` at the model DoF values
    /// `q` (within [`CLEARANCE`]).
    fn overlapping(&self, q: &[f32], site: &GraspSite, skip: &[usize]) -> Vec<usize> {
        let poses = forward_kinematics(self.model, &expand_dofs(self.model, q), Pose::IDENTITY);
        if site.round {
            return self.shapes.overlapping_ball(
                &poses,
                Vec3::from_array(site.centre),
                site.width / 2.0,
                CLEARANCE,
                skip,
            );
        }
        let half = Vec3::splat(site.width / 2.0);
        self.shapes
            .overlapping(&poses, site.pose(), half, CLEARANCE, skip)
    }

    /// Which of the `assigned` fingers touch the object of `site` at `q` with a link `touch`
    /// allows.
    fn reaching(&self, q: &[f32], site: &GraspSite, assigned: &[usize], touch: Touch) -> Vec<bool> {
        let near = self.overlapping(q, site, &[]);
        assigned
            .iter()
            .map(|&f| {
                self.allowed(touch)
                    .get(f)
                    .is_some_and(|links| links.iter().any(|l| near.contains(l)))
            })
            .collect()
    }
}

/// What the search found for one grasp.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Found {
    /// The object placement.
    pub site: GraspSite,
    /// Preshape values of model DoF (index, value) that differ from the open pose: the thumb's
    /// free DoF.
    pub preshape: Vec<(usize, f32)>,
    /// Which links of the fingers touch the object.
    pub touch: Touch,
    /// How the fingers close ([`FingerCtl::bent`]): 1 as their joints' ranges say.
    pub bend: f32,
}

/// The fingers' pose at closure `s_thumb` / `s_others` with the thumb preshape `pre`.
pub(super) fn pose(
    q: &mut [f32],
    fingers: &[&FingerCtl],
    pre: &[(usize, f32)],
    s_thumb: f32,
    s_others: f32,
) {
    for (i, f) in fingers.iter().enumerate().rev() {
        let s = if i == 0 { s_thumb } else { s_others };
        for (j, &k) in f.dofs.iter().enumerate().take(N) {
            if f.closing[j] != 0.0 {
                q[k] = f.rest[j] + s * (f.close[j] - f.rest[j]);
            }
        }
    }
    for &(k, v) in pre {
        q[k] = v;
    }
}

/// Searches the grasp of `assigned` (the thumb first) from the open pose `open` (model DoF);
/// `radii` are the fingers' tip cap radii (0 when the tip point is on the surface).
pub(super) fn search(
    chains: &HandChains,
    fingers: &[FingerCtl],
    radii: &[f32],
    assigned: &[usize],
    open: &[f32],
    clearance: &Clearance<'_>,
) -> Option<Found> {
    let ctl: Vec<&FingerCtl> = assigned
        .iter()
        .map(|&f| fingers.get(f))
        .collect::<Option<_>>()?;
    let (&thumb, others) = assigned.split_first()?;
    if others.is_empty() {
        return None;
    }
    let r_thumb = radii.get(thumb).copied().unwrap_or(0.0);
    let r_others = others
        .iter()
        .map(|&f| radii.get(f).copied().unwrap_or(0.0))
        .sum::<f32>()
        / others.len() as f32;
    let length = mean_length(chains, others, open);
    let min_gap = MIN_GAP_SHARE * length;
    let preferred = PREFERRED_GAP_SHARE * length;
    let free = free_dofs(ctl[0]);
    let combos = PRESHAPE_STEPS.pow(free.len() as u32);
    let mut q = open.to_vec();
    let mut candidates: Vec<Candidate> = Vec::new();
    let mut pre: Vec<(usize, f32)> = Vec::with_capacity(free.len());
    let tip = |q: &[f32], f: usize| chains.tip(f, q).unwrap_or(Vec3::ZERO);
    for combo in 0..combos {
        preshape(combo, &free, &mut pre);
        for a in 1..=CLOSURE_STEPS {
            let s_t = a as f32 / (CLOSURE_STEPS + 1) as f32;
            for b in 1..=CLOSURE_STEPS {
                let s_o = b as f32 / (CLOSURE_STEPS + 1) as f32;
                pose(&mut q, &ctl, &pre, s_t, s_o);
                let t = tip(&q, thumb);
                let tips: Vec<Vec3> = others.iter().map(|&f| tip(&q, f)).collect();
                let o = tips.iter().fold(Vec3::ZERO, |s, p| s + *p) / tips.len() as f32;
                let d = o - t;
                let gap = d.length() - r_thumb - r_others;
                if gap < min_gap || !gap.is_finite() {
                    continue;
                }
                let axis = d.normalize();
                pose(&mut q, &ctl, &pre, s_t + DS, s_o + DS);
                let cos_t = (tip(&q, thumb) - t).normalize_or_zero().dot(axis);
                let cos_o = others
                    .iter()
                    .zip(&tips)
                    .map(|(&f, p)| -(tip(&q, f) - *p).normalize_or_zero().dot(axis))
                    .fold(f32::INFINITY, f32::min);
                let score = cos_t.min(cos_o);
                if score > 0.0 {
                    let centre = t + axis * (r_thumb + gap / 2.0);
                    let across = match (tips.first(), tips.last()) {
                        (Some(a), Some(b)) => *b - *a,
                        _ => Vec3::ZERO,
                    };
                    let spread = (across - axis * across.dot(axis)).normalize_or_zero();
                    let found = Found {
                        site: GraspSite {
                            centre: centre.to_array(),
                            axis: axis.to_array(),
                            spread: spread.to_array(),
                            width: gap,
                            round: false,
                        },
                        preshape: pre.clone(),
                        touch: Touch::Fingertips,
                        bend: 1.0,
                    };
                    candidates.push((score, gap, found, [s_t, s_o]));
                }
            }
        }
    }
    candidates.sort_by(|a, b| b.0.total_cmp(&a.0));
    let mut q = open.to_vec();
    // Fingertips only where the hand can; else a grasp its inner phalanges join (a power grasp).
    [Touch::Fingertips, Touch::Fingers]
        .into_iter()
        .find_map(|touch| {
            let clear = |c: &Candidate| {
                sweep_is_clear(&mut q, open, &ctl, assigned, chains, radii, &c.2)
                    && approach_is_clear(&mut q, &ctl, &c.2, c.3, assigned, clearance, touch)
            };
            pick(&candidates, preferred, clear).map(|c| Found {
                touch,
                ..c.2.clone()
            })
        })
}

/// The mean length (base to tip, open) of `fingers`.
pub(super) fn mean_length(chains: &HandChains, fingers: &[usize], open: &[f32]) -> f32 {
    let lengths: Vec<f32> = fingers
        .iter()
        .filter_map(|&f| {
            let c = &chains.fingers().get(f)?.chain;
            Some((c.tip(open, None) - c.base(open)).length())
        })
        .collect();
    lengths.iter().sum::<f32>() / lengths.len().max(1) as f32
}

/// The first finger's free DoF (model index, range): those that do not close it, with a range
/// to search (at most [`MAX_FREE_DOF`]).
pub(super) fn free_dofs(first: &FingerCtl) -> Vec<(usize, f32, f32)> {
    first
        .dofs
        .iter()
        .enumerate()
        .take(N)
        .filter(|&(j, _)| first.closing[j] == 0.0 && first.range[j].1 > first.range[j].0)
        .map(|(j, &k)| (k, first.range[j].0, first.range[j].1))
        .take(MAX_FREE_DOF)
        .collect()
}

/// The `combo`-th preshape of the grid over `free` ([`PRESHAPE_STEPS`] values per DoF), into
/// `pre`.
pub(super) fn preshape(combo: usize, free: &[(usize, f32, f32)], pre: &mut Vec<(usize, f32)>) {
    pre.clear();
    let mut c = combo;
    for &(k, lo, hi) in free {
        let step = c % PRESHAPE_STEPS;
        c /= PRESHAPE_STEPS;
        pre.push((
            k,
            lo + (hi - lo) * step as f32 / (PRESHAPE_STEPS - 1) as f32,
        ));
    }
}

/// A grasp candidate: its pressing score, its size (m), what it places and the closure
/// (thumb, others) where the tips meet the object.
pub(super) type Candidate = (f32, f32, Found, [f32; 2]);

/// The candidate to take from `candidates` (best pressing first): among those that press
/// within [`SCORE_SLACK`] of the best one that is `clear` (of the first [`MAX_CHECKED`]), the
/// one nearest `preferred` in size that is clear too.
pub(super) fn pick(
    candidates: &[Candidate],
    preferred: f32,
    mut clear: impl FnMut(&Candidate) -> bool,
) -> Option<&Candidate> {
    let top = candidates.iter().take(MAX_CHECKED).find(|c| clear(c))?.0;
    let mut pool: Vec<&Candidate> = candidates
        .iter()
        .filter(|c| c.0 >= top - SCORE_SLACK)
        .collect();
    pool.sort_by(|a, b| {
        (a.1 - preferred)
            .abs()
            .total_cmp(&(b.1 - preferred).abs())
            .then(b.0.total_cmp(&a.0))
    });
    pool.into_iter().find(|c| clear(c))
}

/// Whether no link but those `touch` allows comes near `found`'s object while the fingers
/// close from open (at the preshape) to where the tips meet it (closure `s`), and every
/// assigned finger reaches it with such a link by the end of its closing range ([`reached`]).
pub(super) fn approach_is_clear(
    q: &mut [f32],
    ctl: &[&FingerCtl],
    found: &Found,
    s: [f32; 2],
    assigned: &[usize],
    clearance: &Clearance<'_>,
    touch: Touch,
) -> bool {
    (0..=APPROACH_STEPS).all(|u| {
        let share = u as f32 / APPROACH_STEPS as f32;
        pose(q, ctl, &found.preshape, share * s[0], share * s[1]);
        clearance
            .touching(q, &found.site, assigned, touch)
            .is_empty()
    }) && reached(q, ctl, found, s, assigned, clearance, touch)
}

/// Whether each of the `assigned` fingers, closing on from where the tips meet `found`'s
/// object (closure `s`) to the end of its range, touches the object with a link `touch`
/// allows. The tips meet it on average; a finger far to the side of the others (the little
/// finger of a wide hand) can close past the object's edge and never touch it, and the
/// grasp then never holds.
pub(super) fn reached(
    q: &mut [f32],
    ctl: &[&FingerCtl],
    found: &Found,
    s: [f32; 2],
    assigned: &[usize],
    clearance: &Clearance<'_>,
    touch: Touch,
) -> bool {
    let mut reached = vec![false; assigned.len()];
    for u in 0..=REACH_STEPS {
        let share = u as f32 / REACH_STEPS as f32;
        let at = s.map(|s| s + share * (1.0 - s));
        pose(q, ctl, &found.preshape, at[0], at[1]);
        let now = clearance.reaching(q, &found.site, assigned, touch);
        for (r, n) in reached.iter_mut().zip(now) {
            *r |= n;
        }
        if reached.iter().all(|r| *r) {
            return true;
        }
    }
    false
}

/// Whether the open fingertips stay out of the object while the thumb's free DoF move from
/// open to `found`'s preshape (the object's bounding sphere, plus the tip radius).
pub(super) fn sweep_is_clear(
    q: &mut [f32],
    open: &[f32],
    ctl: &[&FingerCtl],
    assigned: &[usize],
    chains: &HandChains,
    radii: &[f32],
    found: &Found,
) -> bool {
    let centre = Vec3::from_array(found.site.centre);
    // The object's bounding sphere: a ball's own, a box's through its corners.
    let half_diagonal = if found.site.round {
        found.site.width / 2.0
    } else {
        found.site.width * 3f32.sqrt() / 2.0
    };
    let mut pre = found.preshape.clone();
    (0..=SWEEP_STEPS).all(|u| {
        let share = u as f32 / SWEEP_STEPS as f32;
        for (p, &(k, v)) in pre.iter_mut().zip(&found.preshape) {
            *p = (k, open[k] + share * (v - open[k]));
        }
        pose(q, ctl, &pre, 0.0, 0.0);
        assigned.iter().all(|&f| {
            let r = radii.get(f).copied().unwrap_or(0.0);
            chains
                .tip(f, q)
                .is_some_and(|p| (p - centre).length() > half_diagonal + r)
        })
    })
}
