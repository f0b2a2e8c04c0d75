//! When a frame's back faces cannot be seen, so the compute rasterizer may drop them in
//! setup (as `cull_back_faces` does) without changing the image.
//!
//! A mesh whose triangles close a surface (every edge `a → b` of a triangle is the edge
//! `b → a` of exactly one other) and wind counter-clockwise seen from outside (its signed
//! volume is positive) bounds a solid. Along a ray, crossing a front face goes one level
//! deeper into the solid and crossing a back face one level out; from outside (level 0),
//! the first face a ray meets is a front face unless the surface is somewhere turned
//! inside out (a level below 0: a modelling error; solids that overlap or pass through
//! each other are fine). So when the solid lies wholly beyond the near plane, every pixel a
//! back face covers is covered by a nearer front face of the same mesh, and raster keeps
//! the front face there; the covered pixels and every pixel's triangle are the same without
//! the back faces. (Where a back face and a front face meet at a silhouette, their planes'
//! f32 depths could tie at a pixel centre on the shared edge; the front face is the one the
//! f64 reference keeps.) `--keep-back-faces` keeps them for the surface turned inside out.
//! On a closed mesh about half the triangles are back faces: binning them, listing them and
//! passing over them in raster is a tenth to a sixth of the frame (docs/PERFORMANCE.md,
//! tenth round).

use crate::scene::{box_corners, Camera, Mesh, MeshInstance};
use glam::{Mat4, Vec3};
use std::collections::HashMap;

/// What decides whether an instance's back faces can show: its mesh bounds a solid, and
/// the solid's object-space bounding box.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Solid {
    lo: Vec3,
    hi: Vec3,
    /// The mesh's signed volume is positive: its triangles wind counter-clockwise seen from
    /// outside, the front-facing winding (before the instance's transform).
    outward: bool,
}

/// The solid `mesh` bounds, or `None` when its triangles do not close a surface (an edge
/// without its opposite, an edge used twice the same way, a triangle repeating a corner) or
/// its signed volume is zero. Corners are the same where their positions are: a seam or a
/// pole whose vertices are repeated (for their normals or texture coordinates) is closed
/// where the repeats meet, and raster snaps equal positions alike.
pub fn solid_of(mesh: &Mesh) -> Option<Solid> {
    let vertices = mesh.positions_object.len();
    if mesh.triangles.is_empty()
        || mesh
            .triangles
            .iter()
            .any(|t| t.iter().any(|&v| v as usize >= vertices))
    {
        return None;
    }
    if !closes_surface(&mesh.triangles, vertices) {
        let (welded, count) = welded_triangles(mesh);
        if !closes_surface(&welded, count) {
            return None;
        }
    }
    let mut volume6 = 0.0f64;
    let (mut lo, mut hi) = (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY));
    for p in &mesh.positions_object {
        lo = lo.min(*p);
        hi = hi.max(*p);
    }
    let centre = (lo.as_dvec3() + hi.as_dvec3()) * 0.5;
    for t in &mesh.triangles {
        let [a, b, c] = t.map(|v| mesh.positions_object[v as usize].as_dvec3() - centre);
        volume6 += a.dot(b.cross(c));
    }
    let extent = (hi - lo).as_dvec3();
    // A closed sheet folded on itself has no inside: its two sides lie on each other.
    let negligible = 1e-9 * extent.x.max(extent.y).max(extent.z).powi(3);
    if volume6.is_nan() || volume6.abs() <= negligible {
        return None;
    }
    Some(Solid {
        lo,
        hi,
        outward: volume6 > 0.0,
    })
}

/// `mesh`'s triangles with each corner numbered by the first vertex at its position, and
/// the count of numbers.
fn welded_triangles(mesh: &Mesh) -> (Vec<[u32; 3]>, usize) {
    let mut first_at: HashMap<[u32; 3], u32> = HashMap::with_capacity(mesh.positions_object.len());
    let welded: Vec<u32> = mesh
        .positions_object
        .iter()
        .map(|p| {
            let next = first_at.len() as u32;
            *first_at
                .entry(p.to_array().map(f32::to_bits))
                .or_insert(next)
        })
        .collect();
    let triangles = mesh
        .triangles
        .iter()
        .map(|t| t.map(|v| welded[v as usize]))
        .collect();
    (triangles, first_at.len())
}

/// No triangle repeats a corner, every directed edge occurs once, and so does its opposite.
fn closes_surface(triangles: &[[u32; 3]], vertices: usize) -> bool {
    !triangles
        .iter()
        .any(|t| t[0] == t[1] || t[1] == t[2] || t[0] == t[2])
        && edges_pair_up(triangles, vertices)
}

/// Every directed edge of `triangles` occurs once, and so does its opposite.
fn edges_pair_up(triangles: &[[u32; 3]], vertices: usize) -> bool {
    // The edges leaving each vertex, grouped by vertex (counting sort).
    let mut start = vec![0u32; vertices + 1];
    for t in triangles {
        for &a in t {
            start[a as usize + 1] += 1;
        }
    }
    for v in 0..vertices {
        start[v + 1] += start[v];
    }
    let mut fill = start.clone();
    let mut heads = vec![0u32; 3 * triangles.len()];
    for t in triangles {
        for k in 0..3 {
            let a = t[k] as usize;
            heads[fill[a] as usize] = t[(k + 1) % 3];
            fill[a] += 1;
        }
    }
    let leaving = |a: u32| &heads[start[a as usize] as usize..start[a as usize + 1] as usize];
    (0..vertices as u32).all(|a| {
        let out = leaving(a);
        out.iter().enumerate().all(|(i, &b)| {
            !out[..i].contains(&b) && leaving(b).iter().filter(|&&back| back == a).count() == 1
        })
    })
}

/// Whether no back face of `instances` can be seen from `camera`: every instance's mesh
/// bounds a solid (`solids`, one per instance) that faces outward after its transform
/// (an affine one) and lies wholly beyond the near plane.
pub fn back_faces_hidden(
    instances: &[MeshInstance],
    solids: &[Option<Solid>],
    camera: &Camera,
) -> bool {
    let forward = camera.forward_world().as_dvec3();
    let eye = camera.eye_world.as_dvec3();
    // Margin: a vertex at the near plane must not reach it in f32 clip space either.
    let nearest = f64::from(camera.near) * (1.0 + 1e-3);
    !instances.is_empty()
        && instances.len() == solids.len()
        && instances.iter().zip(solids).all(|(inst, solid)| {
            let Some(solid) = solid else {
                return false;
            };
            let m = inst.object_to_world;
            if !is_affine(m) || !m.is_finite() {
                return false;
            }
            let mirrored = m.determinant() < 0.0;
            let beyond = |p: Vec3| (m.transform_point3(p).as_dvec3() - eye).dot(forward) > nearest;
            // The box's corners first; where the near plane cuts the box (an automatic
            // camera's lies just before the nearest vertex), the vertices themselves: the
            // solid lies in their convex hull.
            let beyond_near = box_corners(solid.lo, solid.hi).all(beyond)
                || inst.mesh.positions_object.iter().all(|&p| beyond(p));
            solid.outward != mirrored && beyond_near
        })
}

fn is_affine(m: Mat4) -> bool {
    m.row(3) == glam::Vec4::new(0.0, 0.0, 0.0, 1.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::ShadingModel;

    /// A unit cube, its faces wound counter-clockwise seen from outside.
    fn cube() -> Mesh {
        let positions: Vec<Vec3> = (0..8)
            .map(|k| Vec3::new((k & 1) as f32, ((k >> 1) & 1) as f32, ((k >> 2) & 1) as f32))
            .collect();
        let quads = [
            [0, 2, 3, 1],
            [4, 5, 7, 6],
            [0, 1, 5, 4],
            [2, 6, 7, 3],
            [0, 4, 6, 2],
            [1, 3, 7, 5],
        ];
        let triangles = quads
            .iter()
            .flat_map(|q| [[q[0], q[1], q[2]], [q[0], q[2], q[3]]])
            .collect();
        Mesh {
            name: "cube".into(),
            normals_object: vec![Vec3::Z; 8],
            positions_object: positions,
            triangles,
            ..Mesh::default()
        }
    }

    fn instance(mesh: Mesh, object_to_world: Mat4) -> MeshInstance {
        MeshInstance {
            mesh,
            object_to_world,
            shading: ShadingModel::Phong,
        }
    }

    fn camera(eye: Vec3, near: f32) -> Camera {
        Camera {
            eye_world: eye,
            target_world: Vec3::splat(0.5),
            up_world: Vec3::Y,
            fov_y_degrees: 40.0,
            near,
            far: 100.0,
            ortho_height: None,
        }
    }

    #[test]
    fn a_closed_outward_mesh_is_a_solid_and_an_open_or_flipped_one_is_not() {
        let solid = solid_of(&cube()).expect("the cube is closed");
        assert!(solid.outward);
        let mut flipped = cube();
        for t in &mut flipped.triangles {
            t.swap(1, 2);
        }
        assert!(!solid_of(&flipped).expect("still closed").outward);
        let mut open = cube();
        open.triangles.pop();
        assert_eq!(solid_of(&open), None);
        let mut doubled = cube();
        doubled.triangles.push(doubled.triangles[0]);
        assert_eq!(solid_of(&doubled), None);
        // Two triangles back to back close a surface with no inside.
        let sheet = Mesh {
            positions_object: vec![Vec3::ZERO, Vec3::X, Vec3::Y],
            normals_object: vec![Vec3::Z; 3],
            triangles: vec![[0, 1, 2], [0, 2, 1]],
            ..Mesh::default()
        };
        assert_eq!(solid_of(&sheet), None);
        // A corner repeated at the same position (a seam) still closes the surface.
        let mut seamed = cube();
        seamed.positions_object.push(seamed.positions_object[0]);
        seamed.normals_object.push(Vec3::X);
        seamed.triangles[0][0] = 8;
        assert!(
            solid_of(&seamed)
                .expect("closed where the repeats meet")
                .outward
        );
    }

    #[test]
    fn the_uv_sphere_and_the_bench_spheres_are_solids() {
        // Their seam column and poles repeat vertices at equal positions (for the normals):
        // closed where the repeats meet, at every tessellation the bench uses.
        use crate::analytic::{tessellate, AnalyticSurface};
        for (segments, rings) in [(3, 2), (24, 12), (2000, 1000)] {
            let sphere = crate::scene::shapes::uv_sphere(1.5, segments, rings);
            let solid = solid_of(&sphere).expect("the UV sphere is closed");
            assert!(solid.outward, "{segments}×{rings}");
        }
        for triangles in [100, 2_000, 20_000] {
            let surface = AnalyticSurface::Sphere {
                centre: Vec3::new(0.5, -1.0, 2.0),
                radius: 0.75,
            };
            let mesh = tessellate(&surface, triangles);
            assert!(solid_of(&mesh).expect("closed").outward, "{triangles}");
        }
    }

    #[test]
    fn back_faces_are_hidden_only_from_outside_and_beyond_the_near_plane() {
        let cube = cube();
        let solids = [solid_of(&cube)];
        let at = |m: Mat4| [instance(cube.clone(), m)];
        let outside = camera(Vec3::new(0.5, 0.5, 5.0), 0.1);
        assert!(back_faces_hidden(&at(Mat4::IDENTITY), &solids, &outside));
        // The near plane cuts the cube (it reaches 4 units from the eye, 4.5 wanted).
        assert!(!back_faces_hidden(
            &at(Mat4::IDENTITY),
            &solids,
            &camera(Vec3::new(0.5, 0.5, 5.0), 4.5)
        ));
        // The eye inside the cube.
        assert!(!back_faces_hidden(
            &at(Mat4::IDENTITY),
            &solids,
            &camera(Vec3::new(0.5, 0.5, 0.6), 0.01)
        ));
        // An octahedron inside the unit box, seen along a diagonal: the near plane cuts the
        // box's nearest corner but lies before every vertex.
        let octahedron = Mesh {
            name: "octahedron".into(),
            positions_object: vec![
                Vec3::new(0.5, 0.5, 0.0),
                Vec3::new(0.5, 0.5, 1.0),
                Vec3::new(0.0, 0.5, 0.5),
                Vec3::new(1.0, 0.5, 0.5),
                Vec3::new(0.5, 0.0, 0.5),
                Vec3::new(0.5, 1.0, 0.5),
            ],
            normals_object: vec![Vec3::Z; 6],
            triangles: vec![
                [1, 3, 5],
                [1, 5, 2],
                [1, 2, 4],
                [1, 4, 3],
                [0, 5, 3],
                [0, 2, 5],
                [0, 4, 2],
                [0, 3, 4],
            ],
            ..Mesh::default()
        };
        let solid = solid_of(&octahedron);
        assert!(
            solid.is_some_and(|s| s.outward),
            "the octahedron winds outward"
        );
        // Seen from (3, 3, 3): the box's corner (1, 1, 1) is 3.46 from the eye along the
        // view axis, the nearest vertices 4.04.
        let inst = [instance(octahedron, Mat4::IDENTITY)];
        assert!(back_faces_hidden(
            &inst,
            &[solid],
            &camera(Vec3::splat(3.0), 3.6)
        ));
        assert!(!back_faces_hidden(
            &inst,
            &[solid],
            &camera(Vec3::splat(3.0), 4.1)
        ));
        // A mirroring transform turns the outside's winding clockwise.
        let mirror = Mat4::from_scale(Vec3::new(-1.0, 1.0, 1.0));
        let mirrored_camera = camera(Vec3::new(-0.5, 0.5, 5.0), 0.1);
        assert!(!back_faces_hidden(&at(mirror), &solids, &mirrored_camera));
        assert!(!back_faces_hidden(&at(Mat4::IDENTITY), &[None], &outside));
    }
}
