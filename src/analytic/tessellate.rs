//! Triangle meshes of the analytic surfaces, with exact vertex normals.
//!
//! Every mesh is in world space (use it with an identity transform), winds its triangles
//! counter-clockwise seen from the side the normals point to (outward), has material
//! index 0, and has close to the requested number of triangles:
//!
//! - sphere: [`uv_sphere`] with `2n` segments and `n` rings, `4n(n − 1)` triangles;
//! - torus: a `nu × nv` grid over the angle around the axis and the angle around the
//!   tube (`nu / nv ≈ R / r`, so that the quads are roughly square), `2 nu nv` triangles;
//! - plane: an `n × n` grid of the square, `2n²` triangles.

use super::{plane_basis, AnalyticSurface};
use crate::scene::shapes::uv_sphere;
use crate::scene::Mesh;
use glam::{DVec3, Vec3};
use std::f64::consts::TAU;

/// A mesh of `surface` with about `target_triangles` triangles (never fewer than the
/// coarsest sensible grid: 24 for a sphere, 18 for a torus, 2 for a plane).
pub fn tessellate(surface: &AnalyticSurface, target_triangles: usize) -> Mesh {
    let target = target_triangles as f64;
    match *surface {
        AnalyticSurface::Sphere { centre, radius } => {
            // 4n(n − 1) = T  →  n = (1 + √(1 + T)) / 2.
            let rings = ((1.0 + (1.0 + target).sqrt()) / 2.0).round().max(2.0) as u32;
            let mut mesh = uv_sphere(radius, 2 * rings, rings);
            for p in &mut mesh.positions_object {
                *p += centre;
            }
            mesh.name = "analytic sphere".to_string();
            mesh
        }
        AnalyticSurface::Torus {
            centre,
            major,
            minor,
        } => {
            let (big, small) = (f64::from(major), f64::from(minor));
            let aspect = (big / small).max(1.0);
            let nu = (0.5 * target * aspect).sqrt().round().max(3.0) as u32;
            let nv = (0.5 * target / f64::from(nu)).round().max(3.0) as u32;
            torus(centre.as_dvec3(), big, small, nu, nv)
        }
        AnalyticSurface::Plane {
            point,
            normal,
            half_size,
        } => {
            let n = (0.5 * target).sqrt().round().max(1.0) as u32;
            plane_grid(point.as_dvec3(), normal, f64::from(half_size), n)
        }
    }
}

/// Two triangles per cell of a `columns × rows` grid of vertices, indexed by `index(i, j)`
/// with `i < columns − 1`, `j < rows − 1`: `(i,j) (i+1,j) (i+1,j+1)` and
/// `(i,j) (i+1,j+1) (i,j+1)`, counter-clockwise when `∂/∂i × ∂/∂j` points outward.
fn grid_triangles(cells_i: u32, cells_j: u32, index: impl Fn(u32, u32) -> u32) -> Vec<[u32; 3]> {
    let mut triangles = Vec::with_capacity(2 * (cells_i * cells_j) as usize);
    for j in 0..cells_j {
        for i in 0..cells_i {
            let (a, b, c, d) = (
                index(i, j),
                index(i + 1, j),
                index(i + 1, j + 1),
                index(i, j + 1),
            );
            triangles.push([a, b, c]);
            triangles.push([a, c, d]);
        }
    }
    triangles
}

/// The torus about the Y axis through `centre`: the vertex `(i, j)` is at
/// `centre + (R + r cos v) (sin u, 0, cos u) + r sin v Y`, `u = 2π i / nu`, `v = 2π j / nv`,
/// normal `cos v (sin u, 0, cos u) + sin v Y`. The seams wrap (no duplicated vertices).
fn torus(centre: DVec3, major: f64, minor: f64, nu: u32, nv: u32) -> Mesh {
    let mut positions = Vec::with_capacity((nu * nv) as usize);
    let mut normals = Vec::with_capacity((nu * nv) as usize);
    for j in 0..nv {
        let (sin_v, cos_v) = (TAU * f64::from(j) / f64::from(nv)).sin_cos();
        for i in 0..nu {
            let (sin_u, cos_u) = (TAU * f64::from(i) / f64::from(nu)).sin_cos();
            let radial = DVec3::new(sin_u, 0.0, cos_u);
            let n = cos_v * radial + sin_v * DVec3::Y;
            positions.push((centre + major * radial + minor * n).as_vec3());
            normals.push(n.normalize().as_vec3());
        }
    }
    // ∂/∂u × ∂/∂v at u = v = 0 is (R + r) X × r Y = +Z·(R + r) r: outward.
    let triangles = grid_triangles(nu, nv, |i, j| (j % nv) * nu + (i % nu));
    Mesh {
        name: "analytic torus".to_string(),
        positions_object: positions,
        normals_object: normals,
        triangles,
        material: 0,
        colors_object: None,
        polygons: None,
        uvs_object: None,
    }
}

/// The square of side `2 h` about `point` facing `normal`, as an `n × n` grid along
/// [`plane_basis`]'s tangents `u` (index i) and `v` (index j); `u × v = n`, so the grid
/// triangles face `n`.
fn plane_grid(point: DVec3, normal: Vec3, h: f64, n: u32) -> Mesh {
    let (normal, u, v) = plane_basis(normal);
    let columns = n + 1;
    let mut positions = Vec::with_capacity((columns * columns) as usize);
    for j in 0..columns {
        let s_v = h * (2.0 * f64::from(j) / f64::from(n) - 1.0);
        for i in 0..columns {
            let s_u = h * (2.0 * f64::from(i) / f64::from(n) - 1.0);
            positions.push((point + s_u * u + s_v * v).as_vec3());
        }
    }
    let normals = vec![normal.as_vec3(); positions.len()];
    Mesh {
        name: "analytic plane".to_string(),
        positions_object: positions,
        normals_object: normals,
        triangles: grid_triangles(n, n, |i, j| j * columns + i),
        material: 0,
        colors_object: None,
        polygons: None,
        uvs_object: None,
    }
}
