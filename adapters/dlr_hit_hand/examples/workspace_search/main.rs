//! Kinematic search for a box grasp of the built-in hand with a large task-space workspace:
//! how far the rigid-grasp IK can move the object along and about each task-frame axis from a
//! candidate grasp.
//!
//! `cargo run --release -p dlr_hit_hand --example workspace_search -- MODE [--iters N]
//! [--box W] [--seed S]`, MODE one of (`SPAN=1` scores a DoF by both directions together,
//! as Table IV's span, instead of by the weaker one):
//! - `--place [--mount]`: a 3-finger grasp by contact placement (box centre, tilt, where the
//!   pads touch), with `--mount` also the thumb's mounting rotation (`FIX_XYZ=1` keeps the
//!   published base position; `MOUNT="x y z roll yaw pre"` starts from a mount; `COS_MIN`
//!   bounds how far a distal phalanx may lean on its face). It then prints the 2-finger pinch
//!   of the same box.
//! - `--two`: the box placement whose centred thumb–index pinch, pads facing each other
//!   (`COS_MIN`), has the largest 5-DoF workspace, climbing from
//!   [`dlr_hit_hand::site::BOX_PINCH`] or `--around "x y z pitch yaw"`. With `--candidates
//!   [--spread S]` it instead prints every placement it samples around that one (S scales
//!   ±15 mm and ±0.5 rad) whose pinch is reachable, one line each: the score, the kinematic
//!   Y-translation span (mm), then the 11 numbers `pinch_search` (the `headless` crate's
//!   example) tries in physics: centre, pitch, yaw, thumb and index joint values.
//! - `--at "thumb index [middle]"`: the ranges from measured joint values (as a simulated
//!   grasp ended: compare them with the planned grasp's).
//! - none: a grasp by joint values.
//!
//! This is the tool behind the built-in model's thumb mount and the box approach plan
//! ([`dlr_hit_hand::site::BOX_GRASP`]) and the first stage of the pinch placement
//! ([`dlr_hit_hand::site::BOX_PINCH`]); it only uses kinematics (no physics).
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod pinch;

use std::path::Path;

use engine::Vec3;
use engine::taskspace::{FingerSpec, HandChains, TaskSpace};
use engine::urdf::{LoadOptions, load_str};
use pinch::{at, two_finger, two_search};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Table IV's ranges (deg, mm), Dof order XR XT YR YT ZR ZT.
const TABLE_IV: [f32; 6] = [20.0, 17.0, 15.0, 26.0, 31.0, 26.0];
/// Fingertip cap radius (m): IK tracks the cap centre, `R` behind the tip.
const R: f32 = 0.009;
const FINGERS: [&str; 3] = ["thumb", "index", "middle"];

#[derive(Debug, Clone, Copy)]
struct Mount {
    xyz: [f32; 3],
    roll: f32,
    yaw: f32,
    pre: f32,
}

const DEFAULT_MOUNT: Mount = Mount {
    xyz: [0.0622, 0.0444, 0.0787],
    roll: -0.547,
    yaw: 3.537,
    pre: -1.380,
};

/// The mount to start from: `MOUNT="x y z roll yaw pre"`, else [`DEFAULT_MOUNT`].
fn start_mount() -> Result<Mount, String> {
    let Ok(text) = std::env::var("MOUNT") else {
        return Ok(DEFAULT_MOUNT);
    };
    let v = text
        .split_whitespace()
        .map(|s| s.parse::<f32>())
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| format!("MOUNT={text:?}: {e}"))?;
    let [x, y, z, roll, yaw, pre] = v[..] else {
        return Err(format!(
            "MOUNT={text:?}: expected 6 numbers: x y z roll yaw pre"
        ));
    };
    Ok(Mount {
        xyz: [x, y, z],
        roll,
        yaw,
        pre,
    })
}

/// A random step of the thumb mount (`FIX_XYZ` set: the base position stays).
fn perturb(m: &mut Mount, rng: &mut ChaCha8Rng, scale: f32) {
    if !*FIX_XYZ.get_or_init(|| std::env::var_os("FIX_XYZ").is_some()) {
        for v in &mut m.xyz {
            *v += rng.random_range(-0.01..0.01) * scale;
        }
    }
    m.roll += rng.random_range(-0.15..0.15) * scale;
    m.yaw += rng.random_range(-0.15..0.15) * scale;
    m.pre += rng.random_range(-0.15..0.15) * scale;
}

/// Whether `FIX_XYZ` is set (read once).
static FIX_XYZ: std::sync::OnceLock<bool> = std::sync::OnceLock::new();

/// `COS_MIN`, read once in `main`.
static COS_MIN: std::sync::OnceLock<f32> = std::sync::OnceLock::new();

/// An environment number, or `default` when unset; a malformed one is an error.
fn env_f32(name: &str, default: f32) -> Result<f32, String> {
    match std::env::var(name) {
        Ok(v) => v.parse().map_err(|e| format!("{name}={v:?}: {e}")),
        Err(_) => Ok(default),
    }
}

/// A command-line value after `flag`, or `default` when the flag is absent.
fn arg<T: std::str::FromStr>(args: &[String], flag: &str, default: T) -> Result<T, String>
where
    T::Err: std::fmt::Display,
{
    match args.iter().position(|a| a == flag) {
        None => Ok(default),
        Some(i) => {
            let v = args
                .get(i + 1)
                .ok_or_else(|| format!("{flag} needs a value"))?;
            v.parse().map_err(|e| format!("{flag} {v:?}: {e}"))
        }
    }
}

/// The numbers of `flag`'s value (one argument, space-separated), if the flag is given.
fn numbers(args: &[String], flag: &str) -> Result<Option<Vec<f32>>, String> {
    let Some(i) = args.iter().position(|a| a == flag) else {
        return Ok(None);
    };
    let text = args.get(i + 1).ok_or(format!("{flag} needs numbers"))?;
    text.split_whitespace()
        .map(|s| s.parse::<f32>().map_err(|e| format!("{flag} {s:?}: {e}")))
        .collect::<Result<Vec<_>, _>>()
        .map(Some)
}

fn urdf(m: &Mount) -> String {
    let text = engine::builtin::DLR_HIT_HAND_URDF;
    let old_abd = r#"<origin xyz="0.0622 0.0444 0.0787" rpy="-0.547 0 3.537"/>"#;
    let old_mcp = r#"<origin xyz="0 0 0" rpy="0 -1.380 0"/>"#;
    assert!(
        text.contains(old_abd) && text.contains(old_mcp),
        "mount lines moved"
    );
    text.replace(
        old_abd,
        &format!(
            r#"<origin xyz="{} {} {}" rpy="{} 0 {}"/>"#,
            m.xyz[0], m.xyz[1], m.xyz[2], m.roll, m.yaw
        ),
    )
    .replace(
        old_mcp,
        &format!(r#"<origin xyz="0 0 0" rpy="0 {} 0"/>"#, m.pre),
    )
}

struct Hand {
    space: TaskSpace,
    pads: HandChains,
    dof: Vec<[usize; 3]>,
    n: usize,
}

fn hand(m: &Mount) -> Hand {
    let model = load_str(
        &urdf(m),
        Path::new("search"),
        Path::new("."),
        &LoadOptions::default(),
    )
    .unwrap();
    let spec = |f: &str, x: f32| FingerSpec {
        name: f.into(),
        tip_link: format!("{f}_tip"),
        tip_offset: Vec3::new(0.0, 0.0, x),
        thumb: f == "thumb",
        rolling_radius: 0.0,
    };
    let specs: Vec<_> = FINGERS.iter().map(|f| spec(f, -R)).collect();
    let inner: Vec<_> = FINGERS.iter().map(|f| spec(f, -2.0 * R)).collect();
    let names: Vec<String> = model
        .dof_joints()
        .iter()
        .map(|&j| model.joints[j].name.clone())
        .collect();
    let dof = FINGERS
        .iter()
        .map(|f| {
            ["abd", "mcp", "pip"]
                .map(|j| names.iter().position(|n| *n == format!("{f}_{j}")).unwrap())
        })
        .collect();
    Hand {
        space: TaskSpace::new(HandChains::new(&model, &specs).unwrap(), Vec3::X),
        pads: HandChains::new(&model, &inner).unwrap(),
        dof,
        n: names.len(),
    }
}

/// Grasp pose: [abd, mcp, pip] of thumb, index, middle.
type Pose = [[f32; 3]; 3];

/// One DoF's share of the goal `goal` per direction: the weaker direction's, or with `SPAN=1`
/// both directions' together (Table IV's span, as `span_table` measures it).
fn dof_score(p: f32, n: f32, goal: f32) -> f32 {
    if *SPAN.get_or_init(|| std::env::var_os("SPAN").is_some()) {
        (p + n) / (2.0 * goal)
    } else {
        p.min(n) / goal
    }
}

static SPAN: std::sync::OnceLock<bool> = std::sync::OnceLock::new();

/// Least cosine between a distal phalanx and the face normal it presses into (`COS_MIN`,
/// default 0.5): the cap, not the capsule's side, touches.
fn cos_min() -> f32 {
    COS_MIN.get().copied().unwrap_or(0.5)
}

/// Checks the pose holds a 5 cm box: thumb pad 5 cm from the fingers' pads, the two fingers
/// on one face, pads facing the box. Returns the penalty (0 when fine).
fn box_penalty(h: &Hand, q: &[f32], width: f32) -> f32 {
    let cos_min = cos_min();
    let c = |f: usize| h.space.chains().tip(f, q).unwrap();
    let n = |f: usize| (c(f) - h.pads.tip(f, q).unwrap()) / R;
    let (t, i, m) = (c(0), c(1), c(2));
    let fm = (i + m) * 0.5;
    let axis = (fm - t).normalize();
    let mut p = ((fm - t).length() - width - 2.0 * R).abs() * 100.0;
    p += ((i - m).dot(axis)).abs() * 100.0;
    let sep = (i - m).length();
    p += (0.022 - sep).max(0.0) * 100.0 + (sep - 0.04).max(0.0) * 100.0;
    // pads face the box
    p += (cos_min - n(0).dot(axis)).max(0.0)
        + (cos_min - n(1).dot(-axis)).max(0.0)
        + (cos_min - n(2).dot(-axis)).max(0.0);
    p
}

/// A grasp by contact placement: box centre `c` (m), approach axis tilt (rad, about y and z
/// of the palm), finger half-spacing and the thumb's lateral and height offsets on its face.
#[derive(Debug, Clone, Copy)]
struct Placement {
    c: [f32; 3],
    tilt: [f32; 2],
    half: f32,
    thumb: [f32; 2],
    fingers_dz: f32,
}

/// Joint values that put the pads on the box faces, or `None` when IK misses.
fn place(h: &Hand, p: &Placement, width: f32, warm: &Pose) -> Option<Vec<f32>> {
    let c = Vec3::from_array(p.c);
    let rot =
        engine::Rotation::from_rotation_z(p.tilt[1]) * engine::Rotation::from_rotation_y(p.tilt[0]);
    let a = rot * Vec3::X;
    let y = rot * Vec3::Y;
    let z = rot * Vec3::Z;
    let targets = [
        c + a * (width / 2.0 + R) + y * p.thumb[0] + z * p.thumb[1],
        c - a * (width / 2.0 + R) + y * p.half + z * p.fingers_dz,
        c - a * (width / 2.0 + R) - y * p.half + z * p.fingers_dz,
    ];
    let mut q = vec![0.0; h.n];
    for (f, w) in warm.iter().enumerate() {
        for j in 0..3 {
            q[h.dof[f][j]] = w[j];
        }
    }
    let ik = engine::taskspace::IkParams {
        max_iterations: 200,
        ..Default::default()
    };
    for (f, t) in targets.iter().enumerate() {
        let r = h.space.chains().fingers()[f]
            .chain
            .solve(*t, &mut q, &ik)
            .ok()?;
        if r.error > 3e-4 {
            if std::env::var_os("DEBUG").is_some() {
                eprintln!("finger {f} misses by {:.1} mm", r.error * 1e3);
            }
            return None;
        }
    }
    Some(q)
}

/// Reach (deg or mm) in one direction, capped at `cap`.
fn reach(h: &mut Hand, q0: &[f32], dof: usize, sign: f32, cap: f32) -> f32 {
    let mut q = q0.to_vec();
    let mut t = [0.0f32; 6];
    let step = 0.5;
    let mut best = 0.0;
    let mut a = step;
    while a <= cap + 1e-3 {
        t[dof] = sign * a;
        let r = h.space.solve(&t, &mut q).unwrap();
        if r.max_error > 3e-4 {
            break;
        }
        best = a;
        a += step;
    }
    best
}

/// Each of `dofs`' reach both ways from `q` (the grasp latched), capped at 0.96× Table IV:
/// the least [`dof_score`], the Y-translation span (mm) and a printable row.
fn ranges(h: &mut Hand, q: &[f32], dofs: &[usize]) -> (f32, f32, String) {
    let (mut score, mut yt, mut out) = (f32::INFINITY, 0.0, String::new());
    for &d in dofs {
        let goal = 0.6 * TABLE_IV[d];
        let p = reach(h, q, d, 1.0, 1.6 * goal);
        let n = reach(h, q, d, -1.0, 1.6 * goal);
        score = score.min(dof_score(p, n, goal));
        if d == 3 {
            yt = p + n;
        }
        out += &format!(
            " {}:+{p:.1}/-{n:.1}",
            ["XR", "XT", "YR", "YT", "ZR", "ZT"][d]
        );
    }
    (score, yt, out)
}

fn evaluate(h: &mut Hand, pose: &Pose, width: f32, verbose: bool) -> f32 {
    let mut q = vec![0.0; h.n];
    for (f, p) in pose.iter().enumerate() {
        for j in 0..3 {
            q[h.dof[f][j]] = p[j];
        }
    }
    evaluate_q(h, &q, width, verbose)
}

fn evaluate_q(h: &mut Hand, q: &[f32], width: f32, verbose: bool) -> f32 {
    let q = q.to_vec();
    let pen = box_penalty(h, &q, width);
    if pen > 0.05 && !verbose {
        return -pen;
    }
    h.space.latch(&[0, 1, 2], &q).unwrap();
    let (score, _, out) = ranges(h, &q, &[0, 1, 2, 3, 4, 5]);
    if verbose {
        println!("score {score:.3} penalty {pen:.3} {out}");
    }
    score - pen
}

fn main() -> Result<(), String> {
    let args: Vec<String> = std::env::args().collect();
    let search_mount = args.iter().any(|a| a == "--mount");
    let iters: usize = arg(&args, "--iters", 4000)?;
    let width: f32 = arg(&args, "--box", 0.05)?;
    let cos = env_f32("COS_MIN", 0.5)?;
    let _ = COS_MIN.set(cos);
    let mount = start_mount()?;
    let mut rng = ChaCha8Rng::seed_from_u64(arg(&args, "--seed", 7)?);
    if let Some(q) = numbers(&args, "--at")? {
        at(&mut hand(&mount), &q);
        return Ok(());
    }
    if args.iter().any(|a| a == "--two") {
        let g = dlr_hit_hand::site::BOX_PINCH;
        let around = match numbers(&args, "--around")? {
            None => [g.centre[0], g.centre[1], g.centre[2], g.pitch, g.yaw],
            Some(v) => {
                let [x, y, z, pitch, yaw] = v[..] else {
                    return Err("--around needs 5 numbers: x y z pitch yaw".into());
                };
                [x, y, z, pitch, yaw]
            }
        };
        let sample = if args.iter().any(|a| a == "--candidates") {
            Some(arg(&args, "--spread", 1.0f32)?)
        } else {
            None
        };
        two_search(&mut rng, iters, width, mount, around, sample);
        return Ok(());
    }
    if args.iter().any(|a| a == "--place") {
        place_search(&mut rng, iters, width, search_mount, mount);
        return Ok(());
    }
    let mut best_mount = mount;
    let mut best_pose: Pose = [[0.0, 0.45, 0.9], [0.0, 0.4, 1.0], [0.0, 0.4, 1.0]];
    let mut h = hand(&best_mount);
    let mut best = evaluate(&mut h, &best_pose, width, true);
    println!("start {best:.3}");
    for it in 0..iters {
        let scale = if it < iters / 2 { 1.0 } else { 0.3 };
        let mut m = best_mount;
        if search_mount && rng.random_bool(0.3) {
            perturb(&mut m, &mut rng, scale);
        }
        let mut p = best_pose;
        for f in p.iter_mut() {
            for (j, v) in f.iter_mut().enumerate() {
                let (lo, hi) = if j == 0 {
                    (-0.26, 0.26)
                } else if j == 1 {
                    (0.0, 1.48)
                } else {
                    (0.0, 1.13)
                };
                *v = (*v + rng.random_range(-0.12..0.12) * scale).clamp(lo, hi);
            }
        }
        let mut hh = if search_mount {
            hand(&m)
        } else {
            hand(&best_mount)
        };
        let s = evaluate(&mut hh, &p, width, false);
        if s > best {
            best = s;
            best_mount = m;
            best_pose = p;
            h = hh;
            println!("it {it}: {best:.3} mount {best_mount:?} pose {best_pose:?}");
            evaluate(&mut h, &best_pose, width, true);
        }
    }
    println!("BEST {best:.3} mount {best_mount:?} pose {best_pose:?}");
    evaluate(&mut h, &best_pose, width, true);
    Ok(())
}

fn place_search(rng: &mut ChaCha8Rng, iters: usize, width: f32, search_mount: bool, mount: Mount) {
    let warm: Pose = [[0.0, 0.45, 0.9], [0.0, 0.4, 1.0], [0.0, 0.4, 1.0]];
    let mut best_mount = mount;
    let mut best_p = Placement {
        c: dlr_hit_hand::site::BOX_GRASP.centre,
        tilt: [
            dlr_hit_hand::site::BOX_GRASP.pitch,
            dlr_hit_hand::site::BOX_GRASP.yaw,
        ],
        half: 0.01324,
        thumb: [0.0, 0.0015],
        fingers_dz: 0.002,
    };
    let mut h = hand(&best_mount);
    let mut best = f32::NEG_INFINITY;
    for it in 0..iters {
        let scale = if it < iters / 2 { 1.0 } else { 0.3 };
        let mut m = best_mount;
        if search_mount && rng.random_bool(0.3) {
            perturb(&mut m, rng, scale);
        }
        let mut p = best_p;
        if best == f32::NEG_INFINITY {
            p.c = [
                rng.random_range(0.02..0.08),
                rng.random_range(-0.01..0.05),
                rng.random_range(0.13..0.21),
            ];
        } else if it > 0 {
            for v in &mut p.c {
                *v += rng.random_range(-0.015..0.015) * scale;
            }
            for v in &mut p.tilt {
                *v = (*v + rng.random_range(-0.2..0.2) * scale).clamp(-0.8, 0.8);
            }
            p.half = (p.half + rng.random_range(-0.004..0.004) * scale).clamp(0.011, 0.02);
            for v in &mut p.thumb {
                *v = (*v + rng.random_range(-0.005..0.005) * scale).clamp(-0.015, 0.015);
            }
            p.fingers_dz =
                (p.fingers_dz + rng.random_range(-0.005..0.005) * scale).clamp(-0.015, 0.015);
        }
        let mut hh = if search_mount {
            hand(&m)
        } else {
            hand(&best_mount)
        };
        let Some(q) = place(&hh, &p, width, &warm) else {
            continue;
        };
        let s = evaluate_q(&mut hh, &q, width, false);
        if s > best {
            best = s;
            best_mount = m;
            best_p = p;
            h = hh;
            println!("it {it}: {best:.3} mount {best_mount:?} place {best_p:?}");
            let pose: Vec<[f32; 3]> = (0..3).map(|f| h.dof[f].map(|k| q[k])).collect();
            println!("   pose {pose:?}");
            evaluate_q(&mut h, &q, width, true);
        }
    }
    let Some(q) = place(&h, &best_p, width, &warm) else {
        return;
    };
    two_finger(&mut h, &best_p, width, &q);
}
