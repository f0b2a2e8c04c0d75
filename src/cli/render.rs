//! `tileshade render`: assemble the scene from the mesh / scene file / flags, and what
//! image and files the flags ask for; the batch of inputs × views is `batch.rs`.

use super::args::{Backend as BackendArg, InterpolationArg, PolygonsArg, RenderArgs, ShadingArg};
use crate::backend::BackendKind;
use crate::error::Result;
use crate::outputs::{FileFormat, ImageRequest, OutputKind, PngBits, WriteOptions};
use crate::scene::{self, Interpolation, PolygonMode, Scene, ShadingModel};
use glam::Vec3;
use std::path::Path;

/// Default size for a mesh given on the command line.
const MESH_DEFAULT_SIZE: (u32, u32) = scene::DEFAULT_IMAGE_SIZE;

fn shading_model(arg: ShadingArg) -> ShadingModel {
    match arg {
        ShadingArg::Flat => ShadingModel::Flat,
        ShadingArg::Gouraud => ShadingModel::Gouraud,
        ShadingArg::Phong => ShadingModel::Phong,
    }
}

/// The scene, its image size and the warnings produced while loading it.
pub(super) struct Assembled {
    pub scene: Scene,
    pub size: (u32, u32),
    pub warnings: Vec<String>,
}

/// The scene of `mesh` (or of the scene file or the demo when `None`) with every flag of
/// `args` applied.
pub(super) fn assemble(args: &RenderArgs, mesh: Option<&Path>) -> Result<Assembled> {
    let shading = args.shading.map(shading_model);
    let mut camera_is_auto;
    let (mut scene, size, warnings) = if let Some(path) = &args.scene {
        let loaded = scene::load_scene_file(path)?;
        camera_is_auto = loaded.camera_is_auto;
        let size = args
            .size
            .or(loaded.image_size)
            .unwrap_or(scene::DEFAULT_IMAGE_SIZE);
        (loaded.scene, size, loaded.warnings)
    } else if let Some(path) = mesh {
        let size = args.size.unwrap_or(MESH_DEFAULT_SIZE);
        let aspect = size.0 as f32 / size.1 as f32;
        let options = scene::MeshSceneOptions {
            shading: shading.unwrap_or(ShadingModel::Phong),
            crease_angle_degrees: args.crease_angle,
            aspect,
            up: args.up,
            framing: Some(scene::Framing {
                ortho: args.ortho,
                ..scene::Framing::from_flags(
                    args.fill,
                    args.view,
                    args.azimuth,
                    args.elevation,
                    args.fov,
                )
            }),
        };
        let (scene, warnings) = scene::load_mesh_scene_with(path, &options)?;
        camera_is_auto = false;
        (scene, size, warnings)
    } else {
        camera_is_auto = false;
        (
            scene::demo_scene(),
            args.size.unwrap_or(scene::DEMO_SIZE),
            Vec::new(),
        )
    };
    if let Some(model) = shading {
        for instance in &mut scene.instances {
            instance.shading = model;
        }
    }
    if let Some(p) = args.polygons {
        let mode = match p {
            PolygonsArg::Triangles => PolygonMode::Triangles,
            PolygonsArg::Scanline => PolygonMode::Scanline,
        };
        for polygons in scene
            .instances
            .iter_mut()
            .filter_map(|i| i.mesh.polygons.as_mut())
        {
            polygons.mode = mode;
        }
    }
    if let Some(i) = args.interpolation {
        scene.interpolation = match i {
            InterpolationArg::Perspective => Interpolation::Perspective,
            InterpolationArg::Affine => Interpolation::Affine,
        };
    }
    if args.cull_back_faces {
        scene.cull_back_faces = true;
    }
    if let Some(a) = args.ambient {
        scene.ambient = Vec3::from_array(a);
    }
    if let Some(b) = args.background {
        scene.background = Vec3::from_array(b);
    }
    if let (Some(eye), Some(target)) = (args.eye, args.target) {
        scene.camera.eye_world = Vec3::from_array(eye);
        scene.camera.target_world = Vec3::from_array(target);
        camera_is_auto = false;
        if let Some((lo, hi)) = scene::world_bounds(&scene.instances) {
            // Keep the whole scene between the clip planes when the user moves the eye.
            let radius = (hi - lo).length() * 0.5;
            let distance = (scene.camera.eye_world - (lo + hi) * 0.5).length();
            (scene.camera.near, scene.camera.far) =
                scene::clip_planes(distance - radius, distance + radius);
        }
    }
    if camera_is_auto {
        if let Some((lo, hi)) = scene::world_bounds(&scene.instances) {
            scene.camera = scene::auto_camera(lo, hi, size.0 as f32 / size.1 as f32);
        }
    }
    scene::SceneOverrides {
        color: args.color.map(Vec3::from_array),
        specular: args.specular.map(Vec3::from_array),
        shininess: args.shininess,
        lights: args.light.clone(),
    }
    .apply(&mut scene);
    if let Some(fov) = args.fov {
        scene.camera.fov_y_degrees = fov;
    }
    if args.ortho && scene.camera.ortho_height.is_none() {
        scene.camera.ortho_height = Some(scene::framing::matching_ortho_height(&scene.camera));
    }
    scene::validate(&scene)?;
    Ok(Assembled {
        scene,
        size,
        warnings,
    })
}

/// The backend `--backend` names.
pub(super) fn backend_kind(arg: BackendArg) -> BackendKind {
    match arg {
        BackendArg::Compute => BackendKind::Compute,
        BackendArg::VkGraphics => BackendKind::VkGraphics,
        BackendArg::Reference => BackendKind::Reference,
    }
}

/// The image `args` ask for at `size`.
pub(super) fn image_request(args: &RenderArgs, (width, height): (u32, u32)) -> ImageRequest {
    ImageRequest {
        ssaa: args.ssaa,
        outputs: args.outputs,
        transparent: args.transparent,
        keep_linear: args.png_bits == 16,
        // What the statistics print; on lavapipe a timestamp after each pass costs ~0.1 ms.
        time_passes: args.stats || args.stats_json.is_some(),
        keep_back_faces: args.keep_back_faces,
        ..ImageRequest::new(width, height)
    }
}

/// How the files of `args` are encoded when the colour image is `color`; errors (before
/// anything renders) for JPEG with 16 bits or alpha.
pub(super) fn write_options(args: &RenderArgs, color: FileFormat) -> Result<WriteOptions> {
    let jpeg_colour = color == FileFormat::Jpeg && args.outputs.contains(OutputKind::Color);
    if jpeg_colour && (args.transparent || args.png_bits == 16) {
        return Err(crate::Error::invalid(format!(
            "--output {}: JPEG is 8-bit RGB (no --transparent, no --png-bits 16): write a .png",
            args.output.display()
        )));
    }
    Ok(WriteOptions {
        outputs: args.outputs,
        color,
        bits: if args.png_bits == 16 {
            PngBits::Sixteen
        } else {
            PngBits::Eight
        },
    })
}

/// Runs `tileshade render`.
pub fn run(args: &RenderArgs) -> Result<()> {
    super::batch::run(args)
}
