//! The physical outcome of an attempt: what the slave side measured about the object each
//! cycle ([`ObjectOutcome`]) and the verdict on whether the prompt achieved what it asks for
//! ([`OutcomeVerdict`]) — a grasp holds the object, a manipulation moves it along the
//! commanded DoF, nothing drops it.

use serde::{Deserialize, Serialize};

use crate::training::text;
use tasklib::gesture::{Dof, Gesture};

/// What the slave side measured about the object in one cycle (the simulation's tracker).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ObjectOutcome {
    /// Whether the hand holds the object.
    pub held: bool,
    /// The object's displacement since the grasp latched, in the task frame, DoF order XR,
    /// XT, YR, YT, ZR, ZT (degrees and mm) — index with [`Dof::index`].
    pub displacement: [f32; 6],
    /// Whether it is dropped (it left a grasp that held it, or lies out of reach).
    pub dropped: bool,
    /// The hand's total normal force on it (N), where the slave side measures it.
    #[serde(default)]
    pub grip_force_n: Option<f32>,
}

impl ObjectOutcome {
    /// The displacement along `d` (mm or degrees; 0 when not finite).
    pub fn along(&self, d: Dof) -> f32 {
        let v = self.displacement[d.index()];
        if v.is_finite() { v } else { 0.0 }
    }
}

/// Whether an attempt achieved its prompt physically (present when outcomes were observed).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct OutcomeVerdict {
    /// Whether the hand held the object at the end of the attempt.
    pub held: bool,
    /// For manipulation prompts: the object's motion along the commanded DoF, signed along
    /// the DoF's axis (mm or degrees), from the start of the target's window — the furthest it
    /// got in the commanded direction (a return stroke afterwards does not undo it), or, when
    /// it went further the other way and never far enough the commanded way, that (opposite
    /// sign). `None` for other prompts.
    pub moved: Option<f32>,
    /// Whether the object was dropped during the attempt (one already lost when the attempt
    /// began does not count).
    pub dropped: bool,
    /// Whether the prompt was achieved: recognized, and the physical requirement met.
    pub achieved: bool,
}

/// What a prompt asks of the object, beyond being recognized.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Requirement {
    /// Only that nothing is dropped (standby, formations, the trigger).
    NoDrop,
    /// The object is held at the end (grasps).
    Hold,
    /// Held at the end and moved along `dof` by `sign` × at least the threshold.
    Move { dof: Dof, sign: f32 },
}

fn requirement(target: Gesture) -> Requirement {
    match target {
        Gesture::Grasp(_) => Requirement::Hold,
        Gesture::Manipulate { manip, .. } => Requirement::Move {
            dof: manip.dof,
            sign: manip.dir.sign(),
        },
        Gesture::Standby | Gesture::Formation(_) | Gesture::Trigger(_) => Requirement::NoDrop,
    }
}

/// Whether a drop happened in `outcomes`: one reports dropped after an earlier one did not.
fn new_drop(outcomes: &[Option<ObjectOutcome>]) -> bool {
    let mut prev: Option<bool> = None;
    for o in outcomes.iter().flatten() {
        if o.dropped && prev == Some(false) {
            return true;
        }
        prev = Some(o.dropped);
    }
    false
}

/// The signed motion along `dof` over `window` from `reference` (see [`OutcomeVerdict::moved`]).
fn motion(
    window: &[Option<ObjectOutcome>],
    reference: &ObjectOutcome,
    dof: Dof,
    sign: f32,
    min_motion: f32,
) -> f32 {
    let r = reference.along(dof);
    let (fwd, back) = window
        .iter()
        .flatten()
        .map(|o| sign * (o.along(dof) - r))
        .fold((0.0f32, 0.0f32), |(f, b), p| (f.max(p), b.max(-p)));
    let along = if fwd >= min_motion || fwd >= back {
        fwd
    } else {
        -back
    };
    sign * along
}

/// Judges an attempt at `target` from its per-cycle `outcomes` (`None` where a cycle had no
/// measurement). The target's window starts at index `from` (after its prerequisites): a
/// manipulation's motion is measured from the outcome there (the latest at or before it, else
/// the first after). `recognized` is whether the recognizer saw the target; `min_motion` the
/// motion a manipulation needs (mm or degrees). `None` when no cycle had an outcome.
pub fn judge(
    target: Gesture,
    recognized: bool,
    outcomes: &[Option<ObjectOutcome>],
    from: usize,
    min_motion: f32,
) -> Option<OutcomeVerdict> {
    let last = outcomes.iter().flatten().next_back()?;
    let from = from.min(outcomes.len());
    let dropped = new_drop(outcomes);
    let held = last.held;
    let (moved, physical) = match requirement(target) {
        Requirement::NoDrop => (None, true),
        Requirement::Hold => (None, held),
        Requirement::Move { dof, sign } => {
            let reference = outcomes[..(from + 1).min(outcomes.len())]
                .iter()
                .flatten()
                .next_back()
                .or_else(|| outcomes[from..].iter().flatten().next())
                .unwrap_or(last);
            let m = motion(&outcomes[from..], reference, dof, sign, min_motion);
            (Some(m), held && sign * m >= min_motion)
        }
    };
    Some(OutcomeVerdict {
        held,
        moved,
        dropped,
        achieved: recognized && physical && !dropped,
    })
}

/// What the trainee reads about the outcome: why a recognized attempt did not achieve its
/// prompt ("the gesture was recognized, but the hand did not hold the object"), a drop, or
/// what the object did when it went well. `None` when there is nothing to say.
pub(crate) fn feedback(target: Gesture, recognized: bool, v: &OutcomeVerdict) -> Option<String> {
    let but = if recognized {
        "the gesture was recognized, but "
    } else {
        ""
    };
    if v.dropped {
        return Some(format!("{but}the object was dropped"));
    }
    if !recognized {
        return None;
    }
    let req = requirement(target);
    if req != Requirement::NoDrop && !v.held {
        return Some(format!("{but}the hand did not hold the object"));
    }
    match (req, v.moved) {
        (Requirement::Move { dof, sign }, Some(m)) => {
            let dir = if sign > 0.0 { "+" } else { "-" };
            let along = format!("along {} {dir}", text::dof_name(dof));
            let unit = dof.unit();
            Some(if v.achieved {
                format!("the object moved {:.1} {unit} {along}", m.abs())
            } else if sign * m < 0.0 {
                format!(
                    "{but}the object did not move {along} (it moved {:.1} {unit} the other way)",
                    m.abs()
                )
            } else {
                format!(
                    "{but}the object did not move {along} (moved {:.1} {unit})",
                    m.abs()
                )
            })
        }
        (Requirement::Hold, _) if v.achieved => Some("the hand holds the object".to_string()),
        _ => None,
    }
}
