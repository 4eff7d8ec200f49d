//! Task-space attempts: a synthetic operator's glove trace through the whole chain (HandyMan →
//! master TaskMan → link datagrams → slave → workcell on the DLR/HIT Hand II), one fresh box
//! per attempt, in 3-finger mode as in the paper's Sec. V.

use handyman::operator::{Builder, SyntheticOperator, Truth};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use tasklib::gesture::{Formation, Manipulation};
use tasklib::state::MasterState;
use tasklib::{FingerMode, Gesture};
use workcell::{Workcell, WorkcellConfig};

use crate::error::Result;
use crate::master_side::InProcess;
use crate::scenario::{TaskResult, run_trace};

/// The finger mode of the paper's experiments.
pub const MODE: FingerMode = FingerMode::Three;
/// A Table III attempt's stroke, as a share of a full one.
pub const STROKE: f32 = 0.5;
/// Full strokes one way in a Table IV range run (the second goes on to the range's end).
pub const RANGE_STROKES: usize = 2;

/// The simulated workcell every attempt starts from: the built-in hand, a box for `MODE`.
pub fn workcell() -> Result<Workcell> {
    Ok(Workcell::new(WorkcellConfig {
        mode: MODE,
        ..WorkcellConfig::default()
    })?)
}

/// The glove trace of one attempt: form, grasp, `strokes` strokes of `fraction` × a full one
/// in `manip`, then hold still; `seed` varies the operator's timing and strokes.
fn trace(
    op: &mut SyntheticOperator,
    manip: Manipulation,
    fraction: f32,
    strokes: usize,
    seed: u64,
) -> Result<handyman::glove::Trace> {
    let profile = op.profile.clone();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut b = Builder::new(&profile, &mut rng, MasterState::Standby);
    b.pose(Gesture::Formation(Formation::Three));
    b.pose(Gesture::Grasp(MODE.grasp()));
    for i in 0..strokes {
        if i > 0 {
            b.pause(Truth::Still);
        }
        b.manipulate(MODE, manip, fraction);
    }
    b.pause(Truth::Still);
    Ok(op.render(&b.script, 100.0)?)
}

/// The glove trace of one Table III attempt: the operator forms, grasps, performs `manip`
/// once ([`STROKE`]) and holds still.
pub fn attempt_trace(
    op: &mut SyntheticOperator,
    manip: Manipulation,
    seed: u64,
) -> Result<handyman::glove::Trace> {
    trace(op, manip, STROKE, 1, seed)
}

/// One Table III attempt through the whole chain: every task the slave went through, measured.
pub fn attempt(
    op: &mut SyntheticOperator,
    manip: Manipulation,
    seed: u64,
) -> Result<Vec<TaskResult>> {
    run_attempt(&attempt_trace(op, manip, seed)?)
}

/// Runs an attempt's glove trace through the whole chain on a fresh workcell.
pub fn run_attempt(trace: &handyman::glove::Trace) -> Result<Vec<TaskResult>> {
    run_trace(&mut InProcess::new(workcell()?), trace)
}

/// One Table IV run: [`RANGE_STROKES`] full strokes of `manip`; the object's furthest
/// displacement that way in the task frame (mm or deg, signed like `manip`'s direction: a
/// negative value went the wrong way).
pub fn reach(op: &mut SyntheticOperator, manip: Manipulation, seed: u64) -> Result<f32> {
    let trace = trace(op, manip, 1.0, RANGE_STROKES, seed)?;
    let mut side = InProcess::new(workcell()?);
    run_trace(&mut side, &trace)?;
    let i = manip.dof.index();
    Ok(side.cell().object().map_or(0.0, |o| {
        if manip.dir.sign() > 0.0 {
            o.peak_positive[i]
        } else {
            -o.peak_negative[i]
        }
    }))
}
