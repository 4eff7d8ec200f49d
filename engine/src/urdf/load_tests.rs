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
