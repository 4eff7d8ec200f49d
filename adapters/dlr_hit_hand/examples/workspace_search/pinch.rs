//! The pinch's part of the search: the 2-finger pinch of the 3-finger placement's box
//! (`--place`'s last step), the pinch placement search (`--two`) and the ranges from measured
//! joint values (`--at`).

use engine::Vec3;
use rand::Rng;
use rand_chacha::ChaCha8Rng;
use std::io::Write;

use super::{Hand, Mount, Placement, Pose, R, cos_min, hand, ranges};

/// How squarely thumb and index caps press into each other's face in a pinch: the lesser
/// cosine between a distal phalanx and the pinch axis.
pub(super) fn pinch_facing(h: &Hand, q: &[f32]) -> f32 {
    let c = |f: usize| h.space.chains().tip(f, q).unwrap();
    let n = |f: usize| (c(f) - h.pads.tip(f, q).unwrap()) / R;
    let axis = (c(1) - c(0)).normalize();
    n(0).dot(axis).min(n(1).dot(-axis))
}

/// The 2-finger grasp of the same box: thumb and index pinch it through one point of its
/// faces, chosen on a grid for the largest 5-DoF workspace; prints their poses and ranges.
pub(super) fn two_finger(h: &mut Hand, p: &Placement, width: f32, q0: &[f32]) {
    let rot =
        engine::Rotation::from_rotation_z(p.tilt[1]) * engine::Rotation::from_rotation_y(p.tilt[0]);
    let (a, y, z) = (rot * Vec3::X, rot * Vec3::Y, rot * Vec3::Z);
    let ik = engine::taskspace::IkParams {
        max_iterations: 200,
        ..Default::default()
    };
    let mut best = (f32::NEG_INFINITY, String::new());
    for u in -3..=3 {
        for v in -3..=3 {
            let (du, dv) = (u as f32 * 0.005, v as f32 * 0.005);
            let index = Vec3::from_array(p.c) - a * (width / 2.0 + R) + y * du + z * dv;
            let mut q = q0.to_vec();
            let ri = h.space.chains().fingers()[1]
                .chain
                .solve(index, &mut q, &ik)
                .unwrap();
            let rt = h.space.chains().fingers()[0]
                .chain
                .solve(index + a * (width + 2.0 * R), &mut q, &ik)
                .unwrap();
            if ri.error > 3e-4 || rt.error > 3e-4 {
                continue;
            }
            h.space.latch(&[0, 1], &q).unwrap();
            let (score, _, out) = ranges(h, &q, &[0, 1, 2, 3, 5]);
            if score > best.0 {
                let thumb = h.dof[0].map(|k| q[k]);
                let idx = h.dof[1].map(|k| q[k]);
                best = (
                    score,
                    format!(
                        "offset ({du:.3}, {dv:.3}) thumb {thumb:?} index {idx:?}\n2-finger ranges{out}"
                    ),
                );
            }
        }
    }
    println!("2-finger score {:.3} {}", best.0, best.1);
}

/// `--two`: the box placement (centre and tilt) whose pinch through the centre by thumb and
/// index has the largest 5-DoF workspace (no Z-rotation with two fingers), climbing from
/// `around` (`[x, y, z, pitch, yaw]`); with `sample` (a spread) it prints candidates instead.
pub(super) fn two_search(
    rng: &mut ChaCha8Rng,
    iters: usize,
    width: f32,
    mount: Mount,
    around: [f32; 5],
    sample: Option<f32>,
) {
    let warm: Pose = [[0.0, 0.45, 0.9], [0.0, 0.4, 1.0], [0.0, 0.4, 1.0]];
    let mut h = hand(&mount);
    let (mut best_c, mut best_tilt) = ([around[0], around[1], around[2]], [around[3], around[4]]);
    let mut best = f32::NEG_INFINITY;
    let ik = engine::taskspace::IkParams {
        max_iterations: 200,
        ..Default::default()
    };
    for it in 0..iters {
        let scale = if it < iters / 2 { 1.0 } else { 0.3 };
        let (mut c, mut tilt) = (best_c, best_tilt);
        if let Some(spread) = sample {
            for v in &mut c {
                *v += rng.random_range(-0.015..0.015) * spread;
            }
            for v in &mut tilt {
                *v += rng.random_range(-0.5..0.5) * spread;
            }
        } else if it > 0 {
            for v in &mut c {
                *v += rng.random_range(-0.01..0.01) * scale;
            }
            for v in &mut tilt {
                *v = (*v + rng.random_range(-0.15..0.15) * scale).clamp(-0.9, 0.9);
            }
        }
        let rot =
            engine::Rotation::from_rotation_z(tilt[1]) * engine::Rotation::from_rotation_y(tilt[0]);
        let a = rot * Vec3::X;
        let centre = Vec3::from_array(c);
        let mut q = vec![0.0; h.n];
        for (f, w) in warm.iter().enumerate() {
            for j in 0..3 {
                q[h.dof[f][j]] = w[j];
            }
        }
        let ri = h.space.chains().fingers()[1]
            .chain
            .solve(centre - a * (width / 2.0 + R), &mut q, &ik)
            .unwrap();
        let rt = h.space.chains().fingers()[0]
            .chain
            .solve(centre + a * (width / 2.0 + R), &mut q, &ik)
            .unwrap();
        if ri.error > 3e-4 || rt.error > 3e-4 || pinch_facing(&h, &q) < cos_min() {
            continue;
        }
        h.space.latch(&[0, 1], &q).unwrap();
        let (score, yt, out) = ranges(&mut h, &q, &[0, 1, 2, 3, 5]);
        let thumb = h.dof[0].map(|k| q[k]);
        let index = h.dof[1].map(|k| q[k]);
        if sample.is_some() {
            let numbers = [c[0], c[1], c[2], tilt[0], tilt[1]]
                .into_iter()
                .chain(thumb)
                .chain(index)
                .map(|v| format!("{v:.6}"))
                .collect::<Vec<_>>()
                .join(" ");
            // Stop quietly when the reader has had enough (`| head`).
            if writeln!(std::io::stdout(), "{score:.3} {yt:.1} {numbers}").is_err() {
                return;
            }
        } else if score > best {
            best = score;
            best_c = c;
            best_tilt = tilt;
            println!(
                "it {it}: {best:.3} centre {c:?} pitch/yaw {tilt:?} thumb {thumb:?} index {index:?}{out}"
            );
        }
    }
}

/// `--at "thumb index [middle]"`: the ranges from a measured grasp (3 joint values per finger,
/// as a simulated grasp ended), for the fingers given.
pub(super) fn at(h: &mut Hand, values: &[f32]) {
    let fingers: Vec<usize> = (0..values.len() / 3).collect();
    let mut q = vec![0.0; h.n];
    for &f in &fingers {
        for j in 0..3 {
            q[h.dof[f][j]] = values[3 * f + j];
        }
    }
    let facing = if fingers.len() == 2 {
        pinch_facing(h, &q)
    } else {
        f32::NAN
    };
    h.space.latch(&fingers, &q).unwrap();
    let (_, _, out) = ranges(h, &q, &[0, 1, 2, 3, 4, 5]);
    println!("pinch facing {facing:.2}, ranges{out}");
}
