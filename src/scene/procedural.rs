//! Tessellated shapes whose tessellation is a parameter (a subdivided plane, a height
//! grid, an open tube) and meshes written out in a scene file (vertices and faces).
//!
//! Like [`super::shapes`], every generator winds its triangles counter-clockwise as seen
//! from the side its normals point to. The plane and the tube have exact normals; the
//! grid and inline meshes without normals get computed ones
//! ([`compute_normals`](super::normals::compute_normals)) from the caller.

use super::types::{Mesh, PolygonRecorder};
use glam::Vec3;
use std::f32::consts::TAU;

/// A `width × depth` rectangle in the XZ plane, centred at the origin and facing +Y, of
/// `cells_x × cells_z` quads (each at least 1), with the height `profile[i]` at vertex
/// column `i` along X (`cells_x + 1` values; all 0 without one). Every quad is split into
/// two triangles along alternating diagonals (by the parity of its column + row), so that
/// each interior vertex has the same triangle area on both sides and a computed vertex
/// normal is the average of its quads' normals. Normals are +Y (recompute them for a
/// profile). Material index 0.
pub fn grid(width: f32, depth: f32, cells: [u32; 2], profile: Option<&[f32]>) -> Mesh {
    let [nx, nz] = [cells[0].max(1), cells[1].max(1)];
    let columns = nx + 1;
    let mut positions = Vec::with_capacity((columns * (nz + 1)) as usize);
    for k in 0..=nz {
        let z = -0.5 * depth + depth * k as f32 / nz as f32;
        for i in 0..=nx {
            let x = -0.5 * width + width * i as f32 / nx as f32;
            let y = profile
                .and_then(|p| p.get(i as usize))
                .copied()
                .unwrap_or(0.0);
            positions.push(Vec3::new(x, y, z));
        }
    }
    let index = |i: u32, k: u32| k * columns + i;
    let mut triangles = Vec::with_capacity((2 * nx * nz) as usize);
    for k in 0..nz {
        for i in 0..nx {
            // a = (i, k), b = (i, k + 1), c = (i + 1, k + 1), d = (i + 1, k): counter-
            // clockwise seen from +Y.
            let (a, b, c, d) = (
                index(i, k),
                index(i, k + 1),
                index(i + 1, k + 1),
                index(i + 1, k),
            );
            if (i + k) % 2 == 0 {
                triangles.extend([[a, b, c], [a, c, d]]);
            } else {
                triangles.extend([[a, b, d], [b, c, d]]);
            }
        }
    }
    Mesh {
        name: "grid".to_string(),
        normals_object: vec![Vec3::Y; positions.len()],
        positions_object: positions,
        triangles,
        material: 0,
        colors_object: None,
        uvs_object: None,
        polygons: None,
    }
}

/// A square of side `size` in the XZ plane facing +Y, of `subdivisions × subdivisions`
/// quads, with exact normals. Material index 0.
pub fn subdivided_plane(size: f32, subdivisions: u32) -> Mesh {
    let mut mesh = grid(size, size, [subdivisions, subdivisions], None);
    mesh.name = "plane".to_string();
    mesh
}

/// An open tube (no caps) of `radius` and `length` along the Y axis, centred at the
/// origin, of `segments` flat facets around it (at least 3), with exact outward normals.
/// Vertex column `j` is at the angle `φ = 2π j / segments` from +Z towards +X (as in
/// [`uv_sphere`](super::shapes::uv_sphere)); the seam column is duplicated, at the first
/// column's positions. Material 0.
pub fn tube(radius: f32, length: f32, segments: u32) -> Mesh {
    let segments = segments.max(3);
    let columns = segments + 1;
    let mut positions = Vec::with_capacity(2 * columns as usize);
    let mut normals = Vec::with_capacity(positions.capacity());
    for y in [0.5 * length, -0.5 * length] {
        for j in 0..=segments {
            // The seam column is the first again, bit for bit (as the UV sphere's: sin(TAU)
            // in f32 is not 0, and the seam would be a crack 1.7e-7 wide).
            let phi = TAU * (j % segments) as f32 / segments as f32;
            let (sin_p, cos_p) = phi.sin_cos();
            let n = Vec3::new(sin_p, 0.0, cos_p);
            positions.push(Vec3::new(radius * sin_p, y, radius * cos_p));
            normals.push(n);
        }
    }
    let mut triangles = Vec::with_capacity(2 * segments as usize);
    for j in 0..segments {
        // a: top left, b: bottom left, c: bottom right, d: top right, seen from outside.
        let (a, b, c, d) = (j, columns + j, columns + j + 1, j + 1);
        triangles.extend([[a, b, c], [a, c, d]]);
    }
    Mesh {
        name: "tube".to_string(),
        positions_object: positions,
        normals_object: normals,
        triangles,
        material: 0,
        colors_object: None,
        uvs_object: None,
        polygons: None,
    }
}

/// Why an inline mesh was refused, with the key it concerns (relative to the `[[mesh]]`).
#[derive(Clone, Debug, PartialEq)]
pub struct InlineMeshError {
    pub key: String,
    pub message: String,
}

fn inline_error(key: impl Into<String>, message: impl Into<String>) -> InlineMeshError {
    InlineMeshError {
        key: key.into(),
        message: message.into(),
    }
}

/// A mesh from a scene file's `vertices`, optional `normals` (one per vertex, non-zero;
/// normalized here) and `faces` (vertex indices counter-clockwise seen from the front,
/// at least three each). A face of more than three vertices becomes a fan of triangles
/// from its first vertex. Without normals, the mesh's normals are +Z placeholders for
/// the caller to compute. Material index 0.
pub fn inline_mesh(
    vertices: &[[f32; 3]],
    normals: Option<&[[f32; 3]]>,
    faces: &[Vec<u32>],
) -> Result<Mesh, InlineMeshError> {
    if vertices.is_empty() {
        return Err(inline_error("vertices", "must not be empty"));
    }
    if faces.is_empty() {
        return Err(inline_error("faces", "must not be empty"));
    }
    let positions: Vec<Vec3> = vertices.iter().map(|&v| Vec3::from(v)).collect();
    if let Some(k) = positions.iter().position(|p| !p.is_finite()) {
        return Err(inline_error(
            format!("vertices[{k}]"),
            format!("must be finite (got {})", positions[k]),
        ));
    }
    let normals_object = match normals {
        None => vec![Vec3::Z; positions.len()],
        Some(ns) => {
            if ns.len() != positions.len() {
                return Err(inline_error(
                    "normals",
                    format!(
                        "has {} entries for {} vertices (give one per vertex)",
                        ns.len(),
                        positions.len()
                    ),
                ));
            }
            let mut out = Vec::with_capacity(ns.len());
            for (k, &n) in ns.iter().enumerate() {
                let n = Vec3::from(n);
                match n.try_normalize() {
                    Some(unit) if n.is_finite() => out.push(unit),
                    _ => {
                        return Err(inline_error(
                            format!("normals[{k}]"),
                            format!("must be finite and non-zero (got {n})"),
                        ))
                    }
                }
            }
            out
        }
    };
    let mut triangles = Vec::new();
    let mut polygons = PolygonRecorder::default();
    for (f, face) in faces.iter().enumerate() {
        if face.len() < 3 {
            return Err(inline_error(
                format!("faces[{f}]"),
                format!("needs at least 3 vertex indices (got {})", face.len()),
            ));
        }
        if let Some(&bad) = face.iter().find(|&&v| v as usize >= positions.len()) {
            return Err(inline_error(
                format!("faces[{f}]"),
                format!(
                    "vertex index {bad} is out of range (the mesh has {} vertices, 0..{})",
                    positions.len(),
                    positions.len() - 1
                ),
            ));
        }
        // Faces of more than three corners are kept as polygons (RULES §8).
        polygons.push(face, &mut triangles);
    }
    Ok(Mesh {
        name: "inline".to_string(),
        positions_object: positions,
        normals_object,
        triangles,
        material: 0,
        colors_object: None,
        uvs_object: None,
        polygons: polygons.finish(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn face_normal(mesh: &Mesh, t: [u32; 3]) -> Vec3 {
        let p = |i: u32| mesh.positions_object[i as usize];
        (p(t[1]) - p(t[0])).cross(p(t[2]) - p(t[0]))
    }

    #[test]
    fn grid_faces_up_with_alternating_diagonals() {
        let mesh = grid(4.0, 2.0, [4, 2], None);
        assert_eq!(mesh.positions_object.len(), 5 * 3);
        assert_eq!(mesh.triangles.len(), 2 * 4 * 2);
        let mut area = 0.0;
        for &t in &mesh.triangles {
            let n = face_normal(&mesh, t);
            assert!((n.normalize() - Vec3::Y).length() < 1e-6, "{t:?}");
            area += 0.5 * n.length();
        }
        assert!((area - 8.0).abs() < 1e-5, "{area}");
        // Neighbouring quads use different diagonals.
        assert_eq!(mesh.triangles[..2], [[0, 5, 6], [0, 6, 1]]);
        assert_eq!(mesh.triangles[2], [1, 6, 2]);
    }

    #[test]
    fn corrugated_grid_has_vertical_smooth_normals_inside() {
        let profile = [0.0, 0.5, 0.0, 0.5, 0.0];
        let mut mesh = grid(4.0, 1.0, [4, 1], Some(&profile));
        crate::scene::normals::compute_normals(&mut mesh, None);
        // Interior columns (1..=3): both neighbouring facets weigh the same.
        for k in 0..2 {
            for i in 1..4 {
                let n = mesh.normals_object[k * 5 + i];
                assert!((n - Vec3::Y).length() < 1e-6, "vertex ({i}, {k}): {n}");
            }
        }
    }

    #[test]
    fn subdivided_plane_and_tube() {
        let plane = subdivided_plane(2.0, 3);
        assert_eq!(plane.triangles.len(), 18);
        assert_eq!(plane.name, "plane");
        let tube = tube(0.5, 3.0, 8);
        assert_eq!(tube.triangles.len(), 16);
        for (p, n) in tube.positions_object.iter().zip(&tube.normals_object) {
            assert!((Vec3::new(p.x, 0.0, p.z) * 2.0 - *n).length() < 1e-6);
            assert!((p.y.abs() - 1.5).abs() < 1e-6);
        }
        for &t in &tube.triangles {
            let n = face_normal(&tube, t);
            let c: Vec3 = t.iter().map(|&i| tube.positions_object[i as usize]).sum();
            assert!(n.dot(Vec3::new(c.x, 0.0, c.z)) > 0.0, "{t:?} winds inward");
        }
        // The seam column (the last of each ring of 9) repeats the first, bit for bit: no crack.
        for ring in 0..2 {
            assert_eq!(
                tube.positions_object[ring * 9 + 8],
                tube.positions_object[ring * 9]
            );
        }
    }

    #[test]
    fn inline_mesh_fans_and_checks() {
        let v = [
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [1.0, 1.0, 0.0],
            [0.0, 1.0, 0.0],
        ];
        let mesh = inline_mesh(&v, None, &[vec![0, 1, 2, 3]]).expect("quad");
        assert_eq!(mesh.triangles, vec![[0, 1, 2], [0, 2, 3]]);
        let n = [[0.0, 0.0, 2.0]; 4];
        let mesh = inline_mesh(&v, Some(&n), &[vec![0, 1, 2]]).expect("normals");
        assert_eq!(mesh.normals_object, vec![Vec3::Z; 4]);
        let err = inline_mesh(&v, None, &[vec![0, 1, 2], vec![0, 2, 7]]).expect_err("range");
        assert_eq!(err.key, "faces[1]");
        assert!(err.message.contains("index 7 is out of range"), "{err:?}");
        let err = inline_mesh(&v, None, &[vec![0, 1]]).expect_err("short");
        assert_eq!(err.key, "faces[0]");
        let err = inline_mesh(&v, Some(&n[..3]), &[vec![0, 1, 2]]).expect_err("count");
        assert_eq!(err.key, "normals");
        let zero = [[0.0, 0.0, 1.0], [0.0; 3], [0.0, 0.0, 1.0], [0.0, 0.0, 1.0]];
        let err = inline_mesh(&v, Some(&zero), &[vec![0, 1, 2]]).expect_err("zero");
        assert_eq!(err.key, "normals[1]");
        assert!(inline_mesh(&[], None, &[vec![0, 1, 2]]).is_err());
    }
}
