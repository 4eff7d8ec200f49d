//! One HandyMan recognition cycle (issue 2: ≤ 5 µs median on the reference machine; issue 14:
//! the robust one ≤ 1 µs).

#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)] // bench code; criterion macros make undocumented fns

use criterion::{Criterion, criterion_group, criterion_main};
use handyman::operator::SyntheticOperator;
use handyman::recognizer::rates::{CycleInput, Resampler};
use handyman::recognizer::{HandymanConfig, Pipeline, Recognizer, RecognizerKind};
use std::hint::black_box;
use tasklib::FingerMode;
use tasklib::Gesture;
use tasklib::state::MasterState;

fn cycles_of(g: &str, rate: f64) -> (Vec<handyman::GloveSample>, Vec<CycleInput>) {
    let mut op = SyntheticOperator::new(7);
    let g: Gesture = g.parse().expect("gesture code");
    let (script, _) = op.gesture_script(g, 3).expect("script");
    let trace = op.render(&script, rate).expect("render");
    let cfg = HandymanConfig::default();
    let mut r = Resampler::new(cfg.cycle_s, cfg.rate_window_s, cfg.spike_jump);
    let mut out = Vec::new();
    for s in &trace.samples {
        r.push(*s, &mut out);
    }
    (trace.samples, out)
}

fn bench(c: &mut Criterion) {
    let (samples, cycles) = cycles_of("3:XTP", 100.0);
    let state = MasterState::Grasp(FingerMode::Three);
    for kind in [RecognizerKind::Robust, RecognizerKind::Paper] {
        let cfg = HandymanConfig {
            recognizer: kind,
            ..HandymanConfig::default()
        };
        let name = format!("recognition cycle ({kind:?})");
        let mut rec = Recognizer::new(cfg).expect("config");
        let mut i = 0;
        c.bench_function(&name, |b| {
            b.iter(|| {
                i = (i + 1) % cycles.len();
                black_box(rec.cycle(black_box(&cycles[i]), state))
            });
        });
    }
    // The whole master side per 40 ms cycle at 100 Hz input: resampling 4 samples, the
    // recognizer and the master state machine.
    let mut p = Pipeline::new(HandymanConfig::default(), state).expect("pipeline");
    let mut out = Vec::with_capacity(8);
    let per_cycle = 4;
    let mut k = 0usize;
    let mut t0 = 0.0;
    c.bench_function("pipeline: 4 samples + 1 cycle", |b| {
        b.iter(|| {
            out.clear();
            for _ in 0..per_cycle {
                let mut s = samples[k % samples.len()];
                if k.is_multiple_of(samples.len()) && k > 0 {
                    t0 += samples[samples.len() - 1].t + 0.01;
                }
                s.t += t0;
                let _ = p.push(&s, &mut out);
                k += 1;
            }
            black_box(out.len())
        });
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
