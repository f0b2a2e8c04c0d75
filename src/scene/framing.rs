//! Automatic framing: world-space bounds of a scene and a camera that shows all of it.

use super::types::{Camera, MeshInstance};
use glam::Vec3;

/// Vertical field of view of [`auto_camera`], degrees.
pub const AUTO_FOV_Y_DEGREES: f32 = 40.0;
/// Direction from the target towards the eye of [`auto_camera`] (before normalizing):
/// in front (+Z), a little to the right and above.
pub const AUTO_VIEW_DIRECTION: Vec3 = Vec3::new(0.3, 0.35, 1.0);
/// Extra room around the bounding sphere (1.05 = 5 % margin).
const MARGIN: f32 = 1.05;

/// Axis-aligned world-space bounds `(min, max)` of every vertex of every instance, or
/// `None` when there are no vertices. Non-finite transformed positions are skipped.
pub fn world_bounds(instances: &[MeshInstance]) -> Option<(Vec3, Vec3)> {
    let mut bounds: Option<(Vec3, Vec3)> = None;
    for instance in instances {
        for &p in &instance.mesh.positions_object {
            let w = instance.object_to_world.transform_point3(p);
            if !w.is_finite() {
                continue;
            }
            bounds = Some(match bounds {
                None => (w, w),
                Some((lo, hi)) => (lo.min(w), hi.max(w)),
            });
        }
    }
    bounds
}

/// A camera looking at the centre of the bounds from [`AUTO_VIEW_DIRECTION`], with a
/// [`AUTO_FOV_Y_DEGREES`] vertical field of view, far enough away that the bounding
/// sphere fits both vertically and horizontally (for `aspect = width / height`), with
/// near and far planes bracketing the sphere. Degenerate bounds (a point) are treated as
/// a sphere of radius 1; a non-positive or non-finite aspect as 1.
pub fn auto_camera(scene_bounds_min: Vec3, scene_bounds_max: Vec3, aspect: f32) -> Camera {
    let aspect = if aspect.is_finite() && aspect > 0.0 {
        aspect
    } else {
        1.0
    };
    let centre = (scene_bounds_min + scene_bounds_max) * 0.5;
    let mut radius = (scene_bounds_max - scene_bounds_min).length() * 0.5;
    if !(radius.is_finite() && radius > 0.0) {
        radius = 1.0;
    }
    let half_y = (AUTO_FOV_Y_DEGREES * 0.5).to_radians();
    let half_x = (half_y.tan() * aspect).atan();
    // The sphere's tangent cone must fit in the narrower of the two half-angles.
    let distance = radius * MARGIN / half_y.min(half_x).sin();
    let eye = centre + AUTO_VIEW_DIRECTION.normalize() * distance;
    Camera {
        eye_world: eye,
        target_world: centre,
        up_world: Vec3::Y,
        fov_y_degrees: AUTO_FOV_Y_DEGREES,
        near: (distance - 2.0 * radius).max(distance * 0.01),
        far: distance + 2.0 * radius,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::shapes::uv_sphere;
    use crate::scene::ShadingModel;
    use glam::{Mat4, Vec4Swizzles};

    #[test]
    fn bounds_follow_the_transform() {
        let sphere = uv_sphere(1.0, 16, 8);
        let instances = vec![
            MeshInstance {
                mesh: sphere.clone(),
                object_to_world: Mat4::from_translation(Vec3::new(10.0, 0.0, 0.0)),
                shading: ShadingModel::Phong,
            },
            MeshInstance {
                mesh: sphere,
                object_to_world: Mat4::from_scale(Vec3::splat(2.0)),
                shading: ShadingModel::Flat,
            },
        ];
        let (lo, hi) = world_bounds(&instances).expect("bounds");
        assert!((lo - Vec3::new(-2.0, -2.0, -2.0)).length() < 1e-5, "{lo}");
        assert!((hi - Vec3::new(11.0, 2.0, 2.0)).length() < 1e-5, "{hi}");
        assert_eq!(world_bounds(&[]), None);
    }

    /// Every corner of the bounds projects inside the image, with near/far around it.
    fn assert_frames(lo: Vec3, hi: Vec3, aspect: f32) {
        let camera = auto_camera(lo, hi, aspect);
        assert!(camera.near > 0.0 && camera.far > camera.near);
        let to_clip = camera.world_rel_to_clip(aspect);
        for i in 0..8 {
            let corner = Vec3::new(
                if i & 1 == 0 { lo.x } else { hi.x },
                if i & 2 == 0 { lo.y } else { hi.y },
                if i & 4 == 0 { lo.z } else { hi.z },
            );
            let clip = to_clip * (corner - camera.eye_world).extend(1.0);
            let ndc = clip.xyz() / clip.w;
            assert!(ndc.x.abs() < 1.0 && ndc.y.abs() < 1.0, "{corner} → {ndc}");
            assert!(ndc.z > 0.0 && ndc.z < 1.0, "{corner} depth {}", ndc.z);
        }
    }

    #[test]
    fn auto_camera_frames_the_bounds() {
        let (lo, hi) = (Vec3::new(-1.0, -0.5, -3.0), Vec3::new(4.0, 2.0, 1.0));
        for aspect in [0.5, 1.0, 16.0 / 9.0, 3.0] {
            assert_frames(lo, hi, aspect);
        }
        let camera = auto_camera(lo, hi, 1.0);
        assert_eq!(camera.target_world, Vec3::new(1.5, 0.75, -1.0));
        assert_eq!(camera.fov_y_degrees, 40.0);
        let dir = (camera.eye_world - camera.target_world).normalize();
        assert!((dir - AUTO_VIEW_DIRECTION.normalize()).length() < 1e-5);
    }

    #[test]
    fn auto_camera_survives_degenerate_bounds() {
        let camera = auto_camera(Vec3::ONE, Vec3::ONE, 0.0);
        assert!(camera.eye_world.is_finite());
        assert!(camera.near > 0.0 && camera.far > camera.near);
        assert_frames(Vec3::ZERO, Vec3::new(0.0, 0.0, 1.0), 2.0);
    }
}
