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
