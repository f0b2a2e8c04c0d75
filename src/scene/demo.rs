//! The built-in demo: one coarse sphere shaded three ways, side by side.

use super::shapes::uv_sphere;
use super::types::{
    Camera, Interpolation, Light, LightKind, Material, MeshInstance, Scene, ShadingModel,
};
use glam::{Mat4, Vec3};

/// Suggested image size (width, height) for [`demo_scene`]; its camera is framed for it.
pub const DEMO_SIZE: (u32, u32) = (960, 400);

/// Sphere tessellation of the demo: coarse, so that flat facets and Gouraud's polygonal
/// silhouette and smeared highlights are easy to see.
pub const DEMO_SEGMENTS: u32 = 24;
/// See [`DEMO_SEGMENTS`].
pub const DEMO_RINGS: u32 = 12;

/// Three copies of a 24 × 12 UV sphere of radius 1 at x = −2.4, 0, 2.4, shaded flat,
/// Gouraud and Phong (left to right), in a neutral blue-grey with a clear highlight
/// (`k_s` 0.6, `n` 40), lit by a warm reddish-white key light at the upper left and a
/// weaker bluish point light at the right, ambient 0.15, on a dark-grey background.
/// The camera frames all three for [`DEMO_SIZE`].
pub fn demo_scene() -> Scene {
    let sphere = uv_sphere(1.0, DEMO_SEGMENTS, DEMO_RINGS);
    let shadings = [
        ShadingModel::Flat,
        ShadingModel::Gouraud,
        ShadingModel::Phong,
    ];
    let instances = shadings
        .iter()
        .zip([-2.4f32, 0.0, 2.4])
        .map(|(&shading, x)| MeshInstance {
            mesh: sphere.clone(),
            object_to_world: Mat4::from_translation(Vec3::new(x, 0.0, 0.0)),
            shading,
        })
        .collect();
    let diffuse = Vec3::new(0.45, 0.5, 0.62);
    let material = Material {
        name: "demo blue-grey".to_string(),
        ambient: diffuse,
        diffuse,
        specular: Vec3::splat(0.6),
        shininess: 40.0,
        maps: Default::default(),
    };
    let lights = vec![
        Light {
            kind: LightKind::Point {
                position_world: Vec3::new(-4.0, 4.0, 5.0),
            },
            intensity: Vec3::new(1.0, 0.82, 0.75),
            attenuation: [1.0, 0.0, 0.0],
        },
        Light {
            kind: LightKind::Point {
                position_world: Vec3::new(5.0, 1.5, 3.5),
            },
            intensity: Vec3::new(0.3, 0.42, 0.9),
            attenuation: [1.0, 0.0, 0.0],
        },
    ];
    Scene {
        instances,
        materials: vec![material],
        lights,
        ambient: Vec3::splat(0.15),
        camera: Camera {
            eye_world: Vec3::new(0.0, 0.8, 6.5),
            target_world: Vec3::ZERO,
            up_world: Vec3::Y,
            fov_y_degrees: 30.0,
            near: 1.0,
            far: 20.0,
            ortho_height: None,
        },
        depth_cue: None,
        background: Vec3::splat(0.12),
        cull_back_faces: false,
        interpolation: Interpolation::Perspective,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec4Swizzles;

    #[test]
    fn demo_spheres_are_in_view_left_to_right() {
        let scene = demo_scene();
        let aspect = DEMO_SIZE.0 as f32 / DEMO_SIZE.1 as f32;
        let to_clip = scene.camera.world_rel_to_clip(aspect);
        let expected = [
            ShadingModel::Flat,
            ShadingModel::Gouraud,
            ShadingModel::Phong,
        ];
        let mut last_x = f32::NEG_INFINITY;
        for (instance, shading) in scene.instances.iter().zip(expected) {
            assert_eq!(instance.shading, shading);
            for &p in &instance.mesh.positions_object {
                let world = instance.object_to_world.transform_point3(p);
                let clip = to_clip * (world - scene.camera.eye_world).extend(1.0);
                let ndc = clip.xyz() / clip.w;
                assert!(ndc.x.abs() < 0.98 && ndc.y.abs() < 0.98, "{ndc}");
                assert!(ndc.z > 0.0 && ndc.z < 1.0);
            }
            let centre = instance.object_to_world.transform_point3(Vec3::ZERO);
            assert!(centre.x > last_x);
            last_x = centre.x;
        }
        assert_eq!(scene.triangle_count(), 3 * (2 * 24 + 10 * 48));
    }

    #[test]
    fn every_sphere_faces_both_lights() {
        // Each light is in front of every sphere (towards the camera), so the highlight
        // direction (half vector) lies on the visible side.
        let scene = demo_scene();
        for instance in &scene.instances {
            let centre = instance.object_to_world.transform_point3(Vec3::ZERO);
            let v = (scene.camera.eye_world - centre).normalize();
            for light in &scene.lights {
                let LightKind::Point { position_world } = light.kind else {
                    panic!("demo lights are point lights");
                };
                let l = (position_world - centre).normalize();
                assert!((l + v).normalize().dot(v) > 0.5);
            }
        }
    }
}
