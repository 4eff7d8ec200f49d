//! Frame timing of the trainer window: what `taskman window --frames N` reports on exit.

use std::time::Instant;

/// Frame-to-frame wall-clock intervals, for the frame time the window reports on exit.
#[derive(Debug, Clone, Default)]
pub struct FrameStats {
    intervals: Vec<f64>,
    last: Option<Instant>,
    /// eframe's CPU time per frame (app + egui tessellation), s.
    cpu: Vec<f64>,
    /// Time in the logic step (trainer), s.
    logic: Vec<f64>,
}

impl FrameStats {
    /// Frames ignored at the start (window creation, shader compilation).
    pub const WARMUP: usize = 30;

    /// Records that a frame started now.
    pub fn tick(&mut self) {
        let now = Instant::now();
        if let Some(prev) = self.last {
            self.intervals.push((now - prev).as_secs_f64());
        }
        self.last = Some(now);
    }

    /// Records eframe's CPU time of the previous frame and this frame's logic-step time.
    pub fn record_cpu(&mut self, cpu_s: Option<f32>, logic_s: f64) {
        if let Some(c) = cpu_s {
            self.cpu.push(f64::from(c));
        }
        self.logic.push(logic_s);
    }

    /// Mean eframe CPU time and mean logic-step time per frame after the warm-up (s).
    pub fn cpu_summary(&self) -> (f64, f64) {
        let mean = |v: &[f64]| {
            let v: Vec<f64> = v.iter().skip(Self::WARMUP).copied().collect();
            if v.is_empty() {
                0.0
            } else {
                v.iter().sum::<f64>() / v.len() as f64
            }
        };
        (mean(&self.cpu), mean(&self.logic))
    }

    /// Frames recorded.
    pub fn frames(&self) -> usize {
        self.intervals.len() + usize::from(self.last.is_some())
    }

    /// `(mean, median, 95th percentile)` of the frame intervals after the warm-up (s).
    pub fn summary(&self) -> Option<(f64, f64, f64)> {
        let mut v: Vec<f64> = self.intervals.iter().skip(Self::WARMUP).copied().collect();
        if v.is_empty() {
            return None;
        }
        v.sort_by(f64::total_cmp);
        let mean = v.iter().sum::<f64>() / v.len() as f64;
        let pick = |q: f64| v[((v.len() - 1) as f64 * q).round() as usize];
        Some((mean, pick(0.5), pick(0.95)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frame_stats_summary() {
        let mut s = FrameStats::default();
        assert!(s.summary().is_none());
        s.intervals = (0..130).map(|i| if i < 30 { 1.0 } else { 0.01 }).collect();
        let (mean, p50, p95) = s.summary().unwrap_or_default();
        assert!((mean - 0.01).abs() < 1e-12 && p50 == 0.01 && p95 == 0.01);
    }
}
