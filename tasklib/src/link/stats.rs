//! Counters and statistics shared by both link endpoints.

use std::collections::{BTreeMap, VecDeque};

use serde::{Deserialize, Serialize};

use super::datagram::DropReason;

/// Dropped datagrams, per [`DropReason`].
#[derive(Debug, Clone, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct DropCounts {
    counts: [u64; DropReason::COUNT],
}

impl DropCounts {
    /// No drops.
    pub const fn new() -> Self {
        Self {
            counts: [0; DropReason::COUNT],
        }
    }

    /// Counts one drop.
    pub fn record(&mut self, reason: DropReason) {
        let c = &mut self.counts[reason.index()];
        *c = c.saturating_add(1);
    }

    /// Drops for one reason.
    pub const fn get(&self, reason: DropReason) -> u64 {
        self.counts[reason.index()]
    }

    /// All drops.
    pub fn total(&self) -> u64 {
        self.counts.iter().sum()
    }

    /// The non-zero counts by reason name (for status lines and JSON).
    pub fn by_name(&self) -> BTreeMap<&'static str, u64> {
        DropReason::ALL
            .iter()
            .filter(|r| self.get(**r) > 0)
            .map(|r| (r.name(), self.get(*r)))
            .collect()
    }
}

/// A bounded window of round-trip-time samples (seconds) with percentiles.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RttStats {
    samples: VecDeque<f64>,
}

impl RttStats {
    /// How many recent samples are kept.
    pub const WINDOW: usize = 4096;

    /// Adds a sample; non-finite or negative ones are ignored.
    pub fn push(&mut self, rtt: f64) {
        if !(rtt.is_finite() && rtt >= 0.0) {
            return;
        }
        if self.samples.len() == Self::WINDOW {
            self.samples.pop_front();
        }
        self.samples.push_back(rtt);
    }

    /// Samples in the window.
    pub fn len(&self) -> usize {
        self.samples.len()
    }

    /// Whether there is no sample.
    pub fn is_empty(&self) -> bool {
        self.samples.is_empty()
    }

    /// The `p`-quantile (0..=1, nearest rank) of the window, `None` when empty.
    pub fn quantile(&self, p: f64) -> Option<f64> {
        if self.samples.is_empty() {
            return None;
        }
        let mut v: Vec<f64> = self.samples.iter().copied().collect();
        v.sort_by(f64::total_cmp);
        let rank = (p.clamp(0.0, 1.0) * v.len() as f64).ceil() as usize;
        v.get(rank.saturating_sub(1).min(v.len() - 1)).copied()
    }

    /// Median RTT in seconds.
    pub fn p50(&self) -> Option<f64> {
        self.quantile(0.5)
    }

    /// 99th-percentile RTT in seconds.
    pub fn p99(&self) -> Option<f64> {
        self.quantile(0.99)
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::*;

    #[test]
    fn drop_counts_and_rtt_quantiles() {
        let mut d = DropCounts::new();
        d.record(DropReason::Stale);
        d.record(DropReason::Stale);
        d.record(DropReason::BadTag);
        assert_eq!(d.get(DropReason::Stale), 2);
        assert_eq!(d.total(), 3);
        assert_eq!(d.by_name().get("bad_tag"), Some(&1));
        assert_eq!(d.by_name().len(), 2);
        let mut r = RttStats::default();
        assert_eq!(r.p50(), None);
        for i in 1..=100 {
            r.push(f64::from(i) * 1e-3);
        }
        r.push(f64::NAN);
        r.push(-1.0);
        assert_eq!(r.len(), 100);
        assert!((r.p50().unwrap() - 0.050).abs() < 1e-12);
        assert!((r.p99().unwrap() - 0.099).abs() < 1e-12);
        for _ in 0..RttStats::WINDOW {
            r.push(1.0);
        }
        assert_eq!(r.len(), RttStats::WINDOW);
        assert_eq!(r.p50(), Some(1.0));
    }
}
