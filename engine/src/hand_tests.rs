use super::*;
use crate::sim::{Sim, SimConfig};
use crate::urdf::load::load_test_str;

/// Follower declared before its leader, negative multiplier, an offset, and follower limits
/// `[0, 0.1]` that the coupling (`−0.5·q + 0.1` over the leader's `[−2, 2]`: `[−0.9, 1.1]`)
/// leaves on both sides: the follower moves only while the leader is in `[0, 0.2]`.
const MIMIC: &str = r#"<robot name="m">
  <link name="base"/>
  <link name="a"><inertial><mass value="0.05"/><inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial>
    <collision><origin xyz="0 0 0.02"/><geometry><box size="0.01 0.01 0.04"/></geometry></collision></link>
  <link name="b"/>
  <joint name="follower" type="revolute"><parent link="a"/><child link="b"/>
    <origin xyz="0 0 0.04"/><axis xyz="0 2 0"/>
    <limit lower="0" upper="0.1" effort="1" velocity="1"/>
    <mimic joint="leader" multiplier="-0.5" offset="0.1"/></joint>
  <joint name="leader" type="revolute"><parent link="base"/><child link="a"/>
    <axis xyz="0 1 0"/><limit lower="-2" upper="2" effort="5" velocity="1"/></joint>
</robot>"#;

/// Drives the leader of [`MIMIC`] to each target in turn (1.5 s each) and returns the
/// (leader, follower) positions reached and the largest coupling error seen beyond what one
/// step's leader motion explains (a follower switches between following and resting on its
/// stop once per step: the leader's jump as its command jumps, 60 rad/s on this 1 g link,
/// can carry it a step past).
fn drive(sim: &mut Sim, targets: &[f32]) -> crate::Result<(Vec<(f32, f32)>, f32)> {
    let mut worst = 0.0f32;
    let mut reached = Vec::new();
    let leader = |sim: &Sim| sim.joint_state(0).position;
    for &target in targets {
        sim.set_impedance(
            0,
            Impedance {
                target,
                stiffness: 5.0,
                damping: 0.05,
                max_effort: 5.0,
            },
        )?;
        for _ in 0..1500 {
            let before = leader(sim);
            sim.step(0.001);
            let lag = 0.5 * (leader(sim) - before).abs();
            worst = worst.max(sim.max_coupling_error() - lag);
        }
        let q: HashMap<String, f32> = sim.all_joint_positions().into_iter().collect();
        reached.push((q["leader"], q["follower"]));
        assert!(
            sim.max_coupling_error() < 1e-4,
            "{}",
            sim.max_coupling_error()
        );
    }
    Ok((reached, worst))
}

#[test]
fn mimic_follower_stops_at_its_limits_while_its_leader_goes_on() -> crate::Result<()> {
    let m = load_test_str(MIMIC, "mimic.urdf")?;
    assert!(
        m.warnings.iter().any(|w| w.contains("normalised")),
        "{:?}",
        m.warnings
    );
    assert!(
        m.warnings
            .iter()
            .any(|w| w.contains("joint \"follower\" mimic") && w.contains("stops at its limits")),
        "{:?}",
        m.warnings
    );
    // Link "b" has no inertia and no shapes: the 1 g fallback.
    assert_eq!(m.mass_fallbacks, vec!["base".to_string(), "b".to_string()]);
    let mut sim = Sim::new(&m, &SimConfig::default())?;
    assert_eq!(sim.dof_info().len(), 1);
    // Out past the lower stop, back into the coupled range, out past the upper stop, and
    // back again: the follower follows in between and rests on each stop.
    let targets = [1.0, 0.1, -1.0, 0.1, 1.0];
    let (reached, worst) = drive(&mut sim, &targets)?;
    for (&target, &(l, f)) in targets.iter().zip(&reached) {
        assert!(
            (l - target).abs() < 0.02,
            "leader {l} for its target {target}"
        );
        let want = (-0.5 * l + 0.1).clamp(0.0, 0.1);
        assert!(
            (f - want).abs() < 1e-3,
            "follower {f} for leader {l} (want {want})"
        );
        assert!(
            (-1e-4..=0.1 + 1e-4).contains(&f),
            "follower {f} left its own limits [0, 0.1]"
        );
    }
    assert!((reached[1].1 - 0.05).abs() < 2e-3, "{reached:?}");
    // Resting on its lower stop with the leader at 1: the coupling asks −0.4 there.
    let stops = sim.followers_at_stops();
    assert_eq!(stops.len(), 1, "{stops:?}");
    let (s, l) = (&stops[0], reached[4].0);
    assert_eq!(
        (s.joint.as_str(), s.leader.as_str(), s.limit),
        ("follower", "leader", 0.0)
    );
    assert!((s.asked - (-0.5 * l + 0.1)).abs() < 1e-4, "{s:?}");
    assert!(
        s.to_string().starts_with(
            "joint `follower` rests on its limit 0 where its mimic coupling (-0.5 × `leader`) asks -0.4"
        ),
        "{s}"
    );
    assert!(worst < 1e-3, "coupling error {worst}");
    Ok(())
}

/// A follower its coupling keeps inside its limits follows exactly, limits or not.
#[test]
fn mimic_follower_inside_its_limits_follows_exactly() -> crate::Result<()> {
    let wide = MIMIC.replace(r#"lower="0" upper="0.1""#, r#"lower="-1" upper="1.2""#);
    let m = load_test_str(&wide, "mimic.urdf")?;
    assert!(
        !m.warnings.iter().any(|w| w.contains("mimic:")),
        "{:?}",
        m.warnings
    );
    let mut sim = Sim::new(&m, &SimConfig::default())?;
    let (reached, worst) = drive(&mut sim, &[1.0, -1.0])?;
    assert_eq!(sim.followers_at_stops(), Vec::new());
    for &(l, f) in &reached {
        assert!(
            (f - (-0.5 * l + 0.1)).abs() < 1e-4,
            "follower {f} for leader {l}"
        );
    }
    assert!(worst < 1e-3, "coupling error {worst}");
    Ok(())
}

#[test]
fn mass_fallback_uses_shapes_at_water_density() -> crate::Result<()> {
    let urdf = r#"<robot name="f"><link name="l"><collision><geometry><box size="0.1 0.1 0.1"/></geometry></collision></link></robot>"#;
    let m = load_test_str(urdf, "f.urdf")?;
    let mp = link_mass(&m.links[0]);
    assert!(
        (mp.mass() - 1.0).abs() < 1e-4,
        "1 litre of water: {}",
        mp.mass()
    );
    Ok(())
}
