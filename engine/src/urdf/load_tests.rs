#![allow(clippy::unwrap_used, clippy::expect_used)]
use super::*;

#[test]
fn errors_name_the_line_of_the_element() {
    let text = "<robot name=\"t\">\n<link name=\"a\"/>\n<link name=\"b\">\n<inertial><mass value=\"1\"/><inertia ixx=\"-1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/></inertial></link>\n</robot>";
    let e = load_test_str(text, "l.urdf").unwrap_err();
    assert!(
        e.to_string()
            .starts_with("l.urdf:3: link \"b\" inertial: inertia ixx = -1 is negative"),
        "{e}"
    );
}

/// A left hand mirrored from a right one: its follower's limits were mirrored, its mimic
/// multiplier's sign was not (the Schunk SVH left model's `j5`). The loader warns, naming the
/// joint, the range it is driven to and the multiplier that would fit; a coupling that fits
/// gets no warning.
#[test]
fn a_mimic_follower_driven_out_of_its_own_limits_is_warned_of() {
    let hand = |multiplier: &str| {
        format!(
            "<robot name=\"t\"><link name=\"a\"/><link name=\"b\"/><link name=\"c\"/>\
             <joint name=\"lead\" type=\"revolute\"><parent link=\"a\"/><child link=\"b\"/>\
             <axis xyz=\"0 0 1\"/><limit lower=\"0\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint>\
             <joint name=\"follow\" type=\"revolute\"><parent link=\"a\"/><child link=\"c\"/>\
             <axis xyz=\"0 0 1\"/><limit lower=\"-1\" upper=\"0\" effort=\"1\" velocity=\"1\"/>\
             <mimic joint=\"lead\" multiplier=\"{multiplier}\"/></joint></robot>"
        )
    };
    let mimic_warnings = |m: &str| -> Vec<String> {
        load_test_str(&hand(m), "m.urdf")
            .unwrap()
            .warnings
            .into_iter()
            .filter(|w| w.contains("mimic"))
            .collect()
    };
    let w = mimic_warnings("1");
    assert_eq!(w.len(), 1, "{w:?}");
    assert!(
        w[0].contains("joint \"follow\" mimic: 1 × \"lead\" over its range [0, 1] gives [0, 1]")
            && w[0].contains("beyond the joint's own limits [-1, 0]")
            && w[0].contains("a multiplier of -1 would keep it inside them")
            && w[0].ends_with("it stops at its limits: it rests at 0 while \"lead\" moves"),
        "{w:?}"
    );
    // Half a turn the right way: it follows over the first half, then stops.
    let w = mimic_warnings("-2");
    assert!(
        w.len() == 1
            && w[0].ends_with(
                "it follows while \"lead\" is in [0.000, 0.500] and stops at its limits beyond, \
                 while \"lead\" goes on"
            ),
        "{w:?}"
    );
    assert_eq!(mimic_warnings("-1"), Vec::<String>::new());
}
