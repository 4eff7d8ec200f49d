//! Table IV: the maximum attained range of motion per DoF. Each operator of the panel pushes
//! the grasped object as far as it goes one way ([`task::RANGE_STROKES`] full strokes), then,
//! from a fresh grasp, the other way; the operator's range is the span between the two
//! furthest displacements (mm or deg), and the table's is the largest over the panel (the
//! paper's "maximum attained"), with the panel's mean beside it.

use serde::Serialize;
use tasklib::gesture::{Direction, Dof, Manipulation};

use super::panel::{Panel, Space};
use super::{joint, task};
use crate::error::Result;

/// One operator's range in one DoF and space.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Range {
    /// Task or joint space.
    pub space: Space,
    /// The DoF (`XT`).
    pub dof: &'static str,
    /// The operator's seed.
    pub operator: u64,
    /// Furthest the positive way (mm or deg; 0 if it never went that way).
    pub positive: f32,
    /// Furthest the negative way (mm or deg, as a magnitude).
    pub negative: f32,
    /// `mm` or `deg`.
    pub unit: &'static str,
}

impl Range {
    /// The span between the two ways.
    pub fn span(&self) -> f32 {
        self.positive + self.negative
    }
}

/// Table IV as measured.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Table4 {
    /// Every operator's range, task space first, DoF in order.
    pub ranges: Vec<Range>,
}

impl Table4 {
    /// The largest span of the panel in `space` and `dof` (0 with no runs).
    pub fn max_range(&self, space: Space, dof: Dof) -> f32 {
        self.of(space, dof).map(Range::span).fold(0.0, f32::max)
    }

    /// The panel's mean span in `space` and `dof` (0 with no runs).
    pub fn mean_range(&self, space: Space, dof: Dof) -> f32 {
        let spans: Vec<f32> = self.of(space, dof).map(Range::span).collect();
        if spans.is_empty() {
            0.0
        } else {
            spans.iter().sum::<f32>() / spans.len() as f32
        }
    }

    fn of(&self, space: Space, dof: Dof) -> impl Iterator<Item = &Range> {
        self.ranges
            .iter()
            .filter(move |r| r.space == space && r.dof == dof.code())
    }
}

/// Runs Table IV with `panel` on up to `threads` threads; `progress(done, total)`.
pub fn run(
    panel: &Panel,
    threads: usize,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Table4> {
    let n = panel.operators.len();
    let jobs: Vec<(Space, Dof, usize, Direction)> = Space::ALL
        .into_iter()
        .flat_map(|s| {
            Dof::ALL.into_iter().flat_map(move |d| {
                (0..n).flat_map(move |o| {
                    [Direction::Positive, Direction::Negative].map(|dir| (s, d, o, dir))
                })
            })
        })
        .collect();
    let total = jobs.len();
    let reach = |&(space, dof, o, dir): &(Space, Dof, usize, Direction)| -> Result<f32> {
        let manip = Manipulation { dof, dir };
        let k = (dof.index() * n + o) * 2 + usize::from(dir == Direction::Negative);
        let seed = panel.job_seed(4, k as u64);
        let mut op = panel.operator(o, seed);
        let r = match space {
            Space::Task => task::reach(&mut op, manip, seed)?,
            Space::Joint => joint::reach(&mut op, manip, seed)?,
        };
        Ok(r.max(0.0))
    };
    let reached: Vec<f32> = super::parallel::map(&jobs, threads, &reach, &|d| progress(d, total))
        .into_iter()
        .collect::<Result<_>>()?;
    let mut ranges = Vec::new();
    for (pair, job) in reached.chunks(2).zip(jobs.chunks(2)) {
        let (space, dof, o, _) = job[0];
        let (Some(p), Some(m)) = (pair.first(), pair.get(1)) else {
            continue;
        };
        ranges.push(Range {
            space,
            dof: dof.code(),
            operator: panel.operator_seed(o),
            positive: *p,
            negative: *m,
            unit: dof.unit(),
        });
    }
    Ok(Table4 { ranges })
}
