//! `tileshade render`: assemble the scene from the mesh / scene file / flags, render it
//! with the chosen backend, write the PNG.

use super::args::{Backend as BackendArg, InterpolationArg, RenderArgs, ShadingArg};
use crate::backend::{self, BackendKind};
use crate::error::Result;
use crate::frame::RenderOptions;
use crate::png_file::{check_png_path, write_png_atomically};
use crate::scene::{self, Interpolation, Scene, ShadingModel};
use glam::Vec3;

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
struct Assembled {
    scene: Scene,
    size: (u32, u32),
    warnings: Vec<String>,
}

fn assemble(args: &RenderArgs) -> Result<Assembled> {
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
    } else if let Some(path) = &args.mesh {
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

/// With `--validation`, any message of the layer fails the run.
fn check_validation(messages: &[String]) -> Result<()> {
    if messages.is_empty() {
        return Ok(());
    }
    Err(crate::Error::invalid(format!(
        "the validation layer reported {} problem(s):\n{}",
        messages.len(),
        messages.join("\n")
    )))
}

/// Runs `tileshade render`.
pub fn run(args: &RenderArgs) -> Result<()> {
    check_png_path(&args.output)?;
    let assembled = assemble(args)?;
    for w in &assembled.warnings {
        eprintln!("warning: {w}");
    }
    let (width, height) = assembled.size;
    let options = RenderOptions::new(width, height);
    let kind = match args.backend {
        BackendArg::Compute => BackendKind::Compute,
        BackendArg::VkGraphics => BackendKind::VkGraphics,
        BackendArg::Reference => BackendKind::Reference,
    };
    let config = super::backend_config(args.device.as_deref(), args.validation);
    let mut renderer = backend::open(kind, &config)?;
    let (frame, stats) = renderer.render(&assembled.scene, &options)?;
    check_validation(&renderer.validation_messages())?;
    if args.stats {
        println!("{}", stats.detail);
    }
    write_png_atomically(&args.output, frame.width, frame.height, &frame.rgba8)?;
    eprintln!("wrote {} ({}x{})", args.output.display(), width, height);
    Ok(())
}
