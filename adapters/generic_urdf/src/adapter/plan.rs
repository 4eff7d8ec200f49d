//! The grasp controller's plan per finger mode for a URDF hand: which fingers close from where
//! to where, and how many of them must touch before the hold.

use engine::taskspace::GraspPlan;
use engine::taskspace::controller::N;
use tasklib::gesture::FingerMode;

use super::{FingerCtl, site};

/// How many of a `mode` grasp's `assigned` fingers (the thumb first, then the others nearest
/// it first: [`crate::support::assigned`]) must touch the object before the hold: all of them,
/// but a whole-hand grasp may leave out its last finger, the farthest from the thumb, when it
/// closes past the object's edge (the DLR/HIT Hand II model's little finger, 43 mm from its
/// middle finger's line, misses the 57 mm box its 5-finger grasp search places). One finger
/// more missing is not a whole-hand grasp, and the approach goes on until the grasp times out.
fn must_touch(mode: FingerMode, assigned: usize) -> usize {
    if mode == FingerMode::Five {
        assigned.saturating_sub(1).max(3).min(assigned)
    } else {
        assigned
    }
}

/// The controller's plan for `mode` with the assigned fingers `set`: each closes from its open
/// pose, its free (non-closing) DoF at the grasp search's preshape values where it found one,
/// towards its closed pose; every other DoF stays at rest.
pub(super) fn plan(
    mode: FingerMode,
    set: &[usize],
    fingers: &[FingerCtl],
    found: Option<&site::Found>,
    rest: &[f32],
) -> GraspPlan {
    let preshape = found.map_or(&[][..], |f| f.preshape.as_slice());
    let (mut open, mut close): (Vec<[f32; N]>, Vec<[f32; N]>) = set
        .iter()
        .map(|&f| {
            let ctl = fingers[f].bent(found.map_or(1.0, |f| f.bend));
            (ctl.rest, ctl.close)
        })
        .unzip();
    for (i, &f) in set.iter().enumerate() {
        let ctl = &fingers[f];
        for (j, k) in ctl.dofs.iter().enumerate().take(N) {
            if let Some(&(_, v)) = preshape.iter().find(|(d, _)| d == k) {
                open[i][j] = v;
                if ctl.closing[j] == 0.0 {
                    close[i][j] = v;
                }
            }
        }
    }
    GraspPlan {
        mode,
        must_touch: must_touch(mode, set.len()),
        fingers: set.to_vec(),
        preshape: open,
        close,
        base: rest.to_vec(),
        followers: Vec::new(),
    }
}
