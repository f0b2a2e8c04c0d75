//! Vertex normals: computing them where a mesh file has none, and repairing bad ones.
//!
//! Computed normals are *area weighted*: a vertex's normal is the normalized sum of the
//! unnormalized cross products `(p1 − p0) × (p2 − p0)` of the faces that share it, so a
//! large face pulls harder than a small one. Vertices at exactly the same position are
//! *welded* for this (a mesh file may duplicate a position that has several texture
//! coordinates), so smooth shading shows no seams.
//!
//! With a crease angle, a face contributes to a corner's normal only when its face normal
//! is within the angle of the normal of the corner's own face; corners that end up with
//! different normals become separate vertices, which gives hard edges.

use super::types::Mesh;
use glam::Vec3;
use std::collections::HashMap;

/// The normal used when neither the faces around a vertex nor its own face give one.
pub const FALLBACK_NORMAL: Vec3 = Vec3::Z;

/// A hashable key of a position: identical coordinates give identical keys (`-0` = `+0`).
fn position_key(p: Vec3) -> [u32; 3] {
    // Adding 0.0 turns -0.0 into +0.0.
    [
        (p.x + 0.0).to_bits(),
        (p.y + 0.0).to_bits(),
        (p.z + 0.0).to_bits(),
    ]
}

/// For each vertex, the index of its weld group (vertices at the same position share one).
fn weld_by_position(positions: &[Vec3]) -> (Vec<u32>, usize) {
    let mut groups: HashMap<[u32; 3], u32> = HashMap::with_capacity(positions.len());
    let weld = positions
        .iter()
        .map(|&p| {
            let next = groups.len() as u32;
            *groups.entry(position_key(p)).or_insert(next)
        })
        .collect();
    (weld, groups.len())
}

/// Unnormalized face normal (twice the area, along the normal), zero for a degenerate
/// or non-finite triangle.
fn face_cross(positions: &[Vec3], t: [u32; 3]) -> Vec3 {
    let p = |k: usize| positions[t[k] as usize];
    let n = (p(1) - p(0)).cross(p(2) - p(0));
    if n.is_finite() {
        n
    } else {
        Vec3::ZERO
    }
}

/// Twice the vector area of a face (Newell's normal, summed as the fan
/// `Σ (p_k − p_0) × (p_k+1 − p_0)`; exactly [`face_cross`] for a triangle), zero when
/// degenerate or not finite.
pub fn face_vector(positions: &[Vec3], corners: &[u32]) -> Vec3 {
    if let [a, b, c] = *corners {
        return face_cross(positions, [a, b, c]);
    }
    let Some(&first) = corners.first() else {
        return Vec3::ZERO;
    };
    let p0 = positions[first as usize];
    let n: Vec3 = corners[1..]
        .windows(2)
        .map(|e| (positions[e[0] as usize] - p0).cross(positions[e[1] as usize] - p0))
        .sum();
    if n.is_finite() {
        n
    } else {
        Vec3::ZERO
    }
}

/// The faces of a mesh that normals are averaged over: its polygons when it keeps them
/// ([`Mesh::polygons`]), otherwise its triangles.
fn faces_of(mesh: &Mesh) -> Vec<&[u32]> {
    match &mesh.polygons {
        Some(p) => (0..p.count()).map(|f| p.corners_of(f)).collect(),
        None => mesh.triangles.iter().map(|t| &t[..]).collect(),
    }
}

/// `sum` normalized, or the fallback chain `face`, [`FALLBACK_NORMAL`]; never NaN.
fn normalize_or(sum: Vec3, face: Vec3) -> Vec3 {
    sum.try_normalize()
        .or_else(|| face.try_normalize())
        .unwrap_or(FALLBACK_NORMAL)
}

/// Smooth, area-weighted vertex normals (welded by position), one per position.
/// Triangle indices must be in range.
pub fn smooth_normals(positions: &[Vec3], triangles: &[[u32; 3]]) -> Vec<Vec3> {
    let faces: Vec<&[u32]> = triangles.iter().map(|t| &t[..]).collect();
    smooth_face_normals(positions, &faces)
}

/// Smooth vertex normals over faces of any corner count: each face adds its
/// [`face_vector`] (area-weighted) once to each of its corners.
pub fn smooth_face_normals(positions: &[Vec3], faces: &[&[u32]]) -> Vec<Vec3> {
    let (weld, group_count) = weld_by_position(positions);
    let mut sums = vec![Vec3::ZERO; group_count];
    // A face normal to fall back on per group, for vertices whose faces cancel out.
    let mut some_face = vec![Vec3::ZERO; group_count];
    for &f in faces {
        let n = face_vector(positions, f);
        for &v in f {
            let g = weld[v as usize] as usize;
            sums[g] += n;
            if some_face[g] == Vec3::ZERO {
                some_face[g] = n;
            }
        }
    }
    weld.iter()
        .map(|&g| normalize_or(sums[g as usize], some_face[g as usize]))
        .collect()
}

/// Replaces the mesh's normals by computed ones: smooth when `crease_angle_degrees` is
/// `None`; otherwise split along edges whose faces meet at more than the angle (the
/// mesh may then get more vertices; triangles keep their order). Faces are the mesh's
/// polygons when it keeps them.
pub fn compute_normals(mesh: &mut Mesh, crease_angle_degrees: Option<f32>) {
    match crease_angle_degrees {
        None => mesh.normals_object = smooth_face_normals(&mesh.positions_object, &faces_of(mesh)),
        Some(angle) => split_by_crease(mesh, angle),
    }
}

/// Crease-aware normals: see the module documentation.
fn split_by_crease(mesh: &mut Mesh, angle_degrees: f32) {
    let positions = &mesh.positions_object;
    let faces = faces_of(mesh);
    let (weld, group_count) = weld_by_position(positions);
    let cross: Vec<Vec3> = faces.iter().map(|f| face_vector(positions, f)).collect();
    let unit: Vec<Vec3> = cross.iter().map(|n| n.normalize_or_zero()).collect();
    // Faces around each weld group, in face order (a fixed order makes sums over
    // the same set of faces bit-identical, so identical corner normals dedupe).
    let mut incident: Vec<Vec<u32>> = vec![Vec::new(); group_count];
    for (f, corners) in faces.iter().enumerate() {
        for &v in *corners {
            let around = &mut incident[weld[v as usize] as usize];
            if around.last() != Some(&(f as u32)) {
                around.push(f as u32);
            }
        }
    }
    let cos_limit = angle_degrees.clamp(0.0, 180.0).to_radians().cos();
    // Small tolerance so that faces in one plane always join, even with rounding.
    let cos_limit = cos_limit - 1e-6;

    let mut new_positions = Vec::with_capacity(positions.len());
    let mut new_normals = Vec::with_capacity(positions.len());
    let mut new_index: HashMap<(u32, [u32; 3]), u32> = HashMap::new();
    let mut new_corners: Vec<u32> = Vec::with_capacity(faces.iter().map(|f| f.len()).sum());
    // The original vertex of each new one, to carry per-vertex attributes along.
    let mut new_sources: Vec<u32> = Vec::with_capacity(positions.len());
    for (f, corners) in faces.iter().enumerate() {
        let own = unit[f];
        for &v in *corners {
            let around = &incident[weld[v as usize] as usize];
            let sum: Vec3 = if own == Vec3::ZERO {
                // A degenerate face has no direction to compare with: take all neighbours.
                around.iter().map(|&g| cross[g as usize]).sum()
            } else {
                around
                    .iter()
                    .filter(|&&g| unit[g as usize].dot(own) >= cos_limit)
                    .map(|&g| cross[g as usize])
                    .sum()
            };
            let normal = normalize_or(sum, cross[f]);
            let key = (v, position_key(normal));
            new_corners.push(*new_index.entry(key).or_insert_with(|| {
                new_sources.push(v);
                new_positions.push(positions[v as usize]);
                new_normals.push(normal);
                (new_positions.len() - 1) as u32
            }));
        }
    }
    let new_triangles: Vec<[u32; 3]> = match &mesh.polygons {
        None => new_corners
            .chunks_exact(3)
            .map(|c| [c[0], c[1], c[2]])
            .collect(),
        Some(polygons) => mesh
            .triangles
            .iter()
            .zip(&polygons.triangle_polygon)
            .map(|(t, &p)| {
                // Each triangle corner is a corner of its polygon: take that corner's copy.
                let range = polygons.offsets[p as usize] as usize
                    ..polygons.offsets[p as usize + 1] as usize;
                t.map(|v| {
                    let k = polygons.corners[range.clone()]
                        .iter()
                        .position(|&c| c == v)
                        .unwrap_or(0);
                    new_corners[range.start + k]
                })
            })
            .collect(),
    };
    if let Some(colors) = &mesh.colors_object {
        let split: Vec<Vec3> = new_sources.iter().map(|&v| colors[v as usize]).collect();
        mesh.colors_object = Some(split);
    }
    if let Some(polygons) = &mut mesh.polygons {
        polygons.corners = new_corners;
    }
    if let Some(uvs) = &mesh.uvs_object {
        mesh.uvs_object = Some(new_sources.iter().map(|&v| uvs[v as usize]).collect());
    }
    mesh.positions_object = new_positions;
    mesh.normals_object = new_normals;
    mesh.triangles = new_triangles;
}

/// Normalizes normals read from a file. Zero-length or non-finite ones are replaced by
/// computed smooth normals; returns how many were replaced.
/// `mesh.normals_object.len()` must equal `mesh.positions_object.len()`.
pub fn repair_file_normals(mesh: &mut Mesh) -> usize {
    let mut bad = Vec::new();
    for (i, n) in mesh.normals_object.iter_mut().enumerate() {
        match n.try_normalize() {
            Some(u) => *n = u,
            None => bad.push(i),
        }
    }
    if !bad.is_empty() {
        let computed = smooth_face_normals(&mesh.positions_object, &faces_of(mesh));
        for &i in &bad {
            mesh.normals_object[i] = computed[i];
        }
    }
    bad.len()
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::scene::shapes::quad;

    /// A unit cube centred at the origin, 24 vertices (4 per face, not shared), each face
    /// split along the diagonal through its two corners of even parity (x+y+z of the
    /// 0/1 corner coordinates), so that every cube corner meets the same area of each of
    /// its three faces and smooth normals come out exactly diagonal.
    pub(crate) fn split_cube() -> Mesh {
        let mut mesh = Mesh::default();
        let corner = |c: [i32; 3]| Vec3::new(c[0] as f32, c[1] as f32, c[2] as f32) - 0.5;
        for axis in 0..3 {
            for side in [0, 1] {
                let mut normal = Vec3::ZERO;
                normal[axis] = if side == 1 { 1.0 } else { -1.0 };
                let (u, w) = ((axis + 1) % 3, (axis + 2) % 3);
                let mut quad_corners = [[0i32; 3]; 4];
                for (k, (a, b)) in [(0, 0), (1, 0), (1, 1), (0, 1)].into_iter().enumerate() {
                    quad_corners[k][axis] = side;
                    quad_corners[k][u] = a;
                    quad_corners[k][w] = b;
                }
                // Rotate so that corner 0 (and so corner 2, the diagonal) has even parity.
                if quad_corners[0].iter().sum::<i32>() % 2 != 0 {
                    quad_corners.rotate_left(1);
                }
                let q = quad(quad_corners.map(corner), normal);
                let base = mesh.positions_object.len() as u32;
                mesh.positions_object.extend(q.positions_object);
                mesh.triangles
                    .extend(q.triangles.iter().map(|t| t.map(|i| i + base)));
            }
        }
        mesh
    }

    #[test]
    fn cube_without_crease_has_diagonal_normals() {
        let mut mesh = split_cube();
        compute_normals(&mut mesh, None);
        assert_eq!(mesh.normals_object.len(), 24);
        for (p, n) in mesh.positions_object.iter().zip(&mesh.normals_object) {
            let expected = (*p * 2.0) / 3f32.sqrt(); // (±1, ±1, ±1)/√3
            assert!(
                (*n - expected).length() < 1e-6,
                "normal {n} at {p}, expected {expected}"
            );
        }
    }

    #[test]
    fn cube_with_crease_has_axis_aligned_normals() {
        let mut mesh = split_cube();
        compute_normals(&mut mesh, Some(30.0));
        // Each face keeps its own 4 corners: 24 vertices, each normal one of the 6 axes.
        assert_eq!(mesh.positions_object.len(), 24);
        assert_eq!(mesh.triangles.len(), 12);
        for t in &mesh.triangles {
            let p = |k: usize| mesh.positions_object[t[k] as usize];
            let face = (p(1) - p(0)).cross(p(2) - p(0)).normalize();
            for &v in t {
                let n = mesh.normals_object[v as usize];
                assert!((n - face).length() < 1e-6, "normal {n}, face {face}");
                assert_eq!(n.abs().max_element(), 1.0);
            }
        }
    }

    #[test]
    fn crease_splits_shared_vertices() {
        // The same cube, but with its 8 corners shared by all faces.
        let cube = split_cube();
        let (weld, groups) = weld_by_position(&cube.positions_object);
        assert_eq!(groups, 8);
        let mut positions = vec![Vec3::ZERO; 8];
        for (i, &g) in weld.iter().enumerate() {
            positions[g as usize] = cube.positions_object[i];
        }
        let shared = Mesh {
            positions_object: positions,
            triangles: cube
                .triangles
                .iter()
                .map(|t| t.map(|i| weld[i as usize]))
                .collect(),
            ..Mesh::default()
        };
        let mut creased = shared.clone();
        compute_normals(&mut creased, Some(30.0));
        assert_eq!(creased.positions_object.len(), 24, "3 normals per corner");
        assert_eq!(creased.colors_object, None);
        // Vertex colours follow their vertex into every copy the split makes: the colour
        // of a corner is a function of its position here, so each copy must match it.
        let colour_of = |p: Vec3| p + 0.5;
        let mut coloured = shared.clone();
        coloured.colors_object = Some(
            coloured
                .positions_object
                .iter()
                .map(|&p| colour_of(p))
                .collect(),
        );
        compute_normals(&mut coloured, Some(30.0));
        let colours = coloured.colors_object.as_ref().expect("colours kept");
        assert_eq!(colours.len(), 24);
        for (p, c) in coloured.positions_object.iter().zip(colours) {
            assert_eq!(*c, colour_of(*p));
        }
        let mut smooth = shared;
        compute_normals(&mut smooth, Some(100.0));
        assert_eq!(smooth.positions_object.len(), 8, "nothing split");
        for (p, n) in smooth.positions_object.iter().zip(&smooth.normals_object) {
            assert!((*n - *p * 2.0 / 3f32.sqrt()).length() < 1e-6);
        }
    }

    #[test]
    fn area_weighting_on_a_fan() {
        // Two triangles meeting at the origin: one in the XY plane with area 2 (normal
        // +Z), one in the ZX plane with area 0.5 (normal +Y).
        let positions = vec![
            Vec3::ZERO,
            Vec3::new(2.0, 0.0, 0.0),
            Vec3::new(0.0, 2.0, 0.0),
            Vec3::new(0.0, 0.0, 1.0),
            Vec3::new(1.0, 0.0, 0.0),
        ];
        let triangles = vec![[0, 1, 2], [0, 3, 4]];
        let normals = smooth_normals(&positions, &triangles);
        let expected = Vec3::new(0.0, 1.0, 4.0).normalize();
        assert!((normals[0] - expected).length() < 1e-6, "{}", normals[0]);
        assert!((normals[2] - Vec3::Z).length() < 1e-6);
        assert!((normals[3] - Vec3::Y).length() < 1e-6);
    }

    #[test]
    fn welding_averages_duplicated_positions() {
        // Two triangles with a duplicated shared edge (as a UV seam gives).
        let positions = vec![Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::ZERO, Vec3::Y, Vec3::Z];
        let triangles = vec![[0, 1, 2], [3, 4, 5]];
        let normals = smooth_normals(&positions, &triangles);
        assert_eq!(normals[0], normals[3]);
        assert_eq!(normals[2], normals[4]);
        let expected = (Vec3::Z + Vec3::X).normalize();
        assert!((normals[0] - expected).length() < 1e-6, "{}", normals[0]);
    }

    #[test]
    fn degenerate_faces_never_give_nan() {
        let positions = vec![Vec3::ZERO, Vec3::X, Vec3::new(2.0, 0.0, 0.0), Vec3::Y];
        let triangles = vec![[0, 1, 2]];
        let normals = smooth_normals(&positions, &triangles);
        assert_eq!(normals[0], FALLBACK_NORMAL);
        assert_eq!(normals[3], FALLBACK_NORMAL, "unreferenced vertex");
        let mut mesh = Mesh {
            positions_object: positions,
            triangles,
            ..Mesh::default()
        };
        compute_normals(&mut mesh, Some(30.0));
        assert!(mesh.normals_object.iter().all(|n| *n == FALLBACK_NORMAL));
    }

    #[test]
    fn bad_file_normals_are_replaced() {
        let mut mesh = quad(
            [Vec3::ZERO, Vec3::X, Vec3::ONE.with_z(0.0), Vec3::Y],
            Vec3::Z,
        );
        mesh.normals_object = vec![
            Vec3::new(0.0, 0.0, 3.0),
            Vec3::ZERO,
            Vec3::new(f32::NAN, 0.0, 1.0),
            Vec3::new(0.0, 2.0, 0.0),
        ];
        assert_eq!(repair_file_normals(&mut mesh), 2);
        assert_eq!(
            mesh.normals_object,
            vec![Vec3::Z, Vec3::Z, Vec3::Z, Vec3::Y]
        );
    }
}
