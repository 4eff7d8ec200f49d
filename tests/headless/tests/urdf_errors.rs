//! Malformed URDFs give one clear error naming the file and the element, never a panic.

#![allow(clippy::unwrap_used, clippy::expect_used)] // test code: a panic is a failure report

use std::path::{Path, PathBuf};

use engine::Error;
use engine::urdf::{LoadOptions, load_file};

const LINK: &str = r#"<link name="NAME"><inertial><mass value="0.1"/><inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial></link>"#;

fn link(name: &str) -> String {
    LINK.replace("NAME", name)
}

fn joint(name: &str, parent: &str, child: &str, extra: &str) -> String {
    format!(
        r#"<joint name="{name}" type="revolute"><parent link="{parent}"/><child link="{child}"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/>{extra}</joint>"#
    )
}

fn write(dir: &Path, name: &str, body: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(
        &p,
        format!("<?xml version=\"1.0\"?>\n<robot name=\"t\">{body}</robot>\n"),
    )
    .expect("write urdf");
    p
}

/// Loads `path`, expects an error, and checks it names the file and `element`.
fn expect_error(path: &Path, element: &str) -> Error {
    let err = match load_file(path, &LoadOptions::default()) {
        Ok(_) => panic!("{} loaded but should not", path.display()),
        Err(e) => e,
    };
    let msg = err.to_string();
    let file = path.file_name().and_then(|f| f.to_str()).unwrap_or("");
    assert!(msg.contains(file), "error does not name the file: {msg}");
    assert!(
        msg.contains(element),
        "error does not name `{element}`: {msg}"
    );
    println!("{msg}");
    err
}

#[test]
fn bad_xml() {
    let tmp = tempfile::tempdir().expect("tmp");
    let p = tmp.path().join("bad_xml.urdf");
    std::fs::write(&p, "<robot name=\"t\"><link name=\"a\"></robot").expect("write");
    let e = expect_error(&p, "malformed URDF");
    assert!(matches!(e, Error::Xml { .. }), "{e:?}");
    let p = tmp.path().join("mismatched.urdf");
    std::fs::write(&p, "<robot name=\"t\">\n  <link name=\"a\">\n</robot>\n").expect("write");
    let e = expect_error(&p, "link");
    assert!(e.to_string().contains("3:"), "no line number: {e}");
}

#[test]
fn unknown_parent_and_child_links() {
    let tmp = tempfile::tempdir().expect("tmp");
    let body = format!("{}{}{}", link("a"), link("b"), joint("j1", "nope", "b", ""));
    let p = write(tmp.path(), "unknown_parent.urdf", &body);
    let e = expect_error(&p, "joint \"j1\"");
    assert!(
        e.to_string().contains("unknown parent link \"nope\""),
        "{e}"
    );
    let body = format!(
        "{}{}{}",
        link("a"),
        link("b"),
        joint("j2", "a", "ghost", "")
    );
    let p = write(tmp.path(), "unknown_child.urdf", &body);
    let e = expect_error(&p, "joint \"j2\"");
    assert!(
        e.to_string().contains("unknown child link \"ghost\""),
        "{e}"
    );
}

#[test]
fn cycles() {
    let tmp = tempfile::tempdir().expect("tmp");
    // Every link has a parent: no root.
    let body = format!(
        "{}{}{}{}",
        link("a"),
        link("b"),
        joint("ab", "a", "b", ""),
        joint("ba", "b", "a", "")
    );
    let p = write(tmp.path(), "cycle.urdf", &body);
    let e = expect_error(&p, "joint \"");
    assert!(e.to_string().contains("cycle"), "{e}");
    // A root plus a detached loop.
    let body = format!(
        "{}{}{}{}{}{}",
        link("r"),
        link("a"),
        link("b"),
        joint("ra", "r", "a", ""),
        joint("ab", "a", "b", ""),
        joint("bb", "b", "b", "")
    );
    let p = write(tmp.path(), "self_loop.urdf", &body);
    let e = expect_error(&p, "joint \"bb\"");
    assert!(e.to_string().contains("cycle"), "{e}");
    // A link with two parents.
    let body = format!(
        "{}{}{}{}{}",
        link("r"),
        link("a"),
        link("b"),
        joint("ra", "r", "a", ""),
        joint("rb", "r", "a", "")
    );
    let p = write(tmp.path(), "two_parents.urdf", &body);
    expect_error(&p, "joint \"rb\"");
}

#[test]
fn two_roots() {
    let tmp = tempfile::tempdir().expect("tmp");
    let body = format!("{}{}{}", link("a"), link("b"), link("c"));
    let p = write(tmp.path(), "roots.urdf", &body);
    let e = expect_error(&p, "link \"a\"");
    assert!(e.to_string().contains("root links"), "{e}");
}

#[test]
fn nan_and_inf_numbers() {
    let tmp = tempfile::tempdir().expect("tmp");
    let body = format!(
        "{}{}{}",
        link("a"),
        link("b"),
        joint("j", "a", "b", r#"<origin xyz="NaN 0 0" rpy="0 0 0"/>"#)
    );
    let p = write(tmp.path(), "nan.urdf", &body);
    let e = expect_error(&p, "joint \"j\"");
    assert!(e.to_string().contains("origin xyz"), "{e}");
    let body = format!("{}{}", link("a"), link("b"))
        + &joint("j", "a", "b", "").replace(r#"lower="-1""#, r#"lower="-inf""#);
    let p = write(tmp.path(), "inf.urdf", &body);
    let e = expect_error(&p, "joint \"j\"");
    assert!(e.to_string().contains("limit"), "{e}");
    let body = r#"<link name="a"><inertial><mass value="inf"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>"#;
    let p = write(tmp.path(), "inf_mass.urdf", body);
    expect_error(&p, "link \"a\" inertial");
}

fn mesh_link(file: &str) -> String {
    format!(
        r#"<link name="m"><collision><geometry><mesh filename="{file}" scale="0.001 0.001 0.001"/></geometry></collision></link>"#
    )
}

#[test]
fn missing_mesh_file() {
    let tmp = tempfile::tempdir().expect("tmp");
    let p = write(
        tmp.path(),
        "missing_mesh.urdf",
        &mesh_link("meshes/nowhere.stl"),
    );
    let e = expect_error(&p, "link \"m\" collision 0");
    assert!(matches!(e, Error::MissingMesh { .. }), "{e:?}");
    assert!(e.to_string().contains("nowhere.stl"), "{e}");
    let p = write(
        tmp.path(),
        "missing_pkg.urdf",
        &mesh_link("package://no_such_pkg/x.stl"),
    );
    let e = expect_error(&p, "package://no_such_pkg/x.stl");
    assert!(matches!(e, Error::MissingMesh { .. }), "{e:?}");
}

#[test]
fn unreadable_mesh_file() {
    let tmp = tempfile::tempdir().expect("tmp");
    std::fs::write(
        tmp.path().join("broken.glb"),
        b"glTF\x02\x00\x00\x00garbage",
    )
    .expect("write");
    let p = write(tmp.path(), "bad_glb.urdf", &mesh_link("broken.glb"));
    let e = expect_error(&p, "broken.glb");
    assert!(matches!(e, Error::BadMesh { .. }), "{e:?}");
    std::fs::write(tmp.path().join("empty.obj"), "# nothing here\n").expect("write");
    let p = write(tmp.path(), "bad_obj.urdf", &mesh_link("empty.obj"));
    let e = expect_error(&p, "link \"m\" collision 0");
    assert!(matches!(e, Error::BadMesh { .. }), "{e:?}");
}

#[test]
fn a_blender_style_obj_loads_and_a_broken_one_names_its_line() {
    let tmp = tempfile::tempdir().expect("tmp");
    // Several objects, texture coordinates and normals whose counts differ from the vertices',
    // a quad and a pentagon: what a Blender export looks like.
    std::fs::write(
        tmp.path().join("blender.obj"),
        "mtllib blender.mtl\no palm\nusemtl grey\nv 0 0 0\nv 10 0 0\nv 10 10 0\nv 0 10 0\n\
         vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvt 0.5 0.5\nvn 0 0 1\nf 1/1/1 2/2/1 3/3/1 4/4/1\n\
         o pad\nv 0 0 5\nv 10 0 5\nv 12 5 5\nv 10 10 5\nv 0 10 5\nvn 0 0 -1\n\
         f 5//2 6//2 7//2 8//2 9//2\n",
    )
    .expect("write");
    std::fs::write(
        tmp.path().join("blender.mtl"),
        "newmtl grey\nKd 0.5 0.5 0.5\n",
    )
    .expect("write");
    let p = write(tmp.path(), "blender.urdf", &mesh_link("blender.obj"));
    let model = load_file(&p, &LoadOptions::default()).expect("a valid OBJ loads");
    let link = &model.links[0];
    let engine::model::Geometry::Mesh(mesh) = &link.collisions[0].geometry else {
        panic!("a mesh: {:?}", link.collisions[0].geometry);
    };
    assert_eq!(mesh.parts.len(), 2, "one part per object");
    let triangles: usize = mesh.parts.iter().map(|p| p.triangles.len()).sum();
    assert_eq!(
        triangles,
        2 + 3,
        "the quad and the pentagon are triangulated"
    );
    assert_eq!(mesh.parts[0].color, Some([0.5, 0.5, 0.5, 1.0]));
    let top = mesh.all_vertices().fold(0.0f32, |m, v| m.max(v.x));
    assert!((top - 0.012).abs() < 1e-6, "scaled: {top}");
    // A face corner pointing past the texture coordinates: the file, its line, the index.
    std::fs::write(
        tmp.path().join("broken.obj"),
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/1 2/2 3/3\n",
    )
    .expect("write");
    let p = write(tmp.path(), "broken_obj.urdf", &mesh_link("broken.obj"));
    let e = expect_error(&p, "broken.obj:5:");
    assert!(matches!(e, Error::BadMesh { .. }), "{e:?}");
    assert!(e.to_string().contains("`vt` index `2`"), "{e}");
}

#[test]
fn unknown_mimic_leader() {
    let tmp = tempfile::tempdir().expect("tmp");
    let body = format!(
        "{}{}{}",
        link("a"),
        link("b"),
        joint("j", "a", "b", r#"<mimic joint="ghost"/>"#)
    );
    let p = write(tmp.path(), "mimic.urdf", &body);
    expect_error(&p, "joint \"j\" mimic");
}

// ---- Bounded, honest inputs (#12 items 5 and 6) ----

/// A chain of `n` links (`l0` … `l{n-1}`) joined by revolute joints.
fn chain(n: usize) -> String {
    let mut body = String::with_capacity(n * 400);
    for i in 0..n {
        body.push_str(&link(&format!("l{i}")));
    }
    for i in 1..n {
        body.push_str(&joint(
            &format!("j{i}"),
            &format!("l{}", i - 1),
            &format!("l{i}"),
            r#"<origin xyz="0 0 0.01"/>"#,
        ));
    }
    body
}

#[test]
fn dev_zero_is_refused_not_read_to_the_end() {
    let p = Path::new("/dev/zero");
    if !p.exists() {
        return;
    }
    let e = load_file(p, &LoadOptions::default()).unwrap_err();
    assert!(matches!(e, Error::FileTooLarge { .. }), "{e:?}");
    assert!(e.to_string().contains("larger than 64 MiB"), "{e}");
}

#[test]
fn twenty_thousand_links_are_refused() {
    let tmp = tempfile::tempdir().expect("tmp");
    let p = write(tmp.path(), "chain20k.urdf", &chain(20_000));
    let e = expect_error(&p, "more than 10000 links");
    assert!(matches!(e, Error::TooMany { what: "links", .. }), "{e:?}");
}

#[test]
fn a_ten_thousand_link_chain_loads_and_is_refused_as_one_multibody() {
    let tmp = tempfile::tempdir().expect("tmp");
    let p = write(tmp.path(), "chain10k.urdf", &chain(10_000));
    let model = load_file(&p, &LoadOptions::default()).expect("10,000 links load");
    assert_eq!((model.links.len(), model.joints.len()), (10_000, 9_999));
    let e = match engine::Sim::new(&model, &engine::SimConfig::default()) {
        Ok(_) => panic!("a 9,999-joint multibody was built"),
        Err(e) => e,
    };
    assert!(matches!(e, Error::ChainTooLong { .. }), "{e:?}");
    let msg = e.to_string();
    assert!(
        msg.contains("chain10k.urdf") && msg.contains("more than 128"),
        "{msg}"
    );
}

#[test]
fn deep_nesting_is_an_error_not_a_stack_overflow() {
    let tmp = tempfile::tempdir().expect("tmp");
    let n = 200_000;
    let body = format!(
        "<link name=\"a\">{}{}</link>",
        "<x>".repeat(n),
        "</x>".repeat(n)
    );
    let p = write(tmp.path(), "deep.urdf", &body);
    let e = expect_error(&p, "nested more than 256");
    assert!(matches!(e, Error::TooDeep { line: 2, .. }), "{e:?}");
}

#[test]
fn misspelt_root_element() {
    let tmp = tempfile::tempdir().expect("tmp");
    let p = tmp.path().join("robt.urdf");
    std::fs::write(
        &p,
        "<?xml version=\"1.0\"?>\n<robt name=\"t\"><link name=\"a\"/></robt>\n",
    )
    .expect("write");
    let e = expect_error(&p, "root element is `<robt>`, expected `<robot>`");
    assert!(e.to_string().contains("robt.urdf:2:"), "{e}");
}

#[test]
fn huge_origin_is_an_error_naming_the_line() {
    let tmp = tempfile::tempdir().expect("tmp");
    let body = format!(
        "{}\n{}\n{}",
        link("a"),
        link("b"),
        joint("j", "a", "b", r#"<origin xyz="1e308 0 0" rpy="0 0 0"/>"#)
    );
    let p = write(tmp.path(), "far.urdf", &body);
    let e = expect_error(&p, "joint \"j\"");
    let msg = e.to_string();
    assert!(
        msg.contains("far.urdf:4:") && msg.contains("origin xyz"),
        "{msg}"
    );
    // Finite as f64 and within f32, but kilometres away: refused too.
    let body = format!(
        "{}{}{}",
        link("a"),
        link("b"),
        joint("j", "a", "b", r#"<origin xyz="0 5000 0"/>"#)
    );
    let p = write(tmp.path(), "km.urdf", &body);
    let e = expect_error(&p, "joint \"j\"");
    assert!(e.to_string().contains("beyond ±1000 m"), "{e}");
}

#[test]
fn negative_inertia_is_an_error_and_an_unphysical_one_a_warning() {
    let tmp = tempfile::tempdir().expect("tmp");
    let neg = LINK
        .replace("NAME", "a")
        .replace(r#"iyy="1e-5""#, r#"iyy="-1e-5""#);
    let p = write(tmp.path(), "neg_inertia.urdf", &neg);
    let e = expect_error(&p, "link \"a\" inertial");
    assert!(
        e.to_string().contains("inertia iyy = -0.00001 is negative"),
        "{e}"
    );
    let odd = LINK
        .replace("NAME", "a")
        .replace(r#"izz="1e-5""#, r#"izz="1e-3""#);
    let p = write(tmp.path(), "odd_inertia.urdf", &odd);
    let m = load_file(&p, &LoadOptions::default()).expect("loads with a warning");
    assert!(
        m.warnings
            .iter()
            .any(|w| w.contains("link \"a\" inertial") && w.contains("triangle inequality")),
        "{:?}",
        m.warnings
    );
}

#[test]
fn zero_mesh_scale_is_an_error() {
    let tmp = tempfile::tempdir().expect("tmp");
    let body = mesh_link("m.stl").replace("0.001 0.001 0.001", "1 0 1");
    let p = write(tmp.path(), "flat.urdf", &body);
    let e = expect_error(&p, "link \"m\" collision 0");
    assert!(
        e.to_string()
            .contains("mesh scale [1.0, 0.0, 1.0] has a zero component"),
        "{e}"
    );
}

#[test]
fn misspelt_elements_load_with_a_warning_naming_the_line() {
    let tmp = tempfile::tempdir().expect("tmp");
    let body = format!(
        "{}\n<link name=\"b\"><inertail><mass value=\"1\"/></inertail></link>\n<lnk name=\"c\"/>\n{}",
        link("a"),
        joint("j", "a", "b", "<orgin xyz=\"0 0 1\"/>")
    );
    let p = write(tmp.path(), "typo.urdf", &body);
    let m = load_file(&p, &LoadOptions::default()).expect("loads with warnings");
    let has = |needle: &str| m.warnings.iter().any(|w| w.contains(needle));
    assert!(
        has("line 3: link \"b\": unknown element `<inertail>`"),
        "{:?}",
        m.warnings
    );
    assert!(has("line 4: unknown element `<lnk>`"), "{:?}", m.warnings);
    assert!(
        has("line 5: joint \"j\": unknown element `<orgin>`"),
        "{:?}",
        m.warnings
    );
}

#[test]
fn a_mesh_over_256_mib_or_pointing_to_dev_zero_is_refused() {
    let tmp = tempfile::tempdir().expect("tmp");
    // A sparse file one byte over the limit: read up to the limit + 1, then refused.
    let big = std::fs::File::create(tmp.path().join("big.stl")).expect("create");
    big.set_len((256 << 20) + 1).expect("set_len");
    let p = write(tmp.path(), "big_mesh.urdf", &mesh_link("big.stl"));
    let e = expect_error(&p, "link \"m\" collision 0");
    assert!(matches!(e, Error::BadMesh { .. }), "{e:?}");
    assert!(e.to_string().contains("larger than 256 MiB"), "{e}");
    // Not a regular file: never read.
    if Path::new("/dev/zero").exists() {
        std::os::unix::fs::symlink("/dev/zero", tmp.path().join("zero.stl")).expect("symlink");
        let p = write(tmp.path(), "zero_mesh.urdf", &mesh_link("zero.stl"));
        let e = expect_error(&p, "link \"m\" collision 0");
        assert!(matches!(e, Error::MissingMesh { .. }), "{e:?}");
    }
}
