//! `taskman scenario --control joint`: the glove trace drives the hand in joint space (the
//! paper's baseline, [`workcell::Control::Joint`]) through the same workcell, one control
//! cycle per [`workcell::CONTROL_PERIOD`], each glove sample held until the next. There are
//! no tasks: each grasp (the glove closed, see [`workcell::Workcell::joint_cycle`]) is
//! reported — whether the hand held the object off its tray, whether it was dropped, and how
//! far the object moved while held.

use handyman::glove::Trace;
use serde::Serialize;
use workcell::{CONTROL_PERIOD, Workcell};

use crate::error::Result;
use crate::recorder::Recorder;

/// One joint-space grasp of a scenario.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct JointGrasp {
    /// When the grasp began (s, trace time).
    pub start: f64,
    /// How long the glove stayed closed (s).
    pub seconds: f64,
    /// Whether the hand held the object off its tray at any time in the grasp.
    pub held: bool,
    /// Whether the object was dropped in it (the tracker's count rose).
    pub dropped: bool,
    /// The longest the object was held in one stretch (s).
    pub held_seconds: f64,
    /// How far the object moved while held: the largest distance from where it was first
    /// held (mm).
    pub moved_mm: f32,
}

/// Runs `trace` in joint space on `cell` (which must be in [`workcell::Control::Joint`]);
/// calls `progress(done, total)` with the samples run so far. With a `recorder`, each glove
/// sample the hand executes goes on `/glove` and each control cycle's joints, object and
/// phase are recorded ([`Recorder::cell_cycle`]); there are no tasks, master or link.
pub fn run_joint(
    cell: &mut Workcell,
    trace: &Trace,
    recorder: Option<&Recorder>,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<Vec<JointGrasp>> {
    let mut grasps: Vec<JointGrasp> = Vec::new();
    let mut open: Option<(JointGrasp, Option<[f32; 3]>, u64, f64)> = None;
    let total = trace.samples.len();
    let t0 = trace.samples.first().map_or(0.0, |s| s.t);
    cell.skip_to(t0);
    for (i, s) in trace.samples.iter().enumerate() {
        progress(i, total);
        if let Some(r) = recorder {
            r.glove(s, s.t, None);
        }
        let until = trace
            .samples
            .get(i + 1)
            .map_or(s.t + CONTROL_PERIOD, |n| n.t);
        while cell.time() + CONTROL_PERIOD * 0.5 <= until {
            let cycle = cell.joint_cycle(&s.values);
            if let Some(r) = recorder {
                r.cell_cycle(cell.time(), cell);
                r.tick();
            }
            cycle?;
            let t = cell.time();
            let grasping = cell.is_grasping();
            let status = cell.object().cloned();
            match (&mut open, grasping) {
                (None, true) => {
                    let drops = status.as_ref().map_or(0, |o| o.drops);
                    let g = JointGrasp {
                        start: t,
                        seconds: 0.0,
                        held: false,
                        dropped: false,
                        held_seconds: 0.0,
                        moved_mm: 0.0,
                    };
                    open = Some((g, None, drops, 0.0));
                }
                (Some((g, first, drops, stretch)), true) => {
                    g.seconds = t - g.start;
                    if let Some(o) = &status {
                        g.dropped |= o.drops > *drops;
                        if o.held && !o.on_support {
                            g.held = true;
                            *stretch += CONTROL_PERIOD;
                            g.held_seconds = g.held_seconds.max(*stretch);
                            let at = *first.get_or_insert(o.position_mm);
                            let d: f32 = (0..3)
                                .map(|k| (o.position_mm[k] - at[k]).powi(2))
                                .sum::<f32>()
                                .sqrt();
                            g.moved_mm = g.moved_mm.max(d);
                        } else {
                            *stretch = 0.0;
                        }
                    }
                }
                (Some(_), false) => {
                    if let Some((g, ..)) = open.take() {
                        grasps.push(g);
                    }
                }
                (None, false) => {}
            }
        }
    }
    progress(total, total);
    if let Some((g, ..)) = open.take() {
        grasps.push(g);
    }
    Ok(grasps)
}
