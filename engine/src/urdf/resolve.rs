//! Mesh URI resolution.
//!
//! Rules (see DESIGN.md, "Hands for testing"):
//! - a plain path is relative to the URDF's folder (absolute paths are taken as they are);
//! - `file://PATH` is `PATH` (relative `file://` paths are taken relative to the URDF);
//! - `package:///REST` is `REST` relative to the URDF's folder;
//! - `package://NAME/REST`: first the caller's override map (`NAME` → folder), then walking up
//!   from the URDF's folder, the first folder that is named `NAME`, holds a `package.xml` whose
//!   `<name>` is `NAME`, or has a child folder `NAME` (checked in that order at each level).

use std::collections::HashMap;
use std::path::{Path, PathBuf};

/// Resolves `uri` for a URDF in `urdf_dir`.
///
/// Returns `Ok(path)` when a candidate file exists, otherwise `Err(candidate)` with the best
/// path that was tried (if one could be formed) so the error can say where it looked.
pub fn resolve_mesh_uri(
    uri: &str,
    urdf_dir: &Path,
    overrides: &HashMap<String, PathBuf>,
) -> Result<PathBuf, Option<PathBuf>> {
    let candidate = candidate_path(uri, urdf_dir, overrides);
    match candidate {
        Some(p) if p.is_file() => Ok(p),
        other => Err(other),
    }
}

fn candidate_path(
    uri: &str,
    urdf_dir: &Path,
    overrides: &HashMap<String, PathBuf>,
) -> Option<PathBuf> {
    if let Some(rest) = uri.strip_prefix("package://") {
        if let Some(rel) = rest.strip_prefix('/') {
            return Some(urdf_dir.join(rel));
        }
        let (name, rel) = rest.split_once('/').unwrap_or((rest, ""));
        if let Some(dir) = overrides.get(name) {
            return Some(dir.join(rel));
        }
        return find_package(name, urdf_dir).map(|d| d.join(rel));
    }
    if let Some(rest) = uri.strip_prefix("file://") {
        let p = Path::new(rest);
        return Some(if p.is_absolute() {
            p.to_path_buf()
        } else {
            urdf_dir.join(p)
        });
    }
    let p = Path::new(uri);
    Some(if p.is_absolute() {
        p.to_path_buf()
    } else {
        urdf_dir.join(p)
    })
}

/// Walks up from `start` looking for the folder of package `name`.
pub fn find_package(name: &str, start: &Path) -> Option<PathBuf> {
    let start = if start.as_os_str().is_empty() {
        Path::new(".")
    } else {
        start
    };
    let abs = start.canonicalize().unwrap_or_else(|_| start.to_path_buf());
    for dir in abs.ancestors() {
        if dir.file_name().is_some_and(|n| n == name) {
            return Some(dir.to_path_buf());
        }
        if package_xml_names(&dir.join("package.xml")).as_deref() == Some(name) {
            return Some(dir.to_path_buf());
        }
        let child = dir.join(name);
        if child.is_dir() {
            return Some(child);
        }
    }
    None
}

/// The `<name>` of a ROS `package.xml`, if the file exists and has one.
fn package_xml_names(path: &Path) -> Option<String> {
    let text =
        crate::file::read_text_bounded(path, "package.xml", crate::file::MAX_PACKAGE_XML_BYTES)
            .ok()?;
    let start = text.find("<name>")? + "<name>".len();
    let end = text[start..].find("</name>")? + start;
    Some(text[start..end].trim().to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn relative_package_and_file_uris() -> std::io::Result<()> {
        let tmp = tempfile::tempdir()?;
        let root = tmp.path();
        std::fs::create_dir_all(root.join("my_pkg/meshes"))?;
        std::fs::create_dir_all(root.join("other/urdf"))?;
        std::fs::create_dir_all(root.join("named/meshes"))?;
        std::fs::write(
            root.join("named/package.xml"),
            "<package><name>fancy</name></package>",
        )?;
        std::fs::write(root.join("my_pkg/meshes/a.stl"), "x")?;
        std::fs::write(root.join("named/meshes/b.stl"), "x")?;
        std::fs::write(root.join("other/urdf/c.stl"), "x")?;
        let none = HashMap::new();
        let urdf_dir = root.join("my_pkg/urdf");
        std::fs::create_dir_all(&urdf_dir)?;
        // package://NAME found by walking up to a folder named NAME.
        let p = resolve_mesh_uri("package://my_pkg/meshes/a.stl", &urdf_dir, &none);
        assert!(p.is_ok(), "{p:?}");
        // package:/// is relative to the URDF.
        let d = root.join("other/urdf");
        assert!(resolve_mesh_uri("package:///c.stl", &d, &none).is_ok());
        // plain relative path and file://
        assert!(resolve_mesh_uri("c.stl", &d, &none).is_ok());
        let abs = format!("file://{}", root.join("other/urdf/c.stl").display());
        assert!(resolve_mesh_uri(&abs, root, &none).is_ok());
        // package.xml naming the package.
        let nd = root.join("named/deep");
        std::fs::create_dir_all(&nd)?;
        assert!(resolve_mesh_uri("package://fancy/meshes/b.stl", &nd, &none).is_ok());
        // sibling folder named like the package.
        assert!(resolve_mesh_uri("package://my_pkg/meshes/a.stl", root, &none).is_ok());
        // override map.
        let mut ov = HashMap::new();
        ov.insert("zzz".to_string(), root.join("named"));
        assert!(resolve_mesh_uri("package://zzz/meshes/b.stl", root, &ov).is_ok());
        // missing file reports where it looked.
        let miss = resolve_mesh_uri("meshes/none.stl", &d, &none);
        assert_eq!(miss, Err(Some(d.join("meshes/none.stl"))));
        Ok(())
    }
}
