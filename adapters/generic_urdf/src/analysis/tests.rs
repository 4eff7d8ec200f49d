//! Analysis of the built-in DLR/HIT Hand II model.
#![allow(clippy::unwrap_used)]

use std::path::Path;

use super::*;

fn builtin() -> HandModel {
    engine::builtin::dlr_hit_hand().unwrap()
}

#[test]
fn finds_five_fingers_and_the_thumb_on_the_builtin_hand() {
    let a = analyse(&builtin());
    let names: Vec<&str> = a.fingers.iter().map(|f| f.name.as_str()).collect();
    assert_eq!(
        names,
        ["thumb", "index", "middle", "ring", "little"],
        "{a:#?}"
    );
    assert_eq!(a.thumb.as_deref(), Some("thumb"));
    assert_eq!(a.palm, "palm");
    for f in &a.fingers {
        assert_eq!(f.dof, 3, "{f:?}");
        assert_eq!(
            f.joints.len(),
            4,
            "abd, mcp, pip and the coupled dip: {f:?}"
        );
        assert_eq!(f.tip_link, format!("{}_tip", f.name));
        assert_eq!(
            f.closing,
            [0.0, 1.0, 1.0],
            "{}: abduction does not close",
            f.name
        );
    }
    assert!(a.problems.is_empty(), "{:?}", a.problems);
    let n = Vec3::from_array(a.palm_normal);
    assert!(n.dot(Vec3::X) > 0.8, "palmar side is +x: {n:?}");
}

#[test]
fn every_two_three_and_five_finger_task_is_supported_and_the_pistol_refused() {
    let a = analyse(&builtin());
    for code in ["GRASP2", "GRASP3", "GRASP5", "2:XTP", "3:ZRN", "5:YTN"] {
        assert!(
            a.supported_tasks.iter().any(|c| c == code),
            "{code}: {a:#?}"
        );
    }
    assert_eq!(a.supported_tasks.len(), 3 + 34);
    assert!(
        a.refused
            .iter()
            .all(|r| r.reason.contains("pistol") && r.reason.contains("not implemented")),
        "{:?}",
        a.refused
    );
    let json = serde_json_like(&a);
    assert!(json.contains("is_thumb"), "{json}");
}

/// The analysis serialises (TOML stands in for JSON, which this crate does not depend on).
fn serde_json_like(a: &HandAnalysis) -> String {
    toml::to_string(a).unwrap()
}

#[test]
fn the_thumb_is_found_by_geometry_when_no_name_says_so() {
    let fingers = ["thumb", "index", "middle", "ring", "little"]
        .iter()
        .enumerate()
        .map(|(i, f)| format!("[[finger]]\nname = \"f{i}\"\ntip_link = \"{f}_tip\"\n"))
        .collect::<String>();
    let o = Overrides::parse(&fingers, Path::new("hand.toml")).unwrap();
    let a = analyse_hand(&builtin(), Some(&o)).unwrap();
    assert_eq!(a.thumb.as_deref(), Some("f0"), "{a:#?}");
    let index = a.fingers.iter().position(|f| f.name == "f1").unwrap();
    let set = crate::support::assigned(&a.fingers, tasklib::gesture::FingerMode::Three).unwrap();
    assert_eq!(set[..2], [0, index], "the thumb, then its nearest finger");
}

#[test]
fn overrides_that_do_not_fit_name_file_and_field() {
    let o = Overrides::parse(
        "[[finger]]\nname = \"a\"\ntip_link = \"nope\"\n",
        Path::new("my_hand.toml"),
    )
    .unwrap();
    let e = analyse_hand(&builtin(), Some(&o)).unwrap_err().to_string();
    assert!(
        e.contains("my_hand.toml") && e.contains("finger[0].tip_link") && e.contains("nope"),
        "{e}"
    );
    let o = Overrides::parse("thumb = \"pinkie\"", Path::new("my_hand.toml")).unwrap();
    let e = analyse_hand(&builtin(), Some(&o)).unwrap_err().to_string();
    assert!(e.contains("`thumb`") && e.contains("index"), "{e}");
    let o = Overrides::parse("palm = \"wrist\"", Path::new("my_hand.toml")).unwrap();
    assert!(analyse_hand(&builtin(), Some(&o)).is_err());
    let o = Overrides::parse(
        "thumb = \"index\"\npalm_normal = [0.0, 2.0, 0.0]",
        Path::new("h.toml"),
    )
    .unwrap();
    let a = analyse_hand(&builtin(), Some(&o)).unwrap();
    assert_eq!(a.thumb.as_deref(), Some("index"));
    assert_eq!(a.palm_normal, [0.0, 1.0, 0.0]);
}

/// A parallel gripper: two jaws on prismatic slides (the right one a mimic follower), closed
/// at 0 with their frames on the slide, a single 2 × 1 × 5 cm box each.
const JAWS: &str = r#"<robot name="jaws">
  <link name="base"><collision><geometry><box size="0.04 0.12 0.02"/></geometry></collision></link>
  <link name="left"><collision><origin xyz="0 0.005 0.025"/><geometry><box size="0.02 0.01 0.05"/></geometry></collision></link>
  <link name="right"><collision><origin xyz="0 -0.005 0.025"/><geometry><box size="0.02 0.01 0.05"/></geometry></collision></link>
  <joint name="left_slide" type="prismatic"><parent link="base"/><child link="left"/>
    <origin xyz="0 0 0.01"/><axis xyz="0 1 0"/><limit lower="0" upper="0.03" effort="20" velocity="0.1"/></joint>
  <joint name="right_slide" type="prismatic"><parent link="base"/><child link="right"/>
    <origin xyz="0 0 0.01"/><axis xyz="0 -1 0"/><limit lower="0" upper="0.03" effort="20" velocity="0.1"/>
    <mimic joint="left_slide"/></joint>
</robot>"#;

#[test]
fn a_parallel_gripper_touches_with_its_jaws_inner_faces_and_waits_open() {
    let model = engine::urdf::load_str(
        JAWS,
        Path::new("jaws.urdf"),
        Path::new("."),
        &Default::default(),
    )
    .unwrap();
    let a = analyse(&model);
    assert_eq!(a.fingers.len(), 2, "{a:#?}");
    for f in &a.fingers {
        // The jaw's inner face (y = 0 in its frame), half way up it — not its outer far corner.
        let [x, y, z] = f.tip_point;
        assert!(
            x.abs() < 1e-4 && y.abs() < 1e-4 && (z - 0.025).abs() < 1e-4,
            "{}: {:?}",
            f.name,
            f.tip_point
        );
        assert_eq!(f.open, [0.03], "closed at 0, the jaw waits open: {f:?}");
    }
    assert_eq!(a.supported_tasks, ["GRASP2"], "{:?}", a.refused);
    let adapter = crate::GenericUrdf::new(&model, None).unwrap();
    use tasklib::adapter::Adapter;
    assert_eq!(adapter.open_pose(), Some(vec![0.03]));
    let site = adapter
        .grasp_site(tasklib::gesture::FingerMode::Two)
        .unwrap();
    // Between the inner faces (6 cm apart when open), at their height.
    assert!(site.width > 0.015 && site.width < 0.06, "{site:?}");
    assert!(site.axis[1].abs() > 0.99, "across the jaws: {site:?}");
    assert!((site.centre[2] - 0.035).abs() < 1e-3, "{site:?}");
}

/// A follower whose mimic coupling keeps it on a limit over its leader's whole range (a left
/// hand's palm joint with the right hand's sign) is named among the problems; one that leaves
/// its limits only over part of the range (it still moves) is not.
#[test]
fn a_mimic_follower_that_never_moves_is_a_problem() {
    let hand = |lower: &str, upper: &str| {
        format!(
            "<robot name=\"p\"><link name=\"palm\"/><link name=\"a\"/><link name=\"b\"/>\
             <joint name=\"opp\" type=\"revolute\"><parent link=\"palm\"/><child link=\"a\"/>\
             <axis xyz=\"0 0 1\"/><limit lower=\"0\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint>\
             <joint name=\"j5\" type=\"revolute\"><parent link=\"a\"/><child link=\"b\"/>\
             <origin xyz=\"0.05 0 0\"/><axis xyz=\"0 0 1\"/>\
             <limit lower=\"{lower}\" upper=\"{upper}\" effort=\"1\" velocity=\"1\"/>\
             <mimic joint=\"opp\"/></joint></robot>"
        )
    };
    let problems = |lower: &str, upper: &str| {
        let model = engine::urdf::load_str(
            &hand(lower, upper),
            Path::new("p.urdf"),
            Path::new("."),
            &Default::default(),
        )
        .unwrap();
        linkage::pinned_followers(&model)
    };
    let pinned = problems("-1", "0");
    assert_eq!(pinned.len(), 1, "{pinned:?}");
    assert!(
        pinned[0].starts_with("joint `j5` never moves: its mimic coupling (1 × `opp`)")
            && pinned[0].ends_with("so it rests at 0"),
        "{pinned:?}"
    );
    assert_eq!(problems("-1", "0.5"), Vec::<String>::new());
    assert_eq!(problems("0", "1"), Vec::<String>::new());
}
