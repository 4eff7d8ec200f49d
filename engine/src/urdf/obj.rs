//! Wavefront OBJ through `tobj`: any mix of `v`/`vt`/`vn` and `o`/`g` objects, n-gons
//! triangulated, one part per object and material, MTL diffuse colours. Every line is checked
//! first, so an error names the line and what is wrong with it.

use std::io::BufReader;
use std::path::Path;

use crate::model::MeshPart;

/// The parts of the OBJ file `path` whose contents are `bytes`; materials are read from the
/// `mtllib` files beside it (a missing or broken one only loses the colours).
pub fn load_obj(bytes: &[u8], path: &Path) -> Result<Vec<MeshPart>, String> {
    let options = tobj::LoadOptions {
        triangulate: true,
        single_index: true,
        ignore_points: true,
        ignore_lines: true,
    };
    // `tobj` passes over some malformed lines (a vertex with a word for a coordinate): check
    // every line first, so nothing is silently dropped.
    if let Some(e) = locate(bytes, path) {
        return Err(e);
    }
    let dir = path.parent().unwrap_or(Path::new("."));
    let (models, materials) = tobj::load_obj_buf(&mut BufReader::new(bytes), &options, |mtl| {
        tobj::load_mtl(dir.join(mtl))
    })
    .map_err(|e| format!("{}: {e}", file(path)))?;
    let materials = materials.unwrap_or_default();
    let mut parts = Vec::with_capacity(models.len());
    for m in models {
        let mesh = m.mesh;
        let vertices: Vec<[f32; 3]> = mesh
            .positions
            .chunks_exact(3)
            .map(|c| [c[0], c[1], c[2]])
            .collect();
        let n = vertices.len() as u32;
        if let Some(bad) = mesh.indices.iter().find(|&&i| i >= n) {
            return Err(format!(
                "{}: object `{}` has a face index {bad} beyond its {n} vertices",
                file(path),
                m.name
            ));
        }
        let triangles = mesh
            .indices
            .chunks_exact(3)
            .map(|c| [c[0], c[1], c[2]])
            .collect();
        let color = mesh
            .material_id
            .and_then(|i| materials.get(i))
            .and_then(|mat| mat.diffuse)
            .map(|[r, g, b]| [r, g, b, 1.0]);
        parts.push(MeshPart {
            vertices,
            triangles,
            color,
        });
    }
    Ok(parts)
}

fn file(path: &Path) -> String {
    path.display().to_string()
}

/// The first line of an OBJ text that is malformed, as `file.obj:LINE: what is wrong`.
fn locate(bytes: &[u8], path: &Path) -> Option<String> {
    let text = String::from_utf8_lossy(bytes);
    let (mut v, mut vt, mut vn) = (0usize, 0usize, 0usize);
    for (i, line) in text.lines().enumerate() {
        let at = |what: String| Some(format!("{}:{}: {what}", file(path), i + 1));
        let mut words = line.split_whitespace();
        let Some(key) = words.next() else { continue };
        let numbers = |need: usize, what: &str| -> Option<String> {
            let vals: Vec<&str> = line.split_whitespace().skip(1).collect();
            if vals.len() < need {
                return Some(format!("`{what}` needs {need} numbers, has {}", vals.len()));
            }
            vals.iter()
                .find(|s| s.parse::<f32>().is_err())
                .map(|s| format!("`{what}`: `{s}` is not a number"))
        };
        match key {
            "v" => {
                if let Some(e) = numbers(3, "v") {
                    return at(e);
                }
                v += 1;
            }
            "vt" => {
                if let Some(e) = numbers(1, "vt") {
                    return at(e);
                }
                vt += 1;
            }
            "vn" => {
                if let Some(e) = numbers(3, "vn") {
                    return at(e);
                }
                vn += 1;
            }
            "f" => {
                let corners: Vec<&str> = words.collect();
                if corners.len() < 3 {
                    return at(format!("a face needs 3 corners, has {}", corners.len()));
                }
                for c in corners {
                    for (k, (part, count, what)) in c
                        .split('/')
                        .zip([(v, "v"), (vt, "vt"), (vn, "vn")])
                        .map(|(p, (n, w))| (p, n, w))
                        .enumerate()
                    {
                        if part.is_empty() && k > 0 {
                            continue;
                        }
                        let ok = part.parse::<i64>().is_ok_and(|ix| {
                            let n = count as i64;
                            (ix > 0 && ix <= n) || (ix < 0 && -ix <= n)
                        });
                        if !ok {
                            return at(format!(
                                "face corner `{c}`: `{what}` index `{part}` is not one of the \
                                 {count} `{what}` lines so far"
                            ));
                        }
                    }
                }
            }
            _ => {}
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    fn load(text: &str) -> Result<Vec<MeshPart>, String> {
        load_obj(text.as_bytes(), Path::new("hand.obj"))
    }

    #[test]
    fn several_objects_with_texture_and_normal_indices_unlike_the_vertices() {
        // Blender-style: two objects, `vt`/`vn` counts unlike `v`, v/vt/vn corners.
        let parts = load(
            "o a\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nvt 1 1\nvn 0 0 1\n\
             f 1/1/1 2/2/1 3/3/1\n\
             o b\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\nvt 0.5 0.5\nvn 0 0 -1\n\
             f 4/5/2 5/4/2 6/3/2 7/2/2\n",
        )
        .unwrap();
        assert_eq!(parts.len(), 2);
        assert_eq!(parts[0].triangles.len(), 1);
        assert_eq!(parts[1].triangles.len(), 2, "the quad is triangulated");
        for p in &parts {
            let n = p.vertices.len() as u32;
            assert!(p.triangles.iter().flatten().all(|&i| i < n));
        }
        let top = parts[1].vertices.iter().fold(0.0f32, |m, v| m.max(v[2]));
        assert_eq!(top, 1.0);
    }

    #[test]
    fn an_n_gon_and_position_only_faces() {
        let parts = load("v 0 0 0\nv 1 0 0\nv 2 1 0\nv 1 2 0\nv 0 1 0\nf 1 2 3 4 5\n").unwrap();
        assert_eq!(parts[0].triangles.len(), 3);
    }

    #[test]
    fn a_bad_line_is_named_with_what_is_wrong() {
        let e = load("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n").unwrap_err();
        assert!(e.starts_with("hand.obj:4:") && e.contains("`9`"), "{e}");
        let e = load("v 0 0 zero\n").unwrap_err();
        assert!(e.starts_with("hand.obj:1:") && e.contains("zero"), "{e}");
        let e = load("v 0 0 0\nv 1 0 0\nf 1 2\n").unwrap_err();
        assert!(
            e.starts_with("hand.obj:3:") && e.contains("3 corners"),
            "{e}"
        );
    }
}
