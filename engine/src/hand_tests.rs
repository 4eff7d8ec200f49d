use super::*;
use crate::sim::{Sim, SimConfig};
use crate::urdf::load::load_test_str;

/// Follower declared before its leader, negative multiplier, an offset, and follower limits
/// that the coupling leaves (followers are not clamped).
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

#[test]
fn mimic_follows_exactly_with_negative_multiplier_and_no_clamping() -> crate::Result<()> {
    let m = load_test_str(MIMIC, "mimic.urdf")?;
    assert!(
        m.warnings.iter().any(|w| w.contains("normalised")),
        "{:?}",
        m.warnings
    );
    // Link "b" has no inertia and no shapes: the 1 g fallback.
    assert_eq!(m.mass_fallbacks, vec!["base".to_string(), "b".to_string()]);
    let mut sim = Sim::new(&m, &SimConfig::default())?;
    assert_eq!(sim.dof_info().len(), 1);
    sim.set_impedance(
        0,
        Impedance {
            target: 1.0,
            stiffness: 5.0,
            damping: 0.05,
            max_effort: 5.0,
        },
    )?;
    let mut worst = 0.0f32;
    for _ in 0..1500 {
        sim.step(0.001);
        worst = worst.max(sim.max_coupling_error());
    }
    let q: std::collections::HashMap<String, f32> = sim.all_joint_positions().into_iter().collect();
    let (l, f) = (q["leader"], q["follower"]);
    assert!((l - 1.0).abs() < 0.02, "leader {l}");
    assert!(
        (f - (-0.5 * l + 0.1)).abs() < 1e-4,
        "follower {f} for leader {l}"
    );
    assert!(f < 0.0, "follower left its own limits [0, 0.1]: {f}");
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
