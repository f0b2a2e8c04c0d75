//! Analytic meshes: a UV sphere, a square floor plane and a single quad.
//!
//! Every generator winds its triangles counter-clockwise as seen from the side the
//! normals point to (outward for the sphere), and gives exact, unit normals.

use super::types::Mesh;
use glam::Vec3;
use std::f32::consts::{PI, TAU};

/// A UV sphere of `radius` centred at the origin, with `segments` slices around the
/// Y axis (at least 3) and `rings` stacks from pole to pole (at least 2).
///
/// Vertices lie on `rings + 1` latitude circles of `segments + 1` vertices each (the
/// seam column and the poles are duplicated so that every vertex has one exact normal,
/// `position / radius`; the duplicates sit at the same positions, so the mesh is closed).
/// Pole caps are single triangles, never degenerate ones.
/// Material index 0.
pub fn uv_sphere(radius: f32, segments: u32, rings: u32) -> Mesh {
    let segments = segments.max(3);
    let rings = rings.max(2);
    let columns = segments + 1;
    let mut positions = Vec::with_capacity(((rings + 1) * columns) as usize);
    let mut normals = Vec::with_capacity(positions.capacity());
    for i in 0..=rings {
        // theta from 0 (north pole, +Y) to PI (south pole, -Y).
        let theta = PI * i as f32 / rings as f32;
        let (sin_t, cos_t) = theta.sin_cos();
        for j in 0..=segments {
            // phi = 0 faces +Z; increasing phi turns towards +X. The seam column is the first
            // column again, bit for bit (sin(TAU) in f32 is not 0: a crack 2e-7 wide, which
            // left the sphere open to `hidden_back_faces` and kept its back faces).
            let phi = TAU * (j % segments) as f32 / segments as f32;
            let (sin_p, cos_p) = phi.sin_cos();
            let n = if i == 0 {
                Vec3::Y
            } else if i == rings {
                Vec3::NEG_Y
            } else {
                Vec3::new(sin_t * sin_p, cos_t, sin_t * cos_p).normalize()
            };
            normals.push(n);
            positions.push(n * radius);
        }
    }
    let index = |i: u32, j: u32| i * columns + j;
    let mut triangles = Vec::with_capacity((2 * segments * (rings - 1)) as usize);
    for i in 0..rings {
        for j in 0..segments {
            // a: upper left, b: lower left, c: lower right, d: upper right, seen from outside.
            let a = index(i, j);
            let b = index(i + 1, j);
            let c = index(i + 1, j + 1);
            let d = index(i, j + 1);
            if i + 1 != rings {
                triangles.push([a, b, c]);
            }
            if i != 0 {
                triangles.push([a, c, d]);
            }
        }
    }
    Mesh {
        name: "sphere".to_string(),
        positions_object: positions,
        normals_object: normals,
        triangles,
        material: 0,
        colors_object: None,
        polygons: None,
        uvs_object: None,
    }
}

/// A square of side `size` in the XZ plane (y = 0), centred at the origin, facing +Y.
/// Material index 0.
pub fn plane(size: f32) -> Mesh {
    let h = size * 0.5;
    let mut mesh = quad(
        [
            Vec3::new(-h, 0.0, -h),
            Vec3::new(-h, 0.0, h),
            Vec3::new(h, 0.0, h),
            Vec3::new(h, 0.0, -h),
        ],
        Vec3::Y,
    );
    mesh.name = "plane".to_string();
    mesh
}

/// Two triangles `(0, 1, 2)` and `(0, 2, 3)` over `corners` (given in order around the
/// quad), all four vertices with the unit `normal`. The winding is reversed when
/// needed so that the triangles are counter-clockwise seen from the side `normal`
/// points to. A zero `normal` is taken from the corners. Material index 0.
pub fn quad(corners: [Vec3; 4], normal: Vec3) -> Mesh {
    let geometric = (corners[1] - corners[0]).cross(corners[2] - corners[0]);
    let normal = normal
        .try_normalize()
        .or_else(|| geometric.try_normalize())
        .unwrap_or(Vec3::Z);
    let triangles = if geometric.dot(normal) < 0.0 {
        vec![[0, 2, 1], [0, 3, 2]]
    } else {
        vec![[0, 1, 2], [0, 2, 3]]
    };
    Mesh {
        name: "quad".to_string(),
        positions_object: corners.to_vec(),
        normals_object: vec![normal; 4],
        triangles,
        material: 0,
        colors_object: None,
        polygons: None,
        uvs_object: None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn face_normal(mesh: &Mesh, t: [u32; 3]) -> Vec3 {
        let p = |i: u32| mesh.positions_object[i as usize];
        (p(t[1]) - p(t[0])).cross(p(t[2]) - p(t[0]))
    }

    #[test]
    fn sphere_is_outward_ccw_with_exact_normals() {
        let radius = 2.5;
        let mesh = uv_sphere(radius, 24, 12);
        // 24 triangles per cap, 48 per inner ring band.
        assert_eq!(mesh.triangles.len(), 2 * 24 + 10 * 48);
        assert_eq!(mesh.positions_object.len(), 13 * 25);
        for (p, n) in mesh.positions_object.iter().zip(&mesh.normals_object) {
            assert!((p.length() - radius).abs() < 1e-5);
            assert!((n.length() - 1.0).abs() < 1e-6);
            assert!((*p / radius - *n).length() < 1e-5);
        }
        for &t in &mesh.triangles {
            let n = face_normal(&mesh, t);
            assert!(n.length() > 1e-6, "degenerate triangle {t:?}");
            let centroid = (0..3)
                .map(|k| mesh.positions_object[t[k] as usize])
                .sum::<Vec3>()
                / 3.0;
            assert!(n.dot(centroid) > 0.0, "triangle {t:?} winds inward");
        }
    }

    #[test]
    fn plane_faces_up() {
        let mesh = plane(4.0);
        for &t in &mesh.triangles {
            let n = face_normal(&mesh, t).normalize();
            assert!((n - Vec3::Y).length() < 1e-6);
        }
        assert!(mesh.normals_object.iter().all(|&n| n == Vec3::Y));
        let max = mesh
            .positions_object
            .iter()
            .fold(Vec3::splat(f32::MIN), |m, &p| m.max(p));
        assert_eq!(max, Vec3::new(2.0, 0.0, 2.0));
    }

    #[test]
    fn quad_fixes_winding_to_match_normal() {
        let corners = [Vec3::ZERO, Vec3::X, Vec3::new(1.0, 1.0, 0.0), Vec3::Y];
        for normal in [Vec3::Z, Vec3::NEG_Z] {
            let mesh = quad(corners, normal * 3.0);
            assert_eq!(mesh.normals_object, vec![normal; 4]);
            for &t in &mesh.triangles {
                let n = face_normal(&mesh, t).normalize();
                assert!((n - normal).length() < 1e-6);
            }
        }
    }
}
