//! One control cycle of the DLR/HIT Hand II adapter during 3-finger manipulation
//! (issue 4: ≤ 50 µs for the 15-DoF hand): the task-space core alone, and the whole adapter
//! cycle on a dummy hand (state read, contact readout, IK for three fingers, commands).

#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)] // bench code; criterion macros make undocumented fns

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use dlr_hit_hand::DlrHitHand;
use tasklib::adapter::{Adapter, Phase, TaskInput};
use tasklib::gesture::{FingerMode, Manipulation};
use tasklib::state::SlaveState;

/// An adapter holding the dummy box after grasp and settle.
fn grasped() -> (DlrHitHand, tasklib::effector::DummyEffector) {
    let mut hand = dlr_hit_hand::dummy::hand_with_box();
    let mut a = DlrHitHand::new().unwrap();
    let grasp = TaskInput {
        state: SlaveState::Grasp(FingerMode::Three),
        targets: [0.0; 6],
    };
    for _ in 0..200 {
        a.cycle(&grasp, &mut hand).unwrap();
        hand.step(0.01);
    }
    assert_eq!(a.phase(), Phase::Hold);
    assert!(a.task_frame().is_some());
    (a, hand)
}

/// A slowly varying Z-translation command (mm), within reach.
fn target(i: usize) -> f32 {
    -3.0 * ((i % 200) as f32 / 100.0 - 1.0).abs()
}

fn bench(c: &mut Criterion) {
    let (a, hand) = grasped();
    let mut space = a.task_space().clone();
    let mut q: Vec<f32> = hand.states().iter().map(|s| s.position).collect();
    let mut i = 0usize;
    c.bench_function("taskspace_solve_3_fingers", |b| {
        b.iter(|| {
            i += 1;
            let t = [0.0, 0.0, 0.0, 0.0, 0.0, target(i)];
            black_box(space.solve(black_box(&t), &mut q).unwrap())
        });
    });
    let (mut a, mut hand) = grasped();
    let state = SlaveState::Manipulate {
        mode: FingerMode::Three,
        manip: "ZTN".parse::<Manipulation>().unwrap(),
    };
    let mut i = 0usize;
    c.bench_function("adapter_cycle_manipulate_3f", |b| {
        b.iter(|| {
            i += 1;
            let input = TaskInput {
                state,
                targets: [0.0, 0.0, 0.0, 0.0, 0.0, target(i)],
            };
            black_box(a.cycle(black_box(&input), &mut hand).unwrap())
        });
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
