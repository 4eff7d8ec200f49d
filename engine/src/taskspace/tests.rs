//! Task-space core on the built-in DLR/HIT Hand II model.

use rapier3d::math::{Pose, Rotation, Vec3};
use tasklib::gesture::Axis;

use super::*;
use crate::kinematics::{expand_dofs, forward_kinematics, point_jacobian};

/// xorshift64*: deterministic test randomness without extra dependencies.
struct Rng(u64);

impl Rng {
    fn unit(&mut self) -> f32 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let v = self.0.wrapping_mul(0x2545_F491_4F6C_DD1D);
        (v >> 40) as f32 / (1u64 << 24) as f32
    }

    fn range(&mut self, lo: f32, hi: f32) -> f32 {
        lo + (hi - lo) * self.unit()
    }
}

const FINGERS: [&str; 5] = ["thumb", "index", "middle", "ring", "little"];

fn hand() -> (HandModel, HandChains) {
    let model = crate::builtin::dlr_hit_hand().unwrap();
    let specs: Vec<FingerSpec> = FINGERS
        .iter()
        .map(|f| FingerSpec {
            name: (*f).into(),
            tip_link: format!("{f}_tip"),
            tip_offset: Vec3::ZERO,
            thumb: *f == "thumb",
            rolling_radius: 0.0,
        })
        .collect();
    let chains = HandChains::new(&model, &specs).unwrap();
    (model, chains)
}

fn limits(model: &HandModel) -> Vec<(f32, f32)> {
    model
        .dof_joints()
        .iter()
        .map(|&j| (model.joints[j].lower, model.joints[j].upper))
        .collect()
}

fn random_q(rng: &mut Rng, lim: &[(f32, f32)]) -> Vec<f32> {
    lim.iter().map(|&(lo, hi)| rng.range(lo, hi)).collect()
}

#[test]
fn chains_match_the_model_fk_and_jacobian() {
    let (model, chains) = hand();
    assert_eq!(chains.num_dofs(), 15);
    let lim = limits(&model);
    let mut rng = Rng(7);
    for _ in 0..20 {
        let q = random_q(&mut rng, &lim);
        let poses = forward_kinematics(&model, &expand_dofs(&model, &q), Pose::IDENTITY);
        for f in chains.fingers() {
            assert_eq!(
                f.chain.dofs().len(),
                3,
                "{}: abd, mcp, pip(+dip)",
                f.spec.name
            );
            let tip = model.link_index(&f.spec.tip_link).unwrap();
            let mut cols = [Vec3::ZERO; MAX_CHAIN_DOF];
            let p = f.chain.tip(&q, Some(&mut cols));
            assert!(
                (p - poses[tip].translation).length() < 1e-6,
                "{}",
                f.spec.name
            );
            let full = point_jacobian(&model, &q, Pose::IDENTITY, tip, Vec3::ZERO);
            for (i, &k) in f.chain.dofs().iter().enumerate() {
                assert!(
                    (cols[i] - full[k]).length() < 1e-5,
                    "{} dof {k}",
                    f.spec.name
                );
            }
        }
    }
}

/// Solves every finger towards tips of random reachable poses; returns the worst error (m).
fn worst_ik_error(seed: u64, perturbation: Option<f32>, trials: usize) -> f32 {
    let (model, chains) = hand();
    let lim = limits(&model);
    let mut rng = Rng(seed);
    let mut worst = 0.0f32;
    for _ in 0..trials {
        let truth = random_q(&mut rng, &lim);
        let mut q: Vec<f32> = match perturbation {
            Some(p) => truth.iter().map(|v| v + rng.range(-p, p)).collect(),
            None => lim.iter().map(|&(lo, hi)| 0.5 * (lo + hi)).collect(),
        };
        for f in chains.fingers() {
            let target = f.chain.tip(&truth, None);
            let s = f.chain.solve(target, &mut q, &IkParams::default()).unwrap();
            let reached = f.chain.tip(&q, None);
            assert!((reached - target).length() - s.error < 1e-6);
            worst = worst.max(s.error);
        }
        for (v, &(lo, hi)) in q.iter().zip(&lim) {
            assert!(
                *v >= lo && *v <= hi,
                "limit violated: {v} not in [{lo}, {hi}]"
            );
        }
    }
    worst
}

#[test]
fn ik_reaches_reachable_targets_within_a_millimetre() {
    let warm = worst_ik_error(11, Some(0.3), 200);
    let cold = worst_ik_error(12, None, 200);
    println!(
        "IK worst error over 200 random poses x 5 fingers: warm start {:.4} mm, from mid-range \
         {:.4} mm",
        warm * 1e3,
        cold * 1e3
    );
    assert!(warm < 1e-3, "warm start: worst {:.3} mm", warm * 1e3);
    assert!(cold < 1e-3, "from mid-range: worst {:.3} mm", cold * 1e3);
}

#[test]
fn unreachable_targets_stay_within_limits() {
    let (model, chains) = hand();
    let lim = limits(&model);
    let mut q: Vec<f32> = lim.iter().map(|&(lo, hi)| 0.5 * (lo + hi)).collect();
    let f = &chains.fingers()[1];
    let far = Vec3::new(0.0, 0.0, 1.0);
    let s = f.chain.solve(far, &mut q, &IkParams::default()).unwrap();
    assert!(s.error > 0.5 && s.error.is_finite(), "{s:?}");
    for (v, &(lo, hi)) in q.iter().zip(&lim) {
        assert!(*v >= lo && *v <= hi);
    }
    assert!(
        f.chain
            .solve(Vec3::NAN, &mut q, &IkParams::default())
            .is_err()
    );
    assert!(
        f.chain
            .solve(far, &mut q[..2], &IkParams::default())
            .is_err()
    );
}

/// A three-finger grasp pose of the built-in hand (thumb, index, middle flexed).
fn grasp_q(model: &HandModel) -> Vec<f32> {
    model
        .dof_joints()
        .iter()
        .map(|&j| {
            let n = &model.joints[j].name;
            match n.as_str() {
                "thumb_mcp" => 0.4,
                "thumb_pip" => 0.8,
                _ if n.ends_with("_mcp") => 0.3,
                _ if n.ends_with("_pip") => 0.7,
                _ => 0.0,
            }
        })
        .collect()
}

#[test]
fn task_space_moves_fingertips_rigidly_with_the_object() {
    let (model, chains) = hand();
    let mut ts = TaskSpace::new(chains, Vec3::X);
    let q0 = grasp_q(&model);
    assert!(
        ts.solve(&[0.0; 6], &mut q0.clone()).is_err(),
        "no grasp yet"
    );
    let fingers = [0, 1, 2];
    ts.latch(&fingers, &q0).unwrap();
    let frame = *ts.frame().unwrap();
    let x = frame.axis(Axis::X);
    assert!(x.z > 0.7, "X points out along the fingers: {x:?}");
    let tips0: Vec<Vec3> = fingers
        .iter()
        .map(|&f| ts.chains().tip(f, &q0).unwrap())
        .collect();
    let centroid = tips0.iter().fold(Vec3::ZERO, |s, p| s + *p) / 3.0;
    assert!((frame.origin() - centroid).length() < 1e-6);
    let mut q = q0.clone();
    for step in 1..=10 {
        let targets = [0.0, step as f32, 0.0, 0.0, 0.0, 0.0];
        let r = ts.solve(&targets, &mut q).unwrap();
        assert!(r.max_error < 1e-3, "XT {step} mm: {r:?}");
    }
    for (&f, p0) in fingers.iter().zip(&tips0) {
        let moved = ts.chains().tip(f, &q).unwrap() - *p0;
        assert!((moved - x * 0.01).length() < 1e-3, "finger {f}: {moved:?}");
    }
    assert_eq!(q[9..], q0[9..], "ring and little untouched");
    // Rotation about Z by 10° keeps the contact triangle's shape.
    let mut q = q0.clone();
    for step in 1..=10 {
        ts.solve(&[0.0, 0.0, 0.0, 0.0, step as f32, 0.0], &mut q)
            .unwrap();
    }
    let tips: Vec<Vec3> = fingers
        .iter()
        .map(|&f| ts.chains().tip(f, &q).unwrap())
        .collect();
    let d = |a: &[Vec3], i: usize, j: usize| (a[i] - a[j]).length();
    for (i, j) in [(0, 1), (1, 2), (0, 2)] {
        assert!((d(&tips, i, j) - d(&tips0, i, j)).abs() < 1e-3);
    }
    ts.release();
    assert!(ts.grasp().is_none());
}

#[test]
fn latch_needs_one_thumb() {
    let (model, chains) = hand();
    let mut ts = TaskSpace::new(chains, Vec3::X);
    let q = grasp_q(&model);
    assert!(ts.latch(&[1, 2], &q).is_err(), "no thumb");
    assert!(ts.latch(&[0, 7], &q).is_err(), "no finger 7");
    assert!(ts.latch(&[0, 1], &q).is_ok());
}

#[test]
fn step_ramps_a_jumping_target_and_holds_out_of_reach() {
    let (model, chains) = hand();
    let mut ts = TaskSpace::new(chains, Vec3::X);
    let q0 = grasp_q(&model);
    ts.latch(&[0, 1, 2], &q0).unwrap();
    let tip = |ts: &TaskSpace, q: &[f32]| ts.chains().tip(1, q).unwrap();
    let start = tip(&ts, &q0);
    // A 10 mm jump along X, at most 1 mm per step: one step moves the tip ~1 mm.
    let mut q = q0.clone();
    let (r, out) = ts
        .step(&[0.0, 10.0, 0.0, 0.0, 0.0, 0.0], 1.0, 1e-3, &mut q)
        .unwrap();
    assert!(!out && r.max_error < 1e-3, "{r:?}");
    let moved = (tip(&ts, &q) - start).length() * 1e3;
    assert!((moved - 1.0).abs() < 0.1, "moved {moved:.2} mm");
    for _ in 0..20 {
        ts.step(&[0.0, 10.0, 0.0, 0.0, 0.0, 0.0], 1.0, 1e-3, &mut q)
            .unwrap();
    }
    let moved = (tip(&ts, &q) - start).length() * 1e3;
    assert!(
        (moved - 10.0).abs() < 0.2,
        "reaches the target: {moved:.2} mm"
    );
    // Far out of reach: the joints stay where they were.
    let before = q.clone();
    let (_, out) = ts
        .step(&[0.0, 500.0, 0.0, 0.0, 0.0, 0.0], 500.0, 1e-3, &mut q)
        .unwrap();
    assert!(out);
    assert_eq!(q, before);
}

/// Tight enough that an edge pose is where the command put it (m).
const TIGHT: f32 = 2e-4;

/// A three-finger grasp of the built-in hand, latched at [`grasp_q`]: the task space and the
/// joint values it latched at.
fn latched_three() -> (TaskSpace, Vec<f32>) {
    let (model, chains) = hand();
    let mut ts = TaskSpace::new(chains, Vec3::X);
    let q0 = grasp_q(&model);
    ts.latch(&[0, 1, 2], &q0).unwrap();
    (ts, q0)
}

#[test]
fn a_dof_out_of_reach_stops_alone_and_turns_back_at_once() {
    let (mut ts, q0) = latched_three();
    let tip = |ts: &TaskSpace, q: &[f32]| ts.chains().tip(1, q).unwrap();
    let mut q = q0.clone();
    // XT far beyond reach while ZT asks for 3 mm: ZT still moves.
    let mut targets = [0.0, 500.0, 0.0, 0.0, 0.0, 3.0];
    let mut saturated = false;
    for _ in 0..400 {
        saturated |= ts.step(&targets, 1.0, TIGHT, &mut q).unwrap().1;
    }
    assert!(saturated, "500 mm is out of reach");
    let edge = tip(&ts, &q);
    let z = (edge - tip(&ts, &q0)).dot(ts.frame().unwrap().axis(Axis::Z)) * 1e3;
    assert!((z - 3.0).abs() < 0.3, "ZT followed: {z:.2} mm");
    // Turning back by 2 mm moves the object back now, not after 490 mm of command (slowly
    // while the huge excess bleeds off).
    targets[1] -= 2.0;
    for _ in 0..5 {
        ts.step(&targets, 1.0, TIGHT, &mut q).unwrap();
    }
    let back = (tip(&ts, &q) - edge).length() * 1e3;
    assert!(back > 0.4 && back < 2.2, "moved back {back:.2} mm");
}

#[test]
fn going_too_far_and_coming_back_as_far_ends_where_it_started() {
    let (mut ts, mut q) = latched_three();
    let mut run = |ts: &mut TaskSpace, from: f32, to: f32| {
        for i in 1..=100 {
            let t = from + (to - from) * i as f32 / 100.0;
            ts.step(&[0.0, t, 0.0, 0.0, 0.0, 0.0], 1.0, TIGHT, &mut q)
                .unwrap();
        }
    };
    let xt = |ts: &TaskSpace| ts.displacement().translation.x * 1e3;
    run(&mut ts, 0.0, 60.0);
    let edge = xt(&ts);
    assert!(
        edge > 5.0 && edge < 50.0,
        "stopped at the edge: {edge:.1} mm"
    );
    run(&mut ts, 60.0, 0.0);
    assert!(
        xt(&ts).abs() < 0.5,
        "back at the start, not at the other edge: {:.1} mm",
        xt(&ts)
    );
}

#[test]
fn a_dof_held_at_the_edge_gives_way_so_another_still_moves() {
    let (mut ts, mut q) = latched_three();
    // XT first, far beyond reach: the object parks at the edge.
    let mut targets = [0.0, 500.0, 0.0, 0.0, 0.0, 0.0];
    for _ in 0..400 {
        ts.step(&targets, 1.0, TIGHT, &mut q).unwrap();
    }
    let at_edge = ts.displacement();
    // Then YR: it turns its 3° from there, XT giving way by no more than it must (without
    // giving way YR stops at 2°).
    targets[2] = -3.0;
    for _ in 0..10 {
        ts.step(&targets, 1.0, TIGHT, &mut q).unwrap();
    }
    let frame = *ts.frame().unwrap();
    let d =
        frame.displacement_of(frame.motion(ts.displacement()) * frame.motion(at_edge).inverse());
    assert!(
        (d[2] + 3.0).abs() < 0.1,
        "YR followed from the XT edge: {d:?}"
    );
    assert!(
        d[1] <= 0.0 && d[1] > -2.0,
        "XT gave way inwards, a little: {d:?}"
    );
    let r = ts
        .solve_displacement(ts.displacement(), &mut q.clone())
        .unwrap();
    assert!(r.max_error <= TIGHT, "still within reach: {r:?}");
}

/// One control cycle of object feedback (s).
const DT: f32 = 0.01;

/// The object turned `deg` about the task frame's X axis from its target (the latch).
fn turned_x(deg: f32) -> Pose {
    Pose::from_rotation(Rotation::from_scaled_axis(Vec3::X * deg.to_radians()))
}

#[test]
fn feedback_aims_the_fingertips_against_where_the_object_lags() {
    let (mut ts, mut q) = latched_three();
    let fb = Feedback {
        accept_after: f32::INFINITY,
        ..Feedback::default()
    };
    let before: Vec<Vec3> = (0..3).map(|f| ts.chains().tip(f, &q).unwrap()).collect();
    // The object sits 2° about X past its target, and stays there.
    for _ in 0..20 {
        ts.correct(Some(turned_x(2.0)), [false; 3], &fb, DT);
        ts.step(&[0.0; 6], 1.0, TIGHT, &mut q).unwrap();
    }
    let c = ts.correction();
    let turn = c.rotation.to_scaled_axis().x.to_degrees();
    // Each cycle adds `rate · dt` of the 2° error, against it: 20 cycles 1.2°.
    let expected = -2.0 * fb.rate * DT * 20.0;
    assert!(
        (turn - expected).abs() < 0.1 && c.translation.length() < 1e-4,
        "correction {turn:.2}° (expected {expected:.2}°), shift {:?}",
        c.translation
    );
    // The fingertips moved as the corrected object would.
    let frame = *ts.frame().unwrap();
    let m = frame.motion(c);
    for (f, b) in before.iter().enumerate() {
        let tip = ts.chains().tip(f, &q).unwrap();
        let miss = (tip - m.transform_point(*b)).length() * 1e3;
        assert!(
            miss < 0.5,
            "finger {f} is {miss:.2} mm off the corrected contact"
        );
    }
}

#[test]
fn an_object_that_lags_holds_the_command_back_and_one_that_never_follows_is_accepted() {
    let fb = Feedback::default();
    let xt = |ts: &TaskSpace| ts.displacement().translation.x * 1e3;
    let xtp = |mm: f32| [0.0, mm, 0.0, 0.0, 0.0, 0.0];
    // A brief lag: the command waits, then goes on in full.
    let (mut ts, mut q) = latched_three();
    ts.correct(Some(turned_x(2.0)), [false; 3], &fb, DT);
    assert!(ts.lagging());
    for _ in 0..5 {
        ts.step(&xtp(5.0), 1.0, TIGHT, &mut q).unwrap();
    }
    assert!(
        xt(&ts).abs() < 1e-3,
        "moved out while lagging: {:.2} mm",
        xt(&ts)
    );
    for _ in 0..10 {
        ts.correct(Some(ts.displacement()), [false; 3], &fb, DT);
        ts.step(&xtp(5.0), 1.0, TIGHT, &mut q).unwrap();
    }
    assert!((xt(&ts) - 5.0).abs() < 0.01, "went on: {:.2} mm", xt(&ts));
    // It never follows: after `accept_after` its offset is taken as its place in the grasp,
    // what was asked meanwhile is dropped (as beyond the workspace's edge), and the command
    // moves it on from there.
    let (mut ts, mut q) = latched_three();
    for _ in 0..=(fb.accept_after / DT).ceil() as usize {
        ts.correct(Some(turned_x(2.0)), [false; 3], &fb, DT);
        ts.step(&xtp(5.0), 1.0, TIGHT, &mut q).unwrap();
    }
    assert!(!ts.lagging() && xt(&ts).abs() < 1e-3);
    for target in [5.0, 10.0] {
        for _ in 0..10 {
            ts.correct(Some(ts.displacement() * turned_x(2.0)), [false; 3], &fb, DT);
            ts.step(&xtp(target), 1.0, TIGHT, &mut q).unwrap();
        }
    }
    assert!((xt(&ts) - 5.0).abs() < 0.1, "moved on: {:.2} mm", xt(&ts));
}

#[test]
fn the_correction_stays_within_its_bounds_and_fades_when_the_object_is_lost() {
    let (mut ts, _) = latched_three();
    let fb = Feedback {
        accept_after: f32::INFINITY,
        ..Feedback::default()
    };
    let turn = |ts: &TaskSpace| {
        ts.correction()
            .rotation
            .to_scaled_axis()
            .length()
            .to_degrees()
    };
    for _ in 0..1000 {
        ts.correct(Some(turned_x(3.5)), [false; 3], &fb, DT);
    }
    let bound = fb.max_turn.to_degrees();
    assert!(
        turn(&ts) <= bound + 1e-3 && turn(&ts) > bound - 0.05,
        "{:.2}° of at most {bound}°",
        turn(&ts)
    );
    // 20° off: the grasp lost hold of it; the correction fades instead of chasing.
    let held = turn(&ts);
    for _ in 0..50 {
        ts.correct(Some(turned_x(20.0)), [false; 3], &fb, DT);
    }
    assert!(turn(&ts) < 0.5 * held, "faded to {:.2}°", turn(&ts));
}

#[test]
fn an_uncontrolled_twist_and_a_missing_measurement_change_nothing() {
    let (mut ts, _) = latched_three();
    let fb = Feedback::default();
    let twist = Pose::from_rotation(Rotation::from_scaled_axis(Vec3::Z * 0.3));
    for _ in 0..50 {
        ts.correct(Some(twist), [false, false, true], &fb, DT);
    }
    assert!(!ts.lagging());
    assert!(ts.correction().rotation.angle_between(Rotation::IDENTITY) < 1e-6);
    ts.correct(Some(turned_x(2.0)), [false; 3], &fb, DT);
    let c = ts.correction();
    assert!(ts.lagging());
    ts.correct(None, [false; 3], &fb, DT);
    assert!(!ts.lagging() && ts.correction() == c);
}
