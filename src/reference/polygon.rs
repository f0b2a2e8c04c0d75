//! Faces with more than three corners (RULES.md §7 flat shading of a polygon, §8 scanline
//! interpolation): the polygon's one flat colour, and the weights of its corners at a pixel
//! when its mesh asks for scanline interpolation.

use super::geometry::Vertex;
use super::shading::{self, shade_point_coloured};
use crate::scene::{Interpolation, Material, Scene};
use glam::{DVec3, DVec4};

/// Twice the vector area of the polygon `p` (Newell's normal, summed as the fan
/// `Σ (p_k − p_0) × (p_k+1 − p_0)`); its direction is the polygon's normal.
pub fn vector_area(p: &[DVec3]) -> DVec3 {
    let Some(&p0) = p.first() else {
        return DVec3::ZERO;
    };
    p[1..]
        .windows(2)
        .map(|e| (e[0] - p0).cross(e[1] - p0))
        .sum()
}

/// The unit normal of a polygon (its vector area), turned towards the sum of its vertex
/// normals `n`; zero when the polygon has no area.
pub fn polygon_normal(p: &[DVec3], n: &[DVec3]) -> DVec3 {
    let face = vector_area(p).normalize_or_zero();
    if face.dot(n.iter().sum()) < 0.0 {
        -face
    } else {
        face
    }
}

/// The one flat colour of a polygon: lit at its centroid (the mean of its corners) with
/// [`polygon_normal`], with the mean of its vertex colours (1 without).
pub fn flat_colour(
    scene: &Scene,
    material: &Material,
    corners: &[Vertex],
    colours: Option<&[DVec3]>,
) -> DVec3 {
    let p: Vec<DVec3> = corners.iter().map(|v| v.p_world_rel).collect();
    let n: Vec<DVec3> = corners.iter().map(|v| v.n_world).collect();
    let count = corners.len() as f64;
    let centroid = p.iter().sum::<DVec3>() / count;
    let colour = colours.map_or(DVec3::ONE, |c| c.iter().sum::<DVec3>() / count);
    shade_point_coloured(scene, material, colour, centroid, polygon_normal(&p, &n))
}

/// One crossing of the scan line with a polygon edge `a → b`.
#[derive(Clone, Copy, Debug)]
struct Crossing {
    /// NDC x of the crossing.
    x: f64,
    a: usize,
    b: usize,
    /// Where along the edge, in screen space: 0 at `a`, 1 at `b`.
    t: f64,
}

/// The weights of the polygon's corners (clip coordinates `clip`) at the NDC pixel centre
/// `p`, by scanline interpolation: the edges `k → k+1` whose NDC y range `[y_a, y_b)`
/// (half open, so a vertex on the scan line counts once and horizontal edges never) holds
/// `p.y` are crossed at `x = x_a + t (x_b − x_a)`, `t = (p.y − y_a)/(y_b − y_a)`; the
/// crossings pair up left to right (even–odd) and the span holding `p.x` is
/// `[x_L, x_R)`, `s = (p.x − x_L)/(x_R − x_L)`. Perspective-correct: the corner weights
/// `(1−s)(1−t_L), (1−s) t_L, s (1−t_R), s t_R` divided by each corner's `w`, then
/// normalized (attributes over `w` and `1/w` are linear along the edges and the span);
/// affine: as they are.
///
/// `None` when a corner has `w ≤ 0` or is not finite, or when `p` lies in no span (then the
/// pixel is interpolated over its triangle as in triangles mode).
pub fn scanline_weights(
    clip: &[DVec4],
    p: DVec3,
    mode: Interpolation,
) -> Option<[(usize, f64); 4]> {
    if clip.iter().any(|c| c.w <= 0.0 || !c.is_finite()) {
        return None;
    }
    let ndc: Vec<(f64, f64)> = clip.iter().map(|c| (c.x / c.w, c.y / c.w)).collect();
    let mut left: Option<Crossing> = None;
    let mut right: Option<Crossing> = None;
    let mut on_left = 0usize;
    for a in 0..ndc.len() {
        let b = (a + 1) % ndc.len();
        let ((xa, ya), (xb, yb)) = (ndc[a], ndc[b]);
        if (ya <= p.y) == (yb <= p.y) {
            continue;
        }
        let t = (p.y - ya) / (yb - ya);
        let crossing = Crossing {
            x: xa + t * (xb - xa),
            a,
            b,
            t,
        };
        if crossing.x <= p.x {
            on_left += 1;
            if left.is_none_or(|l| crossing.x > l.x) {
                left = Some(crossing);
            }
        } else if right.is_none_or(|r| crossing.x < r.x) {
            right = Some(crossing);
        }
    }
    let (l, r) = (left?, right?);
    if on_left.is_multiple_of(2) {
        return None;
    }
    let s = (p.x - l.x) / (r.x - l.x);
    let mut weights = [
        (l.a, (1.0 - s) * (1.0 - l.t)),
        (l.b, (1.0 - s) * l.t),
        (r.a, s * (1.0 - r.t)),
        (r.b, s * r.t),
    ];
    if mode == Interpolation::Perspective {
        for (k, w) in &mut weights {
            *w /= clip[*k].w;
        }
        let sum: f64 = weights.iter().map(|(_, w)| w).sum();
        if !(sum > 0.0 && sum.is_finite()) {
            return None;
        }
        for (_, w) in &mut weights {
            *w /= sum;
        }
    }
    Some(weights)
}

/// A polygon of a scanline-mode mesh, as the per-pixel stage needs it.
#[derive(Clone, Debug)]
pub struct ScanlinePolygon {
    pub clip: Vec<DVec4>,
    pub p_world_rel: Vec<DVec3>,
    pub n_world: Vec<DVec3>,
    pub view_depth: Vec<f64>,
    /// The vertex colours when the mesh has them.
    pub colours: Option<Vec<DVec3>>,
    /// The lit colour at each corner (Gouraud meshes only).
    pub gouraud: Option<Vec<DVec3>>,
    pub material: usize,
}

impl ScanlinePolygon {
    /// The polygon of corners `v` (colours `colours`), lit at the corners when `gouraud`.
    pub fn new(
        scene: &Scene,
        material: usize,
        v: &[Vertex],
        colours: Option<Vec<DVec3>>,
        gouraud: bool,
    ) -> Self {
        let m = &scene.materials[material];
        let colour_at = |i: usize| colours.as_ref().map_or(DVec3::ONE, |c| c[i]);
        let gouraud = gouraud.then(|| {
            v.iter()
                .enumerate()
                .map(|(i, v)| {
                    shade_point_coloured(scene, m, colour_at(i), v.p_world_rel, v.n_world)
                })
                .collect()
        });
        ScanlinePolygon {
            clip: v.iter().map(|v| v.clip).collect(),
            p_world_rel: v.iter().map(|v| v.p_world_rel).collect(),
            n_world: v.iter().map(|v| v.n_world).collect(),
            view_depth: v.iter().map(|v| v.view_depth).collect(),
            colours,
            gouraud,
            material,
        }
    }

    /// The colour `I'` (depth cue applied, not clamped) with corner weights `w`;
    /// `face_normal` is used where the interpolated normal has zero length.
    pub fn shade(&self, scene: &Scene, w: &[(usize, f64); 4], face_normal: DVec3) -> DVec3 {
        let mix = |a: &[DVec3]| w.iter().map(|&(k, x)| x * a[k]).sum::<DVec3>();
        let i = match &self.gouraud {
            Some(lit) => mix(lit),
            None => {
                let p = mix(&self.p_world_rel);
                let n = mix(&self.n_world);
                let n = if n.length_squared() == 0.0 {
                    face_normal
                } else {
                    n.normalize()
                };
                let colour = self.colours.as_deref().map_or(DVec3::ONE, mix);
                shade_point_coloured(scene, &scene.materials[self.material], colour, p, n)
            }
        };
        let d_v: f64 = w.iter().map(|&(k, x)| x * self.view_depth[k]).sum();
        shading::apply_depth_cue(scene.depth_cue.as_ref(), i, d_v)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn clip(x: f64, y: f64, w: f64) -> DVec4 {
        DVec4::new(x * w, y * w, 0.5 * w, w)
    }

    #[test]
    fn vector_area_of_a_unit_square_is_twice_its_area() {
        let p = [DVec3::ZERO, DVec3::X, DVec3::new(1.0, 1.0, 0.0), DVec3::Y];
        assert_eq!(vector_area(&p), DVec3::new(0.0, 0.0, 2.0));
        let n = [DVec3::NEG_Z; 4];
        assert_eq!(polygon_normal(&p, &n), DVec3::NEG_Z);
    }

    #[test]
    fn scanline_weights_of_a_square_are_bilinear() {
        // Square [-1, 1]² in NDC, corners counter-clockwise from (-1, -1).
        let c = [
            clip(-1.0, -1.0, 1.0),
            clip(1.0, -1.0, 1.0),
            clip(1.0, 1.0, 1.0),
            clip(-1.0, 1.0, 1.0),
        ];
        let w =
            scanline_weights(&c, DVec3::new(0.5, 0.0, 1.0), Interpolation::Affine).expect("inside");
        // Left edge 3 → 0 at t = 0.5, right edge 1 → 2 at t = 0.5, s = 0.75.
        let mut by_corner = [0.0; 4];
        for (k, x) in w {
            by_corner[k] += x;
        }
        assert_eq!(by_corner, [0.125, 0.375, 0.375, 0.125]);
        // Perspective with equal w is the same.
        let w = scanline_weights(&c, DVec3::new(0.5, 0.0, 1.0), Interpolation::Perspective)
            .expect("inside");
        assert!((w.iter().map(|&(_, x)| x).sum::<f64>() - 1.0).abs() < 1e-15);
        assert!(scanline_weights(&c, DVec3::new(1.5, 0.0, 1.0), Interpolation::Affine).is_none());
    }

    #[test]
    fn a_non_convex_polygon_uses_the_span_holding_the_pixel() {
        // A "U": the scan line y = 0.5 crosses four edges; x = 0 lies in the notch.
        let u = [
            (-1.0, -1.0),
            (1.0, -1.0),
            (1.0, 1.0),
            (0.5, 1.0),
            (0.5, 0.0),
            (-0.5, 0.0),
            (-0.5, 1.0),
            (-1.0, 1.0),
        ];
        let c: Vec<DVec4> = u.iter().map(|&(x, y)| clip(x, y, 1.0)).collect();
        let at = |x: f64| scanline_weights(&c, DVec3::new(x, 0.5, 1.0), Interpolation::Affine);
        assert!(at(0.0).is_none(), "the notch is outside");
        let w = at(0.75).expect("the right prong");
        // Span from the edge 3 → 4 (x = 0.5) to the edge 1 → 2 (x = 1): s = 0.5;
        let corners: Vec<usize> = w.iter().map(|&(k, _)| k).collect();
        assert_eq!(corners, [3, 4, 1, 2]);
        // t = 0.5 on 3 → 4, t = 0.75 on 1 → 2.
        assert_eq!(w.map(|(_, x)| x), [0.25, 0.25, 0.125, 0.375]);
    }
}
