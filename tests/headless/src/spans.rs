//! Table IV's spans of a grasp, measured the way `taskman scenario` runs tasks: from a fresh
//! grasp of the box, each direction of each DoF is commanded Table IV's whole range, and a
//! DoF's span is how far the object went both ways together (at most 2× the table) while held.

use tasklib::Gesture;
use tasklib::gesture::{Dof, FingerMode, Manipulation};
use taskman::scenario::{DirectSlave, TaskStep, run_steps};

/// Table IV of the paper (deg or mm), [`Dof::index`] order.
pub const TABLE_IV: [f32; 6] = [20.0, 17.0, 15.0, 26.0, 31.0, 26.0];

/// How far one direction of one DoF went from a fresh grasp.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stroke {
    /// The manipulation commanded.
    pub manip: Manipulation,
    /// How far the object went the commanded way (deg or mm; negative: the other way).
    pub achieved: f32,
    /// Whether the hand lost the object.
    pub dropped: bool,
}

/// The spans (deg or mm, [`Dof::index`] order; 0 where `mode` has no such DoF) of a `mode`
/// grasp in the workcells `fresh` makes (one per stroke), and each stroke.
pub fn spans(mut fresh: impl FnMut() -> DirectSlave, mode: FingerMode) -> ([f32; 6], Vec<Stroke>) {
    let mut span = [0.0f32; 6];
    let mut strokes = Vec::new();
    for manip in Manipulation::ALL.into_iter().filter(|m| mode.allows(m.dof)) {
        let mut rig = fresh();
        let steps = [
            TaskStep {
                task: Gesture::Grasp(mode.grasp()),
                amount: 0.0,
            },
            TaskStep {
                task: Gesture::Manipulate { mode, manip },
                amount: manip.dir.sign() * TABLE_IV[manip.dof.index()],
            },
        ];
        let r = run_steps(&mut rig, &steps);
        let Some(moved) = r.get(1) else { continue };
        let achieved = moved.achieved * manip.dir.sign();
        if achieved > 0.0 && !moved.dropped {
            span[manip.dof.index()] += achieved;
        }
        strokes.push(Stroke {
            manip,
            achieved,
            dropped: moved.dropped,
        });
    }
    (span, strokes)
}

/// Each span as a share of Table IV (0 where `mode` has no such DoF).
pub fn shares(span: &[f32; 6]) -> [f32; 6] {
    std::array::from_fn(|d| span[d] / TABLE_IV[d])
}

/// `mode`'s DoF in [`Dof::ALL`] order.
pub fn dofs(mode: FingerMode) -> impl Iterator<Item = Dof> {
    Dof::ALL.into_iter().filter(move |&d| mode.allows(d))
}
