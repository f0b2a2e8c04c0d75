//! The compute rasterizer culls the back faces of a frame in which none can be seen
//! (`RenderOptions::cull_hidden_back_faces`, src/raster/hidden_back_faces.rs): every mesh
//! closes a solid facing outward, wholly beyond the near plane. The image and every pixel's
//! triangle must be those of the frame that keeps them, for each shading model, and the
//! frames it cannot prove must keep them: the eye inside the solid, the near plane through
//! it, an open mesh, a mirroring transform, and coverage counts (which count back faces).

mod common;

use common::*;
use glam::{Mat4, Vec3};
use tileshade::analytic::{tessellate, AnalyticSurface};
use tileshade::{ComputeBackend, RenderOptions, Scene, ShadingModel};

const SIZE: (u32, u32) = (160, 120);

fn torus() -> tileshade::scene::Mesh {
    let surface = AnalyticSurface::Torus {
        centre: Vec3::ZERO,
        major: 1.0,
        minor: 0.4,
    };
    tessellate(&surface, 3000)
}

fn lit_scene(mesh: tileshade::scene::Mesh, shading: ShadingModel, eye: Vec3, near: f32) -> Scene {
    let mut camera = camera(eye, Vec3::ZERO, 45.0);
    camera.near = near;
    let mut scene = scene(
        vec![instance(mesh, shading)],
        vec![material(
            Vec3::splat(0.1),
            Vec3::new(0.7, 0.5, 0.3),
            Vec3::splat(0.4),
            24.0,
        )],
        vec![point_light(
            Vec3::new(2.0, 3.0, 4.0),
            Vec3::ONE,
            [1.0, 0.0, 0.0],
        )],
        camera,
    );
    scene.ambient = Vec3::ONE;
    scene.background = Vec3::new(0.1, 0.1, 0.2);
    scene
}

/// Pixels whose RGBA8 colour differs between two images of one size.
fn changed_pixels(a: &[u8], b: &[u8]) -> usize {
    a.chunks(4).zip(b.chunks(4)).filter(|(p, q)| p != q).count()
}

/// Renders `scene` with the hidden back faces culled and kept: the same bytes and the same
/// triangle at every pixel; returns whether they were culled.
fn culls_without_changing_the_image(r: &mut ComputeBackend, scene: &Scene, what: &str) -> bool {
    let options = ids_and_linear(SIZE.0, SIZE.1);
    let (auto, auto_stats) = render_with_stats(r, scene, &options);
    let kept_options = RenderOptions {
        cull_hidden_back_faces: false,
        ..options
    };
    let (kept, kept_stats) = render_with_stats(r, scene, &kept_options);
    assert!(
        !kept_stats.hidden_back_faces_culled,
        "{what}: culled although asked not to"
    );
    assert_eq!(
        kept_stats.culled_back_facing, 0,
        "{what}: kept frame culled back faces"
    );
    let changed = changed_pixels(&auto.rgba8, &kept.rgba8);
    assert_eq!(changed, 0, "{what}: {changed} pixels changed colour");
    let (auto_ids, kept_ids) = (auto.visibility.expect("ids"), kept.visibility.expect("ids"));
    let moved = auto_ids
        .iter()
        .zip(&kept_ids)
        .filter(|(a, b)| a != b)
        .count();
    assert_eq!(moved, 0, "{what}: {moved} pixels changed triangle");
    let covered = kept_ids
        .iter()
        .filter(|&&t| t != tileshade::NO_TRIANGLE)
        .count();
    assert!(
        covered > 1000,
        "{what}: only {covered} pixels covered: nothing to compare"
    );
    if auto_stats.hidden_back_faces_culled {
        assert!(
            auto_stats.culled_back_facing > 0,
            "{what}: said it culled back faces but culled none"
        );
    }
    auto_stats.hidden_back_faces_culled
}

#[test]
fn closed_meshes_seen_from_outside_lose_their_back_faces_and_nothing_else() {
    let Some(mut r) = gpu() else { return };
    let bunny = mesh_scene(
        &data_path("bunny-lowres.obj"),
        ShadingModel::Phong,
        SIZE.0,
        SIZE.1,
    );
    for shading in MODELS {
        let scene = lit_scene(torus(), shading, Vec3::new(0.3, 1.8, 3.2), 0.1);
        assert!(
            culls_without_changing_the_image(&mut r, &scene, &format!("torus {shading:?}")),
            "torus {shading:?}: the closed torus seen from outside kept its back faces"
        );
        let mut bunny = bunny.clone();
        bunny.instances[0].shading = shading;
        assert!(
            culls_without_changing_the_image(&mut r, &bunny, &format!("bunny {shading:?}")),
            "bunny {shading:?}: the closed bunny seen from outside kept its back faces"
        );
    }
    // Two solids, one rotated and scaled (the test is per instance, after its transform).
    let mut two = lit_scene(torus(), ShadingModel::Phong, Vec3::new(0.3, 1.8, 4.5), 0.1);
    let mut second = two.instances[0].clone();
    second.object_to_world = Mat4::from_translation(Vec3::new(0.8, 0.3, -0.5))
        * Mat4::from_rotation_x(1.1)
        * Mat4::from_scale(Vec3::splat(0.6));
    two.instances.push(second);
    assert!(culls_without_changing_the_image(&mut r, &two, "two tori"));
}

/// `scene`'s back faces show (culling them, as `cull_back_faces` asks, changes the image),
/// and the frame keeps them.
fn keeps_back_faces_that_show(r: &mut ComputeBackend, scene: &Scene, what: &str) {
    let options = RenderOptions {
        cull_hidden_back_faces: false,
        ..RenderOptions::new(SIZE.0, SIZE.1)
    };
    let (kept, _) = render_with_stats(r, scene, &options);
    let culled_scene = Scene {
        cull_back_faces: true,
        ..scene.clone()
    };
    let (culled, _) = render_with_stats(r, &culled_scene, &options);
    assert!(
        changed_pixels(&kept.rgba8, &culled.rgba8) > 0,
        "{what}: no back face shows, so this case tests nothing"
    );
    assert!(
        !culls_without_changing_the_image(r, scene, what),
        "{what}: culled back faces that show"
    );
}

#[test]
fn frames_where_back_faces_may_show_keep_them() {
    let Some(mut r) = gpu() else { return };
    // The eye inside the torus's tube, looking along it.
    let mut inside = lit_scene(torus(), ShadingModel::Phong, Vec3::new(0.0, 0.0, 1.0), 0.01);
    inside.camera.target_world = Vec3::new(1.0, 0.0, 1.0);
    keeps_back_faces_that_show(&mut r, &inside, "eye inside");
    // The near plane through the torus: its cut shows the inside of the tube.
    let cut = lit_scene(torus(), ShadingModel::Phong, Vec3::new(0.0, 0.0, 3.2), 2.0);
    keeps_back_faces_that_show(&mut r, &cut, "near plane through it");
    // An open mesh (the teapot has holes at its lid and spout).
    let teapot = mesh_scene(
        &data_path("teapot.obj"),
        ShadingModel::Phong,
        SIZE.0,
        SIZE.1,
    );
    assert!(!culls_without_changing_the_image(
        &mut r,
        &teapot,
        "open teapot"
    ));
    // A mirroring transform winds the outside clockwise: its front faces are the back.
    let mut mirrored = lit_scene(torus(), ShadingModel::Phong, Vec3::new(0.3, 1.8, 3.2), 0.1);
    mirrored.instances[0].object_to_world = Mat4::from_scale(Vec3::new(-1.0, 1.0, 1.0));
    keeps_back_faces_that_show(&mut r, &mirrored, "mirrored torus");
    // Coverage counts count the back faces.
    let closed = lit_scene(torus(), ShadingModel::Phong, Vec3::new(0.3, 1.8, 3.2), 0.1);
    let (frame, stats) = render_with_stats(&mut r, &closed, &all_outputs(SIZE.0, SIZE.1));
    assert!(
        !stats.hidden_back_faces_culled,
        "culled with coverage counts"
    );
    let back_hits: u64 = frame
        .coverage
        .as_ref()
        .expect("coverage counts")
        .iter()
        .map(|c| u64::from(c[1]))
        .sum();
    assert!(back_hits > 0, "no back-face coverage counted");
}
