//! Vertex transform, culling/clipping and viewport snapping (RULES.md §1–§3), in f64.

use crate::scene::{Camera, MeshInstance};
use glam::{DMat3, DMat4, DVec3, DVec4};

/// Guard band `G`: triangles inside `|x|, |y| ≤ G·w` are not clipped against the sides.
pub const GUARD_BAND: f64 = crate::raster::constants::GUARD_BAND as f64;

/// Subpixel steps per pixel (8 subpixel bits).
pub const SUBPIXELS: f64 = 256.0;

/// What the vertex stage needs from the camera and image size, in f64.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct View {
    /// Camera-relative world space → clip space (`Camera::world_rel_to_clip(W/H)`).
    pub world_rel_to_clip: DMat4,
    pub eye_world: DVec3,
    /// Unit viewing direction; `view_depth = dot(p_world_rel, forward_world)`.
    pub forward_world: DVec3,
    pub width: u32,
    pub height: u32,
}

impl View {
    /// The view of `camera` for an image of `width × height` pixels.
    pub fn new(camera: &Camera, width: u32, height: u32) -> Self {
        let aspect = width as f32 / height as f32;
        View {
            world_rel_to_clip: camera.world_rel_to_clip(aspect).as_dmat4(),
            eye_world: camera.eye_world.as_dvec3(),
            forward_world: camera.forward_world().as_dvec3(),
            width,
            height,
        }
    }
}

/// One transformed vertex (RULES.md §1).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Vertex {
    /// `object_to_world · p_object − eye_world`.
    pub p_world_rel: DVec3,
    /// `normalize(inverse_transpose(object_to_world₃ₓ₃) · n_object)`.
    pub n_world: DVec3,
    /// `world_rel_to_clip · (p_world_rel, 1)`.
    pub clip: DVec4,
    /// `dot(p_world_rel, forward_world)`.
    pub view_depth: f64,
}

/// The matrix that takes object-space normals to world space.
pub fn normal_matrix(object_to_world: DMat4) -> DMat3 {
    DMat3::from_mat4(object_to_world).inverse().transpose()
}

/// Transforms every vertex of an instance's mesh.
///
/// The mesh invariants (`normals.len() == positions.len()`) are checked by the caller;
/// missing normals would be treated as zero.
pub fn transform_vertices(instance: &MeshInstance, view: &View) -> Vec<Vertex> {
    let object_to_world = instance.object_to_world.as_dmat4();
    let normal_to_world = normal_matrix(object_to_world);
    let mesh = &instance.mesh;
    mesh.positions_object
        .iter()
        .enumerate()
        .map(|(i, p_object)| {
            let p_world = object_to_world.transform_point3(p_object.as_dvec3());
            let p_world_rel = p_world - view.eye_world;
            let n_object = mesh
                .normals_object
                .get(i)
                .map_or(DVec3::ZERO, |n| n.as_dvec3());
            Vertex {
                p_world_rel,
                n_world: (normal_to_world * n_object).normalize_or_zero(),
                clip: view.world_rel_to_clip * p_world_rel.extend(1.0),
                view_depth: p_world_rel.dot(view.forward_world),
            }
        })
        .collect()
}

/// Signed distance to a plane of clip space; `≥ 0` is inside.
type PlaneDistance = fn(DVec4) -> f64;

/// The view volume `−w ≤ x ≤ w`, `−w ≤ y ≤ w`, `0 ≤ z ≤ w` (for the trivial reject).
const VIEW_VOLUME: [PlaneDistance; 6] = [
    |v| v.x + v.w,
    |v| v.w - v.x,
    |v| v.y + v.w,
    |v| v.w - v.y,
    |v| v.z,
    |v| v.w - v.z,
];

/// The clipping planes, in the order of RULES.md §2.
const CLIP_PLANES: [PlaneDistance; 6] = [
    |v| v.z,
    |v| v.w - v.z,
    |v| v.x + GUARD_BAND * v.w,
    |v| GUARD_BAND * v.w - v.x,
    |v| v.y + GUARD_BAND * v.w,
    |v| GUARD_BAND * v.w - v.y,
];

/// True when all three vertices are outside the same plane of the view volume.
pub fn trivially_rejected(clip: &[DVec4; 3]) -> bool {
    VIEW_VOLUME
        .iter()
        .any(|plane| clip.iter().all(|&v| plane(v) < 0.0))
}

/// True when the triangle can be used without clipping: every vertex has
/// `0 ≤ z ≤ w`, `w > 0` and `|x|, |y| ≤ G·w`.
pub fn inside_guard_band(clip: &[DVec4; 3]) -> bool {
    clip.iter().all(|v| {
        v.w > 0.0
            && v.z >= 0.0
            && v.z <= v.w
            && v.x.abs() <= GUARD_BAND * v.w
            && v.y.abs() <= GUARD_BAND * v.w
    })
}

/// Sutherland–Hodgman clipping of a triangle against [`CLIP_PLANES`] in order.
///
/// A vertex with distance `d ≥ 0` is kept; where an edge `a → b` changes side
/// (`d_a ≥ 0` but `d_b < 0` or the reverse) the vertex `a + t (b − a)`,
/// `t = d_a / (d_a − d_b)` is inserted. A vertex exactly on a plane can so appear twice;
/// the fan triangles it makes have zero area and are culled at setup. Returns the polygon
/// `q0 … qm` (empty when nothing is left).
pub fn clip_polygon(triangle: &[DVec4; 3]) -> Vec<DVec4> {
    let mut polygon = triangle.to_vec();
    for plane in CLIP_PLANES {
        if polygon.is_empty() {
            break;
        }
        let mut clipped = Vec::with_capacity(polygon.len() + 1);
        for (i, &a) in polygon.iter().enumerate() {
            let b = polygon[(i + 1) % polygon.len()];
            let (d_a, d_b) = (plane(a), plane(b));
            if d_a >= 0.0 {
                clipped.push(a);
            }
            if (d_a >= 0.0) != (d_b >= 0.0) {
                let t = d_a / (d_a - d_b);
                clipped.push(a + t * (b - a));
            }
        }
        polygon = clipped;
    }
    polygon
}

/// The clip-space pieces a triangle is drawn as (RULES.md §2): none when trivially
/// rejected, the triangle itself when it lies inside the guard band, otherwise the fan
/// `(q0, q_i, q_{i+1})` of the clipped polygon.
pub fn clip_triangle(clip: &[DVec4; 3]) -> Vec<[DVec4; 3]> {
    if trivially_rejected(clip) {
        return Vec::new();
    }
    if inside_guard_band(clip) {
        return vec![*clip];
    }
    let polygon = clip_polygon(clip);
    (1..polygon.len().saturating_sub(1))
        .map(|i| [polygon[0], polygon[i], polygon[i + 1]])
        .collect()
}

/// A vertex after the viewport transform, snapped to 1/256 pixel (RULES.md §3).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SnappedVertex {
    /// `roundEven(x_fb · 256)`.
    pub x: i64,
    /// `roundEven(y_fb · 256)`.
    pub y: i64,
    /// `z_fb = z / w`.
    pub z: f64,
}

/// Viewport transform and snapping of a clip-space vertex for a `width × height` image.
pub fn snap(clip: DVec4, width: u32, height: u32) -> SnappedVertex {
    let half_width = f64::from(width) / 2.0;
    let half_height = f64::from(height) / 2.0;
    let x_fb = (clip.x / clip.w) * half_width + half_width;
    let y_fb = (clip.y / clip.w) * half_height + half_height;
    SnappedVertex {
        x: (x_fb * SUBPIXELS).round_ties_even() as i64,
        y: (y_fb * SUBPIXELS).round_ties_even() as i64,
        z: clip.z / clip.w,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v(x: f64, y: f64, z: f64, w: f64) -> DVec4 {
        DVec4::new(x, y, z, w)
    }

    #[test]
    fn inside_triangle_is_used_as_it_is() {
        let t = [
            v(0.0, 0.0, 0.5, 1.0),
            v(1.0, 0.0, 0.5, 1.0),
            v(0.0, 1.0, 0.5, 1.0),
        ];
        assert_eq!(clip_triangle(&t), vec![t]);
        // Outside the view volume but inside the guard band: still not clipped.
        let g = GUARD_BAND * 0.9;
        let wide = [
            v(-g, 0.0, 0.5, 1.0),
            v(g, 0.0, 0.5, 1.0),
            v(0.0, g, 0.5, 1.0),
        ];
        assert_eq!(clip_triangle(&wide), vec![wide]);
    }

    #[test]
    fn trivial_reject_needs_all_three_outside_one_plane() {
        let right = [
            v(2.0, 0.0, 0.5, 1.0),
            v(3.0, 0.0, 0.5, 1.0),
            v(2.0, 1.0, 0.5, 1.0),
        ];
        assert!(trivially_rejected(&right));
        assert!(clip_triangle(&right).is_empty());
        // Outside different planes (one right, one left, one above): not rejected.
        let straddling = [
            v(2.0, 0.0, 0.5, 1.0),
            v(-2.0, 0.0, 0.5, 1.0),
            v(0.0, 2.0, 0.5, 1.0),
        ];
        assert!(!trivially_rejected(&straddling));
        let behind = [
            v(0.0, 0.0, -0.1, 1.0),
            v(1.0, 0.0, -0.2, 1.0),
            v(0.0, 1.0, -0.3, 1.0),
        ];
        assert!(clip_triangle(&behind).is_empty());
    }

    #[test]
    fn one_vertex_behind_near_plane_gives_a_quadrilateral() {
        let a = v(0.0, 0.0, -1.0, 1.0);
        let b = v(0.0, 0.0, 0.5, 1.0);
        let c = v(1.0, 0.0, 0.5, 1.0);
        let polygon = clip_polygon(&[a, b, c]);
        // a→b crosses at t = 1 / (1 + 0.5) = 2/3 from a; c→a at t = 0.5 / (0.5 + 1) = 1/3 from c.
        let expected = [a + (2.0 / 3.0) * (b - a), b, c, c + (1.0 / 3.0) * (a - c)];
        assert_eq!(polygon.len(), 4);
        for (got, want) in polygon.iter().zip(expected) {
            assert!((*got - want).length() < 1e-15, "{got} vs {want}");
        }
        assert!(polygon.iter().all(|q| q.z >= -1e-15));
        let pieces = clip_triangle(&[a, b, c]);
        assert_eq!(pieces.len(), 2);
        assert_eq!(pieces[0], [polygon[0], polygon[1], polygon[2]]);
        assert_eq!(pieces[1], [polygon[0], polygon[2], polygon[3]]);
    }

    #[test]
    fn two_vertices_behind_near_plane_give_one_triangle() {
        let a = v(0.0, 0.0, 0.5, 1.0);
        let b = v(1.0, 0.0, -0.5, 1.0);
        let c = v(0.0, 1.0, -1.5, 1.0);
        let pieces = clip_triangle(&[a, b, c]);
        assert_eq!(pieces.len(), 1);
        let [p0, p1, p2] = pieces[0];
        assert_eq!(p0, a);
        assert!((p1 - v(0.5, 0.0, 0.0, 1.0)).length() < 1e-15);
        assert!((p2 - v(0.0, 0.25, 0.0, 1.0)).length() < 1e-15);
    }

    #[test]
    fn vertex_on_the_near_plane_is_kept_once_per_crossing() {
        let a = v(0.0, 0.0, 0.0, 1.0); // exactly on z = 0
        let b = v(1.0, 0.0, -1.0, 1.0);
        let c = v(0.0, 1.0, 0.5, 1.0);
        let polygon = clip_polygon(&[a, b, c]);
        // a kept, a again (t = 0 on a → b), b → c crosses at t = 2/3, then c.
        let bc = b + (2.0 / 3.0) * (c - b);
        assert_eq!(polygon.len(), 4);
        assert_eq!((polygon[0], polygon[1], polygon[3]), (a, a, c));
        assert!((polygon[2] - bc).length() < 1e-15);
        // The fan's first triangle is degenerate (zero area once snapped).
        let pieces = clip_triangle(&[a, b, c]);
        assert_eq!(pieces.len(), 2);
        assert_eq!(pieces[0][0], pieces[0][1]);
    }

    #[test]
    fn guard_band_clipping_cuts_at_g_w() {
        let t = [
            v(0.0, 0.0, 0.5, 1.0),
            v(1000.0, 0.0, 0.5, 1.0),
            v(0.0, 1.0, 0.5, 1.0),
        ];
        let polygon = clip_polygon(&t);
        assert_eq!(polygon.len(), 4);
        assert!(polygon.iter().all(|q| q.x <= GUARD_BAND * q.w + 1e-9));
        assert!(polygon.iter().any(|q| (q.x - GUARD_BAND).abs() < 1e-9));
    }

    #[test]
    fn snapping_rounds_half_to_even() {
        // W = 2: x_fb = x/w + 1. x_fb · 256 = 256 + 256 x / w.
        let snapped = |x: f64| snap(v(x, 0.0, 0.25, 1.0), 2, 2).x;
        assert_eq!(snapped(0.0), 256);
        assert_eq!(snapped(0.5 / 256.0), 256); // 256.5 → 256
        assert_eq!(snapped(1.5 / 256.0), 258); // 257.5 → 258
        assert_eq!(snapped(0.6 / 256.0), 257);
        let s = snap(v(1.0, -1.0, 0.5, 2.0), 4, 8);
        // x_fb = 0.5·2 + 2 = 3, y_fb = −0.5·4 + 4 = 2, z_fb = 0.25.
        assert_eq!((s.x, s.y, s.z), (768, 512, 0.25));
    }

    #[test]
    fn normals_use_the_inverse_transpose() {
        // Non-uniform scale: a 45° normal in object space tilts towards the squashed axis.
        let m = DMat4::from_scale(DVec3::new(2.0, 1.0, 1.0));
        let n = (normal_matrix(m) * DVec3::new(1.0, 1.0, 0.0)).normalize();
        let want = DVec3::new(0.5, 1.0, 0.0).normalize();
        assert!((n - want).length() < 1e-15);
    }
}
