//! Frame timing of the trainer window: what `taskman window --frames N` reports on exit — the
//! frame time and where a frame goes (UI CPU, logic step, GPU submit/present).

use std::time::Instant;

/// The wgpu adapter of the window, as the frame-time report names it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Adapter {
    /// Its name (e.g. `llvmpipe (LLVM 15.0.6, 256 bits)`).
    pub name: String,
    /// Whether it is a CPU device (a software rasterizer such as Mesa's lavapipe).
    pub cpu: bool,
}

impl Adapter {
    /// The adapter behind `info`.
    pub fn new(info: &wgpu::AdapterInfo) -> Self {
        Self {
            name: info.name.clone(),
            cpu: info.device_type == wgpu::DeviceType::Cpu,
        }
    }
}

/// One frame's timing (s).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Sample {
    /// Wall-clock time from this frame's start to the next one's.
    interval: f64,
    /// eframe's CPU time of the frame (logic, UI, tessellation, buffer uploads), without the
    /// time spent acquiring, submitting and presenting the surface texture.
    cpu: Option<f64>,
    /// The logic step (trainer).
    logic: f64,
}

/// Where a frame goes: medians over the frames after the warm-up (s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrameSplit {
    /// Mean frame time.
    pub mean: f64,
    /// Median frame time.
    pub median: f64,
    /// 95th percentile of the frame time.
    pub p95: f64,
    /// The UI on the CPU: egui's layout of the panels, tessellation and buffer uploads.
    pub ui: f64,
    /// The logic step (simulation, recognition, the link).
    pub logic: f64,
    /// The rest of the frame: acquiring the surface texture, submitting and presenting it
    /// (on a software rasterizer this is where the pixels are drawn).
    pub present: f64,
}

/// Per-frame timing of the window, for the report on exit.
#[derive(Debug, Clone, Default)]
pub struct FrameStats {
    samples: Vec<Sample>,
    last: Option<Instant>,
    /// The logic step of the frame in progress (s).
    logic: f64,
    /// Process CPU time (all threads) when the warm-up ended, s.
    cpu_at_warmup: Option<f64>,
}

/// The process's CPU time so far, all threads (user + system), from `/proc/self/stat`.
fn process_cpu_s() -> Option<f64> {
    cpu_s_of_stat(&std::fs::read_to_string("/proc/self/stat").ok()?)
}

/// User + system CPU time (s) of a `/proc/PID/stat` line.
fn cpu_s_of_stat(stat: &str) -> Option<f64> {
    // The fields after the command name, which is in parentheses and may hold spaces.
    let rest = stat.rsplit_once(')')?.1;
    let mut fields = rest.split_whitespace();
    // utime and stime are fields 14 and 15 of the line: the 12th and 13th after the name.
    let utime: f64 = fields.nth(11)?.parse().ok()?;
    let stime: f64 = fields.next()?.parse().ok()?;
    // In USER_HZ, which is 100 on every Linux architecture.
    Some((utime + stime) / 100.0)
}

impl FrameStats {
    /// Frames ignored at the start (window creation, shader compilation).
    pub const WARMUP: usize = 30;
    /// Frames kept at most (hours of frames; a window left open records no more after it).
    pub const MAX_SAMPLES: usize = 1 << 20;

    /// Records that a frame started now, with eframe's CPU time of the previous frame
    /// (`frame.info().cpu_usage`).
    pub fn tick(&mut self, prev_cpu_s: Option<f32>) {
        let now = Instant::now();
        if let Some(prev) = self.last.filter(|_| self.samples.len() < Self::MAX_SAMPLES) {
            self.samples.push(Sample {
                interval: (now - prev).as_secs_f64(),
                cpu: prev_cpu_s.map(f64::from),
                logic: self.logic,
            });
        }
        if self.samples.len() == Self::WARMUP {
            self.cpu_at_warmup = process_cpu_s();
        }
        self.logic = 0.0;
        self.last = Some(now);
    }

    /// Records the time of this frame's logic step.
    pub fn record_logic(&mut self, logic_s: f64) {
        self.logic += logic_s;
    }

    /// Frames recorded.
    pub fn frames(&self) -> usize {
        self.samples.len() + usize::from(self.last.is_some())
    }

    /// The frame time and its split after the warm-up, or `None` before any frame after it.
    pub fn split(&self) -> Option<FrameSplit> {
        let after = self.samples.get(Self::WARMUP..).filter(|s| !s.is_empty())?;
        let intervals: Vec<f64> = after.iter().map(|s| s.interval).collect();
        let cpu = |s: &Sample| s.cpu.unwrap_or(s.logic).max(s.logic);
        let ui: Vec<f64> = after.iter().map(|s| cpu(s) - s.logic).collect();
        let logic: Vec<f64> = after.iter().map(|s| s.logic).collect();
        let present: Vec<f64> = after
            .iter()
            .map(|s| (s.interval - cpu(s)).max(0.0))
            .collect();
        Some(FrameSplit {
            mean: intervals.iter().sum::<f64>() / intervals.len() as f64,
            median: quantile(intervals.clone(), 0.5),
            p95: quantile(intervals, 0.95),
            ui: quantile(ui, 0.5),
            logic: quantile(logic, 0.5),
            present: quantile(present, 0.5),
        })
    }

    /// The process's CPU time per frame after the warm-up, all threads (the software
    /// rasterizer's included), s; `None` where `/proc` cannot tell.
    /// Read from `/proc` when asked, not every frame.
    pub fn process_cpu_per_frame(&self) -> Option<f64> {
        let start = self.cpu_at_warmup?;
        let n = self
            .samples
            .len()
            .checked_sub(Self::WARMUP)
            .filter(|&n| n > 0)?;
        process_cpu_s().map(|now| (now - start) / n as f64)
    }

    /// The report of `taskman window --frames N`: frame time, its split, the process's CPU
    /// time, the window's size in physical pixels and the adapter; `None` before any frame
    /// after the warm-up.
    pub fn report(&self, adapter: Option<&Adapter>, size_px: [u32; 2]) -> Option<String> {
        let f = self.split()?;
        let ms = |s: f64| s * 1e3;
        let on = adapter.map_or_else(String::new, |a| {
            let kind = if a.cpu {
                ", a CPU device (software rasterizer)"
            } else {
                ""
            };
            format!(" on {}{kind}", a.name)
        });
        let cpu = self.process_cpu_per_frame().map_or_else(String::new, |c| {
            format!("; CPU time {:.1} ms per frame, all threads", ms(c))
        });
        Some(format!(
            "{} frames at {}×{} px{on}; frame time median {:.1} ms, p95 {:.1} ms, mean {:.1} ms \
             (after {} warm-up frames); per frame (medians): UI CPU {:.1} ms, logic step \
             {:.1} ms, GPU submit/present {:.1} ms{cpu}",
            self.frames(),
            size_px[0],
            size_px[1],
            ms(f.median),
            ms(f.p95),
            ms(f.mean),
            Self::WARMUP,
            ms(f.ui),
            ms(f.logic),
            ms(f.present),
        ))
    }
}

/// The `q` quantile (0..=1, nearest rank) of a non-empty `v`.
fn quantile(mut v: Vec<f64>, q: f64) -> f64 {
    v.sort_by(f64::total_cmp);
    v[((v.len() - 1) as f64 * q).round() as usize]
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample(interval: f64, cpu: f64, logic: f64) -> Sample {
        Sample {
            interval,
            cpu: Some(cpu),
            logic,
        }
    }

    #[test]
    fn the_split_leaves_out_the_warm_up() {
        let mut s = FrameStats::default();
        assert!(s.split().is_none());
        s.samples = (0..FrameStats::WARMUP)
            .map(|_| sample(1.0, 0.5, 0.1))
            .collect();
        assert!(s.split().is_none(), "only warm-up frames");
        s.samples
            .extend((0..100).map(|i| sample(0.010 + f64::from(i) * 1e-5, 0.004, 0.001)));
        let f = s
            .split()
            .unwrap_or_else(|| unreachable!("frames after the warm-up"));
        assert!((f.median - 0.0105).abs() < 1e-5, "{f:?}");
        assert!((f.p95 - 0.01094).abs() < 1e-5, "{f:?}");
        assert!((f.ui - 0.003).abs() < 1e-12 && (f.logic - 0.001).abs() < 1e-12);
        assert!((f.present - (f.median - 0.004)).abs() < 1e-5, "{f:?}");
    }

    #[test]
    fn a_frame_without_eframe_timing_counts_its_logic_step_only() {
        let s = FrameStats {
            samples: (0..FrameStats::WARMUP + 1)
                .map(|_| Sample {
                    interval: 0.02,
                    cpu: None,
                    logic: 0.005,
                })
                .collect(),
            ..FrameStats::default()
        };
        let f = s
            .split()
            .unwrap_or_else(|| unreachable!("one frame after the warm-up"));
        assert_eq!((f.ui, f.logic), (0.0, 0.005));
        assert!((f.present - 0.015).abs() < 1e-12);
    }

    #[test]
    fn the_report_names_a_cpu_device_and_gives_the_split() {
        let s = FrameStats {
            samples: (0..FrameStats::WARMUP + 10)
                .map(|_| sample(0.020, 0.008, 0.002))
                .collect(),
            ..FrameStats::default()
        };
        let lavapipe = Adapter {
            name: "llvmpipe (LLVM 15.0.6, 256 bits)".into(),
            cpu: true,
        };
        let text = s.report(Some(&lavapipe), [1280, 720]).unwrap_or_default();
        for part in [
            "at 1280×720 px on llvmpipe (LLVM 15.0.6, 256 bits), a CPU device",
            "median 20.0 ms, p95 20.0 ms",
            "UI CPU 6.0 ms, logic step 2.0 ms, GPU submit/present 12.0 ms",
        ] {
            assert!(text.contains(part), "{part:?} not in {text:?}");
        }
        let gpu = Adapter {
            name: "NVIDIA H100".into(),
            cpu: false,
        };
        let text = s.report(Some(&gpu), [1280, 720]).unwrap_or_default();
        assert!(
            text.contains("on NVIDIA H100;") && !text.contains("CPU device"),
            "{text}"
        );
    }

    #[test]
    fn cpu_time_is_read_from_a_stat_line() {
        let line = "4242 (task man) R 1 4242 4242 0 -1 4194304 900 0 0 0 250 75 0 0 20 0 9 0";
        assert_eq!(cpu_s_of_stat(line), Some(3.25));
        assert_eq!(cpu_s_of_stat("4242 (taskman) R 1"), None, "truncated");
        assert_eq!(cpu_s_of_stat("no name here"), None);
    }
}
