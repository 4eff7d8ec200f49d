//! What the panels plot: a bounded log of recent recognition cycles, and link statistics.

use std::collections::VecDeque;

use handyman::recognizer::CycleReport;

/// One recognition cycle as the panels need it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CyclePoint {
    /// Cycle time (s, simulated).
    pub t: f64,
    /// Normalized rates of the paper sensors a–j.
    pub rates: [f32; 10],
    /// The 12 manipulation scores (Table I order).
    pub scores: [f32; 12],
    /// The threshold a score must clear.
    pub threshold: f32,
    /// Displacement of the DoF commanded this cycle (mm or degrees; 0 when none).
    pub dx: f32,
}

impl From<&CycleReport> for CyclePoint {
    fn from(r: &CycleReport) -> Self {
        Self {
            t: r.output.t,
            rates: r.output.rates,
            scores: r.output.scores,
            threshold: r.output.threshold,
            dx: r.output.active_dx(),
        }
    }
}

/// The last `capacity` cycles, oldest first.
#[derive(Debug, Clone)]
pub struct CycleLog {
    points: VecDeque<CyclePoint>,
    capacity: usize,
}

impl CycleLog {
    /// An empty log keeping at most `capacity` cycles (at least one).
    pub fn new(capacity: usize) -> Self {
        let capacity = capacity.max(1);
        Self {
            points: VecDeque::with_capacity(capacity),
            capacity,
        }
    }

    /// Appends a cycle, dropping the oldest when full.
    pub fn push(&mut self, p: CyclePoint) {
        if self.points.len() == self.capacity {
            self.points.pop_front();
        }
        self.points.push_back(p);
    }

    /// The cycles, oldest first.
    pub fn points(&self) -> impl ExactSizeIterator<Item = &CyclePoint> + '_ {
        self.points.iter()
    }

    /// The newest cycle.
    pub fn last(&self) -> Option<&CyclePoint> {
        self.points.back()
    }

    /// Number of cycles kept.
    pub fn len(&self) -> usize {
        self.points.len()
    }

    /// Whether no cycle has been recorded.
    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }

    /// Forgets every cycle.
    pub fn clear(&mut self) {
        self.points.clear();
    }
}

/// Statistics of the master → slave link, as the master sends.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct LinkStats {
    /// Commands sent (one per recognition cycle).
    pub frames: u64,
    /// Link payload bytes sent (each command's datagram).
    pub bytes: u64,
    /// Bytes per second of simulated time over the last second.
    pub bytes_per_s: f64,
    /// Simulated time between the last two cycles (s).
    pub cycle_period_s: f64,
    /// Wall-clock time the last sample took to recognize and send, acks included (s).
    pub cycle_compute_s: f64,
    /// Commands the slave refused (illegal transitions), as far as this process can see.
    pub slave_rejections: u64,
    /// Datagrams the slave dropped (corrupt, stale, duplicate), as far as this process can
    /// see.
    pub decode_errors: u64,
    /// The last task frame (task byte + displacement) sent.
    pub last_frame: [u8; 3],
    /// `(time, bytes)` of the frames of the last second, for `bytes_per_s`.
    recent: VecDeque<(f64, u64)>,
}

impl LinkStats {
    /// Records a command with task frame `frame`, sent in a datagram of `len` bytes at `t`
    /// (simulated seconds).
    pub fn record(&mut self, t: f64, frame: [u8; 3], len: usize) {
        let len = len as u64;
        self.frames += 1;
        self.bytes += len;
        self.last_frame = frame;
        if let Some(&(prev, _)) = self.recent.back() {
            self.cycle_period_s = (t - prev).max(0.0);
        }
        self.recent.push_back((t, len));
        while self.recent.front().is_some_and(|&(t0, _)| t - t0 >= 1.0) {
            self.recent.pop_front();
        }
        let (Some(&(first, _)), n) = (self.recent.front(), self.recent.len()) else {
            return;
        };
        let span = (t - first).max(self.cycle_period_s);
        let bytes: u64 = self.recent.iter().map(|&(_, b)| b).sum();
        self.bytes_per_s = if span > 0.0 && n > 1 {
            // n frames cover n periods: (t - first) spans n - 1 of them.
            bytes as f64 / (span * n as f64 / (n - 1) as f64)
        } else {
            0.0
        };
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_log_is_bounded() {
        let mut h = CycleLog::new(3);
        for i in 0..5 {
            h.push(CyclePoint {
                t: f64::from(i),
                rates: [0.0; 10],
                scores: [0.0; 12],
                threshold: 1.0,
                dx: 0.0,
            });
        }
        assert_eq!(h.len(), 3);
        assert_eq!(h.points().next().map(|p| p.t), Some(2.0));
        assert_eq!(h.last().map(|p| p.t), Some(4.0));
    }

    #[test]
    fn bytes_per_second_of_a_steady_link() {
        let mut l = LinkStats::default();
        for k in 0..100 {
            l.record(f64::from(k) * 0.04, [1, 2, 3], 8);
        }
        assert_eq!(l.frames, 100);
        assert_eq!(l.bytes, 800);
        assert!((l.bytes_per_s - 200.0).abs() < 2.0, "{}", l.bytes_per_s);
        assert!((l.cycle_period_s - 0.04).abs() < 1e-9);
    }
}
