//! Unit primitives (box, cylinder, sphere) as indexed triangle meshes, and the vertex format.

use bytemuck::{Pod, Zeroable};

/// A mesh vertex: position and normal in the mesh frame.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct Vertex {
    /// Position.
    pub pos: [f32; 3],
    /// Unit normal (zero for meshes without normals: the shader then uses face normals).
    pub normal: [f32; 3],
}

/// An indexed triangle mesh on the CPU.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct MeshGeometry {
    /// Vertices.
    pub vertices: Vec<Vertex>,
    /// Triangle indices (three per triangle).
    pub indices: Vec<u32>,
}

/// Segments around a cylinder or a sphere's equator.
const SEGMENTS: u32 = 24;
/// Rings from pole to pole of a sphere.
const RINGS: u32 = 12;

/// A unit cube centred at the origin (edge 1).
pub fn unit_box() -> MeshGeometry {
    let mut m = MeshGeometry::default();
    let faces: [([f32; 3], [f32; 3], [f32; 3]); 6] = [
        ([1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]),
        ([-1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, 1.0, 0.0]),
        ([0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]),
        ([0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]),
        ([0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]),
        ([0.0, 0.0, -1.0], [0.0, 1.0, 0.0], [1.0, 0.0, 0.0]),
    ];
    for (n, u, v) in faces {
        let base = m.vertices.len() as u32;
        for (a, b) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
            let pos = std::array::from_fn(|i| 0.5 * (n[i] + a * u[i] + b * v[i]));
            m.vertices.push(Vertex { pos, normal: n });
        }
        m.indices
            .extend_from_slice(&[base, base + 1, base + 2, base, base + 2, base + 3]);
    }
    m
}

/// A cylinder of radius 0.5 and length 1 along z, centred at the origin, with caps.
pub fn unit_cylinder() -> MeshGeometry {
    let mut m = MeshGeometry::default();
    let ring = |k: u32| {
        let a = std::f32::consts::TAU * k as f32 / SEGMENTS as f32;
        (a.cos(), a.sin())
    };
    for k in 0..=SEGMENTS {
        let (c, s) = ring(k);
        for z in [-0.5, 0.5] {
            m.vertices.push(Vertex {
                pos: [0.5 * c, 0.5 * s, z],
                normal: [c, s, 0.0],
            });
        }
    }
    for k in 0..SEGMENTS {
        let i = 2 * k;
        m.indices
            .extend_from_slice(&[i, i + 2, i + 3, i, i + 3, i + 1]);
    }
    for (z, nz) in [(-0.5f32, -1.0f32), (0.5, 1.0)] {
        let centre = m.vertices.len() as u32;
        m.vertices.push(Vertex {
            pos: [0.0, 0.0, z],
            normal: [0.0, 0.0, nz],
        });
        for k in 0..=SEGMENTS {
            let (c, s) = ring(k);
            m.vertices.push(Vertex {
                pos: [0.5 * c, 0.5 * s, z],
                normal: [0.0, 0.0, nz],
            });
        }
        for k in 0..SEGMENTS {
            let (a, b) = (centre + 1 + k, centre + 2 + k);
            if nz > 0.0 {
                m.indices.extend_from_slice(&[centre, a, b]);
            } else {
                m.indices.extend_from_slice(&[centre, b, a]);
            }
        }
    }
    m
}

/// A sphere of radius 0.5 centred at the origin.
pub fn unit_sphere() -> MeshGeometry {
    let mut m = MeshGeometry::default();
    for r in 0..=RINGS {
        let theta = std::f32::consts::PI * r as f32 / RINGS as f32;
        for k in 0..=SEGMENTS {
            let phi = std::f32::consts::TAU * k as f32 / SEGMENTS as f32;
            let n = [
                theta.sin() * phi.cos(),
                theta.sin() * phi.sin(),
                theta.cos(),
            ];
            m.vertices.push(Vertex {
                pos: n.map(|x| 0.5 * x),
                normal: n,
            });
        }
    }
    let row = SEGMENTS + 1;
    for r in 0..RINGS {
        for k in 0..SEGMENTS {
            let a = r * row + k;
            let b = a + row;
            m.indices.extend_from_slice(&[a, b, a + 1, a + 1, b, b + 1]);
        }
    }
    m
}

/// A mesh from loaded vertices and triangles; normals are left zero (the shader derives face
/// normals). Triangles with an out-of-range index are dropped.
pub fn from_triangles(vertices: &[[f32; 3]], triangles: &[[u32; 3]]) -> MeshGeometry {
    let n = vertices.len() as u32;
    MeshGeometry {
        vertices: vertices
            .iter()
            .map(|&pos| Vertex {
                pos,
                normal: [0.0; 3],
            })
            .collect(),
        indices: triangles
            .iter()
            .filter(|t| t.iter().all(|&i| i < n))
            .flatten()
            .copied()
            .collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check(m: &MeshGeometry) {
        assert_eq!(m.indices.len() % 3, 0);
        assert!(m.indices.iter().all(|&i| (i as usize) < m.vertices.len()));
        for v in &m.vertices {
            assert!(v.pos.iter().all(|x| x.abs() <= 0.5 + 1e-6));
        }
    }

    #[test]
    fn primitives_are_unit_sized_and_indexed() {
        for m in [unit_box(), unit_cylinder(), unit_sphere()] {
            check(&m);
            assert!(m.indices.len() >= 36);
        }
    }

    #[test]
    fn bad_triangles_are_dropped() {
        let m = from_triangles(&[[0.0; 3]; 3], &[[0, 1, 2], [0, 1, 7]]);
        assert_eq!(m.indices, vec![0, 1, 2]);
    }
}
