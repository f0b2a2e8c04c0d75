//! A complete default scene around one mesh file (any format [`load_model`] reads):
//! default lights and an automatic camera.

use super::formats::Format;
use super::framing::{auto_camera, frame_camera, world_bounds, Framing, UpAxis};
use super::load::load_model;
use super::types::{Interpolation, Light, LightKind, MeshInstance, Scene, ShadingModel};
use crate::error::{Error, Result};
use glam::Vec3;
use std::path::Path;

/// Ambient intensity `I_a` of [`load_mesh_scene`].
pub const DEFAULT_AMBIENT: Vec3 = Vec3::splat(0.2);
/// Background colour of [`load_mesh_scene`] (and of scene files without one).
pub const DEFAULT_BACKGROUND: Vec3 = Vec3::splat(0.1);

/// The default lights: a white directional key light (intensity 0.9) from the upper
/// left front, travelling along `(0.5, −0.7, −0.6)`, and a weaker (0.35) fill from the
/// right, travelling along `(−0.7, −0.1, −0.4)`. Directional, so they light any scene
/// the same way whatever its size.
pub fn default_lights() -> Vec<Light> {
    vec![
        Light {
            kind: LightKind::Directional {
                direction_world: Vec3::new(0.5, -0.7, -0.6).normalize(),
            },
            intensity: Vec3::splat(0.9),
            attenuation: [1.0, 0.0, 0.0],
        },
        Light {
            kind: LightKind::Directional {
                direction_world: Vec3::new(-0.7, -0.1, -0.4).normalize(),
            },
            intensity: Vec3::splat(0.35),
            attenuation: [1.0, 0.0, 0.0],
        },
    ]
}

/// How [`load_mesh_scene_with`] builds the scene around a mesh file.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MeshSceneOptions {
    pub shading: ShadingModel,
    pub crease_angle_degrees: Option<f32>,
    /// `width / height` of the image.
    pub aspect: f32,
    /// The model axis that points up; `None`: +Z for STL (the 3D-printing and CAD
    /// convention), +Y for every other format.
    pub up: Option<UpAxis>,
    /// The [`frame_camera`] framing; `None`: the bounding-sphere [`auto_camera`] (what
    /// [`load_mesh_scene`] keeps, so that the scenes of the tests and benchmarks built
    /// on it do not change).
    pub framing: Option<Framing>,
}

impl MeshSceneOptions {
    /// Phong, smooth normals, default up and framing.
    pub fn new(aspect: f32) -> Self {
        MeshSceneOptions {
            shading: ShadingModel::Phong,
            crease_angle_degrees: None,
            aspect,
            up: None,
            framing: Some(Framing::default()),
        }
    }
}

/// The up axis a format conventionally uses.
pub fn default_up(format: Format) -> UpAxis {
    match format {
        Format::Stl => UpAxis::PosZ,
        _ => UpAxis::PosY,
    }
}

/// [`load_mesh_scene_with`] with `shading`, `crease_angle_degrees`, `aspect`, the
/// bounding-sphere [`auto_camera`] (as before the framing flags) and otherwise
/// [`MeshSceneOptions::new`].
pub fn load_mesh_scene(
    path: &Path,
    shading: ShadingModel,
    crease_angle_degrees: Option<f32>,
    aspect: f32,
) -> Result<(Scene, Vec<String>)> {
    load_mesh_scene_with(
        path,
        &MeshSceneOptions {
            shading,
            crease_angle_degrees,
            framing: None,
            ..MeshSceneOptions::new(aspect)
        },
    )
}

/// Loads `path` (see [`load_model`]) and builds a scene around it: every mesh placed by
/// the file's transforms, then turned so that `options.up` becomes +Y, with
/// `options.shading`; [`default_lights`], [`DEFAULT_AMBIENT`], the camera of
/// `options.framing`, [`DEFAULT_BACKGROUND`], no culling, perspective-correct
/// interpolation, no depth cue. Returns the loader's warnings.
pub fn load_mesh_scene_with(
    path: &Path,
    options: &MeshSceneOptions,
) -> Result<(Scene, Vec<String>)> {
    let loaded = load_model(path, options.crease_angle_degrees)?;
    let up = options.up.unwrap_or(default_up(loaded.format)).to_y_up();
    let instances: Vec<MeshInstance> = loaded
        .parts
        .into_iter()
        .map(|part| MeshInstance {
            mesh: part.mesh,
            object_to_world: up * part.object_to_world,
            shading: options.shading,
        })
        .collect();
    let camera = match &options.framing {
        Some(framing) => frame_camera(&instances, options.aspect, framing),
        None => world_bounds(&instances).map(|(lo, hi)| auto_camera(lo, hi, options.aspect)),
    }
    .ok_or_else(|| Error::load(path.display().to_string(), None, "no vertices"))?;
    let scene = Scene {
        instances,
        materials: loaded.materials,
        lights: default_lights(),
        ambient: DEFAULT_AMBIENT,
        camera,
        depth_cue: None,
        background: DEFAULT_BACKGROUND,
        cull_back_faces: false,
        interpolation: Interpolation::Perspective,
    };
    super::validate::validate(&scene)?;
    Ok((scene, loaded.warnings))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn teapot_scene_is_framed_and_lit() {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/teapot.obj");
        let (scene, warnings) =
            load_mesh_scene(&path, ShadingModel::Gouraud, None, 16.0 / 9.0).expect("teapot");
        assert!(warnings.is_empty(), "{warnings:?}");
        assert_eq!(scene.triangle_count(), 992);
        assert_eq!(scene.lights.len(), 2);
        assert_eq!(scene.ambient, DEFAULT_AMBIENT);
        assert!(scene
            .instances
            .iter()
            .all(|i| i.shading == ShadingModel::Gouraud));
        let (lo, hi) = world_bounds(&scene.instances).expect("bounds");
        assert_eq!(scene.camera.target_world, (lo + hi) * 0.5);
        // Both lights come from the camera's side, so the visible side is lit.
        let to_eye = scene.camera.eye_world - scene.camera.target_world;
        for light in &scene.lights {
            let LightKind::Directional { direction_world } = light.kind else {
                panic!("directional");
            };
            assert!((direction_world.length() - 1.0).abs() < 1e-6);
            assert!(direction_world.dot(to_eye) < 0.0);
        }
    }

    #[test]
    fn stl_is_z_up_by_default_and_up_is_overridable() {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/20mm-xyz-cube.stl");
        let (scene, _) = load_mesh_scene(&path, ShadingModel::Flat, None, 1.0).expect("stl");
        assert_eq!(scene.instances[0].object_to_world, UpAxis::PosZ.to_y_up());
        let options = MeshSceneOptions {
            up: Some(UpAxis::PosY),
            ..MeshSceneOptions::new(1.0)
        };
        let (scene, _) = load_mesh_scene_with(&path, &options).expect("stl");
        assert_eq!(scene.instances[0].object_to_world, glam::Mat4::IDENTITY);
        assert_eq!(default_up(Format::Ply), UpAxis::PosY);
    }
}
