//! Barycentric weights of the original triangle at a pixel centre (RULES.md §6).

use crate::scene::Interpolation;
use glam::{DVec3, DVec4};

/// The pixel centre of `(px, py)` in NDC, as the homogeneous point
/// `(2 (px+0.5)/W − 1, 2 (py+0.5)/H − 1, 1)`.
pub fn pixel_ndc(px: u32, py: u32, width: u32, height: u32) -> DVec3 {
    DVec3::new(
        2.0 * (f64::from(px) + 0.5) / f64::from(width) - 1.0,
        2.0 * (f64::from(py) + 0.5) / f64::from(height) - 1.0,
        1.0,
    )
}

/// The weights `b` of the three original vertices (clip coordinates `clip`) at the NDC
/// point `p`:
///
/// ```text
/// λ_i = dot(cross(c_j, c_k), p)    c_i = (x_i, y_i, w_i), (i, j, k) cyclic
/// perspective-correct: b_i = λ_i / Σ λ
/// affine:              b_i = λ_i w_i / Σ λ_j w_j
/// ```
///
/// When the denominator is zero or not finite (a triangle seen exactly edge-on), every
/// weight is 1/3.
pub fn barycentrics(clip: &[DVec4; 3], p: DVec3, mode: Interpolation) -> DVec3 {
    let c = clip.map(|v| DVec3::new(v.x, v.y, v.w));
    let lambda = DVec3::new(
        c[1].cross(c[2]).dot(p),
        c[2].cross(c[0]).dot(p),
        c[0].cross(c[1]).dot(p),
    );
    let weights = match mode {
        Interpolation::Perspective => lambda,
        Interpolation::Affine => lambda * DVec3::new(clip[0].w, clip[1].w, clip[2].w),
    };
    let sum = weights.x + weights.y + weights.z;
    if sum == 0.0 || !sum.is_finite() {
        return DVec3::splat(1.0 / 3.0);
    }
    weights / sum
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pixel_ndc_spans_minus_one_to_one() {
        assert_eq!(pixel_ndc(0, 0, 2, 4), DVec3::new(-0.5, -0.75, 1.0));
        assert_eq!(pixel_ndc(1, 3, 2, 4), DVec3::new(0.5, 0.75, 1.0));
    }

    #[test]
    fn weights_are_one_at_the_vertices_and_sum_to_one() {
        let clip = [
            DVec4::new(-1.0, -1.0, 0.5, 1.0),
            DVec4::new(4.0, -2.0, 1.0, 4.0),
            DVec4::new(0.0, 2.0, 0.7, 2.0),
        ];
        for mode in [Interpolation::Perspective, Interpolation::Affine] {
            for (i, v) in clip.iter().enumerate() {
                let b = barycentrics(&clip, DVec3::new(v.x / v.w, v.y / v.w, 1.0), mode);
                let mut want = [0.0; 3];
                want[i] = 1.0;
                assert!(
                    (b - DVec3::from(want)).length() < 1e-12,
                    "{mode:?} {i}: {b}"
                );
            }
            let b = barycentrics(&clip, DVec3::new(0.1, 0.2, 1.0), mode);
            assert!((b.x + b.y + b.z - 1.0).abs() < 1e-15);
        }
    }

    #[test]
    fn perspective_weights_recover_the_clip_space_point() {
        // A point with true weights β projects to NDC c/w; b must give back β.
        let clip = [
            DVec4::new(-1.0, -1.0, 0.5, 1.0),
            DVec4::new(4.0, -2.0, 1.0, 4.0),
            DVec4::new(0.0, 2.0, 0.7, 2.0),
        ];
        let beta = DVec3::new(0.2, 0.3, 0.5);
        let c = beta.x * clip[0] + beta.y * clip[1] + beta.z * clip[2];
        let p = DVec3::new(c.x / c.w, c.y / c.w, 1.0);
        let b = barycentrics(&clip, p, Interpolation::Perspective);
        assert!((b - beta).length() < 1e-14, "{b}");
        // Affine weights are the screen-space ones: β_i w_i / Σ β_j w_j.
        let a = barycentrics(&clip, p, Interpolation::Affine);
        let w = DVec3::new(1.0, 4.0, 2.0);
        let want = beta * w / beta.dot(w);
        assert!((a - want).length() < 1e-14, "{a}");
    }
}
