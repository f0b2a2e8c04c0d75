//! The depth window of a view: the depth-buffer values (0 at the near plane, 1 at the far
//! one) that the scene's bounding box spans, which the kernels cut into
//! [`DEPTH_LEVELS`] levels (`shaders/compute/common.glsl`, `depth_level`). Setup gives each
//! record the level of a bound below its depths, and raster passes over batches of records
//! whose levels all lie above the level of the farthest depth a tile keeps. Correctness does
//! not depend on the window (a level is a non-decreasing function of depth whatever the
//! window); a window that fits the scene makes the levels fine enough to tell the far side of
//! an object from its near side.

use super::constants::DEPTH_LEVELS;
use crate::scene::{box_corners, Camera};
use glam::Vec3;

/// `[lowest depth, levels per unit depth]` of the box `bounds` (world space) seen by
/// `camera`: the kernels' `clip_range.zw`. `[0, 0]` (every record at level 0, so none is
/// passed over) without bounds or when the box spans no depth inside the view volume.
pub fn depth_window(bounds: Option<(Vec3, Vec3)>, camera: &Camera) -> [f32; 2] {
    let Some((lo, hi)) = bounds else {
        return [0.0, 0.0];
    };
    let eye = camera.eye_world.as_dvec3();
    let forward = camera.forward_world().as_dvec3();
    // View depth is affine in the point, so its extremes over the box are at corners, and the
    // depth-buffer value is non-decreasing in view depth.
    let (mut near_depth, mut far_depth) = (f64::INFINITY, f64::NEG_INFINITY);
    for corner in box_corners(lo, hi) {
        let d = (corner.as_dvec3() - eye).dot(forward);
        near_depth = near_depth.min(d);
        far_depth = far_depth.max(d);
    }
    let z_lo = buffer_depth(camera, near_depth);
    let z_hi = buffer_depth(camera, far_depth);
    if z_hi <= z_lo {
        // (neither is a NaN: buffer_depth)
        return [0.0, 0.0];
    }
    [
        z_lo as f32,
        (f64::from(DEPTH_LEVELS) / (z_hi - z_lo)) as f32,
    ]
}

/// The depth-buffer value of view depth `d`, clamped to [0, 1] (0 for a NaN).
fn buffer_depth(camera: &Camera, d: f64) -> f64 {
    let (n, f) = (f64::from(camera.near), f64::from(camera.far));
    let z = match camera.ortho_height {
        Some(_) => (d - n) / (f - n),
        None if d > 0.0 => f * (d - n) / (d * (f - n)),
        None => 0.0,
    };
    if z.is_nan() {
        0.0
    } else {
        z.clamp(0.0, 1.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn camera(ortho_height: Option<f32>) -> Camera {
        Camera {
            eye_world: Vec3::new(0.0, 0.0, 5.0),
            target_world: Vec3::ZERO,
            up_world: Vec3::Y,
            fov_y_degrees: 40.0,
            near: 0.5,
            far: 10.0,
            ortho_height,
        }
    }

    /// The window's ends are the depths of the box's nearest and farthest faces, as the
    /// projection matrix the kernels use maps them.
    #[test]
    fn window_spans_the_box_depths() {
        let cam = camera(None);
        let bounds = Some((Vec3::splat(-1.0), Vec3::splat(1.0)));
        let [low, scale] = depth_window(bounds, &cam);
        let clip = cam.view_to_clip(1.0);
        let z_at = |d: f32| {
            let c = clip * glam::Vec4::new(0.0, 0.0, -d, 1.0);
            c.z / c.w
        };
        assert!((low - z_at(4.0)).abs() < 1e-6, "{low} vs {}", z_at(4.0));
        let high = low + DEPTH_LEVELS as f32 / scale;
        assert!((high - z_at(6.0)).abs() < 1e-5, "{high} vs {}", z_at(6.0));

        let ortho = camera(Some(3.0));
        let [low, scale] = depth_window(bounds, &ortho);
        assert!((low - 3.5 / 9.5).abs() < 1e-6);
        assert!((DEPTH_LEVELS as f32 / scale - 2.0 / 9.5).abs() < 1e-6);
    }

    /// A box reaching behind the eye starts at depth 0; one wholly beyond the far plane, or
    /// no box, leaves every record at level 0.
    #[test]
    fn window_clamps_to_the_view_volume() {
        let cam = camera(None);
        let [low, scale] = depth_window(Some((Vec3::splat(-1.0), Vec3::new(1.0, 1.0, 8.0))), &cam);
        assert_eq!(low, 0.0);
        assert!(scale > 0.0);
        let beyond = Some((Vec3::new(-1.0, -1.0, -30.0), Vec3::new(1.0, 1.0, -20.0)));
        assert_eq!(depth_window(beyond, &cam), [0.0, 0.0]);
        assert_eq!(depth_window(None, &cam), [0.0, 0.0]);
    }
}
