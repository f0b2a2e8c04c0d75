//! `Backend::render_views`: several cameras of one scene from one upload of its geometry
//! give exactly the frames of separate renders, and a scene with other geometry of the
//! same sizes never sees the previous scene's vertices.

mod common;

use common::{assert_matches_reference, data_path, mesh_scene, reference, render};
use tileshade::scene::{frame_camera, Framing};
use tileshade::{Backend, Camera, ComputeBackend, Frame, RenderOptions, Scene, ShadingModel};

/// The frames of `render_views`, checking that the validation layer stayed silent.
fn views(
    renderer: &mut ComputeBackend,
    scene: &Scene,
    cameras: &[Camera],
    options: &RenderOptions,
) -> Vec<Frame> {
    let mut frames = Vec::new();
    renderer
        .render_views(scene, cameras, options, &mut |outcome| {
            assert_eq!(outcome.index, frames.len());
            assert!(outcome.validation.is_empty(), "{:?}", outcome.validation);
            frames.push(outcome.result.expect("view renders").0);
            Ok(())
        })
        .expect("render_views");
    frames
}

fn with_camera(scene: &Scene, camera: Camera) -> Scene {
    Scene {
        camera,
        ..scene.clone()
    }
}

#[test]
fn views_equal_separate_renders_and_geometry_is_never_stale() {
    let mut batch = gpu_or_skip!();
    let mut single = gpu_or_skip!();
    let options = common::all_outputs(64, 48);
    let aspect = 64.0 / 48.0;
    let teapot = mesh_scene(&data_path("teapot.obj"), ShadingModel::Phong, 64, 48);
    // Other vertices, same counts: the same buffer sizes, so only the upload tells them apart.
    let mut squashed = teapot.clone();
    for p in &mut squashed.instances[0].mesh.positions_object {
        *p *= glam::Vec3::new(1.0, 0.5, 1.4);
    }
    let cameras: Vec<Camera> = [0.0, 120.0, 240.0]
        .iter()
        .map(|&azimuth_degrees| {
            let framing = Framing {
                azimuth_degrees,
                ..Framing::default()
            };
            frame_camera(&teapot.instances, aspect, &framing).expect("camera")
        })
        .collect();
    let mut seen: Vec<Vec<Frame>> = Vec::new();
    for scene in [&teapot, &squashed, &teapot] {
        let frames = views(&mut batch, scene, &cameras, &options);
        for (i, (frame, camera)) in frames.iter().zip(&cameras).enumerate() {
            let alone = render(&mut single, &with_camera(scene, *camera), &options);
            assert!(*frame == alone, "view {i}: render_views = render");
        }
        seen.push(frames);
    }
    assert_eq!(
        seen[0], seen[2],
        "the same scene again renders the same frames"
    );
    for i in 0..cameras.len() {
        assert_ne!(
            seen[0][i].rgba8, seen[1][i].rgba8,
            "view {i}: other geometry, other image"
        );
        for j in i + 1..cameras.len() {
            assert_ne!(
                seen[0][i].rgba8, seen[0][j].rgba8,
                "views {i} and {j} differ"
            );
        }
    }
    // The oracle: the f64 reference renders the second scene's views the same way.
    for (i, camera) in cameras.iter().enumerate() {
        let scene = with_camera(&squashed, *camera);
        assert_matches_reference(
            &scene,
            &seen[1][i],
            &reference(&scene, &options),
            &format!("view {i}"),
        );
    }
}

#[test]
fn a_scene_that_cannot_render_fails_every_view_and_the_next_scene_renders() {
    let mut renderer = gpu_or_skip!();
    let options = RenderOptions::new(32, 32);
    let good = mesh_scene(&data_path("teapot.obj"), ShadingModel::Gouraud, 32, 32);
    let mut bad = good.clone();
    bad.instances[0].mesh.material = 7;
    let cameras = [good.camera, good.camera];
    let mut errors = Vec::new();
    renderer
        .render_views(&bad, &cameras, &options, &mut |outcome| {
            errors.push(
                outcome
                    .result
                    .expect_err("a missing material fails")
                    .to_string(),
            );
            Ok(())
        })
        .expect("the sink decides");
    assert_eq!(errors.len(), 2);
    assert!(
        errors.iter().all(|e| e.contains("material 7")),
        "{errors:?}"
    );
    let frames = views(&mut renderer, &good, &cameras, &options);
    assert_eq!(frames[0], render(&mut renderer, &good, &options));
}
