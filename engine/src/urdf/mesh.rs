//! Mesh file loading: STL and DAE through `mesh-loader`, OBJ (+MTL colours) through `tobj`
//! ([`super::obj`]), GLB/glTF through `gltf` (node transforms applied). URDF `scale` is applied
//! to every vertex.

use std::path::Path;

use rapier3d::glamx::Mat4;
use rapier3d::math::Vec3;

use crate::model::{MeshData, MeshPart};

/// Loads the mesh at `path` (at most [`crate::file::MAX_MESH_BYTES`]), scaling vertices by
/// `scale`. The error is a plain message; the caller wraps it with the URDF file and element.
pub fn load_mesh(path: &Path, scale: Vec3) -> Result<MeshData, String> {
    let format = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase)
        .unwrap_or_default();
    if !matches!(format.as_str(), "obj" | "stl" | "dae" | "glb" | "gltf") {
        return Err(format!("unsupported mesh format `{format}`"));
    }
    let bytes = crate::file::read_bounded(path, "mesh", crate::file::MAX_MESH_BYTES)
        .map_err(|e| bounded_read_message(&e))?;
    let mut parts = match format.as_str() {
        "obj" => super::obj::load_obj(&bytes, path)?,
        "stl" | "dae" => load_with_mesh_loader(&bytes, path, &format)?,
        "glb" | "gltf" => load_gltf(&bytes, path)?,
        other => return Err(format!("unsupported mesh format `{other}`")),
    };
    for part in &mut parts {
        for v in &mut part.vertices {
            *v = (Vec3::from_array(*v) * scale).to_array();
        }
    }
    parts.retain(|p| !p.vertices.is_empty());
    let n_vertices: usize = parts.iter().map(|p| p.vertices.len()).sum();
    if n_vertices == 0 {
        return Err("mesh has no vertices".into());
    }
    if parts
        .iter()
        .flat_map(|p| &p.vertices)
        .any(|v| v.iter().any(|c| !c.is_finite()))
    {
        return Err("mesh has non-finite vertex coordinates".into());
    }
    Ok(MeshData {
        path: path.to_path_buf(),
        format,
        parts,
    })
}

/// The message of a [`crate::file::read_bounded`] error without the path (the caller's
/// [`crate::Error::BadMesh`] names the mesh file).
fn bounded_read_message(e: &crate::Error) -> String {
    match e {
        crate::Error::Io { source, .. } => source.to_string(),
        crate::Error::FileTooLarge { limit, .. } => format!(
            "the file is larger than {} (the limit for a mesh)",
            crate::file::human_bytes(*limit)
        ),
        other => other.to_string(),
    }
}

fn load_with_mesh_loader(bytes: &[u8], path: &Path, format: &str) -> Result<Vec<MeshPart>, String> {
    let loader = mesh_loader::Loader::default();
    let scene = match format {
        "stl" => loader.load_stl_from_slice(bytes, path),
        _ => loader.load_collada_from_slice(bytes, path),
    }
    .map_err(|e| e.to_string())?;
    let mut parts = Vec::with_capacity(scene.meshes.len());
    for (i, mesh) in scene.meshes.into_iter().enumerate() {
        let color = scene.materials.get(i).and_then(|m| m.color.diffuse);
        let n = mesh.vertices.len() as u32;
        if mesh.faces.iter().flatten().any(|&ix| ix >= n) {
            return Err(format!("mesh part {i} has a face index out of range"));
        }
        parts.push(MeshPart {
            vertices: mesh.vertices,
            triangles: mesh.faces,
            color,
        });
    }
    Ok(parts)
}

fn load_gltf(bytes: &[u8], path: &Path) -> Result<Vec<MeshPart>, String> {
    let gltf = gltf::Gltf::from_slice(bytes).map_err(|e| e.to_string())?;
    let dir = path.parent().unwrap_or(Path::new("."));
    let mut buffers: Vec<Vec<u8>> = Vec::new();
    for buffer in gltf.document.buffers() {
        let data = match buffer.source() {
            gltf::buffer::Source::Bin => gltf.blob.clone().ok_or("GLB has no binary chunk")?,
            gltf::buffer::Source::Uri(uri) if !uri.starts_with("data:") => {
                crate::file::read_bounded(
                    &dir.join(uri),
                    "glTF buffer",
                    crate::file::MAX_MESH_BYTES,
                )
                .map_err(|e| format!("buffer {uri}: {}", bounded_read_message(&e)))?
            }
            gltf::buffer::Source::Uri(_) => return Err("embedded data: URIs not supported".into()),
        };
        buffers.push(data);
    }
    let scene = gltf
        .document
        .default_scene()
        .or_else(|| gltf.document.scenes().next())
        .ok_or("glTF has no scene")?;
    let mut parts = Vec::new();
    let mut stack: Vec<(gltf::Node<'_>, Mat4)> =
        scene.nodes().map(|n| (n, Mat4::IDENTITY)).collect();
    // Depth-first over the node tree, accumulating node transforms.
    while let Some((node, parent)) = stack.pop() {
        let world = parent * Mat4::from_cols_array_2d(&node.transform().matrix());
        if let Some(mesh) = node.mesh() {
            for prim in mesh.primitives() {
                if prim.mode() != gltf::mesh::Mode::Triangles {
                    continue;
                }
                let reader = prim.reader(|b| buffers.get(b.index()).map(Vec::as_slice));
                let Some(positions) = reader.read_positions() else {
                    continue;
                };
                let vertices: Vec<[f32; 3]> = positions
                    .map(|p| world.transform_point3(Vec3::from_array(p)).to_array())
                    .collect();
                let n = vertices.len() as u32;
                let flat: Vec<u32> = match reader.read_indices() {
                    Some(ix) => ix.into_u32().collect(),
                    None => (0..n).collect(),
                };
                if flat.iter().any(|&i| i >= n) {
                    return Err("glTF primitive index out of range".into());
                }
                let triangles = flat.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect();
                let color = Some(prim.material().pbr_metallic_roughness().base_color_factor());
                parts.push(MeshPart {
                    vertices,
                    triangles,
                    color,
                });
            }
        }
        for child in node.children() {
            stack.push((child, world));
        }
    }
    Ok(parts)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ascii_stl_with_scale() -> std::io::Result<()> {
        let tmp = tempfile::tempdir()?;
        let p = tmp.path().join("t.stl");
        std::fs::write(
            &p,
            "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\n\
             endloop\nendfacet\nendsolid t\n",
        )?;
        let m = load_mesh(&p, Vec3::splat(0.001)).map_err(std::io::Error::other)?;
        assert_eq!(m.format, "stl");
        let max = m.all_vertices().fold(0.0f32, |a, v| a.max(v.x));
        assert!((max - 0.001).abs() < 1e-9);
        Ok(())
    }

    #[test]
    fn obj_with_mtl_colour() -> std::io::Result<()> {
        let tmp = tempfile::tempdir()?;
        std::fs::write(tmp.path().join("t.mtl"), "newmtl red\nKd 1 0 0\n")?;
        let p = tmp.path().join("t.obj");
        std::fs::write(
            &p,
            "mtllib t.mtl\nusemtl red\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
        )?;
        let m = load_mesh(&p, Vec3::ONE).map_err(std::io::Error::other)?;
        assert_eq!(m.parts.len(), 1);
        let c = m.parts[0].color.unwrap_or_default();
        assert!((c[0] - 1.0).abs() < 1e-6 && c[1].abs() < 1e-6, "{c:?}");
        Ok(())
    }

    #[test]
    fn collada_triangle() -> std::io::Result<()> {
        let tmp = tempfile::tempdir()?;
        let p = tmp.path().join("t.dae");
        std::fs::write(&p, DAE)?;
        let m = load_mesh(&p, Vec3::splat(2.0)).map_err(std::io::Error::other)?;
        assert_eq!(m.format, "dae");
        assert_eq!(m.parts.iter().map(|p| p.triangles.len()).sum::<usize>(), 1);
        let max = m.all_vertices().fold(0.0f32, |a, v| a.max(v.y));
        assert!((max - 2.0).abs() < 1e-6, "scale applied: {max}");
        Ok(())
    }

    const DAE: &str = r##"<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><up_axis>Z_UP</up_axis></asset>
  <library_geometries>
    <geometry id="g"><mesh>
      <source id="p"><float_array id="pa" count="9">0 0 0 1 0 0 0 1 0</float_array>
        <technique_common><accessor source="#pa" count="3" stride="3">
          <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
        </accessor></technique_common></source>
      <vertices id="v"><input semantic="POSITION" source="#p"/></vertices>
      <triangles count="1"><input semantic="VERTEX" source="#v" offset="0"/><p>0 1 2</p></triangles>
    </mesh></geometry>
  </library_geometries>
  <library_visual_scenes><visual_scene id="s"><node id="n">
    <instance_geometry url="#g"/></node></visual_scene></library_visual_scenes>
  <scene><instance_visual_scene url="#s"/></scene>
</COLLADA>
"##;

    #[test]
    fn garbage_is_an_error() -> std::io::Result<()> {
        let tmp = tempfile::tempdir()?;
        let p = tmp.path().join("bad.glb");
        std::fs::write(&p, b"not a glb at all")?;
        assert!(load_mesh(&p, Vec3::ONE).is_err());
        Ok(())
    }
}
